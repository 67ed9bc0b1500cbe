#include "ltl/automata/containment.h"

#include <algorithm>
#include <iterator>

#include "common/errors.h"
#include "ltl/automata/reduce.h"
#include "ltl/automata/rewrite.h"
#include "ltl/automata/translate.h"

namespace ferry::ltl {

bool EmptinessOracle::proves_empty(const FormulaPtr& f) {
  if (f->op() == Op::kFalse) return true;
  if (f->op() == Op::kTrue || f->size() > max_size_) return false;
  auto found = empty_.find(f);
  if (found != empty_.end()) return found->second;
  TranslateOptions options;
  options.language_simplify = false;  // the checks must not start checks of their own
  options.reduce = false;
  options.max_states = max_states_;
  bool empty = false;
  try {
    // An automaton has an accepting run iff an edge survives the removal of useless states.
    empty = remove_useless_states(translate_to_tgba(f, options)).num_edges() == 0;
  } catch (const InputError&) {
    empty = false;  // over budget (or too many acceptance sets): not known
  }
  empty_.emplace(f, empty);
  return empty;
}

bool EmptinessOracle::proves_implies(const FormulaPtr& a, const FormulaPtr& b) {
  if (syntactically_implies(a, b)) return true;
  return proves_empty(make_and(a, negated_normal_form(b)));
}

namespace {

bool share_a_proposition(const std::vector<std::string>& a, const std::vector<std::string>& b) {
  std::vector<std::string> common;
  std::set_intersection(a.begin(), a.end(), b.begin(), b.end(), std::back_inserter(common));
  return !common.empty();
}

class LanguageSimplifier {
 public:
  explicit LanguageSimplifier(EmptinessOracle& oracle) : oracle_(oracle) {}

  FormulaPtr run(const FormulaPtr& f) {
    auto found = memo_.find(f);
    if (found != memo_.end()) return found->second;
    FormulaPtr result = simplify(rewrite_node(f));
    if (oracle_.proves_empty(result)) {
      result = make_false();
    } else if (oracle_.proves_empty(negated_normal_form(result))) {
      result = make_true();
    }
    memo_.emplace(f, result);
    return result;
  }

 private:
  // f's operator applied to its simplified children, with the implication rules of containment.h.
  FormulaPtr rewrite_node(const FormulaPtr& f) {
    const auto& c = f->children();
    switch (f->op()) {
      case Op::kTrue:
      case Op::kFalse:
      case Op::kAtom:
      case Op::kNot: return f;
      case Op::kNext:
      case Op::kFinally:
      case Op::kGlobally: return make_unary(f->op(), run(c[0]));
      case Op::kUntil: {
        const FormulaPtr a = run(c[0]), b = run(c[1]);
        if (oracle_.proves_implies(a, b)) return b;
        if (oracle_.proves_implies(negated_normal_form(b), a)) return make_unary(Op::kFinally, b);
        return make_binary(Op::kUntil, a, b);
      }
      case Op::kRelease: {
        const FormulaPtr a = run(c[0]), b = run(c[1]);
        if (oracle_.proves_implies(b, a)) return b;
        if (oracle_.proves_empty(make_and(a, b))) return make_unary(Op::kGlobally, b);
        return make_binary(Op::kRelease, a, b);
      }
      case Op::kAnd:
      case Op::kOr: {
        const bool is_and = f->op() == Op::kAnd;
        std::vector<FormulaPtr> kept;
        for (const FormulaPtr& child : c) kept.push_back(run(child));
        std::vector<std::vector<std::string>> names;
        for (const FormulaPtr& child : kept) names.push_back(atomic_propositions(child));
        // Drop, one at a time, an operand that another remaining operand makes redundant: each
        // step keeps the junction equivalent. Operands without a common proposition are skipped:
        // one can imply the other only if it is false or the other true, which run() has decided.
        for (size_t i = 0; i < kept.size();) {
          bool redundant = false;
          for (size_t j = 0; j < kept.size() && !redundant; ++j) {
            if (i == j || !share_a_proposition(names[i], names[j])) continue;
            redundant = is_and ? oracle_.proves_implies(kept[j], kept[i])
                               : oracle_.proves_implies(kept[i], kept[j]);
          }
          if (redundant) {
            kept.erase(kept.begin() + static_cast<std::ptrdiff_t>(i));
            names.erase(names.begin() + static_cast<std::ptrdiff_t>(i));
          } else {
            ++i;
          }
        }
        return is_and ? make_and(std::move(kept)) : make_or(std::move(kept));
      }
      default: FERRY_CHECK(false && "simplify_by_language expects negation normal form"); return f;
    }
  }

  EmptinessOracle& oracle_;
  std::unordered_map<FormulaPtr, FormulaPtr, FormulaHash, FormulaEqual> memo_;
};

}  // namespace

FormulaPtr simplify_by_language(const FormulaPtr& f, EmptinessOracle& oracle) {
  return LanguageSimplifier(oracle).run(simplify(f));
}

FormulaPtr simplify_by_language(const FormulaPtr& f) {
  // Checks on formulas of at most 64 nodes, 256 tableau states each: a few milliseconds per
  // formula of the pattern and random sets (tests/ltl/ltl_size_table prints the total). 32 nodes
  // gave 44 more TGBA states over the randltl set; 96 nodes and 512 states gave none fewer.
  EmptinessOracle oracle(64, 256);
  return simplify_by_language(f, oracle);
}

}  // namespace ferry::ltl
