#include "dynamics/rigid_body_terms.h"

#include "common/errors.h"

namespace ferry::dynamics {
namespace {

using geometry::Pose;
using geometry::Vec3;

// Calls visit(J, mass, I_W) for every massive body moved by the chain (its links, then the held
// load): J the 6×n Jacobian of the body's centre of mass (in `J`, reused), I_W its rotational inertia
// about the CoM in world axes. Both terms of eq. (6b) are sums over exactly these bodies.
template <typename Visit>
void for_each_massive_body(const geometry::KinematicChain& chain, const Eigen::VectorXd& q,
                           const std::vector<Pose>& X_WL, const std::optional<HeldLoad>& load,
                           Eigen::Matrix<double, 6, Eigen::Dynamic>& J, Visit visit) {
  FERRY_CHECK(q.size() == chain.num_positions());
  FERRY_CHECK(X_WL.size() == chain.links().size());
  const auto& links = chain.links();
  for (size_t l = 0; l < links.size(); ++l) {
    const geometry::Inertial& inertial = links[l].inertial;
    if (inertial.mass <= 0) continue;
    const Vec3 p_WCm = X_WL[l] * inertial.p_LCm;
    const geometry::Mat3 R_WL = X_WL[l].linear();
    chain.jacobian(q, X_WL, static_cast<int>(l), p_WCm, J);
    visit(J, inertial.mass, geometry::Mat3(R_WL * inertial.I_Cm_L * R_WL.transpose()));
  }
  if (load && load->inertial.mass > 0) {
    // Ḡ = Gᵀ J_i (eq. 6b) is the Jacobian of the object's CoM rigidly attached to the end-effector.
    const int ee = chain.end_effector_link();
    const Pose X_WO = X_WL[ee] * load->X_EO;
    const Vec3 p_WCm = X_WO * load->inertial.p_LCm;
    const geometry::Mat3 R_WO = X_WO.linear();
    chain.jacobian(q, X_WL, ee, p_WCm, J);
    visit(J, load->inertial.mass, geometry::Mat3(R_WO * load->inertial.I_Cm_L * R_WO.transpose()));
  }
}

// Per-link working memory of gravity_vector and kinetic_energy, kept from call to call (both run
// every step for every agent, and a heap allocation per call was a measurable part of a step); one
// per thread, so that the functions stay safe to call concurrently.
struct PerLinkScratch {
  std::vector<double> mass;
  std::vector<Vec3> first, second;
  Eigen::Matrix<double, 6, Eigen::Dynamic> jacobian;  // mass_matrix: one body's at a time
};
PerLinkScratch& per_link_scratch() {
  thread_local PerLinkScratch scratch;
  return scratch;
}

}  // namespace

Eigen::VectorXd gravity_vector(const geometry::KinematicChain& chain, const Eigen::VectorXd& q,
                               const Vec3& gravity_W, const std::optional<HeldLoad>& load) {
  FERRY_CHECK(q.size() == chain.num_positions());
  return gravity_vector(chain, chain.link_poses(q), gravity_W, load);
}

Eigen::VectorXd gravity_vector(const geometry::KinematicChain& chain, const std::vector<Pose>& X_WL,
                               const Vec3& gravity_W, const std::optional<HeldLoad>& load) {
  Eigen::VectorXd g;
  gravity_vector(chain, X_WL, gravity_W, load, g);
  return g;
}

void gravity_vector(const geometry::KinematicChain& chain, const std::vector<Pose>& X_WL, const Vec3& gravity_W,
                    const std::optional<HeldLoad>& load, Eigen::VectorXd& g) {
  FERRY_CHECK(X_WL.size() == chain.links().size());
  // g_k = −Σ_b m_b J_v,b,kᵀ g over the bodies b moved by joint k, summed per subtree in O(n) instead of
  // one Jacobian per body: with the subtree's mass M and first mass moment h = Σ m_b p_b, a prismatic
  // column contributes −a·(M g) and a revolute one −a·((h − M o) × g) (axis a through o).
  const auto& links = chain.links();
  std::vector<double>& mass = per_link_scratch().mass;
  std::vector<Vec3>& moment = per_link_scratch().first;
  mass.resize(links.size());
  moment.resize(links.size());
  for (size_t l = 0; l < links.size(); ++l) {
    mass[l] = links[l].inertial.mass;
    moment[l] = mass[l] * (X_WL[l] * links[l].inertial.p_LCm);
  }
  if (load && load->inertial.mass > 0) {
    const int ee = chain.end_effector_link();
    mass[ee] += load->inertial.mass;
    moment[ee] += load->inertial.mass * (X_WL[ee] * load->X_EO * load->inertial.p_LCm);
  }
  const auto& joints = chain.joints();
  for (auto joint = joints.rbegin(); joint != joints.rend(); ++joint) {  // children after parents
    mass[joint->parent_link] += mass[joint->child_link];
    moment[joint->parent_link] += moment[joint->child_link];
  }
  g.setZero(chain.num_positions());
  for (const geometry::Joint& joint : joints) {
    if (joint.type == geometry::JointType::kFixed) continue;
    const Pose& X_WC = X_WL[joint.child_link];  // the joint's origin and axis (see KinematicChain::jacobian)
    const Vec3 axis_W = X_WC.linear() * joint.axis_J;
    const double M = mass[joint.child_link];
    if (joint.type == geometry::JointType::kPrismatic) {
      g[joint.q_index] = -axis_W.dot(M * gravity_W);
    } else {
      g[joint.q_index] = -axis_W.dot((moment[joint.child_link] - M * X_WC.translation()).cross(gravity_W));
    }
  }
}

Eigen::MatrixXd mass_matrix(const geometry::KinematicChain& chain, const Eigen::VectorXd& q,
                            const std::optional<HeldLoad>& load) {
  Eigen::MatrixXd B;
  mass_matrix(chain, q, chain.link_poses(q), load, B);
  return B;
}

void mass_matrix(const geometry::KinematicChain& chain, const Eigen::VectorXd& q, const std::vector<Pose>& X_WL,
                 const std::optional<HeldLoad>& load, Eigen::MatrixXd& B) {
  const int n = chain.num_positions();
  B.setZero(n, n);
  for_each_massive_body(chain, q, X_WL, load, per_link_scratch().jacobian,
                        [&](const Eigen::Matrix<double, 6, Eigen::Dynamic>& J, double mass, const geometry::Mat3& I_W) {
                          const auto Jv = J.topRows<3>();
                          const auto Jw = J.bottomRows<3>();
                          B.noalias() += mass * Jv.transpose() * Jv;
                          B.noalias() += Jw.transpose() * I_W * Jw;
                        });
}

double kinetic_energy(const geometry::KinematicChain& chain, const Eigen::VectorXd& q,
                      const std::vector<Pose>& X_WL, const Eigen::VectorXd& qd, const std::optional<HeldLoad>& load) {
  FERRY_CHECK(q.size() == chain.num_positions() && qd.size() == q.size());
  FERRY_CHECK(X_WL.size() == chain.links().size());
  // ½ q̇ᵀ B q̇ = Σ_b ½ (m_b |v_b|² + ω_bᵀ I_W ω_b) over the massive bodies of mass_matrix, with each
  // link's twist propagated from the root in O(n) (the columns of its Jacobian times q̇, summed joint by
  // joint) instead of one Jacobian per body and B's n² entries. A joint's child frame has the joint's
  // origin and axis, as in KinematicChain::jacobian.
  const auto& links = chain.links();
  std::vector<Vec3>& v_origin = per_link_scratch().first;  // per link frame
  std::vector<Vec3>& omega = per_link_scratch().second;
  v_origin.assign(links.size(), Vec3::Zero());
  omega.assign(links.size(), Vec3::Zero());
  for (const geometry::Joint& joint : chain.joints()) {  // parents before children
    const int p = joint.parent_link, c = joint.child_link;
    omega[c] = omega[p];
    v_origin[c] = v_origin[p] + omega[p].cross(X_WL[c].translation() - X_WL[p].translation());
    if (joint.type == geometry::JointType::kFixed) continue;
    const Vec3 axis_qd = X_WL[c].linear() * joint.axis_J * qd[joint.q_index];
    if (joint.type == geometry::JointType::kPrismatic) {
      v_origin[c] += axis_qd;
    } else {
      omega[c] += axis_qd;
    }
  }
  const auto body_energy = [&](int link, const Pose& X_WB, const geometry::Inertial& inertial) {
    const Vec3 p_WCm = X_WB * inertial.p_LCm;
    const Vec3 v = v_origin[link] + omega[link].cross(p_WCm - X_WL[link].translation());
    const geometry::Mat3 R_WB = X_WB.linear();
    const Vec3 w_B = R_WB.transpose() * omega[link];
    return 0.5 * (inertial.mass * v.squaredNorm() + w_B.dot(inertial.I_Cm_L * w_B));
  };
  double energy = 0;
  for (size_t l = 0; l < links.size(); ++l) {
    if (links[l].inertial.mass > 0) energy += body_energy(static_cast<int>(l), X_WL[l], links[l].inertial);
  }
  if (load && load->inertial.mass > 0) {
    const int ee = chain.end_effector_link();
    energy += body_energy(ee, X_WL[ee] * load->X_EO, load->inertial);
  }
  return energy;
}

}  // namespace ferry::dynamics
