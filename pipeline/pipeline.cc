#include "pipeline/pipeline.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include "common/atomic_file.h"
#include "common/errors.h"
#include "ltl/planning/plan_io.h"
#include "navfn/round_executor.h"
#include "pipeline/number_text.h"
#include "planning_bridge/plan_problem.h"
#include "scenario/plan_actions.h"

namespace ferry::pipeline {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point start) { return std::chrono::duration<double>(Clock::now() - start).count(); }

void require_valid(const Options& options) {
  require_input(options.cycles >= 1 && options.cycles <= 1000, "--cycles must be from 1 to 1000 (got " + std::to_string(options.cycles) + ")");
}

double body_clearance(const verify::ClearanceSummary& c) { return std::min({c.agent_agent, c.agent_object, c.object_object}); }

// Per kind, the smaller of the two.
void lower_to(verify::ClearanceSummary& into, const verify::ClearanceSummary& c) {
  into.agent_agent = std::min(into.agent_agent, c.agent_agent);
  into.agent_object = std::min(into.agent_object, c.agent_object);
  into.object_object = std::min(into.object_object, c.object_object);
  into.region_boundary = std::min(into.region_boundary, c.region_boundary);
  into.region_containment = std::min(into.region_containment, c.region_containment);
  into.workspace = std::min(into.workspace, c.workspace);
  into.self_contact = std::min(into.self_contact, c.self_contact);
  into.joint_limit = std::min(into.joint_limit, c.joint_limit);
}

// ts.dot holds the whole reachable TS, so only one explored to the end and within the DOT limits.
bool ts_dot_fits(const PlannedRounds& planned) {
  const ltl::TsCounts& ts = planned.plan.ts;
  return planned.from_plan && planned.plan.status != ltl::PlanStatus::kBudgetExceeded &&
         ts.reachable <= static_cast<std::uint64_t>(ltl::kMaxDotStates) && ts.transitions <= ltl::kMaxDotTransitions;
}

// The Report's fields that follow from the stages' values.
Report summarize(const scenario::Scenario& s, const RunResult& run) {
  Report report;
  report.scenario = s.name;
  const PlannedRounds& planned = run.planned;
  report.planned = planned.from_plan;
  report.rounds_planned = static_cast<int>(planned.rounds.size());
  if (planned.from_plan) {
    report.plan_status = planned.plan.status;
    report.plan_cost = planned.plan.total_cost;
    report.ts_states = planned.plan.ts.reachable;
    report.ts_transitions = planned.plan.ts.transitions;
    report.plan_states = static_cast<int>(planned.plan.prefix.size() + planned.plan.suffix.size());
    if (planned.plan.status != ltl::PlanStatus::kSatisfied) {
      report.status = RunStatus::kUnsatisfiable;
      report.failure = std::string("no plan: ") + ltl::status_name(planned.plan.status) + ": " + planned.plan.message;
      return report;
    }
  }
  const scenario::Trajectory& trajectory = run.trajectory;
  report.rounds_run = static_cast<int>(trajectory.rounds.size());
  for (const scenario::RoundRecord& record : trajectory.rounds) {
    RoundResult round;
    round.index = record.index;
    round.status = record.status;
    round.detail = record.detail;
    round.t_start = record.t_start;
    round.t_end = record.t_end;
    report.rounds_reached += round_succeeded(round.status);
    report.rounds.push_back(std::move(round));
  }
  report.simulated_time = trajectory.samples.empty() ? 0 : trajectory.samples.back().t;
  report.min_body_clearance = std::numeric_limits<double>::infinity();
  if (run.verdict) {
    const verify::Report& verdict = *run.verdict;
    report.verification_run = true;
    report.verdict = verdict.verdict;
    report.verified = verdict.pass;
    for (const verify::RoundReport& r : verdict.rounds) {
      report.min_body_clearance = std::min(report.min_body_clearance, body_clearance(r.min_clearance));
      lower_to(report.min_clearance, r.min_clearance);
      if (r.index >= 0 && r.index < report.rounds_run) {
        report.rounds[r.index].verified = r.pass;
        report.rounds[r.index].min_clearance = r.min_clearance;
      }
    }
    for (const verify::Violation& v : verdict.violations)
      if (std::find(report.violated_clauses.begin(), report.violated_clauses.end(), v.clause) == report.violated_clauses.end())
        report.violated_clauses.push_back(v.clause);
  }
  if (report.rounds_reached < report.rounds_planned) {
    const scenario::RoundRecord& last = trajectory.rounds.back();
    report.status = RunStatus::kFail;
    report.failure = "round " + std::to_string(last.index) + " (" + scenario::describe_round(s, last.actions) + ") ended " + status_name(last.status) +
                     (last.detail.empty() ? "" : ": " + last.detail) + "; the run stopped there";
  } else if (!report.verified) {
    report.status = RunStatus::kFail;
    report.failure = std::string("strict verification: ") + verify::verdict_name(run.verdict->verdict) + ", " +
                     plural(run.verdict->violations.size(), "violation") + ", " + std::to_string(run.verdict->unproven.size()) +
                     " unproven (see verify.json)";
  } else {
    report.status = RunStatus::kPass;
  }
  return report;
}

