#include "navfn/controller.h"

#include <algorithm>
#include <cmath>

namespace ferry::navfn {

ControlGains control_gains(const scenario::ControlParams& params, const geometry::Ball& workspace) {
  return {params.k * workspace.radius, params.d};
}

Eigen::VectorXd navigation_torque(const ControlGains& gains, const Eigen::VectorXd& gravity,
                                  const Eigen::VectorXd& grad_phi, const Eigen::VectorXd& qd) {
  return damped_navigation_torque(gains, gravity, grad_phi, gains.damping * qd);
}

double proximity_damping(const ControlGains& gains, double min_factor, double proximity_gain) {
  const double psi = std::clamp(min_factor, 1e-12, 1.0);
  return gains.damping * (1.0 + proximity_gain * (1.0 - psi) / psi);
}

Eigen::VectorXd proximity_damping_force(const ControlGains& gains, double damping, const Eigen::VectorXd& away,
                                        const Eigen::VectorXd& qd) {
  Eigen::VectorXd force;
  proximity_damping_force(gains, damping, away, qd, force);
  return force;
}

void proximity_damping_force(const ControlGains& gains, double damping, const Eigen::VectorXd& away,
                             const Eigen::VectorXd& qd, Eigen::VectorXd& force) {
  const double extra = damping - gains.damping;
  const double norm = away.norm();
  if (!(norm > 0)) {
    force = damping * qd;
    return;
  }
  force = away / norm;  // n, held in `force` until the force replaces it
  const double along = extra * force.dot(qd);
  force = gains.damping * qd + along * force;
}

double approach_braking_damping(double min_factor, double cutoff_length, double approach_speed, double inertia) {
  if (!(approach_speed > 0) || !(min_factor < 1.0)) return 0.0;
  // s from ψ = 1 − (1 − s/L)³; at least 1e-6 L, so the damping stays finite at contact.
  const double separation = cutoff_length * std::max(1.0 - std::cbrt(1.0 - std::max(min_factor, 0.0)), 1e-6);
  return 2.0 * inertia * approach_speed / separation;
}

Eigen::VectorXd damped_navigation_torque(const ControlGains& gains, const Eigen::VectorXd& gravity,
                                         const Eigen::VectorXd& grad_phi, const Eigen::VectorXd& damping_force) {
  Eigen::VectorXd tau;
  damped_navigation_torque(gains, gravity, grad_phi, damping_force, tau);
  return tau;
}

void damped_navigation_torque(const ControlGains& gains, const Eigen::VectorXd& gravity, const Eigen::VectorXd& grad_phi,
                              const Eigen::VectorXd& damping_force, Eigen::VectorXd& tau) {
  tau = gravity - gains.potential_scale * grad_phi - damping_force;
}

Eigen::VectorXd holding_torque(const ControlGains& gains, const Eigen::VectorXd& gravity, const Eigen::VectorXd& qd) {
  Eigen::VectorXd tau;
  holding_torque(gains, gravity, qd, tau);
  return tau;
}

void holding_torque(const ControlGains& gains, const Eigen::VectorXd& gravity, const Eigen::VectorXd& qd,
                    Eigen::VectorXd& tau) {
  tau = gravity - gains.damping * qd;
}

double kinetic_energy(const Eigen::MatrixXd& mass_matrix, const Eigen::VectorXd& qd) {
  return 0.5 * qd.dot(mass_matrix * qd);
}

double lyapunov_value(const ControlGains& gains, double phi, double kinetic_energy_sum) {
  return gains.potential_scale * phi + kinetic_energy_sum;
}

}  // namespace ferry::navfn
