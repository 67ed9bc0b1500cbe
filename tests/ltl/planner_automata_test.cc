// The lasso search on hand-built automata: the optimum depends only on the TS run, so a one-state
// TGBA, a counter-degeneralized BA and the translator's automata for the same φ agree; the label
// convention (label of the entered state) and the failure statuses.
#include <gtest/gtest.h>

#include "common/errors.h"
#include "ltl/automata/formula.h"
#include "ltl/planning/internal/lasso_search.h"
#include "ltl/planning/planner.h"
#include "ltl/automata/translate.h"
#include "planning_fixtures.h"

namespace ferry::ltl {
namespace {

// □◇p_0 ∧ … ∧ □◇p_{n−1} as a one-state TGBA: the edge reading a valuation carries mark k iff p_k holds.
Automaton recurrence_tgba(const std::vector<std::string>& propositions) {
  Automaton a;
  a.propositions = propositions;
  a.out.resize(1);
  a.num_acceptance_sets = static_cast<int>(propositions.size());
  const int n = static_cast<int>(propositions.size());
  for (std::uint32_t subset = 0; subset < (1u << n); ++subset) {
    Cube cube;
    for (int k = 0; k < n; ++k) (subset >> k & 1 ? cube.positive : cube.negative) |= PropSet{1} << k;
    a.out[0].push_back({0, Guard{{cube}}, subset});
  }
  return a;
}

// The same language as a state-based BA by the counter construction: state c waits for p_c; when
// p_c holds the counter advances; state n (accepting) restarts at 0. Its accepting runs may need
// several laps of a TS cycle, which is exactly what the search must not charge.
Automaton recurrence_counter_ba(const std::vector<std::string>& propositions) {
  Automaton a;
  a.propositions = propositions;
  const int n = static_cast<int>(propositions.size());
  a.out.resize(n + 1);
  a.state_based_acceptance = true;
  a.num_acceptance_sets = 1;
  a.accepting.assign(n + 1, false);
  a.accepting[n] = true;
  for (int c = 0; c <= n; ++c) {
    const int level = c == n ? 0 : c;  // the accepting state behaves like level 0
    const PropSet bit = PropSet{1} << level;
    a.out[c].push_back({level + 1 == n ? n : level + 1, Guard{{Cube{bit, 0}}}, 0});
    a.out[c].push_back({level, Guard{{Cube{0, bit}}}, 0});
  }
  return a;
}

double planned_cost(const PlanningProblem& problem, const Automaton& automaton) {
  TransitionSystem ts(problem, automaton.propositions);
  Product product(ts, automaton);
  const Lasso lasso = find_cheapest_lasso(product, problem.beta);
  EXPECT_FALSE(lasso.cycle.empty());
  return lasso.prefix_cost + problem.beta * lasso.cycle_cost;
}

TEST(PlannerAutomata, OptimumDoesNotDependOnTheAutomaton) {
  const PlanningProblem problem = testing::fig3_problem();
  const std::vector<std::string> props = {"blue", "goal1", "goal2", "green", "red", "yellow"};
  const double tgba = planned_cost(problem, recurrence_tgba(props));
  const double counter = planned_cost(problem, recurrence_counter_ba(props));
  const FormulaPtr phi = *parse_formula("G F (red & F blue) & G F (green & F yellow) & G F (goal1 & F goal2)").formula;
  const double translated_tgba = planned_cost(problem, translate_to_tgba(phi));
  const double translated_ba = planned_cost(problem, translate_to_ba(phi));
  EXPECT_DOUBLE_EQ(tgba, 41.0);  // see planner_optimality_test: 1 + 10 · 4
  EXPECT_DOUBLE_EQ(counter, tgba);
  EXPECT_DOUBLE_EQ(translated_tgba, tgba);
  EXPECT_DOUBLE_EQ(translated_ba, tgba);
}

TEST(PlannerAutomata, LabelOfTheEnteredStateAndInitialStates) {
  // φ = red ∧ X blue: position 0 is the initial state (a1 in π1, red), position 1 the state entered
  // by the first round. With the other convention (label of the source) X would shift by one.
  PlanningProblem problem = testing::fig3_problem();
  problem.agents[0].task = "red & X blue";
  problem.agents[1].task = "";
  problem.objects[0].task = "";
  const Plan result = plan(problem);
  ASSERT_EQ(result.status, PlanStatus::kSatisfied) << result.message;
  ASSERT_FALSE(result.prefix.empty());
  EXPECT_EQ(result.prefix[0].agent_region[0], 0);
  const DiscreteState& second = result.prefix.size() > 1 ? result.prefix[1] : result.suffix[0];
  EXPECT_EQ(second.agent_region[0], 1);  // a1 in π2 (blue) after one round: a swap
  // Cheapest: swap (2) then idle forever (self-loop, 1 per round): 2 + 10 · 1.
  EXPECT_DOUBLE_EQ(result.total_cost, 12.0);

  problem.agents[0].task = "blue";  // false at position 0
  EXPECT_EQ(plan(problem).status, PlanStatus::kUnsatisfiable);
}

// red is a1's service in π1 and blue in π2: no TS state has both, so F (red & blue) is decided from
// the TS's labels alone (no product state explored), with the other tasks kept as they are.
TEST(PlannerAutomata, CombinationNoStateShowsIsUnsatisfiableWithoutASearch) {
  PlanningProblem problem = testing::fig3_problem();
  problem.agents[0].task = "F (red & blue)";
  const Plan result = plan(problem);
  EXPECT_EQ(result.status, PlanStatus::kUnsatisfiable);
  EXPECT_NE(result.message.find("no run of the transition system"), std::string::npos) << result.message;
  EXPECT_GT(result.ts.reachable, 0u);
  EXPECT_EQ(result.product_states, 0u);
  EXPECT_EQ(result.search_nodes, 0u);
}

TEST(PlannerAutomata, FailureStatusesNameTheFormulas) {
  PlanningProblem problem = testing::fig3_problem();
  problem.agents[0].task = "G F purple";
  Plan result = plan(problem);
  EXPECT_EQ(result.status, PlanStatus::kUnknownProposition);
  EXPECT_NE(result.message.find("agent 'a1'"), std::string::npos) << result.message;
  EXPECT_NE(result.message.find("'purple'"), std::string::npos) << result.message;

  problem = testing::fig3_problem();
  problem.objects[0].task = "G goal1 & F !goal1";
  result = plan(problem);
  EXPECT_EQ(result.status, PlanStatus::kUnsatisfiable);
  EXPECT_NE(result.message.find("object 'o1'"), std::string::npos) << result.message;
  EXPECT_NE(result.message.find("unsatisfiable by itself"), std::string::npos) << result.message;

  problem = testing::fig3_problem();
  problem.agents[0].task = "G red";
  problem.agents[1].task = "F red";  // red is a1's service in π1, so this is satisfiable alone…
  problem.objects[0].task = "F goal2";
  // … but o1 can reach π2 only carried by a2, which would have to enter π1, where a1 stays forever.
  result = plan(problem);
  EXPECT_EQ(result.status, PlanStatus::kUnsatisfiable);
  EXPECT_NE(result.message.find("no run of the transition system"), std::string::npos) << result.message;
  EXPECT_NE(result.message.find("agent 'a1' (G red)"), std::string::npos) << result.message;

  problem = testing::fig3_problem();
  problem.agents[0].task = "G red";
  problem.agents[1].task = "F !red";
  result = plan(problem);
  EXPECT_EQ(result.status, PlanStatus::kUnsatisfiable);
  EXPECT_NE(result.message.find("contradict each other"), std::string::npos) << result.message;

  problem = testing::fig3_problem();
  problem.agents[1].task = "G F (green &";
  try {
    plan(problem);
    FAIL() << "a syntax error is bad input";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("agents[1].task"), std::string::npos) << e.what();
  }
}

TEST(PlannerAutomata, NoTasksMeansTheCheapestCycleIsIdling) {
  PlanningProblem problem = testing::fig3_problem();
  for (auto& a : problem.agents) a.task = "";
  problem.objects[0].task = "";
  const Plan result = plan(problem);
  ASSERT_EQ(result.status, PlanStatus::kSatisfied);
  EXPECT_TRUE(result.prefix.empty());
  ASSERT_EQ(result.suffix.size(), 1u);  // the all-idle self-loop, which costs idle_round > 0
  EXPECT_DOUBLE_EQ(result.total_cost, problem.beta * problem.cost.idle_round);
}

// An automaton given instead of the tasks (`ferry plan --automaton`): the same optimum as the
// translated tasks when it recognizes the same φ, whatever the scenario's tasks say, and the two
// failure statuses naming the automaton.
TEST(PlannerAutomata, GivenAutomatonReplacesTheTasks) {
  PlanningProblem problem = testing::fig3_problem();
  const FormulaPtr phi = *parse_formula("G F (red & F blue) & G F (green & F yellow) & G F (goal1 & F goal2)").formula;
  const Automaton counter = recurrence_counter_ba({"red", "blue", "green", "yellow", "goal1", "goal2"});
  for (auto& a : problem.agents) a.task = "";  // ignored: the automaton is the specification
  problem.objects[0].task = "G !goal2";
  for (const Automaton& given : {translate_to_ba(phi), counter}) {
    const Plan result = plan_with_automaton(problem, given, "phi.hoa");
    ASSERT_EQ(result.status, PlanStatus::kSatisfied) << result.message;
    EXPECT_DOUBLE_EQ(result.total_cost, 41.0);  // as plan() on fig3_problem()
    EXPECT_EQ(result.automaton_source, "phi.hoa");
    EXPECT_EQ(result.formula, "");
    EXPECT_EQ(result.automaton_states, given.num_states());
  }

  const Plan unknown = plan_with_automaton(problem, recurrence_tgba({"red", "purple"}), "phi.hoa");
  EXPECT_EQ(unknown.status, PlanStatus::kUnknownProposition);
  EXPECT_EQ(unknown.message, "the automaton phi.hoa uses 'purple', which no region's label set provides");

  Automaton never_accepting = counter;
  never_accepting.accepting.assign(never_accepting.accepting.size(), false);
  const Plan empty = plan_with_automaton(problem, never_accepting, "phi.hoa");
  EXPECT_EQ(empty.status, PlanStatus::kUnsatisfiable);
  EXPECT_EQ(empty.message, "the automaton phi.hoa accepts no word");

  // G (red & blue) has words, but no TS run: red and blue are a1's services in different regions.
  const Plan no_run = plan_with_automaton(problem, translate_to_tgba(*parse_formula("G (red & blue)").formula), "both.hoa");
  EXPECT_EQ(no_run.status, PlanStatus::kUnsatisfiable);
  EXPECT_EQ(no_run.message, "no run of the transition system satisfies the automaton both.hoa");
}

}  // namespace
}  // namespace ferry::ltl