// Where a stage's counter lines go: progress_update, else progress.
const std::function<void(const std::string&)>& counter_lines(const Options& options) {
  return options.progress_update ? options.progress_update : options.progress;
}

// The progress line after planning: what will run and how large the system was.
std::string plan_progress(const PlannedRounds& planned, double seconds) {
  if (!planned.from_plan) return "plan: the scenario lists " + plural(planned.rounds.size(), "round") + "; nothing to plan";
  const ltl::Plan& p = planned.plan;
  std::string line = std::string("plan: ") + ltl::status_name(p.status) + " in " + fixed(seconds, 1) + " s";
  if (p.status == ltl::PlanStatus::kSatisfied) {
    const std::size_t cycles = p.suffix.empty() ? 0 : (planned.rounds.size() - p.prefix.size()) / p.suffix.size();
    line += ": " + plural(planned.rounds.size(), "round") + " to run (prefix " + std::to_string(p.prefix.size()) + ", then " +
            std::to_string(p.suffix.size()) + " x " + plural(cycles, "cycle") + ")";
  }
  return line + "; transition system " + grouped(p.ts.reachable) + " states, " + grouped(p.ts.transitions) + " transitions";
}

}  // namespace

const char* status_name(RunStatus status) {
  switch (status) {
    case RunStatus::kPass: return "pass";
    case RunStatus::kFail: return "fail";
    case RunStatus::kUnsatisfiable: return "unsatisfiable";
  }
  return "fail";
}

PlannedRounds plan_rounds(const scenario::Scenario& s, const Options& options) {
  PlannedRounds result;
  require_input(options.automaton.empty() || s.rounds.empty(),
                "--automaton " + options.automaton.string() + ": the scenario " + s.source.string() +
                    " lists its rounds explicitly, so there is nothing to plan");
  if (!s.rounds.empty()) {
    result.rounds = s.rounds;
    result.part.assign(s.rounds.size(), "scenario");
    return result;
  }
  result.from_plan = true;
  result.problem = planning_bridge::planning_problem_from(s);
  result.plan = planning_bridge::plan_for(result.problem, options.automaton,
                                          planning_bridge::planning_progress(result.problem, options.counter_interval, counter_lines(options)));
  if (result.plan.status != ltl::PlanStatus::kSatisfied) return result;
  std::vector<Round> prefix, suffix;
  ltl::plan_rounds(result.plan, prefix, suffix);
  result.rounds = prefix;
  result.part.assign(prefix.size(), "prefix");
  for (int c = 1; c <= options.cycles; ++c) {
    result.rounds.insert(result.rounds.end(), suffix.begin(), suffix.end());
    result.part.insert(result.part.end(), suffix.size(), "cycle " + std::to_string(c));
  }
  return result;
}

scenario::Trajectory simulate(const scenario::Scenario& s, const PlannedRounds& planned, const Options& options) {
  navfn::ExecutorOptions executor;
  const auto start = Clock::now();
  const std::size_t total = planned.rounds.size();
  executor.on_round_end = [&](const scenario::RoundRecord& record) {
    if (!options.progress) return;
    const double wall = seconds_since(start);
    // Rounds are numbered from 0 as in report.md's table; "k of n" counts them.
    const std::size_t done = static_cast<std::size_t>(record.index) + 1;
    const bool last = done == total || !round_succeeded(record.status);
    options.progress("round " + std::to_string(record.index) + " (" + std::to_string(done) + " of " + std::to_string(total) + ", " +
                     planned.part[record.index] + "): " + status_name(record.status) + (record.detail.empty() ? "" : " (" + record.detail + ")") +
                     ", simulated " + fixed(record.t_end, 2) + " s, real-time factor " + fixed(wall > 0 ? record.t_end / wall : 0, 1) +
                     (last ? "" : ", " + eta_text(wall / done * (total - done))));
  };
  return navfn::run_rounds(s, planned.rounds, executor);
}

verify::Report verify_rounds(const scenario::Scenario& s, const PlannedRounds& planned, const scenario::Trajectory& trajectory,
                             const verify::SampleProgress& progress) {
  verify::Options strict;
  strict.strict = true;
  const std::vector<scenario::Round> attempted(planned.rounds.begin(), planned.rounds.begin() + trajectory.rounds.size());
  return verify::verify(s, trajectory, attempted, strict, progress);
}

