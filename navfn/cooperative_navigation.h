#pragma once
// The navigation function, control law and Lyapunov function of a cooperative group (beyond the
// paper; docs/control.md "Cooperative groups"): n holders and the object they carry together, one
// closed kinematic chain (dynamics/cooperative_group.h), moving as one transport of Def. 5.
//
// The group enters the round's navigation scene (5) as n moving agents over the stacked
// configuration (q_1, …, q_n) of its holders: the first holder carries the object's bodies (its
// tracked point is the object's origin, the goal coordinate), the others track their grasp points,
// which are points of the object too, so that together the goal terms fix the object's pose. Pair
// terms that the rigid grasp fixes are exempt (`grasp_fixes_pair`): a body rigid with one holder's
// end-effector against the object or against a body rigid with another holder's end-effector. Every
// other pair term of (5) stays (a holder's base against the object, holder against holder, the
// group against everything else).
//
// Control law (the round executor): τ_k = ḡ_k − Φ₀ ∂φ/∂q_k − f_k per holder, ḡ the group's gravity
// compensation (CooperativeGroup::gravity_compensation) and f_k the damping force of (6). The
// closing constraints do no work on motions the chain allows, so V = Φ₀ φ + T_group (T_group the
// kinetic energy of every holder and of the object, counted once: the first holder's includes the
// object it attached) has dV/dt = −Σ_k q̇_kᵀ f_k ≤ 0, Lemma 1 for the group (docs/control.md).
#include <Eigen/Core>
#include <vector>

#include "navfn/navigation_function.h"
#include "scenario/scenario.h"

namespace ferry::navfn {

/// The goal configurations of a group moving from region `from` to region `to`: every holder's
/// current q with its base joints shifted by the offset between the regions' centres (x and y),
/// a rigid translation of the whole chain (each holder's base joints are its first, world-aligned
/// prismatic joints, so the grasps stay where they are). `holders` are scenario agent indices.
std::vector<Eigen::VectorXd> group_goal_configurations(const scenario::Scenario& scenario,
                                                       const std::vector<int>& holders,
                                                       const std::vector<Eigen::VectorXd>& q, int from, int to);

/// Appends the group's holders to `scene` as moving agents (holders[0] first, carrying `object` at
/// X_WO), group index `group` (distinct per group in one scene), with the goal configurations of
/// group_goal_configurations. `q` has every agent of the scenario. Throws ferry::InputError when the
/// group at its goal configurations is not inside region `to` with margin ε (Defs. 1–2).
void add_cooperative_group(NavigationScene& scene, const scenario::Scenario& scenario, const std::vector<int>& holders,
                           int object, const geometry::Pose& X_WO, int from, int to,
                           const std::vector<Eigen::VectorXd>& q, int group);

/// The holders of each cooperative object that a round transports: per object (carriers ≥ 2) that
/// some transport action names, its agents in index order. Empty for a round without such a transport.
struct TransportedGroup {
  int object = -1;
  std::vector<int> holders;
  int from = -1, to = -1;
};
std::vector<TransportedGroup> cooperative_transports(const scenario::Scenario& scenario, const scenario::Round& round);

}  // namespace ferry::navfn
