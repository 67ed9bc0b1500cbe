#include "omega_oracle.h"

#include <algorithm>
#include <deque>
#include <map>
#include <stdexcept>

namespace ferry::ltl::testing {
namespace {

// A transition-based generalized Büchi automaton over named propositions, 64-bit marks.
struct Edge {
  int target;
  std::vector<std::pair<std::uint64_t, std::uint64_t>> cubes;  // (positive, negative) over joint names
  std::uint64_t marks;
};
struct Graph {
  int initial = 0;
  std::vector<std::vector<Edge>> out;
  std::uint64_t all_marks = 0;
};

std::uint64_t remap(PropSet bits, const std::vector<int>& index) {
  std::uint64_t result = 0;
  for (size_t p = 0; p < index.size(); ++p)
    if (bits >> p & 1U) result |= std::uint64_t{1} << index[p];
  return result;
}

// Moves state acceptance onto the edges leaving accepting states; shifts marks by `mark_offset`.
Graph to_graph(const Automaton& a, const std::vector<int>& index, int mark_offset) {
  Graph g;
  g.initial = a.initial_state;
  const int sets = a.state_based_acceptance ? 1 : a.num_acceptance_sets;
  for (int k = 0; k < sets; ++k) g.all_marks |= std::uint64_t{1} << (k + mark_offset);
  g.out.resize(a.out.size());
  for (size_t s = 0; s < a.out.size(); ++s) {
    for (const Transition& t : a.out[s]) {
      Edge e{t.target, {}, 0};
      for (const Cube& c : t.guard.cubes) e.cubes.emplace_back(remap(c.positive, index), remap(c.negative, index));
      if (a.state_based_acceptance) {
        if (a.accepting[s]) e.marks = std::uint64_t{1} << mark_offset;
      } else {
        e.marks = static_cast<std::uint64_t>(t.marks) << mark_offset;
      }
      g.out[s].push_back(std::move(e));
    }
  }
  return g;
}

Graph product(const Graph& x, const Graph& y) {
  Graph p;
  p.all_marks = x.all_marks | y.all_marks;
  std::map<std::pair<int, int>, int> id;
  std::deque<std::pair<int, int>> queue;
  auto state = [&](int s, int t) {
    auto [it, fresh] = id.emplace(std::make_pair(s, t), static_cast<int>(p.out.size()));
    if (fresh) {
      p.out.emplace_back();
      queue.emplace_back(s, t);
    }
    return it->second;
  };
  p.initial = state(x.initial, y.initial);
  while (!queue.empty()) {
    const auto [s, t] = queue.front();
    queue.pop_front();
    const int from = id.at({s, t});
    for (const Edge& ex : x.out[s]) {
      for (const Edge& ey : y.out[t]) {
        std::vector<std::pair<std::uint64_t, std::uint64_t>> cubes;
        for (const auto& cx : ex.cubes)
          for (const auto& cy : ey.cubes) {
            const std::uint64_t pos = cx.first | cy.first, neg = cx.second | cy.second;
            if ((pos & neg) == 0) cubes.emplace_back(pos, neg);
          }
        if (cubes.empty()) continue;
        const int to = state(ex.target, ey.target);
        p.out[from].push_back(Edge{to, std::move(cubes), ex.marks | ey.marks});
      }
    }
  }
  return p;
}

// Kosaraju's algorithm (iterative); then a component is accepting if its internal edges carry
// every mark.
bool has_accepting_cycle(const Graph& g) {
  const int n = static_cast<int>(g.out.size());
  std::vector<int> order;
  std::vector<bool> visited(n, false);
  for (int root = 0; root < n; ++root) {
    if (visited[root]) continue;
    std::vector<std::pair<int, size_t>> stack = {{root, 0}};
    visited[root] = true;
    while (!stack.empty()) {
      auto& [s, i] = stack.back();
      if (i < g.out[s].size()) {
        const int t = g.out[s][i++].target;
        if (!visited[t]) {
          visited[t] = true;
          stack.emplace_back(t, 0);
        }
      } else {
        order.push_back(s);
        stack.pop_back();
      }
    }
  }
  std::vector<std::vector<int>> reverse(n);
  for (int s = 0; s < n; ++s)
    for (const Edge& e : g.out[s]) reverse[e.target].push_back(s);
  std::vector<int> component(n, -1);
  int count = 0;
  for (auto it = order.rbegin(); it != order.rend(); ++it) {
    if (component[*it] >= 0) continue;
    std::vector<int> stack = {*it};
    component[*it] = count;
    while (!stack.empty()) {
      const int s = stack.back();
      stack.pop_back();
      for (int t : reverse[s])
        if (component[t] < 0) {
          component[t] = count;
          stack.push_back(t);
        }
    }
    ++count;
  }
  std::vector<std::uint64_t> marks(count, 0);
  std::vector<bool> cyclic(count, false);
  for (int s = 0; s < n; ++s)
    for (const Edge& e : g.out[s])
      if (component[e.target] == component[s]) {
        cyclic[component[s]] = true;
        marks[component[s]] |= e.marks;
      }
  for (int c = 0; c < count; ++c)
    if (cyclic[c] && (marks[c] & g.all_marks) == g.all_marks) return true;
  return false;
}

std::vector<int> joint_index(const std::vector<std::string>& names, std::vector<std::string>& joint) {
  std::vector<int> index;
  for (const std::string& name : names) {
    auto it = std::find(joint.begin(), joint.end(), name);
    if (it == joint.end()) {
      joint.push_back(name);
      it = joint.end() - 1;
    }
    index.push_back(static_cast<int>(it - joint.begin()));
  }
  if (joint.size() > 64) throw std::invalid_argument("more than 64 joint propositions");
  return index;
}

int num_marks(const Automaton& a) { return a.state_based_acceptance ? 1 : a.num_acceptance_sets; }

}  // namespace

bool intersection_is_empty(const Automaton& a, const Automaton& b) {
  std::vector<std::string> joint;
  const std::vector<int> index_a = joint_index(a.propositions, joint);
  const std::vector<int> index_b = joint_index(b.propositions, joint);
  if (num_marks(a) + num_marks(b) > 64) throw std::invalid_argument("too many acceptance sets");
  const Graph g = product(to_graph(a, index_a, 0), to_graph(b, index_b, num_marks(a)));
  return !has_accepting_cycle(g);
}

bool accepts(const Automaton& automaton, const Lasso& word) {
  // The word as a one-run automaton over the automaton's propositions, accepting its only run.
  Automaton lasso;
  lasso.propositions = automaton.propositions;
  const int length = static_cast<int>(word.prefix.size() + word.cycle.size());
  lasso.out.resize(length);
  for (int i = 0; i < length; ++i) {
    const Letter& letter = i < static_cast<int>(word.prefix.size()) ? word.prefix[i] : word.cycle[i - word.prefix.size()];
    Cube cube;
    for (size_t p = 0; p < lasso.propositions.size(); ++p) {
      const PropSet bit = PropSet{1} << p;
      (letter.count(lasso.propositions[p]) ? cube.positive : cube.negative) |= bit;
    }
    const int next = i + 1 < length ? i + 1 : static_cast<int>(word.prefix.size());
    lasso.out[i].push_back(Transition{next, Guard{{cube}}, 0});
  }
  return !intersection_is_empty(automaton, lasso);
}

}  // namespace ferry::ltl::testing
