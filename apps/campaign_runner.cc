#include "apps/campaign_runner.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <set>

#include "apps/run_pipeline.h"

namespace ferry::app {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

// The run folder's JSON outputs (its own files, just written); null when absent.
json read_output(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return json();
  return json::parse(in, nullptr, /*allow_exceptions=*/false);
}

// verify.json writes +∞ (no pair of that kind) as null.
double clearance(const json& round, const char* kind) {
  const json& value = round["min_clearance"][kind];
  return value.is_number() ? value.get<double>() : std::numeric_limits<double>::infinity();
}

}  // namespace

campaign::InstanceResult RunPipelineInstanceRunner::run(const campaign::InstanceTask& task) const {
  RunOptions options;
  options.cycles = task.cycles;
  options.output_dir = task.output_dir;
  options.figures = task.figures;
  options.video = false;  // a campaign's figures are stills; videos cost seconds each
  const RunSummary summary = run_scenario(task.scenario, options);

  campaign::InstanceResult r;
  r.status = summary.status;
  r.failure = summary.failure;
  r.rounds_planned = summary.rounds_planned;
  r.rounds_run = summary.rounds_run;
  r.rounds_reached = summary.rounds_reached;
  r.simulated_time = summary.simulated_time;

  // run_scenario's summary lacks the plan's cost and TS size, round statuses, the verdict's clauses,
  // clearances per kind and stage times: they are read from plan.json, the trajectory's sidecar,
  // verify.json and timing.json (docs/formats.md).
  const json plan = read_output(task.output_dir / "plan.json");
  if (plan.is_object()) {
    r.plan_status = plan.value("status", "");
    if (plan["cost"]["total"].is_number()) r.plan_cost = plan["cost"]["total"].get<double>();
    r.ts_states = plan["ts"].value("reachable", std::uint64_t{0});
    r.ts_transitions = plan["ts"].value("transitions", std::uint64_t{0});
  } else {
    r.plan_status = "explicit";
  }
  const json sidecar = read_output(task.output_dir / "trajectory.csv.json");
  if (sidecar.is_object() && sidecar["rounds"].is_array()) {
    for (const json& round : sidecar["rounds"]) {
      const std::string status = round.value("status", "");
      r.rounds_stuck += status == "stuck";
      r.rounds_timeout += status == "timeout";
    }
  }
  const json verdict = read_output(task.output_dir / "verify.json");
  if (verdict.is_object()) {
    r.verdict = verdict.value("verdict", "");
    std::set<std::string> clauses;
    for (const json& v : verdict["violations"]) clauses.insert(v.value("clause", ""));
    r.violated_clauses.assign(clauses.begin(), clauses.end());
    r.clearance = {std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity(),
                   std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity()};
    for (const json& round : verdict["rounds"]) {
      r.clearance.agent_agent = std::min(r.clearance.agent_agent, clearance(round, "agent_agent"));
      r.clearance.agent_object = std::min(r.clearance.agent_object, clearance(round, "agent_object"));
      r.clearance.object_object = std::min(r.clearance.object_object, clearance(round, "object_object"));
      r.clearance.region_boundary = std::min(r.clearance.region_boundary, clearance(round, "region_boundary"));
    }
  }
  const json timing = read_output(task.output_dir / "timing.json");
  if (timing.is_object()) {
    r.wall.plan = timing.value("plan", 0.0);
    r.wall.simulate = timing.value("simulate", 0.0);
    r.wall.verify = timing.value("verify", 0.0);
    r.wall.figures = timing.value("figures", 0.0);
  }
  r.wall.total = summary.wall_time;
  return r;
}

}  // namespace ferry::app
