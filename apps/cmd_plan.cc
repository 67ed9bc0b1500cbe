// `ferry plan SCENARIO [-o plan.json] [--dot ts.dot]`: the high-level plan of Sec. 4.2 — the
// cheapest run of the Def. 7 transition system that satisfies the conjunction of the scenario's
// LTL tasks — printed as a table of rounds and written as plan.json (docs/planning.md).
#include <CLI/CLI.hpp>

#include <cstdio>
#include <memory>
#include <string>

#include "apps/command_registry.h"
#include "apps/option_checks.h"
#include "planning_bridge/plan_problem.h"
#include "common/atomic_file.h"
#include "common/count_text.h"
#include "common/errors.h"
#include "common/progress.h"
#include "ltl/planning/plan_io.h"
#include "ltl/planning/planner.h"
#include "scenario/scenario.h"

namespace ferry::app {
namespace {

struct PlanCommandOptions {
  std::string scenario_path;
  std::string output_path = "plan.json";
  std::string dot_path;
  std::string automaton_path;
  std::string cost = "unit";
  double beta = 10.0;
  double manipulation = 1.0;
  double idle_round = 1.0;
  bool no_timing = false;
  bool quiet = false;
  ltl::PlanningLimits limits;
  double max_memory_mib = static_cast<double>(limits.max_memory_bytes >> 20);
};

void print_rounds(const DiscreteNames& names, const std::vector<Round>& rounds, const char* part, int first_index) {
  for (size_t r = 0; r < rounds.size(); ++r) {
    std::printf("%-5d %-7s", first_index + static_cast<int>(r), part);
    for (size_t i = 0; i < rounds[r].size(); ++i)
      std::printf("  %s: %-26s", names.agents[i].c_str(), describe_action(names, rounds[r][i]).c_str());
    std::printf("\n");
  }
}

int run_plan(const PlanCommandOptions& options) {
  const scenario::Scenario scenario = scenario::load_scenario(options.scenario_path);
  planning_bridge::PlanCostOptions costs;
  costs.motion = options.cost == "unit" ? ltl::MotionCost::kUnit : ltl::MotionCost::kRegionDistance;
  costs.beta = options.beta;
  costs.manipulation = options.manipulation;
  costs.idle_round = options.idle_round;
  ltl::PlanningProblem problem = planning_bridge::planning_problem_from(scenario, costs);
  require_input(options.max_memory_mib >= 1 && options.max_memory_mib <= 1 << 30,
                "--max-memory must be between 1 and 2^30 MiB (got " + full_precision(options.max_memory_mib) + ")");
  require_input(options.limits.max_seconds > 0 && options.limits.max_seconds <= 1e7,
                "--max-seconds must be > 0 and at most 1e7 (got " + full_precision(options.limits.max_seconds) + ")");
  problem.limits = options.limits;
  problem.limits.max_memory_bytes = static_cast<std::uint64_t>(options.max_memory_mib * 1024 * 1024);
  ProgressDisplay display(progress_mode(options.quiet));
  const ltl::Plan plan = planning_bridge::plan_for(
      problem, options.automaton_path, planning_bridge::planning_progress(problem, kCounterInterval, display.counter_callback()));
  display.clear();

  // Both outputs are checked, and the DOT text made (it may be too large), before either is written.
  const bool with_dot = !options.dot_path.empty() && plan.status != ltl::PlanStatus::kBudgetExceeded;
  require_output_path(options.output_path);
  if (with_dot) require_output_path(options.dot_path);
  const std::string dot = with_dot ? ltl::transition_system_dot(problem, &plan) : std::string();
  write_plan_json(options.output_path, problem, plan, !options.no_timing);
  if (with_dot) write_file_atomically(options.dot_path, dot);

  if (plan.automaton_source.empty())
    std::printf("scenario %s: phi = %s\n", scenario.name.c_str(), plan.formula.c_str());
  else
    std::printf("scenario %s: automaton %s (the scenario's tasks are not used)\n", scenario.name.c_str(),
                plan.automaton_source.c_str());
  std::printf("status: %s\n", ltl::status_name(plan.status));
  if (plan.status == ltl::PlanStatus::kSatisfied || plan.ts.reachable > 0) {
    std::printf("TS: %s states by Remark 2's bound, %s with one agent and one object per region, %s reachable; "
                "%s transitions (+%s idle self-loops)\n",
                grouped(plan.ts.bound).c_str(), grouped(plan.ts.occupancy).c_str(), grouped(plan.ts.reachable).c_str(),
                grouped(plan.ts.transitions).c_str(), grouped(plan.ts.self_loops).c_str());
    std::printf("automaton: %s states, %s edges, %d acceptance sets; product: %s states reached, %s search nodes\n",
                grouped(static_cast<std::uint64_t>(plan.automaton_states)).c_str(),
                grouped(static_cast<std::uint64_t>(plan.automaton_edges)).c_str(), plan.acceptance_sets,
                grouped(plan.product_states).c_str(), grouped(plan.search_nodes).c_str());
  }
  if (plan.status != ltl::PlanStatus::kSatisfied) {
    std::printf("%s\n", plan.message.c_str());
    if (plan.status == ltl::PlanStatus::kBudgetExceeded)
      std::printf("raise the limits with --max-memory MIB (within the memory this process may use) and --max-seconds S\n");
    std::printf("wrote %s\n", options.output_path.c_str());
    return kCheckFailed;
  }
  std::printf("cost: prefix %.6g + beta %.6g x suffix %.6g = %.6g\n", plan.prefix_cost, plan.beta, plan.suffix_cost,
              plan.total_cost);
  std::vector<Round> prefix_rounds, suffix_rounds;
  ltl::plan_rounds(plan, prefix_rounds, suffix_rounds);
  std::printf("%-5s %-7s  actions (the suffix repeats forever)\n", "round", "part");
  print_rounds(scenario.names(), prefix_rounds, "prefix", 0);
  print_rounds(scenario.names(), suffix_rounds, "suffix", static_cast<int>(prefix_rounds.size()));
  std::printf("wrote %s%s%s\n", options.output_path.c_str(), options.dot_path.empty() ? "" : " and ",
              options.dot_path.c_str());
  return kSuccess;
}

const CommandRegistration registration(
    "plan", "Plan the cheapest TS run satisfying the scenario's LTL tasks (Sec. 4.2); writes plan.json", 30,
    [](CLI::App& command) {
      auto options = std::make_shared<PlanCommandOptions>();
      command.add_option("SCENARIO", options->scenario_path, "scenario YAML file (its agents' and objects' tasks)")
          ->required();
      command.add_option("-o,--output", options->output_path, "plan JSON to write (default plan.json)");
      command.add_option("--dot", options->dot_path, "also write the reachable transition system as Graphviz DOT");
      command.add_option("--automaton", options->automaton_path,
                         "plan against this Buchi automaton (HOA v1, e.g. from Spot's ltl2tgba -H) instead of "
                         "translating the tasks; its propositions are services of the scenario's labels");
      command.add_option("--cost", options->cost,
                         "motion cost: 'unit' (every goto/transport costs 1, default) or 'distance' (distance "
                         "between region centres, m)")
          ->check(CLI::IsMember({"unit", "distance"}));
      command.add_option("--beta", options->beta, "weight of one period of the suffix (default 10, at most 1e6)")
          ->check(finite_number(0, Bound::kIncluded, ltl::kMaxCostWeight));
      command.add_option("--manipulation-cost", options->manipulation, "cost of a grasp or release (default 1)")
          ->check(finite_number(0, Bound::kExcluded, ltl::kMaxCostWeight));
      command.add_option("--idle-cost", options->idle_round,
                         "cost of a round in which nobody acts (default 1, must be > 0)")
          ->check(finite_number(0, Bound::kExcluded, ltl::kMaxCostWeight));
      command.add_option("--max-memory", options->max_memory_mib,
                         "memory the planner may use, in MiB (default 1024); beyond it: status budget_exceeded");
      command.add_option("--max-seconds", options->limits.max_seconds,
                         "wall-clock time the planner may use (default 300 s); beyond it: status budget_exceeded");
      command.add_flag("--quiet", options->quiet, "no progress display (counter lines of a planning run longer than 2 s)");
      command.add_flag("--no-timing", options->no_timing,
                       "leave the measured times out of plan.json, making it byte-identical run to run");
      command.footer(
          "Builds the transition system of Def. 7 from the scenario (regions, per-region labels, start\n"
          "regions, initial grasps), translates the conjunction of all tasks into a generalized Buchi\n"
          "automaton (or reads the one --automaton names) and searches the product for the accepting\n"
          "lasso prefix . suffix^w of least\n"
          "cost(prefix) + beta * cost(one period of the suffix). A round's cost is the sum of its agents'\n"
          "action costs. Prints the TS sizes (32/16/8 for paper_sec5_ltl.yaml), the cost and one line per\n"
          "round; plan.json holds the states, the rounds (part prefix/suffix) and the statistics.\n"
          "Exit status: 0 a plan was found, 1 the tasks are unsatisfiable (the message names them) or the\n"
          "planner reached --max-memory or --max-seconds (budget_exceeded, naming the limit and the TS size),\n"
          "2 bad input (scenario, formula syntax, or a proposition no region provides).");
      return [options]() { return run_plan(*options); };
    });

}  // namespace
}  // namespace ferry::app
