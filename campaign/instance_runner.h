#pragma once
// What a campaign needs from the loop plan → simulate → verify (→ figures) for one instance, and
// what it records of it. The campaign runs each instance through an InstanceRunner inside a worker
// process of its own (campaign/worker.h); the app provides the runner that wires the modules.
#include <cstdint>
#include <filesystem>
#include <limits>
#include <string>
#include <vector>

namespace ferry::campaign {

/// Wall-clock seconds per stage of one instance; they vary run to run, unlike everything else.
struct StageTimes {
  double plan = 0, simulate = 0, verify = 0, figures = 0, total = 0;
};

/// The smallest clearance (m) of each kind over the whole run, from the verifier; +∞ when no pair
/// of that kind exists, NaN when nothing was simulated.
struct Clearances {
  double agent_agent = std::numeric_limits<double>::quiet_NaN();
  double agent_object = std::numeric_limits<double>::quiet_NaN();
  double object_object = std::numeric_limits<double>::quiet_NaN();
  double region_boundary = std::numeric_limits<double>::quiet_NaN();
};

/// How one instance ended, written by its name (status_name) in results.jsonl, campaign.csv,
/// campaign.json and summary.md.
enum class InstanceStatus {
  kPass,           ///< "pass": every round reached its goals and strict verification passed
  kFail,           ///< "fail": a round ended stuck, in collision or by timeout, or verification failed
  kUnsatisfiable,  ///< "unsatisfiable": the planner found no plan for the tasks
  kInvalid,        ///< "invalid": the run refused its input (the message says why)
  kError,          ///< "error": the worker crashed, exceeded a limit or threw (stderr kept)
};
/// The status's name: "pass", "fail", "unsatisfiable", "invalid", "error".
const char* status_name(InstanceStatus status);
/// The status named `name`; throws ferry::InputError naming `where` and the name for any other text.
InstanceStatus parse_status(const std::string& name, const std::string& where);

/// The outcome of one instance.
struct InstanceResult {
  // Filled by the campaign.
  std::string id;
  int index = 0;
  std::uint64_t seed = 0;
  std::vector<std::string> values;  ///< one per sweep
  int agents = 0, objects = 0, regions = 0;
  // Filled by the runner (or the worker, for invalid and error).
  InstanceStatus status = InstanceStatus::kError;
  std::string failure;      ///< why, when not pass
  std::string plan_status;  ///< the planner's status name; "explicit" for a scenario with rounds
  double plan_cost = std::numeric_limits<double>::quiet_NaN();
  std::uint64_t ts_states = 0, ts_transitions = 0;  ///< reachable states and transitions of Def. 7's TS
  int rounds_planned = 0, rounds_run = 0, rounds_reached = 0, rounds_stuck = 0, rounds_timeout = 0;
  std::string verdict;  ///< the strict verifier's verdict name; "" when nothing was verified
  std::vector<std::string> violated_clauses;  ///< distinct clauses, sorted
  Clearances clearance;
  double simulated_time = 0;  ///< s
  StageTimes wall;
  std::string stderr_tail;  ///< the last part of the worker's stderr, for error
};

/// One instance to run: its scenario file and the folder its outputs go into.
struct InstanceTask {
  std::filesystem::path scenario;
  std::filesystem::path output_dir;  ///< a new folder (the runner creates it)
  int cycles = 1;
  bool figures = false;
};

class InstanceRunner {
 public:
  virtual ~InstanceRunner() = default;
  /// Runs the whole loop for `task` and fills the runner's fields of the result. Throws
  /// ferry::InputError on bad input (recorded as invalid); anything else it throws is an error.
  virtual InstanceResult run(const InstanceTask& task) const = 0;
};

}  // namespace ferry::campaign
