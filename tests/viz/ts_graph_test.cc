// Figure 3 from a hand-written DOT of the paper's transition system (docs/math.md §6.2, numbering A): 8
// reachable states, 16 transitions, the plan π1 π2 (π7 π8 π4 π3 π6 π5 π1 π2)^ω marked, and two
// unreachable states added to check the red colouring.
#include "viz/ts_graph.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <regex>

#include "common/atomic_file.h"
#include "common/count_text.h"
#include "common/read_file.h"
#include "common/errors.h"
#include "ltl/planning/plan_io.h"
#include "ltl/planning/planner.h"
#include "support/scratch_folder.h"
#include "viz/image.h"
#include "viz_test_support.h"

namespace ferry::viz {
namespace {
namespace fs = std::filesystem;

const char* kPaperTs = R"dot(digraph TS {
  s1 [label="(pi1, pi2, pi1, AG1,0, AG2,0)", initial="true", plan="prefix,cycle"];
  s2 [label="(pi1, pi2, pi1, AG1,1, AG2,0)", plan="prefix,cycle"];
  s3 [label="(pi1, pi2, pi2, AG1,0, AG2,1)", plan="cycle"];
  s4 [label="(pi1, pi2, pi2, AG1,0, AG2,0)", plan="cycle"];
  s5 [label="(pi2, pi1, pi1, AG1,0, AG2,0)", plan="cycle"];
  s6 [label="(pi2, pi1, pi1, AG1,0, AG2,1)", plan="cycle"];
  s7 [label="(pi2, pi1, pi2, AG1,1, AG2,0)", plan="cycle"];
  s8 [label="(pi2, pi1, pi2, AG1,0, AG2,0)", plan="cycle"];
  u1 [label="(pi1, pi2, pi2, AG1,1, AG2,0)", reachable="false"];
  u2 [label="(pi2, pi1, pi1, AG1,1, AG2,0)", reachable="false"];
  s1 -> s2 [plan="prefix"]; s1 -> s5; s2 -> s1; s2 -> s7 [plan="cycle"]; s3 -> s4; s3 -> s6 [plan="cycle"];
  s4 -> s3 [plan="cycle"]; s4 -> s8; s5 -> s1 [plan="cycle"]; s5 -> s6; s6 -> s5 [plan="cycle"]; s6 -> s3;
  s7 -> s8 [plan="cycle"]; s7 -> s2; s8 -> s4 [plan="cycle"]; s8 -> s7;
  s1 -> s1; s2 -> s2; s3 -> s3; s4 -> s4; s5 -> s5; s6 -> s6; s7 -> s7; s8 -> s8;
}
)dot";

class TsGraph : public ::testing::Test {
 protected:
  void SetUp() override { write_file_atomically(dot_, kPaperTs); }
  test::ScratchFolder scratch_;
  const fs::path& folder_ = scratch_.path();
  const fs::path dot_ = folder_ / "ts.dot";
};

TEST_F(TsGraph, CountsMatchTheDotFile) {
  const TsGraphSummary summary = render_transition_system(dot_, "", folder_ / "fig3.svg");
  EXPECT_EQ(summary.states, 10);
  EXPECT_EQ(summary.unreachable_states, 2);
  EXPECT_EQ(summary.transitions, 16);
  EXPECT_EQ(summary.self_loops, 8);
  EXPECT_EQ(summary.prefix_states, 2);
  EXPECT_EQ(summary.cycle_states, 8);
}

TEST_F(TsGraph, ReadingWithoutLayoutGivesTheSameCountsAndWritesNothing) {
  const TsGraphSummary read = read_transition_system_text(kPaperTs, "paper", "");
  const TsGraphSummary drawn = render_transition_system(dot_, "", folder_ / "fig3.svg");
  EXPECT_EQ(read.states, drawn.states);
  EXPECT_EQ(read.unreachable_states, drawn.unreachable_states);
  EXPECT_EQ(read.transitions, drawn.transitions);
  EXPECT_EQ(read.self_loops, drawn.self_loops);
  EXPECT_EQ(read.prefix_states, drawn.prefix_states);
  EXPECT_EQ(read.cycle_states, drawn.cycle_states);
  EXPECT_THROW(read_transition_system_text("digraph { a -> ", "broken", ""), InputError);
  EXPECT_EQ(std::distance(fs::directory_iterator(folder_), fs::directory_iterator()), 2);  // ts.dot, fig3.svg
}

