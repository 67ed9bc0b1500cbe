// plan.json round trip, determinism without timing, located errors, and the DOT picture of Fig. 3.
#include <gtest/gtest.h>

#include <fstream>
#include <iterator>

#include "common/errors.h"
#include "ltl/automata/formula.h"
#include "ltl/planning/plan_io.h"
#include "ltl/automata/translate.h"
#include "planning_fixtures.h"

namespace ferry::ltl {
namespace {

TEST(PlanIo, RoundTripKeepsStatesRoundsCostsAndCounts) {
  const PlanningProblem problem = testing::fig3_problem();
  const Plan planned = plan(problem);
  ASSERT_EQ(planned.status, PlanStatus::kSatisfied);
  const std::string text = plan_to_json(problem, planned, true);
  const PlanDocument doc = parse_plan_json(text, "plan.json");
  EXPECT_EQ(doc.regions, problem.regions);
  EXPECT_EQ(doc.agents, (std::vector<std::string>{"a1", "a2"}));
  EXPECT_EQ(doc.plan.prefix, planned.prefix);
  EXPECT_EQ(doc.plan.suffix, planned.suffix);
  EXPECT_EQ(doc.plan.total_cost, planned.total_cost);  // 17 significant digits: exact round trip
  EXPECT_EQ(doc.plan.ts.bound, 32u);
  EXPECT_EQ(doc.plan.ts.occupancy, 16u);
  EXPECT_EQ(doc.plan.ts.reachable, 8u);
  EXPECT_EQ(doc.plan.ts.transitions, 16u);
  EXPECT_TRUE(doc.has_timing);
  EXPECT_EQ(doc.prefix_rounds.size(), planned.prefix.size());
  EXPECT_EQ(doc.suffix_rounds.size(), planned.suffix.size());
  // The first round of the optimal Fig. 3 plan: a1 grasps o1, a2 idles.
  ASSERT_FALSE(doc.prefix_rounds.empty());
  EXPECT_EQ(doc.prefix_rounds[0][0].type, ActionType::kGrasp);
  EXPECT_EQ(doc.prefix_rounds[0][1].type, ActionType::kIdle);
  // Writing what was read gives the same bytes.
  EXPECT_EQ(plan_to_json(problem, doc.plan, true), text);
}

TEST(PlanIo, WithoutTimingTheFileIsByteIdenticalRunToRun) {
  const PlanningProblem problem = testing::fig3_problem();
  const std::string first = plan_to_json(problem, plan(problem), false);
  const std::string second = plan_to_json(problem, plan(problem), false);
  EXPECT_EQ(first, second);
  EXPECT_EQ(first.find("\"timing\""), std::string::npos);
  EXPECT_NE(first.find("\"part\": \"suffix\""), std::string::npos);
  EXPECT_FALSE(parse_plan_json(first, "plan.json").has_timing);
}

TEST(PlanIo, FailedPlansRoundTripWithTheirMessage) {
  PlanningProblem problem = testing::fig3_problem();
  problem.agents[0].task = "G F purple";
  const Plan failed = plan(problem);
  const PlanDocument doc = parse_plan_json(plan_to_json(problem, failed, false), "plan.json");
  EXPECT_EQ(doc.plan.status, PlanStatus::kUnknownProposition);
  EXPECT_EQ(doc.plan.message, failed.message);
  EXPECT_TRUE(doc.prefix_rounds.empty() && doc.suffix_rounds.empty());
}

TEST(PlanIo, GivenAutomatonSourceRoundTrips) {
  const PlanningProblem problem = testing::fig3_problem();
  const Automaton tgba = translate_to_tgba(*parse_formula("G F (red & F blue) & G F (goal1 & F goal2)").formula);
  const Plan planned = plan_with_automaton(problem, tgba, "spot/phi.hoa");
  const std::string text = plan_to_json(problem, planned, false);
  EXPECT_NE(text.find("\"source\": \"spot/phi.hoa\""), std::string::npos) << text;
  EXPECT_EQ(parse_plan_json(text, "plan.json").plan.automaton_source, "spot/phi.hoa");
  // Translated from the tasks: no source key, and none read back.
  const std::string translated = plan_to_json(problem, plan(problem), false);
  EXPECT_EQ(translated.find("\"source\""), std::string::npos);
  EXPECT_EQ(parse_plan_json(translated, "plan.json").plan.automaton_source, "");
}

TEST(PlanIo, ReaderNamesTheFieldOfABadValue) {
  const PlanningProblem problem = testing::fig3_problem();
  const std::string good = plan_to_json(problem, plan(problem), false);
  auto expect_error = [&](std::string text, const std::string& needle) {
    try {
      parse_plan_json(text, "p.json");
      ADD_FAILURE() << "accepted: " << needle;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  };
  auto replaced = [&](const std::string& from, const std::string& to) {
    std::string text = good;
    const size_t at = text.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    return text.replace(at, from.size(), to);
  };
  expect_error("{", "p.json: not valid JSON");
  expect_error(replaced("\"ferry-plan-1\"", "\"other\""), "p.json: format");
  expect_error(replaced("\"a1\": \"pi1\"", "\"a1\": \"pi9\""), "prefix[0].agents.a1: unknown region 'pi9'");
  expect_error(replaced("\"type\": \"grasp\"", "\"type\": \"jump\""), "unknown action type 'jump'");
  expect_error(replaced("\"type\": \"grasp\"", "\"type\": \"idle\""), "rounds[0]: does not take its state");
  expect_error(replaced("\"part\": \"prefix\"", "\"part\": \"suffix\""), "rounds[0].part");
}

// Cooperative objects (docs/planning.md "Cooperative objects"): two agents carry a bar between r0
// and r1, both regions take two agents; r2 takes one.
PlanningProblem cooperative_problem() {
  PlanningProblem problem = testing::bare_problem(3, 2, 1);
  problem.region_capacity = {2, 2, 1};
  problem.agents[1].start_region = 0;
  problem.agents[0].start_region = 2;
  problem.objects[0].carriers = 2;
  problem.objects[0].services = {{"bar_a"}, {"bar_b"}, {}};
  problem.objects[0].task = "G F (bar_a & F bar_b)";
  return problem;
}

std::string read_text(const std::string& path) {
  std::ifstream in(path);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

TEST(PlanIo, CooperativePlansAreFerryPlan2AndRoundTrip) {
  const PlanningProblem problem = cooperative_problem();
  const Plan planned = plan(problem);
  ASSERT_EQ(planned.status, PlanStatus::kSatisfied) << planned.message;
  const std::string text = plan_to_json(problem, planned, false);
  EXPECT_NE(text.find("\"format\": \"ferry-plan-2\""), std::string::npos);
  const PlanDocument doc = parse_plan_json(text, "plan.json");
  EXPECT_EQ(doc.region_capacity, (std::vector<int>{2, 2, 1}));
  EXPECT_EQ(doc.object_carriers, (std::vector<int>{2}));
  EXPECT_EQ(doc.plan.prefix, planned.prefix);
  EXPECT_EQ(doc.plan.suffix, planned.suffix);
  EXPECT_EQ(plan_to_json(problem, doc.plan, false), text);
  // The plan holds the bar with both agents at some point, and moves them together.
  bool joint_transport = false;
  for (const Round& round : doc.suffix_rounds)
    joint_transport = joint_transport || (round[0].type == ActionType::kTransport && round[1].type == ActionType::kTransport &&
                                          round[0].to == round[1].to);
  EXPECT_TRUE(joint_transport);
}

TEST(PlanIo, FerryPlan1FilesOfEarlierVersionsAreStillRead) {
  // Written by `ferry plan assets/scenarios/paper_sec5_ltl.yaml --no-timing` before cooperative
  // objects existed.
  const std::string old = read_text(std::string(FERRY_SOURCE_DIR) + "/tests/ltl/data/plan_ferry_plan_1_paper_sec5.json");
  ASSERT_FALSE(old.empty());
  const PlanDocument doc = parse_plan_json(old, "old.json");
  EXPECT_EQ(doc.region_capacity, (std::vector<int>{1, 1}));
  EXPECT_EQ(doc.object_carriers, (std::vector<int>{1}));
  EXPECT_EQ(doc.prefix_rounds.size() + doc.suffix_rounds.size(), 3u);
  EXPECT_EQ(doc.plan.total_cost, 41.0);
}

TEST(PlanIo, TheCapacityRuleOfAFileIsChecked) {
  const PlanningProblem problem = cooperative_problem();
  const std::string good = plan_to_json(problem, plan(problem), false);
  auto expect_error = [&](const std::string& text, const std::string& needle) {
    try {
      parse_plan_json(text, "p.json");
      ADD_FAILURE() << "accepted: " << needle;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what() << " | wanted: " << needle;
    }
  };
  auto replaced = [&](std::string text, const std::string& from, const std::string& to) {
    const size_t at = text.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    return text.replace(at, from.size(), to);
  };
  const std::string capacities = "\"region_capacity\": [\n    2,\n    2,\n    1\n  ],\n";
  ASSERT_NE(good.find(capacities), std::string::npos);
  expect_error(replaced(good, capacities, ""), "p.json: (top level).region_capacity: missing");
  expect_error(replaced(good, "\"carriers\": [\n    2\n  ]", "\"carriers\": [\n    0\n  ]"),
               "p.json: carriers[0]: must be from 1 to 64 (got 0)");
  expect_error(replaced(good, "\"carriers\": [\n    2\n  ]", "\"carriers\": [2, 1]"),
               "p.json: carriers: has 2 entries, expected one per object (1)");
  // Read as Def. 7 itself (ferry-plan-1), the joint grasp is no state of the TS.
  std::string as_old = replaced(good, "ferry-plan-2", "ferry-plan-1");
  expect_error(as_old, "p.json: region_capacity: is a field of ferry-plan-2, not of ferry-plan-1");
  as_old = replaced(as_old, capacities, "");
  as_old = replaced(as_old, "\"carriers\": [\n    2\n  ],\n", "");
  expect_error(as_old, "]: r0 holds more agents than its capacity 1 (capacity rule, Def. 7 (i))");
}

TEST(PlanIo, DotShowsFigure3WithInitialStateAndPlan) {
  const PlanningProblem problem = testing::fig3_problem();
  const Plan planned = plan(problem);
  const std::string dot = transition_system_dot(problem, &planned);
  EXPECT_EQ(dot.find("digraph ts {"), dot.find("digraph"));
  EXPECT_NE(dot.find("s0 [label=\"(pi1, pi2, pi1, AG1,0, AG2,0)\", style=filled"), std::string::npos) << dot;
  size_t nodes = 0, edges = 0, plan_edges = 0;
  for (size_t at = dot.find("[label=\"("); at != std::string::npos; at = dot.find("[label=\"(", at + 1)) ++nodes;
  for (size_t at = dot.find(" -> "); at != std::string::npos; at = dot.find(" -> ", at + 1)) ++edges;
  for (size_t at = dot.find("penwidth=3, label="); at != std::string::npos; at = dot.find("penwidth=3, label=", at + 1))
    ++plan_edges;
  EXPECT_EQ(nodes, 8u);
  EXPECT_EQ(edges, 16u);  // docs/math.md §6.2: 16 transitions besides the self-loops
  EXPECT_EQ(plan_edges, planned.prefix.size() + planned.suffix.size());  // 3 distinct edges here
  EXPECT_EQ(transition_system_dot(problem, &planned), dot);  // stable ids and order
}

}  // namespace
}  // namespace ferry::ltl
