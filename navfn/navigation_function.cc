#include "navfn/navigation_function.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <set>

#include "common/errors.h"
#include "navfn/cooperative_navigation.h"
#include "navfn/point_world.h"
#include "scenario/self_contact.h"

namespace ferry::navfn {
namespace {

using geometry::Ellipsoid;
using geometry::Pose;
using geometry::Vec3;
using Jacobian = Eigen::Matrix<double, 6, Eigen::Dynamic>;

// A body at the current configuration. Kept as plain data (not geometry::Ellipsoid, whose validating
// constructor is too slow for a per-step loop): an Ellipsoid is made only for a non-sphere pair that
// survives the bounding-sphere test. Its rotation, which only such a pair needs, is computed then from
// the frame's pose (which must outlive the body: the agent's link or carried-object pose of this
// evaluation); the geometric Jacobian of its centre is computed on first use (PosedAgent::jacobian).
struct PosedBody {
  Vec3 center;
  Vec3 semi_axes;
  double radius = 0;  // the largest semi-axis
  bool sphere = true;
  int link = -1;  // chain link carrying the body (-1 for static bodies)
  int label = -1;  // index into the owner's label list
  const Pose* X_WF = nullptr;              // the frame the body is given in (null: the world, axes aligned)
  const geometry::Mat3* R_F = nullptr;     // the body's principal axes in that frame
  const Ellipsoid* source = nullptr;       // the scene's ellipsoid the shape was copied from (pose_body)
  geometry::Mat3 rotation() const { return X_WF ? geometry::Mat3(X_WF->linear() * *R_F) : *R_F; }
  Ellipsoid ellipsoid() const { return Ellipsoid(center, rotation(), semi_axes); }
};

// Poses e_F (given in frame F) into `body`, in place: a per-step loop, where building a PosedBody and
// copying it into the vector was a measurable part of posing an agent. The shape (semi-axes, radius,
// sphere or not) is copied only when the body was last posed from another ellipsoid: a scene's bodies
// do not change during its evaluator's life (NavigationEvaluator).
void pose_body(const Ellipsoid& e_F, const Pose& X_WF, int link, int label, PosedBody& body) {
  body.center = X_WF * e_F.center();
  body.link = link;
  body.label = label;
  body.X_WF = &X_WF;
  if (body.source == &e_F) return;
  body.source = &e_F;
  body.semi_axes = e_F.semi_axes();
  body.radius = e_F.max_semi_axis();
  body.sphere = e_F.is_sphere();
  body.R_F = &e_F.rotation();
}

// A ball of the scene as a posed body (its rotation, the identity, is never needed for a sphere pair).
PosedBody ball_body(const geometry::Ball& ball) {
  static const geometry::Mat3 kAxes = geometry::Mat3::Identity();
  return {ball.center, Vec3::Constant(ball.radius), ball.radius, true, -1, -1, nullptr, &kAxes, nullptr};
}

struct PosedAgent {
  const MovingAgent* agent = nullptr;
  const Eigen::VectorXd* q = nullptr;
  std::vector<Pose> X_WL;
  std::vector<PosedBody> bodies;
  std::vector<Jacobian> jacobians;  // per body, computed on first use
  std::vector<const geometry::Joint*> joint_of_q;  // per coordinate, looked up at the first pose
  std::vector<bool> have_jacobian;
  Pose X_WO = Pose::Identity();  // the carried object's frame (its bodies point to it)
  Vec3 tracked = Vec3::Zero();
  // A ball B(bound_center, bound_radius) containing every body: pairs of far-apart agents are culled
  // with one test instead of one per pair of bodies (see FactorSum::far_apart).
  Vec3 bound_center = Vec3::Zero();
  double bound_radius = 0.0;

