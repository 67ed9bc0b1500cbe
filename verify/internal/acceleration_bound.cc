#include "verify/internal/acceleration_bound.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <sstream>

#include "common/errors.h"

namespace ferry::verify::internal {

namespace {

using Type = UrdfJoint::Type;

// A body that contributes to B: a link or an attached inertia, on `link`.
struct Body {
  int link;
  double mass;
  Eigen::Vector3d p_LCm;
  double inertia_norm;  // ‖I_Cm‖₂ (kg·m²)
};

// Joints (movable or not) from the root down to `link`, root first.
std::vector<int> path_to(const UrdfModel& model, int link) {
  std::vector<int> path;
  for (int j = model.links()[link].parent_joint; j >= 0; j = model.links()[model.joints()[j].parent_link].parent_joint)
    path.insert(path.begin(), j);
  return path;
}

// Grid points over the shape coordinates (B⁻¹ evaluations, once per agent and held object).
constexpr int kGridBudget = 16384;

double max_abs_position(const UrdfJoint& joint) { return std::max(std::abs(joint.lower), std::abs(joint.upper)); }

// Column bounds of the Jacobian of any point of `link` within `reach` of its frame origin, over every
// configuration inside the joint limits: |J_v col j| ≤ lever[j] (revolute j: the distance from its axis
// to the point, at most `reach` plus the lengths along the chain below it; prismatic: 1) and
// |J_ω col j| ≤ angular[j] (1 for revolute j, 0 otherwise); depth[j] is joint j's position on the path
// from the root (root first; −1 for a coordinate not above the link, whose columns are 0).
struct ColumnBounds {
  Eigen::VectorXd lever, angular;
  Eigen::VectorXi depth;
};

ColumnBounds column_bounds(const UrdfModel& model, int link, double reach) {
  const int n = model.num_positions();
  ColumnBounds c{Eigen::VectorXd::Zero(n), Eigen::VectorXd::Zero(n), Eigen::VectorXi::Constant(n, -1)};
  const std::vector<int> path = path_to(model, link);
  for (std::size_t a = 0; a < path.size(); ++a) {
    const UrdfJoint& joint = model.joints()[path[a]];
    if (joint.q_index < 0) continue;
    c.depth[joint.q_index] = static_cast<int>(a);
    if (joint.type == Type::kPrismatic) {
      c.lever[joint.q_index] = 1.0;
      continue;
    }
    double length = reach;
    for (std::size_t b = a + 1; b < path.size(); ++b) {
      const UrdfJoint& below = model.joints()[path[b]];
      length += below.X_PJ.translation().norm();
      if (below.type == Type::kPrismatic) length += max_abs_position(below);
    }
    c.lever[joint.q_index] = length;
    c.angular[joint.q_index] = 1.0;
  }
  return c;
}

}  // namespace

AccelerationBound::AccelerationBound(const UrdfModel& model, const std::vector<AttachedInertia>& attached,
                                     const Eigen::VectorXd& effort, const Eigen::Vector3d& gravity,
                                     const std::vector<BoundedWrench>& wrenches)
    : n_(model.num_positions()), effort_(effort), wrench_bound_(Eigen::VectorXd::Zero(n_)) {
  FERRY_CHECK(effort.size() == n_);
  // |(J(p)ᵀ w)_k| ≤ |J_v col k| |f| + |J_ω col k| |m| for a wrench w = [f; m] at p.
  for (const BoundedWrench& w : wrenches) {
    const ColumnBounds columns = column_bounds(model, w.link, w.reach);
    for (int k = 0; k < n_; ++k) {
      if (columns.depth[k] < 0) continue;
      const double term = columns.lever[k] * w.force + columns.angular[k] * w.moment;
      wrench_bound_[k] += std::isnan(term) ? INFINITY : term;  // ∞ · 0 where a bound is unknown
    }
  }
  std::vector<Body> bodies;
  for (std::size_t l = 0; l < model.links().size(); ++l) {
    const UrdfLink& link = model.links()[l];
    bodies.push_back({static_cast<int>(l), link.mass, link.p_LCm, link.I_Cm_L.operatorNorm()});
  }
  for (const AttachedInertia& a : attached) bodies.push_back({a.link, a.mass, a.p_LCm, a.I_Cm_L.operatorNorm()});

  // A coordinate is a shape coordinate when B depends on it: every revolute one, and a prismatic one
  // below a revolute joint. A prismatic joint with no revolute joint above it translates its whole
  // subtree rigidly, which changes no Jacobian column.
  std::vector<char> below_revolute(n_, 0);
  for (const UrdfJoint& joint : model.joints()) {
    if (joint.q_index < 0) continue;
    for (int p = model.links()[joint.parent_link].parent_joint; p >= 0;
         p = model.links()[model.joints()[p].parent_link].parent_joint)
      if (model.joints()[p].type == Type::kRevolute) below_revolute[joint.q_index] = 1;
    if (joint.type == Type::kRevolute || below_revolute[joint.q_index]) shape_.push_back(joint.q_index);
  }

  // Per body: column bounds of its CoM Jacobian (column_bounds). From them the Lipschitz bound of B
  // and the gravity bound.
  lipschitz_ = Eigen::VectorXd::Zero(n_);
  gravity_bound_ = Eigen::VectorXd::Zero(n_);
  std::vector<Pose> X_WL0;
  model.link_poses(Eigen::VectorXd::Zero(n_), X_WL0);
  for (const Body& body : bodies) {
    if (body.mass == 0 && body.inertia_norm == 0) continue;
    const ColumnBounds columns = column_bounds(model, body.link, body.p_LCm.norm());
    const Eigen::VectorXd& lever = columns.lever;
    const Eigen::VectorXd& angular = columns.angular;
    const Eigen::VectorXi& depth = columns.depth;
    const double Jv = lever.norm(), Jw = angular.norm();
    for (int r : shape_) {
      if (depth[r] < 0) continue;  // joint r is not above this body
      const bool revolute = model.joint_of_position(r).type == Type::kRevolute;
      // ∂/∂q_r of each column j above the body. Revolute r rotates what lies below it: the lever arm
      // of r itself and of every joint below it, the lever arms of revolute joints above it (their
      // arm reaches past r), and the axes below it: |∂ J_v col j| ≤ max(ℓ_r, ℓ_j), |∂ J_ω col j| ≤ 1.
      // The axes of joints above r do not move. Prismatic r moves only the lever arms of the revolute
      // joints above it, |∂ J_v col j| ≤ 1.
      Eigen::VectorXd dv = Eigen::VectorXd::Zero(n_), dw = Eigen::VectorXd::Zero(n_);
      for (int j = 0; j < n_; ++j) {
        if (depth[j] < 0) continue;
        const bool below = depth[j] > depth[r], above = depth[j] < depth[r];
        if (revolute) {
          if (j == r || below) dv[j] = std::max(lever[r], lever[j]);
          if (above && angular[j] > 0) dv[j] = lever[r];
          if (below) dw[j] = angular[j];
        } else if (above && angular[j] > 0) {
          dv[j] = 1.0;
        }
      }
      // B_b = m J_vᵀJ_v + J_ωᵀ R I Rᵀ J_ω; ∂(R I Rᵀ)/∂q_r = [a]× RIRᵀ − RIRᵀ [a]× for revolute r.
      lipschitz_[r] += 2 * body.mass * Jv * dv.norm() + 2 * body.inertia_norm * Jw * dw.norm() +
                       (revolute ? 2 * body.inertia_norm * Jw * Jw : 0.0);
    }
    // |g_k| = |Σ_b m_b (J_v col k)·g| ≤ Σ_b m_b ℓ_k |g|; a prismatic coordinate with no revolute joint
    // above has a constant axis, so its term is exactly m_b |axis·g|.
    for (int k = 0; k < n_; ++k) {
      if (lever[k] == 0) continue;
      const UrdfJoint& joint = model.joint_of_position(k);
      if (joint.type == Type::kPrismatic && !below_revolute[k]) {
        const Eigen::Vector3d axis_W = X_WL0[joint.child_link].linear() * joint.axis_J;
        gravity_bound_[k] += body.mass * std::abs(axis_W.dot(gravity));
      } else {
        gravity_bound_[k] += body.mass * lever[k] * gravity.norm();
      }
    }
  }

  // sup |(B⁻¹)_jk| over the joint-limit box: on a grid over the shape coordinates, each point covering
  // the cell of half-widths δ_r/2 around it. There ‖ΔB‖₂ = ‖B − B_g‖₂ ≤ ρ = Σ_r L_r δ_r/2, and
  // B⁻¹ − B_g⁻¹ = −B_g⁻¹ ΔB B⁻¹ gives |(B⁻¹ − B_g⁻¹)_jk| ≤ |B_g⁻¹e_j| ρ |B⁻¹e_k| with
  // |B⁻¹e_k| ≤ |B_g⁻¹e_k| / (1 − ‖B_g⁻¹‖₂ ρ) when ‖B_g⁻¹‖₂ ρ < 1.
  inverse_bound_ = Eigen::MatrixXd::Zero(n_, n_);
  const int dims = static_cast<int>(shape_.size());
  const int per_dim = dims == 0 ? 1 : std::max(2, static_cast<int>(std::floor(std::pow(static_cast<double>(kGridBudget), 1.0 / dims))));
  Eigen::VectorXd low(dims), step(dims);
  double rho = 0;
  for (int d = 0; d < dims; ++d) {
    const UrdfJoint& joint = model.joint_of_position(shape_[d]);
    double lo = joint.lower, hi = joint.upper;
    if (joint.type == Type::kRevolute && (!std::isfinite(lo) || !std::isfinite(hi) || hi - lo > 2 * M_PI))
      lo = -M_PI, hi = M_PI;  // B is 2π-periodic in a revolute angle
    if (!std::isfinite(lo) || !std::isfinite(hi)) {
      inverse_bound_.setConstant(INFINITY);
      return;
    }
    low[d] = lo;
    step[d] = (hi - lo) / (per_dim - 1);
    rho += lipschitz_[shape_[d]] * step[d] / 2;
  }
  grid_points_ = 1;
  for (int d = 0; d < dims; ++d) grid_points_ *= per_dim;
  Eigen::VectorXd q = Eigen::VectorXd::Zero(n_);
  for (int g = 0; g < grid_points_; ++g) {
    for (int d = 0, rest = g; d < dims; ++d, rest /= per_dim) q[shape_[d]] = low[d] + step[d] * (rest % per_dim);
    const Eigen::MatrixXd B = model.mass_matrix(q, attached);
    const double lambda_min = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(B, Eigen::EigenvaluesOnly).eigenvalues()[0];
    const double inverse_norm = 1.0 / lambda_min;
    if (!(lambda_min > 0) || inverse_norm * rho >= 1) {
      inverse_bound_.setConstant(INFINITY);
      return;
    }
    const Eigen::MatrixXd inverse = B.inverse();
    const Eigen::VectorXd column_norms = inverse.colwise().norm().transpose();
    const Eigen::MatrixXd spread = column_norms * column_norms.transpose() * (rho / (1 - inverse_norm * rho));
    inverse_bound_ = inverse_bound_.cwiseMax((inverse.array().abs() + spread.array()).matrix());
  }
}

Eigen::VectorXd AccelerationBound::bound(const Eigen::VectorXd& speed) const {
  FERRY_CHECK(speed.size() == n_);
  // Per coordinate, (C q̇)_k = Σ_r q̇_r (∂_r B q̇)_k − ½ q̇ᵀ ∂_k B q̇, and |(∂_r B q̇)_k| ≤ L_r |q̇|.
  const double v = speed.norm();
  const Eigen::VectorXd force = effort_ + gravity_bound_ + wrench_bound_ +
                                (Eigen::VectorXd::Constant(n_, v * speed.dot(lipschitz_)) + 0.5 * v * v * lipschitz_);
  Eigen::VectorXd a(n_);
  for (int j = 0; j < n_; ++j) {
    a[j] = 0;
    for (int k = 0; k < n_; ++k) a[j] += inverse_bound_(j, k) * force[k];
    if (!std::isfinite(a[j])) a[j] = INFINITY;
  }
  return a;
}

std::string AccelerationBound::basis() const {
  std::ostringstream out;
  out << "efforts [";
  for (int k = 0; k < n_; ++k) out << (k ? ", " : "") << effort_[k];
  out << "], gravity terms <= [";
  for (int k = 0; k < n_; ++k) out << (k ? ", " : "") << gravity_bound_[k];
  out << "], |dB/dq| <= [";
  for (int k = 0; k < n_; ++k) out << (k ? ", " : "") << lipschitz_[k];
  if (wrench_bound_.any()) {
    out << "], external wrench terms <= [";
    for (int k = 0; k < n_; ++k) out << (k ? ", " : "") << wrench_bound_[k];
  }
  out << "], B^-1 bounded on " << grid_points_ << " grid points over the joint limits";
  return out.str();
}

}  // namespace ferry::verify::internal
