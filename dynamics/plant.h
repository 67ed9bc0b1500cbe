#pragma once
// The physical plant of the paper: N agents with the joint-space dynamics (1) and M free objects with
// the dynamics (3), simulated by Bullet's Featherstone multibody solver in double precision. Agents
// are fixed-base multibodies built from their URDF kinematic chains; objects are free rigid bodies
// resting on a ground plane z = 0; a rigid grasp (Def. 4) makes the object a link of the agent's
// multibody, fixed to the end-effector (exact: no constraint, no sag), and a free body again on
// release. Bullet stays behind this header (dynamics/internal/, plant.cc).
//
// The plant advances in exact steps of dt with the torques last set (Bullet clears applied torques
// every step; the plant re-applies them). It is deterministic: the same scenario, options and call
// sequence give bit-identical states.
#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

#include "dynamics/rigid_body_terms.h"
#include "geometry/ellipsoid.h"
#include "scenario/scenario.h"

namespace ferry::dynamics {

using Vector6d = Eigen::Matrix<double, 6, 1>;

struct PlantOptions {
  double dt = 0;                                   ///< integration step (s); 0 takes scenario.simulation.dt
  geometry::Vec3 gravity = standard_gravity();     ///< m/s², world frame
  double link_damping = 0;                         ///< Bullet's linear and angular body damping (1/s); 0 for eq. (1)
  bool allow_sleeping = false;                     ///< Bullet skips gravity on sleeping bodies: keep off
  int solver_iterations = 20;                      ///< constraint/contact solver iterations per step
  double friction = 0.8;                           ///< Coulomb friction coefficient of objects and ground
  /// Clamp every joint torque to ±(its URDF effort limit) in step(), as real actuators do; a joint
  /// whose URDF gives no effort (0) is never clamped.
  bool saturate_torques = true;
  /// Bullet's error reduction (Baumgarte factor) of contacts once the objects have settled. Bullet
  /// removes a penetration by adding a push-out velocity, i.e. kinetic energy that Lemma 1 does not
  /// have: a carried cube that touches the ground in its carrying configuration (the bundled models)
  /// and is pressed into it by the arm's swing bounced back with 1e-3 J, and V rose (docs/control.md).
  /// 0 keeps contacts velocity-level only (no approach, no push-out): a penetration then stays the
  /// overshoot of one step (≤ 0.1 mm in the small campaign). Bullet's split impulse, which would
  /// remove it without energy, is not implemented for multibody contacts.
  double contact_erp = 0;
};

/// A body of the plant, as named in contacts.
struct BodyRef {
  enum class Kind { kGround, kAgent, kObject };
  Kind kind = Kind::kGround;
  int index = -1;  ///< agent or object index in the scenario (-1 for the ground)
  int link = -1;   ///< for agents: link index in the agent's KinematicChain
  bool operator==(const BodyRef& o) const { return kind == o.kind && index == o.index && link == o.link; }
};

/// A penetrating contact point found by Bullet's narrow phase after the last step.
struct Contact {
  BodyRef a, b;
  std::string name_a, name_b;   ///< "ground", "<agent>/<link>" or "<object>"
  geometry::Vec3 p_W;           ///< midpoint of the two witness points (m)
  geometry::Vec3 normal_W;      ///< contact normal, pointing from b to a
  double penetration = 0;       ///< penetration depth, > 0 (m)
};

/// What the constraint that closes a cooperative grasp transmitted in the last step (Plant::close_grasp).
struct ClosingLoad {
  double force = 0;   ///< |f| (N), the force between the end-effector and the object
  double torque = 0;  ///< |m| (N·m), the moment between them
};

class Plant {
 public:
  /// Builds the world from the scenario: agents at initial_configuration(i) at rest, objects placed at
  /// initial_object_pose(j) and settled onto the ground for 0.1 s of simulated time (within a few nm of
  /// it, and at rest), then initial grasps attached. Throws ferry::InputError if a model
  /// cannot be simulated (a moving joint carrying no mass, an object without a visual box, dt ≤ 0).
  Plant(const scenario::Scenario& scenario, const PlantOptions& options = {});  // copies the scenario
  ~Plant();
  Plant(const Plant&) = delete;
  Plant& operator=(const Plant&) = delete;

  const scenario::Scenario& scenario() const { return scenario_; }
  int num_agents() const;
  int num_objects() const;
  double dt() const { return dt_; }
  /// Simulated time since construction (s): step_count() · dt.
  double time() const;
  long step_count() const { return step_count_; }

  /// Joint positions q_i (m, rad) and velocities q̇_i (m/s, rad/s) in the chain's q order.
  Eigen::VectorXd q(int agent) const;
  Eigen::VectorXd qd(int agent) const;
  /// Both at once into q and qd, reusing their memory when they already have the size (the round
  /// executor reads every agent every step).
  void joint_state(int agent, Eigen::VectorXd& q, Eigen::VectorXd& qd) const;
  /// X_WO: pose of the object's frame (its URDF root link) in the world.
  geometry::Pose object_pose(int object) const;
  /// [v_WOo; ω_WO]: linear velocity of the object frame's origin and angular velocity, world frame
  /// (m/s, rad/s).
  Vector6d object_twist(int object) const;
  /// Index of the object agent i holds, -1 when free.
  int grasped_object(int agent) const;
  /// X_EO of the current grasp of agent i (fixed at attach time). Requires grasped_object(i) ≥ 0.
  const geometry::Pose& grasp_transform(int agent) const;
  /// The held load of agent i (for rigid_body_terms.h), empty when free.
  std::optional<HeldLoad> held_load(int agent) const;

