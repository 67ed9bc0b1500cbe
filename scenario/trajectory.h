#pragma once
// The trajectory exchange format (docs/formats.md): a CSV with one row per sample, written by
// `ferry simulate`, read by the verifier and the renderer, and writable by any other simulator.
// A JSON sidecar (<file>.json) records how it was made and what each round was.
#include <Eigen/Core>
#include <filesystem>
#include <limits>
#include <string>
#include <vector>

#include "common/round_status.h"
#include "geometry/ellipsoid.h"
#include "scenario/scenario.h"

namespace ferry::scenario {

struct TrajectorySample {
  double t = 0;                            ///< s
  int round = 0;                           ///< index of the round this sample belongs to
  std::vector<Eigen::VectorXd> q, qd;      ///< per agent (m, rad; m/s, rad/s)
  std::vector<int> grasp;                  ///< per agent: object index or -1
  std::vector<geometry::Pose> object_pose; ///< per object: X_WO
  /// φ and V of the navigation function governing this round; NaN when no motion round governs the
  /// sample (grasp, release or idle rounds), written as an empty cell.
  double phi = std::numeric_limits<double>::quiet_NaN();
  double V = std::numeric_limits<double>::quiet_NaN();
};

/// A stall escape the simulator used in a round (docs/control.md): at time t, for these agents.
struct EscapeRecord {
  double t = 0;             ///< s
  std::vector<int> agents;  ///< scenario indices
  std::string what;         ///< what was changed, with its seeded parameters
};

/// A split of a round the simulator could not finish in one piece (docs/control.md, round splitting):
/// from time t the agents that had not arrived continued as a sub-round with a fresh normalization of
/// the navigation function, hence a fresh Lyapunov budget: V of Lemma 1 restarts after t.
struct SubRoundRecord {
  double t = 0;             ///< s: the last sample of the previous sub-round
  std::vector<int> agents;  ///< scenario indices of the agents that had not arrived
  std::string why;          ///< what ended the previous sub-round (timeout or stall)
};

/// Outcome of one round, in the sidecar.
struct RoundRecord {
  int index = 0;
  Round actions;
  RoundStatus status = RoundStatus::kDone;
  /// Human-readable reason for a non-reached status; for a round reached in sub-rounds, its splits;
  /// "" otherwise.
  std::string detail;
  double t_start = 0, t_end = 0;  ///< simulated time (s)
  double wall_time = 0;           ///< s of wall-clock time
  /// Steps in which the simulator clamped a moving agent's torque to its effort limit (0 if unknown).
  long saturated_steps = 0;
  /// Per agent (scenario order): time from the round start until it was first in its goal region at
  /// rest (s); NaN for agents that did not move or did not arrive, or when unknown.
  std::vector<double> time_to_goal;
  std::vector<EscapeRecord> escapes;  ///< in order; empty when none was needed (or unknown)
  std::vector<SubRoundRecord> sub_rounds;  ///< splits, in order; empty when the round ran in one piece
};

struct Trajectory {
  std::vector<TrajectorySample> samples;
  std::vector<RoundRecord> rounds;  ///< from the sidecar; may be empty for foreign trajectories
  double dt = 0;                    ///< integration step (s), from the sidecar; 0 if unknown
  std::uint64_t seed = 0;
  /// Per agent, per coordinate: the bound the simulator clamped the joint torque to (N, N·m; +∞ for a
  /// coordinate it never clamped). From the sidecar's `effort_limits`; empty if unknown (sidecars
  /// written before it was recorded, foreign trajectories).
  std::vector<Eigen::VectorXd> effort_limits;
  /// Cooperative grasps (docs/dynamics.md "Cooperative groups"): the bound the simulator clamped each
  /// row of a closing constraint to (N for its forces, N·m for its moments), and the largest distance
  /// from a first holder's end-effector frame origin to a closing pivot on its object (m). From the
  /// sidecar's `closing`; +∞ if unknown (sidecars written before it was recorded, foreign trajectories).
  double closing_force_limit = std::numeric_limits<double>::infinity();
  double closing_pivot_reach = std::numeric_limits<double>::infinity();
};

/// The CSV header row for a scenario, column by column.
std::vector<std::string> trajectory_columns(const Scenario& scenario);
/// Throws InputError unless the CSV `path` and its sidecar `<path>.json` may both be written
/// (common/atomic_file.h's require_output_path): a command checks before it simulates.
void require_trajectory_outputs(const std::filesystem::path& path);
/// Writes the CSV (atomically) and, when `with_sidecar`, `<path>.json` describing rounds and settings.
void write_trajectory(const std::filesystem::path& path, const Scenario& scenario, const Trajectory& trajectory,
                      bool with_sidecar = true);
/// Reads a CSV (and its sidecar if present). Throws ferry::InputError naming the file, line and column
/// on unknown or missing columns, non-numeric or non-finite cells, time running backwards, unknown
/// object names in grasp cells, or rows of the wrong length.
Trajectory read_trajectory(const std::filesystem::path& path, const Scenario& scenario);
/// The same from text (for tests and fuzzing); `source_name` is used in messages.
Trajectory parse_trajectory_csv(const std::string& text, const std::string& source_name, const Scenario& scenario);
/// Reads the sidecar text into `trajectory` (seed, dt, rounds). Throws ferry::InputError naming the
/// field and value on a missing, unknown or mistyped field, a sidecar written for another scenario
/// (its `scenario` name differs), an unknown round status, dt outside (0, 0.1] s, rounds that are
/// out of order or whose actions do not apply to the state the previous rounds reach.
void parse_trajectory_sidecar(const std::string& text, const std::string& source_name, const Scenario& scenario,
                              Trajectory& trajectory);

}  // namespace ferry::scenario
