#pragma once
// Minimization of weak deterministic Büchi automata (WDBA) for obligation formulas (Dax, Eisinger
// & Klaedtke, ATVA 2007, "Mechanizing the powerset construction for restricted classes of
// ω-automata"; as in Spot's minimize_obligation). The powerset construction of an automaton whose
// language is an obligation gives a deterministic automaton in which a strongly connected component
// is accepting iff some word looping in it is accepted by the original; merging states that agree
// on every finite continuation (DFA minimization) then gives a small, often minimal, WDBA.
#include <optional>

#include "ltl/automata/automaton.h"
#include "ltl/automata/formula.h"

namespace ferry::ltl {

/// Syntactic obligation class (Černá & Pelánková 2003), on NNF: Boolean combinations and X of
/// syntactic safety formulas (literals, &, |, X, G, R) and syntactic guarantee formulas (literals,
/// &, |, X, F, U). Such a formula's language is an obligation, so minimize_obligation applies.
bool is_syntactic_obligation(const FormulaPtr& f);

/// The limits of minimize_obligation: the work is about (input states) × (powerset states) ×
/// 2^(propositions), so F p1 & … & F p6 (64 states) is left to the other reductions.
struct WdbaLimits {
  int max_input_states = 32;
  int max_powerset_states = 128;
  int max_propositions = 6;
};

/// The minimized WDBA of `automaton` (state-based, one acceptance set, no edge to a rejecting sink)
/// when its language is an obligation, or nothing when it is over `limits`. For any other language
/// the result is not equivalent: call it only on automata of obligation formulas.
std::optional<Automaton> minimize_obligation(const Automaton& automaton, const WdbaLimits& limits = {});

/// No word is accepted by both automata (one generalized Büchi condition over the product's edges;
/// both over the same propositions). With `negation` an automaton of ¬φ, this decides whether the
/// minimized WDBA of an automaton of φ is equivalent to it for a φ that is not a syntactic
/// obligation: that WDBA accepts every word the automaton accepts (a run's last subset component
/// is accepting), so it is equivalent iff it accepts no word of ¬φ (Dax et al. 2007).
bool intersection_is_empty(const Automaton& a, const Automaton& b);

}  // namespace ferry::ltl
