#pragma once
// Hand-built trajectories over the bundled scenarios, for planting faults the verifier must catch.
// Each agent follows a planar quadratic Bézier curve for its base (x, y), timed by a minimum-jerk
// profile s(t) = 10τ³ − 15τ⁴ + 6τ⁵, with its other coordinates interpolated by the same s; velocities
// are the analytic derivatives. Held objects ride rigidly on their carrier's end-effector.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>
#include <functional>
#include <string>
#include <vector>

#include "scenario/scenario.h"
#include "scenario/trajectory.h"

namespace ferry::verify::testing {

/// The motion of one agent in a round: from q_start to q_end between t0 and t1 (s), the base along a
/// Bézier curve bulging `bulge` m to the left of the straight path at its middle (0: straight).
struct AgentMotion {
  Eigen::VectorXd q_start, q_end;
  double t0 = 0, t1 = 1;
  double bulge = 0;
};

/// Minimum-jerk timing: s, ds/dt (1/s) and the peak |d²s/dt²| (1/s²) over [t0, t1].
inline void min_jerk(double t, double t0, double t1, double& s, double& s_dot) {
  const double T = t1 - t0;
  const double tau = std::clamp((t - t0) / T, 0.0, 1.0);
  s = tau * tau * tau * (10 - 15 * tau + 6 * tau * tau);
  s_dot = (t <= t0 || t >= t1) ? 0.0 : 30 * tau * tau * (1 - tau) * (1 - tau) / T;
}

/// q and q̇ of an agent at time t.
inline void agent_state(const scenario::Agent& agent, const AgentMotion& m, double t, Eigen::VectorXd& q, Eigen::VectorXd& qd) {
  double s, s_dot;
  min_jerk(t, m.t0, m.t1, s, s_dot);
  q = m.q_start + s * (m.q_end - m.q_start);
  qd = s_dot * (m.q_end - m.q_start);
  const Eigen::Vector2d P0(m.q_start[agent.base_x], m.q_start[agent.base_y]);
  const Eigen::Vector2d P1(m.q_end[agent.base_x], m.q_end[agent.base_y]);
  const Eigen::Vector2d d = P1 - P0;
  const Eigen::Vector2d left = d.norm() > 0 ? Eigen::Vector2d(-d.y(), d.x()).normalized() : Eigen::Vector2d::Zero();
  // p(0.5) = (P0 + C)/2·… : a control point at mid + 2·bulge·left puts the curve's middle at mid + bulge·left.
  const Eigen::Vector2d C = 0.5 * (P0 + P1) + 2 * m.bulge * left;
  const Eigen::Vector2d p = (1 - s) * (1 - s) * P0 + 2 * s * (1 - s) * C + s * s * P1;
  const Eigen::Vector2d dp_ds = 2 * (1 - s) * (C - P0) + 2 * s * (P1 - C);
  q[agent.base_x] = p.x();
  q[agent.base_y] = p.y();
  qd[agent.base_x] = dp_ds.x() * s_dot;
  qd[agent.base_y] = dp_ds.y() * s_dot;
}

/// Everything a synthetic round needs. Objects without a carrier sit at `object_pose` (default: their
/// scenario start pose). `grasp(t, i)` gives agent i's grasp column (default: the scenario's initial grasp).
struct SyntheticRound {
  std::vector<AgentMotion> motions;
  std::function<int(double t, int agent)> grasp;
  std::function<geometry::Pose(double t, int object)> free_object_pose;
  /// false: every object follows free_object_pose (or rests), even when a grasp column names it.
  bool objects_follow_carrier = true;
};

inline scenario::Trajectory make_trajectory(const scenario::Scenario& s, const SyntheticRound& round,
                                            const std::vector<double>& times) {
  scenario::Trajectory trajectory;
  for (double t : times) {
    scenario::TrajectorySample sample;
    sample.t = t;
    sample.round = 0;
    for (std::size_t i = 0; i < s.agents.size(); ++i) {
      Eigen::VectorXd q, qd;
      agent_state(s.agents[i], round.motions[i], t, q, qd);
      sample.q.push_back(q);
      sample.qd.push_back(qd);
      sample.grasp.push_back(round.grasp ? round.grasp(t, static_cast<int>(i)) : s.initial_grasp[i]);
    }
    for (std::size_t j = 0; j < s.objects.size(); ++j) {
      int carrier = -1;
      for (std::size_t i = 0; i < s.agents.size(); ++i)
        if (sample.grasp[i] == static_cast<int>(j)) carrier = static_cast<int>(i);
      if (carrier >= 0 && round.objects_follow_carrier) {
        const geometry::KinematicChain& chain = *s.agents[carrier].chain;
        const geometry::Pose X_WE = chain.link_poses(sample.q[carrier])[chain.end_effector_link()];
        sample.object_pose.push_back(X_WE * s.grasp_transform[carrier][j]);
      } else {
        sample.object_pose.push_back(round.free_object_pose ? round.free_object_pose(t, static_cast<int>(j))
                                                            : s.initial_object_pose(static_cast<int>(j)));
      }
    }
    trajectory.samples.push_back(sample);
  }
  return trajectory;
}

/// ½ q̇ᵀB̄q̇ of the agents that move in `round` (goto, transport) and the objects they hold (a
/// cooperative object once, moving with its first holder), from geometry's Jacobians (not the
/// verifier's mass matrix): Σ ½ m |v_Cm|² + ½ ωᵀ I_W ω per body.
inline double kinetic_energy(const scenario::Scenario& s, const scenario::Round& round, const scenario::TrajectorySample& sample) {
  double kinetic = 0;
  auto body = [&](const geometry::KinematicChain& chain, const Eigen::VectorXd& q, const std::vector<geometry::Pose>& X_WL,
                  int link, const geometry::Pose& X_WB, const geometry::Inertial& inertial, const Eigen::VectorXd& qd) {
    const Eigen::Matrix<double, 6, 1> twist = chain.jacobian(q, X_WL, link, X_WB * inertial.p_LCm) * qd;
    const Eigen::Matrix3d R = X_WB.linear();
    return 0.5 * inertial.mass * twist.head<3>().squaredNorm() +
           0.5 * twist.tail<3>().dot(R * inertial.I_Cm_L * R.transpose() * twist.tail<3>());
  };
  std::vector<bool> counted(s.objects.size(), false);
  for (const scenario::Action& action : round) {
    if (action.type != scenario::ActionType::kGoto && action.type != scenario::ActionType::kTransport) continue;
    const int i = action.agent;
    const geometry::KinematicChain& chain = *s.agents[i].chain;
    const std::vector<geometry::Pose> X_WL = chain.link_poses(sample.q[i]);
    for (std::size_t l = 0; l < chain.links().size(); ++l)
      kinetic += body(chain, sample.q[i], X_WL, static_cast<int>(l), X_WL[l], chain.links()[l].inertial, sample.qd[i]);
    const int held = sample.grasp[i];
    if (held >= 0 && counted[held] && s.objects[held].carriers > 1) continue;
    if (held >= 0) counted[held] = true;
    if (held >= 0)
      kinetic += body(chain, sample.q[i], X_WL, chain.end_effector_link(), sample.object_pose[sample.grasp[i]],
                      s.objects[sample.grasp[i]].chain->links()[0].inertial, sample.qd[i]);
  }
  return kinetic;
}

/// Fills φ and V as a controller obeying Lemma 1 would: V = Φ₀φ + KE falling by `decay` J/s from
/// Φ₀·phi0, Φ₀ = k·r₀ (docs/control.md).
inline void fill_lyapunov_columns(const scenario::Scenario& s, const scenario::Round& round, scenario::Trajectory& trajectory,
                                  double phi0 = 0.9, double decay = 0.01) {
  const double potential_scale = s.control.k * s.workspace.radius;
  for (scenario::TrajectorySample& sample : trajectory.samples) {
    const double kinetic = kinetic_energy(s, round, sample);
    sample.V = potential_scale * phi0 - decay * sample.t;
    sample.phi = (sample.V - kinetic) / potential_scale;
  }
}

/// t0, t0 + dt, …, up to and including t1.
inline std::vector<double> uniform_times(double t0, double t1, double dt) {
  std::vector<double> times;
  const int n = static_cast<int>(std::llround((t1 - t0) / dt));
  for (int k = 0; k <= n; ++k) times.push_back(t0 + (t1 - t0) * k / n);
  return times;
}

inline scenario::Action action(scenario::ActionType type, int agent, int from, int to, int object = -1) {
  scenario::Action a;
  a.type = type;
  a.agent = agent;
  a.from = from;
  a.to = to;
  a.object = object;
  return a;
}

}  // namespace ferry::verify::testing
