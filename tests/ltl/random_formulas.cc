#include "random_formulas.h"

#include <string>

namespace ferry::ltl::testing {
namespace {

// rng() % n rather than std::uniform_int_distribution: the same sequence on every standard library.
int pick(std::mt19937_64& rng, int n) { return static_cast<int>(rng() % static_cast<std::uint64_t>(n)); }

FormulaPtr leaf(std::mt19937_64& rng, int num_propositions) {
  // Constants are rare, as in randltl's default priorities.
  const int choice = pick(rng, 10 * num_propositions + 2);
  if (choice == 0) return make_true();
  if (choice == 1) return make_false();
  return make_atom("p" + std::to_string((choice - 2) % num_propositions));
}

}  // namespace

FormulaPtr random_formula(std::mt19937_64& rng, int size, int num_propositions) {
  if (size <= 1) return leaf(rng, num_propositions);
  static const Op kUnary[] = {Op::kNot, Op::kNext, Op::kFinally, Op::kGlobally};
  static const Op kBinary[] = {Op::kAnd,   Op::kOr,      Op::kImplies,   Op::kEquiv,        Op::kXor,
                               Op::kUntil, Op::kRelease, Op::kWeakUntil, Op::kStrongRelease};
  if (size == 2 || pick(rng, 3) == 0) {
    const Op op = kUnary[pick(rng, 4)];
    return make_unary(op, random_formula(rng, size - 1, num_propositions));
  }
  const Op op = kBinary[pick(rng, 9)];
  const int left = 1 + pick(rng, size - 2);
  FormulaPtr a = random_formula(rng, left, num_propositions);
  FormulaPtr b = random_formula(rng, size - 1 - left, num_propositions);
  return make_binary(op, std::move(a), std::move(b));
}

}  // namespace ferry::ltl::testing
