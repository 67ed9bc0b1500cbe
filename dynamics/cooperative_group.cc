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

// The group algebra below runs every step of a cooperative round: its intermediate vectors and
// matrices live here, per thread, and keep their memory from step to step (the operations and their
// results are those of plain temporaries).
struct GroupScratch {
  // load_shares
  Eigen::MatrixXd G, GGt;
  Eigen::LDLT<Eigen::MatrixXd> GGt_factor;
  Eigen::VectorXd w;
  std::vector<Vector6d> shares;
  // per holder (compensation_with_shares, without_internal_load)
  std::vector<Vec3> grasp_points;
  std::vector<Eigen::VectorXd> q, qd;
  std::vector<std::vector<Pose>> X_WL;
  Eigen::VectorXd gravity;
  Eigen::Matrix<double, 6, Eigen::Dynamic> J;
  // velocity_product_torques, velocity_product_acceleration
  Eigen::VectorXd q_plus, q_minus, qd_plus, h;
  Eigen::MatrixXd B_plus, B_minus;
  std::vector<Pose> X_plus, X_minus;
  // without_internal_load
  std::vector<int> offset;
  Eigen::MatrixXd M_inverse, A, AM, S;  // AM = A M⁻¹
  Eigen::VectorXd net, bias, rhs, nu, correction;
  Eigen::CompleteOrthogonalDecomposition<Eigen::MatrixXd> S_decomposition;
};

GroupScratch& group_scratch() {
  thread_local GroupScratch scratch;
  return scratch;
}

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

namespace {

// load_shares into `shares` (resized to one per grasp point).
void compute_load_shares(const Plant& plant, int first_holder, int object, const std::vector<Vec3>& grasp_points_W,
                         const Vec3& gravity_W, std::vector<Vector6d>& shares) {
  const geometry::Inertial inertial = plant.held_load(first_holder)->inertial;
  const Vec3 c = plant.object_pose(object) * inertial.p_LCm;
  // W: the wrench at the centre of mass that holds the object against gravity. G_k moves holder
  // k's wrench from its grasp point p_k to c: [f; m + (p_k − c) × f].
  Vector6d W;
  W << -inertial.mass * gravity_W, Vec3::Zero();
  const int n = static_cast<int>(grasp_points_W.size());
  GroupScratch& s = group_scratch();
  Eigen::MatrixXd& G = s.G;
  G.resize(6, 6 * n);
  for (int k = 0; k < n; ++k) {
    G.block<6, 6>(0, 6 * k).setIdentity();
    G.block<3, 3>(3, 6 * k) = cross_matrix(grasp_points_W[k] - c);
  }
  // Least norm: w = Gᵀ (G Gᵀ)⁻¹ W, orthogonal to the null space of G (the internal wrenches).
  s.GGt.noalias() = G * G.transpose();
  s.GGt_factor.compute(s.GGt);
  s.nu = s.GGt_factor.solve(W);
  s.w.noalias() = G.transpose() * s.nu;
  shares.resize(n);
  for (int k = 0; k < n; ++k) shares[k] = s.w.segment<6>(6 * k);
}

}  // namespace

std::vector<Vector6d> load_shares(const Plant& plant, int first_holder, int object,
                                  const std::vector<geometry::Vec3>& grasp_points_W, const geometry::Vec3& gravity_W) {
  std::vector<Vector6d> shares;
  compute_load_shares(plant, first_holder, object, grasp_points_W, gravity_W, shares);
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
  GroupScratch& s = group_scratch();
  compute_load_shares(plant, holders[0], object, grasp_points_W, gravity_W, s.shares);
  std::vector<Eigen::VectorXd> tau(holders.size());
  s.q.resize(holders.size());
  s.qd.resize(holders.size());
  s.X_WL.resize(holders.size());
  for (std::size_t k = 0; k < holders.size(); ++k) {
    const geometry::KinematicChain& chain = chain_of(plant, holders[k]);
    plant.joint_state(holders[k], s.q[k], s.qd[k]);
    std::vector<Pose>& X_WL = s.X_WL[k];
    chain.link_poses(s.q[k], Pose::Identity(), X_WL);
    const int ee = chain.end_effector_link();
    gravity_vector(chain, X_WL, gravity_W, std::nullopt, s.gravity);
    chain.jacobian(s.q[k], X_WL, ee, Vec3(X_WL[ee].translation()), s.J);
    tau[k] = s.gravity + s.J.transpose() * s.shares[k];
  }
  return tau;
}

