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

/// Forms a group at the current state: holders[0] attaches the object (Plant::attach), every other
/// holder closes its grasp on it (Plant::close_grasp) at its end-effector's current pose relative to
/// it. Requires at least two distinct free holders and a free object.
void form_group(Plant& plant, const std::vector<int>& holders, int object);
/// Releases a group formed by form_group: the closing constraints first, then the first holder's grasp.
void dissolve_group(Plant& plant, const std::vector<int>& holders);
/// The holders of `object` in the plant's current state: the agent that attached it first, then the
/// agents whose grasps are closed on it, in agent order. Empty when it is free; one agent for a
/// single holder.
std::vector<int> group_holders(const Plant& plant, int object);

/// The least-norm shares of the wrench that holds `object` still against gravity (see the class),
/// with the grasp points p_W (world frame, one per holder, in holder order); `first_holder` is the
/// agent that attached it. [f; m] per holder (N, N·m).
std::vector<Vector6d> load_shares(const Plant& plant, int first_holder, int object,
                                  const std::vector<geometry::Vec3>& grasp_points_W, const geometry::Vec3& gravity_W);
/// Gravity compensation of the group `holders` (group_holders order) holding `object`, each grasp
/// point at its holder's end-effector origin: g_k(q_k) + J_k(p_k)ᵀ w_k per holder (N, N·m).
std::vector<Eigen::VectorXd> group_gravity_compensation(const Plant& plant, const std::vector<int>& holders, int object,
                                                        const geometry::Vec3& gravity_W = standard_gravity());

/// The torques `tau` of a group's holders (group_holders order) without the part that only squeezes
/// the object: τ − Aᵀ (A M⁻¹ Aᵀ)⁺ (A M⁻¹ (τ − ḡ − h) + Ȧ q̇), with M the holders' mass matrices (the
/// first one's B̄ with the object), ḡ their gravity compensation (Plant::gravity_compensation), h
/// their velocity-product torques C(q, q̇) q̇, A the closing constraints' Jacobian (each closing
/// holder's end-effector twist at its grasp point minus the object's there) and Ȧ q̇ the
/// velocity-product part of that relative acceleration. The removed part lies in the range of Aᵀ,
/// so it does no work on any motion the chain allows (A q̇ = 0), and what remains accelerates every
/// holder consistently with the chain (A q̈ + Ȧ q̇ = 0): the closing constraints carry (almost) no
/// force, at rest and in motion (docs/control.md "Cooperative groups").
std::vector<Eigen::VectorXd> without_internal_load(const Plant& plant, const std::vector<int>& holders,
                                                   const std::vector<Eigen::VectorXd>& tau);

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
  std::vector<geometry::Vec3> grasp_points_W() const;  // per holder: X_WO · p_OE of the grasp as formed

  Plant& plant_;
  geometry::Vec3 gravity_W_;
  std::vector<int> holders_;
  int object_;
  std::vector<geometry::Pose> X_OE_;  // per holder: its end-effector frame in the object frame
};

}  // namespace ferry::dynamics
