#pragma once
// The product TS ⊗ A of the transition system with a (generalized) Büchi automaton, generated on the
// fly. Label convention (Baier & Katoen, Def. 4.62; LOMAP): a product edge (s, q) → (s', q') exists
// iff s → s' in TS and A has an edge q → q' whose guard holds on L(s'), the label of the *entered*
// state; the initial product states are (s0, q') for every edge q0 → q' enabled by L(s0). A run
// s0 s1 s2 … therefore reads the word L(s0) L(s1) L(s2) …
//
// Acceptance is transition-based throughout: an edge carries the marks of its automaton edge; for a
// state-based automaton, edges leaving an accepting state carry mark 0 (a run visits accepting states
// infinitely often iff it leaves them infinitely often).
#include <cstdint>
#include <vector>

#include "ltl/automata/automaton.h"
#include "ltl/planning/transition_system.h"

namespace ferry::ltl {

/// Tarjan's algorithm: component index per vertex of `successors` (adjacency lists). Recursive, for
/// automaton-sized graphs (recursion depth ≤ number of vertices).
std::vector<int> strongly_connected_components(const std::vector<std::vector<int>>& successors);

/// The strongly connected components of an automaton's graph (edges with unsatisfiable guards
/// ignored) and, per state, whether a cycle through it can be accepting: the state lies in a
/// non-trivial component whose internal edges carry every acceptance mark.
struct AutomatonComponents {
  std::vector<int> component;   ///< per state
  std::vector<bool> may_accept;  ///< per state
};
AutomatonComponents automaton_components(const Automaton& automaton);

/// True iff the automaton accepts no word (no accepting component is reachable).
bool language_empty(const Automaton& automaton);

/// A product state (s, q) as one number: s · num_automaton_states + q.
using ProductState = std::uint64_t;

class Product {
 public:
  /// `ts` must have been built with `automaton.propositions` as its proposition list.
  Product(TransitionSystem& ts, const Automaton& automaton);

  TransitionSystem& ts() { return ts_; }
  const TransitionSystem& ts() const { return ts_; }
  int num_automaton_states() const { return num_automaton_states_; }
  ProductState make(int ts_state, int automaton_state) const {
    return static_cast<ProductState>(ts_state) * num_automaton_states_ + automaton_state;
  }
  int ts_state(ProductState p) const { return static_cast<int>(p / num_automaton_states_); }
  int automaton_state(ProductState p) const { return static_cast<int>(p % num_automaton_states_); }

  /// Number of acceptance sets (marks) a cycle must collect; all_marks() has one bit per set.
  int num_marks() const { return num_marks_; }
  std::uint32_t all_marks() const { return num_marks_ == 0 ? 0u : ((1u << num_marks_) - 1); }

  /// Initial product states, ascending.
  std::vector<ProductState> initial_states() const;

  /// Calls visit(successor, marks, cost) for every product edge leaving `p`, in a deterministic
  /// order (TS successor order, then automaton edge order).
  template <class Visit>
  void for_each_successor(ProductState p, Visit&& visit) {
    const int s = ts_state(p);
    const auto& edges = edges_[automaton_state(p)];
    for (std::uint32_t t : ts_.successors(s)) {
      const PropSet label = ts_.label(static_cast<int>(t));
      double cost = -1;  // computed once per TS edge, only if some automaton edge is enabled
      for (const Edge& e : edges) {
        if (!e.guard->matches(label)) continue;
        if (cost < 0) cost = ts_.cost(s, static_cast<int>(t));
        visit(make(static_cast<int>(t), e.target), e.marks, cost);
      }
    }
  }

  /// Index of the automaton state's strongly connected component.
  int component(int automaton_state) const { return components_.component[automaton_state]; }
  /// True if some product cycle through automaton state q could be accepting (AutomatonComponents).
  /// A product cycle projects to a cycle of A, so other states never anchor an accepting cycle.
  bool may_accept(int automaton_state) const { return components_.may_accept[automaton_state]; }

  /// An automaton edge with a satisfiable guard and its transition-based marks.
  struct Edge {
    int target;
    const Guard* guard;
    std::uint32_t marks;
  };
  /// The edges leaving automaton state q (normalized as described at the top).
  const std::vector<Edge>& automaton_edges(int q) const { return edges_[q]; }
  /// True if q can reach (in A) a state that may_accept.
  bool may_reach_acceptance(int automaton_state) const { return reaches_acceptance_[automaton_state]; }

 private:
  TransitionSystem& ts_;
  const Automaton& automaton_;
  int num_automaton_states_;
  int num_marks_;
  std::vector<std::vector<Edge>> edges_;
  AutomatonComponents components_;
  std::vector<bool> reaches_acceptance_;
};

}  // namespace ferry::ltl
