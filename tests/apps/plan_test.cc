// `ferry plan --automaton`: an automaton exchanged as HOA (here the translator's own, through `ferry
// ltl --hoa`, standing in for Spot's ltl2tgba -H) replaces the scenario's tasks and gives the same
// optimal rounds as translating them; the file is named when it does not parse. And `ferry render
// --plan plan.json --figure fig3` draws the same graph as from `ferry plan --dot`.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "support.h"

namespace ferry::test {
namespace {
namespace fs = std::filesystem;

const std::string kLtlScenario = (fs::path(FERRY_ASSETS_DIR) / "scenarios" / "paper_sec5_ltl.yaml").string();
// The conjunction of the tasks of paper_sec5_ltl.yaml.
const std::string kPhi = "G F (red & F blue) & G F (green & F yellow) & G F (goal1 & F goal2)";

TEST(PlanWithAutomaton, HoaOfTheTasksGivesTheSameRounds) {
  const ScratchFolder scratch("plan_with_automaton");
  for (const char* kind : {"--ba", "--tgba"}) {
    const ProcessResult hoa = run_ferry({"ltl", kPhi, "--hoa", kind}, scratch.path());
    ASSERT_EQ(hoa.exit_code, 0) << hoa.err;
    const fs::path automaton = scratch.path() / "phi.hoa";
    std::ofstream(automaton) << hoa.out;

    const ProcessResult given =
        run_ferry({"plan", kLtlScenario, "--automaton", automaton.string(), "--no-timing", "-o", "given.json"}, scratch.path());
    ASSERT_EQ(given.exit_code, 0) << given.out << given.err;
    EXPECT_NE(given.out.find("automaton " + automaton.string() + " (the scenario's tasks are not used)"), std::string::npos)
        << given.out;
    const ProcessResult translated = run_ferry({"plan", kLtlScenario, "--no-timing", "-o", "translated.json"}, scratch.path());
    ASSERT_EQ(translated.exit_code, 0) << translated.err;

    const auto given_plan = nlohmann::json::parse(slurp(scratch.path() / "given.json"));
    const auto translated_plan = nlohmann::json::parse(slurp(scratch.path() / "translated.json"));
    EXPECT_EQ(given_plan["automaton"]["source"], automaton.string());
    EXPECT_EQ(given_plan["cost"], translated_plan["cost"]) << kind;
    EXPECT_EQ(given_plan["rounds"], translated_plan["rounds"]) << kind;
    EXPECT_EQ(given_plan["cost"]["total"], 41.0);
  }
}

TEST(PlanWithAutomaton, UnknownPropositionIsBadInputInPlanAndRun) {
  const ScratchFolder scratch("plan_automaton_unknown");
  const ProcessResult hoa = run_ferry({"ltl", "G F purple", "--hoa"}, scratch.path());
  ASSERT_EQ(hoa.exit_code, 0) << hoa.err;
  std::ofstream(scratch.path() / "purple.hoa") << hoa.out;
  const ProcessResult result = run_ferry({"plan", kLtlScenario, "--automaton", "purple.hoa", "-o", "plan.json"}, scratch.path());
  EXPECT_EQ(result.exit_code, 2);
  EXPECT_NE(result.err.find("ferry: error: the automaton purple.hoa uses 'purple', which no region's label set provides"),
            std::string::npos)
      << result.err;
  EXPECT_FALSE(fs::exists(scratch.path() / "plan.json")) << "bad input, yet plan.json was written";

  // `ferry run`: the same message as an error, exit 2, and no output folder.
  const ProcessResult run = run_ferry({"run", kLtlScenario, "--automaton", "purple.hoa", "--quiet", "-o", "out"}, scratch.path());
  EXPECT_EQ(run.exit_code, 2) << run.out << run.err;
  EXPECT_NE(run.err.find("ferry: error: the automaton purple.hoa uses 'purple', which no region's label set provides"),
            std::string::npos)
      << run.err;
  EXPECT_FALSE(fs::exists(scratch.path() / "out"));
}

// The whole loop with a given automaton: the report names it and passes.
TEST(PlanWithAutomaton, RunExecutesThePlanOfTheGivenAutomaton) {
  const ScratchFolder scratch("run_with_automaton");
  const ProcessResult hoa = run_ferry({"ltl", kPhi, "--hoa", "--ba"}, scratch.path());
  ASSERT_EQ(hoa.exit_code, 0) << hoa.err;
  std::ofstream(scratch.path() / "phi.hoa") << hoa.out;
  const ProcessResult run = run_ferry(
      {"run", kLtlScenario, "--automaton", "phi.hoa", "--cycles", "1", "--no-figures", "--quiet", "-o", "out"}, scratch.path());
  ASSERT_EQ(run.exit_code, 0) << run.out << run.err;
  const std::string report = slurp(scratch.path() / "out" / "report.md");
  EXPECT_NE(report.find("Specification: the automaton `phi.hoa`"), std::string::npos) << report;
  EXPECT_NE(report.find("**Verdict: PASS**"), std::string::npos) << report;
  EXPECT_NE(report.find("Büchi automaton: 7 states"), std::string::npos) << report;
}

#ifdef FERRY_WITH_RENDERING
// Fig. 3 from the scenario and plan.json alone: the same figure as from the plan's DOT file.
TEST(RenderFig3, FromThePlanAloneMatchesTheDotFile) {
  const ScratchFolder scratch("render_fig3_from_plan");
  const ProcessResult planned = run_ferry({"plan", kLtlScenario, "--no-timing", "-o", "plan.json", "--dot", "ts.dot"}, scratch.path());
  ASSERT_EQ(planned.exit_code, 0) << planned.err;
  const ProcessResult from_plan =
      run_ferry({"render", kLtlScenario, "--plan", "plan.json", "--figure", "fig3", "-o", "from_plan.svg"}, scratch.path());
  ASSERT_EQ(from_plan.exit_code, 0) << from_plan.err;
  EXPECT_NE(from_plan.out.find("8 states (0 unreachable), 16 transitions, plan prefix 1 and cycle 2 states marked"),
            std::string::npos)
      << from_plan.out;
  const ProcessResult from_dot = run_ferry(
      {"render", kLtlScenario, "--plan", "plan.json", "--dot", "ts.dot", "--figure", "fig3", "-o", "from_dot.svg"}, scratch.path());
  ASSERT_EQ(from_dot.exit_code, 0) << from_dot.err;
  EXPECT_EQ(slurp(scratch.path() / "from_plan.svg"), slurp(scratch.path() / "from_dot.svg"));

  // A plan of another scenario is refused by name.
  const std::string fig2_scenario = (fs::path(FERRY_ASSETS_DIR) / "scenarios" / "paper_sec5_transitions.yaml").string();
  const ProcessResult other = run_ferry({"render", fig2_scenario, "--plan", "plan.json", "--figure", "fig3", "-o", "x.svg"}, scratch.path());
  EXPECT_EQ(other.exit_code, 2);
  EXPECT_NE(other.err.find("plan.json: regions do not match the scenario"), std::string::npos) << other.err;
  EXPECT_FALSE(fs::exists(scratch.path() / "x.svg"));
}

// Beyond Graphviz's limits (168 reachable states and 4,728 transitions here, the size of issue 16's
// 3-agent scenario) `render --figure fig3` draws the plan's neighbourhood, as `ferry run` does; without
// a plan it says what to give instead of failing in Graphviz.
TEST(RenderFig3, LargeSystemDrawsThePlansNeighbourhood) {
  const ScratchFolder scratch("render_fig3_large");
  const std::string models = (fs::path(FERRY_ASSETS_DIR) / "models").string();
  std::ofstream(scratch.path() / "three.yaml")
      << "name: three-agents\n"
         "workspace: {center: [0, 0, 0], radius: 7.0}\n"
         "regions:\n"
         "  - {name: pi1, center: [3.5, 0, 0.2], radius: 1.0}\n"
         "  - {name: pi2, center: [0, 3.5, 0.2], radius: 1.0}\n"
         "  - {name: pi3, center: [-3.5, 0, 0.2], radius: 1.0}\n"
         "  - {name: pi4, center: [0, -3.5, 0.2], radius: 1.0}\n"
         "agents:\n"
         "  - {name: a1, model: " << models << "/paper_agent.urdf, start: pi1, labels: {pi3: [far]}, task: \"F far\"}\n"
         "  - {name: a2, model: " << models << "/paper_agent.urdf, start: pi2}\n"
         "  - {name: a3, model: " << models << "/paper_agent.urdf, start: pi3}\n"
         "objects:\n"
         "  - {name: o1, model: " << models << "/cube_0.1.urdf, start: pi4, labels: {pi2: [goal]}, task: \"F goal\"}\n";
  const ProcessResult planned = run_ferry({"plan", "three.yaml", "--no-timing", "-o", "plan.json"}, scratch.path());
  ASSERT_EQ(planned.exit_code, 0) << planned.out << planned.err;
  const ProcessResult drawn = run_ferry({"render", "three.yaml", "--plan", "plan.json", "--figure", "fig3", "-o", "fig3.svg"}, scratch.path());
  ASSERT_EQ(drawn.exit_code, 0) << drawn.out << drawn.err;
  EXPECT_NE(drawn.out.find("wrote fig3.svg: the plan's neighbourhood"), std::string::npos) << drawn.out;
  EXPECT_NE(drawn.out.find("the TS has 168 reachable states and 4,728 transitions"), std::string::npos) << drawn.out;
  EXPECT_NE(slurp(scratch.path() / "fig3.svg").find("more successors"), std::string::npos);

  const ProcessResult unplanned = run_ferry({"render", "three.yaml", "--figure", "fig3", "-o", "bare.svg"}, scratch.path());
  EXPECT_EQ(unplanned.exit_code, 2) << unplanned.out << unplanned.err;
  EXPECT_NE(unplanned.err.find("three.yaml: the transition system has 168 reachable states and 4,728 transitions, more than Graphviz "
                               "draws readably (100 states, 150 transitions): give --plan PLAN.json"),
            std::string::npos)
      << unplanned.err;
  EXPECT_FALSE(fs::exists(scratch.path() / "bare.svg"));
}
#endif

// The bundled cooperative scenario (docs/scenario.md, "Cooperative objects"): `ferry plan` writes a
// ferry-plan-2 file whose rounds move the bar with both carriers. (Its execution is
// tests/navfn/cooperative_round_test.cc.)
TEST(PlanCooperative, TheBundledScenarioPlansJointRounds) {
  const ScratchFolder scratch("plan_cooperative");
  const std::string scenario = (fs::path(FERRY_ASSETS_DIR) / "scenarios" / "coop_transport.yaml").string();
  const ProcessResult planned = run_ferry({"plan", scenario, "--no-timing", "-o", "plan.json"}, scratch.path());
  ASSERT_EQ(planned.exit_code, 0) << planned.out << planned.err;
  const auto plan = nlohmann::json::parse(slurp(scratch.path() / "plan.json"));
  EXPECT_EQ(plan["format"], "ferry-plan-2");
  EXPECT_EQ(plan["region_capacity"], nlohmann::json::parse("[2, 2, 1, 1]"));
  EXPECT_EQ(plan["carriers"], nlohmann::json::parse("[2, 1]"));
  EXPECT_EQ(plan["status"], "satisfied");
  bool joint_transport = false;
  for (const auto& round : plan["rounds"]) {
    const auto& a1 = round["actions"]["a1"];
    const auto& a2 = round["actions"]["a2"];
    if (a1["type"] == "transport" && a1.value("object", "") == "bar") {
      EXPECT_EQ(a1, a2) << "the bar's carriers act together";
      joint_transport = true;
    }
  }
  EXPECT_TRUE(joint_transport);
}

}  // namespace
}  // namespace ferry::test