  const Jacobian& jacobian(int body) {
    if (!have_jacobian[body]) {
      agent->chain->jacobian(*q, X_WL, bodies[body].link, bodies[body].center, jacobians[body]);
      have_jacobian[body] = true;
    }
    return jacobians[body];
  }
};

std::vector<std::string> body_labels(const MovingAgent& agent) {
  std::vector<std::string> labels;
  for (const geometry::EllipsoidId& id : agent.chain->ellipsoid_ids()) {
    labels.push_back(agent.name + "/" + agent.chain->links()[id.link].name + "#" + std::to_string(id.index));
  }
  for (size_t k = 0; k < agent.carried_ellipsoids_O.size(); ++k) {
    labels.push_back(agent.carried_name + "#" + std::to_string(k));
  }
  return labels;
}

// Poses the agent's bodies at q into `posed`, reusing its memory.
void pose_agent(const MovingAgent& agent, const Eigen::VectorXd& q, PosedAgent& posed) {
  const geometry::KinematicChain& chain = *agent.chain;
  // The chain does not change during the evaluator's life: its joints are looked up once, not three
  // times per coordinate and step (the goal term and both joint limits).
  if (posed.agent != &agent || static_cast<int>(posed.joint_of_q.size()) != chain.num_positions()) {
    posed.joint_of_q.clear();
    for (int j = 0; j < chain.num_positions(); ++j) posed.joint_of_q.push_back(&chain.joint_of_position(j));
  }
  posed.agent = &agent;
  posed.q = &q;
  chain.link_poses(q, Pose::Identity(), posed.X_WL);
  posed.bodies.resize(chain.num_ellipsoids() + agent.carried_ellipsoids_O.size());
  int label = 0;  // also the body's index
  for (int l = 0; l < static_cast<int>(chain.links().size()); ++l) {
    for (const Ellipsoid& e_L : chain.links()[l].ellipsoids_L) {
      pose_body(e_L, posed.X_WL[l], l, label, posed.bodies[label]);
      ++label;
    }
  }
  const int ee = chain.end_effector_link();
  posed.X_WO = posed.X_WL[ee] * agent.X_EO;
  const Pose& X_WO = posed.X_WO;
  for (const Ellipsoid& e_O : agent.carried_ellipsoids_O) {
    pose_body(e_O, X_WO, ee, label, posed.bodies[label]);
    ++label;
  }
  posed.jacobians.resize(posed.bodies.size());
  posed.have_jacobian.assign(posed.bodies.size(), false);
  // Any ball containing every body culls exactly (FactorSum::far_apart), so its centre is the bodies'
  // mean formed with one reciprocal, not a division per body.
  posed.bound_center.setZero();
  posed.bound_radius = 0.0;
  for (const PosedBody& body : posed.bodies) posed.bound_center += body.center;
  posed.bound_center *= 1.0 / static_cast<double>(posed.bodies.size());
  for (const PosedBody& body : posed.bodies) {
    posed.bound_radius = std::max(posed.bound_radius, (body.center - posed.bound_center).norm() + body.radius);
  }
  posed.tracked = agent.carried_object >= 0 ? Vec3(X_WO.translation()) : Vec3(posed.X_WL[ee].translation());
}

// Which factor is the smallest, kept as indices; its text is made once, at the end.
struct FactorId {
  enum class Kind { kMovingPair, kSelfPair, kStatic, kRegion, kBoundary, kJointLimit } kind = Kind::kBoundary;
  int agent = -1, body = -1;  // the protected body (for a joint limit: the coordinate's index in q)
  // Other agent and its body, or the static body / region index; for a joint limit 0 (lower) or 1 (upper).
  int other = -1, other_body = -1;
};

// Length scale Λ of a coordinate moved by `joint`: r_0 for a prismatic joint, 1 rad for a revolute one.
double coordinate_scale(const geometry::Joint& joint, double r0) {
  return joint.type == geometry::JointType::kPrismatic ? r0 : 1.0;
}

// A URDF limit is finite when given (geometry::Joint stores ±1e300 otherwise).
bool finite_limit(double limit) { return std::abs(limit) < 1e299; }

// Margin (in units of r_0) beyond the cutoff by which a conservative bound must clear it for what it
// bounds to be skipped as factors of exactly 1 (FactorSum::far_apart, FactorSum::add_boundary).
constexpr double kCullMargin = 1e-9;

// True when the balls B(c_1, ρ_1) and B(c_2, ρ_2) are farther apart than `reach` (in m): compared
// squared, without a square root (this runs for every pair of bodies, movers and regions, every step).
bool beyond_reach(const Vec3& c_1, double rho_1, const Vec3& c_2, double rho_2, double reach) {
  const double distance = rho_1 + rho_2 + reach;
  return (c_2 - c_1).squaredNorm() >= distance * distance;
}

// Σ log of the factors of β_obs·Πδ and Σ ∇log factor per agent (docs/math.md §1.4), with the smallest
// factor remembered for reporting. A factor ≤ 0 is a contact: it is recorded, never multiplied.
class FactorSum {
 public:
  FactorSum(const NavigationScene& scene, std::vector<PosedAgent>& posed, NavigationValue& value,
            Eigen::VectorXd& scratch)
      : scene_(scene), posed_(posed), scratch_(scratch), value_(value), r0_(scene.workspace.radius),
        cutoff_(scene.options.cutoff) {
    value_.min_factor_of_agent.assign(scene.agents.size(), 1.0);
    value_.gradient_log_beta.resize(scene.agents.size());
    value_.gradient_log_beta_external.resize(scene.agents.size());
    for (size_t a = 0; a < scene.agents.size(); ++a) {
      value_.gradient_log_beta[a].setZero(scene.agents[a].chain->num_positions());
      value_.gradient_log_beta_external[a].setZero(scene.agents[a].chain->num_positions());
    }
  }

  // Pair term of body i of moving agent a and body j of moving agent b (b may equal a for a self pair).
  void add_moving_pair(int a, int i, int b, int j, FactorId::Kind kind) {
    const PosedBody& A = posed_[a].bodies[i];
    const PosedBody& B = posed_[b].bodies[j];
    PointWorldPair pair;
    if (!evaluate_pair(A, B, pair)) return;
    const Saturated psi = saturate(pair.separation / r0_, cutoff_);
    if (!record(psi.value, pair.separation, {kind, a, i, b, j}) || psi.derivative == 0.0) return;
    const double weight = psi.derivative / (psi.value * r0_);
    const bool external = kind != FactorId::Kind::kSelfPair;
    const bool turns = !(A.sphere && B.sphere);  // a sphere pair's s does not depend on the rotations
    accumulate(a, i, weight, pair.ds_dcenter_A, pair.ds_drotation_A, turns, external);
    accumulate(b, j, weight, pair.ds_dcenter_B, pair.ds_drotation_B, turns, external);
  }