// Length of the virtual time step (s) of the central differences below: q moves by ±ε q̇ (at most
// ~1e-5 rad at the holders' speeds), small enough for the O(ε²) error and far above round-off.
constexpr double kDifferenceStep = 1e-6;

// h = C(q, q̇) q̇ of eq. (1), the velocity-product torques of `chain` (holding `load`), from the
// Lagrangian: h = Ḃ q̇ − ∂T/∂q with T = ½ q̇ᵀ B q̇, both derivatives by central differences. Into
// group_scratch().h.
void velocity_product_torques(const geometry::KinematicChain& chain, const Eigen::VectorXd& q,
                              const Eigen::VectorXd& qd, const std::optional<HeldLoad>& load) {
  const double e = kDifferenceStep;
  GroupScratch& s = group_scratch();
  s.q_plus = q + e * qd;
  s.q_minus = q - e * qd;
  s.B_plus = mass_matrix(chain, s.q_plus, load);
  s.B_minus = mass_matrix(chain, s.q_minus, load);
  s.B_plus -= s.B_minus;
  s.h.noalias() = s.B_plus * qd;
  s.h /= 2 * e;
  for (int i = 0; i < q.size(); ++i) {
    s.q_plus = q;
    s.q_minus = q;
    s.q_plus[i] += e;
    s.q_minus[i] -= e;
    chain.link_poses(s.q_plus, Pose::Identity(), s.X_plus);
    chain.link_poses(s.q_minus, Pose::Identity(), s.X_minus);
    s.h[i] -= (kinetic_energy(chain, s.q_plus, s.X_plus, qd, load) -
               kinetic_energy(chain, s.q_minus, s.X_minus, qd, load)) / (2 * e);
  }
}

// J̇ q̇ of the point of `link` at p_W (chain.jacobian's rows: its linear acceleration, then the
// link's angular one) when q̈ = 0: the velocity-product part of that point's acceleration.
Vector6d velocity_product_acceleration(const geometry::KinematicChain& chain, const Eigen::VectorXd& q,
                                       const Eigen::VectorXd& qd, const std::vector<Pose>& X_WL, int link,
                                       const Vec3& p_W) {
  GroupScratch& s = group_scratch();
  const Vec3 p_L = X_WL[link].inverse() * p_W;  // the material point, in the link frame
  Vector6d twist[2];
  for (int side = 0; side < 2; ++side) {
    s.q_plus = q + (side == 0 ? kDifferenceStep : -kDifferenceStep) * qd;
    chain.link_poses(s.q_plus, Pose::Identity(), s.X_plus);
    chain.jacobian(s.q_plus, s.X_plus, link, s.X_plus[link] * p_L, s.J);
    twist[side] = s.J * qd;
  }
  return (twist[0] - twist[1]) / (2 * kDifferenceStep);
}

}  // namespace

std::vector<Eigen::VectorXd> group_gravity_compensation(const Plant& plant, const std::vector<int>& holders, int object,
                                                        const geometry::Vec3& gravity_W) {
  FERRY_CHECK(!holders.empty() && plant.grasped_object(holders[0]) == object);
  GroupScratch& s = group_scratch();
  s.grasp_points.clear();
  for (const int agent : holders) {
    const geometry::KinematicChain& chain = chain_of(plant, agent);
    plant.joint_state(agent, s.q_plus, s.qd_plus);
    chain.link_poses(s.q_plus, Pose::Identity(), s.X_plus);
    s.grasp_points.push_back(s.X_plus[chain.end_effector_link()].translation());
  }
  return compensation_with_shares(plant, holders, object, s.grasp_points, gravity_W);
}

