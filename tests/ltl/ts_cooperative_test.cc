// The transition system with cooperative objects and region capacities (beyond the paper,
// docs/planning.md "Cooperative objects") against brute force: every tuple of Def. 7 (i) is
// enumerated and judged by the capacity rule read literally, every pair of states by the joint
// grasp / cooperative transport / joint release rules read literally, and the lazy TS must find the
// same reachable states and transitions; its successors must be the rounds check_round accepts.
#include <gtest/gtest.h>

#include <algorithm>
#include <deque>
#include <functional>
#include <map>
#include <set>

#include "common/errors.h"
#include "ltl/planning/internal/region_relaxation.h"
#include "ltl/planning/transition_system.h"
#include "planning_fixtures.h"

namespace ferry::ltl {
namespace {

struct Instance {
  int K, N, M;
  std::vector<int> capacity;  // per region
  std::vector<int> carriers;  // per object
  std::vector<int> initial_grasp;  // empty: nobody holds anything
};

PlanningProblem problem_of(const Instance& c) {
  PlanningProblem problem = testing::bare_problem(c.K, c.N, c.M);
  problem.region_capacity = c.capacity;
  for (int j = 0; j < c.M; ++j) problem.objects[j].carriers = c.carriers[j];
  // Agents fill the regions in order up to their capacities (bare_problem puts agent i in region i).
  int region = 0, used = 0;
  for (int i = 0; i < c.N; ++i) {
    while (used == c.capacity[region]) {
      ++region;
      used = 0;
    }
    problem.agents[i].start_region = region;
    ++used;
  }
  problem.initial_grasp = c.initial_grasp;
  return problem;
}

std::string name_of(const Instance& c) {
  std::string text = "K=" + std::to_string(c.K) + " N=" + std::to_string(c.N) + " M=" + std::to_string(c.M) + " capacity";
  for (int k : c.capacity) text += " " + std::to_string(k);
  text += " carriers";
  for (int n : c.carriers) text += " " + std::to_string(n);
  return text;
}

// The capacity rule read literally: agents per region within its capacity, one object per region,
// every object held by none or by exactly its carriers, all of them in its region.
bool is_state(const Instance& c, const DiscreteState& s, bool with_grasps) {
  for (int k = 0; k < c.K; ++k) {
    if (std::count(s.agent_region.begin(), s.agent_region.end(), k) > c.capacity[k]) return false;
    if (std::count(s.object_region.begin(), s.object_region.end(), k) > 1) return false;
  }
  if (!with_grasps) return true;
  for (int j = 0; j < c.M; ++j) {
    int holders = 0;
    for (int i = 0; i < c.N; ++i) {
      if (s.grasp[i] != j) continue;
      ++holders;
      if (s.agent_region[i] != s.object_region[j]) return false;
    }
    if (holders != 0 && holders != c.carriers[j]) return false;
  }
  return true;
}

// One round from s to t, per agent and per object group: a free agent idles, goes anywhere, or
// grasps a free object resting where it stands; the holders of one object all keep it and stand in
// one region afterwards, where the object goes (idle or transport), or all release it in place.
bool is_round(const Instance& c, const DiscreteState& s, const DiscreteState& t) {
  if (!is_state(c, t, true)) return false;
  std::vector<int> object_to = s.object_region;
  for (int j = 0; j < c.M; ++j) {
    std::vector<int> holders;
    for (int i = 0; i < c.N; ++i)
      if (s.grasp[i] == j) holders.push_back(i);
    if (holders.empty()) continue;
    const bool keep = t.grasp[holders[0]] == j;
    for (int h : holders) {
      if ((t.grasp[h] == j) != keep) return false;
      if (!keep && t.grasp[h] != -1) return false;
      if (!keep && t.agent_region[h] != s.agent_region[h]) return false;
      if (t.agent_region[h] != t.agent_region[holders[0]]) return false;
    }
    if (keep) object_to[j] = t.agent_region[holders[0]];
  }
  for (int i = 0; i < c.N; ++i) {
    if (s.grasp[i] >= 0 || t.grasp[i] < 0) continue;
    const int j = t.grasp[i];  // a grasp: in place, of an object resting here that nobody held
    if (t.agent_region[i] != s.agent_region[i] || s.object_region[j] != s.agent_region[i]) return false;
    if (std::count(s.grasp.begin(), s.grasp.end(), j) > 0) return false;
  }
  return object_to == t.object_region;
}

// Every tuple (agent regions, object regions, grasps) of Def. 7 (i).
std::vector<DiscreteState> all_tuples(const Instance& c) {
  std::vector<DiscreteState> tuples;
  const int fields = 2 * c.N + c.M;
  std::vector<int> value(fields, 0), radix(fields, c.K);
  for (int i = 0; i < c.N; ++i) radix[c.N + c.M + i] = c.M + 1;
  while (true) {
    DiscreteState s;
    s.agent_region.assign(value.begin(), value.begin() + c.N);
    s.object_region.assign(value.begin() + c.N, value.begin() + c.N + c.M);
    for (int i = 0; i < c.N; ++i) s.grasp.push_back(value[c.N + c.M + i] - 1);
    tuples.push_back(std::move(s));
    int f = 0;
    while (f < fields && ++value[f] == radix[f]) value[f++] = 0;
    if (f == fields) break;
  }
  return tuples;
}

struct BruteCounts {
  std::uint64_t occupancy = 0, consistent = 0, reachable = 0, transitions = 0;
};

BruteCounts brute_force(const Instance& c, const DiscreteState& initial) {
  BruteCounts counts;
  std::vector<DiscreteState> states;
  for (const DiscreteState& s : all_tuples(c)) {
    if (!is_state(c, s, false)) continue;
    ++counts.occupancy;
    if (is_state(c, s, true)) states.push_back(s);
  }
  counts.consistent = states.size();
  std::map<std::vector<int>, int> id;
  auto key = [](const DiscreteState& s) {
    std::vector<int> k = s.agent_region;
    k.insert(k.end(), s.object_region.begin(), s.object_region.end());
    k.insert(k.end(), s.grasp.begin(), s.grasp.end());
    return k;
  };
  for (std::size_t n = 0; n < states.size(); ++n) id[key(states[n])] = static_cast<int>(n);
  std::vector<bool> seen(states.size(), false);
  std::deque<int> queue = {id.at(key(initial))};
  seen[queue.front()] = true;
  while (!queue.empty()) {
    const int s = queue.front();
    queue.pop_front();
    ++counts.reachable;
    for (std::size_t t = 0; t < states.size(); ++t) {
      if (static_cast<int>(t) == s || !is_round(c, states[s], states[t])) continue;
      ++counts.transitions;
      if (!seen[t]) {
        seen[t] = true;
        queue.push_back(static_cast<int>(t));
      }
    }
  }
  return counts;
}

const std::vector<Instance>& instances() {
  static const std::vector<Instance> cases = {
      {2, 2, 1, {2, 1}, {2}, {}},                  // the smallest joint grasp
      {3, 2, 1, {2, 2, 1}, {2}, {}},               // a region the pair cannot enter
      {3, 3, 1, {3, 2, 1}, {2}, {}},               // a bystander and the pair
      {3, 3, 2, {2, 2, 1}, {2, 1}, {}},            // a cooperative object and a single one
      {3, 3, 1, {1, 3, 3}, {3}, {}},               // three carriers
      {4, 3, 2, {1, 1, 1, 1}, {1, 1}, {}},         // capacities 1, carriers 1: Def. 7 itself
      {3, 2, 1, {2, 1, 2}, {2}, {0, 0}},           // starting with a joint grasp
      {3, 4, 2, {2, 2, 2}, {2, 2}, {}},            // two cooperative objects
  };
  return cases;
}

TEST(TsCooperative, CountsMatchBruteForce) {
  for (const Instance& c : instances()) {
    SCOPED_TRACE(name_of(c));
    const PlanningProblem problem = problem_of(c);
    TransitionSystem ts(problem, {});
    const BruteCounts brute = brute_force(c, ts.state(ts.initial_state()));
    const TsCounts counts = ts.counts();
    EXPECT_EQ(counts.bound, state_bound(c.K, c.N, c.M));
    EXPECT_EQ(counts.occupancy, brute.occupancy);
    EXPECT_EQ(occupancy_state_count(c.capacity, c.N, c.M), brute.occupancy);
    EXPECT_EQ(counts.reachable, brute.reachable);
    EXPECT_LE(counts.reachable, brute.consistent);
    EXPECT_EQ(counts.transitions, brute.transitions);
    EXPECT_EQ(counts.self_loops, counts.reachable);
    const bool paper = std::all_of(c.capacity.begin(), c.capacity.end(), [](int k) { return k == 1; }) &&
                       std::all_of(c.carriers.begin(), c.carriers.end(), [](int n) { return n == 1; });
    if (paper) {
      EXPECT_EQ(counts.occupancy, occupancy_state_count(c.K, c.N, c.M));
      EXPECT_EQ(brute.consistent, grasp_consistent_state_count(c.K, c.N, c.M));
    }
  }
}

// Two agents with a bar that needs both, in r0 (capacity 2); r1 takes one agent: the joint actions
// by hand.
TEST(TsCooperative, TheSmallestJointGraspHasItsFourRounds) {
  const Instance c = {2, 2, 1, {2, 1}, {2}, {}};
  TransitionSystem ts(problem_of(c), {});
  // From the start (both agents and the bar in r0, free) the rounds are: idle, the joint grasp,
  // a1 to r1, a2 to r1; a lone grasp is no round.
  std::set<std::vector<int>> successors;
  for (std::uint32_t t : ts.successors(ts.initial_state())) {
    const DiscreteState s = ts.state(static_cast<int>(t));
    std::vector<int> key = s.agent_region;
    key.insert(key.end(), s.grasp.begin(), s.grasp.end());
    successors.insert(key);
  }
  const std::set<std::vector<int>> expected = {{0, 0, -1, -1}, {0, 0, 0, 0}, {1, 0, -1, -1}, {0, 1, -1, -1}};
  EXPECT_EQ(successors, expected);
  // Holding the bar, the pair cannot transport it into r1 (capacity 1): idle or release only.
  const std::optional<int> held = ts.find({{0, 0}, {0}, {0, 0}});
  ASSERT_TRUE(held.has_value());
  EXPECT_EQ(ts.successors(*held).size(), 2u);
  EXPECT_EQ(ts.holders_of_object(*held, 0), 0b11u);
  EXPECT_EQ(ts.holder_of_object(*held, 0), 0);
}

TEST(TsCooperative, SuccessorsAreTheRoundsCheckRoundAccepts) {
  for (const Instance& c : instances()) {
    SCOPED_TRACE(name_of(c));
    const PlanningProblem problem = problem_of(c);
    DiscreteNames names;
    names.regions = problem.regions;
    for (const AgentSpec& a : problem.agents) names.agents.push_back(a.name);
    for (const ObjectSpec& o : problem.objects) names.objects.push_back(o.name);
    names.region_capacity = c.capacity;
    names.object_carriers = c.carriers;
    TransitionSystem ts(problem, {});
    const int n = ts.explore_all();
    for (int s = 0; s < n; ++s) {
      const DiscreteState state = ts.state(s);
      EXPECT_EQ(check_state(names, state), "");
      std::vector<std::vector<Action>> candidates(c.N);  // per agent, valid or not
      for (int i = 0; i < c.N; ++i) {
        const int from = state.agent_region[i], held = state.grasp[i];
        candidates[i].push_back({ActionType::kIdle, i, -1, from, from});
        for (int k = 0; k < c.K; ++k) {
          if (k == from) continue;
          candidates[i].push_back({ActionType::kGoto, i, -1, from, k});
          candidates[i].push_back({ActionType::kTransport, i, held >= 0 ? held : 0, from, k});
        }
        for (int j = 0; j < c.M; ++j) candidates[i].push_back({ActionType::kGrasp, i, j, from, from});
        candidates[i].push_back({ActionType::kRelease, i, held >= 0 ? held : 0, from, from});
      }
      std::set<std::vector<int>> by_rules, enumerated;
      auto key = [](const DiscreteState& next) {
        std::vector<int> k = next.agent_region;
        k.insert(k.end(), next.object_region.begin(), next.object_region.end());
        k.insert(k.end(), next.grasp.begin(), next.grasp.end());
        return k;
      };
      Round round(c.N);
      std::function<void(int)> choose = [&](int i) {
        if (i == c.N) {
          if (!check_round(names, state, round).empty()) return;
          const DiscreteState next = apply_round(state, round);
          EXPECT_EQ(check_state(names, next), "");
          EXPECT_EQ(round_between(state, next), round);  // a state pair determines its round
          by_rules.insert(key(next));
          return;
        }
        for (const Action& a : candidates[i]) {
          round[i] = a;
          choose(i + 1);
        }
      };
      choose(0);
      for (std::uint32_t t : ts.successors(s)) enumerated.insert(key(ts.state(static_cast<int>(t))));
      EXPECT_EQ(by_rules, enumerated) << "state " << s;
    }
  }
}

TEST(TsCooperative, RoundsAreReversibleAtEqualCost) {
  // The search's per-agent lower bounds rely on it (planner.cc), joint actions included.
  for (const Instance& c : instances()) {
    SCOPED_TRACE(name_of(c));
    PlanningProblem problem = problem_of(c);
    problem.cost.manipulation = 0.25;
    TransitionSystem ts(problem, {});
    const int n = ts.explore_all();
    for (int s = 0; s < n; ++s)
      for (std::uint32_t t : ts.successors(s)) {
        const auto back = ts.successors(static_cast<int>(t));
        EXPECT_NE(std::find(back.begin(), back.end(), static_cast<std::uint32_t>(s)), back.end());
        EXPECT_EQ(ts.cost(s, static_cast<int>(t)), ts.cost(static_cast<int>(t), s));
        EXPECT_GE(ts.cost(s, static_cast<int>(t)), ts.min_transition_cost());
      }
  }
}

// The region relaxation counts a visit of a two-carrier object on two agents' walks: bringing the
// bar from r0 into r1 costs both carriers a grasp and a motion, 4 with unit costs, which is also
// the cost of the cheapest real run (joint grasp, then cooperative transport). Counted on one
// agent's walk, as for a single carrier, the bound would be 2.
TEST(TsCooperative, TheRegionRelaxationPutsACooperativeVisitOnEveryCarrier) {
  TransitionSystem ts(problem_of({3, 2, 1, {2, 2, 1}, {2}, {}}), {});
  const int n = ts.explore_all();
  std::vector<std::vector<int>> collecting(1);  // one mark: "o0 in r1"
  for (int s = 0; s < n; ++s)
    if (ts.region_of_object(s, 0) == 1) collecting[0].push_back(s);
  RegionRelaxation relaxation(ts, collecting);
  EXPECT_EQ(relaxation.unclassified_marks(), 0u);
  EXPECT_EQ(relaxation.future_cost(ts.initial_state()), 4.0);
  // From a state in which the pair holds the bar in r0, only the transport remains: 2.
  const std::optional<int> held = ts.find({{0, 0}, {0}, {0, 0}});
  ASSERT_TRUE(held.has_value());
  EXPECT_EQ(relaxation.future_cost(*held), 2.0);
}

TEST(TsCooperative, InvalidCooperativeProblemsNameTheField) {
  auto message = [](const PlanningProblem& problem) {
    try {
      TransitionSystem ts(problem, {});
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("(accepted)");
  };
  const Instance base = {3, 2, 1, {2, 1, 1}, {2}, {}};
  PlanningProblem problem = problem_of(base);
  problem.objects[0].carriers = 0;
  EXPECT_EQ(message(problem), "planning problem: objects[0].carriers must be from 1 to the number of agents (2), got 0");
  problem.objects[0].carriers = 3;
  EXPECT_EQ(message(problem), "planning problem: objects[0].carriers must be from 1 to the number of agents (2), got 3");
  problem = problem_of({3, 2, 1, {1, 1, 1}, {1}, {}});
  problem.objects[0].carriers = 2;
  EXPECT_EQ(message(problem),
            "planning problem: objects[0].carriers 2 exceeds every region's capacity (largest 1): its carriers could never stand with it");
  problem = problem_of(base);
  problem.region_capacity = {2, 0, 1};
  EXPECT_EQ(message(problem), "planning problem: region_capacity[1] must be from 1 to 64 (got 0)");
  problem.region_capacity = {2, 1};
  EXPECT_EQ(message(problem), "planning problem: region_capacity has 2 entries, expected one per region (3) or none");
  problem = problem_of(base);
  problem.initial_grasp = {0, -1};  // half of a joint grasp
  EXPECT_EQ(message(problem), "planning problem: initial_grasp: object 'o0' is held by 1 agents, it takes 2 carriers (all of them or none)");
  problem = problem_of(base);
  problem.agents[1].start_region = 1;
  problem.agents[0].start_region = 1;
  EXPECT_EQ(message(problem), "planning problem: agents[1].start_region 1 is already taken by another entry of agents");
  problem = problem_of({2, 3, 0, {2, 1}, {}, {}});
  EXPECT_EQ(message(problem), "(accepted)");
}

}  // namespace
}  // namespace ferry::ltl
