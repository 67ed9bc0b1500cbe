#pragma once
// LTL → ω-automata. The translation is the tableau construction by formula expansion of Couvreur
// (FM'99), as in Spot's ltl2tgba_fm: every state is a formula in negation normal form, its edges
// come from rewriting the formula as a disjunction of "letter ∧ X(next formula)" terms, and each
// eventuality (b of a U b or F b) owns an acceptance set that an edge misses exactly when it
// postpones b. The result is a transition-based generalized Büchi automaton (TGBA); degeneralize
// turns it into a state-based Büchi automaton (BA).
#include "ltl/automata/automaton.h"
#include "ltl/automata/formula.h"

namespace ferry::ltl {

inline constexpr int kDefaultMaxTranslationStates = 4096;

struct TranslateOptions {
  /// Rewrite the formula first (NNF, F F a = F a, G F(a & F b) = G F a & G F b, … see rewrite.h).
  bool simplify = true;
  /// With simplify: also the automata-based rules of containment.h (implication between small
  /// subformulas decided by emptiness checks).
  bool language_simplify = true;
  /// Reduce the automata: drop states that cannot reach an accepting cycle, dominated edges and
  /// acceptance marks outside cycles, and merge bisimilar states.
  bool reduce = true;
  /// The translation budget: more tableau states than this, more edges from one state or more than
  /// 16 times as many edges in all end in InputError (F p1 & … & F pn needs 2^n states and 3^n
  /// edges: n = 11 is refused rather than left to run for minutes).
  int max_states = kDefaultMaxTranslationStates;
};

/// Transition-based generalized Büchi automaton of `f` (one acceptance set per eventuality, at most
/// 32). Throws InputError if `f` has more than kMaxPropositions propositions or more than 32
/// eventualities. `propositions` are the formula's proposition names, sorted. With options.reduce it
/// never has more states than translate_to_ba(f, options): when the BA is smaller, it is returned
/// as a TGBA with one acceptance set (the edges leaving accepting states).
Automaton translate_to_tgba(const FormulaPtr& f, const TranslateOptions& options = {});

/// State-based Büchi automaton with the language of `tgba` (counter construction: a state remembers
/// how many acceptance sets, in order, have been seen since the last accepting state; the level
/// restarts whenever the run enters another strongly connected component).
Automaton degeneralize(const Automaton& tgba);

/// degeneralize(translate_to_tgba(f)) followed, when options.reduce, by the BA reductions (or,
/// for a syntactic obligation formula, the minimized weak deterministic automaton when smaller).
Automaton translate_to_ba(const FormulaPtr& f, const TranslateOptions& options = {});

/// Both automata from one tableau: what translate_to_tgba and translate_to_ba return, for half the
/// work when both are needed.
struct Translation {
  Automaton tgba;
  Automaton ba;
};
Translation translate(const FormulaPtr& f, const TranslateOptions& options = {});

}  // namespace ferry::ltl