  // Pair term of body i of moving agent a and a fixed body (a static obstacle or a region ball).
  void add_fixed_pair(int a, int i, const PosedBody& B, FactorId::Kind kind, int index) {
    const PosedBody& A = posed_[a].bodies[i];
    PointWorldPair pair;
    if (!evaluate_pair(A, B, pair)) return;
    const Saturated psi = saturate(pair.separation / r0_, cutoff_);
    if (!record(psi.value, pair.separation, {kind, a, i, index, -1}) || psi.derivative == 0.0) return;
    accumulate(a, i, psi.derivative / (psi.value * r0_), pair.ds_dcenter_A, pair.ds_drotation_A,
               !(A.sphere && B.sphere), true);
  }

  // The paper's workspace term δ = (r_0 − a_max)² − |c − p_0|², normalized and divided by 2(1 − â) so
  // that it approximates the gap to the boundary near it, then saturated like a pair term.
  void add_boundary(int a, int i) {
    const PosedBody& A = posed_[a].bodies[i];
    // Far from the boundary δ ≥ cutoff and the factor is exactly 1, which record would only count:
    // tested without δ's divisions, in metres, δ·2(r_0 − a)·r_0 = (r_0 − a)² − |c − p_0|², with the
    // culling margin for the round-off.
    const double inner = r0_ - A.radius;
    if (inner > 0 && inner * inner - (A.center - scene_.workspace.center).squaredNorm() >=
                         (cutoff_ + kCullMargin) * 2.0 * inner * r0_) {
      ++value_.num_factors;
      return;
    }
    const double a_hat = A.radius / r0_;
    const Vec3 c_hat = (A.center - scene_.workspace.center) / r0_;
    const double scale = 2.0 * (1.0 - a_hat);
    const double delta = ((1.0 - a_hat) * (1.0 - a_hat) - c_hat.squaredNorm()) / scale;
    const Saturated psi = saturate(delta, cutoff_);
    if (!record(psi.value, delta * r0_, {FactorId::Kind::kBoundary, a, i, -1, -1}) || psi.derivative == 0.0) return;
    const Vec3 ddelta_dc = -2.0 * c_hat / (scale * r0_);  // ∂δ/∂c in 1/m
    Eigen::VectorXd& dq = scratch(a);
    dq.noalias() = posed_[a].jacobian(i).topRows<3>().transpose() * ddelta_dc;
    value_.gradient_log_beta[a] += (psi.derivative / psi.value) * dq;
    value_.gradient_log_beta_external[a] += (psi.derivative / psi.value) * dq;
  }

  // The joint-limit factors of agent a: for each finite URDF position limit of each coordinate q_j,
  // ψ(g/Λ_j) of the distance g to that limit (g = q_j − lower or upper − q_j, Λ_j as in the joint
  // goal term), saturated at `joint_limit_cutoff`. A factor of β vanishes at the limit, so φ → 1 there
  // and V < Φ₀ of Lemma 1 keeps every joint strictly inside its limits, as it keeps bodies apart.
  void add_joint_limits(int a) {
    const geometry::KinematicChain& chain = *scene_.agents[a].chain;
    const Eigen::VectorXd& q = *posed_[a].q;
    for (int j = 0; j < chain.num_positions(); ++j) {
      const geometry::Joint& joint = *posed_[a].joint_of_q[j];
      const double scale = coordinate_scale(joint, r0_);
      for (const int side : {0, 1}) {
        const double limit = side == 0 ? joint.lower : joint.upper;
        if (!finite_limit(limit)) continue;
        const double gap = side == 0 ? q[j] - limit : limit - q[j];  // m or rad
        const Saturated psi = saturate(gap / scale, scene_.options.joint_limit_cutoff);
        if (!record(psi.value, gap, {FactorId::Kind::kJointLimit, a, j, side, -1}) || psi.derivative == 0.0) continue;
        const double dgap_dq = side == 0 ? 1.0 : -1.0;
        value_.gradient_log_beta[a][j] += dgap_dq * psi.derivative / (psi.value * scale);
      }
    }
  }

  // True when every body of agent a is so far inside the workspace that add_boundary's first test
  // finds its factor exactly 1. With d = |c − p_0| and g = r_0 − d − ρ the gap of the agent's bounding
  // ball B(c, ρ) to the boundary, a body of radius r_i ≤ ρ in it has (r_0 − r_i)² − |c_i − p_0|² ≥
  // g (r_0 + d − ρ), so g (r_0 + d − ρ) ≥ 2(u_c + 2·margin) r_0² suffices (the doubled margin keeps
  // add_boundary's round-off on the passing side). One square root per agent instead of a test per body.
  bool clear_of_boundary(int a) const {
    const PosedAgent& A = posed_[a];
    const double d = (A.bound_center - scene_.workspace.center).norm();
    const double gap = r0_ - d - A.bound_radius;
    return gap > 0 && gap * (r0_ + d - A.bound_radius) >= 2.0 * (cutoff_ + 2.0 * kCullMargin) * r0_ * r0_;
  }
  // A boundary factor that clear_of_boundary showed to be exactly 1: counted, as add_boundary counts it.
  void add_clear_boundary() { ++value_.num_factors; }