TEST_F(TsGraph, SvgHasOneNodePerStateAndNoSelfLoops) {
  render_transition_system(dot_, "", folder_ / "fig3.svg");
  const std::string svg = read_input_file(folder_ / "fig3.svg", "test", kMaxTextInputBytes);
  auto count = [&](const std::string& pattern) {
    const std::regex re(pattern);
    return std::distance(std::sregex_iterator(svg.begin(), svg.end(), re), std::sregex_iterator());
  };
  EXPECT_EQ(count(R"(class="node")"), 10);
  EXPECT_EQ(count(R"(class="edge")"), 16);  // the 8 all-idle self-loops are not drawn
  // Labels in the paper's notation: π and subscripted grasp variables.
  EXPECT_NE(svg.find("(\xCF\x80" "1, \xCF\x80" "2, \xCF\x80" "1, AG\xE2\x82\x81,\xE2\x82\x80"), std::string::npos);
  // The initial state is green and the unreachable ones red.
  EXPECT_EQ(count("fill=\"#9fdf9f\""), 1);
  EXPECT_EQ(count("fill=\"#f4a6a6\""), 2);
}

TEST_F(TsGraph, PngIsAPictureOfTheGraph) {
  render_transition_system(dot_, "", folder_ / "fig3.png");
  const Image image = read_image(folder_ / "fig3.png");
  testing::save_for_inspection(image, "fig3");
  EXPECT_GT(image.width, 300);
  EXPECT_GT(image.height, 100);
  EXPECT_GT(testing::distinct_colours(image), 20);
}

// The paper's Sec. 5 problem planned by ltl/, its DOT and plan.json written by ltl/planning/plan_io.h: the
// figure must have the 8 reachable states and 16 transitions of Fig. 3 (docs/math.md §6.2) and agree with
// the plan file.
ltl::PlanningProblem paper_fig3_problem() {
  ltl::PlanningProblem problem;
  problem.regions = {"pi1", "pi2"};
  problem.agents = {{"a1", 0, {{"red"}, {"blue"}}, "G F (red & F blue)"},
                    {"a2", 1, {{"green"}, {"yellow"}}, "G F (green & F yellow)"}};
  problem.objects = {{"o1", 0, {{"goal1"}, {"goal2"}}, "G F (goal1 & F goal2)"}};
  return problem;
}

TEST_F(TsGraph, PlannerOutputGivesThePapersEightStates) {
  const ltl::PlanningProblem problem = paper_fig3_problem();
  const ltl::Plan plan = ltl::plan(problem);
  ASSERT_EQ(plan.status, ltl::PlanStatus::kSatisfied) << plan.message;
  write_file_atomically(folder_ / "planned.dot", ltl::transition_system_dot(problem, &plan));
  ltl::write_plan_json(folder_ / "plan.json", problem, plan, false);
  const TsGraphSummary summary = render_transition_system(folder_ / "planned.dot", folder_ / "plan.json", folder_ / "fig3.svg");
  EXPECT_EQ(summary.states, 8);
  EXPECT_EQ(summary.transitions, 16);
  EXPECT_EQ(summary.unreachable_states, 0);
  EXPECT_GE(summary.cycle_states, 2);
  const std::string svg = read_input_file(folder_ / "fig3.svg", "test", kMaxTextInputBytes);
  const std::regex node(R"(class="node")");
  EXPECT_EQ(std::distance(std::sregex_iterator(svg.begin(), svg.end(), node), std::sregex_iterator()), 8);
  render_transition_system(folder_ / "planned.dot", folder_ / "plan.json", folder_ / "fig3_planned.png");
  testing::save_for_inspection(read_image(folder_ / "fig3_planned.png"), "fig3_planned");

  // A DOT that lost a state no longer agrees with the plan.
  std::string dot = read_input_file(folder_ / "planned.dot", "test", kMaxTextInputBytes);
  dot = std::regex_replace(dot, std::regex(R"(\n  s7 \[[^\n]*)"), "");
  dot = std::regex_replace(dot, std::regex(R"(\n  s\d+ -> s7[^\n]*|\n  s7 -> s\d+[^\n]*)"), "");
  write_file_atomically(folder_ / "damaged.dot", dot);
  EXPECT_THROW(render_transition_system(folder_ / "damaged.dot", folder_ / "plan.json", folder_ / "x.svg"), InputError);
}

