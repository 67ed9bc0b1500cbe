#pragma once
// Language-preserving rewriting of LTL formulas before translation: negation normal form and
// simplification rules (Somenzi & Bloem 2000; Babiak et al. 2012, "LTL to Büchi automata
// translation: fast and more deterministic"), plus a cheap syntactic implication test.
#include <memory>

#include "ltl/automata/formula.h"

namespace ferry::ltl {

/// Negation normal form over the core operators: true, false, literals, &, |, X, F, G, U, R.
/// xor, ->, <->, W and M are expanded (a W b = b R (a | b), a M b = b U (a & b)).
FormulaPtr negation_normal_form(const FormulaPtr& f);

/// The NNF of !f.
FormulaPtr negated_normal_form(const FormulaPtr& f);

/// NNF plus rewriting to a fixpoint: F F a = F a, G G a = G a, F G F a = G F a, X G F a = G F a,
/// F a | F b = F(a | b), F G a & F G b = F G(a & b), G F a | G F b = G F(a | b),
/// G(a & b) = G a & G b, G F(a & F b) = G F a & G F b, a U e = e for
/// eventual e, a R u = u for universal u, redundant conjuncts/disjuncts removed by syntactic
/// implication, complementary literals, …  The result is equivalent to f and in NNF.
FormulaPtr simplify(const FormulaPtr& f);

/// simplify() for the formulas that label tableau states: it never drops a conjunct whose
/// eventualities the remaining conjuncts would keep postponing (see may_absorb_obligation in
/// rewrite.cc), so the translator's acceptance marks stay correct.
FormulaPtr simplify_state(const FormulaPtr& f);

class Simplifier;
/// simplify_state() for many formulas in a row: rewritten subformulas are remembered between calls
/// (the states of one tableau share most of their conjuncts).
class StateSimplifier {
 public:
  StateSimplifier();
  ~StateSimplifier();
  FormulaPtr operator()(const FormulaPtr& f);

 private:
  std::unique_ptr<Simplifier> simplifier_;
};

/// Sound but incomplete: true only if every word satisfying `a` satisfies `b`. Both in NNF.
bool syntactically_implies(const FormulaPtr& a, const FormulaPtr& b);

/// f ≡ F f (syntactic test on NNF), e.g. F a, G F a, a U F b.
bool is_eventual(const FormulaPtr& f);
/// f ≡ G f (syntactic test on NNF), e.g. G a, F G a.
bool is_universal(const FormulaPtr& f);

}  // namespace ferry::ltl
