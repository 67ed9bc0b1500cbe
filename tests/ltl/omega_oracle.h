#pragma once
// Test oracle: language emptiness of the product of two ω-automata and acceptance of a lasso word,
// written independently of ltl/reduce.* and ltl/translate.* (its own product construction and its
// own strongly-connected-component search), so that it can judge them.
#include "lasso_evaluator.h"
#include "ltl/automata/automaton.h"

namespace ferry::ltl::testing {

/// True iff no infinite word is accepted by both automata. Propositions are matched by name; a
/// proposition one automaton does not mention is unconstrained by it. Either acceptance style.
bool intersection_is_empty(const Automaton& a, const Automaton& b);

/// True iff `automaton` accepts `word` (propositions of the automaton that the word's letters do
/// not contain are false).
bool accepts(const Automaton& automaton, const Lasso& word);

}  // namespace ferry::ltl::testing
