#include "dynamics/cooperative_group.h"

#include <Eigen/Dense>
#include <algorithm>
#include <optional>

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

void form_group(Plant& plant, const std::vector<int>& holders, int object) {
  FERRY_CHECK(holders.size() >= 2 && object >= 0 && object < plant.num_objects());
  std::vector<int> sorted = holders;
  std::sort(sorted.begin(), sorted.end());
  FERRY_CHECK(std::adjacent_find(sorted.begin(), sorted.end()) == sorted.end());
  plant.attach(holders[0], object);
  for (std::size_t k = 1; k < holders.size(); ++k) plant.close_grasp(holders[k], object);
}

void dissolve_group(Plant& plant, const std::vector<int>& holders) {
  for (std::size_t k = 1; k < holders.size(); ++k) plant.open_grasp(holders[k]);
  plant.detach(holders[0]);
}

std::vector<int> group_holders(const Plant& plant, int object) {
  std::vector<int> holders;
  for (int i = 0; i < plant.num_agents(); ++i) {
    if (plant.grasped_object(i) == object) holders.insert(holders.begin(), i);
    else if (plant.closed_grasp_object(i) == object) holders.push_back(i);
  }
  return holders;
}

std::vector<Vector6d> load_shares(const Plant& plant, int first_holder, int object,
                                  const std::vector<geometry::Vec3>& grasp_points_W, const geometry::Vec3& gravity_W) {
  const geometry::Inertial inertial = plant.held_load(first_holder)->inertial;
  const Vec3 c = plant.object_pose(object) * inertial.p_LCm;
  // W: the wrench at the centre of mass that holds the object against gravity. G_k moves holder
  // k's wrench from its grasp point p_k to c: [f; m + (p_k − c) × f].
  Vector6d W;
  W << -inertial.mass * gravity_W, Vec3::Zero();
  const int n = static_cast<int>(grasp_points_W.size());
  Eigen::MatrixXd G(6, 6 * n);
  for (int k = 0; k < n; ++k) {
    G.block<6, 6>(0, 6 * k).setIdentity();
    G.block<3, 3>(3, 6 * k) = cross_matrix(grasp_points_W[k] - c);
  }
  // Least norm: w = Gᵀ (G Gᵀ)⁻¹ W, orthogonal to the null space of G (the internal wrenches).
  const Eigen::VectorXd w = G.transpose() * (G * G.transpose()).ldlt().solve(W);
  std::vector<Vector6d> shares(n);
  for (int k = 0; k < n; ++k) shares[k] = w.segment<6>(6 * k);
  return shares;
}

