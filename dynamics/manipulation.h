#pragma once
// Grasp and release controllers. The paper assumes off-the-shelf ones (Def. 4 for the grasp; the
// release "is defined similarly"); these are joint-space tracking controllers with gravity
// compensation that move an agent, inside its region, between its parking configuration q_i^k
// (Assumption 1) and its carrying configuration (object at its rest spot), and make or break the
// rigid grasp there.
//
// Stepping protocol (one controller per agent and action):
//   ManipulationController c;  c.start_grasp(plant, i, j, k);
//   while (c.status() == ManipulationStatus::kRunning) { plant.set_torques(i, c.update(plant)); plant.step(); }
// update() performs the attach (grasp) itself when the grasp pose is reached, so it takes the plant
// non-const. Every action ends within time_bound() seconds of its start, succeeded or failed.
#include <Eigen/Core>
#include <string>

#include "dynamics/plant.h"

namespace ferry::dynamics {

struct ManipulationOptions {
  double duration = 2.0;         ///< time of the minimum-jerk reference between the configurations (s)
  double settle_timeout = 1.5;   ///< extra time allowed to settle at the goal after the reference ends (s)
  double natural_frequency = 10; ///< ω_n of the closed loop q̈_err + 2ζω_n q̇_err + ω_n² q_err = 0 (rad/s)
  double damping_ratio = 1.0;    ///< ζ (critically damped)
  double position_tolerance = 2e-3;  ///< settled when every |q − q_goal| ≤ this (m, rad)
  double velocity_tolerance = 1e-2;  ///< … and every |q̇| ≤ this (m/s, rad/s)
  /// A grasp fails when the end-effector origin is farther than this from the object's collision
  /// volume (its ellipsoids) at the grasp pose (m).
  double reach_tolerance = 0.02;
  /// Containment margin ε of Defs. 1–2 checked along the way (m); negative: scenario.simulation.epsilon.
  double margin = -1;
};

enum class ManipulationStatus { kIdle, kRunning, kSucceeded, kFailed };
const char* status_name(ManipulationStatus status);

class ManipulationController {
 public:
  explicit ManipulationController(const ManipulationOptions& options = {});

  /// Grasp (Def. 4): agent i, free and parked in `region`, tracks a minimum-jerk path to its carrying
  /// configuration there, settles, checks that its end-effector reaches object j, and attaches it.
  /// Collisions between agent i and object j are ignored from now on (the arm's collision volume
  /// overlaps the object at the grasp pose; see Plant::ignore_collisions) — attached, the holder rule
  /// of the plant takes over. Fails at once if the agent is not free or the object is held.
  void start_grasp(Plant& plant, int agent, int object, int region);
  /// Release: agent i detaches its object (at the first update) and backs off to its parking configuration in
  /// `region`; then collisions with the object resume and the object must lie inside the region
  /// (Def. 2 with margin ε). Fails at once if the agent holds nothing.
  void start_release(Plant& plant, int agent, int region);
  /// Cooperative grasp (a holder of an object with carriers ≥ 2, docs/dynamics.md "Cooperative
  /// groups"): as start_grasp, but towards `q_grasp` (the configuration that puts this holder's
  /// end-effector at its grasp point, scenario::reach_point), and without the attach: the round executor
  /// forms the group (form_group) once every holder has succeeded.
  void start_cooperative_grasp(Plant& plant, int agent, int object, int region, const Eigen::VectorXd& q_grasp);
  /// Cooperative release: the group is dissolved (dissolve_group) before the first update; the holder backs off from
  /// `object` to its parking configuration in `region`, then the object must lie inside it.
  void start_cooperative_release(Plant& plant, int agent, int object, int region);

  /// Joint torques τ_i (N, N·m) for the plant's current state; call once before each Plant::step().
  /// Advances the action (settling checks, attach, final checks). After success or failure it keeps
  /// returning torques that hold the goal (or, on failure, the current reference).
  Eigen::VectorXd update(Plant& plant);

  ManipulationStatus status() const { return status_; }
  /// Why the action failed ("" unless kFailed).
  const std::string& failure() const { return failure_; }
  /// Upper bound on the action's duration: duration + settle_timeout (s).
  double time_bound() const { return options_.duration + options_.settle_timeout; }
  /// The configuration the action drives to (m, rad).
  const Eigen::VectorXd& goal() const { return q_goal_; }

 private:
  enum class Kind { kGrasp, kRelease };
  /// `q_grasp`: the goal of a cooperative grasp (null otherwise); `cooperative`: a group's holder.
  void start(Plant& plant, Kind kind, int agent, int object, int region, const Eigen::VectorXd* q_grasp,
             bool cooperative);
  void fail(std::string reason);
  void finish(Plant& plant);
  /// "" when the agent (and what it holds) lies in the region with margin ε, else the reason.
  std::string containment_problem(const Plant& plant) const;
  /// Reference position, velocity and acceleration at time t since start (minimum jerk).
  void reference(double t, Eigen::VectorXd& q, Eigen::VectorXd& qd, Eigen::VectorXd& qdd) const;

  ManipulationOptions options_;
  ManipulationStatus status_ = ManipulationStatus::kIdle;
  std::string failure_;
  Kind kind_ = Kind::kGrasp;
  int agent_ = -1, object_ = -1, region_ = -1;
  bool cooperative_ = false;  // a group's holder: no attach or detach of its own
  bool detach_pending_ = false;  // a release detaches at its first update
  double start_time_ = 0;
  double margin_ = 0;
  Eigen::VectorXd q_start_, q_goal_;
  Eigen::VectorXd q_hold_;  // held once the action has ended
};

}  // namespace ferry::dynamics
