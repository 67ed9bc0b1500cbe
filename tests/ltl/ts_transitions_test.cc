// Transitions of the Def. 7 TS: the Fig. 3 edge table of docs/math.md §6.2, an independent check of the
// transition relation on every pair of states, labels, costs and reversibility.
#include <gtest/gtest.h>

#include <algorithm>
#include <set>
#include <tuple>

#include "common/errors.h"
#include "ltl/transition_system.h"
#include "planning_fixtures.h"

namespace ferry::ltl {
namespace {

DiscreteState make_state(std::vector<int> agents, std::vector<int> objects, std::vector<int> grasp) {
  return {std::move(agents), std::move(objects), std::move(grasp)};
}

// Def. 7 (iii) read per agent, with the resolutions of docs/math.md §6.4, written independently of the
// backtracking enumerator: every agent does exactly one of idle / goto / transport / grasp / release,
// objects follow their holders or stay, and the target is a state of Def. 7 (i).
bool is_round(const DiscreteState& s, const DiscreteState& t, int K) {
  const int N = static_cast<int>(s.agent_region.size());
  const int M = static_cast<int>(s.object_region.size());
  std::vector<int> expected_object = s.object_region;
  for (int i = 0; i < N; ++i) {
    const bool moved = s.agent_region[i] != t.agent_region[i];
    if (s.grasp[i] >= 0) {
      if (t.grasp[i] == s.grasp[i]) {
        expected_object[s.grasp[i]] = t.agent_region[i];  // idle holding or transport (2)
      } else if (t.grasp[i] == -1 && !moved) {
        // release (4): stays in place
      } else {
        return false;
      }
    } else if (t.grasp[i] >= 0) {
      // grasp (3): no motion, the object rests here and nobody held it before
      if (moved || s.object_region[t.grasp[i]] != s.agent_region[i]) return false;
      for (int other = 0; other < N; ++other)
        if (s.grasp[other] == t.grasp[i]) return false;
    }
  }
  if (expected_object != t.object_region) return false;
  std::set<int> agents(t.agent_region.begin(), t.agent_region.end());
  std::set<int> objects(t.object_region.begin(), t.object_region.end());
  if (static_cast<int>(agents.size()) != N || static_cast<int>(objects.size()) != M) return false;
  for (int r : t.agent_region)
    if (r < 0 || r >= K) return false;
  return true;
}

TEST(TsTransitions, Figure3MatchesTheTableOfMathNote) {
  TransitionSystem ts(testing::fig3_problem(), {});
  ts.explore_all();
  // Numbering A of docs/math.md §6.2: (agent regions, object region, grasps), 0 = π1.
  const std::vector<DiscreteState> A = {
      make_state({0, 1}, {0}, {-1, -1}), make_state({0, 1}, {0}, {0, -1}), make_state({0, 1}, {1}, {-1, 0}),
      make_state({0, 1}, {1}, {-1, -1}), make_state({1, 0}, {0}, {-1, -1}), make_state({1, 0}, {0}, {-1, 0}),
      make_state({1, 0}, {1}, {0, -1}),  make_state({1, 0}, {1}, {-1, -1})};
  const std::set<std::pair<int, int>> table = {{1, 2}, {1, 5}, {2, 1}, {2, 7}, {3, 4}, {3, 6}, {4, 3}, {4, 8},
                                               {5, 1}, {5, 6}, {6, 3}, {6, 5}, {7, 2}, {7, 8}, {8, 4}, {8, 7}};
  EXPECT_EQ(ts.state(ts.initial_state()), A[0]);
  std::set<std::pair<int, int>> found;
  for (int a = 0; a < 8; ++a) {
    const std::optional<int> id = ts.find(A[a]);
    ASSERT_TRUE(id.has_value()) << "state " << a + 1 << " not reachable";
    for (std::uint32_t t : ts.successors(*id)) {
      if (static_cast<int>(t) == *id) continue;
      for (int b = 0; b < 8; ++b)
        if (ts.state(t) == A[b]) found.insert({a + 1, b + 1});
    }
  }
  EXPECT_EQ(found, table);
  // 1 → 5 is a swap: both agents move in one round (no single agent can move when K = N = 2).
  const auto actions = round_between(A[0], A[4]);
  EXPECT_EQ(actions[0].type, ActionType::kGoto);
  EXPECT_EQ(actions[1].type, ActionType::kGoto);
  const auto transport = round_between(A[1], A[6]);
  EXPECT_EQ(transport[0].type, ActionType::kTransport);
  EXPECT_EQ(transport[0].object, 0);
}

TEST(TsTransitions, SuccessorsAreExactlyTheRoundsOfDefinition7) {
  for (const auto& [K, N, M] : std::vector<std::tuple<int, int, int>>{{3, 2, 1}, {3, 2, 2}, {4, 3, 1}, {3, 3, 2}}) {
    SCOPED_TRACE("K=" + std::to_string(K) + " N=" + std::to_string(N) + " M=" + std::to_string(M));
    PlanningProblem problem = testing::bare_problem(K, N, M);
    problem.initial_grasp.assign(N, -1);
    problem.initial_grasp[0] = 0;  // agent 0 starts holding object 0 (both in region 0)
    TransitionSystem ts(problem, {});
    const int n = ts.explore_all();
    for (int s = 0; s < n; ++s) {
      std::set<std::uint32_t> successors;
      for (std::uint32_t t : ts.successors(s)) EXPECT_TRUE(successors.insert(t).second) << "duplicate edge";
      for (int t = 0; t < n; ++t)
        ASSERT_EQ(successors.count(t) == 1, is_round(ts.state(s), ts.state(t), K))
            << "state " << s << " → " << t;
    }
  }
}

TEST(TsTransitions, RoundsAreReversibleAtEqualCostAndNeverFree) {
  PlanningProblem problem = testing::bare_problem(4, 2, 2);
  problem.cost.motion = MotionCost::kRegionDistance;
  problem.cost.manipulation = 0.25;
  problem.cost.idle_round = 0.5;
  problem.region_distance = {{0, 1, 2, 3}, {1, 0, 1.5, 2.5}, {2, 1.5, 0, 1}, {3, 2.5, 1, 0}};
  TransitionSystem ts(problem, {});
  const int n = ts.explore_all();
  for (int s = 0; s < n; ++s) {
    for (std::uint32_t t : ts.successors(s)) {
      const auto back = ts.successors(static_cast<int>(t));
      EXPECT_NE(std::find(back.begin(), back.end(), static_cast<std::uint32_t>(s)), back.end());
      EXPECT_EQ(ts.cost(s, static_cast<int>(t)), ts.cost(static_cast<int>(t), s));
      EXPECT_GE(ts.cost(s, static_cast<int>(t)), ts.min_transition_cost());
      double expected = 0;  // sum over agents of their action costs
      for (const Action& a : round_between(ts.state(s), ts.state(t))) {
        if (a.type == ActionType::kGoto || a.type == ActionType::kTransport) expected += problem.region_distance[a.from][a.to];
        if (a.type == ActionType::kGrasp || a.type == ActionType::kRelease) expected += 0.25;
      }
      EXPECT_EQ(ts.cost(s, static_cast<int>(t)), expected > 0 ? expected : 0.5);
      double shares = 0;  // the agents' shares add up to the round's cost (except the idle round)
      for (int i = 0; i < ts.num_agents(); ++i) shares += ts.agent_cost(s, static_cast<int>(t), i);
      EXPECT_EQ(shares, expected);
    }
  }
}

// The TS's enumerator against the rules of common/discrete.h: from every reachable state, the rounds
// that check_round accepts among all per-agent candidates lead exactly to the enumerated successors.
TEST(TsTransitions, SuccessorsAreTheRoundsCheckRoundAccepts) {
  const PlanningProblem problem = testing::bare_problem(4, 2, 2);
  DiscreteNames names;
  names.regions = problem.regions;
  for (const AgentSpec& a : problem.agents) names.agents.push_back(a.name);
  for (const ObjectSpec& o : problem.objects) names.objects.push_back(o.name);
  const int K = 4, M = 2;
  TransitionSystem ts(problem, {});
  const int n = ts.explore_all();
  using Key = std::tuple<std::vector<int>, std::vector<int>, std::vector<int>>;
  int accepted = 0;
  for (int s = 0; s < n; ++s) {
    const DiscreteState state = ts.state(s);
    std::vector<std::vector<Action>> candidates(names.agents.size());  // per agent, valid or not
    for (int i = 0; i < static_cast<int>(names.agents.size()); ++i) {
      const int from = state.agent_region[i];
      const int held = state.grasp[i];
      candidates[i].push_back({ActionType::kIdle, i, -1, from, from});
      for (int k = 0; k < K; ++k) {
        if (k == from) continue;
        candidates[i].push_back({ActionType::kGoto, i, -1, from, k});
        candidates[i].push_back({ActionType::kTransport, i, held >= 0 ? held : 0, from, k});
      }
      for (int j = 0; j < M; ++j) candidates[i].push_back({ActionType::kGrasp, i, j, from, from});
      candidates[i].push_back({ActionType::kRelease, i, held >= 0 ? held : 0, from, from});
    }
    std::set<Key> by_rules;
    for (const Action& first : candidates[0])
      for (const Action& second : candidates[1]) {
        const Round round = {first, second};
        if (!check_round(names, state, round).empty()) continue;
        const DiscreteState next = apply_round(state, round);
        by_rules.insert({next.agent_region, next.object_region, next.grasp});
        EXPECT_EQ(round_between(state, next), round);  // a state pair determines its round
        ++accepted;
      }
    std::set<Key> enumerated;
    for (std::uint32_t t : ts.successors(s)) {
      const DiscreteState next = ts.state(static_cast<int>(t));
      enumerated.insert({next.agent_region, next.object_region, next.grasp});
    }
    EXPECT_EQ(by_rules, enumerated) << "state " << s;
  }
  EXPECT_GT(accepted, n);  // more than the idle self-loops
}

TEST(TsTransitions, LabelIsTheUnionOfServicesAtTheRegions) {
  // Def. 7 (v) resolved as a union (docs/math.md §6.4 item 7); services not in the proposition list are
  // ignored, propositions in the list keep their bit positions.
  TransitionSystem ts(testing::fig3_problem(), {"blue", "goal1", "green", "red", "unused"});
  // Initially a1 is in π1 (red), a2 in π2 (yellow, not listed), o1 in π1 (goal1).
  EXPECT_EQ(ts.label(ts.initial_state()), PropSet{0b1010});
}

TEST(TsTransitions, InvalidProblemsAreRejectedWithTheField) {
  PlanningProblem problem = testing::fig3_problem();
  problem.agents[1].start_region = 0;
  try {
    TransitionSystem ts(problem, {});
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("agents[1].start_region"), std::string::npos) << e.what();
  }
  problem = testing::fig3_problem();
  problem.initial_grasp = {-1, 0};  // a2 is in π2, o1 in π1
  EXPECT_THROW(TransitionSystem(problem, {}), InputError);
  problem = testing::fig3_problem();
  problem.cost.idle_round = 0;
  EXPECT_THROW(TransitionSystem(problem, {}), InputError);
}

}  // namespace
}  // namespace ferry::ltl