namespace {

// g_k(q_k) + J_k(p_k)ᵀ w_k per holder, with p_k its end-effector origin and w_k its share for the
// grasp points `grasp_points_W`.
std::vector<Eigen::VectorXd> compensation_with_shares(const Plant& plant, const std::vector<int>& holders, int object,
                                                      const std::vector<Vec3>& grasp_points_W, const Vec3& gravity_W) {
  // Holder 0's model contains the object (a fixed load link) and the others' closing constraints
  // act on it: ḡ_0 − Σ_{k≥1} J_0(p_k)ᵀ w_k, which equals g_0 + J_0(p_0)ᵀ w_0 because the shares
  // add up to the weight at c. So every holder gets the same form (docs/dynamics.md).
  const std::vector<Vector6d> shares = load_shares(plant, holders[0], object, grasp_points_W, gravity_W);
  std::vector<Eigen::VectorXd> tau;
  for (std::size_t k = 0; k < holders.size(); ++k) {
    const geometry::KinematicChain& chain = chain_of(plant, holders[k]);
    const Eigen::VectorXd q = plant.q(holders[k]);
    const std::vector<Pose> X_WL = chain.link_poses(q);
    const int ee = chain.end_effector_link();
    tau.push_back(gravity_vector(chain, X_WL, gravity_W, std::nullopt) +
                  chain.jacobian(q, X_WL, ee, Vec3(X_WL[ee].translation())).transpose() * shares[k]);
  }
  return tau;
}

Vec3 end_effector_origin(const Plant& plant, int agent) {
  const geometry::KinematicChain& chain = chain_of(plant, agent);
  return chain.link_poses(plant.q(agent))[chain.end_effector_link()].translation();
}

// Length of the virtual time step (s) of the central differences below: q moves by ±ε q̇ (at most
// ~1e-5 rad at the holders' speeds), small enough for the O(ε²) error and far above round-off.
constexpr double kDifferenceStep = 1e-6;

// h = C(q, q̇) q̇ of eq. (1), the velocity-product torques of `chain` (holding `load`), from the
// Lagrangian: h = Ḃ q̇ − ∂T/∂q with T = ½ q̇ᵀ B q̇, both derivatives by central differences.
Eigen::VectorXd velocity_product_torques(const geometry::KinematicChain& chain, const Eigen::VectorXd& q,
                                         const Eigen::VectorXd& qd, const std::optional<HeldLoad>& load) {
  const double e = kDifferenceStep;
  Eigen::VectorXd h = (mass_matrix(chain, q + e * qd, load) - mass_matrix(chain, q - e * qd, load)) * qd / (2 * e);
  for (int i = 0; i < q.size(); ++i) {
    Eigen::VectorXd q_plus = q, q_minus = q;
    q_plus[i] += e;
    q_minus[i] -= e;
    h[i] -= (kinetic_energy(chain, q_plus, chain.link_poses(q_plus), qd, load) -
             kinetic_energy(chain, q_minus, chain.link_poses(q_minus), qd, load)) / (2 * e);
  }
  return h;
}

// J̇ q̇ of the point of `link` at p_W (chain.jacobian's rows: its linear acceleration, then the
// link's angular one) when q̈ = 0: the velocity-product part of that point's acceleration.
Vector6d velocity_product_acceleration(const geometry::KinematicChain& chain, const Eigen::VectorXd& q,
                                       const Eigen::VectorXd& qd, const std::vector<Pose>& X_WL, int link,
                                       const Vec3& p_W) {
  const Vec3 p_L = X_WL[link].inverse() * p_W;  // the material point, in the link frame
  Vector6d twist[2];
  for (int side = 0; side < 2; ++side) {
    const Eigen::VectorXd q_moved = q + (side == 0 ? kDifferenceStep : -kDifferenceStep) * qd;
    const std::vector<Pose> X_moved = chain.link_poses(q_moved);
    twist[side] = chain.jacobian(q_moved, X_moved, link, X_moved[link] * p_L) * qd;
  }
  return (twist[0] - twist[1]) / (2 * kDifferenceStep);
}

}  // namespace

std::vector<Eigen::VectorXd> group_gravity_compensation(const Plant& plant, const std::vector<int>& holders, int object,
                                                        const geometry::Vec3& gravity_W) {
  FERRY_CHECK(!holders.empty() && plant.grasped_object(holders[0]) == object);
  std::vector<Vec3> grasp_points;
  for (const int agent : holders) grasp_points.push_back(end_effector_origin(plant, agent));
  return compensation_with_shares(plant, holders, object, grasp_points, gravity_W);
}

