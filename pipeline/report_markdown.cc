#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "ltl/planning/plan_io.h"
#include "ltl/planning/planner.h"
#include "navfn/round_executor.h"
#include "pipeline/number_text.h"
#include "pipeline/pipeline.h"
#include "scenario/plan_actions.h"

namespace ferry::pipeline {

namespace {

// Advice for each outcome that is not a pass, so that every report says what to try next.
std::string what_to_try(const PlannedRounds& planned, const scenario::Trajectory& trajectory, const Report& summary) {
  if (summary.status == RunStatus::kUnsatisfiable) {
    if (planned.plan.status == ltl::PlanStatus::kBudgetExceeded)
      return "The planner stopped at its time or memory budget before it could decide (see Plan). The transition system grows "
             "as K^(N+M)(M+1)^N: try fewer regions, agents or objects, or plan against a smaller automaton with `--automaton`.";
    return "No run of the transition system satisfies all tasks together. Read each task against its labels (a service holds only "
           "where its owner is), remember that after each round at most one agent and one object are in a region (Def. 7 (i)) and "
           "that an object moves only when an agent carries it; plan with one task at a time to find the conflict "
           "(`ferry ltl 'FORMULA'` shows one task's automaton).";
  }
  if (summary.status != RunStatus::kFail) return "";
  if (summary.rounds_reached < summary.rounds_planned && !trajectory.rounds.empty()) {
    switch (trajectory.rounds.back().status) {
      case RoundStatus::kTimeout:
        return "The round did not reach its goals within simulation.max_round_time: raise it or the gain control.k, and run "
               "`ferry check` on the scenario, which also checks that the joints' URDF effort limits hold each load against gravity.";
      case RoundStatus::kStuck:
        return "The agents stopped short of their goals (a local minimum of the navigation function, or agents blocking each "
               "other): try a larger control.kappa, regions farther apart or other start regions; the round's figure shows where "
               "they stopped.";
      case RoundStatus::kCollision:
        return "Two bodies touched: try a smaller simulation.dt, a larger simulation.epsilon or more room between the regions; the "
               "Rounds table gives each round's clearances.";
      default:
        return "See the failed round's detail in the Rounds table.";
    }
  }
  return "The verifier's violations are listed under Verification (all of them in verify.json); `ferry verify SCENARIO "
         "trajectory.csv` checks them again. A smaller simulation.sample_period gives denser samples, between which clearance "
         "is easier to prove.";
}

std::string agent_names(const scenario::Scenario& s, const std::vector<int>& agents) {
  std::string names;
  for (const int agent : agents) names += (names.empty() ? "" : ", ") + s.agents[agent].name;
  return names;
}

// One row per executed round: its agents' times to goal (docs/control.md, "Time to goal"), the stall
// escapes and the splits into sub-rounds the simulator recorded (which agents, when, what and why).
void execution_section(const scenario::Scenario& s, const scenario::Trajectory& trajectory, std::ostringstream& md) {
  md << "## Execution\n\n";
  md << "Time to goal: from the round start until the agent was first in its goal region at rest. Escapes and "
        "sub-rounds are the simulator's answers to a stall or a round it could not finish in one piece "
        "(docs/control.md); the verifier checks V of Lemma 1 within each sub-round.\n\n";
  md << "| # | time to goal, median / worst (s) | per agent (s) | stall escapes | sub-rounds |\n";
  md << "|---|---|---|---|---|\n";
  for (const scenario::RoundRecord& r : trajectory.rounds) {
    std::vector<std::string> per_agent;
    for (std::size_t i = 0; i < r.time_to_goal.size(); ++i) {
      if (std::isfinite(r.time_to_goal[i])) per_agent.push_back(s.agents[i].name + " " + fixed(r.time_to_goal[i], 3));
    }
    const double median = navfn::median_time_to_goal(r.time_to_goal);
    md << "| " << r.index << " | " << (std::isfinite(median) ? fixed(median, 3) + " / " + fixed(navfn::worst_time_to_goal(r.time_to_goal), 3) : "–")
       << " | ";
    for (std::size_t k = 0; k < per_agent.size(); ++k) md << (k ? ", " : "") << per_agent[k];
    md << (per_agent.empty() ? "–" : "") << " | ";
    for (std::size_t k = 0; k < r.escapes.size(); ++k) {
      const scenario::EscapeRecord& e = r.escapes[k];
      md << (k ? "; " : "") << "t = " << fixed(e.t, 3) << " s, " << agent_names(s, e.agents) << ": " << readable_numbers(e.what);
    }
    md << (r.escapes.empty() ? "none" : "") << " | ";
    for (std::size_t k = 0; k < r.sub_rounds.size(); ++k) {
      const scenario::SubRoundRecord& split = r.sub_rounds[k];
      md << (k ? "; " : "") << "from t = " << fixed(split.t, 3) << " s " << agent_names(s, split.agents) << " ("
         << readable_numbers(split.why) << ")";
    }
    md << (r.sub_rounds.empty() ? "one piece" : "") << " |\n";
  }
  md << "\n";
}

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
    md << readable_numbers(summary.failure) << "\n\n";
  if (const std::string advice = what_to_try(planned, trajectory, summary); !advice.empty()) md << "**What to try:** " << advice << "\n\n";
  md << "Scenario `" << s.source.filename().string() << "` (seed " << s.simulation.seed << "): " << plural(s.agents.size(), "agent") << ", "
     << plural(s.objects.size(), "object") << ", " << plural(s.regions.size(), "region") << "; kappa " << short_number(s.control.kappa) << ", k "
     << short_number(s.control.k) << ", d " << short_number(s.control.d) << "; dt " << short_number(s.simulation.dt) << " s, epsilon "
     << short_number(s.simulation.epsilon) << " m.\n\n";
  for (const scenario::Agent& a : s.agents) md << "- agent " << a.name << " starts in " << s.regions[a.start_region].name << (a.task.empty() ? "" : ", task `" + a.task + "`") << "\n";
  for (const scenario::Object& o : s.objects) md << "- object " << o.name << " starts in " << s.regions[o.start_region].name << (o.task.empty() ? "" : ", task `" + o.task + "`") << "\n";
  md << "\n## Plan\n\n";
  if (!planned.from_plan) {
    md << "The scenario lists its rounds explicitly; no planning.\n\n";
  } else {
    const ltl::Plan& p = planned.plan;
    if (!p.automaton_source.empty())
      md << "Specification: the automaton `" << p.automaton_source << "` (`--automaton`); the tasks above are not used.\n\n";
    md << "Status **" << ltl::status_name(p.status) << "**" << (p.message.empty() ? "" : ": " + readable_numbers(p.message)) << ".\n\n";
    // With budget_exceeded the TS counts are 0 (docs/planning.md): the status message says how far it got.
    const bool counted = p.status != ltl::PlanStatus::kBudgetExceeded;
    md << "Transition system (Def. 7): ";
    if (counted)
      md << "bound K^(N+M)(M+1)^N = " << grouped(p.ts.bound) << ", one agent and one object per region " << grouped(p.ts.occupancy)
         << ", reachable " << grouped(p.ts.reachable) << ", transitions " << grouped(p.ts.transitions);
    else
      md << "not counted to the end (the status above says how far the exploration got)";
    md << ". Büchi automaton: " << plural(p.automaton_states, "state") << ", " << plural(p.acceptance_sets, "acceptance set");
    if (counted) md << "; product states explored " << grouped(p.product_states);
    md << ".\n\n";
    if (p.status == ltl::PlanStatus::kSatisfied) {
      md << "Cost: prefix " << short_number(p.prefix_cost) << " + beta " << short_number(p.beta) << " x suffix " << short_number(p.suffix_cost)
         << " = " << short_number(p.total_cost) << ".\n\n";
      // The plan as rounds of actions, named as the planner names them (p<i>, s<i>; plan.json, Fig. 3).
      std::vector<Round> prefix, suffix;
      ltl::plan_rounds(p, prefix, suffix);
      md << "Prefix, " << plural(prefix.size(), "round") << (prefix.empty() ? "." : ":") << "\n\n";
      for (std::size_t r = 0; r < prefix.size(); ++r) md << "- p" << r << ": " << scenario::describe_round(s, prefix[r]) << "\n";
      md << (prefix.empty() ? "" : "\n") << "Suffix, " << plural(suffix.size(), "round") << ", repeated:\n\n";
      for (std::size_t r = 0; r < suffix.size(); ++r) md << "- s" << r << ": " << scenario::describe_round(s, suffix[r]) << "\n";
      md << "\nExecuted: the prefix, then the suffix " << cycles << (cycles == 1 ? " time" : " times") << ": "
         << summary.rounds_planned << " rounds in all (numbered from 0 below, as in the progress display).\n\n";
    }
  }
  md << "## Rounds\n\n";
  md << "| # | part | actions | status | t start (s) | t end (s) | agent–agent (m) | agent–object (m) | region boundary (m) | verified |\n";
  md << "|---|---|---|---|---|---|---|---|---|---|\n";
  for (std::size_t k = 0; k < planned.rounds.size(); ++k) {
    md << "| " << k << " | " << planned.part[k] << " | " << scenario::describe_round(s, planned.rounds[k]) << " | ";
    if (k < trajectory.rounds.size()) {
      const scenario::RoundRecord& r = trajectory.rounds[k];
      md << status_name(r.status) << (r.detail.empty() ? "" : " (" + readable_numbers(r.detail) + ")") << " | " << fixed(r.t_start, 3) << " | " << fixed(r.t_end, 3) << " | ";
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
  if (!trajectory.rounds.empty()) execution_section(s, trajectory, md);
  md << "## Verification\n\n";
  if (!verdict) {
    md << "Not run: nothing was simulated.\n\n";
  } else {
    md << "Mode **" << verify::mode_name(verdict->mode) << "** (clearance proven over every interval between samples), "
       << grouped(verdict->samples) << " samples: **" << verify::verdict_name(verdict->verdict) << "**, " << plural(verdict->violations.size(), "violation")
       << ", " << verdict->unproven.size() << " unproven.\n\n";
    if (!verdict->bounds.empty()) {
      md << "The strict verdict relies on these physical bounds:\n\n";
      for (const std::string& bound : verdict->bounds) md << "- " << readable_numbers(bound) << "\n";
      md << "\n";
    }
    const std::size_t shown = std::min<std::size_t>(verdict->violations.size(), 10);
    if (shown > 0) md << (shown < verdict->violations.size() ? "The first violations:\n\n" : "Violations:\n\n");
    for (std::size_t v = 0; v < shown; ++v) {
      const verify::Violation& x = verdict->violations[v];
      md << "- " << x.clause << " in round " << x.round << " at t = " << fixed(x.t_worst, 3) << " s: ";
      // A discrete violation (a grasp column, a round's end) measures no quantity.
      if (!x.quantity.empty()) md << x.quantity << " " << short_number(x.value) << " (needs >= " << short_number(x.threshold) << ") ";
      md << readable_numbers(x.detail) << "\n";
    }
    if (shown < verdict->violations.size()) md << "- … see verify.json for all\n";
    if (shown > 0) md << "\n";
  }
  if (!figures.files.empty() || !figures.notes.empty()) md << "## Figures\n\n";
  // Images are paragraphs; the video and the notes are list items, a list ending in a blank line.
  bool in_list = false;
  for (const auto& [file, caption] : figures.files) {
    const bool video = file.size() > 4 && file.substr(file.size() - 4) == ".mp4";
    if (in_list && !video) md << "\n";
    if (video)
      md << "- [" << file << "](" << file << "): " << caption << "\n";
    else
      md << "![" << caption << "](" << file << ")\n\n" << caption << "\n\n";
    in_list = video;
  }
  for (const std::string& note : figures.notes) md << "- " << readable_numbers(note) << "\n";
  if (in_list || !figures.notes.empty()) md << "\n";
  md << "## Files\n\n";
  for (const std::string& file : files) md << "`" << file << "`, ";
  md << "this report and `timing.json` (wall-clock times: they vary run to run, so they are kept out of this report, which is "
        "byte-identical for the same scenario and seed).\n\n";
  md << "Simulated time " << fixed(summary.simulated_time, 3) << " s over " << plural(static_cast<std::size_t>(summary.rounds_run), "round") << ".\n";
  return md.str();
}

}  // namespace ferry::pipeline
