#pragma once
// The bridge between a scenario and the discrete planner: ltl/ knows nothing physical, so this turns
// the scenario's regions, labels, tasks and grasps into an ltl::PlanningProblem. The planner's rounds
// are scenario rounds as they are (both are common/discrete.h's). Used by the pipeline and by `ferry
// plan`, `ferry simulate`, `ferry render`, `ferry check`.
#include <filesystem>
#include <string>
#include <vector>

#include "common/progress.h"
#include "ltl/planning/plan_io.h"
#include "ltl/planning/planner.h"
#include "ltl/planning/planning_problem.h"
#include "scenario/scenario.h"

namespace ferry::planning_bridge {

struct PlanCostOptions {
  ltl::MotionCost motion = ltl::MotionCost::kUnit;  ///< kRegionDistance: centre-to-centre distances (m)
  double manipulation = 1.0;                          ///< one grasp or release, in the motion unit
  double idle_round = 1.0;                            ///< a round in which nobody acts (> 0)
  double beta = 10.0;                                 ///< weight of the suffix
};

/// The planning problem of `scenario`: its regions (with the distances between their centres, m),
/// agents and objects with their per-region labels, tasks and start regions, and its initial grasps.
ltl::PlanningProblem planning_problem_from(const scenario::Scenario& scenario, const PlanCostOptions& costs = {});

/// Plans for `problem` from its tasks, or, when `automaton_path` is not empty, against the HOA v1
/// automaton in that file (ltl::plan_with_automaton; a file that does not read or parse throws
/// InputError naming it). A task or automaton proposition that no label set provides
/// (ltl::PlanStatus::kUnknownProposition) throws InputError with the planner's message. Shared by
/// `ferry plan` and `ferry run`. `progress` goes to the planner (ltl::plan).
ltl::Plan plan_for(const ltl::PlanningProblem& problem, const std::filesystem::path& automaton_path,
                   const ltl::PlanningProgressCallback& progress = {});

/// The planner's progress as throttled counter lines to `say` (common/progress.h: at most one per
/// `interval` s): "plan: exploring the transition system, 1,234 states discovered (at most 5,000 by
/// Remark 2), 800 expanded, 4 s so far, at most 5 min left", then the product search's counts. Neither
/// phase knows its end, so the remaining time is an upper bound: the time limit left, and while
/// exploring also the rate so far extrapolated to Remark 2's bound on the TS size. Empty when `say`
/// is. Shared by `ferry plan` and `ferry run`; `problem` must outlive the callback.
ltl::PlanningProgressCallback planning_progress(const ltl::PlanningProblem& problem, double interval, const ProgressLine& say);

/// Checks that a plan read from `plan_path` was made for `scenario` (same region, agent and object
/// names in the same order) and that it starts in the scenario's initial state; throws InputError.
void require_plan_matches(const scenario::Scenario& scenario, const ltl::PlanDocument& plan,
                          const std::string& plan_path);

}  // namespace ferry::planning_bridge
