#include "apps/run_pipeline.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "apps/plan_problem.h"
#include "common/atomic_file.h"
#include "common/errors.h"
#include "common/output_folder.h"
#include "ltl/plan_io.h"
#include "ltl/planner.h"
#include "navfn/round_executor.h"
#include "scenario/plan_actions.h"
#include "scenario/scenario.h"
#include "scenario/trajectory.h"
#include "verify/verifier.h"
#ifdef FERRY_WITH_RENDERING
#include "viz/figures.h"
#include "viz/renderer.h"
#include "viz/ts_graph.h"
#endif

namespace ferry::app {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

std::string fixed(double value, int digits) {
  if (!std::isfinite(value)) return "–";
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.*f", digits, value);
  return buffer;
}

struct PlannedRounds {
  bool from_plan = false;
  ltl::PlanningProblem problem;
  ltl::Plan plan;
  std::vector<scenario::Round> rounds;
  std::vector<std::string> part;  // per round: "prefix", "cycle 1", …, or "scenario"
  bool ts_dot_written = false;     // ts.dot exists (a TS within the DOT limits, ltl/plan_io.h)
};

PlannedRounds plan_rounds_for(const scenario::Scenario& s, int cycles, const fs::path& automaton) {
  PlannedRounds result;
  require_input(automaton.empty() || s.rounds.empty(),
                "--automaton " + automaton.string() + ": the scenario " + s.source.string() +
                    " lists its rounds explicitly, so there is nothing to plan");
  if (!s.rounds.empty()) {
    result.rounds = s.rounds;
    result.part.assign(s.rounds.size(), "scenario");
    return result;
  }
  result.from_plan = true;
  result.problem = planning_problem_from(s);
  result.plan = plan_for(result.problem, automaton);
  if (result.plan.status != ltl::PlanStatus::kSatisfied) return result;
  std::vector<ltl::PlanRound> prefix, suffix;
  ltl::plan_rounds(result.plan, prefix, suffix);
  for (const ltl::PlanRound& round : prefix) {
    result.rounds.push_back(to_scenario_round(round));
    result.part.push_back("prefix");
  }
  for (int c = 1; c <= cycles; ++c) {
    for (const ltl::PlanRound& round : suffix) {
      result.rounds.push_back(to_scenario_round(round));
      result.part.push_back("cycle " + std::to_string(c));
    }
  }
  return result;
}

bool moves(const scenario::Round& round) {
  return std::any_of(round.begin(), round.end(), [](const scenario::Action& a) {
    return a.type == scenario::ActionType::kGoto || a.type == scenario::ActionType::kTransport;
  });
}

double body_clearance(const verify::ClearanceSummary& c) { return std::min({c.agent_agent, c.agent_object, c.object_object}); }

struct FigureList {
  std::vector<std::pair<std::string, std::string>> files;  // (file, caption)
  std::vector<std::string> notes;
};

#ifdef FERRY_WITH_RENDERING
// Figures are drawn from this run's own outputs. One that cannot be drawn (a round without samples,
// a graph past viz's limits) becomes a note in the report: every outcome of a run ends in a report.
void draw_figure(FigureList& figures, const std::string& what, const std::function<void()>& draw) {
  try {
    draw();
  } catch (const InputError& error) {
    figures.notes.push_back(what + " skipped: " + error.what());
  }
}

FigureList make_figures(OutputFolder& out, const scenario::Scenario& s, const scenario::Trajectory& trajectory,
                        const PlannedRounds& planned, const RunOptions& options) {
  FigureList figures;
  const ltl::TsCounts& ts = planned.plan.ts;
  const bool drawable_whole = ts.reachable <= static_cast<std::uint64_t>(viz::kMaxDrawnStates) && ts.transitions <= static_cast<std::uint64_t>(viz::kMaxDrawnEdges);
  if (!(planned.ts_dot_written && drawable_whole) && planned.plan.status == ltl::PlanStatus::kSatisfied) {
    draw_figure(figures, "Fig. 3", [&] {
      const viz::NeighbourhoodSummary n = viz::render_plan_neighbourhood(planned.problem, planned.plan, out.file("fig3.png"));
      figures.files.push_back({"fig3.png", "The plan's neighbourhood in the transition system (Fig. 3): its " + std::to_string(n.plan_states) +
                                               " states and " + std::to_string(n.successors_drawn) + " of their direct successors; the TS has " +
                                               std::to_string(n.reachable) + " reachable states and " + std::to_string(n.transitions) +
                                               " transitions, too many to draw whole (" + std::to_string(n.successors_left_out) + " rounds from plan states not drawn)"});
    });
  } else if (planned.ts_dot_written) {
    if (!drawable_whole) {
      figures.notes.push_back("Fig. 3 skipped: the transition system has " + std::to_string(ts.reachable) + " reachable states and " +
                              std::to_string(ts.transitions) + " transitions, more than Graphviz draws readably (" +
                              std::to_string(viz::kMaxDrawnStates) + " states, " + std::to_string(viz::kMaxDrawnEdges) + " edges); ts.dot has it all");
    } else {
      draw_figure(figures, "Fig. 3", [&] {
        // Without a plan (unsatisfiable) the graph is drawn unmarked.
        const bool marked = planned.plan.status == ltl::PlanStatus::kSatisfied;
        const viz::TsGraphSummary graph =
            viz::render_transition_system(out.file("ts.dot"), marked ? out.file("plan.json") : fs::path(), out.file("fig3.png"));
        figures.files.push_back({"fig3.png", "The transition system (Fig. 3): " + std::to_string(graph.states) + " reachable states, " +
                                                 std::to_string(graph.transitions) + " transitions; initial state green" +
                                                 (marked ? ", plan in blue" : "")});
      });
    }
  }
  if (trajectory.samples.empty()) return figures;
  try {
    viz::FigureOptions figure;
    std::vector<int> snapshot_rounds;
    for (std::size_t k = 0; k < trajectory.rounds.size(); ++k) {
      if (!moves(trajectory.rounds[k].actions)) continue;
      const std::string name = "fig2_round" + std::to_string(k) + ".png";
      draw_figure(figures, "Fig. 2 of round " + std::to_string(k), [&] {
        viz::write_image(out.file(name), viz::render_round_paths(s, trajectory, static_cast<int>(k), figure));
        figures.files.push_back({name, "Round " + std::to_string(k) + " (Fig. 2 style): " + scenario::describe_round(s, trajectory.rounds[k].actions)});
        if (snapshot_rounds.size() < 2) snapshot_rounds.push_back(static_cast<int>(k));
      });
    }
    if (!snapshot_rounds.empty()) {
      draw_figure(figures, "Fig. 4", [&] {
        viz::write_image(out.file("fig4.png"), viz::render_round_snapshots(s, trajectory, snapshot_rounds, figure));
        figures.files.push_back({"fig4.png", "Snapshots (start, middle, end) of the first motion rounds (Fig. 4 style)"});
      });
    }
    draw_figure(figures, "The time series", [&] {
      viz::write_image(out.file("timeseries.png"), viz::render_timeseries(s, trajectory, figure));
      figures.files.push_back({"timeseries.png", "phi(t), V(t) and the minimum clearance per round"});
    });
    if (options.video) {
      viz::VideoOptions video;
      // At most 30 s of video (900 frames at 30 fps): long runs play faster than real time. Frames
      // are anti-aliased like the still figures (about 8 ms a frame, docs/figures.md).
      const double duration = trajectory.samples.back().t - trajectory.samples.front().t;
      video.speed = std::max(1.0, duration / 30.0);
      draw_figure(figures, "The video", [&] {
        const viz::VideoReport report = viz::write_trajectory_video(out.file("video.mp4"), s, trajectory, figure, video);
        figures.files.push_back({"video.mp4", "Animation of the whole run (" + std::to_string(report.frames) + " frames, " + report.codec +
                                                  ", " + fixed(video.speed, 1) + "x real time)"});
      });
    }
  } catch (const viz::RenderUnavailable& error) {
    figures.notes.push_back(std::string("figures skipped: rendering is unavailable on this machine (") + error.what() + ")");
  }
  return figures;
}
#else
FigureList make_figures(OutputFolder&, const scenario::Scenario&, const scenario::Trajectory&, const PlannedRounds&,
                        const RunOptions&) {
  return {{}, {"figures skipped: this build has rendering switched off (FERRY_WITH_RENDERING=OFF)"}};
}
#endif

std::string state_text(const ltl::PlanningProblem& problem, const ltl::TsState& state) {
  std::string text = "(";
  for (int region : state.agent_region) text += problem.regions[region] + ", ";
  for (int region : state.object_region) text += problem.regions[region] + ", ";
  for (std::size_t i = 0; i < state.grasp.size(); ++i)
    text += "AG" + std::to_string(i + 1) + "," + std::to_string(state.grasp[i] + 1) + (i + 1 < state.grasp.size() ? ", " : "");
  return text + ")";
}

std::string plural(std::size_t n, const std::string& word) { return std::to_string(n) + " " + word + (n == 1 ? "" : "s"); }

// Advice for each outcome that is not a pass, so that every report says what to try next.
std::string what_to_try(const PlannedRounds& planned, const scenario::Trajectory& trajectory, const RunSummary& summary) {
  if (summary.status == "unsatisfiable") {
    if (planned.plan.status == ltl::PlanStatus::kBudgetExceeded)
      return "The planner stopped at its time or memory budget before it could decide (see Plan). The transition system grows "
             "as K^(N+M)(M+1)^N: try fewer regions, agents or objects, or plan against a smaller automaton with `--automaton`.";
    return "No run of the transition system satisfies all tasks together. Read each task against its labels (a service holds only "
           "where its owner is), remember that after each round at most one agent and one object are in a region (Def. 7 (i)) and "
           "that an object moves only when an agent carries it; plan with one task at a time to find the conflict "
           "(`ferry ltl 'FORMULA'` shows one task's automaton).";
  }
  if (summary.status != "fail") return "";
  if (summary.rounds_reached < summary.rounds_planned && !trajectory.rounds.empty()) {
    const std::string& status = trajectory.rounds.back().status;
    if (status == "timeout")
      return "The round did not reach its goals within simulation.max_round_time: raise it or the gain control.k, and run "
             "`ferry check` on the scenario, which also checks that the joints' URDF effort limits hold each load against gravity.";
    if (status == "stuck")
      return "The agents stopped short of their goals (a local minimum of the navigation function, or agents blocking each "
             "other): try a larger control.kappa, regions farther apart or other start regions; the round's figure shows where "
             "they stopped.";
    if (status == "collision")
      return "Two bodies touched: try a smaller simulation.dt, a larger simulation.epsilon or more room between the regions; the "
             "Rounds table gives each round's clearances.";
    return "See the failed round's detail in the Rounds table.";
  }
  return "The verifier's violations are listed under Verification (all of them in verify.json); `ferry verify SCENARIO "
         "trajectory.csv` checks them again. A smaller simulation.sample_period gives denser samples, between which clearance "
         "is easier to prove.";
}

std::string report_markdown(const scenario::Scenario& s, int cycles, const PlannedRounds& planned, const scenario::Trajectory& trajectory,
                            const std::vector<std::string>& files,
                            const verify::Report* verdict, const FigureList& figures, const RunSummary& summary) {
  std::ostringstream md;
  md << "# Ferry run: " << s.name << "\n\n";
  md << "**Verdict: " << (summary.status == "pass" ? "PASS" : "FAILED") << "** — ";
  if (summary.status == "pass")
    md << "every round reached its goals and passed strict verification.\n\n";
  else
    md << summary.failure << "\n\n";
  if (const std::string advice = what_to_try(planned, trajectory, summary); !advice.empty()) md << "**What to try:** " << advice << "\n\n";
  md << "Scenario `" << s.source.filename().string() << "` (seed " << s.simulation.seed << "): " << plural(s.agents.size(), "agent") << ", "
     << plural(s.objects.size(), "object") << ", " << plural(s.regions.size(), "region") << "; kappa " << s.control.kappa << ", k " << s.control.k
     << ", d " << s.control.d << "; dt " << s.simulation.dt << " s, epsilon " << s.simulation.epsilon << " m.\n\n";
  for (const scenario::Agent& a : s.agents) md << "- agent " << a.name << " starts in " << s.regions[a.start_region].name << (a.task.empty() ? "" : ", task `" + a.task + "`") << "\n";
  for (const scenario::Object& o : s.objects) md << "- object " << o.name << " starts in " << s.regions[o.start_region].name << (o.task.empty() ? "" : ", task `" + o.task + "`") << "\n";
  md << "\n## Plan\n\n";
  if (!planned.from_plan) {
    md << "The scenario lists its rounds explicitly; no planning.\n\n";
  } else {
    const ltl::Plan& p = planned.plan;
    if (!p.automaton_source.empty())
      md << "Specification: the automaton `" << p.automaton_source << "` (`--automaton`); the tasks above are not used.\n\n";
    md << "Status **" << ltl::status_name(p.status) << "**" << (p.message.empty() ? "" : ": " + p.message) << ".\n\n";
    md << "Transition system (Def. 7): bound K^(N+M)(M+1)^N = " << p.ts.bound << ", one agent and one object per region "
       << p.ts.occupancy << ", reachable " << p.ts.reachable << ", transitions " << p.ts.transitions << ". Büchi automaton: "
       << p.automaton_states << " states, " << p.acceptance_sets << " acceptance sets; product states explored "
       << p.product_states << ".\n\n";
    if (p.status == ltl::PlanStatus::kSatisfied) {
      md << "Cost: prefix " << p.prefix_cost << " + beta " << p.beta << " x suffix " << p.suffix_cost << " = " << p.total_cost << ".\n\n";
      md << "Prefix: ";
      for (const ltl::TsState& st : p.prefix) md << state_text(planned.problem, st) << " ";
      md << "\n\nSuffix (repeated): ";
      for (const ltl::TsState& st : p.suffix) md << state_text(planned.problem, st) << " ";
      md << "\n\nExecuted: the prefix, then the suffix " << cycles << (cycles == 1 ? " time" : " times") << ": "
         << summary.rounds_planned << " rounds in all.\n\n";
    }
  }
  md << "## Rounds\n\n";
  md << "| # | part | actions | status | t start (s) | t end (s) | agent–agent (m) | agent–object (m) | region boundary (m) | verified |\n";
  md << "|---|---|---|---|---|---|---|---|---|---|\n";
  for (std::size_t k = 0; k < planned.rounds.size(); ++k) {
    md << "| " << k << " | " << planned.part[k] << " | " << scenario::describe_round(s, planned.rounds[k]) << " | ";
    if (k < trajectory.rounds.size()) {
      const scenario::RoundRecord& r = trajectory.rounds[k];
      md << r.status << (r.detail.empty() ? "" : " (" + r.detail + ")") << " | " << fixed(r.t_start, 3) << " | " << fixed(r.t_end, 3) << " | ";
      if (verdict && k < verdict->rounds.size()) {
        const verify::RoundReport& v = verdict->rounds[k];
        md << fixed(v.min_clearance.agent_agent, 4) << " | " << fixed(v.min_clearance.agent_object, 4) << " | "
           << fixed(v.min_clearance.region_boundary, 4) << " | " << (v.pass ? "pass" : "FAIL") << " |\n";
      } else {
        md << "– | – | – | – |\n";
      }
    } else {
      md << "not run | – | – | – | – | – | – |\n";
    }
  }
  md << "\nClearances are the smallest over the round (from the verifier); a held object counts as part of its carrier.\n\n";
  md << "## Verification\n\n";
  if (!verdict) {
    md << "Not run: nothing was simulated.\n\n";
  } else {
    md << "Mode **" << verify::mode_name(verdict->mode) << "** (clearance proven over every interval between samples), "
       << verdict->samples << " samples: **" << (verdict->pass ? "pass" : "fail") << "**, " << verdict->violations.size()
       << " violations.\n\n";
    const std::size_t shown = std::min<std::size_t>(verdict->violations.size(), 10);
    for (std::size_t v = 0; v < shown; ++v) {
      const verify::Violation& x = verdict->violations[v];
      md << "- " << x.clause << " in round " << x.round << " at t = " << fixed(x.t_worst, 3) << " s: " << x.quantity << " "
         << x.value << " (needs >= " << x.threshold << ") " << x.detail << "\n";
    }
    if (shown < verdict->violations.size()) md << "- … see verify.json for all\n";
    md << "\n";
  }
  if (!figures.files.empty() || !figures.notes.empty()) md << "## Figures\n\n";
  for (const auto& [file, caption] : figures.files) {
    if (file.size() > 4 && file.substr(file.size() - 4) == ".mp4")
      md << "- [" << file << "](" << file << "): " << caption << "\n";
    else
      md << "![" << caption << "](" << file << ")\n\n" << caption << "\n\n";
  }
  for (const std::string& note : figures.notes) md << "- " << note << "\n";
  md << "\n## Files\n\n";
  for (const std::string& file : files) md << "`" << file << "`, ";
  md << "this report and `timing.json` (wall-clock times: they vary run to run, so they are kept out of this report, which is "
        "byte-identical for the same scenario and seed).\n\n";
  md << "Simulated time " << fixed(summary.simulated_time, 3) << " s over " << summary.rounds_run << " rounds.\n";
  return md.str();
}

}  // namespace

