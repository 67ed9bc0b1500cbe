// Prints a corpus of seeded random formulas with ferry's automaton sizes, in the CSV format of
// tests/ltl/data/spot29_pattern_sizes.csv (formula,tgba_states,tgba_edges,tgba_sets,ba_states,
// ba_edges), both polarities of each formula. tests/ltl/data/random_formula_sizes.csv is
//
//   ltl_random_corpus 20261217 150 > tests/ltl/data/random_formula_sizes.csv
//
// and size_corpus_test checks that no later translator exceeds those sizes. Formulas over the
// translation budget are left out (they are the budget's business).
#include <cstdio>
#include <cstdlib>
#include <random>
#include <string>

#include "common/errors.h"
#include "ltl/automata/translate.h"
#include "random_formulas.h"

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: ltl_random_corpus SEED COUNT\n");
    return 2;
  }
  std::mt19937_64 rng(std::strtoull(argv[1], nullptr, 10));
  const int count = std::atoi(argv[2]);
  std::printf("formula,tgba_states,tgba_edges,tgba_sets,ba_states,ba_edges\n");
  for (int i = 0; i < count; ++i) {
    // Five propositions, tree sizes 10–30 (the random set of the translator's issue).
    const ferry::ltl::FormulaPtr f = ferry::ltl::testing::random_formula(rng, 10 + static_cast<int>(rng() % 21), 5);
    for (const ferry::ltl::FormulaPtr& g : {f, ferry::ltl::make_unary(ferry::ltl::Op::kNot, f)}) {
      try {
        const auto [tgba, ba] = ferry::ltl::translate(g);
        std::printf("%s,%d,%d,%d,%d,%d\n", g->to_string().c_str(), tgba.num_states(), tgba.num_edges(),
                    tgba.num_acceptance_sets, ba.num_states(), ba.num_edges());
      } catch (const ferry::InputError& error) {
        std::fprintf(stderr, "left out: %s\n", error.what());
      }
    }
  }
  return 0;
}
