#include "navfn/controller.h"

namespace ferry::navfn {

ControlGains control_gains(const scenario::ControlParams& params, const geometry::Ball& workspace) {
  return {params.k * workspace.radius, params.d};
}

Eigen::VectorXd navigation_torque(const ControlGains& gains, const Eigen::VectorXd& gravity,
                                  const Eigen::VectorXd& grad_phi, const Eigen::VectorXd& qd) {
  return gravity - gains.potential_scale * grad_phi - gains.damping * qd;
}

Eigen::VectorXd holding_torque(const ControlGains& gains, const Eigen::VectorXd& gravity, const Eigen::VectorXd& qd) {
  return gravity - gains.damping * qd;
}

double kinetic_energy(const Eigen::MatrixXd& mass_matrix, const Eigen::VectorXd& qd) {
  return 0.5 * qd.dot(mass_matrix * qd);
}

double lyapunov_value(const ControlGains& gains, double phi, double kinetic_energy_sum) {
  return gains.potential_scale * phi + kinetic_energy_sum;
}

}  // namespace ferry::navfn
