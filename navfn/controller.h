#pragma once
// The control law (6a)/(6b) of the paper, τ_i = ḡ_i(q_i) − k ∇_{q_i}φ(q̃) − d q̇_i, and the Lyapunov
// function of Lemma 1 it certifies.
//
// Scaling (docs/control.md): φ is dimensionless and its gradient is taken with respect to the SI
// joint coordinates (1/m, 1/rad), exactly the gradient of the function that V contains. The scenario's
// gain k is applied per normalized length: the potential is Φ₀·φ with Φ₀ = k·r₀ (in J), so that a
// prismatic joint feels k·∂φ/∂(x/r₀) — the gain acts on the normalized gradient the navigation function
// is built in — and a revolute joint feels Φ₀·∂φ/∂θ. Because Φ₀ is one scalar for every coordinate, the
// applied torque is the gradient of Φ₀·φ and Lemma 1 holds with V = Φ₀ φ + ½ q̇ᵀ B̄ q̇ and
// dV/dt = −d |q̇|² (the damping K_i = d·I in SI units).
#include <Eigen/Core>

#include "geometry/ellipsoid.h"
#include "scenario/scenario.h"

namespace ferry::navfn {

struct ControlGains {
  double potential_scale = 300.0;  ///< Φ₀ = k·r₀ (J): torque per unit of ∂φ/∂q
  double damping = 10.0;           ///< d (N·s/m on prismatic, N·m·s/rad on revolute coordinates)
};

/// Φ₀ = k·r₀ and d from the scenario's control parameters and workspace radius.
ControlGains control_gains(const scenario::ControlParams& params, const geometry::Ball& workspace);

/// Eq. (6): τ = ḡ − Φ₀ ∇φ − d q̇ (N, N·m). `gravity` is g_i or the coupled ḡ_{i,j} of (6b).
Eigen::VectorXd navigation_torque(const ControlGains& gains, const Eigen::VectorXd& gravity,
                                  const Eigen::VectorXd& grad_phi, const Eigen::VectorXd& qd);

/// The damping of mover i near obstacles (docs/control.md, proximity damping): d·(1 + c·(1 − ψ_i)/ψ_i),
/// ψ_i ∈ [0, 1] the smallest factor of β between agent i and anything else, c = `proximity_gain`. Any
/// damping ≥ 0 keeps Lemma 1 (dV/dt = −D|q̇|² ≤ 0); this one spends the approach's kinetic energy
/// before the barrier would need more torque than the actuators' effort limits give.
double proximity_damping(const ControlGains& gains, double min_factor, double proximity_gain);

/// The damping force of a mover near obstacles: f = d q̇ + (D − d)(n·q̇) n, with D = proximity_damping(…)
/// and n the unit vector along `away` (∇_{q_i} log of the factors near the agent, which points away from
/// them). The extra damping brakes the motion towards (and away from) what is near, not the motion
/// past it: an agent sliding by an avoided region keeps its speed. Its power q̇ᵀf = d|q̇|² + (D − d)(n·q̇)²
/// ≥ 0, so Lemma 1 holds (dV/dt = −q̇ᵀf). With `away` = 0 the extra damping acts on all of q̇.
Eigen::VectorXd proximity_damping_force(const ControlGains& gains, double damping, const Eigen::VectorXd& away,
                                        const Eigen::VectorXd& qd);
/// The same into `force`, reusing its memory (the executor's per-step path allocates nothing).
void proximity_damping_force(const ControlGains& gains, double damping, const Eigen::VectorXd& away,
                             const Eigen::VectorXd& qd, Eigen::VectorXd& force);

/// The braking damping of a mover approaching something at speed v (> 0, along the unit vector n of
/// proximity_damping_force, towards what is near): D_b = 2 m_n v / s, m_n = nᵀ B n the mover's inertia
/// along n (kg) and s ≥ 0 its separation (m) recovered from the smallest factor ψ (the cubic of
/// point_world.h `saturate`, cutoff length L = u_c r₀): s = L (1 − (1 − ψ)^{1/3}). Alone it brakes a
/// free approach like v ∝ s², with the braking force 2 m_n v²/s falling as the gap closes, so the
/// agent stops before contact with a force that is largest (2 m_n v₀²/L) where braking starts, at the
/// cutoff — not in the last millimetres, where the barrier of (5) alone needs more than the effort
/// limits give (docs/control.md, "Approach braking"). 0 for v ≤ 0 (moving away) or ψ ≥ 1.
double approach_braking_damping(double min_factor, double cutoff_length, double approach_speed, double inertia);

/// Eq. (6) with the damping force f given: τ = ḡ − Φ₀ ∇φ − f.
Eigen::VectorXd damped_navigation_torque(const ControlGains& gains, const Eigen::VectorXd& gravity,
                                         const Eigen::VectorXd& grad_phi, const Eigen::VectorXd& damping_force);
/// The same into `tau`, reusing its memory.
void damped_navigation_torque(const ControlGains& gains, const Eigen::VectorXd& gravity, const Eigen::VectorXd& grad_phi,
                              const Eigen::VectorXd& damping_force, Eigen::VectorXd& tau);

/// Holding still (idle agents, and agents between actions): τ = ḡ − d q̇.
Eigen::VectorXd holding_torque(const ControlGains& gains, const Eigen::VectorXd& gravity, const Eigen::VectorXd& qd);
/// The same into `tau`, reusing its memory.
void holding_torque(const ControlGains& gains, const Eigen::VectorXd& gravity, const Eigen::VectorXd& qd,
                    Eigen::VectorXd& tau);

/// Kinetic energy ½ q̇ᵀ B q̇ (J) with B = B_i or B̄_{i,j}.
double kinetic_energy(const Eigen::MatrixXd& mass_matrix, const Eigen::VectorXd& qd);

/// V of Lemma 1: Φ₀ φ + Σ kinetic energies (J).
double lyapunov_value(const ControlGains& gains, double phi, double kinetic_energy_sum);

}  // namespace ferry::navfn