  const FactorId& min_factor() const { return min_id_; }

  // True when no body of agent a can be within the cutoff of the ball B(c, ρ) (another agent's bound or
  // a fixed body's bounding sphere), so that evaluate_pair would reject every one of its pairs: by the
  // triangle inequality each pair's bound is ≥ |c − c_a| − ρ_a − ρ. The margin kCullMargin keeps the
  // per-pair test's round-off (~1e-15 r_0) on the rejecting side, so the culling is exact. Compared
  // squared (no square root: this runs for every pair of movers and every region, every step).
  bool far_apart(int a, const Vec3& c, double rho) const {
    return beyond_reach(posed_[a].bound_center, posed_[a].bound_radius, c, rho, (cutoff_ + kCullMargin) * r0_);
  }
  // The same for body i of agent a alone: no body inside B(c, ρ) is within the cutoff of it.
  bool body_far_apart(int a, int i, const Vec3& c, double rho) const {
    const PosedBody& A = posed_[a].bodies[i];
    return beyond_reach(A.center, A.radius, c, rho, (cutoff_ + kCullMargin) * r0_);
  }

 private:
  // s ≥ Euclidean gap ≥ |r| − a_max(A) − a_max(B) (h_A, h_B lie on the surfaces), so a pair whose
  // bounding spheres are farther apart than the cutoff has a factor of exactly 1: returns false.
  // The squared test with the culling margin first: it rejects only pairs the exact test rejects, and
  // most pairs without a square root.
  bool evaluate_pair(const PosedBody& A, const PosedBody& B, PointWorldPair& pair) const {
    if (beyond_reach(A.center, A.radius, B.center, B.radius, (cutoff_ + kCullMargin) * r0_)) return false;
    const double bound = (B.center - A.center).norm() - A.radius - B.radius;
    if (bound >= cutoff_ * r0_) return false;
    pair = (A.sphere && B.sphere) ? point_world_spheres_separation(A.center, A.radius, B.center, B.radius)
                                  : point_world_pair(A.ellipsoid(), B.ellipsoid());
    return true;
  }

  // `external`: a factor between agent a and something outside itself (see record). `turns`: ∂s/∂ω
  // may be nonzero; for a sphere pair it is exactly zero, and adding J_ωᵀ·0 would leave the sums as
  // they are (a gradient that starts at +0 never becomes −0), so it is skipped.
  void accumulate(int a, int i, double weight, const Vec3& ds_dc, const Vec3& ds_dw, bool turns, bool external) {
    const Jacobian& J = posed_[a].jacobian(i);
    Eigen::VectorXd& dq = scratch(a);  // Jᵀ [∂s/∂c; ∂s/∂ω], without a heap temporary per factor
    dq.noalias() = J.topRows<3>().transpose() * ds_dc;
    if (turns) dq.noalias() += J.bottomRows<3>().transpose() * ds_dw;
    value_.gradient_log_beta[a] += weight * dq;
    if (external) value_.gradient_log_beta_external[a] += weight * dq;
  }

  // Adds log(factor); returns false when the factor means contact.
  bool record(double factor, double separation, const FactorId& id) {
    ++value_.num_factors;
    // Per moving agent, against everything outside itself (not its self pairs and joint limits, which
    // a carried object keeps active all the time): the protected body's agent, and the other mover.
    const bool external = id.kind != FactorId::Kind::kSelfPair && id.kind != FactorId::Kind::kJointLimit;
    double& own = value_.min_factor_of_agent[id.agent];
    if (external) own = std::min(own, factor);
    if (id.kind == FactorId::Kind::kMovingPair) {
      double& other = value_.min_factor_of_agent[id.other];
      other = std::min(other, factor);
    }
    if (factor < value_.min_factor) {
      value_.min_factor = factor;
      value_.min_factor_separation = separation;
      min_id_ = id;
    }
    if (!(factor > 0.0)) {
      value_.contact = true;
      return false;
    }
    if (factor != 1.0) value_.log_beta += std::log(factor);  // log 1 = 0 (most factors are saturated)
    return true;
  }

  Eigen::VectorXd& scratch(int a) {
    scratch_.resize(value_.gradient_log_beta[a].size());
    return scratch_;
  }

