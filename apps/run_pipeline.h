#pragma once
// The paper's hybrid framework end to end (`ferry run`, `ferry demo`): plan from the LTL tasks (or
// take the scenario's rounds), execute the prefix and C cycles of the suffix in the physics plant,
// verify every round in strict mode, and write plan, trajectory, verdict, figures, video and a
// report into one output folder, atomically (common/output_folder.h: staged, then swapped in).
#include <filesystem>
#include <functional>
#include <string>

namespace ferry::app {

struct RunOptions {
  int cycles = 2;                    ///< executions of the plan's suffix after its prefix
  /// Plan against this HOA v1 automaton instead of translating the tasks (empty: translate them).
  std::filesystem::path automaton;
  std::filesystem::path output_dir;  ///< default out/<scenario name>
  /// Also write into a folder holding files Ferry did not write (they are kept; docs/formats.md).
  bool force = false;
  bool figures = true;               ///< figures and video (needs rendering; skipped with a note if EGL fails)
  bool video = true;
  /// Progress lines (round i of n, simulated time, real-time factor); empty = silent.
  std::function<void(const std::string&)> progress;
};

struct RunSummary {
  std::string scenario;
  std::string status;  ///< "pass", "fail" (a round not reached or a violation) or "unsatisfiable"
  std::string failure;  ///< why, when not "pass"
  int plan_states = 0;  ///< TS states of the plan (prefix + one period of the suffix); 0 without a plan
  int rounds_planned = 0, rounds_run = 0, rounds_reached = 0;
  bool verified = false;
  double min_clearance = 0;  ///< m, smallest body–body clearance over the run
  double simulated_time = 0;  ///< s
  double wall_time = 0;       ///< s
  std::filesystem::path output_dir;
};

/// Runs the whole loop. Throws ferry::InputError on bad input (nothing is written then).
RunSummary run_scenario(const std::filesystem::path& scenario_path, const RunOptions& options);

/// The summary as a JSON object (for --json).
std::string summary_json(const RunSummary& summary);

}  // namespace ferry::app
