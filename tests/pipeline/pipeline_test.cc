// The pipeline in-process: the Report a campaign records, runs kept in memory, the edge that writes
// a run folder, and the figure interface (a test drawer stands in for viz/). The runs are cheap: an
// unsatisfiable task (planning only) and a first round cut off after 0.2 s of simulated time.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "common/errors.h"
#include "common/output_folder.h"
#include "pipeline/number_text.h"
#include "pipeline/pipeline.h"
#include "scenario/scenario.h"
#include "support/scratch_folder.h"

namespace ferry::pipeline {
namespace {
namespace fs = std::filesystem;

const fs::path kScenarios = fs::path(FERRY_ASSETS_DIR) / "scenarios";

std::string slurp(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// A bundled scenario with `from` (which must occur) replaced by `to`, loaded from memory as if it
// were a file beside the original (so that its model paths resolve).
scenario::Scenario variant(const std::string& file, const std::string& from, const std::string& to) {
  std::string yaml = slurp(kScenarios / file);
  const std::size_t at = yaml.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) yaml.replace(at, from.size(), to);
  return scenario::load_scenario_text(yaml, kScenarios / ("variant_" + file));
}

// 0.2 s of simulated time is far too short for the plan's first round (each takes seconds).
scenario::Scenario hurried() { return variant("paper_sec5_ltl.yaml", "max_round_time: 60", "max_round_time: 0.2"); }

// Stands in for the viz glue: writes one file and records what it was given.
class RecordingDrawer : public FigureDrawer {
 public:
  FigureList draw(const scenario::Scenario&, const RunResult& run, const std::string& ts_dot, OutputFolder& out,
                  const std::function<void(const std::string&)>& progress) override {
    if (progress) progress("test figure");
    ++calls;
    dot = ts_dot;
    rounds_seen = static_cast<int>(run.trajectory.rounds.size());
    std::ofstream(out.file("figure.txt")) << "drawn\n";
    return {{{"figure.txt", "a test figure"}}, {"a test note"}};
  }
  int calls = 0;
  int rounds_seen = -1;
  std::string dot;
};

TEST(Pipeline, UnsatisfiableTasksStopAfterPlanning) {
  // a1 must stay in pi1 yet reach pi2.
  const scenario::Scenario s = variant("paper_sec5_ltl.yaml", "task: \"G F (red & F blue)\"", "task: \"G red & F blue\"");
  const RunResult result = run(s, Options{});
  const Report& report = result.report;
  EXPECT_EQ(report.status, RunStatus::kUnsatisfiable);
  EXPECT_STREQ(status_name(report.status), "unsatisfiable");
  EXPECT_TRUE(report.planned);
  EXPECT_EQ(report.plan_status, ltl::PlanStatus::kUnsatisfiable);
  EXPECT_NE(report.failure.find("G red & F blue"), std::string::npos) << report.failure;
  EXPECT_EQ(report.ts_states, 8u);  // Fig. 3: 32 -> 16 -> 8 states
  EXPECT_GT(report.ts_transitions, 0u);
  EXPECT_FALSE(report.verification_run);
  EXPECT_FALSE(report.verified);
  EXPECT_TRUE(report.rounds.empty());
  EXPECT_TRUE(result.trajectory.samples.empty());
  EXPECT_FALSE(result.verdict.has_value());
}

// A planning budget reached is not "unsatisfiable": report.md's Plan section shows the planner's
// status and message, and no TS counts (plan.json has zeros there, docs/planning.md).
TEST(Pipeline, ReportOfABudgetStopShowsNoTransitionSystemCounts) {
  const scenario::Scenario s = variant("paper_sec5_ltl.yaml", "task: \"G F (red & F blue)\"", "task: \"G red & F blue\"");
  RunResult result = run(s, Options{});
  ltl::Plan& plan = result.planned.plan;
  plan.status = ltl::PlanStatus::kBudgetExceeded;
  plan.message = "planning stopped: the memory budget of 1 MiB reached, with the TS at all 8 reachable states";
  plan.ts = ltl::TsCounts{};
  const std::string md = report_markdown(s, Options{}, result, {"plan.json"}, {});
  EXPECT_NE(md.find("Status **budget_exceeded**: planning stopped: the memory budget"), std::string::npos) << md;
  EXPECT_NE(md.find("Transition system (Def. 7): not counted to the end (the status above says how far the exploration got). "
                    "Büchi automaton: "),
            std::string::npos)
      << md;
  EXPECT_EQ(md.find("reachable 0"), std::string::npos) << md;
  EXPECT_NE(md.find("stopped at its time or memory budget"), std::string::npos) << md;
}

TEST(Pipeline, TimedOutRoundIsRecordedPerStageInMemory) {
  const scenario::Scenario s = hurried();
  const RunResult result = run(s, Options{});
  const Report& report = result.report;
  EXPECT_EQ(report.scenario, "paper-sec5-ltl");
  EXPECT_EQ(report.status, RunStatus::kFail);
  EXPECT_EQ(report.plan_status, ltl::PlanStatus::kSatisfied);
  EXPECT_DOUBLE_EQ(report.plan_cost, result.planned.plan.total_cost);
  EXPECT_GT(report.plan_cost, 0);
  EXPECT_EQ(report.ts_states, 8u);
  EXPECT_EQ(report.rounds_planned, static_cast<int>(result.planned.rounds.size()));
  ASSERT_EQ(report.rounds.size(), 1u);  // the run stops after the round that timed out
  EXPECT_EQ(report.rounds_run, 1);
  EXPECT_EQ(report.rounds_reached, 0);
  EXPECT_EQ(report.rounds[0].status, RoundStatus::kTimeout);
  EXPECT_NE(report.failure.find("ended timeout"), std::string::npos) << report.failure;
  // The verifier judged the samples it was given, and its minima are the Report's.
  ASSERT_TRUE(result.verdict.has_value());
  EXPECT_TRUE(report.verification_run);
  EXPECT_EQ(report.verdict, result.verdict->verdict);
  ASSERT_EQ(result.verdict->rounds.size(), 1u);
  const verify::ClearanceSummary& round_minimum = result.verdict->rounds[0].min_clearance;
  EXPECT_EQ(report.min_clearance.agent_agent, round_minimum.agent_agent);
  EXPECT_EQ(report.min_clearance.agent_object, round_minimum.agent_object);
  EXPECT_EQ(report.min_clearance.region_boundary, round_minimum.region_boundary);
  EXPECT_EQ(report.rounds[0].min_clearance.workspace, round_minimum.workspace);
  EXPECT_EQ(report.min_body_clearance,
            std::min({round_minimum.agent_agent, round_minimum.agent_object, round_minimum.object_object}));
  for (const verify::Violation& v : result.verdict->violations)
    EXPECT_NE(std::find(report.violated_clauses.begin(), report.violated_clauses.end(), v.clause), report.violated_clauses.end());
  EXPECT_GT(report.simulated_time, 0.19);
  EXPECT_LE(report.simulated_time, 0.21);
  EXPECT_GE(report.wall.plan, 0);
  EXPECT_GT(report.wall.simulate, 0);
  EXPECT_GT(report.wall.verify, 0);
  EXPECT_EQ(report.wall.figures, 0);  // no figures in memory
  EXPECT_GE(report.wall.total, report.wall.plan + report.wall.simulate + report.wall.verify);
  // Summaries only: the JSON line carries the outcome.
  const nlohmann::json summary = nlohmann::json::parse(summary_json(report, "somewhere"));
  EXPECT_EQ(summary["status"], "fail");
  EXPECT_EQ(summary["rounds_run"], 1);
  EXPECT_EQ(summary["output_dir"], "somewhere");
}

TEST(Pipeline, SameScenarioGivesTheSameRun) {
  const scenario::Scenario s = hurried();
  const RunResult first = run(s, Options{});
  const RunResult second = run(s, Options{});
  const std::vector<std::string> files = {"plan.json"};
  EXPECT_EQ(report_markdown(s, Options{}, first, files, {}), report_markdown(s, Options{}, second, files, {}));
  ASSERT_EQ(first.trajectory.samples.size(), second.trajectory.samples.size());
  EXPECT_EQ(first.trajectory.samples.back().q[0], second.trajectory.samples.back().q[0]);
}

TEST(Pipeline, WriteRunPutsEveryOutputAtTheEdgeAndCallsTheDrawer) {
  test::ScratchFolder scratch;
  const scenario::Scenario s = hurried();
  Options options;
  std::vector<std::string> progress;
  options.progress = [&](const std::string& line) { progress.push_back(line); };
  RunResult result = run(s, options);
  // Every stage says what it does; rounds are numbered from 0 as in report.md, with "k of n".
  ASSERT_EQ(progress.size(), 5u);
  EXPECT_EQ(progress[0].rfind("plan: building the transition system", 0), 0u) << progress[0];
  EXPECT_EQ(progress[1].rfind("plan: satisfied in ", 0), 0u) << progress[1];
  EXPECT_NE(progress[1].find("transition system 8 states, 16 transitions"), std::string::npos) << progress[1];
  EXPECT_EQ(progress[2].rfind("round 0 (1 of " + std::to_string(result.planned.rounds.size()) + ", prefix): timeout", 0), 0u) << progress[2];
  EXPECT_EQ(progress[3], "verify: strict verification of 1 round, " + grouped(result.trajectory.samples.size()) + " samples");
  EXPECT_EQ(progress[4].rfind("verify: ", 0), 0u) << progress[4];
  EXPECT_TRUE(fs::is_empty(scratch.path()));  // nothing written by the run itself

  RecordingDrawer drawer;
  const fs::path target = scratch / "out";
  {
    OutputFolder out(target, {"run", s.source.string()}, false);
    write_run(out, s, options, result, &drawer);
    out.commit();
  }
  EXPECT_EQ(drawer.calls, 1);
  ASSERT_EQ(progress.size(), 8u);
  EXPECT_EQ(progress[5].rfind("write: plan.json, ts.dot, trajectory.csv.json, trajectory.csv, verify.json in ", 0), 0u) << progress[5];
  EXPECT_EQ(progress[6], "test figure");  // the drawer's own lines, then the stage's total
  EXPECT_EQ(progress[7].rfind("figures: 1 file in ", 0), 0u) << progress[7];
  EXPECT_EQ(drawer.rounds_seen, 1);
  EXPECT_EQ(drawer.dot, slurp(target / "ts.dot"));
  EXPECT_NE(drawer.dot.find("digraph"), std::string::npos);
  for (const char* file : {"plan.json", "ts.dot", "trajectory.csv", "trajectory.csv.json", "verify.json", "figure.txt", "report.md", "timing.json"})
    EXPECT_TRUE(fs::is_regular_file(target / file)) << file;
  const std::string report = slurp(target / "report.md");
  EXPECT_NE(report.find("**Verdict: FAILED**"), std::string::npos) << report;
  EXPECT_NE(report.find("a test figure"), std::string::npos) << report;
  EXPECT_NE(report.find("- a test note"), std::string::npos) << report;
  EXPECT_NE(report.find("`figure.txt`"), std::string::npos) << report;
  EXPECT_GE(result.report.wall.figures, 0);
  const nlohmann::json timing = nlohmann::json::parse(slurp(target / "timing.json"));
  for (const char* key : {"plan", "planner", "simulate", "rounds", "verify", "figures", "total"}) EXPECT_TRUE(timing.contains(key)) << key;
}

// Counter lines within planning and verification: with counter_interval 0 every report of the planner
// and the verifier becomes a line, on progress_update when given, else among the other lines; the run
// itself is the same.
TEST(Pipeline, PlanningAndVerificationReportCounterLinesWithoutChangingTheRun) {
  const scenario::Scenario s = hurried();
  Options options;
  options.counter_interval = 0;
  std::vector<std::string> lines, updates;
  options.progress = [&](const std::string& line) { lines.push_back(line); };
  options.progress_update = [&](const std::string& line) { updates.push_back(line); };
  const RunResult counted = run(s, options);
  EXPECT_EQ(lines.size(), 5u);  // the stages' own lines, as without counters
  const std::size_t samples = counted.trajectory.samples.size();
  ASSERT_GT(samples, 2u);
  // The planner reports its breadth-first exploration from the first state on (the search of this
  // small product stays below the 1,024 nodes between reports).
  ASSERT_FALSE(updates.empty());
  EXPECT_EQ(updates[0].rfind("plan: exploring the transition system, 1 state discovered (at most ", 0), 0u) << updates[0];
  EXPECT_NE(updates[0].find("by Remark 2), 0 expanded, "), std::string::npos) << updates[0];
  EXPECT_NE(updates[0].find(" left"), std::string::npos) << updates[0];
  // Then the verifier after each sample but the last (the stage's verdict line follows it).
  std::vector<std::string> verify_lines;
  for (const std::string& line : updates)
    if (line.rfind("verify: ", 0) == 0) verify_lines.push_back(line);
  ASSERT_EQ(verify_lines.size(), samples - 1);
  EXPECT_EQ(verify_lines[0].rfind("verify: 1 of " + grouped(samples) + " samples checked, ETA ", 0), 0u) << verify_lines[0];
  EXPECT_EQ(verify_lines.back().rfind("verify: " + grouped(samples - 1) + " of " + grouped(samples) + " samples checked, ETA ", 0), 0u)
      << verify_lines.back();

  const RunResult silent = run(s, Options{});
  const std::vector<std::string> files = {"plan.json"};
  EXPECT_EQ(report_markdown(s, options, counted, files, {}), report_markdown(s, Options{}, silent, files, {}));
  EXPECT_EQ(verify::report_json(*counted.verdict), verify::report_json(*silent.verdict));

  // Without progress_update the counter lines are plain lines among the others.
  options.progress_update = nullptr;
  lines.clear();
  run(s, options);
  EXPECT_EQ(lines.size(), 5u + updates.size());
}

// report.md's Execution table shows what the simulator recorded per round: the times to goal (median,
// worst and per agent), the stall escapes (when, which agents, what) and the splits into sub-rounds.
// The hurried round records none of them in its 0.2 s; the records of a longer run are put into it.
TEST(Pipeline, ReportShowsEachRoundsTimesToGoalEscapesAndSubRounds) {
  const scenario::Scenario s = hurried();
  RunResult result = run(s, Options{});
  ASSERT_EQ(result.trajectory.rounds.size(), 1u);
  const std::vector<std::string> files = {"plan.json"};
  EXPECT_NE(report_markdown(s, Options{}, result, files, {}).find("| 0 | – | – | none | one piece |"), std::string::npos);

  scenario::RoundRecord& round = result.trajectory.rounds[0];
  ASSERT_EQ(s.agents.size(), 2u);
  round.time_to_goal = {21.5, 20.25};
  round.escapes = {{3.5, {0, 1}, "escape 1: goal metric leaning 45 deg left, anisotropy 0.31250000000000001"},
                   {9.25, {1}, "escape 2: goal metric leaning 45 deg left, anisotropy 0.4"}};
  round.sub_rounds = {{12.0, {0}, "timeout after 12 s"}};
  const std::string md = report_markdown(s, Options{}, result, files, {});
  EXPECT_NE(md.find("## Execution"), std::string::npos);
  EXPECT_NE(md.find("| 0 | 20.875 / 21.500 | a1 21.500, a2 20.250 | t = 3.500 s, a1, a2: escape 1: goal metric "
                    "leaning 45 deg left, anisotropy 0.3125; t = 9.250 s, a2: escape 2: goal metric leaning 45 deg "
                    "left, anisotropy 0.4 | from t = 12.000 s a1 (timeout after 12 s) |"),
            std::string::npos)
      << md;
}

TEST(NumberText, ReadableNumbersShortensDecimalsAndKeepsNamesAndIntegers) {
  EXPECT_EQ(readable_numbers("gravity [0, 0, -9.8100000000000005] m/s^2"), "gravity [0, 0, -9.81] m/s^2");
  EXPECT_EQ(readable_numbers("bound [98.207027347239887, 2360.3233955653182] on 16384 grid points."), "bound [98.21, 2360] on 16384 grid points.");
  EXPECT_EQ(readable_numbers("a1 transport o1 pi1->pi5 at 1.2345678e-05 s"), "a1 transport o1 pi1->pi5 at 1.235e-05 s");
  EXPECT_EQ(readable_numbers("model rover_v1.25 and 1.2.3, 0x1e5"), "model rover_v1.25 and 1.2.3, 0x1e5");
  EXPECT_EQ(readable_numbers("ended at 3.14159."), "ended at 3.142.");
  EXPECT_EQ(readable_numbers(""), "");
  EXPECT_EQ(duration_text(59.4), "59 s");
  EXPECT_EQ(duration_text(185), "3 min 5 s");
}

TEST(Pipeline, WithoutADrawerThereAreNoFigures) {
  test::ScratchFolder scratch;
  const scenario::Scenario s = variant("paper_sec5_ltl.yaml", "task: \"G F (red & F blue)\"", "task: \"G red & F blue\"");
  RunResult result = run(s, Options{});
  const fs::path target = scratch / "out";
  {
    OutputFolder out(target, {"run", s.source.string()}, false);
    write_run(out, s, Options{}, result, nullptr);
    out.commit();
  }
  for (const char* file : {"plan.json", "ts.dot", "report.md", "timing.json"}) EXPECT_TRUE(fs::is_regular_file(target / file)) << file;
  for (const char* file : {"trajectory.csv", "verify.json"}) EXPECT_FALSE(fs::exists(target / file)) << file;
  const std::string report = slurp(target / "report.md");
  EXPECT_EQ(report.find("## Figures"), std::string::npos) << report;
  EXPECT_NE(report.find("Not run: nothing was simulated."), std::string::npos) << report;
}

TEST(Pipeline, BadInputThrowsBeforeAnyWork) {
  const scenario::Scenario ltl = scenario::load_scenario(kScenarios / "paper_sec5_ltl.yaml");
  Options options;
  options.cycles = 0;
  EXPECT_THROW(run(ltl, options), InputError);
  options.cycles = 1001;
  EXPECT_THROW(run(ltl, options), InputError);
  // A scenario with explicit rounds has nothing to plan against an automaton.
  const scenario::Scenario explicit_rounds = scenario::load_scenario(kScenarios / "paper_sec5_transitions.yaml");
  options = {};
  options.automaton = "any.hoa";
  try {
    run(explicit_rounds, options);
    ADD_FAILURE() << "no error";
  } catch (const InputError& error) {
    EXPECT_NE(std::string(error.what()).find("lists its rounds explicitly"), std::string::npos) << error.what();
  }
  // Its rounds are taken as they are.
  const PlannedRounds planned = plan_rounds(explicit_rounds, Options{});
  EXPECT_FALSE(planned.from_plan);
  EXPECT_EQ(planned.rounds.size(), explicit_rounds.rounds.size());
  EXPECT_EQ(planned.part, std::vector<std::string>(explicit_rounds.rounds.size(), "scenario"));
}

TEST(Pipeline, RunScenarioFileRefusesAFolderHoldingOtherFiles) {
  test::ScratchFolder scratch;
  const fs::path occupied = scratch / "occupied";
  fs::create_directory(occupied);
  std::ofstream(occupied / "mine.txt") << "a user's file\n";
  fs::path output_dir;
  FolderOptions folder;
  folder.output_dir = occupied;
  EXPECT_THROW(run_scenario_file(kScenarios / "paper_sec5_ltl.yaml", Options{}, folder, nullptr, output_dir), InputError);
  EXPECT_EQ(slurp(occupied / "mine.txt"), "a user's file\n");
  EXPECT_EQ(std::distance(fs::directory_iterator(occupied), fs::directory_iterator{}), 1);
}

}  // namespace
}  // namespace ferry::pipeline