std::vector<Eigen::VectorXd> without_internal_load(const Plant& plant, const std::vector<int>& holders,
                                                   const std::vector<Eigen::VectorXd>& tau) {
  FERRY_CHECK(tau.size() == holders.size() && holders.size() >= 2);
  std::vector<int> offset(holders.size() + 1, 0);
  for (std::size_t k = 0; k < holders.size(); ++k) offset[k + 1] = offset[k] + static_cast<int>(tau[k].size());
  const int n = offset.back();
  Eigen::MatrixXd M_inverse = Eigen::MatrixXd::Zero(n, n);
  Eigen::VectorXd net(n);  // τ − ḡ − C q̇: what accelerates each holder's own model
  std::vector<Eigen::VectorXd> q(holders.size()), qd(holders.size());
  std::vector<std::vector<Pose>> X_WL(holders.size());
  const std::optional<HeldLoad> object = plant.held_load(holders[0]);  // in the first holder's model
  for (std::size_t k = 0; k < holders.size(); ++k) {
    const int size = offset[k + 1] - offset[k];
    const geometry::KinematicChain& chain = chain_of(plant, holders[k]);
    plant.joint_state(holders[k], q[k], qd[k]);
    M_inverse.block(offset[k], offset[k], size, size) = plant.mass_matrix(holders[k]).inverse();
    net.segment(offset[k], size) = tau[k] - plant.gravity_compensation(holders[k]) -
                                   velocity_product_torques(chain, q[k], qd[k], k == 0 ? object : std::nullopt);
    X_WL[k] = chain.link_poses(q[k]);
  }
  // A: per closing holder k, its end-effector's twist at its grasp point p_k minus that of the
  // object (rigid with the first holder's end-effector) at p_k; bias: the velocity-product part of
  // the same difference of accelerations, Ȧ q̇, which the chain keeps at −A q̈.
  const geometry::KinematicChain& first = chain_of(plant, holders[0]);
  const int first_ee = first.end_effector_link();
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(6 * (holders.size() - 1), n);
  Eigen::VectorXd bias(A.rows());
  for (std::size_t k = 1; k < holders.size(); ++k) {
    const geometry::KinematicChain& chain = chain_of(plant, holders[k]);
    const int ee = chain.end_effector_link();
    const Vec3 p = X_WL[k][ee].translation();
    const int rows = 6 * static_cast<int>(k - 1);
    A.block(rows, offset[k], 6, offset[k + 1] - offset[k]) = chain.jacobian(q[k], X_WL[k], ee, p);
    A.block(rows, 0, 6, offset[1]) = -first.jacobian(q[0], X_WL[0], first_ee, p);
    bias.segment<6>(rows) = velocity_product_acceleration(chain, q[k], qd[k], X_WL[k], ee, p) -
                            velocity_product_acceleration(first, q[0], qd[0], X_WL[0], first_ee, p);
  }
  // The chain's constraints are redundant (rank A < rows): a pseudo-inverse, tolerance relative to its size.
  // The correction Aᵀν makes the holders' accelerations M⁻¹(τ − ḡ − C q̇) satisfy A q̈ + Ȧ q̇ = 0.
  const Eigen::MatrixXd S = A * M_inverse * A.transpose();
  Eigen::CompleteOrthogonalDecomposition<Eigen::MatrixXd> decomposition(S);
  decomposition.setThreshold(1e-9);
  const Eigen::VectorXd correction = A.transpose() * decomposition.solve(A * M_inverse * net + bias);
  std::vector<Eigen::VectorXd> result;
  for (std::size_t k = 0; k < holders.size(); ++k) {
    result.push_back(tau[k] - correction.segment(offset[k], offset[k + 1] - offset[k]));
  }
  return result;
}

CooperativeGroup::CooperativeGroup(Plant& plant, std::vector<int> holders, int object, const geometry::Vec3& gravity_W)
    : plant_(plant), gravity_W_(gravity_W), holders_(std::move(holders)), object_(object) {
  const Pose X_WO = plant_.object_pose(object_);
  for (int agent : holders_) {
    const geometry::KinematicChain& chain = chain_of(plant_, agent);
    X_OE_.push_back(X_WO.inverse() * chain.link_poses(plant_.q(agent))[chain.end_effector_link()]);
  }
  form_group(plant_, holders_, object_);
}

CooperativeGroup::~CooperativeGroup() { dissolve_group(plant_, holders_); }

std::vector<geometry::Vec3> CooperativeGroup::grasp_points_W() const {
  const Pose X_WO = plant_.object_pose(object_);
  std::vector<Vec3> points;
  for (const Pose& X_OE : X_OE_) points.push_back(X_WO * Vec3(X_OE.translation()));
  return points;
}

std::vector<Vector6d> CooperativeGroup::load_shares() const {
  return dynamics::load_shares(plant_, holders_[0], object_, grasp_points_W(), gravity_W_);
}

std::vector<Eigen::VectorXd> CooperativeGroup::gravity_compensation() const {
  return compensation_with_shares(plant_, holders_, object_, grasp_points_W(), gravity_W_);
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
