#pragma once
// A true bound on an agent's joint accelerations, from its URDF alone (docs/verification.md §3.1).
// Eq. (1): B(q) q̈ = τ − C(q, q̇) q̇ − g(q), with every |τ_k| at most the joint's URDF `effort` (the plant
// saturates its torques there) and no other force on the agent (no contact). Then, per coordinate j,
//   |q̈_j| ≤ Σ_k |(B(q)⁻¹)_jk| (effort_k + G_k + |C q̇|_max),
// with G_k a configuration-independent bound on |g_k| and |C q̇|_max a bound from the speed range. B⁻¹ is
// bounded over every configuration inside the joint limits by a grid over the coordinates B depends on
// and a Lipschitz bound of B between grid points (a Neumann-series perturbation bound).
// With bounded wrenches w from outside (a closed chain's constraint, §3.1), B q̈ = τ − C q̇ − g + Σ J_wᵀ w
// and each |(J_wᵀ w)_k| ≤ W_k joins the sum: |q̈_j| ≤ Σ_k |(B⁻¹)_jk| (effort_k + G_k + W_k + |C q̇|_max).
#include <Eigen/Core>
#include <string>
#include <vector>

#include "verify/internal/urdf_model.h"

namespace ferry::verify::internal {

/// A wrench on the agent from outside its model: a force of norm ≤ `force` (N) and a moment of norm ≤
/// `moment` (N·m), acting at a point of `link` within `reach` (m) of the link frame's origin.
struct BoundedWrench {
  int link = -1;
  double reach = 0;
  double force = 0;
  double moment = 0;
};

class AccelerationBound {
 public:
  /// `attached`: a held object rigid with one link (its inertia joins B̄ and its weight g).
  /// `effort`: per coordinate, the bound the plant clamped the joint torque to (N, N·m; +inf unknown).
  /// `gravity` in m/s² (world frame). `wrenches`: every other force on the agent (none: only its own
  /// torques, gravity and its held load act on it).
  AccelerationBound(const UrdfModel& model, const std::vector<AttachedInertia>& attached, const Eigen::VectorXd& effort,
                    const Eigen::Vector3d& gravity, const std::vector<BoundedWrench>& wrenches = {});

  /// sup |q̈_j| (m/s², rad/s²) over every configuration inside the joint limits, every torque within the
  /// efforts and every velocity with |q̇_k| ≤ speed[k]. +inf where no finite bound exists (an
  /// infinite effort, an unlimited prismatic joint B depends on, a grid too coarse for the perturbation
  /// bound).
  Eigen::VectorXd bound(const Eigen::VectorXd& speed) const;
  /// The speed-independent part, for the report: what the bound rests on.
  std::string basis() const;

 private:
  int n_ = 0;
  Eigen::VectorXd effort_, wrench_bound_, gravity_bound_;
  std::vector<int> shape_;             // coordinates B depends on
  Eigen::VectorXd lipschitz_;          // per coordinate: sup ‖∂B/∂q_r‖₂ (0 off shape_)
  Eigen::MatrixXd inverse_bound_;      // sup over the joint-limit box of |(B⁻¹)_jk| (+inf if none)
  int grid_points_ = 0;
};

}  // namespace ferry::verify::internal