TEST_F(TsGraph, RejectsBadInput) {
  EXPECT_THROW(render_transition_system(folder_ / "missing.dot", "", folder_ / "fig3.png"), InputError);
  write_file_atomically(folder_ / "bad.dot", "this is not { DOT");
  EXPECT_THROW(render_transition_system(folder_ / "bad.dot", "", folder_ / "fig3.png"), InputError);
  EXPECT_THROW(render_transition_system(dot_, "", folder_ / "fig3.bmp"), InputError);
}

// Graphviz reports a syntax error and may still return the graph read so far: that is bad input too,
// with Graphviz's own message, and no figure is written.
TEST_F(TsGraph, AnySyntaxErrorIsBadInput) {
  write_file_atomically(folder_ / "broken.dot", "digraph ts {\n  s0 -> s1;\n  s1 -> -> s0;\n}\n");
  try {
    render_transition_system(folder_ / "broken.dot", "", folder_ / "broken.svg");
    ADD_FAILURE() << "no error";
  } catch (const InputError& error) {
    EXPECT_NE(std::string(error.what()).find("syntax error"), std::string::npos) << error.what();
  }
  EXPECT_FALSE(fs::exists(folder_ / "broken.svg"));
}

TEST_F(TsGraph, RefusesGraphsBeyondTheDrawingLimit) {
  std::string ring = "digraph ts {\n";
  for (int s = 0; s <= kMaxDrawnStates; ++s) ring += "  s" + std::to_string(s) + " -> s" + std::to_string((s + 1) % (kMaxDrawnStates + 1)) + ";\n";
  write_file_atomically(folder_ / "ring.dot", ring + "}\n");
  try {
    render_transition_system(folder_ / "ring.dot", "", folder_ / "ring.svg");
    ADD_FAILURE() << "no error";
  } catch (const InputError& error) {
    const std::string count = std::to_string(kMaxDrawnStates + 1);
    EXPECT_NE(std::string(error.what()).find(count + " states and " + count + " edges are too many to draw"), std::string::npos)
        << error.what();
  }
  EXPECT_FALSE(fs::exists(folder_ / "ring.svg"));
}

// A small TS is laid out as a readable picture, not a strip under a one-line title.
TEST_F(TsGraph, SmallSystemIsNotAStrip) {
  const ltl::PlanningProblem problem = paper_fig3_problem();
  const ltl::Plan plan = ltl::plan(problem);
  write_file_atomically(folder_ / "planned.dot", ltl::transition_system_dot(problem, &plan));
  render_transition_system(folder_ / "planned.dot", "", folder_ / "fig3.png");
  const Image image = read_image(folder_ / "fig3.png");
  EXPECT_LT(image.width, 3 * image.height) << image.width << "x" << image.height;
}

// Cooperative transportation (issue 19): two agents carry one bar between two bays of capacity 2.
// Fig. 3 labels every plan edge with its round's actions, a joint grasp, transport or release as one
// action naming both holders.
TEST_F(TsGraph, JointActionsAreOneLabelledEdgeNamingAllHolders) {
  ltl::PlanningProblem problem;
  problem.regions = {"bay_a", "bay_b"};
  problem.region_capacity = {2, 2};
  problem.agents = {{"a1", 0, {{}, {}}, ""}, {"a2", 0, {{}, {}}, ""}};
  problem.objects = {{"bar", 0, {{"bar_a"}, {"bar_b"}}, "G F (bar_a & F bar_b)", 2}};
  const ltl::Plan plan = ltl::plan(problem);
  ASSERT_EQ(plan.status, ltl::PlanStatus::kSatisfied) << plan.message;
  write_file_atomically(folder_ / "coop.dot", ltl::transition_system_dot(problem, &plan));
  ltl::write_plan_json(folder_ / "coop_plan.json", problem, plan, false);
  render_transition_system(folder_ / "coop.dot", folder_ / "coop_plan.json", folder_ / "fig3.svg");
  const std::string svg = read_input_file(folder_ / "fig3.svg", "test", kMaxTextInputBytes);
  EXPECT_NE(svg.find("p0: a1+a2 grasp bar in bay_a"), std::string::npos);
  // The cheapest lasso carries the bar back and forth without releasing it ("->" as SVG escapes it).
  EXPECT_NE(svg.find("s0: a1+a2 transport bar bay_a&#45;&gt;bay_b"), std::string::npos);
  EXPECT_NE(svg.find("s1: a1+a2 transport bar bay_b&#45;&gt;bay_a"), std::string::npos);
  EXPECT_EQ(svg.find("a1 grasp"), std::string::npos);  // never one holder's part alone
  render_transition_system(folder_ / "coop.dot", folder_ / "coop_plan.json", folder_ / "fig3_coop.png");
  testing::save_for_inspection(read_image(folder_ / "fig3_coop.png"), "fig3_coop");
}

