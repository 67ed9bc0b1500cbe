#pragma once
// Joint-space gravity vector g_i(q) and inertia matrix B_i(q) of eq. (1), and their coupled versions
// ḡ_{i,j}, B̄_{i,j} of eq. (6b) for an agent rigidly holding an object (Def. 4), computed from the
// kinematic chain's geometric Jacobians and URDF inertials. Pure functions of q: the controller can
// evaluate them at any configuration, not only at the simulator's current state.
#include <Eigen/Core>
#include <optional>
#include <vector>

#include "geometry/kinematic_chain.h"

namespace ferry::dynamics {

/// An object rigidly held by an end-effector: its mass properties and where it sits in the
/// end-effector frame E (the grasp transform X_EO of Def. 4).
struct HeldLoad {
  geometry::Inertial inertial;  ///< in the object frame O (kg, m, kg·m²)
  geometry::Pose X_EO = geometry::Pose::Identity();
};

/// Standard gravity in the world frame (m/s²).
inline geometry::Vec3 standard_gravity() { return geometry::Vec3(0, 0, -9.81); }

/// The joint torques (N or N·m) that hold `chain` still at q against gravity `gravity_W` (m/s²):
/// g_i(q) = −Σ_links J_v,Cmᵀ m g. With a load held by the chain's end-effector link it is the coupled
/// ḡ_{i,j} = g_i + Ḡᵀ g_oj of eq. (6b), Ḡ = Gᵀ J_i the Jacobian of the object's centre of mass.
Eigen::VectorXd gravity_vector(const geometry::KinematicChain& chain, const Eigen::VectorXd& q,
                               const geometry::Vec3& gravity_W = standard_gravity(),
                               const std::optional<HeldLoad>& load = std::nullopt);
/// The same from the link poses X_WL = chain.link_poses(q), for a caller that has them already.
Eigen::VectorXd gravity_vector(const geometry::KinematicChain& chain, const std::vector<geometry::Pose>& X_WL,
                               const geometry::Vec3& gravity_W, const std::optional<HeldLoad>& load);
/// The same into `g`, reusing its memory (the round executor's per-step path allocates nothing).
void gravity_vector(const geometry::KinematicChain& chain, const std::vector<geometry::Pose>& X_WL,
                    const geometry::Vec3& gravity_W, const std::optional<HeldLoad>& load, Eigen::VectorXd& g);

/// The joint-space inertia matrix B_i(q) = Σ_links (J_vᵀ m J_v + J_ωᵀ R I Rᵀ J_ω) (kg, kg·m, kg·m²),
/// J_v the Jacobian of each link's centre of mass. With a load it is the coupled
/// B̄_{i,j} = B_i + Ḡᵀ M_oj Ḡ of eq. (6b) (the kinetic-energy metric of V in Lemma 1).
Eigen::MatrixXd mass_matrix(const geometry::KinematicChain& chain, const Eigen::VectorXd& q,
                            const std::optional<HeldLoad>& load = std::nullopt);
/// The same from the link poses X_WL = chain.link_poses(q), into `B`, reusing its memory (the round
/// executor's approach braking asks for it in many steps, from the link poses φ was evaluated at).
void mass_matrix(const geometry::KinematicChain& chain, const Eigen::VectorXd& q,
                 const std::vector<geometry::Pose>& X_WL, const std::optional<HeldLoad>& load, Eigen::MatrixXd& B);

/// The kinetic energy ½ q̇ᵀ B q̇ (J) with B = B_i or B̄_{i,j} as in mass_matrix, from the link poses
/// X_WL = chain.link_poses(q), summed over the bodies' twists (propagated from the root) without
/// forming B: V of Lemma 1 is evaluated at every sample of a round.
double kinetic_energy(const geometry::KinematicChain& chain, const Eigen::VectorXd& q,
                      const std::vector<geometry::Pose>& X_WL, const Eigen::VectorXd& qd,
                      const std::optional<HeldLoad>& load = std::nullopt);

}  // namespace ferry::dynamics
