#pragma once
// The paper's hybrid framework end to end, as a library (`ferry run`, `ferry demo`, campaigns):
// plan the rounds from the LTL tasks (Sec. 4, Def. 7) or take the scenario's own, execute the prefix
// and C cycles of the suffix under the control law (6), verify every round in strict mode (Defs. 1–5),
// draw the figures and write the report. The stages pass values (PlannedRounds, the rounds, the
// Trajectory, the verifier's report and the run's Report); files are written only at the edge
// (write_run), so an instance can run entirely in memory and keep only its Report (campaigns that
// keep summaries only). Figures go through FigureDrawer, which this library does not implement: it
// links no rendering and runs without it.
#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "common/output_folder.h"
#include "common/progress.h"
#include "common/round_status.h"
#include "ltl/planning/planner.h"
#include "ltl/planning/planning_problem.h"
#include "scenario/scenario.h"
#include "scenario/trajectory.h"
#include "verify/verifier.h"

namespace ferry::pipeline {

struct Options {
  int cycles = 2;  ///< executions of the plan's suffix after its prefix (1 to 1000)
  /// Plan against this HOA v1 automaton instead of translating the tasks (empty: translate them).
  std::filesystem::path automaton;
  /// Progress lines, one per event of every stage: planning (start, outcome), each round (its index
  /// as in report.md, k of n, simulated time, real-time factor, ETA), verification (start, verdict),
  /// the files written, each figure and the video's frames (with ETAs), and the figures' total;
  /// empty = silent.
  std::function<void(const std::string&)> progress;
  /// Counter lines within the planning and verification stages ("plan: exploring the transition
  /// system, …", "verify: 1,200 of 9,000 samples checked, ETA 12 s"), each of which the stage's next
  /// line supersedes: a terminal can show them in place. Empty = they go to `progress` as plain lines.
  std::function<void(const std::string&)> progress_update;
  /// At most one counter line per this many seconds of a stage, the first after that long (a stage
  /// quicker than this shows none); 0 = at every report of the planner or verifier (tests).
  double counter_interval = kCounterInterval;
};

/// Stage 1: the rounds to execute and where they come from.
struct PlannedRounds {
  bool from_plan = false;  ///< false: the scenario lists its rounds explicitly (no planning)
  ltl::PlanningProblem problem;  ///< from_plan only
  ltl::Plan plan;                ///< from_plan only
  std::vector<scenario::Round> rounds;  ///< the prefix, then `cycles` times the suffix
  std::vector<std::string> part;        ///< per round: "prefix", "cycle 1", …, or "scenario"
};

/// How a run ended: every round reached and verified, a round failed or verification failed, or no
/// plan (unsatisfiable tasks or a planning budget reached).
enum class RunStatus { kPass, kFail, kUnsatisfiable };
/// "pass", "fail", "unsatisfiable".
const char* status_name(RunStatus status);

/// Wall-clock seconds per stage (they vary run to run: kept out of report.md).
struct StageTimes {
  double plan = 0, simulate = 0, verify = 0, figures = 0;
  double total = 0;  ///< the whole run, loading and writing included where the caller did them
};

/// One executed round as the simulator ended it and the verifier judged it.
struct RoundResult {
  int index = 0;
  RoundStatus status = RoundStatus::kDone;
  std::string detail;  ///< why, for a status other than reached/done
  double t_start = 0, t_end = 0;  ///< simulated time (s)
  bool verified = false;          ///< the verifier passed this round
  verify::ClearanceSummary min_clearance;  ///< from the verifier (m; +inf for a class without pairs)
};

/// What a run produced, as one value: what a campaign records per instance.
struct Report {
  std::string scenario;  ///< its name
  RunStatus status = RunStatus::kUnsatisfiable;
  std::string failure;  ///< why, when not kPass
  bool planned = false;  ///< the rounds came from the planner
  /// Planner outcome and the plan's cost (total = prefix + beta · suffix); when `planned`.
  ltl::PlanStatus plan_status = ltl::PlanStatus::kUnsatisfiable;
  double plan_cost = 0;
  std::uint64_t ts_states = 0, ts_transitions = 0;  ///< reachable TS of Def. 7 (when `planned`)
  int plan_states = 0;  ///< TS states of the plan (prefix + one period of the suffix); 0 without a plan
  int rounds_planned = 0, rounds_run = 0, rounds_reached = 0;
  std::vector<RoundResult> rounds;  ///< the executed rounds, in order
  bool verification_run = false;    ///< something was simulated, so the verifier ran
  verify::Verdict verdict = verify::Verdict::kFail;  ///< when verification_run
  bool verified = false;  ///< verification_run and verdict == kPass
  /// The clauses (docs/verification.md §2) with at least one violation, each once, in report order.
  std::vector<std::string> violated_clauses;
  verify::ClearanceSummary min_clearance;  ///< per kind, the smallest over all rounds (m)
  /// Smallest body–body clearance (agent–agent, agent–object, object–object) over the run (m).
  double min_body_clearance = 0;
  double simulated_time = 0;  ///< s
  StageTimes wall;
};

/// Everything a run computed, in memory.
struct RunResult {
  PlannedRounds planned;
  scenario::Trajectory trajectory;         ///< empty when nothing was simulated
  std::optional<verify::Report> verdict;   ///< the strict verifier's report, when something was simulated
  Report report;
};

/// Stage 1. Throws ferry::InputError on bad input: an automaton with a scenario of explicit rounds,
/// an automaton file that does not read, a proposition no label set provides.
PlannedRounds plan_rounds(const scenario::Scenario& scenario, const Options& options);
/// Stage 2: the rounds in the physics plant; stops after the first round neither reached nor done.
scenario::Trajectory simulate(const scenario::Scenario& scenario, const PlannedRounds& planned, const Options& options);
/// Stage 3: strict verification of the rounds that were attempted; `progress` as in verify::verify.
verify::Report verify_rounds(const scenario::Scenario& scenario, const PlannedRounds& planned,
                             const scenario::Trajectory& trajectory, const verify::SampleProgress& progress = {});

/// Stages 1–3 in memory; no file is written. Throws ferry::InputError on bad input (cycles out of
/// range, see plan_rounds).
RunResult run(const scenario::Scenario& scenario, const Options& options);

/// Figures of a run, as files in the output folder with a caption each, and notes for those that could
/// not be drawn.
struct FigureList {
  std::vector<std::pair<std::string, std::string>> files;  ///< (file name, caption)
  std::vector<std::string> notes;
};

/// Stage 4, implemented where rendering lives (apps/ glue over viz/): draws a run's figures into
/// `out`. `ts_dot` is the transition system's DOT text when ts.dot was written, else "". A figure that
/// cannot be drawn becomes a note: every outcome of a run ends in a report.
class FigureDrawer {
 public:
  virtual ~FigureDrawer() = default;
  /// `progress` (may be empty) takes a line per figure and for the video's frames, with an ETA.
  virtual FigureList draw(const scenario::Scenario& scenario, const RunResult& run, const std::string& ts_dot, OutputFolder& out,
                          const std::function<void(const std::string&)>& progress) = 0;
};

/// The edge: writes plan.json and ts.dot (planned runs), trajectory.csv with its sidecar and
/// verify.json (when something was simulated), the figures through `figures` (none when null),
/// report.md and timing.json into `out`, and adds the time it took to run.report.wall (figures and
/// total). Does not commit `out`.
void write_run(OutputFolder& out, const scenario::Scenario& scenario, const Options& options, RunResult& run,
               FigureDrawer* figures);

/// report.md: byte-identical for the same scenario and seed (no wall times in it).
std::string report_markdown(const scenario::Scenario& scenario, const Options& options, const RunResult& run,
                            const std::vector<std::string>& files, const FigureList& figures);

/// The summary line of a run as a JSON object (`ferry run --json`); `output_dir` as given.
std::string summary_json(const Report& report, const std::filesystem::path& output_dir);

/// Where a run from a scenario file goes.
struct FolderOptions {
  std::filesystem::path output_dir;  ///< default out/<scenario name>
  /// Also write into a folder holding files Ferry did not write (they are kept; docs/formats.md).
  bool force = false;
};

/// Loads the scenario, claims the output folder (before any work, so a refused folder costs
/// nothing), runs, writes and commits. Throws ferry::InputError on bad input (nothing is written).
/// Returns the report and sets `output_dir` to the folder written.
Report run_scenario_file(const std::filesystem::path& scenario_path, const Options& options, const FolderOptions& folder,
                         FigureDrawer* figures, std::filesystem::path& output_dir);

}  // namespace ferry::pipeline
