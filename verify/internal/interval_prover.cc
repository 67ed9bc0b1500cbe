#include "verify/internal/interval_prover.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

namespace ferry::verify::internal {

using geometry::Pose;

// A free object whose recorded pose changes by at most this (m, and in each rotation-matrix entry)
// between two samples is at rest: the rounding of a pose computed by two different routes (a release
// writes the end-effector pose times the grasp transform), not a motion.
constexpr double kRestTolerance = 1e-9;

IntervalProver::IntervalProver(const scenario::Scenario& scenario, const BodyModel& model,
                               const ItemEvaluator& evaluator, double min_subinterval, int max_depth)
    : scenario_(scenario),
      model_(model),
      evaluator_(evaluator),
      min_subinterval_(min_subinterval),
      max_depth_(max_depth),
      carrier_(scenario.objects.size(), -1),
      grasper_(scenario.objects.size(), -1),
      X_EO_(scenario.objects.size(), Pose::Identity()),
      carried_levers_(model.num_elements()),
      scratch_(model.num_elements()) {}

const IntervalProver::Untrusted& IntervalProver::begin_interval(const scenario::TrajectorySample& s0,
                                                                const scenario::TrajectorySample& s1,
                                                                const std::vector<PosedEllipsoid>& E0,
                                                                const std::vector<Eigen::VectorXd>& acceleration) {
  s0_ = &s0;
  s1_ = &s1;
  h_ = s1.t - s0.t;
  untrusted_ = Untrusted{};
  agent_untrusted_.assign(scenario_.agents.size(), 0);
  object_moving_.assign(scenario_.objects.size(), 0);
  omega_.resize(scenario_.agents.size());
  for (std::size_t i = 0; i < scenario_.agents.size(); ++i) {
    const Eigen::Index n = s0.q[i].size();
    omega_[i].resize(n);
    for (Eigen::Index j = 0; j < n; ++j) {
      const double v0 = std::abs(s0.qd[i][j]), v1 = std::abs(s1.qd[i][j]);
      const double a = acceleration[i][j];
      // Some instant of the interval has |q̈| ≥ |Δq̇|/h (mean value theorem): above the bound, the data
      // contradict it and nothing between these samples can be proven for this agent.
      const double mean_acceleration = std::abs(s1.qd[i][j] - s0.qd[i][j]) / h_;
      if (!(mean_acceleration <= a) || !std::isfinite(a)) {
        agent_untrusted_[i] = 1;
        untrusted_.agents.push_back({static_cast<int>(i), static_cast<int>(j), mean_acceleration, a});
      }
      // |q̇(t)| ≤ min(v0 + a τ, v1 + a (h − τ)) ≤ (v0 + v1 + a h)/2; and the mean value theorem
      // needs some |q̇| ≥ |Δq|/h.
      omega_[i][j] = std::max(0.5 * (v0 + v1 + a * h_), std::abs(s1.q[i][j] - s0.q[i][j]) / h_);
    }
  }
  for (std::size_t j = 0; j < scenario_.objects.size(); ++j) {
    // Rigid with its carrier only when the same agent holds it at both samples; otherwise (free, or a
    // grasp or release in between) it is proven only where it did not move.
    int c0 = -1, c1 = -1;
    for (std::size_t i = 0; i < s0.grasp.size(); ++i) {
      if (s0.grasp[i] == static_cast<int>(j)) c0 = static_cast<int>(i);
      if (s1.grasp[i] == static_cast<int>(j)) c1 = static_cast<int>(i);
    }
    carrier_[j] = c0 == c1 ? c0 : -1;
    grasper_[j] = c0 < 0 && c1 >= 0 ? c1 : -1;
    const Pose& X0 = s0.object_pose[j];
    const Pose& X1 = s1.object_pose[j];
    if (carrier_[j] >= 0 || grasper_[j] >= 0) {
      // Levers from the grasp held from s0 on, or (grasped in between) from the one it has at s1.
      const int agent = carrier_[j] >= 0 ? carrier_[j] : grasper_[j];
      const Pose& X_WO = carrier_[j] >= 0 ? X0 : X1;
      const Pose X_WE = model_.end_effector_pose(agent, carrier_[j] >= 0 ? s0.q[agent] : s1.q[agent]);
      X_EO_[j] = X_WE.inverse() * X_WO;
      for (int e = model_.object_first(static_cast<int>(j)); e < model_.object_last(static_cast<int>(j)); ++e) {
        const geometry::Vec3 centre_W = X_WO * (X0.inverse() * E0[e].center);
        const double reach = (X_WE.inverse() * centre_W).norm() + model_.elements()[e].bound_radius;
        carried_levers_[e] = model_.carried_levers(agent, reach);
      }
    } else if ((X0.matrix() - X1.matrix()).cwiseAbs().maxCoeff() > kRestTolerance) {
      object_moving_[j] = 1;
      untrusted_.moving_free_objects.push_back(static_cast<int>(j));
    }
  }
  speed_.resize(model_.num_elements());
  for (int e = 0; e < model_.num_elements(); ++e) speed_[e] = speed_bound(e);
  // An object grasped in between cannot have moved farther than its grasper allows: a larger recorded
  // displacement contradicts the model, and the object is not proven (like a free object that moved).
  for (std::size_t j = 0; j < scenario_.objects.size(); ++j) {
    if (grasper_[j] < 0) continue;
    const int first = model_.object_first(static_cast<int>(j)), last = model_.object_last(static_cast<int>(j));
    bool consistent = true;
    for (int e = first; e < last; ++e) {
      const double moved = (s1.object_pose[j] * (s0.object_pose[j].inverse() * E0[e].center) - E0[e].center).norm();
      consistent = consistent && moved <= speed_[e] * h_ + kRestTolerance;
    }
    if (consistent) continue;
    grasper_[j] = -1;
    object_moving_[j] = 1;
    untrusted_.moving_free_objects.push_back(static_cast<int>(j));
    for (int e = first; e < last; ++e) speed_[e] = INFINITY;
  }
  return untrusted_;
}

bool IntervalProver::agent_bounded(int agent) const { return !agent_untrusted_[agent]; }

double IntervalProver::deviation_from_interpolation(int agent, int j, double tau) const {
  // The true q_j(τ) lies in [q0 − ωτ, q0 + ωτ] ∩ [q1 − ω(h−τ), q1 + ω(h−τ)]; its largest distance
  // from the interpolation q0 + Δ τ/h, on either side s = ±1.
  const double w = omega_[agent][j];
  const double slope = (s1_->q[agent][j] - s0_->q[agent][j]) / h_;
  double worst = 0;
  for (double s : {1.0, -1.0}) worst = std::max(worst, std::min(tau * (w - s * slope), (h_ - tau) * (w + s * slope)));
  return worst;
}

double IntervalProver::speed_bound(int e) const {
  const Element& element = model_.elements()[e];
  // An object grasped in between rests until the grasp, then moves with its grasper: its points are
  // never faster than if it had been held all along.
  const int held_by = element.agent < 0 ? carrier_[element.object] : -1;
  const int agent = element.agent >= 0 ? element.agent : held_by >= 0 ? held_by : grasper_[element.object];
  if (agent < 0) return object_moving_[element.object] ? INFINITY : 0.0;  // a free object at rest
  if (!agent_bounded(agent)) return INFINITY;
  const std::vector<LeverTerm>& levers = element.agent >= 0 ? element.levers : carried_levers_[e];
  // Speed = displacement over unit time with every coordinate moving at its bound ω; prismatic joints
  // below a revolute one may extend by ω h over the interval.
  Eigen::VectorXd anchor = s0_->q[agent].cwiseAbs() + omega_[agent] * h_;
  return element_displacement_bound(levers, anchor, omega_[agent]);
}

double IntervalProver::radius(int e, double a, double b) const {
  const Element& element = model_.elements()[e];
  const int agent = element.agent >= 0 ? element.agent : carrier_[element.object];
  const double half = 0.5 * (b - a);
  if (agent < 0) {
    if (element.agent < 0 && grasper_[element.object] >= 0) {
      // Grasped in between: at τ it is within speed·τ of its pose at s0 and speed·(h − τ) of its pose
      // at s1 (interpolated_object_pose anchors the piece at the nearer sample).
      return speed_[e] * std::min(b, h_ - a);
    }
    return object_moving_[element.object] ? INFINITY : 0.0;
  }
  const double m = 0.5 * (a + b);
  Eigen::VectorXd deviation(omega_[agent].size());
  for (Eigen::Index j = 0; j < deviation.size(); ++j)
    deviation[j] = omega_[agent][j] * half + deviation_from_interpolation(agent, static_cast<int>(j), m);
  const std::vector<LeverTerm>& levers = element.agent >= 0 ? element.levers : carried_levers_[e];
  return element_displacement_bound(levers, interpolated_q(agent, m), deviation);
}

Eigen::VectorXd IntervalProver::interpolated_q(int agent, double tau) const {
  return s0_->q[agent] + (tau / h_) * (s1_->q[agent] - s0_->q[agent]);
}

Pose IntervalProver::interpolated_object_pose(int object, double tau) const {
  if (carrier_[object] >= 0)
    return model_.end_effector_pose(carrier_[object], interpolated_q(carrier_[object], tau)) * X_EO_[object];
  if (grasper_[object] >= 0) return tau <= 0.5 * h_ ? s0_->object_pose[object] : s1_->object_pose[object];
  return s0_->object_pose[object];  // a free object is only judged where it rests
}

void IntervalProver::pose_at(const Item& item, double tau) {
  for (int e : {item.a, item.b}) {
    if (e < 0) continue;
    const Element& element = model_.elements()[e];
    if (element.agent >= 0)
      model_.pose_agent(element.agent, interpolated_q(element.agent, tau), scratch_);
    else
      model_.pose_object(element.object, interpolated_object_pose(element.object, tau), scratch_);
  }
}

bool IntervalProver::covered(const Item& item, double value0, double value1) const {
  // Conservative advancement from both ends: the value is ≥ value0 − μ τ and ≥ value1 − μ (h − τ).
  const double mu = speed_[item.a] + (item.b >= 0 ? speed_[item.b] : 0.0);
  const double slack0 = value0 - item.threshold, slack1 = value1 - item.threshold;
  if (slack0 < 0 || slack1 < 0) return false;
  return mu * h_ <= slack0 + slack1;
}

IntervalOutcome IntervalProver::prove(const Item& item, double value0, double value1) {
  IntervalOutcome outcome;
  if (covered(item, value0, value1)) return outcome;
  if (!bounded(item.a) || (item.b >= 0 && !bounded(item.b))) {
    outcome.status = IntervalOutcome::Status::kUnproven;
    outcome.t = s0_->t;
    outcome.value = value0;
    outcome.margin = -INFINITY;
    return outcome;
  }
  outcome = bisect(item, 0.0, h_, 0);
  if (outcome.status == IntervalOutcome::Status::kProvenDirect) outcome.status = IntervalOutcome::Status::kProvenBisected;
  return outcome;
}

IntervalOutcome IntervalProver::bisect(const Item& item, double a, double b, int depth) {
  IntervalOutcome outcome;
  const double m = 0.5 * (a + b);
  pose_at(item, m);
  const double value = evaluator_.value(item, scratch_);
  const double allowance = radius(item.a, a, b) + (item.b >= 0 ? radius(item.b, a, b) : 0.0);
  outcome.t = s0_->t + m;
  outcome.value = value;
  outcome.margin = value - allowance;
  if (value < item.threshold) {
    // The true configuration at m lies within the deviation bound of the interpolated one, so the
    // value there is at most value + that allowance: below the threshold, the violation is certain
    // (given the motion bounds); otherwise only the proof fails.
    const double point_allowance = radius(item.a, m, m) + (item.b >= 0 ? radius(item.b, m, m) : 0.0);
    outcome.status = value + point_allowance < item.threshold ? IntervalOutcome::Status::kContact
                                                              : IntervalOutcome::Status::kUnproven;
    return outcome;
  }
  if (value - allowance >= item.threshold) return outcome;
  if (depth >= max_depth_ || b - a < min_subinterval_) {
    outcome.status = IntervalOutcome::Status::kUnproven;
    return outcome;
  }
  IntervalOutcome left = bisect(item, a, m, depth + 1);
  if (left.status != IntervalOutcome::Status::kProvenDirect) return left;
  return bisect(item, m, b, depth + 1);
}

}  // namespace ferry::verify::internal
