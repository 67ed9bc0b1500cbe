#pragma once
// Language-based simplification of LTL formulas: implication and equivalence between subformulas
// decided by translating a formula to an automaton and checking it for emptiness (L(a) ⊆ L(b) iff
// a & !b has no accepting run). This is the "language containment" simplification of Somenzi &
// Bloem (CAV 2000, there with syntactic implication) as Babiak, Křetínský, Řehák and Strejček
// (TACAS 2012) describe it for Spot: it catches the tautologies, contradictions and redundant
// operands that the syntactic rules of rewrite.h miss. docs/ltl_translator.md lists the rules.
#include <unordered_map>

#include "ltl/automata/formula.h"

namespace ferry::ltl {

/// Decides emptiness of small formulas by translation, with a state budget per check, and
/// remembers the answers. A check over budget (or on a formula above max_size nodes) answers
/// "not known to be empty", so every rule that uses it stays sound.
class EmptinessOracle {
 public:
  EmptinessOracle(int max_size, int max_states) : max_size_(max_size), max_states_(max_states) {}
  /// True only if no word satisfies f.
  bool proves_empty(const FormulaPtr& f);
  /// True only if every word satisfying a satisfies b (a & !b is empty).
  bool proves_implies(const FormulaPtr& a, const FormulaPtr& b);

 private:
  int max_size_;
  int max_states_;
  std::unordered_map<FormulaPtr, bool, FormulaHash, FormulaEqual> empty_;
};

/// simplify() (rewrite.h) plus these rules, bottom-up: a subformula with an empty language is false
/// and one whose negation has an empty language is true; a conjunct implied by another conjunct
/// is dropped and two contradicting conjuncts give false (dually for disjunctions); a U b = b when
/// a implies b, a U b = F b when !b implies a; a R b = b when b implies a, a R b = G b when a & b
/// is empty. The result is equivalent to f and in negation normal form.
FormulaPtr simplify_by_language(const FormulaPtr& f, EmptinessOracle& oracle);
FormulaPtr simplify_by_language(const FormulaPtr& f);

}  // namespace ferry::ltl
