#pragma once
// Test oracle: the truth of an LTL formula on an ultimately periodic word prefix·cycle^ω, computed
// directly from the semantics by fixpoints on the word's lasso-shaped position graph. It shares no
// code with the translator (no NNF, no rewriting), so that the two can check each other.
#include <set>
#include <string>
#include <vector>

#include "ltl/automata/formula.h"

namespace ferry::ltl::testing {

/// A valuation: the propositions that hold at one position.
using Letter = std::set<std::string>;

/// The infinite word prefix · cycle · cycle · …  (cycle must not be empty).
struct Lasso {
  std::vector<Letter> prefix;
  std::vector<Letter> cycle;
};

/// True iff the word satisfies `f` at position 0.
bool satisfies(const Lasso& word, const FormulaPtr& f);

std::string to_string(const Lasso& word);

}  // namespace ferry::ltl::testing
