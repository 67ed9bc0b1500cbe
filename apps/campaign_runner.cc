#include "apps/campaign_runner.h"

#include <algorithm>
#include <memory>

#include "apps/run_figures.h"
#include "ltl/planning/planner.h"
#include "pipeline/pipeline.h"
#include "verify/verifier.h"

namespace ferry::app {

campaign::InstanceResult RunPipelineInstanceRunner::run(const campaign::InstanceTask& task) const {
  pipeline::Options options;
  options.cycles = task.cycles;
  // A campaign's figures are stills; videos cost seconds each.
  const std::unique_ptr<pipeline::FigureDrawer> figures = task.figures ? run_figure_drawer(false) : nullptr;
  std::filesystem::path written;
  const pipeline::Report report = pipeline::run_scenario_file(task.scenario, options, {task.output_dir, false}, figures.get(), written);

  campaign::InstanceResult r;
  switch (report.status) {
    case pipeline::RunStatus::kPass: r.status = campaign::InstanceStatus::kPass; break;
    case pipeline::RunStatus::kFail: r.status = campaign::InstanceStatus::kFail; break;
    case pipeline::RunStatus::kUnsatisfiable: r.status = campaign::InstanceStatus::kUnsatisfiable; break;
  }
  r.failure = report.failure;
  r.plan_status = report.planned ? ltl::status_name(report.plan_status) : "explicit";
  if (report.planned && report.plan_status == ltl::PlanStatus::kSatisfied) r.plan_cost = report.plan_cost;
  r.ts_states = report.ts_states;
  r.ts_transitions = report.ts_transitions;
  r.rounds_planned = report.rounds_planned;
  r.rounds_run = report.rounds_run;
  r.rounds_reached = report.rounds_reached;
  for (const pipeline::RoundResult& round : report.rounds) {
    r.rounds_stuck += round.status == RoundStatus::kStuck;
    r.rounds_timeout += round.status == RoundStatus::kTimeout;
  }
  if (report.verification_run) {
    r.verdict = verify::verdict_name(report.verdict);
    r.violated_clauses = report.violated_clauses;
    std::sort(r.violated_clauses.begin(), r.violated_clauses.end());
    const verify::ClearanceSummary& c = report.min_clearance;
    r.clearance = {c.agent_agent, c.agent_object, c.object_object, c.region_boundary};
  }
  r.simulated_time = report.simulated_time;
  r.wall = {report.wall.plan, report.wall.simulate, report.wall.verify, report.wall.figures, report.wall.total};
  return r;
}

}  // namespace ferry::app
