#include "ltl/planning/internal/product.h"

#include <algorithm>
#include <functional>

#include "common/errors.h"

namespace ferry::ltl {
namespace {

bool satisfiable(const Guard& guard) {
  for (const Cube& cube : guard.cubes)
    if ((cube.positive & cube.negative) == 0) return true;
  return false;
}

int mark_count(const Automaton& automaton) {
  const int marks = automaton.state_based_acceptance ? 1 : automaton.num_acceptance_sets;
  FERRY_CHECK(marks >= 0 && marks <= 31);  // one bit of the search's mark word stays free
  if (automaton.state_based_acceptance)
    FERRY_CHECK(static_cast<int>(automaton.accepting.size()) == automaton.num_states());
  return marks;
}

// The marks of edge t leaving q, transition-based (state-based acceptance: edges leaving an
// accepting state carry mark 0).
std::uint32_t edge_marks(const Automaton& automaton, int q, const Transition& t) {
  if (automaton.state_based_acceptance) return automaton.accepting[q] ? 1u : 0u;
  const int marks = mark_count(automaton);
  return t.marks & (marks == 0 ? 0u : (1u << marks) - 1);
}

}  // namespace

std::vector<int> strongly_connected_components(const std::vector<std::vector<int>>& successors) {
  const int n = static_cast<int>(successors.size());
  std::vector<int> index(n, -1), low(n, 0), component(n, -1), stack;
  std::vector<bool> on_stack(n, false);
  int next_index = 0, next_component = 0;
  std::function<void(int)> visit = [&](int v) {
    index[v] = low[v] = next_index++;
    stack.push_back(v);
    on_stack[v] = true;
    for (int w : successors[v]) {
      if (index[w] < 0) {
        visit(w);
        low[v] = std::min(low[v], low[w]);
      } else if (on_stack[w]) {
        low[v] = std::min(low[v], index[w]);
      }
    }
    if (low[v] == index[v]) {
      int w;
      do {
        w = stack.back();
        stack.pop_back();
        on_stack[w] = false;
        component[w] = next_component;
      } while (w != v);
      ++next_component;
    }
  };
  for (int v = 0; v < n; ++v)
    if (index[v] < 0) visit(v);
  return component;
}

AutomatonComponents automaton_components(const Automaton& automaton) {
  const int n = automaton.num_states();
  std::vector<std::vector<int>> graph(n);
  for (int q = 0; q < n; ++q)
    for (const Transition& t : automaton.out[q])
      if (satisfiable(t.guard)) graph[q].push_back(t.target);
  AutomatonComponents result;
  result.component = strongly_connected_components(graph);
  const int num_components =
      n == 0 ? 0 : *std::max_element(result.component.begin(), result.component.end()) + 1;
  const int marks = mark_count(automaton);
  const std::uint32_t all = marks == 0 ? 0u : (1u << marks) - 1;
  std::vector<std::uint32_t> internal_marks(num_components, 0);
  std::vector<bool> nontrivial(num_components, false);
  for (int q = 0; q < n; ++q)
    for (const Transition& t : automaton.out[q])
      if (satisfiable(t.guard) && result.component[t.target] == result.component[q]) {
        nontrivial[result.component[q]] = true;
        internal_marks[result.component[q]] |= edge_marks(automaton, q, t);
      }
  result.may_accept.resize(n);
  for (int q = 0; q < n; ++q) {
    const int c = result.component[q];
    result.may_accept[q] = nontrivial[c] && internal_marks[c] == all;
  }
  return result;
}

bool language_empty(const Automaton& automaton) {
  const AutomatonComponents components = automaton_components(automaton);
  std::vector<bool> reached(automaton.num_states(), false);
  std::vector<int> stack = {automaton.initial_state};
  reached[automaton.initial_state] = true;
  while (!stack.empty()) {
    const int q = stack.back();
    stack.pop_back();
    if (components.may_accept[q]) return false;
    for (const Transition& t : automaton.out[q])
      if (satisfiable(t.guard) && !reached[t.target]) {
        reached[t.target] = true;
        stack.push_back(t.target);
      }
  }
  return true;
}

Product::Product(TransitionSystem& ts, const Automaton& automaton)
    : ts_(ts),
      automaton_(automaton),
      num_automaton_states_(automaton.num_states()),
      num_marks_(mark_count(automaton)),
      components_(automaton_components(automaton)) {
  FERRY_CHECK(num_automaton_states_ > 0);
  FERRY_CHECK(ts.propositions() == automaton.propositions);
  edges_.resize(num_automaton_states_);
  for (int q = 0; q < num_automaton_states_; ++q)
    for (const Transition& t : automaton.out[q])
      if (satisfiable(t.guard)) edges_[q].push_back({t.target, &t.guard, edge_marks(automaton, q, t)});
  // Backward closure of may_accept (the automaton is small; iterate to the fixpoint).
  reaches_acceptance_ = components_.may_accept;
  for (bool changed = true; changed;) {
    changed = false;
    for (int q = 0; q < num_automaton_states_; ++q)
      for (const Edge& e : edges_[q])
        if (!reaches_acceptance_[q] && reaches_acceptance_[e.target]) reaches_acceptance_[q] = changed = true;
  }
}

std::vector<ProductState> Product::initial_states() const {
  const int s0 = ts_.initial_state();
  const PropSet label = ts_.label(s0);
  std::vector<ProductState> initial;
  for (const Edge& e : edges_[automaton_.initial_state])
    if (e.guard->matches(label)) initial.push_back(make(s0, e.target));
  std::sort(initial.begin(), initial.end());
  initial.erase(std::unique(initial.begin(), initial.end()), initial.end());
  return initial;
}

}  // namespace ferry::ltl
