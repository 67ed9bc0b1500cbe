#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "ltl/planner.h"
#include "pipeline/number_text.h"
#include "pipeline/pipeline.h"
#include "scenario/plan_actions.h"

namespace ferry::pipeline {

std::string fixed(double value, int digits) {
  if (!std::isfinite(value)) return "–";
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.*f", digits, value);
  return buffer;
}

namespace {

std::string state_text(const ltl::PlanningProblem& problem, const DiscreteState& state) {
  std::string text = "(";
  for (int region : state.agent_region) text += problem.regions[region] + ", ";
  for (int region : state.object_region) text += problem.regions[region] + ", ";
  for (std::size_t i = 0; i < state.grasp.size(); ++i)
    text += "AG" + std::to_string(i + 1) + "," + std::to_string(state.grasp[i] + 1) + (i + 1 < state.grasp.size() ? ", " : "");
  return text + ")";
}

std::string plural(std::size_t n, const std::string& word) { return std::to_string(n) + " " + word + (n == 1 ? "" : "s"); }

}  // namespace

std::string report_markdown(const scenario::Scenario& s, const Options& options, const RunResult& run, const std::vector<std::string>& files,
                            const FigureList& figures) {
  const PlannedRounds& planned = run.planned;
  const scenario::Trajectory& trajectory = run.trajectory;
  const verify::Report* verdict = run.verdict ? &*run.verdict : nullptr;
  const Report& summary = run.report;
  const int cycles = options.cycles;
  std::ostringstream md;
  md << "# Ferry run: " << s.name << "\n\n";
  md << "**Verdict: " << (summary.status == RunStatus::kPass ? "PASS" : "FAILED") << "** — ";
  if (summary.status == RunStatus::kPass)
    md << "every round reached its goals and passed strict verification.\n\n";
  else
    md << summary.failure << "\n\n";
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
      for (const DiscreteState& st : p.prefix) md << state_text(planned.problem, st) << " ";
      md << "\n\nSuffix (repeated): ";
      for (const DiscreteState& st : p.suffix) md << state_text(planned.problem, st) << " ";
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
      md << status_name(r.status) << (r.detail.empty() ? "" : " (" + r.detail + ")") << " | " << fixed(r.t_start, 3) << " | " << fixed(r.t_end, 3) << " | ";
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

}  // namespace ferry::pipeline