std::vector<Eigen::VectorXd> without_internal_load(const Plant& plant, const std::vector<int>& holders,
                                                   const std::vector<Eigen::VectorXd>& tau) {
  FERRY_CHECK(tau.size() == holders.size() && holders.size() >= 2);
  GroupScratch& s = group_scratch();
  std::vector<int>& offset = s.offset;
  offset.assign(holders.size() + 1, 0);
  for (std::size_t k = 0; k < holders.size(); ++k) offset[k + 1] = offset[k] + static_cast<int>(tau[k].size());
  const int n = offset.back();
  s.M_inverse.setZero(n, n);
  s.net.resize(n);  // τ − ḡ − C q̇: what accelerates each holder's own model
  s.q.resize(holders.size());
  s.qd.resize(holders.size());
  s.X_WL.resize(holders.size());
  const std::optional<HeldLoad> object = plant.held_load(holders[0]);  // in the first holder's model
  for (std::size_t k = 0; k < holders.size(); ++k) {
    const int size = offset[k + 1] - offset[k];
    const geometry::KinematicChain& chain = chain_of(plant, holders[k]);
    const std::optional<HeldLoad>& load = k == 0 ? object : std::nullopt;
    plant.joint_state(holders[k], s.q[k], s.qd[k]);
    chain.link_poses(s.q[k], Pose::Identity(), s.X_WL[k]);
    s.M_inverse.block(offset[k], offset[k], size, size) = mass_matrix(chain, s.q[k], load).inverse();
    plant.gravity_compensation(holders[k], s.X_WL[k], s.gravity);
    velocity_product_torques(chain, s.q[k], s.qd[k], load);
    s.net.segment(offset[k], size) = tau[k] - s.gravity - s.h;
  }
  // A: per closing holder k, its end-effector's twist at its grasp point p_k minus that of the
  // object (rigid with the first holder's end-effector) at p_k; bias: the velocity-product part of
  // the same difference of accelerations, Ȧ q̇, which the chain keeps at −A q̈.
  const geometry::KinematicChain& first = chain_of(plant, holders[0]);
  const int first_ee = first.end_effector_link();
  Eigen::MatrixXd& A = s.A;
  A.setZero(6 * (holders.size() - 1), n);
  Eigen::VectorXd& bias = s.bias;
  bias.resize(A.rows());
  for (std::size_t k = 1; k < holders.size(); ++k) {
    const geometry::KinematicChain& chain = chain_of(plant, holders[k]);
    const int ee = chain.end_effector_link();
    const Vec3 p = s.X_WL[k][ee].translation();
    const int rows = 6 * static_cast<int>(k - 1);
    chain.jacobian(s.q[k], s.X_WL[k], ee, p, s.J);
    A.block(rows, offset[k], 6, offset[k + 1] - offset[k]) = s.J;
    first.jacobian(s.q[0], s.X_WL[0], first_ee, p, s.J);
    A.block(rows, 0, 6, offset[1]) = -s.J;
    const Vector6d closing = velocity_product_acceleration(chain, s.q[k], s.qd[k], s.X_WL[k], ee, p);
    bias.segment<6>(rows) = closing - velocity_product_acceleration(first, s.q[0], s.qd[0], s.X_WL[0], first_ee, p);
  }
  // The chain's constraints are redundant (rank A < rows): a pseudo-inverse, tolerance relative to its size.
  // The correction Aᵀν makes the holders' accelerations M⁻¹(τ − ḡ − C q̇) satisfy A q̈ + Ȧ q̇ = 0.
  s.AM.noalias() = A * s.M_inverse;
  s.S.noalias() = s.AM * A.transpose();
  // Decomposed at Eigen's default rank threshold and solved at 1e-9, as a freshly constructed
  // decomposition given its threshold after construction does (the reused one keeps the last one).
  s.S_decomposition.setThreshold(Eigen::Default);
  s.S_decomposition.compute(s.S);
  s.S_decomposition.setThreshold(1e-9);
  s.rhs.noalias() = s.AM * s.net;
  s.rhs += bias;
  s.nu = s.S_decomposition.solve(s.rhs);
  s.correction.noalias() = A.transpose() * s.nu;
  std::vector<Eigen::VectorXd> result(holders.size());
  for (std::size_t k = 0; k < holders.size(); ++k) {
    result[k] = tau[k] - s.correction.segment(offset[k], offset[k + 1] - offset[k]);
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
