#include "ltl/automata/reduce.h"

#include <algorithm>
#include <deque>
#include <map>

#include "common/errors.h"
#include "ltl/automata/guard_algebra.h"

namespace ferry::ltl {
namespace {

std::uint32_t all_marks(const Automaton& a) {
  if (a.state_based_acceptance || a.num_acceptance_sets == 0) return 0;
  return static_cast<std::uint32_t>((std::uint64_t{1} << a.num_acceptance_sets) - 1);
}

// The frame of a quotient of `a`: its header, one state per class without edges, and class c
// accepting as its representative[c] (state-based acceptance).
Automaton quotient_frame(const Automaton& a, const std::vector<int>& representative) {
  Automaton result = a;
  result.out.assign(representative.size(), {});
  if (a.state_based_acceptance) {
    result.accepting.assign(representative.size(), false);
    for (size_t c = 0; c < representative.size(); ++c) result.accepting[c] = a.accepting[representative[c]];
  }
  return result;
}

// Copies `a` keeping the states with keep[s], renumbered breadth-first from the initial state.
// The initial state must be kept.
Automaton restrict_to(const Automaton& a, const std::vector<bool>& keep) {
  Automaton result = a;
  result.out.clear();
  result.accepting.clear();
  std::vector<int> renumbered(static_cast<size_t>(a.num_states()), -1);
  std::vector<int> order;
  std::deque<int> queue = {a.initial_state};
  renumbered[a.initial_state] = 0;
  order.push_back(a.initial_state);
  while (!queue.empty()) {
    const int s = queue.front();
    queue.pop_front();
    for (const Transition& e : a.out[s]) {
      if (!keep[e.target] || renumbered[e.target] >= 0) continue;
      renumbered[e.target] = static_cast<int>(order.size());
      order.push_back(e.target);
      queue.push_back(e.target);
    }
  }
  for (int s : order) {
    std::vector<Transition> edges;
    for (const Transition& e : a.out[s])
      if (keep[e.target]) edges.push_back(Transition{renumbered[e.target], e.guard, e.marks});
    result.out.push_back(std::move(edges));
    if (a.state_based_acceptance) result.accepting.push_back(a.accepting[s]);
  }
  result.initial_state = 0;
  return result;
}

Automaton empty_language(const Automaton& a) {
  Automaton result = a;
  result.out.assign(1, {});
  result.initial_state = 0;
  result.accepting.assign(a.state_based_acceptance ? 1 : 0, false);
  return result;
}

// Which of 64 fixed valuations the guard matches: equivalent guards have equal fingerprints.
std::uint64_t guard_fingerprint(const Guard& guard) {
  std::uint64_t fingerprint = 0;
  std::uint64_t valuation = 0x9E3779B97F4A7C15ULL;
  for (int bit = 0; bit < 64; ++bit) {
    valuation = valuation * 6364136223846793005ULL + 1442695040888963407ULL;  // Knuth's MMIX LCG
    if (guard.matches(valuation)) fingerprint |= std::uint64_t{1} << bit;
  }
  return fingerprint;
}

}  // namespace

SccDecomposition strongly_connected_components(const Automaton& a) {
  // Iterative Tarjan: an explicit stack of (state, next edge index) replaces recursion, so deep
  // automata cannot overflow the call stack.
  const int n = a.num_states();
  SccDecomposition result;
  result.component.assign(static_cast<size_t>(n), -1);
  std::vector<int> index(static_cast<size_t>(n), -1), low(static_cast<size_t>(n), 0);
  std::vector<bool> on_stack(static_cast<size_t>(n), false);
  std::vector<int> stack;
  std::vector<std::pair<int, size_t>> call;
  int counter = 0;
  if (n == 0) return result;
  call.emplace_back(a.initial_state, 0);
  index[a.initial_state] = low[a.initial_state] = counter++;
  stack.push_back(a.initial_state);
  on_stack[a.initial_state] = true;
  while (!call.empty()) {
    auto& [s, next_edge] = call.back();
    if (next_edge < a.out[s].size()) {
      const int t = a.out[s][next_edge++].target;
      if (index[t] < 0) {
        index[t] = low[t] = counter++;
        stack.push_back(t);
        on_stack[t] = true;
        call.emplace_back(t, 0);
      } else if (on_stack[t]) {
        low[s] = std::min(low[s], index[t]);
      }
      continue;
    }
    const int finished = s;
    call.pop_back();
    if (!call.empty()) low[call.back().first] = std::min(low[call.back().first], low[finished]);
    if (low[finished] == index[finished]) {
      int member;
      do {
        member = stack.back();
        stack.pop_back();
        on_stack[member] = false;
        result.component[member] = result.count;
      } while (member != finished);
      ++result.count;
    }
  }
  return result;
}

std::vector<bool> accepting_components(const Automaton& a, const SccDecomposition& scc) {
  std::vector<std::uint32_t> seen_marks(static_cast<size_t>(scc.count), 0);
  std::vector<bool> has_cycle(static_cast<size_t>(scc.count), false);
  std::vector<bool> has_accepting_state(static_cast<size_t>(scc.count), false);
  for (int s = 0; s < a.num_states(); ++s) {
    const int c = scc.component[s];
    if (c < 0) continue;
    if (a.state_based_acceptance && a.accepting[s]) has_accepting_state[c] = true;
    for (const Transition& e : a.out[s]) {
      if (scc.component[e.target] != c || e.guard.cubes.empty()) continue;
      has_cycle[c] = true;
      seen_marks[c] |= e.marks;
    }
  }
  std::vector<bool> accepting(static_cast<size_t>(scc.count), false);
  for (int c = 0; c < scc.count; ++c) {
    accepting[c] = has_cycle[c] && (a.state_based_acceptance
                                        ? has_accepting_state[c]
                                        : (seen_marks[c] & all_marks(a)) == all_marks(a));
  }
  return accepting;
}

Automaton remove_useless_states(const Automaton& a) {
  const SccDecomposition scc = strongly_connected_components(a);
  const std::vector<bool> accepting = accepting_components(a, scc);
  // Tarjan closes successors first: component numbers decrease along edges, so one pass in
  // increasing order sees every successor component before its predecessors.
  std::vector<std::vector<int>> members(static_cast<size_t>(scc.count));
  for (int s = 0; s < a.num_states(); ++s)
    if (scc.component[s] >= 0) members[scc.component[s]].push_back(s);
  std::vector<bool> useful_component(static_cast<size_t>(scc.count), false);
  for (int c = 0; c < scc.count; ++c) {
    bool useful = accepting[c];
    for (int s : members[c])
      for (const Transition& e : a.out[s])
        if (!e.guard.cubes.empty() && useful_component[scc.component[e.target]]) useful = true;
    useful_component[c] = useful;
  }
  std::vector<bool> keep(static_cast<size_t>(a.num_states()), false);
  for (int s = 0; s < a.num_states(); ++s)
    keep[s] = scc.component[s] >= 0 && useful_component[scc.component[s]];
  if (a.num_states() == 0 || !keep[a.initial_state]) return empty_language(a);
  return restrict_to(a, keep);
}

Automaton remove_redundant_acceptance_sets(const Automaton& a) {
  if (a.state_based_acceptance || a.num_acceptance_sets == 0) return a;
  const SccDecomposition scc = strongly_connected_components(a);
  // The mark sets of the edges that lie on cycles: only those decide acceptance.
  std::vector<std::uint32_t> cycle_marks;
  for (int s = 0; s < a.num_states(); ++s)
    for (const Transition& e : a.out[s])
      if (scc.component[s] >= 0 && scc.component[s] == scc.component[e.target]) cycle_marks.push_back(e.marks);
  // Set j is redundant when it is on every cycle edge, or when some other kept set k is never on a
  // cycle edge without j: a run seeing k infinitely often then sees j infinitely often too.
  std::uint32_t kept = all_marks(a);
  for (int j = 0; j < a.num_acceptance_sets; ++j) {
    const std::uint32_t bit_j = 1U << j;
    bool redundant = true;
    for (std::uint32_t m : cycle_marks) redundant = redundant && (m & bit_j);
    for (int k = 0; k < a.num_acceptance_sets && !redundant; ++k) {
      const std::uint32_t bit_k = 1U << k;
      if (k == j || !(kept & bit_k)) continue;
      bool implied = true;
      for (std::uint32_t m : cycle_marks) implied = implied && (!(m & bit_k) || (m & bit_j));
      redundant = implied;
    }
    if (redundant) kept &= ~bit_j;
  }
  if (kept == all_marks(a)) return a;
  std::vector<int> new_index(static_cast<size_t>(a.num_acceptance_sets), -1);
  int count = 0;
  for (int j = 0; j < a.num_acceptance_sets; ++j)
    if (kept >> j & 1U) new_index[j] = count++;
  Automaton result = a;
  result.num_acceptance_sets = count;
  for (auto& edges : result.out)
    for (Transition& e : edges) {
      std::uint32_t marks = 0;
      for (int j = 0; j < a.num_acceptance_sets; ++j)
        if ((e.marks >> j & 1U) && new_index[j] >= 0) marks |= 1U << new_index[j];
      e.marks = marks;
    }
  return result;
}

Automaton share_acceptance_sets(const Automaton& a) {
  if (a.state_based_acceptance || a.num_acceptance_sets <= 1) return a;
  const SccDecomposition scc = strongly_connected_components(a);
  const auto on_cycle = [&](int s, const Transition& e) {
    return scc.component[s] >= 0 && scc.component[s] == scc.component[e.target];
  };
  // relevant[c]: the sets missing from some cycle edge of component c.
  std::vector<std::uint32_t> on_every_edge(static_cast<size_t>(scc.count), all_marks(a));
  for (int s = 0; s < a.num_states(); ++s)
    for (const Transition& e : a.out[s])
      if (on_cycle(s, e)) on_every_edge[scc.component[s]] &= e.marks;
  int shared = 0;
  std::vector<std::uint32_t> relevant(static_cast<size_t>(scc.count));
  for (int c = 0; c < scc.count; ++c) {
    relevant[c] = all_marks(a) & ~on_every_edge[c];
    int count = 0;
    for (std::uint32_t m = relevant[c]; m != 0; m &= m - 1) ++count;
    shared = std::max(shared, count);
  }
  if (shared >= a.num_acceptance_sets) return a;
  // Component c maps its relevant sets, in order, to 0, 1, …; the shared sets it has no relevant
  // set for are on all its cycle edges.
  Automaton result = a;
  result.num_acceptance_sets = shared;
  const std::uint32_t all_shared = shared == 0 ? 0 : static_cast<std::uint32_t>((std::uint64_t{1} << shared) - 1);
  for (int s = 0; s < a.num_states(); ++s) {
    for (Transition& e : result.out[s]) {
      if (!on_cycle(s, e)) {
        e.marks = 0;
        continue;
      }
      std::uint32_t marks = all_shared;
      int index = 0;
      for (int k = 0; k < a.num_acceptance_sets; ++k) {
        if (!(relevant[scc.component[s]] >> k & 1U)) continue;
        if (!(e.marks >> k & 1U)) marks &= ~(1U << index);
        ++index;
      }
      e.marks = marks;
    }
  }
  return result;
}

Automaton simplify_edges(const Automaton& a) {
  const SccDecomposition scc = strongly_connected_components(a);
  Automaton result = a;
  for (int s = 0; s < a.num_states(); ++s) {
    std::map<std::pair<int, std::uint32_t>, Guard> merged;
    for (const Transition& e : a.out[s]) {
      if (e.guard.cubes.empty()) continue;
      // (Marks on the cycles of components that cannot accept do not matter either, but clearing
      // them would weaken those edges as simulating edges: measured, it made some automata larger.)
      const bool on_cycle = scc.component[s] >= 0 && scc.component[s] == scc.component[e.target];
      const std::uint32_t marks = on_cycle ? e.marks : 0;
      Guard& guard = merged[{e.target, marks}];
      guard = disjoin(guard, e.guard);
    }
    std::vector<Transition> edges;
    for (auto& [key, guard] : merged) edges.push_back(Transition{key.first, guard, key.second});
    // Where an edge with a superset of the marks goes to the same target, a run never needs the
    // poorer edge: remove those letters from it (this also makes G F a deterministic).
    std::vector<Transition> kept;
    for (size_t i = 0; i < edges.size(); ++i) {
      Guard guard = edges[i].guard;
      for (size_t j = 0; j < edges.size() && !guard.cubes.empty(); ++j) {
        // Distinct (target, marks) after merging, so j ≠ i has different marks.
        if (i == j || edges[j].target != edges[i].target) continue;
        if ((edges[i].marks & ~edges[j].marks) != 0) continue;
        if (implies(guard, edges[j].guard)) {
          guard = Guard::never();
        } else if (intersects(guard, edges[j].guard)) {
          guard = subtract(guard, edges[j].guard);
        }
      }
      if (!guard.cubes.empty()) kept.push_back(Transition{edges[i].target, guard, edges[i].marks});
    }
    result.out[s] = std::move(kept);
  }
  return result;
}

Automaton merge_bisimilar_states(const Automaton& a) {
  const int n = a.num_states();
  if (n == 0) return a;
  std::vector<int> class_of(static_cast<size_t>(n), 0);
  if (a.state_based_acceptance)
    for (int s = 0; s < n; ++s) class_of[s] = a.accepting[s] ? 1 : 0;
  // signature[s]: (marks, class of target) → guard, plus the current class of s.
  using Signature = std::map<std::pair<std::uint32_t, int>, Guard>;
  auto signature_of = [&](int s) {
    Signature signature;
    for (const Transition& e : a.out[s]) {
      Guard& guard = signature[{e.marks, class_of[e.target]}];
      guard = disjoin(guard, e.guard);
    }
    return signature;
  };
  auto same = [](const Signature& x, const Signature& y) {
    if (x.size() != y.size()) return false;
    for (auto ix = x.begin(), iy = y.begin(); ix != x.end(); ++ix, ++iy)
      if (ix->first != iy->first || !equivalent(ix->second, iy->second)) return false;
    return true;
  };
  int num_classes = 0;
  std::vector<Signature> class_signature;
  while (true) {
    std::vector<Signature> signatures(static_cast<size_t>(n));
    for (int s = 0; s < n; ++s) signatures[s] = signature_of(s);
    std::vector<int> refined(static_cast<size_t>(n), -1);
    std::vector<int> representative;
    // Candidates are looked up by a fingerprint that equivalent signatures share, so that only
    // states of one bucket are compared exactly (linear scans made 4096 states take a minute).
    std::map<std::vector<std::uint64_t>, std::vector<int>> buckets;
    for (int s = 0; s < n; ++s) {
      std::vector<std::uint64_t> key = {static_cast<std::uint64_t>(class_of[s])};
      for (const auto& [marks_and_class, guard] : signatures[s]) {
        key.push_back(marks_and_class.first);
        key.push_back(static_cast<std::uint64_t>(marks_and_class.second));
        key.push_back(guard_fingerprint(guard));
      }
      std::vector<int>& candidates = buckets[key];
      for (size_t k = 0; k < candidates.size() && refined[s] < 0; ++k) {
        const int c = candidates[k];
        if (same(signatures[representative[c]], signatures[s])) refined[s] = c;
      }
      if (refined[s] < 0) {
        candidates.push_back(static_cast<int>(representative.size()));
        refined[s] = static_cast<int>(representative.size());
        representative.push_back(s);
      }
    }
    const bool stable = static_cast<int>(representative.size()) == num_classes;
    num_classes = static_cast<int>(representative.size());
    class_of = std::move(refined);
    if (stable) {
      class_signature.clear();
      for (int r : representative) class_signature.push_back(signature_of(r));
      Automaton result = quotient_frame(a, representative);
      for (int c = 0; c < num_classes; ++c)
        for (auto& [key, guard] : class_signature[c])
          result.out[c].push_back(Transition{key.second, guard, key.first});
      result.initial_state = class_of[a.initial_state];
      return result;
    }
  }
}

namespace {
// The same language with the free marks chosen (see FreeMarks): transient edges in all acceptance
// sets or in none, and, for kNone, edges in components without an accepting cycle in none.
Automaton with_free_marks(const Automaton& a, FreeMarks free_marks) {
  const SccDecomposition scc = strongly_connected_components(a);
  const std::uint32_t marks = free_marks == FreeMarks::kAll ? all_marks(a) : 0;
  const std::vector<bool> accepting = accepting_components(a, scc);
  Automaton result = a;
  for (int s = 0; s < a.num_states(); ++s)
    for (Transition& e : result.out[s])
      if (scc.component[s] < 0 || scc.component[s] != scc.component[e.target]) {
        e.marks = marks;
      } else if (free_marks == FreeMarks::kNone && !accepting[scc.component[s]]) {
        e.marks = 0;
      }
  return result;
}
}  // namespace

namespace {
// Whether the two choices of FreeMarks differ: some edge on no cycle or in a component
// without an accepting cycle, and some set to mark it with (a state-based automaton has none).
bool has_edges_with_free_marks(const Automaton& a) {
  if (all_marks(a) == 0) return false;
  const SccDecomposition scc = strongly_connected_components(a);
  const std::vector<bool> accepting = accepting_components(a, scc);
  for (int s = 0; s < a.num_states(); ++s)
    for (const Transition& e : a.out[s])
      if (scc.component[s] < 0 || scc.component[s] != scc.component[e.target] || !accepting[scc.component[s]])
        return true;
  return false;
}

// The greatest relation R within `relation` such that R[p][q] implies: every edge p -(g, M)-> p'
// of `edges` is covered, letter by letter, by edges q -(h, N)-> q' with M ⊆ N and R[p'][q'].
// Forward edges give direct simulation; reversed edges (from target to source) reverse simulation.
std::vector<std::vector<bool>> greatest_simulation(const std::vector<std::vector<Transition>>& edges,
                                                   std::vector<std::vector<bool>> relation) {
  const int n = static_cast<int>(edges.size());
  auto covered = [&](int p, size_t edge, int q) {
    const Transition& e = edges[p][edge];
    Guard cover;
    for (const Transition& f : edges[q])
      if ((e.marks & ~f.marks) == 0 && relation[e.target][f.target])  // implies() needs no simplified DNF
        cover.cubes.insert(cover.cubes.end(), f.guard.cubes.begin(), f.guard.cubes.end());
    return implies(e.guard, cover);
  };
  // Greatest fixpoint: remove pairs until stable.
  for (bool changed = true; changed;) {
    changed = false;
    for (int p = 0; p < n; ++p)
      for (int q = 0; q < n; ++q) {
        if (p == q || !relation[p][q]) continue;
        for (size_t edge = 0; edge < edges[p].size() && relation[p][q]; ++edge)
          if (!covered(p, edge, q)) {
            relation[p][q] = false;
            changed = true;
          }
      }
  }
  return relation;
}

// relation[p][q]: q may stand for p as far as state-based acceptance goes.
std::vector<std::vector<bool>> acceptance_compatible_pairs(const Automaton& a) {
  const int n = a.num_states();
  std::vector<std::vector<bool>> relation(static_cast<size_t>(n), std::vector<bool>(static_cast<size_t>(n), true));
  if (a.state_based_acceptance)
    for (int p = 0; p < n; ++p)
      for (int q = 0; q < n; ++q) relation[p][q] = !a.accepting[p] || a.accepting[q];
  return relation;
}

// Merges the states of each class of class_of (0 … classes-1), with every member's edges retargeted
// to classes and merged per (target, marks); representative[c] gives class c's acceptance.
Automaton quotient(const Automaton& a, const std::vector<int>& class_of, const std::vector<int>& representative) {
  const int classes = static_cast<int>(representative.size());
  std::vector<std::map<std::pair<int, std::uint32_t>, Guard>> edges(static_cast<size_t>(classes));
  for (int s = 0; s < a.num_states(); ++s)
    for (const Transition& e : a.out[s]) {
      Guard& guard = edges[class_of[s]][{class_of[e.target], e.marks}];
      guard = disjoin(guard, e.guard);
    }
  Automaton result = quotient_frame(a, representative);
  for (int c = 0; c < classes; ++c)
    for (const auto& [key, guard] : edges[c]) result.out[c].push_back(Transition{key.first, guard, key.second});
  result.initial_state = class_of[a.initial_state];
  return result;
}

// Classes of states related both ways by `relation` (the first member names its class).
std::pair<std::vector<int>, std::vector<int>> mutual_classes(const std::vector<std::vector<bool>>& relation) {
  const int n = static_cast<int>(relation.size());
  std::vector<int> class_of(static_cast<size_t>(n), -1);
  std::vector<int> representative;
  for (int s = 0; s < n; ++s) {
    for (size_t c = 0; c < representative.size() && class_of[s] < 0; ++c) {
      const int r = representative[c];
      if (relation[s][r] && relation[r][s]) class_of[s] = static_cast<int>(c);
    }
    if (class_of[s] < 0) {
      class_of[s] = static_cast<int>(representative.size());
      representative.push_back(s);
    }
  }
  return {class_of, representative};
}
}  // namespace

std::vector<std::vector<bool>> direct_simulation(const Automaton& automaton) {
  const Automaton a = with_free_marks(automaton, FreeMarks::kAll);
  return greatest_simulation(a.out, acceptance_compatible_pairs(a));
}

std::vector<std::vector<bool>> reverse_simulation(const Automaton& automaton) {
  const Automaton a = with_free_marks(automaton, FreeMarks::kAll);
  const int n = a.num_states();
  std::vector<std::vector<Transition>> incoming(static_cast<size_t>(n));
  for (int s = 0; s < n; ++s)
    for (const Transition& e : a.out[s]) incoming[e.target].push_back(Transition{s, e.guard, e.marks});
  std::vector<std::vector<bool>> relation = acceptance_compatible_pairs(a);
  // A run starts only in the initial state: nothing else stands for it.
  for (int q = 0; q < n; ++q) relation[a.initial_state][q] = q == a.initial_state;
  return greatest_simulation(incoming, std::move(relation));
}

Automaton reduce_by_reverse_simulation(const Automaton& automaton) {
  const int n = automaton.num_states();
  if (n == 0 || n > kMaxSimulationStates) return automaton;
  // As in reduce_by_simulation, the quotient keeps the marks the relation was computed with.
  const Automaton a = with_free_marks(automaton, FreeMarks::kAll);
  const auto [class_of, representative] = mutual_classes(reverse_simulation(a));
  if (static_cast<int>(representative.size()) == n) return automaton;
  return quotient(a, class_of, representative);
}

Automaton merge_transient_states(const Automaton& a) {
  const int n = a.num_states();
  const SccDecomposition scc = strongly_connected_components(a);
  std::vector<int> component_size(static_cast<size_t>(scc.count), 0);
  for (int s = 0; s < n; ++s)
    if (scc.component[s] >= 0) ++component_size[scc.component[s]];
  auto on_cycle = [&](int s) {
    if (scc.component[s] < 0) return false;
    if (component_size[scc.component[s]] > 1) return true;
    for (const Transition& e : a.out[s])
      if (e.target == s && !e.guard.cubes.empty()) return true;
    return false;
  };
  // Per state: target → the letters it reads toward that target, whatever the marks.
  std::vector<std::map<int, Guard>> letters_to(static_cast<size_t>(n));
  std::map<std::vector<std::uint64_t>, std::vector<int>> cyclic_by_fingerprint;
  auto fingerprint = [&](int s) {
    std::vector<std::uint64_t> key;
    for (const auto& [target, guard] : letters_to[s]) {
      key.push_back(static_cast<std::uint64_t>(target));
      key.push_back(guard_fingerprint(guard));
    }
    return key;
  };
  for (int s = 0; s < n; ++s) {
    for (const Transition& e : a.out[s]) {
      if (e.guard.cubes.empty()) continue;
      Guard& guard = letters_to[s][e.target];
      guard = disjoin(guard, e.guard);
    }
    if (on_cycle(s)) cyclic_by_fingerprint[fingerprint(s)].push_back(s);
  }
  auto same_letters = [&](int s, int t) {
    if (letters_to[s].size() != letters_to[t].size()) return false;
    for (auto is = letters_to[s].begin(), it = letters_to[t].begin(); is != letters_to[s].end(); ++is, ++it)
      if (is->first != it->first || !equivalent(is->second, it->second)) return false;
    return true;
  };
  std::vector<int> redirect(static_cast<size_t>(n));
  bool changed = false;
  for (int s = 0; s < n; ++s) {
    redirect[s] = s;
    if (scc.component[s] < 0 || on_cycle(s)) continue;
    const auto found = cyclic_by_fingerprint.find(fingerprint(s));
    if (found == cyclic_by_fingerprint.end()) continue;
    for (int t : found->second)
      if (same_letters(s, t)) {
        redirect[s] = t;
        changed = true;
        break;
      }
  }
  if (!changed) return a;
  Automaton result = a;
  for (auto& edges : result.out)
    for (Transition& e : edges) e.target = redirect[e.target];
  result.initial_state = redirect[a.initial_state];
  return remove_useless_states(result);
}

Automaton reduce_by_simulation(const Automaton& automaton, FreeMarks free_marks) {
  const int n = automaton.num_states();
  if (n == 0 || n > kMaxSimulationStates) return automaton;
  // The quotient keeps the marks the simulation was computed with (merging states can put a
  // transient edge on a cycle); simplify_edges clears those of edges still transient afterwards.
  const Automaton a = with_free_marks(automaton, free_marks);
  const std::vector<std::vector<bool>> simulates = greatest_simulation(a.out, acceptance_compatible_pairs(a));
  // Quotient: states that simulate each other are one class.
  // (Named references, not a structured binding: C++17 lambdas cannot capture those.)
  const std::pair<std::vector<int>, std::vector<int>> classes = mutual_classes(simulates);
  const std::vector<int>& representative = classes.second;
  Automaton result = quotient(a, classes.first, representative);
  // Pruning little brothers: letters of an edge that another edge of the same state reads too,
  // with at least its marks and a target that strictly simulates its target (or the same target
  // with strictly more marks), are never needed (direct simulation; Somenzi & Bloem 2000,
  // Bustan & Grumberg 2003). Strictness makes "dominated by" a strict order, so all of them can go
  // at once: a dominating edge is itself dominated only by edges that dominate the first.
  auto class_simulates = [&](int c, int d) { return simulates[representative[c]][representative[d]]; };
  for (std::vector<Transition>& edges : result.out) {
    std::vector<Transition> kept_edges;
    for (const Transition& e : edges) {
      Guard kept = e.guard;
      for (const Transition& other : edges) {
        if (kept.cubes.empty()) break;
        if (&other == &e || (e.marks & ~other.marks) != 0 || !class_simulates(e.target, other.target)) continue;
        kept = subtract(kept, other.guard);
      }
      if (!kept.cubes.empty()) kept_edges.push_back(Transition{e.target, simplify_guard(kept), e.marks});
    }
    edges = std::move(kept_edges);
  }
  return result;
}

bool smaller(const Automaton& a, const Automaton& b) {
  return a.num_states() != b.num_states() ? a.num_states() < b.num_states()
                                          : a.num_edges() < b.num_edges();
}

Automaton reduce(const Automaton& automaton) {
  Automaton a = automaton;
  for (int round = 0; round < 8; ++round) {
    const int states = a.num_states(), edges = a.num_edges();
    a = remove_useless_states(simplify_edges(a));
    a = merge_bisimilar_states(a);
    // Free marks set simulate more, cleared they are dominated and pruned more: neither result is
    // always the smaller (measured for transient edges: applying both in turn made 12 of the 999
    // randltl automata larger, keeping the smaller 4), so both are computed and the smaller kept.
    Automaton marked = remove_useless_states(reduce_by_simulation(a, FreeMarks::kAll));  // renumbers breadth-first
    if (has_edges_with_free_marks(a)) {
      Automaton unmarked = remove_useless_states(reduce_by_simulation(a, FreeMarks::kNone));
      if (smaller(unmarked, marked)) marked = std::move(unmarked);
    }
    a = std::move(marked);
    a = remove_useless_states(reduce_by_reverse_simulation(a));
    a = merge_transient_states(a);
    if (a.num_states() == states && a.num_edges() == edges) break;
  }
  return a;
}

}  // namespace ferry::ltl
