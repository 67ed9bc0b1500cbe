#pragma once
// Seeded random LTL formulas for the cross-check tests (in the spirit of Spot's randltl): every
// operator of the Spot syntax, a chosen size, propositions p0 … p(n-1).
#include <random>

#include "ltl/automata/formula.h"

namespace ferry::ltl::testing {

/// A random formula with about `size` operators and operands (at least 1), over `num_propositions`
/// propositions named p0, p1, …  Deterministic for a given generator state.
FormulaPtr random_formula(std::mt19937_64& rng, int size, int num_propositions);

}  // namespace ferry::ltl::testing
