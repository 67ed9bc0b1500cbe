#include "dynamics/rigid_body_terms.h"

#include "common/errors.h"

namespace ferry::dynamics {
namespace {

using geometry::Pose;
using geometry::Vec3;

// Calls visit(J, mass, I_W) for every massive body moved by the chain (its links, then the held
// load): J the 6×n Jacobian of the body's centre of mass, I_W its rotational inertia about the CoM in
// world axes. Both terms of eq. (6b) are sums over exactly these bodies.
template <typename Visit>
void for_each_massive_body(const geometry::KinematicChain& chain, const Eigen::VectorXd& q,
                           const std::optional<HeldLoad>& load, Visit visit) {
  FERRY_CHECK(q.size() == chain.num_positions());
  const std::vector<Pose> X_WL = chain.link_poses(q);
  const auto& links = chain.links();
  for (size_t l = 0; l < links.size(); ++l) {
    const geometry::Inertial& inertial = links[l].inertial;
    if (inertial.mass <= 0) continue;
    const Vec3 p_WCm = X_WL[l] * inertial.p_LCm;
    const geometry::Mat3 R_WL = X_WL[l].linear();
    visit(chain.jacobian(q, X_WL, static_cast<int>(l), p_WCm), inertial.mass,
          geometry::Mat3(R_WL * inertial.I_Cm_L * R_WL.transpose()));
  }
  if (load && load->inertial.mass > 0) {
    // Ḡ = Gᵀ J_i (eq. 6b) is the Jacobian of the object's CoM rigidly attached to the end-effector.
    const int ee = chain.end_effector_link();
    const Pose X_WO = X_WL[ee] * load->X_EO;
    const Vec3 p_WCm = X_WO * load->inertial.p_LCm;
    const geometry::Mat3 R_WO = X_WO.linear();
    visit(chain.jacobian(q, X_WL, ee, p_WCm), load->inertial.mass,
          geometry::Mat3(R_WO * load->inertial.I_Cm_L * R_WO.transpose()));
  }
}

}  // namespace

Eigen::VectorXd gravity_vector(const geometry::KinematicChain& chain, const Eigen::VectorXd& q,
                               const Vec3& gravity_W, const std::optional<HeldLoad>& load) {
  Eigen::VectorXd g = Eigen::VectorXd::Zero(chain.num_positions());
  // Gravity pulls each CoM with force m·g; the torque that balances it is −J_vᵀ m g.
  for_each_massive_body(chain, q, load,
                        [&](const Eigen::Matrix<double, 6, Eigen::Dynamic>& J, double mass, const geometry::Mat3&) {
                          g.noalias() -= J.topRows<3>().transpose() * (mass * gravity_W);
                        });
  return g;
}

Eigen::MatrixXd mass_matrix(const geometry::KinematicChain& chain, const Eigen::VectorXd& q,
                            const std::optional<HeldLoad>& load) {
  const int n = chain.num_positions();
  Eigen::MatrixXd B = Eigen::MatrixXd::Zero(n, n);
  for_each_massive_body(chain, q, load,
                        [&](const Eigen::Matrix<double, 6, Eigen::Dynamic>& J, double mass, const geometry::Mat3& I_W) {
                          const auto Jv = J.topRows<3>();
                          const auto Jw = J.bottomRows<3>();
                          B.noalias() += mass * Jv.transpose() * Jv;
                          B.noalias() += Jw.transpose() * I_W * Jw;
                        });
  return B;
}

}  // namespace ferry::dynamics