RunResult run(const scenario::Scenario& s, const Options& options) {
  require_valid(options);
  const auto say = [&](const std::string& line) {
    if (options.progress) options.progress(line);
  };
  const auto start = Clock::now();
  RunResult result;
  StageTimes wall;
  if (s.rounds.empty()) say("plan: building the transition system and searching the product with the tasks' automaton");
  result.planned = plan_rounds(s, options);
  wall.plan = seconds_since(start);
  say(plan_progress(result.planned, wall.plan));
  if (!result.planned.from_plan || result.planned.plan.status == ltl::PlanStatus::kSatisfied) {
    auto t0 = Clock::now();
    result.trajectory = simulate(s, result.planned, options);
    wall.simulate = seconds_since(t0);
    say("verify: strict verification of " + plural(result.trajectory.rounds.size(), "round") + ", " +
        grouped(result.trajectory.samples.size()) + " samples");
    t0 = Clock::now();
    result.verdict = verify_rounds(s, result.planned, result.trajectory,
                                   counted_progress("verify", "samples checked", options.counter_interval, counter_lines(options)));
    wall.verify = seconds_since(t0);
    const verify::Report& verdict = *result.verdict;
    say(std::string("verify: ") + verify::verdict_name(verdict.verdict) + ", " + plural(verdict.violations.size(), "violation") + ", " +
        std::to_string(verdict.unproven.size()) + " unproven, in " + fixed(wall.verify, 1) + " s");
  }
  result.report = summarize(s, result);
  wall.total = seconds_since(start);
  result.report.wall = wall;
  return result;
}

void write_run(OutputFolder& out, const scenario::Scenario& s, const Options& options, RunResult& run, FigureDrawer* figures) {
  const auto start = Clock::now();
  const PlannedRounds& planned = run.planned;
  json timing;
  timing["plan"] = run.report.wall.plan;
  std::string ts_dot;
  if (planned.from_plan) {
    ltl::write_plan_json(out.file("plan.json"), planned.problem, planned.plan, false);
    if (ts_dot_fits(planned)) {
      ts_dot = ltl::transition_system_dot(planned.problem, &planned.plan);
      write_file_atomically(out.file("ts.dot"), ts_dot);
    }
    timing["planner"] = {{"translate", planned.plan.timing.translate}, {"search", planned.plan.timing.search}, {"total", planned.plan.timing.total}};
  }
  if (run.verdict) {
    timing["simulate"] = run.report.wall.simulate;
    json rounds_wall = json::array();
    for (const scenario::RoundRecord& r : run.trajectory.rounds) rounds_wall.push_back(r.wall_time);
    timing["rounds"] = rounds_wall;
    out.file("trajectory.csv.json");  // the sidecar write_trajectory puts beside the CSV
    scenario::write_trajectory(out.file("trajectory.csv"), s, run.trajectory);
    timing["verify"] = run.report.wall.verify;
    write_file_atomically(out.file("verify.json"), verify::report_json(*run.verdict));
  }
  if (options.progress) {
    std::string written;
    for (const std::string& file : out.written_files()) written += (written.empty() ? "" : ", ") + file;
    options.progress("write: " + written + " in " + fixed(seconds_since(start), 1) + " s");
  }
  const auto figures_start = Clock::now();
  const FigureList drawn = figures ? figures->draw(s, run, ts_dot, out, options.progress) : FigureList{};
  run.report.wall.figures = seconds_since(figures_start);
  if (figures && options.progress)
    options.progress("figures: " + plural(drawn.files.size(), "file") + " in " + fixed(run.report.wall.figures, 1) + " s" +
                     (drawn.notes.empty() ? "" : ", " + plural(drawn.notes.size(), "note") + " in report.md"));
  timing["figures"] = run.report.wall.figures;
  run.report.wall.total += seconds_since(start);
  timing["total"] = run.report.wall.total;
  write_file_atomically(out.file("report.md"), report_markdown(s, options, run, out.written_files(), drawn));
  write_file_atomically(out.file("timing.json"), timing.dump(2) + "\n");
}

std::string summary_json(const Report& r, const fs::path& output_dir) {
  return json{{"scenario", r.scenario},
              {"status", status_name(r.status)},
              {"failure", r.failure},
              {"plan_states", r.plan_states},
              {"rounds_planned", r.rounds_planned},
              {"rounds_run", r.rounds_run},
              {"rounds_reached", r.rounds_reached},
              {"verified", r.verified},
              {"min_clearance", std::isfinite(r.min_body_clearance) ? json(r.min_body_clearance) : json(nullptr)},
              {"simulated_time", r.simulated_time},
              {"wall_time", r.wall.total},
              {"output_dir", output_dir.string()}}
      .dump();
}

Report run_scenario_file(const fs::path& scenario_path, const Options& options, const FolderOptions& folder, FigureDrawer* figures,
                         fs::path& output_dir) {
  const auto start = Clock::now();
  require_valid(options);
  const scenario::Scenario s = scenario::load_scenario(scenario_path);
  output_dir = folder.output_dir.empty() ? fs::path("out") / s.name : folder.output_dir;
  OutputFolder out(output_dir, {"run", fs::absolute(scenario_path).lexically_normal().string()}, folder.force);
  const double before_run = seconds_since(start);
  RunResult result = run(s, options);
  result.report.wall.total += before_run;
  write_run(out, s, options, result, figures);
  out.commit();
  return result.report;
}

}  // namespace ferry::pipeline