  const NavigationScene& scene_;
  std::vector<PosedAgent>& posed_;
  Eigen::VectorXd& scratch_;
  NavigationValue& value_;
  double r0_;
  double cutoff_;
  FactorId min_id_;
};

std::string describe(const NavigationScene& scene, const FactorId& id) {
  if (id.kind == FactorId::Kind::kJointLimit) {
    const MovingAgent& agent = scene.agents[id.agent];
    const geometry::Joint& joint = agent.chain->joint_of_position(id.body);
    return agent.name + " joint " + joint.name + " – " + (id.other == 0 ? "lower limit " : "upper limit ") +
           full_precision(id.other == 0 ? joint.lower : joint.upper);
  }
  const auto body = [&](int agent, int index) { return body_labels(scene.agents[agent])[index]; };
  const std::string protected_body = body(id.agent, id.body);
  switch (id.kind) {
    case FactorId::Kind::kMovingPair:
    case FactorId::Kind::kSelfPair: return protected_body + " – " + body(id.other, id.other_body);
    case FactorId::Kind::kStatic: return protected_body + " – " + scene.obstacles[id.other].name;
    case FactorId::Kind::kRegion: return protected_body + " – region " + scene.regions[id.other].name;
    case FactorId::Kind::kBoundary: return protected_body + " – workspace boundary";
    case FactorId::Kind::kJointLimit: break;  // described above
  }
  return protected_body;
}

}  // namespace

geometry::Vec3 tracked_point(const MovingAgent& agent, const Eigen::VectorXd& q) {
  return tracked_point(agent, agent.chain->link_poses(q));
}

geometry::Vec3 tracked_point(const MovingAgent& agent, const std::vector<geometry::Pose>& X_WL) {
  // What pose_agent computes as `tracked`, without posing the bodies (the executor asks every sample).
  FERRY_CHECK(X_WL.size() == agent.chain->links().size());
  const Pose& X_WE = X_WL[agent.chain->end_effector_link()];
  return agent.carried_object >= 0 ? Vec3((X_WE * agent.X_EO).translation()) : Vec3(X_WE.translation());
}

std::vector<geometry::Ellipsoid> moving_bodies(const MovingAgent& agent, const Eigen::VectorXd& q) {
  std::vector<Ellipsoid> bodies;
  PosedAgent posed;  // in place: its bodies point into it
  pose_agent(agent, q, posed);
  for (const PosedBody& body : posed.bodies) bodies.push_back(body.ellipsoid());
  return bodies;
}

// The working memory of an evaluation, kept by a NavigationEvaluator from one evaluation to the next.
struct NavigationEvaluator::Workspace {
  std::vector<PosedAgent> posed;
  std::vector<PosedBody> region_bodies, static_bodies;
  std::vector<int> near_movers, near_statics, near_regions;
  Eigen::VectorXd scratch;
  NavigationValue value;
};

NavigationEvaluator::NavigationEvaluator(const NavigationScene& scene)
    : scene_(scene), workspace_(std::make_unique<Workspace>()) {}
NavigationEvaluator::~NavigationEvaluator() = default;

const NavigationValue& NavigationEvaluator::evaluate(const std::vector<Eigen::VectorXd>& q) {
  const NavigationScene& scene = scene_;
  FERRY_CHECK(q.size() == scene.agents.size());
  const double r0 = scene.workspace.radius;
  const double kappa = scene.options.kappa;
  Workspace& w = *workspace_;
  // Every field back to its default, keeping the vectors' memory.
  NavigationValue& value = w.value;
  {
    std::vector<Eigen::VectorXd> gradient = std::move(value.gradient), gradient_gamma = std::move(value.gradient_gamma),
                                 gradient_log_beta = std::move(value.gradient_log_beta),
                                 gradient_log_beta_external = std::move(value.gradient_log_beta_external);
    std::string min_factor_pair = std::move(value.min_factor_pair);
    std::vector<double> min_factor_of_agent = std::move(value.min_factor_of_agent);
    value = NavigationValue();
    value.gradient = std::move(gradient);
    value.gradient_gamma = std::move(gradient_gamma);
    value.gradient_log_beta = std::move(gradient_log_beta);
    value.gradient_log_beta_external = std::move(gradient_log_beta_external);
    min_factor_pair.clear();
    value.min_factor_pair = std::move(min_factor_pair);
    value.min_factor_of_agent = std::move(min_factor_of_agent);
  }

  std::vector<PosedAgent>& posed = w.posed;
  posed.resize(scene.agents.size());
  for (size_t a = 0; a < scene.agents.size(); ++a) pose_agent(scene.agents[a], q[a], posed[a]);
  std::vector<PosedBody>& region_bodies = w.region_bodies;
  std::vector<PosedBody>& static_bodies = w.static_bodies;
  region_bodies.clear();
  for (const scenario::Region& region : scene.regions) {
    region_bodies.push_back(ball_body(region.ball));
  }
  static const Pose kWorld = Pose::Identity();  // static bodies are given in the world frame
  static_bodies.resize(scene.obstacles.size());
  for (size_t k = 0; k < scene.obstacles.size(); ++k) pose_body(scene.obstacles[k].ellipsoid, kWorld, -1, -1, static_bodies[k]);

  // β_obs · Π δ^i: every protected body of every moving agent against its obstacles (Sec. 4.1), and
  // every moving agent's joint-limit factors.
  FactorSum factors(scene, posed, value, w.scratch);
  for (int a = 0; a < static_cast<int>(scene.agents.size()); ++a) {
    const MovingAgent& agent = scene.agents[a];
    // Which other movers, static bodies and regions can be within the cutoff of agent a at all.
    std::vector<int>& near_movers = w.near_movers;
    std::vector<int>& near_statics = w.near_statics;
    std::vector<int>& near_regions = w.near_regions;
    near_movers.clear();
    near_statics.clear();
    near_regions.clear();
    for (int b = a + 1; b < static_cast<int>(scene.agents.size()); ++b) {  // other movers, each pair once
      if (!factors.far_apart(a, posed[b].bound_center, posed[b].bound_radius)) near_movers.push_back(b);
    }
    for (int k = 0; k < static_cast<int>(static_bodies.size()); ++k) {
      if (!factors.far_apart(a, static_bodies[k].center, static_bodies[k].radius)) near_statics.push_back(k);
    }
    for (int region : agent.avoided_regions) {
      if (!factors.far_apart(a, region_bodies[region].center, region_bodies[region].radius)) {
        near_regions.push_back(region);
      }
    }
    const bool clear_of_boundary = factors.clear_of_boundary(a);
    for (int i = 0; i < static_cast<int>(posed[a].bodies.size()); ++i) {
      for (int b : near_movers) {
        if (factors.body_far_apart(a, i, posed[b].bound_center, posed[b].bound_radius)) continue;
        for (int j = 0; j < static_cast<int>(posed[b].bodies.size()); ++j) {
          if (grasp_fixes_pair(agent, i, scene.agents[b], j)) continue;  // a cooperative group's rigid grasp
          factors.add_moving_pair(a, i, b, j, FactorId::Kind::kMovingPair);
        }
      }
      for (int k : near_statics) factors.add_fixed_pair(a, i, static_bodies[k], FactorId::Kind::kStatic, k);
      for (int region : near_regions) {
        factors.add_fixed_pair(a, i, region_bodies[region], FactorId::Kind::kRegion, region);
      }
      if (clear_of_boundary) {
        factors.add_clear_boundary();
      } else {
        factors.add_boundary(a, i);
      }
    }
    for (const auto& [i, j] : agent.self_pairs) factors.add_moving_pair(a, i, a, j, FactorId::Kind::kSelfPair);
    factors.add_joint_limits(a);
  }
  // Naming the pair costs string work: done for contacts, or on request (and only when some factor is
  // below 1: with every factor saturated there is no smallest one to name).
  if (value.contact || (scene.options.name_smallest_factor && value.min_factor < 1.0)) {
    value.min_factor_pair = describe(scene, factors.min_factor());
  }

  // γ: Σ over moving agents of |p − p_goal|²/r_0² plus the joint-space term, divided by gamma_scale.
  double gamma = 0.0;
  value.gradient_gamma.resize(scene.agents.size());
  for (size_t a = 0; a < scene.agents.size(); ++a) {
    const MovingAgent& agent = scene.agents[a];
    const Vec3 error = posed[a].tracked - agent.goal_point_W;
    Eigen::VectorXd& grad = value.gradient_gamma[a];
    const Vec3 metric_error = agent.goal_metric ? Vec3(*agent.goal_metric * error) : error;  // M e (M symmetric)
    // J_vᵀ M e of the tracked point, without forming its Jacobian (this runs for every mover every step).
    agent.chain->linear_jacobian_transpose_times(posed[a].X_WL, agent.chain->end_effector_link(), posed[a].tracked,
                                                 metric_error, grad);
    grad *= 2.0;
    grad /= r0 * r0;
    gamma += (agent.goal_metric ? error.dot(metric_error) : error.squaredNorm()) / (r0 * r0);
    for (int j = 0; j < agent.chain->num_positions(); ++j) {
      const double scale = coordinate_scale(*posed[a].joint_of_q[j], r0);
      const double dq = (q[a][j] - agent.q_goal[j]) / scale;
      gamma += scene.options.joint_goal_weight * dq * dq;
      grad[j] += 2.0 * scene.options.joint_goal_weight * dq / scale;
    }
    grad /= scene.options.gamma_scale;
  }
  gamma /= scene.options.gamma_scale;
  value.gamma = gamma;

  value.gradient.resize(scene.agents.size());
  for (size_t a = 0; a < scene.agents.size(); ++a) value.gradient[a].setZero(scene.agents[a].chain->num_positions());
  if (value.contact) {
    value.phi = 1.0;
    value.one_minus_phi = 0.0;
    value.log_phi = 0.0;
    return value;
  }
  if (gamma <= 0.0) {  // exactly at the goal: φ = 0, ∇φ = 0
    value.phi = 0.0;
    value.one_minus_phi = 1.0;
    value.log_phi = -std::numeric_limits<double>::infinity();
    return value;
  }
  // log φ = ℓ_γ − L/κ with L = log(γ^κ + β) by a stable log-sum-exp; ∇φ = exp(ℓ_β − (1+1/κ)L)·d(q),
  // d = ∇γ − (γ/κ) Σ ∇β_j/β_j (docs/math.md §1.3–§1.4).
  const double log_gamma = std::log(gamma);
  const double a_term = kappa * log_gamma;
  const double m = std::max(a_term, value.log_beta);
  const double L = m + std::log(std::exp(a_term - m) + std::exp(value.log_beta - m));
  value.log_phi = log_gamma - L / kappa;
  value.phi = std::exp(value.log_phi);
  value.one_minus_phi = -std::expm1(value.log_phi);
  const double scale = std::exp(value.log_beta - (1.0 + 1.0 / kappa) * L);
  for (size_t a = 0; a < scene.agents.size(); ++a) {
    value.gradient[a] = scale * (value.gradient_gamma[a] - (gamma / kappa) * value.gradient_log_beta[a]);
  }
  return value;
}

const std::vector<geometry::Pose>& NavigationEvaluator::link_poses(int a) const {
  FERRY_CHECK(a >= 0 && a < static_cast<int>(workspace_->posed.size()));
  return workspace_->posed[a].X_WL;
}

NavigationValue evaluate_navigation(const NavigationScene& scene, const std::vector<Eigen::VectorXd>& q) {
  return NavigationEvaluator(scene).evaluate(q);
}

namespace {

// Rigid groups: links joined by fixed joints move together. Per link, the representative of its group.
std::vector<int> rigid_groups(const geometry::KinematicChain& chain) {
  const int num_links = static_cast<int>(chain.links().size());
  std::vector<int> group(num_links);
  for (int l = 0; l < num_links; ++l) group[l] = l;
  const auto root_of = [&](int l) {
    while (group[l] != l) l = group[l];
    return l;
  };
  for (const geometry::Joint& joint : chain.joints()) {
    if (joint.type == geometry::JointType::kFixed) group[root_of(joint.child_link)] = root_of(joint.parent_link);
  }
  for (int l = 0; l < num_links; ++l) group[l] = root_of(l);
  return group;
}

}  // namespace

std::vector<bool> rigid_with_end_effector(const geometry::KinematicChain& chain) {
  return scenario::links_rigid_with_end_effector(chain);  // the loader's rule, one definition
}

std::vector<std::pair<int, int>> self_collision_pairs(const geometry::KinematicChain& chain, int carried_count) {
  const std::vector<int> group = rigid_groups(chain);
  const auto root_of = [&](int l) { return group[l]; };
  std::set<std::pair<int, int>> adjacent;  // groups joined by one movable joint
  for (const geometry::Joint& joint : chain.joints()) {
    if (joint.type == geometry::JointType::kFixed) continue;
    const int g1 = root_of(joint.parent_link);
    const int g2 = root_of(joint.child_link);
    adjacent.insert({std::min(g1, g2), std::max(g1, g2)});
  }
  const std::vector<geometry::EllipsoidId> ids = chain.ellipsoid_ids();
  std::vector<std::pair<int, int>> pairs;
  for (size_t i = 0; i < ids.size(); ++i) {
    for (size_t j = i + 1; j < ids.size(); ++j) {
      const int g1 = root_of(ids[i].link);
      const int g2 = root_of(ids[j].link);
      if (g1 == g2 || adjacent.count({std::min(g1, g2), std::max(g1, g2)})) continue;
      pairs.push_back({static_cast<int>(i), static_cast<int>(j)});
    }
  }
  // A held object touches only the end-effector's rigid group; it must avoid the rest of its carrier.
  const std::vector<bool> rigid = rigid_with_end_effector(chain);
  for (int c = 0; c < carried_count; ++c) {
    for (size_t i = 0; i < ids.size(); ++i) {
      if (!rigid[ids[i].link]) pairs.push_back({static_cast<int>(i), static_cast<int>(ids.size()) + c});
    }
  }
  return pairs;
}

NavigationScene build_navigation_scene(const scenario::Scenario& scenario, const scenario::DiscreteState& state,
                                       const scenario::Round& round, const std::vector<Eigen::VectorXd>& q,
                                       const std::vector<geometry::Pose>& object_poses,
                                       const NavigationOptions& options) {
  FERRY_CHECK(q.size() == scenario.agents.size());
  FERRY_CHECK(object_poses.size() == scenario.objects.size());
  FERRY_CHECK(round.size() == scenario.agents.size());
  NavigationScene scene;
  scene.workspace = scenario.workspace;
  scene.regions = scenario.regions;
  scene.options = options;

  const auto object_ellipsoids_O = [&](int j) {
    const geometry::KinematicChain& chain = *scenario.objects[j].chain;
    return chain.posed_ellipsoids(chain.link_poses(Eigen::VectorXd::Zero(chain.num_positions())));
  };
  // Objects that belong to someone's action or body this round are not free obstacles.
  std::vector<bool> object_taken(scenario.objects.size(), false);
  for (const scenario::Action& action : round) {
    if (action.object >= 0) object_taken[action.object] = true;
  }

  const std::vector<TransportedGroup> groups = cooperative_transports(scenario, round);
  for (const scenario::Action& action : round) {
    const scenario::Agent& agent = scenario.agents[action.agent];
    const auto group = std::find_if(groups.begin(), groups.end(), [&](const TransportedGroup& g) {
      return std::find(g.holders.begin(), g.holders.end(), action.agent) != g.holders.end();
    });
    if (group != groups.end()) {  // a holder of a cooperative transport: the group enters once, at its first holder
      if (group->holders.front() == action.agent) {
        add_cooperative_group(scene, scenario, group->holders, group->object, object_poses[group->object], group->from,
                              group->to, q, static_cast<int>(group - groups.begin()));
      }
    } else if (action.type == scenario::ActionType::kGoto || action.type == scenario::ActionType::kTransport) {
      MovingAgent moving;
      moving.agent = action.agent;
      moving.name = agent.name;
      moving.chain = agent.chain.get();
      moving.start_region = action.from;
      moving.goal_region = action.to;
      const scenario::Region& goal = scenario.regions.at(action.to);
      if (action.type == scenario::ActionType::kTransport) {
        moving.carried_object = action.object;
        moving.carried_name = scenario.objects[action.object].name;
        moving.carried_ellipsoids_O = object_ellipsoids_O(action.object);
        moving.X_EO = scenario.grasp_transform[action.agent][action.object];
        moving.q_goal = agent.carrying_configuration(goal);
      } else {
        moving.q_goal = agent.parking_configuration(goal);
      }
      require_input(moving.q_goal.size() == moving.chain->num_positions(),
                    scenario.source.string() + ": agent " + agent.name + " has no goal configuration in region " +
                        goal.name);
      moving.goal_point_W = tracked_point(moving, moving.q_goal);
      for (int k = 0; k < static_cast<int>(scenario.regions.size()); ++k) {
        if (k != action.from && k != action.to) moving.avoided_regions.push_back(k);
      }
      moving.self_pairs = self_collision_pairs(*moving.chain, static_cast<int>(moving.carried_ellipsoids_O.size()));
      scene.agents.push_back(std::move(moving));
    } else if (action.type == scenario::ActionType::kIdle) {
      // An idle agent is a static obstacle, together with whatever it holds (docs/math.md §6.4.2).
      const geometry::KinematicChain& chain = *agent.chain;
      const std::vector<Ellipsoid> ellipsoids = chain.posed_ellipsoids(chain.link_poses(q[action.agent]));
      const std::vector<geometry::EllipsoidId> ids = chain.ellipsoid_ids();
      for (size_t k = 0; k < ellipsoids.size(); ++k) {
        scene.obstacles.push_back(
            {agent.name + "/" + chain.links()[ids[k].link].name + "#" + std::to_string(ids[k].index), ellipsoids[k]});
      }
      const int held = state.grasp[action.agent];
      if (held >= 0 && !object_taken[held]) {  // a cooperative object once, with its first idle holder
        object_taken[held] = true;
        const std::vector<Ellipsoid> object_O = object_ellipsoids_O(held);
        for (size_t k = 0; k < object_O.size(); ++k) {
          scene.obstacles.push_back({scenario.objects[held].name + "#" + std::to_string(k),
                                     object_O[k].transformed(object_poses[held])});
        }
      }
    }
    // Grasping and releasing agents stay inside their regions, which are obstacles (Sec. 4.1).
  }
  for (size_t j = 0; j < scenario.objects.size(); ++j) {
    if (object_taken[j]) continue;
    bool held_by_someone = false;
    for (int g : state.grasp) held_by_someone = held_by_someone || g == static_cast<int>(j);
    if (held_by_someone) continue;
    const std::vector<Ellipsoid> object_O = object_ellipsoids_O(static_cast<int>(j));
    for (size_t k = 0; k < object_O.size(); ++k) {
      scene.obstacles.push_back({scenario.objects[j].name + "#" + std::to_string(k),
                                 object_O[k].transformed(object_poses[j])});
    }
  }
  return scene;
}

void normalize_gamma_at(NavigationScene& scene, const std::vector<Eigen::VectorXd>& q) {
  FERRY_CHECK(scene.options.plateau_floor > 0);
  scene.options.gamma_scale = 1.0;
  const NavigationValue value = evaluate_navigation(scene, q);
  if (!(value.gamma > 0)) return;
  scene.options.gamma_scale = value.gamma;
  // At γ = 1 the plateau ratio β/γ^κ is β itself. Below the floor, γ is scaled down further, to
  // (β/ρ)^{1/κ}: β scaled by the same constant, so φ keeps its NF property, and φ < 1 as before.
  const double log_floor = std::log(scene.options.plateau_floor);
  if (!value.contact && value.log_beta < log_floor) {
    scene.options.gamma_scale *= std::exp((log_floor - value.log_beta) / scene.options.kappa);
  }
}

geometry::Mat3 escape_goal_metric(const geometry::Vec3& heading_W, double anisotropy) {
  FERRY_CHECK(anisotropy > 0 && anisotropy < 1);
  Vec3 heading(heading_W.x(), heading_W.y(), 0.0);
  FERRY_CHECK(heading.norm() > 0);
  heading.normalize();
  const Vec3 left = Eigen::AngleAxisd(M_PI / 4, Vec3::UnitZ()) * heading;
  const Vec3 right = Eigen::AngleAxisd(-M_PI / 4, Vec3::UnitZ()) * heading;
  return left * left.transpose() + anisotropy * right * right.transpose() + Vec3::UnitZ() * Vec3::UnitZ().transpose();
}

std::vector<Eigen::VectorXd> moving_configurations(const NavigationScene& scene,
                                                   const std::vector<Eigen::VectorXd>& q_all) {
  std::vector<Eigen::VectorXd> q;
  for (const MovingAgent& agent : scene.agents) q.push_back(q_all[agent.agent]);
  return q;
}

}  // namespace ferry::navfn
