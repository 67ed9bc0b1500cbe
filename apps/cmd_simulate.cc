// `ferry simulate SCENARIO [--plan plan.json] [-o trajectory.csv]`: runs the scenario's rounds (or a
// plan's) in the physical plant under the navigation-function controller (6) and writes the
// trajectory (docs/formats.md).
#include <CLI/CLI.hpp>

#include <cstdio>
#include <iostream>
#include <string>

#include "apps/command_registry.h"
#include "apps/full_program.h"
#include "planning_bridge/plan_problem.h"
#include "common/errors.h"
#include "navfn/round_executor.h"
#include "scenario/plan_actions.h"
#include "scenario/scenario.h"
#include "scenario/trajectory.h"

namespace ferry::app {
namespace {

// The rounds to run: the plan's prefix, then one period of its suffix; else the scenario's `rounds`.
std::vector<scenario::Round> rounds_to_run(const scenario::Scenario& s, const std::string& scenario_path,
                                           const std::string& plan_path) {
  if (plan_path.empty()) {
    require_input(!s.rounds.empty(), scenario_path + ": rounds: the scenario lists no rounds to simulate (give --plan)");
    return s.rounds;
  }
  const ltl::PlanDocument plan = ltl::read_plan_json(plan_path);
  planning_bridge::require_plan_matches(s, plan, plan_path);
  std::vector<scenario::Round> rounds = plan.prefix_rounds;
  rounds.insert(rounds.end(), plan.suffix_rounds.begin(), plan.suffix_rounds.end());
  require_input(!rounds.empty(), plan_path + ": the plan has no rounds");
  scenario::DiscreteState state = s.initial_state();
  for (size_t k = 0; k < rounds.size(); ++k) {
    const std::string problem = scenario::check_round(s, state, rounds[k]);
    require_input(problem.empty(), plan_path + ": round " + std::to_string(k) + ": " + problem);
    state = s.apply(state, rounds[k]);
  }
  return rounds;
}

int run_simulate(const std::string& scenario_path, const std::string& plan_path, const std::string& output_path) {
  scenario::require_trajectory_outputs(output_path);  // before a simulation that could not be saved
  const scenario::Scenario s = scenario::load_scenario(scenario_path);
  const std::vector<scenario::Round> rounds = rounds_to_run(s, scenario_path, plan_path);
  const scenario::Trajectory trajectory = navfn::run_rounds(s, rounds);
  scenario::write_trajectory(output_path, s, trajectory);

  bool all_finished = trajectory.rounds.size() == rounds.size();
  std::printf("%-5s %-9s %10s %10s %9s  %s\n", "round", "status", "t_start/s", "t_end/s", "wall/s", "actions");
  for (const scenario::RoundRecord& record : trajectory.rounds) {
    std::printf("%-5d %-9s %10.3f %10.3f %9.3f  %s\n", record.index, status_name(record.status), record.t_start,
                record.t_end, record.wall_time, scenario::describe_round(s, record.actions).c_str());
    if (!record.detail.empty()) std::printf("      %s\n", record.detail.c_str());
    all_finished = all_finished && round_succeeded(record.status);
  }
  if (trajectory.rounds.size() < rounds.size()) {
    std::printf("stopped after round %zu of %zu\n", trajectory.rounds.size(), rounds.size());
  }
  std::printf("wrote %s (%zu samples) and %s.json\n", output_path.c_str(), trajectory.samples.size(),
              output_path.c_str());
  return all_finished ? kSuccess : kCheckFailed;
}

const CommandRegistration registration(
    full_program_command("simulate"),
    [](CLI::App& command) {
      auto scenario_path = std::make_shared<std::string>();
      auto output_path = std::make_shared<std::string>("trajectory.csv");
      auto plan_path = std::make_shared<std::string>();
      command.add_option("SCENARIO", *scenario_path, "scenario YAML file (its `rounds` are run in order)")
          ->required();
      command.add_option("--plan", *plan_path,
                         "plan.json from `ferry plan`: run its prefix rounds, then one period of its suffix "
                         "rounds, instead of the scenario's `rounds`");
      command.add_option("-o,--output", *output_path,
                         "trajectory CSV to write (default trajectory.csv); the sidecar goes to <file>.json");
      command.footer(
          "Runs the scenario's explicit `rounds` (or, with --plan, the plan's prefix rounds followed by one\n"
          "period of its suffix rounds, as listed in plan.json) one after the other in the Bullet plant,\n"
          "from the scenario's initial state; each round starts when the previous one has finished.\n"
          "Transitions and transports follow the control law (6) on the round's navigation function (5),\n"
          "grasps and releases use the manipulation controllers, idle agents hold still. A round ends\n"
          "`reached` when every moving agent (and carried object) lies in its goal region with margin\n"
          "epsilon and is at rest; otherwise `stuck`, `collision` or `timeout` (after simulation.max_round_time), with the\n"
          "reason. The run stops at the first round that is not reached (or done, for rounds without\n"
          "motion). Prints one line per round. The output is deterministic except the wall times.\n"
          "Exit status: 0 every round reached/done, 1 a round was not, 2 bad input.");
      return [scenario_path, plan_path, output_path]() {
        return run_simulate(*scenario_path, *plan_path, *output_path);
      };
    });

}  // namespace
}  // namespace ferry::app