  /// Overwrites agent i's joint state. A held object is moved with the end-effector (keeping X_EO)
  /// and given the end-effector's rigid velocity. For tests and replanning, not during control.
  void set_agent_state(int agent, const Eigen::VectorXd& q, const Eigen::VectorXd& qd);
  /// Places a free object at X_WO, at rest. Requires that nobody holds it.
  void set_object_pose(int object, const geometry::Pose& X_WO);

  /// g_i(q_i), or ḡ_{i,j} of eq. (6b) when holding object j, at the current state (N, N·m).
  Eigen::VectorXd gravity_compensation(int agent) const;
  /// The same from agent i's link poses at its current q (X_WL = chain.link_poses(q(i))), for a
  /// controller that has computed them already.
  Eigen::VectorXd gravity_compensation(int agent, const std::vector<geometry::Pose>& X_WL) const;
  /// The same into `g`, reusing its memory (the round executor's per-step path allocates nothing).
  void gravity_compensation(int agent, const std::vector<geometry::Pose>& X_WL, Eigen::VectorXd& g) const;
  /// B_i(q_i), or B̄_{i,j} of eq. (6b) when holding object j, at the current state.
  Eigen::MatrixXd mass_matrix(int agent) const;
  /// ½ q̇ᵀ B q̇ (J) at the current state, B as in mass_matrix, from agent i's link poses at its
  /// current q (X_WL = chain.link_poses(q(i))). Reads the joint state into the plant's scratch
  /// memory: not to be called from two threads on one plant at once.
  double kinetic_energy(int agent, const std::vector<geometry::Pose>& X_WL) const;

  /// Joint torques τ_i (N, N·m) applied during every following step until set again.
  void set_torques(int agent, const Eigen::VectorXd& tau);
  const Eigen::VectorXd& torques(int agent) const;
  /// The bound step() clamps each of agent i's torques to (N, N·m; +∞ where not clamped): the URDF
  /// effort limits, unless PlantOptions::saturate_torques is off.
  const Eigen::VectorXd& effort_limits(int agent) const;
  /// Number of steps so far in which some torque of agent i was clamped.
  long saturated_steps(int agent) const;
  /// Advances exactly one step of dt, with each torque clamped to its effort limit.
  void step();

  /// Rigid grasp (Def. 4): fixes object j to agent i's end-effector at their current relative pose
  /// (the object takes the end-effector's velocity: attach at rest), and turns off collision between
  /// agent i and object j. Requires agent i free and object j not held.
  void attach(int agent, int object);
  /// Releases agent i's object (no-op when free) with the end-effector's rigid velocity; collisions
  /// between them resume.
  void detach(int agent);

  /// Turns collisions between agent i and object j off (ignore = true) or back on. A grasp
  /// controller closing on an object needs it: the paper's collision volumes of the arm overlap the
  /// object in the carrying configuration, where a real gripper would close around it.
  void ignore_collisions(int agent, int object, bool ignore);

  /// Cooperative groups (dynamics/cooperative_group.h, docs/dynamics.md "Cooperative groups"): fixes
  /// agent i's end-effector to object j, which another agent holds (attach), at their current
  /// relative pose, closing the kinematic chain, and turns off collisions between them. A velocity-
  /// level Bullet constraint (6 rows), unlike attach's exact fixed link. Requires agent i free and
  /// not closed on another object; agent i must not attach, nor j's holder detach, until opened.
  void close_grasp(int agent, int object);
  /// Removes agent i's closing constraint (no-op without one); collisions with the object resume.
  void open_grasp(int agent);
  /// The object agent i's grasp is closed on, −1 when none.
  int closed_grasp_object(int agent) const;
  /// The load on agent i's closing constraint in the last step (zero without one).
  ClosingLoad closing_load(int agent) const;
  /// The bound F on each of a closing constraint's six rows: Bullet clamps each row's impulse in a step
  /// to ±F·dt, so its force components (world axes) are at most F (N) and its moment components (axes
  /// of the end-effector frame) at most F (N·m). The heaviest cooperative object's weight (0
  /// when the scenario has none).
  double closing_force_limit() const;
  /// The largest distance so far from a first holder's end-effector frame origin to the pivot of a
  /// grasp closed on its object (m; 0 before any): where a closing constraint's wrench acts on it.
  double closing_pivot_reach() const;

  /// Penetrating contacts between distinct bodies, excluding object–ground, holder–held-object and
  /// ignored pairs (agents never touch the ground: they do not collide with it). Sorted by (a, b)
  /// body, deterministic. Bullet finds contacts at the start of a step, before integrating: they
  /// describe the state one dt before the current one (none before the first step).
  std::vector<Contact> contacts() const;

 private:
  struct World;  // Bullet objects (plant.cc)
  scenario::Scenario scenario_;  // an owned copy: no lifetime tie to the caller's
  double dt_ = 0;
  long step_count_ = 0;
  std::unique_ptr<World> world_;
};

}  // namespace ferry::dynamics
