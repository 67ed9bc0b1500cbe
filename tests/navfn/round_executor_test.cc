// Round execution in the plant: the paper's Fig. 2 round ends `reached` for all three agents, checked
// by the independent verifier; V of Lemma 1 never increases; every bad outcome is a status with a reason.
#include "navfn/round_executor.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <limits>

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

// A transport whose carried cube touches the ground in its carrying configuration (the bundled
// models) and is pressed into it by the arm's swing: with Bullet's default contact error reduction the
// ground pushed the cube back out with 1e-3 J and V rose (instance 0002 of the small campaign, t =
// 6.418 s). With velocity-level contacts (PlantOptions::contact_erp = 0) the strict verifier passes.
TEST(RoundExecutor, CarriedCubeDraggedOnTheGroundKeepsVNonIncreasing) {
  const std::string models = std::string(FERRY_ASSETS_DIR) + "/models/";
  const std::string yaml =
      "name: ground-drag\n"
      "workspace: {center: [0, 0, 0], radius: 7.6}\n"
      "regions:\n"
      "  - {name: r1, center: [3.394112549695428, 0, 0.2], radius: 1}\n"
      "  - {name: r2, center: [2.078294534965184e-16, 3.394112549695428, 0.2], radius: 1}\n"
      "  - {name: r3, center: [-3.394112549695428, 4.156589069930368e-16, 0.2], radius: 1}\n"
      "  - {name: r4, center: [-6.234883604895551e-16, -3.394112549695428, 0.2], radius: 1}\n"
      "agents:\n"
      "  - {name: a1, model: " + models + "paper_agent.urdf, start: r1, park: [-0.17, 0, 1.5707963267948966],"
      " carry: [-0.17, 0, -0.9038499822912326]}\n"
      "objects:\n"
      "  - {name: o1, model: " + models + "cube_0.1.urdf, start: r1, spot: [0.3465063509461096, 0, 0.05]}\n"
      "grasped: {a1: o1}\n"
      "rounds:\n"
      "  - {a1: {transport: o1, to: r2}}\n"
      "control: {kappa: 7, k: 30, d: 10}\n"
      "simulation: {dt: 0.001, max_round_time: 60, sample_period: 0.002, epsilon: 0.01}\n"
      "seed: 3\n";
  const scenario::Scenario s = scenario::load_scenario_text(yaml, "/nonexistent/ground-drag.yaml");
  const scenario::Trajectory trajectory = run_rounds(s, s.rounds);
  ASSERT_EQ(trajectory.rounds.size(), 1u);
  EXPECT_EQ(trajectory.rounds[0].status, RoundStatus::kReached) << trajectory.rounds[0].detail;
  // The cube did touch the ground while carried (its lowest height is its half size, 0.05 m).
  double lowest = std::numeric_limits<double>::infinity();
  for (const scenario::TrajectorySample& sample : trajectory.samples) {
    lowest = std::min(lowest, sample.object_pose[0].translation().z());
  }
  EXPECT_LT(lowest, 0.05 + 1e-6);
  EXPECT_GT(lowest, 0.05 - 1e-3);  // and never sank more than a step's overshoot into it
  verify::Options options;
  options.strict = true;
  const verify::Report report = verify::verify(s, trajectory, s.rounds, options);
  EXPECT_TRUE(report.pass) << verify::report_summary(report);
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

// Round splitting: with a time budget that a2 meets (it arrives at 36.2 s) and a1 and a3 do not, the
// round is split at the timeout: a1 and a3 continue as a sub-round with γ renormalized and a fresh
// budget, and the round ends reached, its transition unchanged. V is non-increasing within each
// segment of the certificate, restarts below Φ₀ at the split, and the verifier finds nothing else.
TEST(RoundExecutor, TimeoutWithSomeAgentsArrivedSplitsTheRoundAndTheRestReach) {
  scenario::Scenario s = fig2();
  s.simulation.max_round_time = 37.0;
  const scenario::Trajectory trajectory = run_rounds(s, s.rounds);
  ASSERT_EQ(trajectory.rounds.size(), 1u);
  const scenario::RoundRecord& round = trajectory.rounds[0];
  EXPECT_EQ(round.status, RoundStatus::kReached) << round.detail;
  ASSERT_EQ(round.sub_rounds.size(), 1u);
  const scenario::SubRoundRecord& split = round.sub_rounds[0];
  EXPECT_NEAR(split.t, 37.0, 1e-9);
  EXPECT_EQ(split.agents, (std::vector<int>{0, 2}));  // a1 and a3 had not arrived
  EXPECT_NE(split.why.find("timeout"), std::string::npos) << split.why;
  EXPECT_NE(round.detail.find("in 2 sub-rounds"), std::string::npos) << round.detail;
  EXPECT_LT(round.time_to_goal[1], 37.0);
  EXPECT_GT(round.time_to_goal[0], 37.0);
  EXPECT_GT(round.time_to_goal[2], 37.0);

  const double potential_scale = control_gains(s.control, s.workspace).potential_scale;
  bool restarted = false;
  for (size_t k = 1; k < trajectory.samples.size(); ++k) {
    const scenario::TrajectorySample& previous = trajectory.samples[k - 1];
    const scenario::TrajectorySample& sample = trajectory.samples[k];
    if (previous.t <= split.t && split.t < sample.t) {  // the first sample of the sub-round
      restarted = true;
      EXPECT_GT(sample.V, previous.V);  // the fresh budget
      EXPECT_LT(sample.V, potential_scale);
      continue;
    }
    EXPECT_LE(sample.V - previous.V, 1e-4) << "t = " << sample.t;
  }
  EXPECT_TRUE(restarted);

  // The strict verifier restarts its V check after the split (the sidecar's sub_rounds), so the whole
  // round passes: contacts, regions, Defs. 3 and 5, V within each sub-round.
  verify::Options strict;
  strict.strict = true;
  const verify::Report report = verify::verify(s, trajectory, s.rounds, strict);
  EXPECT_TRUE(report.pass) << verify::report_summary(report);

  // The split survives the sidecar (docs/formats.md `sub_rounds`).
  const std::filesystem::path csv = std::filesystem::path(testing::TempDir()) / "split_round_trajectory.csv";
  scenario::write_trajectory(csv, s, trajectory);
  const scenario::Trajectory read = scenario::read_trajectory(csv, s);
  ASSERT_EQ(read.rounds.size(), 1u);
  ASSERT_EQ(read.rounds[0].sub_rounds.size(), 1u);
  EXPECT_EQ(read.rounds[0].sub_rounds[0].t, split.t);
  EXPECT_EQ(read.rounds[0].sub_rounds[0].agents, split.agents);
  EXPECT_EQ(read.rounds[0].sub_rounds[0].why, split.why);
  std::filesystem::remove(csv);
  std::filesystem::remove(csv.string() + ".json");

  ExecutorOptions unsplit;
  unsplit.split_rounds = false;
  EXPECT_EQ(run_rounds(s, s.rounds, unsplit).rounds[0].status, RoundStatus::kTimeout);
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

// Instance 0001 of assets/campaigns/coop_ring.yaml, sampled every `sample_period` s, and its round 0:
// a2 crosses the ring from r2 at ~3.8 m/s to park in r3 behind the free 1 m bar, whose end lies
// across its path near the goal (γ small).
scenario::Scenario coop_ring_0001(const std::string& sample_period) {
  const std::string yaml = std::string(R"(name: coop_ring-0001
workspace: {center: [0, 0, 0], radius: 12.460388679233963}
regions:
  - {name: r1, center: [5.656854249492381, 0, 0.2], radius: 1.6, capacity: 2}
  - {name: r2, center: [0, 5.656854249492381, 0.2], radius: 1.6, capacity: 2}
  - {name: r3, center: [-5.656854249492381, 0, 0.2], radius: 1.6, capacity: 2}
  - {name: r4, center: [0, -5.656854249492381, 0.2], radius: 1.6, capacity: 2}
agents:
  - {name: a1, model: )") + FERRY_ASSETS_DIR + R"(/models/paper_agent.urdf, start: r3,
     park: [-0.9, 0.7, 1.5707963267948966], carry: [-0.17, 0, -0.9038499822912326]}
  - {name: a2, model: )" + FERRY_ASSETS_DIR + R"(/models/paper_agent.urdf, start: r2,
     park: [-0.9, -0.7, 1.5707963267948966], carry: [-0.17, 0, -0.9038499822912326]}
objects:
  - {name: o1, model: )" + FERRY_ASSETS_DIR + R"(/models/bar_1.0_along_y.urdf, start: r3, spot: [0.3, 0, 0.08],
     carriers: 2, labels: {r3: [o1r3]}, task: F o1r3}
control: {kappa: 7, k: 30, d: 10}
simulation: {dt: 0.001, max_round_time: 60, sample_period: )" + sample_period + R"(, epsilon: 0.01}
seed: 2
)";
  return scenario::load_scenario_text(yaml, "coop_ring-0001.yaml");
}
scenario::Round coop_ring_0001_goto(const scenario::Scenario& s) {
  const int a1 = s.agent_index("a1"), a2 = s.agent_index("a2");
  scenario::Round round(2);
  round[a1] = action(scenario::ActionType::kIdle, a1, s.region_index("r3"));
  round[a2] = action(scenario::ActionType::kGoto, a2, s.region_index("r2"));
  round[a2].to = s.region_index("r3");
  return round;
}

// With the proximity damping alone the barrier of (5) acted only in the last centimetres, the base
// torques hit their 1 kN limit and a2's base drove into the bar (`collision` at t = 2.37 s); the
// approach braking (navfn/controller.h) spends that speed from the cutoff on.
TEST(RoundExecutor, FastApproachTowardsAFreeBarBrakesInTime) {
  const scenario::Scenario s = coop_ring_0001("0.002");
  const scenario::Round round = coop_ring_0001_goto(s);
  for (const bool braking : {true, false}) {
    dynamics::Plant plant(s);
    ExecutorOptions options;
    options.approach_braking = braking;
    std::vector<scenario::TrajectorySample> samples;
    const RoundOutcome outcome = execute_round(plant, s.initial_state(), round, 0, options, samples);
    if (braking) {
      EXPECT_EQ(outcome.status, RoundStatus::kReached) << outcome.detail;
      EXPECT_EQ(outcome.saturated_steps, 0);
      EXPECT_LE(outcome.max_V_increase, 1e-9 + 1e-6 * outcome.V_start);
    } else {  // the failure this test guards against
      EXPECT_EQ(outcome.status, RoundStatus::kCollision);
      EXPECT_NE(outcome.detail.find("a2/base#0 – o1#0"), std::string::npos) << outcome.detail;
    }
  }
}

bool same_sample(const scenario::TrajectorySample& a, const scenario::TrajectorySample& b) {
  const auto same = [](double x, double y) { return x == y || (std::isnan(x) && std::isnan(y)); };
  bool equal = a.t == b.t && a.round == b.round && a.q == b.q && a.qd == b.qd && a.grasp == b.grasp &&
               same(a.phi, b.phi) && same(a.V, b.V) && a.object_pose.size() == b.object_pose.size();
  for (size_t j = 0; equal && j < a.object_pose.size(); ++j) equal = a.object_pose[j].matrix() == b.object_pose[j].matrix();
  return equal;
}

// Dense sampling (ExecutorOptions::dense_sampling_motion, docs/control.md "Round execution") on
// coop_ring 0001's fast goto, sampled every 4 ms: uniformly sampled, strict verification finds no
// acceleration bound for a2 over [2.088, 2.092] s as it brakes (the speed range of the bound's
// fixed point does not settle at h = 4 ms, docs/verification.md §3.1); with a sample at every step
// while |q̇| times the 4 ms exceeds 5 mm, every interval is proven. (At the bundled 2 ms this round
// passes either way; coop_two_bars' first holders needed the rule there, at ~50 s of CPU per run.)
// The extra samples change nothing else.
struct SamplingRuns {
  scenario::Scenario scenario;
  std::vector<scenario::Round> rounds;
  scenario::Trajectory uniform, dense, dense_again;
};
const SamplingRuns& sampling_runs() {
  static const SamplingRuns runs = [] {
    SamplingRuns r{coop_ring_0001("0.004"), {}, {}, {}, {}};
    r.rounds = {coop_ring_0001_goto(r.scenario)};
    ExecutorOptions uniform;
    uniform.dense_sampling_motion = std::numeric_limits<double>::infinity();
    r.uniform = run_rounds(r.scenario, r.rounds, uniform);
    r.dense = run_rounds(r.scenario, r.rounds);
    r.dense_again = run_rounds(r.scenario, r.rounds);
    return r;
  }();
  return runs;
}

int unproven_acceleration_bounds(const verify::Report& report) {
  return static_cast<int>(std::count_if(report.unproven.begin(), report.unproven.end(),
                                        [](const verify::Violation& v) { return v.clause == "acceleration-bound"; }));
}

TEST(RoundExecutor, DenseSamplingWhereMotionIsFastGivesStrictVerificationItsBounds) {
  const SamplingRuns& runs = sampling_runs();
  verify::Options strict;
  strict.strict = true;
  const verify::Report uniform = verify::verify(runs.scenario, runs.uniform, runs.rounds, strict);
  const verify::Report dense = verify::verify(runs.scenario, runs.dense, runs.rounds, strict);
  EXPECT_GT(unproven_acceleration_bounds(uniform), 0) << verify::report_summary(uniform);  // what the rule is for
  EXPECT_EQ(dense.verdict, verify::Verdict::kPass) << verify::report_summary(dense);
  // Not every sample: only the fast stretch is dense.
  std::cout << runs.uniform.samples.size() << " samples uniformly, " << runs.dense.samples.size() << " with dense sampling\n";
  EXPECT_GT(runs.dense.samples.size(), runs.uniform.samples.size());
  EXPECT_LT(runs.dense.samples.size(), 2 * runs.uniform.samples.size());
}

// The rule changes only the record: the same round end, and the uniform run's samples are the dense
// run's periodic ones, bit for bit; every sample in between is one step after the previous one.
TEST(RoundExecutor, DenseSamplesOnlyAddToTheRecord) {
  const SamplingRuns& runs = sampling_runs();
  ASSERT_EQ(runs.dense.rounds.size(), 1u);
  EXPECT_EQ(runs.dense.rounds[0].status, RoundStatus::kReached);
  EXPECT_EQ(runs.dense.rounds[0].t_end, runs.uniform.rounds[0].t_end);
  const std::vector<scenario::TrajectorySample>& dense = runs.dense.samples;
  size_t k = 0;  // the uniform run's samples found so far
  for (size_t m = 0; m < dense.size(); ++m) {
    if (k < runs.uniform.samples.size() && same_sample(dense[m], runs.uniform.samples[k])) {
      ++k;
      continue;
    }
    ASSERT_GT(m, 0u);
    EXPECT_NEAR(dense[m].t - dense[m - 1].t, runs.dense.dt, 1e-12) << "sample " << m;
  }
  EXPECT_EQ(k, runs.uniform.samples.size());
}

TEST(RoundExecutor, DenseSamplingIsDeterministic) {
  const SamplingRuns& runs = sampling_runs();
  ASSERT_EQ(runs.dense.samples.size(), runs.dense_again.samples.size());
  for (size_t k = 0; k < runs.dense.samples.size(); ++k) {
    ASSERT_TRUE(same_sample(runs.dense.samples[k], runs.dense_again.samples[k])) << "sample " << k;
  }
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