RunSummary run_scenario(const fs::path& scenario_path, const RunOptions& options) {
  const auto wall_start = std::chrono::steady_clock::now();
  require_input(options.cycles >= 1 && options.cycles <= 1000, "--cycles must be from 1 to 1000 (got " + std::to_string(options.cycles) + ")");
  const scenario::Scenario s = scenario::load_scenario(scenario_path);
  RunSummary summary;
  summary.scenario = s.name;
  summary.output_dir = options.output_dir.empty() ? fs::path("out") / s.name : options.output_dir;
  OutputFolder out(summary.output_dir, {"run", fs::absolute(scenario_path).lexically_normal().string()}, options.force);
  json timing;

  auto t0 = std::chrono::steady_clock::now();
  PlannedRounds planned = plan_rounds_for(s, options.cycles, options.automaton);
  timing["plan"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  summary.rounds_planned = static_cast<int>(planned.rounds.size());
  if (planned.from_plan) {
    ltl::write_plan_json(out.file("plan.json"), planned.problem, planned.plan, false);
    // ts.dot holds the whole reachable TS, so only one explored to the end and within the DOT limits.
    const ltl::TsCounts& ts = planned.plan.ts;
    planned.ts_dot_written = planned.plan.status != ltl::PlanStatus::kBudgetExceeded &&
                             ts.reachable <= static_cast<std::uint64_t>(ltl::kMaxDotStates) && ts.transitions <= ltl::kMaxDotTransitions;
    if (planned.ts_dot_written) write_file_atomically(out.file("ts.dot"), ltl::transition_system_dot(planned.problem, &planned.plan));
    summary.plan_states = static_cast<int>(planned.plan.prefix.size() + planned.plan.suffix.size());
    timing["planner"] = {{"translate", planned.plan.timing.translate}, {"search", planned.plan.timing.search}, {"total", planned.plan.timing.total}};
  }

  scenario::Trajectory trajectory;
  std::optional<verify::Report> verdict;
  if (planned.from_plan && planned.plan.status != ltl::PlanStatus::kSatisfied) {
    summary.status = "unsatisfiable";
    summary.failure = std::string("no plan: ") + ltl::status_name(planned.plan.status) + ": " + planned.plan.message;
  } else {
    navfn::ExecutorOptions executor;
    const auto sim_start = std::chrono::steady_clock::now();
    executor.on_round_end = [&](const scenario::RoundRecord& record) {
      if (!options.progress) return;
      const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - sim_start).count();
      options.progress("round " + std::to_string(record.index + 1) + " of " + std::to_string(planned.rounds.size()) + ": " +
                       record.status + (record.detail.empty() ? "" : " (" + record.detail + ")") + ", simulated " +
                       fixed(record.t_end, 2) + " s, real-time factor " + fixed(wall > 0 ? record.t_end / wall : 0, 1));
    };
    trajectory = navfn::run_rounds(s, planned.rounds, executor);
    timing["simulate"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - sim_start).count();
    json rounds_wall = json::array();
    for (const scenario::RoundRecord& r : trajectory.rounds) rounds_wall.push_back(r.wall_time);
    timing["rounds"] = rounds_wall;
    out.file("trajectory.csv.json");  // the sidecar write_trajectory puts beside the CSV
    scenario::write_trajectory(out.file("trajectory.csv"), s, trajectory);
    summary.rounds_run = static_cast<int>(trajectory.rounds.size());
    for (const scenario::RoundRecord& r : trajectory.rounds) summary.rounds_reached += (r.status == "reached" || r.status == "done");
    summary.simulated_time = trajectory.samples.empty() ? 0 : trajectory.samples.back().t;

    t0 = std::chrono::steady_clock::now();
    verify::Options strict;
    strict.strict = true;
    const std::vector<scenario::Round> attempted(planned.rounds.begin(), planned.rounds.begin() + summary.rounds_run);
    verdict = verify::verify(s, trajectory, attempted, strict);
    timing["verify"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    write_file_atomically(out.file("verify.json"), verify::report_json(*verdict));
    summary.verified = verdict->pass;
    summary.min_clearance = std::numeric_limits<double>::infinity();
    for (const verify::RoundReport& r : verdict->rounds) summary.min_clearance = std::min(summary.min_clearance, body_clearance(r.min_clearance));

    if (summary.rounds_reached < summary.rounds_planned) {
      const scenario::RoundRecord& last = trajectory.rounds.back();
      summary.status = "fail";
      summary.failure = "round " + std::to_string(last.index) + " (" + scenario::describe_round(s, last.actions) + ") ended " + last.status +
                        (last.detail.empty() ? "" : ": " + last.detail) + "; the run stopped there";
    } else if (!verdict->pass) {
      summary.status = "fail";
      summary.failure = "strict verification found " + std::to_string(verdict->violations.size()) + " violations (see verify.json)";
    } else {
      summary.status = "pass";
    }
  }

  t0 = std::chrono::steady_clock::now();
  const FigureList figures = options.figures ? make_figures(out, s, trajectory, planned, options) : FigureList{};
  timing["figures"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  summary.wall_time = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  timing["total"] = summary.wall_time;
  write_file_atomically(out.file("report.md"), report_markdown(s, options.cycles, planned, trajectory, out.written_files(), verdict ? &*verdict : nullptr, figures, summary));
  write_file_atomically(out.file("timing.json"), timing.dump(2) + "\n");
  out.commit();
  return summary;
}

std::string summary_json(const RunSummary& r) {
  return json{{"scenario", r.scenario},
              {"status", r.status},
              {"failure", r.failure},
              {"plan_states", r.plan_states},
              {"rounds_planned", r.rounds_planned},
              {"rounds_run", r.rounds_run},
              {"rounds_reached", r.rounds_reached},
              {"verified", r.verified},
              {"min_clearance", std::isfinite(r.min_clearance) ? json(r.min_clearance) : json(nullptr)},
              {"simulated_time", r.simulated_time},
              {"wall_time", r.wall_time},
              {"output_dir", r.output_dir.string()}}
      .dump();
}

}  // namespace ferry::app
