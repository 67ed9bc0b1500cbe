// `ferry verify SCENARIO TRAJECTORY.csv [--plan plan.json] [--strict] [-o report.json]`: the
// independent referee of a recorded run (docs/verification.md).
#include <CLI/CLI.hpp>

#include <iostream>
#include <memory>

#include "apps/command_registry.h"
#include "apps/option_checks.h"
#include "common/atomic_file.h"
#include "common/errors.h"
#include "common/progress.h"
#include "ltl/planning/plan_io.h"
#include "scenario/scenario.h"
#include "scenario/trajectory.h"
#include "verify/verifier.h"

namespace ferry::app {
namespace {

struct VerifyArguments {
  std::string scenario, trajectory, report, plan;
  bool strict = false;
  bool quiet = false;
  verify::Options options;
};

// A plan.json's rounds in the scenario's indices: the prefix, then the suffix repeated up to the number
// of rounds the trajectory executed, and at least one full lap of it.
std::vector<scenario::Round> plan_rounds(const std::string& path, const scenario::Scenario& s, int executed) {
  const ltl::PlanDocument plan = ltl::read_plan_json(path);
  auto index = [&](const std::vector<std::string>& names, int k, int found, const char* kind) {
    if (k < 0) return -1;
    require_input(found >= 0, path + ": " + kind + " '" + names[k] + "' is not in the scenario " + s.source.string());
    return found;
  };
  auto convert = [&](const Round& round) {
    require_input(round.size() == s.agents.size(), path + ": a round has " + std::to_string(round.size()) +
                                                       " actions, the scenario " + std::to_string(s.agents.size()) + " agents");
    scenario::Round out;
    for (std::size_t i = 0; i < round.size(); ++i) {
      scenario::Action action;
      action.agent = index(plan.agents, static_cast<int>(i), s.agent_index(plan.agents[i]), "agent");
      require_input(action.agent == static_cast<int>(i), path + ": agents are not in the scenario's order");
      action.type = round[i].type;
      action.object = index(plan.objects, round[i].object, round[i].object >= 0 ? s.object_index(plan.objects[round[i].object]) : -1, "object");
      action.from = index(plan.regions, round[i].from, round[i].from >= 0 ? s.region_index(plan.regions[round[i].from]) : -1, "region");
      action.to = index(plan.regions, round[i].to, round[i].to >= 0 ? s.region_index(plan.regions[round[i].to]) : -1, "region");
      out.push_back(action);
    }
    return out;
  };
  std::vector<scenario::Round> rounds;
  for (const Round& round : plan.prefix_rounds) rounds.push_back(convert(round));
  const std::size_t wanted = std::max<std::size_t>(executed, plan.prefix_rounds.size() + plan.suffix_rounds.size());
  for (std::size_t k = 0; rounds.size() < wanted && !plan.suffix_rounds.empty(); ++k)
    rounds.push_back(convert(plan.suffix_rounds[k % plan.suffix_rounds.size()]));
  return rounds;
}

int run_verify(const VerifyArguments& args) {
  const scenario::Scenario s = scenario::load_scenario(args.scenario);
  const scenario::Trajectory trajectory = scenario::read_trajectory(args.trajectory, s);
  // The rounds to judge against: the plan, else the scenario's explicit rounds, else the sidecar's.
  std::vector<scenario::Round> expected = s.rounds;
  std::string source = "the scenario's rounds";
  if (!args.plan.empty()) {
    expected = plan_rounds(args.plan, s, trajectory.samples.empty() ? 0 : trajectory.samples.back().round + 1);
    source = args.plan;
  } else if (expected.empty()) {
    for (const scenario::RoundRecord& record : trajectory.rounds) expected.push_back(record.actions);
    source = "the trajectory sidecar's rounds";
  }
  require_input(!expected.empty(), args.trajectory + ": no rounds to check against: the scenario " + args.scenario +
                                       " has no `rounds` and the trajectory has no sidecar (" + args.trajectory + ".json)");
  verify::Options options = args.options;
  options.strict = args.strict;
  ProgressDisplay display(progress_mode(args.quiet));
  const verify::Report report =
      verify::verify(s, trajectory, expected, options, counted_progress("verify", "samples checked", kCounterInterval, display.counter_callback()));
  display.clear();
  std::cout << "expected rounds from " << source << "\n" << verify::report_summary(report);
  if (!args.report.empty()) write_file_atomically(args.report, verify::report_json(report));
  switch (report.verdict) {
    case verify::Verdict::kPass: return kSuccess;
    case verify::Verdict::kFail: return kCheckFailed;
    case verify::Verdict::kUnproven: return kUnproven;
  }
  return kCheckFailed;
}

const CommandRegistration registration(
    "verify", "Check a recorded trajectory against Defs. 1-5, the rounds and Lemma 1 (independent referee)", 50,
    [](CLI::App& command) {
      auto args = std::make_shared<VerifyArguments>();
      command.add_option("SCENARIO", args->scenario, "scenario YAML file the trajectory was recorded in")->required();
      command.add_option("TRAJECTORY", args->trajectory, "trajectory CSV (docs/formats.md); its sidecar <file>.json is read if present")
          ->required();
      command.add_option("--plan", args->plan,
                         "plan.json of `ferry plan`: its prefix rounds, then its suffix repeated (at least one lap)");
      command.add_flag("--strict", args->strict,
                       "also prove every clearance between samples (conservative advancement; slower)");
      command.add_option("-o,--output", args->report, "write the JSON report here (atomically)");
      command.add_flag("--quiet", args->quiet, "no progress display (counter lines of a verification longer than 2 s)");
      command.add_option("--max-acceleration", args->options.max_joint_acceleration,
                         "strict mode: assume this bound on every joint acceleration between samples, m/s^2 or rad/s^2 "
                         "(default: derived from each agent's URDF efforts, masses and inertias)")
          ->check(finite_number(0, Bound::kIncluded));
      command.add_option("--clearance-slack", args->options.clearance_slack,
                         "a clearance below this counts as contact, m (default 1e-8)")
          ->check(finite_number(0, Bound::kIncluded));
      command.footer(
          "Poses every body from the recorded q and object poses (a held object is part of its carrier) and\n"
          "checks, at every sample and for every round: no contact between bodies of different owners\n"
          "(Defs. 3-5), no moving body meeting the boundary of a region other than its start and goal\n"
          "(Def. 3, Def. 5 (i)), grasping/releasing/idle bodies inside their region (Def. 4), every\n"
          "ellipsoid inside the workspace, every body in its region at each round's start and every mover in\n"
          "its goal at the end (Defs. 1-2 with margin epsilon), the grasp columns and rounds against the\n"
          "expected rounds (--plan, else the scenario's `rounds`, else the sidecar's), and phi < 1 with V non-increasing\n"
          "(Lemma 1, V recomputed from the URDF) where those columns are filled, joint limits and self-contact.\n"
          "--strict also proves each clause over every interval between samples, from the recorded velocities\n"
          "and a joint-acceleration bound derived from the URDF (stated in the report).\n"
          "Prints a summary; -o writes the report (clauses and fields: docs/verification.md).\n"
          "Exit status: 0 pass (every clause proven), 1 fail (a violation was found), 2 bad input,\n"
          "4 unproven (no violation found, but some interval or clause could not be proven).");
      return [args]() { return run_verify(*args); };
    });

}  // namespace
}  // namespace ferry::app
