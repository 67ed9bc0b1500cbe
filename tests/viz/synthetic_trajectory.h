#pragma once
// A trajectory made without any physics, for exercising the renderer (tests and bench/viz_bench.cc):
// every explicit round of the scenario lasts `round_time` s; moving agents follow a smooth-step
// interpolation between their start and goal configurations, bent sideways (a half sine of `detour`
// m, to their right) so that opposite paths pass each other; a transported object rides in the
// grasp transform X_EO. φ and V are smooth made-up curves that fall to 0 by each round's end.
#include <cmath>

#include "scenario/scenario.h"
#include "scenario/trajectory.h"

namespace ferry::viz::testing {

inline scenario::Trajectory synthetic_trajectory(const scenario::Scenario& s, double round_time = 10.0,
                                                 double sample_period = 0.01, double detour = 1.2) {
  scenario::Trajectory trajectory;
  trajectory.dt = sample_period;
  scenario::DiscreteState state = s.initial_state();
  std::vector<Eigen::VectorXd> q;
  std::vector<geometry::Pose> X_WO;
  for (std::size_t i = 0; i < s.agents.size(); ++i) q.push_back(s.initial_configuration(static_cast<int>(i)));
  for (std::size_t j = 0; j < s.objects.size(); ++j) X_WO.push_back(s.initial_object_pose(static_cast<int>(j)));
  const int steps = static_cast<int>(std::lround(round_time / sample_period));
  double t = 0;
  for (std::size_t r = 0; r < s.rounds.size(); ++r) {
    const scenario::Round& round = s.rounds[r];
    std::vector<Eigen::VectorXd> goal = q;
    for (const scenario::Action& a : round) {
      const scenario::Agent& agent = s.agents[a.agent];
      if (a.type == scenario::ActionType::kGoto) goal[a.agent] = agent.parking_configuration(s.regions[a.to]);
      if (a.type == scenario::ActionType::kTransport) goal[a.agent] = agent.carrying_configuration(s.regions[a.to]);
    }
    scenario::RoundRecord record;
    record.index = static_cast<int>(r);
    record.actions = round;
    record.status = RoundStatus::kReached;
    record.t_start = t;
    for (int step = 0; step <= steps; ++step) {
      const double u = static_cast<double>(step) / steps;
      const double smooth = u * u * (3 - 2 * u);
      scenario::TrajectorySample sample;
      sample.t = t + u * round_time;
      sample.round = static_cast<int>(r);
      for (std::size_t i = 0; i < s.agents.size(); ++i) {
        const scenario::Agent& agent = s.agents[i];
        Eigen::VectorXd qi = q[i] + smooth * (goal[i] - q[i]);
        if (agent.base_x >= 0 && agent.base_y >= 0) {
          const Eigen::Vector2d travel(goal[i][agent.base_x] - q[i][agent.base_x], goal[i][agent.base_y] - q[i][agent.base_y]);
          if (travel.norm() > 1e-9) {
            const Eigen::Vector2d right = Eigen::Vector2d(travel.y(), -travel.x()).normalized();
            qi[agent.base_x] += detour * std::sin(M_PI * smooth) * right.x();
            qi[agent.base_y] += detour * std::sin(M_PI * smooth) * right.y();
          }
        }
        sample.q.push_back(qi);
        sample.qd.push_back(Eigen::VectorXd::Zero(qi.size()));
      }
      sample.grasp = state.grasp;
      sample.object_pose = X_WO;
      for (std::size_t i = 0; i < s.agents.size(); ++i) {
        const int j = state.grasp[i];
        if (j < 0) continue;
        const geometry::KinematicChain& chain = *s.agents[i].chain;
        sample.object_pose[j] = chain.link_poses(sample.q[i])[chain.end_effector_link()] * s.grasp_transform[i][j];
      }
      sample.phi = 0.4 * (1 - smooth) * (1 - smooth);
      sample.V = s.control.k * sample.phi + 2.0 * std::sin(M_PI * u) * std::sin(M_PI * u);
      trajectory.samples.push_back(sample);
    }
    q = trajectory.samples.back().q;
    X_WO = trajectory.samples.back().object_pose;
    t += round_time + sample_period;
    record.t_end = t - sample_period;
    trajectory.rounds.push_back(record);
    state = s.apply(state, round);
  }
  return trajectory;
}

}  // namespace ferry::viz::testing
