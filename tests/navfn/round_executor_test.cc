// Round execution in the plant: the paper's Fig. 2 round ends `reached` for all three agents, checked
// by the independent verifier; V of Lemma 1 never increases; every bad outcome is a status with a reason.
#include "navfn/round_executor.h"

#include <gtest/gtest.h>

#include "common/errors.h"
#include "dynamics/plant.h"
#include "geometry/region_queries.h"
#include "scenario/scenario.h"
#include "verify/verifier.h"

namespace ferry::navfn {
namespace {

scenario::Scenario fig2() {
  return scenario::load_scenario(std::string(FERRY_ASSETS_DIR) + "/scenarios/paper_sec5_transitions.yaml");
}

scenario::Action action(scenario::ActionType type, int agent, int region, int object = -1) {
  scenario::Action a;
  a.type = type;
  a.agent = agent;
  a.from = region;
  a.to = region;
  a.object = object;
  return a;
}

TEST(RoundExecutor, Fig2RoundReachesAllThreeGoalsSafely) {
  const scenario::Scenario s = fig2();
  const scenario::Trajectory trajectory = run_rounds(s, s.rounds);
  ASSERT_EQ(trajectory.rounds.size(), 1u);
  EXPECT_EQ(trajectory.rounds[0].status, RoundStatus::kReached) << trajectory.rounds[0].detail;
  EXPECT_LT(trajectory.rounds[0].t_end, s.simulation.max_round_time);

  // Every moving body ends in its goal region with margin ε (Defs. 1–2), a1 still holding o1.
  const scenario::TrajectorySample& last = trajectory.samples.back();
  const scenario::DiscreteState goal_state = s.apply(s.initial_state(), s.rounds[0]);
  for (size_t i = 0; i < s.agents.size(); ++i) {
    const geometry::KinematicChain& chain = *s.agents[i].chain;
    const geometry::Ball& goal = s.regions[goal_state.agent_region[i]].ball;
    EXPECT_TRUE(geometry::inside_ball(chain.posed_ellipsoids(chain.link_poses(last.q[i])), goal, s.simulation.epsilon))
        << s.agents[i].name;
  }
  EXPECT_EQ(last.grasp[0], 0);
  EXPECT_TRUE(geometry::inside_ball(geometry::Ellipsoid::sphere(last.object_pose[0].translation(), 0.0866),
                                    s.regions[goal_state.object_region[0]].ball, s.simulation.epsilon));

  // The independent referee: no contact, no entry into other regions, Defs. 3 and 5, Lemma 1.
  const verify::Report report = verify::verify(s, trajectory, s.rounds, verify::Options{});
  EXPECT_TRUE(report.pass) << verify::report_summary(report);

  // Lemma 1: dV/dt = −d|q̇|² ≤ 0. Bullet's semi-implicit Euler step adds energy of order
  // dt²·|τ|·|q̈| ≲ 1e-6 s² · 10 N · 1 m/s² = 1e-5 J per step, i.e. ≲ 1e-4 J between samples 10 steps
  // apart, against V(0) ≈ 280 J. Measured: V decreased between every pair of samples.
  double max_increase = -std::numeric_limits<double>::infinity();
  for (size_t k = 1; k < trajectory.samples.size(); ++k) {
    max_increase = std::max(max_increase, trajectory.samples[k].V - trajectory.samples[k - 1].V);
  }
  EXPECT_LE(max_increase, 1e-4);
  EXPECT_LT(trajectory.samples.front().V, control_gains(s.control, s.workspace).potential_scale);  // V(0) < Φ₀
}

TEST(RoundExecutor, ReleaseThenGraspRoundsAreDone) {
  const scenario::Scenario s = fig2();
  const int pi1 = s.region_index("pi1"), pi2 = s.region_index("pi2"), pi3 = s.region_index("pi3");
  const scenario::Round release = {action(scenario::ActionType::kRelease, 0, pi1, 0),
                                   action(scenario::ActionType::kIdle, 1, pi2), action(scenario::ActionType::kIdle, 2, pi3)};
  scenario::Round grasp = release;
  grasp[0].type = scenario::ActionType::kGrasp;
  const scenario::Trajectory trajectory = run_rounds(s, {release, grasp});
  ASSERT_EQ(trajectory.rounds.size(), 2u);
  EXPECT_EQ(trajectory.rounds[0].status, RoundStatus::kDone) << trajectory.rounds[0].detail;
  EXPECT_EQ(trajectory.rounds[1].status, RoundStatus::kDone) << trajectory.rounds[1].detail;
  // Synchronization: the second round starts when the first has finished.
  EXPECT_EQ(trajectory.rounds[1].t_start, trajectory.rounds[0].t_end);
  EXPECT_EQ(trajectory.samples.back().grasp[0], 0);
  EXPECT_TRUE(std::isnan(trajectory.samples.back().phi));  // no navigation function in these rounds
}

TEST(RoundExecutor, TimeoutNamesTheUnfinishedAgents) {
  scenario::Scenario s = fig2();
  s.simulation.max_round_time = 1.0;
  const scenario::Trajectory trajectory = run_rounds(s, s.rounds);
  ASSERT_EQ(trajectory.rounds.size(), 1u);
  EXPECT_EQ(trajectory.rounds[0].status, RoundStatus::kTimeout);
  EXPECT_NE(trajectory.rounds[0].detail.find("a1"), std::string::npos) << trajectory.rounds[0].detail;
  EXPECT_NE(trajectory.rounds[0].detail.find("a3"), std::string::npos) << trajectory.rounds[0].detail;
  EXPECT_NEAR(trajectory.rounds[0].t_end, 1.0, 1e-9);
}

TEST(RoundExecutor, StallDetectorEscapesThenNamesEveryUnfinishedAgent) {
  // Thresholds that call any motion "not getting anywhere": the detector must fire after stuck_time,
  // use its max_escapes escapes (each recorded with its time and agents, V never rising), and then
  // report each unfinished agent with its position and distance to the goal.
  const scenario::Scenario s = fig2();
  ExecutorOptions options;
  options.rest_speed = 1e3;       // everybody counts as nearly at rest
  options.stuck_distance = 1e3;   // and as not having moved
  options.stuck_time = 0.5;
  options.max_escapes = 2;
  const scenario::Trajectory trajectory = run_rounds(s, s.rounds, options);
  ASSERT_EQ(trajectory.rounds.size(), 1u);
  const scenario::RoundRecord& round = trajectory.rounds[0];
  EXPECT_EQ(round.status, RoundStatus::kStuck);
  for (const char* agent : {"a1 at", "a2 at", "a3 at"}) {
    EXPECT_NE(round.detail.find(agent), std::string::npos) << round.detail;
  }
  EXPECT_NE(round.detail.find("after 2 escapes"), std::string::npos) << round.detail;
  // Each stall is detected at the first sample past stuck_time since the previous one.
  ASSERT_EQ(round.escapes.size(), 2u);
  EXPECT_NEAR(round.escapes[0].t, 0.5, 0.02);
  EXPECT_NEAR(round.escapes[1].t, 1.0, 0.03);
  for (const scenario::EscapeRecord& escape : round.escapes) {
    EXPECT_EQ(escape.agents, (std::vector<int>{0, 1, 2}));
    EXPECT_NE(escape.what.find("anisotropy"), std::string::npos) << escape.what;
  }
  EXPECT_NEAR(round.t_end, 1.5, 0.04);
  // The escapes only lower γ at the switch: V keeps decreasing (Lemma 1 piecewise).
  for (size_t k = 1; k < trajectory.samples.size(); ++k) {
    EXPECT_LE(trajectory.samples[k].V - trajectory.samples[k - 1].V, 1e-4) << "t = " << trajectory.samples[k].t;
  }

  options.max_escapes = 0;  // no escape: stuck at the first stall
  const scenario::Trajectory plain = run_rounds(s, s.rounds, options);
  EXPECT_EQ(plain.rounds[0].status, RoundStatus::kStuck);
  EXPECT_TRUE(plain.rounds[0].escapes.empty());
  EXPECT_NEAR(plain.rounds[0].t_end, 0.5, 0.02);
}

TEST(RoundExecutor, ContactIsACollisionStatusNamingThePair) {
  const scenario::Scenario s = fig2();
  dynamics::Plant plant(s);
  // Put a2's base right beside a1's (their collision spheres overlap); the discrete state is unchanged.
  Eigen::VectorXd q2 = plant.q(0);
  q2[0] += 0.3;
  q2[2] = 1.5707963267948966;
  plant.set_agent_state(1, q2, Eigen::VectorXd::Zero(3));
  std::vector<scenario::TrajectorySample> samples;
  const RoundOutcome outcome = execute_round(plant, s.initial_state(), s.rounds[0], 0, ExecutorOptions{}, samples);
  EXPECT_EQ(outcome.status, RoundStatus::kCollision);
  EXPECT_NE(outcome.detail.find("a1/"), std::string::npos) << outcome.detail;
  EXPECT_NE(outcome.detail.find("a2/"), std::string::npos) << outcome.detail;
}

TEST(RoundExecutor, InvalidRoundIsBadInput) {
  const scenario::Scenario s = fig2();
  dynamics::Plant plant(s);
  scenario::Round round = s.rounds[0];
  round[1].from = s.region_index("pi3");  // a2 is not in pi3
  std::vector<scenario::TrajectorySample> samples;
  EXPECT_THROW(execute_round(plant, s.initial_state(), round, 0, ExecutorOptions{}, samples), ferry::InputError);
}

}  // namespace
}  // namespace ferry::navfn
