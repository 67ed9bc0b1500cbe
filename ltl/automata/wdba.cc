#include "ltl/automata/wdba.h"

#include <algorithm>
#include <deque>
#include <map>

#include "common/errors.h"
#include "ltl/automata/guard_algebra.h"
#include "ltl/automata/reduce.h"

namespace ferry::ltl {
namespace {

// Syntactic safety (universal = true) or guarantee (false) formulas in NNF.
bool in_class(const FormulaPtr& f, bool safety) {
  switch (f->op()) {
    case Op::kTrue:
    case Op::kFalse:
    case Op::kAtom:
    case Op::kNot: return true;
    case Op::kNext:
    case Op::kAnd:
    case Op::kOr:
      return std::all_of(f->children().begin(), f->children().end(),
                         [safety](const FormulaPtr& c) { return in_class(c, safety); });
    case Op::kGlobally:
    case Op::kRelease:
      return safety && std::all_of(f->children().begin(), f->children().end(),
                                   [](const FormulaPtr& c) { return in_class(c, true); });
    case Op::kFinally:
    case Op::kUntil:
      return !safety && std::all_of(f->children().begin(), f->children().end(),
                                    [](const FormulaPtr& c) { return in_class(c, false); });
    default: return false;
  }
}

// The propositions the guards mention, as bit indices.
std::vector<int> guard_propositions(const Automaton& a) {
  PropSet used = 0;
  for (const auto& edges : a.out)
    for (const Transition& e : edges)
      for (const Cube& cube : e.guard.cubes) used |= cube.positive | cube.negative;
  std::vector<int> bits;
  for (int i = 0; i < kMaxPropositions; ++i)
    if (used >> i & 1U) bits.push_back(i);
  return bits;
}

using StateSet = std::vector<int>;  // sorted

// The deterministic automaton of subsets, with an explicit successor per letter (-1: the empty
// set, left out).
struct Powerset {
  std::vector<StateSet> subsets;
  std::vector<std::vector<int>> successor;  // [subset][letter]
  std::vector<PropSet> letters;             // letter index → valuation
};

std::optional<Powerset> powerset(const Automaton& a, const std::vector<int>& bits, int max_states) {
  Powerset result;
  const size_t num_letters = size_t{1} << bits.size();
  for (size_t l = 0; l < num_letters; ++l) {
    PropSet valuation = 0;
    for (size_t i = 0; i < bits.size(); ++i)
      if (l >> i & 1U) valuation |= PropSet{1} << bits[i];
    result.letters.push_back(valuation);
  }
  std::map<StateSet, int> index;
  std::deque<int> to_expand;
  auto state_for = [&](StateSet set) {
    auto [it, inserted] = index.emplace(set, static_cast<int>(result.subsets.size()));
    if (inserted) {
      result.subsets.push_back(std::move(set));
      result.successor.emplace_back();
      to_expand.push_back(it->second);
    }
    return it->second;
  };
  state_for({a.initial_state});
  while (!to_expand.empty()) {
    if (static_cast<int>(result.subsets.size()) > max_states) return std::nullopt;
    const int s = to_expand.front();
    to_expand.pop_front();
    for (PropSet valuation : result.letters) {
      StateSet next;
      for (int q : result.subsets[s])
        for (const Transition& e : a.out[q])
          if (e.guard.matches(valuation)) next.push_back(e.target);
      std::sort(next.begin(), next.end());
      next.erase(std::unique(next.begin(), next.end()), next.end());
      const int target = next.empty() ? -1 : state_for(std::move(next));
      result.successor[s].push_back(target);
    }
  }
  return result;
}

// The states of a product automaton, numbered by the pairs of states they stand for in the order
// they are found; a new pair adds a state (without edges) to the product.
struct PairNumbering {
  explicit PairNumbering(Automaton& numbered) : product(numbered) {}
  int state_for(int p, int q) {
    auto [it, inserted] = id.emplace(std::make_pair(p, q), static_cast<int>(pair_of.size()));
    if (inserted) {
      pair_of.emplace_back(p, q);
      product.out.emplace_back();
    }
    return it->second;
  }
  Automaton& product;
  std::map<std::pair<int, int>, int> id;
  std::vector<std::pair<int, int>> pair_of;
};

// accepting[c] for each component c of the powerset: some word looping forever in c is accepted
// by `a` (Dax et al.'s acceptance of a component). One product of the powerset with `a`, states
// (subset S, state q ∈ S): a component is accepting iff a product component with an accepting
// cycle projects into it.
std::vector<bool> accepting_subset_components(const Automaton& a, const Powerset& p,
                                              const SccDecomposition& subset_scc) {
  Automaton product;
  product.num_acceptance_sets = a.num_acceptance_sets;
  PairNumbering numbering(product);
  const auto& pair_of = numbering.pair_of;
  const auto state_for = [&](int subset, int q) { return numbering.state_for(subset, q); };
  state_for(0, a.initial_state);
  for (size_t i = 0; i < pair_of.size(); ++i) {
    const auto [subset, q] = pair_of[i];
    std::map<std::pair<int, std::uint32_t>, bool> edges;  // (target, marks), deduplicated
    for (size_t l = 0; l < p.letters.size(); ++l) {
      const int next = p.successor[subset][l];
      if (next < 0) continue;
      for (const Transition& e : a.out[q])
        if (e.guard.matches(p.letters[l])) edges[{state_for(next, e.target), e.marks}] = true;
    }
    for (const auto& [edge, unused] : edges)
      product.out[i].push_back(Transition{edge.first, Guard::always(), edge.second});
  }
  const SccDecomposition scc = strongly_connected_components(product);
  const std::vector<bool> accepting = accepting_components(product, scc);
  std::vector<bool> result(static_cast<size_t>(subset_scc.count), false);
  for (size_t i = 0; i < pair_of.size(); ++i)
    if (accepting[scc.component[i]]) result[subset_scc.component[pair_of[i].first]] = true;
  return result;
}

}  // namespace

bool is_syntactic_obligation(const FormulaPtr& f) {
  if (in_class(f, true) || in_class(f, false)) return true;
  switch (f->op()) {
    case Op::kNext:
    case Op::kAnd:
    case Op::kOr:
      return std::all_of(f->children().begin(), f->children().end(), is_syntactic_obligation);
    default: return false;
  }
}

std::optional<Automaton> minimize_obligation(const Automaton& a, const WdbaLimits& limits) {
  FERRY_CHECK(!a.state_based_acceptance);
  const std::vector<int> bits = guard_propositions(a);
  if (static_cast<int>(bits.size()) > limits.max_propositions || a.num_states() > limits.max_input_states)
    return std::nullopt;
  const std::optional<Powerset> p = powerset(a, bits, limits.max_powerset_states);
  if (!p) return std::nullopt;
  const int n = static_cast<int>(p->subsets.size());
  // The powerset as an automaton, for its SCCs.
  Automaton graph;
  graph.out.assign(static_cast<size_t>(n), {});
  for (int s = 0; s < n; ++s)
    for (int target : p->successor[s])
      if (target >= 0) graph.out[s].push_back(Transition{target, Guard::always(), 0});
  const SccDecomposition scc = strongly_connected_components(graph);
  std::vector<std::vector<int>> members(static_cast<size_t>(scc.count));
  for (int s = 0; s < n; ++s) members[scc.component[s]].push_back(s);
  // Löding's normalization (FSTTCS 2001): colors that never increase along edges, even exactly on
  // accepting components. A component without a cycle is visited at most once by a run, so its
  // color is free: it takes the least color of its successors, which lets it merge with them below.
  // Components are numbered successors first.
  const std::vector<bool> accepting = accepting_subset_components(a, *p, scc);
  const int top = 2 * scc.count + 2;
  std::vector<int> color(static_cast<size_t>(scc.count), top);
  for (int c = 0; c < scc.count; ++c) {
    bool cyclic = false;
    int least = top;
    for (int s : members[c])
      for (int target : p->successor[s]) {
        if (target < 0) continue;
        if (scc.component[target] == c) {
          cyclic = true;
        } else {
          least = std::min(least, color[scc.component[target]]);
        }
      }
    if (!cyclic) {
      color[c] = least;
    } else {
      color[c] = least % 2 == (accepting[c] ? 0 : 1) ? least : least - 1;
    }
  }
  std::vector<bool> final(static_cast<size_t>(scc.count));
  for (int c = 0; c < scc.count; ++c) final[c] = color[c] % 2 == 0;
  // Moore's partition refinement: states with the same finality whose successors, letter by
  // letter, lie in the same classes accept the same words (a weak automaton accepts iff its run
  // ends among final states).
  std::vector<int> class_of(static_cast<size_t>(n));
  for (int s = 0; s < n; ++s) class_of[s] = final[scc.component[s]] ? 1 : 0;
  for (int previous = -1;;) {
    std::map<std::vector<int>, int> classes;
    std::vector<int> refined(static_cast<size_t>(n));
    for (int s = 0; s < n; ++s) {
      std::vector<int> signature = {class_of[s]};
      for (int target : p->successor[s]) signature.push_back(target < 0 ? -1 : class_of[target]);
      refined[s] = classes.emplace(signature, static_cast<int>(classes.size())).first->second;
    }
    class_of = std::move(refined);
    if (static_cast<int>(classes.size()) == previous) break;
    previous = static_cast<int>(classes.size());
  }
  const int classes = *std::max_element(class_of.begin(), class_of.end()) + 1;
  Automaton result;
  result.propositions = a.propositions;
  result.name = a.name;
  result.state_based_acceptance = true;
  result.num_acceptance_sets = 1;
  result.out.assign(static_cast<size_t>(classes), {});
  result.accepting.assign(static_cast<size_t>(classes), false);
  std::vector<bool> built(static_cast<size_t>(classes), false);
  for (int s = 0; s < n; ++s) {
    const int c = class_of[s];
    if (built[c]) continue;
    built[c] = true;
    result.accepting[c] = final[scc.component[s]];
    std::map<int, Guard> by_target;
    for (size_t l = 0; l < p->letters.size(); ++l) {
      const int target = p->successor[s][l];
      if (target < 0) continue;
      Cube letter;
      for (int bit : bits)
        (p->letters[l] >> bit & 1U ? letter.positive : letter.negative) |= PropSet{1} << bit;
      by_target[class_of[target]].cubes.push_back(letter);
    }
    for (auto& [target, guard] : by_target)
      result.out[c].push_back(Transition{target, simplify_guard(std::move(guard)), 0});
  }
  result.initial_state = class_of[0];
  return remove_useless_states(result);
}

bool intersection_is_empty(const Automaton& a, const Automaton& b) {
  FERRY_CHECK(a.propositions == b.propositions);
  // Each factor's acceptance as edge marks: a state-based automaton marks the edges leaving its
  // accepting states. The product's marks are a's sets followed by b's.
  const auto sets = [](const Automaton& x) { return x.state_based_acceptance ? 1 : x.num_acceptance_sets; };
  const auto marks = [](const Automaton& x, int state, const Transition& e) {
    return x.state_based_acceptance ? (x.accepting[state] ? 1U : 0U) : e.marks;
  };
  FERRY_CHECK(sets(a) + sets(b) <= 32);
  Automaton product;
  product.propositions = a.propositions;
  product.num_acceptance_sets = sets(a) + sets(b);
  if (a.num_states() == 0 || b.num_states() == 0) return true;
  PairNumbering numbering(product);
  numbering.state_for(a.initial_state, b.initial_state);
  for (size_t i = 0; i < numbering.pair_of.size(); ++i) {
    const auto [p, q] = numbering.pair_of[i];
    for (const Transition& e : a.out[p])
      for (const Transition& f : b.out[q]) {
        if (!intersects(e.guard, f.guard)) continue;
        const int target = numbering.state_for(e.target, f.target);
        product.out[i].push_back(
            Transition{target, Guard::always(), marks(a, p, e) | marks(b, q, f) << sets(a)});
      }
  }
  const SccDecomposition scc = strongly_connected_components(product);
  const std::vector<bool> accepting = accepting_components(product, scc);
  return std::none_of(accepting.begin(), accepting.end(), [](bool x) { return x; });
}

}  // namespace ferry::ltl