// Beyond the drawing limits the plan's neighbourhood is drawn: the scaling family's 5 regions, 3
// agents and 2 objects (the size issue 16 reports hanging Graphviz) give a bounded figure whose
// nodes are the plan's states, the successors drawn and one "+N more" node per plan state with
// successors left out.
TEST_F(TsGraph, LargeSystemGetsThePlansNeighbourhood) {
  const ltl::PlanningProblem problem = ltl::scaling_family_problem(5, 3, 2);
  const ltl::Plan plan = ltl::plan(problem);
  ASSERT_EQ(plan.status, ltl::PlanStatus::kSatisfied) << plan.message;
  ASSERT_GT(plan.ts.reachable, static_cast<std::uint64_t>(kMaxDrawnStates));
  const NeighbourhoodSummary summary = render_plan_neighbourhood(problem, plan, folder_ / "fig3.svg");
  EXPECT_EQ(summary.reachable, plan.ts.reachable);
  EXPECT_EQ(summary.transitions, plan.ts.transitions);
  EXPECT_GE(summary.plan_states, 2);
  EXPECT_LE(summary.successors_drawn, kNeighbourhoodSuccessors * summary.plan_states);
  EXPECT_GT(summary.successors_left_out, 0u);
  const std::string svg = read_input_file(folder_ / "fig3.svg", "test", kMaxTextInputBytes);
  auto count = [&](const std::string& pattern) {
    const std::regex re(pattern);
    return static_cast<int>(std::distance(std::sregex_iterator(svg.begin(), svg.end(), re), std::sregex_iterator()));
  };
  const int more_nodes = count(R"(more successors?</text>)");
  EXPECT_GT(more_nodes, 0);
  EXPECT_EQ(count(R"(class="node")"), summary.plan_states + summary.successors_drawn + more_nodes);
  EXPECT_NE(svg.find(grouped(plan.ts.reachable) + " states"), std::string::npos);  // the title groups thousands
  EXPECT_GE(count(R"(>p0: a\d)"), 1) << "the plan's first round is labelled with its actions";
  render_plan_neighbourhood(problem, plan, folder_ / "fig3_neighbourhood.png");
  testing::save_for_inspection(read_image(folder_ / "fig3_neighbourhood.png"), "fig3_neighbourhood");
}

// A plan made for another transition system (a plan.json given to `ferry render`) is refused by
// name, never drawn from states the TS does not have.
TEST_F(TsGraph, NeighbourhoodRefusesAPlanOfAnotherSystem) {
  const ltl::PlanningProblem problem = ltl::scaling_family_problem(5, 3, 2);
  const ltl::Plan plan = ltl::plan(problem);
  ASSERT_EQ(plan.status, ltl::PlanStatus::kSatisfied) << plan.message;
  ltl::Plan other_counts = plan;
  other_counts.ts.transitions += 1;
  try {
    render_plan_neighbourhood(problem, other_counts, folder_ / "counts.svg");
    ADD_FAILURE() << "a plan of other TS counts was drawn";
  } catch (const InputError& error) {
    EXPECT_NE(std::string(error.what()).find("counts.svg: the plan was made for a transition system of"), std::string::npos) << error.what();
  }
  ltl::Plan other_state = plan;
  DiscreteState& first = other_state.prefix.empty() ? other_state.suffix.front() : other_state.prefix.front();
  first.agent_region[1] = first.agent_region[0];  // two agents in one region: no state of Def. 7 (i)
  try {
    render_plan_neighbourhood(problem, other_state, folder_ / "state.svg");
    ADD_FAILURE() << "a plan with an unreachable state was drawn";
  } catch (const InputError& error) {
    EXPECT_NE(std::string(error.what()).find("is not a reachable state of the transition system"), std::string::npos) << error.what();
  }
  EXPECT_FALSE(fs::exists(folder_ / "counts.svg"));
  EXPECT_FALSE(fs::exists(folder_ / "state.svg"));
}

}  // namespace
}  // namespace ferry::viz
