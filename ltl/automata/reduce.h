#pragma once
// Language-preserving reductions of (generalized) Büchi automata, for either acceptance style.
#include <vector>

#include "ltl/automata/automaton.h"

namespace ferry::ltl {

/// Strongly connected components of the states reachable from the initial state (Tarjan,
/// iterative). component[s] is -1 for unreachable states; components are numbered in the order
/// Tarjan closes them, so every edge goes from a component to one with a smaller or equal number.
struct SccDecomposition {
  std::vector<int> component;
  int count = 0;
};
SccDecomposition strongly_connected_components(const Automaton& automaton);

/// True for components that contain a cycle visiting every acceptance set (or an accepting state).
std::vector<bool> accepting_components(const Automaton& automaton, const SccDecomposition& scc);

/// Keeps only reachable states from which an accepting cycle is reachable; renumbers states with
/// the initial state first, in breadth-first order. An empty language gives one state, no edges.
Automaton remove_useless_states(const Automaton& automaton);

/// Drops the acceptance sets that every cycle edge carries, or that another kept set implies on
/// cycle edges (seeing it infinitely often means seeing them infinitely often), renumbering the rest.
Automaton remove_redundant_acceptance_sets(const Automaton& automaton);

/// A run ends in one strongly connected component, so components can share acceptance sets: each
/// maps the sets missing from some of its cycle edges onto sets 0, 1, … and carries the others on
/// all its cycle edges. The result has as many sets as the most demanding component needs.
Automaton share_acceptance_sets(const Automaton& automaton);

/// Removes acceptance marks from edges that lie on no cycle (they cannot matter), merges the guards of edges with equal target and marks, and removes from an edge the
/// letters of another edge of the same state to the same target with a superset of its marks.
Automaton simplify_edges(const Automaton& automaton);

/// Merges states that are bisimilar (same acceptance, and for every (marks, class of target) the
/// same guard up to equivalence), by partition refinement.
Automaton merge_bisimilar_states(const Automaton& automaton);

/// simulates[p][q]: q directly simulates p (every run from p has a run from q over the same word,
/// step by step, whose edges carry at least the same marks and, state-based, visit an accepting
/// state whenever p's do), so L(p) ⊆ L(q). Marks on edges outside cycles count as all marks.
std::vector<std::vector<bool>> direct_simulation(const Automaton& automaton);

/// Automata with more states are left to bisimulation (the simulation is quadratic in states).
inline constexpr int kMaxSimulationStates = 400;

/// The marks of edges that cannot change the language whatever they carry: edges on no cycle (a run
/// takes them at most once) and edges in components without an accepting cycle (a run that stays
/// there is rejected anyway). kAll puts all marks on the transient ones (strong simulators; a
/// component's marks stay, as marking it fully would make it accepting), kNone clears them all
/// (easy to simulate and to prune); reduce() tries both.
enum class FreeMarks { kAll, kNone };

/// Merges states that simulate each other and removes from each edge the letters that another
/// edge of its state reads toward a strictly simulating target with at least its marks, in the
/// automaton whose free marks are chosen by `free_marks`.
Automaton reduce_by_simulation(const Automaton& automaton,
                               FreeMarks free_marks = FreeMarks::kAll);

/// reverse_simulates[p][q]: q reverse-simulates p (every finite run from the initial state into p
/// has a run into q over the same word, step by step, whose edges carry at least the same marks
/// and, state-based, visit an accepting state wherever p's does; p initial only if q is). Marks on
/// edges outside cycles count as all marks, as for direct_simulation.
std::vector<std::vector<bool>> reverse_simulation(const Automaton& automaton);

/// Merges states that reverse-simulate each other (Somenzi & Bloem 2000, Sec. 4; the quotient
/// preserves the language: Clemente & Mayr, POPL 2013). Automata over kMaxSimulationStates are
/// returned unchanged.
Automaton reduce_by_reverse_simulation(const Automaton& automaton);

/// Redirects the edges into a state s that lies on no cycle to a state on a cycle whose edges read,
/// per target, the same letters as s's (marks ignored): a run passes s at most once, so the marks
/// of s's edges never matter, and the redirected edges stay on no cycle.
Automaton merge_transient_states(const Automaton& automaton);

/// a has fewer states than b, or as many and fewer edges.
bool smaller(const Automaton& a, const Automaton& b);

/// All of the above, to a fixpoint.
Automaton reduce(const Automaton& automaton);

}  // namespace ferry::ltl
