#include "dynamics/cooperative_group.h"

#include <Eigen/Dense>
#include <algorithm>

#include "common/errors.h"

namespace ferry::dynamics {
namespace {

using geometry::Mat3;
using geometry::Pose;
using geometry::Vec3;

Mat3 cross_matrix(const Vec3& v) {
  Mat3 S;
  S << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return S;
}

const geometry::KinematicChain& chain_of(const Plant& plant, int agent) { return *plant.scenario().agents[agent].chain; }

}  // namespace

CooperativeGroup::CooperativeGroup(Plant& plant, std::vector<int> holders, int object, const geometry::Vec3& gravity_W)
    : plant_(plant), gravity_W_(gravity_W), holders_(std::move(holders)), object_(object) {
  FERRY_CHECK(holders_.size() >= 2 && object_ >= 0 && object_ < plant_.num_objects());
  std::vector<int> sorted = holders_;
  std::sort(sorted.begin(), sorted.end());
  FERRY_CHECK(std::adjacent_find(sorted.begin(), sorted.end()) == sorted.end());
  const Pose X_WO = plant_.object_pose(object_);
  for (int agent : holders_) {
    const geometry::KinematicChain& chain = chain_of(plant_, agent);
    X_OE_.push_back(X_WO.inverse() * chain.link_poses(plant_.q(agent))[chain.end_effector_link()]);
  }
  plant_.attach(holders_[0], object_);
  for (std::size_t k = 1; k < holders_.size(); ++k) plant_.close_grasp(holders_[k], object_);
}

CooperativeGroup::~CooperativeGroup() {
  for (std::size_t k = 1; k < holders_.size(); ++k) plant_.open_grasp(holders_[k]);
  plant_.detach(holders_[0]);
}

std::vector<Vector6d> CooperativeGroup::load_shares() const {
  const geometry::Inertial inertial = plant_.held_load(holders_[0])->inertial;
  const Pose X_WO = plant_.object_pose(object_);
  const Vec3 c = X_WO * inertial.p_LCm;
  // W: the wrench at the centre of mass that holds the object against gravity. G_k moves holder
  // k's wrench from its grasp point p_k to c: [f; m + (p_k − c) × f].
  Vector6d W;
  W << -inertial.mass * gravity_W_, Vec3::Zero();
  const int n = static_cast<int>(holders_.size());
  Eigen::MatrixXd G(6, 6 * n);
  for (int k = 0; k < n; ++k) {
    const Vec3 p = X_WO * Vec3(X_OE_[k].translation());
    G.block<6, 6>(0, 6 * k).setIdentity();
    G.block<3, 3>(3, 6 * k) = cross_matrix(p - c);
  }
  // Least norm: w = Gᵀ (G Gᵀ)⁻¹ W, orthogonal to the null space of G (the internal wrenches).
  const Eigen::VectorXd w = G.transpose() * (G * G.transpose()).ldlt().solve(W);
  std::vector<Vector6d> shares(n);
  for (int k = 0; k < n; ++k) shares[k] = w.segment<6>(6 * k);
  return shares;
}

std::vector<Eigen::VectorXd> CooperativeGroup::gravity_compensation() const {
  // Holder 0's model contains the object (a fixed load link) and the others' closing constraints
  // act on it: ḡ_0 − Σ_{k≥1} J_0(p_k)ᵀ w_k, which equals g_0 + J_0(p_0)ᵀ w_0 because the shares
  // add up to the weight at c. So every holder gets the same form (docs/dynamics.md).
  const std::vector<Vector6d> shares = load_shares();
  std::vector<Eigen::VectorXd> tau;
  for (std::size_t k = 0; k < holders_.size(); ++k) {
    const geometry::KinematicChain& chain = chain_of(plant_, holders_[k]);
    const Eigen::VectorXd q = plant_.q(holders_[k]);
    const std::vector<Pose> X_WL = chain.link_poses(q);
    const int ee = chain.end_effector_link();
    tau.push_back(gravity_vector(chain, X_WL, gravity_W_, std::nullopt) +
                  chain.jacobian(q, X_WL, ee, Vec3(X_WL[ee].translation())).transpose() * shares[k]);
  }
  return tau;
}

std::vector<Eigen::VectorXd> CooperativeGroup::tracking_torques(const std::vector<Eigen::VectorXd>& q_ref,
                                                                const std::vector<Eigen::VectorXd>& qd_ref, double kp,
                                                                double kd) const {
  FERRY_CHECK(q_ref.size() == holders_.size() && qd_ref.size() == holders_.size());
  std::vector<Eigen::VectorXd> tau = gravity_compensation();
  for (std::size_t k = 0; k < holders_.size(); ++k) {
    Eigen::VectorXd q, qd;
    plant_.joint_state(holders_[k], q, qd);
    tau[k] += kp * (q_ref[k] - q) + kd * (qd_ref[k] - qd);
  }
  return tau;
}

std::pair<double, double> CooperativeGroup::grasp_error(int k) const {
  const geometry::KinematicChain& chain = chain_of(plant_, holders_[k]);
  const Pose X_WE = chain.link_poses(plant_.q(holders_[k]))[chain.end_effector_link()];
  const Pose expected = plant_.object_pose(object_) * X_OE_[k];
  const double distance = (X_WE.translation() - expected.translation()).norm();
  const double angle = Eigen::AngleAxisd(Mat3(expected.linear().transpose() * X_WE.linear())).angle();
  return {distance, angle};
}

}  // namespace ferry::dynamics
