#pragma once
// Runs synchronized rounds (Def. 7 (iii)) in the physical plant: the transitions and transports of a
// round move under the control law (6) on the round's navigation function (5); grasps and releases
// run the dynamics module's manipulation controllers (a failed one ends the round as `stuck`); idle agents are held still with gravity compensation and damping.
// A cooperative object's holders grasp it jointly (each at its own grasp point, then one closed chain:
// dynamics/cooperative_group.h), transport it as a group on the group's navigation function
// (navfn/cooperative_navigation.h) and release it jointly (docs/control.md "Cooperative groups").
// Every outcome is a status with a reason, never silence.
#include <functional>
#include <string>
#include <vector>

#include "common/round_status.h"
#include "dynamics/plant.h"
#include "navfn/controller.h"
#include "navfn/navigation_function.h"
#include "scenario/scenario.h"
#include "scenario/trajectory.h"

namespace ferry::navfn {

using ferry::RoundStatus;
using ferry::status_name;

struct ExecutorOptions {
  NavigationOptions navigation;  ///< κ is taken from the scenario; the rest as documented
  /// An agent is "nearly at rest" when |q̇| (mixed m/s and rad/s) is below this.
  double rest_speed = 0.02;
  /// Dense sampling (docs/control.md "Round execution"): while some agent's |q̇| (mixed, as
  /// rest_speed) times the scenario's sample_period exceeds this (m, rad), a sample is recorded at
  /// every step, not only every sample period. Strict verification's acceleration bound needs short
  /// intervals where the motion is fast (docs/verification.md §3.1 "Speed range"): 5 mm (or mrad) per
  /// 2 ms sample is 2.5 m/s (rad/s), below the 3.24 rad/s at which the first holder of a 1 m bar lost
  /// its bound at 2 ms, and above every speed of the paper's runs. +inf: samples every period only.
  double dense_sampling_motion = 0.005;
  /// Stuck: for this long (s), no unfinished moving agent's tracked point moved more than
  /// `stuck_distance` (m) while every one of them was nearly at rest.
  double stuck_time = 5.0;
  double stuck_distance = 0.01;
  /// A stall (the stuck condition above) is first met by an escape (docs/control.md): the stalled
  /// agents' goal terms get a seeded anisotropic metric that leans their pull to one side. Up to this
  /// many escapes per round; a stall after the last one ends the round as `stuck`.
  int max_escapes = 3;
  /// Round splitting, the last resort (docs/control.md): when a round would end as `timeout` or as
  /// `stuck` after its escapes while some movers have arrived and the others have not, the others
  /// continue as a sub-round of the same round — γ renormalized at the current configuration (a fresh
  /// Lyapunov budget), a fresh max_round_time and max_escapes — with the arrived agents held at their
  /// goals by the same navigation function. A split needs more arrived agents than the previous one,
  /// so a round has at most (movers − 1) of them. false: a timeout or stall ends the round.
  bool split_rounds = true;
  /// c of the proximity damping d·(1 + c·(1 − ψ_i)/ψ_i) applied to each mover (navfn/controller.h);
  /// 0 gives the plain damping d of (6).
  double proximity_gain = 2.0;
  /// The approach braking (navfn/controller.h approach_braking_damping): a mover's damping is at
  /// least 2 m_n v/s while it approaches something at speed v with separation s. false: the proximity
  /// damping alone.
  bool approach_braking = true;
  /// Called by run_rounds after each round with its record (progress displays); may be empty.
  std::function<void(const scenario::RoundRecord&)> on_round_end;
};

struct RoundOutcome {
  RoundStatus status = RoundStatus::kDone;
  /// Which agent, pair or bodies, and where; "" when reached/done in one piece; for a round reached in
  /// sub-rounds, its splits ("in 2 sub-rounds: at t = 120 s a3 continued (timeout after 120 s)").
  std::string detail;
  double t_start = 0, t_end = 0;  ///< simulated time (s)
  double wall_time = 0;           ///< s
  double V_start = 0;             ///< V of Lemma 1 at the round start (J)
  /// Largest increase of V between consecutive samples over the round (J): zero in exact arithmetic
  /// (dV/dt = −d|q̇|² ≤ 0), so it measures the integration error.
  double max_V_increase = 0;
  /// Steps of the round in which the plant clamped some moving agent's torque to its effort limit
  /// (Plant::saturated_steps): where it is > 0, what was applied was not the law (6).
  long saturated_steps = 0;
  /// Per agent (scenario order): simulated time from the round start to the first sample at which it
  /// was in its goal region at rest (the `reached` test of one agent); NaN for agents that do not move
  /// or did not arrive.
  std::vector<double> time_to_goal;
  /// The stall escapes used (when, which agents, what), in order.
  std::vector<scenario::EscapeRecord> escapes;
  /// The splits of the round into sub-rounds (when, who continued, why), in order.
  std::vector<scenario::SubRoundRecord> sub_rounds;
};

/// Median and largest of the finite entries of a round's time_to_goal (s); NaN if there are none.
double median_time_to_goal(const std::vector<double>& time_to_goal);
double worst_time_to_goal(const std::vector<double>& time_to_goal);

/// Runs one round from the plant's current state; `state` is the discrete state at the round start.
/// Appends samples (every sample_period, the first at the round start, and at every step while
/// motion is fast: ExecutorOptions::dense_sampling_motion) to `samples`. The round must
/// be valid for `state` (scenario::check_round); throws ferry::InputError otherwise.
RoundOutcome execute_round(dynamics::Plant& plant, const scenario::DiscreteState& state, const scenario::Round& round,
                           int round_index, const ExecutorOptions& options,
                           std::vector<scenario::TrajectorySample>& samples);

/// Runs the rounds in order from the scenario's initial state (each round starts when every agent of
/// the previous one has finished) and stops after the first round that is neither reached nor done.
/// The result holds every sample and one RoundRecord per executed round.
scenario::Trajectory run_rounds(const scenario::Scenario& scenario, const std::vector<scenario::Round>& rounds,
                                const ExecutorOptions& options = {});

}  // namespace ferry::navfn
