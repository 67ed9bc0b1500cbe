#pragma once
// A cooperative group (beyond the paper; docs/dynamics.md "Cooperative groups"): n agents holding one
// object together, simulated as one closed kinematic chain. The object becomes a link of its first
// holder's multibody (Plant::attach, Def. 4 exactly); every other holder's end-effector is fixed to
// the object at its grasp point by a constraint (Plant::close_grasp), which closes the chain.
//
// Gravity compensation of the whole group shares the object's weight out among the holders with the
// least-norm wrench distribution, which has no internal (squeezing or twisting) component: holder k
// applies the wrench w_k at its grasp point p_k, with Σ_k G_k w_k = the object's weight compensation
// and w in the row space of G = [G_1 … G_n], and its torques are τ_k = g_k(q_k) + J_k(p_k)ᵀ w_k.
#include <Eigen/Core>
#include <utility>
#include <vector>

#include "dynamics/plant.h"

namespace ferry::dynamics {

class CooperativeGroup {
 public:
  /// Forms the group at the current state: holders[0] attaches the object, the others close their
  /// grasps on it at their end-effectors' current poses relative to it (the grasp points). Requires
  /// at least two distinct free holders and a free object. `gravity_W` must be the plant's
  /// (PlantOptions::gravity).
  CooperativeGroup(Plant& plant, std::vector<int> holders, int object,
                   const geometry::Vec3& gravity_W = standard_gravity());
  /// Releases the object (the closing constraints first, then the first holder's grasp).
  ~CooperativeGroup();
  CooperativeGroup(const CooperativeGroup&) = delete;
  CooperativeGroup& operator=(const CooperativeGroup&) = delete;

  const std::vector<int>& holders() const { return holders_; }
  int object() const { return object_; }

  /// Each holder's share of the wrench that holds the object still against gravity, [f; m] at its
  /// grasp point, world frame (N, N·m), in holder order: the least-norm solution of G w = W, so the
  /// shares have no internal component.
  std::vector<Vector6d> load_shares() const;
  /// Gravity compensation of the group, per holder: g_k(q_k) + J_k(p_k)ᵀ w_k (N, N·m).
  std::vector<Eigen::VectorXd> gravity_compensation() const;
  /// Gravity compensation plus a joint-space PD towards a reference of every holder (the group's
  /// reference must be a rigid motion of the chain, or the holders squeeze the object):
  /// τ_k = gravity_compensation()_k + kp (q_ref,k − q_k) + kd (q̇_ref,k − q̇_k).
  std::vector<Eigen::VectorXd> tracking_torques(const std::vector<Eigen::VectorXd>& q_ref,
                                                const std::vector<Eigen::VectorXd>& qd_ref, double kp, double kd) const;
  /// Where holder k's end-effector is relative to its grasp point on the object: (distance in m,
  /// angle in rad) between X_WE and X_WO · X_OE of the grasp as formed.
  std::pair<double, double> grasp_error(int k) const;

 private:
  Plant& plant_;
  geometry::Vec3 gravity_W_;
  std::vector<int> holders_;
  int object_;
  std::vector<geometry::Pose> X_OE_;  // per holder: its end-effector frame in the object frame
};

}  // namespace ferry::dynamics
