#pragma once
// Language-preserving reductions of (generalized) Büchi automata, for either acceptance style.
#include <vector>

#include "ltl/automaton.h"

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

/// Removes acceptance marks from edges that lie on no cycle (they cannot matter), merges the
/// guards of edges with equal target and marks, and removes from an edge the letters of another
/// edge of the same state to the same target with a superset of its marks.
Automaton simplify_edges(const Automaton& automaton);

/// Merges states that are bisimilar (same acceptance, and for every (marks, class of target) the
/// same guard up to equivalence), by partition refinement.
Automaton merge_bisimilar_states(const Automaton& automaton);

/// All of the above, to a fixpoint.
Automaton reduce(const Automaton& automaton);

}  // namespace ferry::ltl
