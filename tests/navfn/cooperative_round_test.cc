// A cooperative round end to end (navfn/round_executor.cc with navfn/cooperative_navigation.h and
// dynamics/cooperative_group.h): in assets/scenarios/coop_transport.yaml, a1 and a2 grasp the 1 m
// bar together, each at its own grasp point, transport it from bay_a to bay_b as one closed chain
// on the group's navigation function, and release it together, while a3 shuttles the cube. The
// verifier's clauses hold (below).
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <iostream>

#include "dynamics/cooperative_group.h"
#include "navfn/round_executor.h"
#include "scenario/scenario.h"
#include "verify/verifier.h"

namespace ferry::navfn {
namespace {

using scenario::ActionType;

struct CooperativeRun {
  scenario::Scenario scenario;
  std::vector<scenario::Round> rounds;
  scenario::Trajectory trajectory;
};

const CooperativeRun& cooperative_run() {
  static const CooperativeRun run = [] {
    CooperativeRun r;
    r.scenario = scenario::load_scenario(FERRY_ASSETS_DIR "/scenarios/coop_transport.yaml");
    const scenario::Scenario& s = r.scenario;
    const int a1 = s.agent_index("a1"), a2 = s.agent_index("a2"), a3 = s.agent_index("a3");
    const int bar = s.object_index("bar"), box = s.object_index("box");
    const int bay_a = s.region_index("bay_a"), bay_b = s.region_index("bay_b");
    const int cell_c = s.region_index("cell_c"), cell_d = s.region_index("cell_d");
    r.rounds = {{{ActionType::kGrasp, a1, bar, bay_a, bay_a},
                 {ActionType::kGrasp, a2, bar, bay_a, bay_a},
                 {ActionType::kGrasp, a3, box, cell_c, cell_c}},
                {{ActionType::kTransport, a1, bar, bay_a, bay_b},
                 {ActionType::kTransport, a2, bar, bay_a, bay_b},
                 {ActionType::kTransport, a3, box, cell_c, cell_d}},
                {{ActionType::kRelease, a1, bar, bay_b, bay_b},
                 {ActionType::kRelease, a2, bar, bay_b, bay_b},
                 {ActionType::kRelease, a3, box, cell_d, cell_d}}};
    r.trajectory = run_rounds(s, r.rounds);
    return r;
  }();
  return run;
}

TEST(CooperativeRound, GraspTransportAndReleaseTogether) {
  const CooperativeRun& run = cooperative_run();
  ASSERT_EQ(run.trajectory.rounds.size(), 3u);
  for (const scenario::RoundRecord& record : run.trajectory.rounds) {
    std::cout << "round " << record.index << ": " << status_name(record.status) << " " << record.detail << ", "
              << record.t_end - record.t_start << " s simulated in " << record.wall_time << " s\n";
    EXPECT_TRUE(round_succeeded(record.status)) << record.detail;
    EXPECT_EQ(record.saturated_steps, 0);
  }
  // The grasp columns: both holders hold the bar from their joint grasp until the joint release.
  const scenario::Scenario& s = run.scenario;
  const int a1 = s.agent_index("a1"), a2 = s.agent_index("a2"), bar = s.object_index("bar");
  bool held_in_transport = true;
  for (const scenario::TrajectorySample& sample : run.trajectory.samples) {
    if (sample.round == 1) held_in_transport = held_in_transport && sample.grasp[a1] == bar && sample.grasp[a2] == bar;
  }
  EXPECT_TRUE(held_in_transport);
  EXPECT_EQ(run.trajectory.samples.back().grasp[a1], -1);
  EXPECT_EQ(run.trajectory.samples.back().grasp[a2], -1);
}

// V = Φ₀ φ + T_group never rises over the transport (Lemma 1 for the group), beyond the verifier's tolerance.
TEST(CooperativeRound, GroupLyapunovFunctionDecreases) {
  const CooperativeRun& run = cooperative_run();
  double V_min = std::numeric_limits<double>::infinity(), worst_rise = 0;
  for (const scenario::TrajectorySample& sample : run.trajectory.samples) {
    if (sample.round != 1 || !std::isfinite(sample.V)) continue;
    worst_rise = std::max(worst_rise, sample.V - V_min);
    V_min = std::min(V_min, sample.V);
  }
  std::cout << "transport: V fell to " << V_min << " J, largest rise above its running minimum " << worst_rise << " J\n";
  EXPECT_LE(worst_rise, 1e-9 + 1e-6 * std::abs(V_min));
}

// The verifier (sample mode) passes the run: the second holder's grasp drifts ≤ 1.75e-7 m (`ferry
// run` of the scenario; 1.5e-6 m before the projection's velocity terms and the forming at 1e-7,
// docs/control.md), within closed_grasp_tolerance (1e-5 m, the
// closing constraint's accuracy: docs/verification.md §6); the first holder's within 1e-6 m.
TEST(CooperativeRound, VerifierPassesTheRun) {
  const CooperativeRun& run = cooperative_run();
  const verify::Report report = verify::verify(run.scenario, run.trajectory, run.rounds, verify::Options{});
  std::cout << verify::report_summary(report);
  EXPECT_EQ(report.verdict, verify::Verdict::kPass) << verify::report_summary(report);
}

// The group control's projection (dynamics::without_internal_load) in one step of the plant, with the
// bar's holders a1, a2 side by side (θ axes one line) and moving together as the navigation function
// lifts them at a transport's start (θ̇ = 2.6 rad/s, docs/control.md "Cooperative groups"), under
// arbitrary torques on top of the group's gravity shares. The removed part does no work on the
// chain's motion (Lemma 1 for the group), and what remains leaves the closing constraint nearly
// nothing to carry (1.6e-8 N measured; 3.6 N without the projection).
TEST(CooperativeRound, ProjectedTorquesLeaveTheClosingConstraintAlmostUnloaded) {
  const scenario::Scenario scenario = scenario::load_scenario(FERRY_ASSETS_DIR "/scenarios/coop_transport.yaml");
  const int a1 = scenario.agent_index("a1"), a2 = scenario.agent_index("a2"), bar = scenario.object_index("bar");
  const auto closing_force = [&](bool project) {
    dynamics::Plant plant(scenario);
    const double x = plant.q(a1)[0], y = (plant.q(a1)[1] + plant.q(a2)[1]) / 2, theta = -0.5;
    const Eigen::Vector3d qd(0.3, -0.2, 2.6);  // the same for both: a motion of the chain
    plant.set_agent_state(a1, Eigen::Vector3d(x, y + 0.5, theta), qd);
    plant.set_agent_state(a2, Eigen::Vector3d(x, y - 0.5, theta), qd);
    const auto end_effector = [&](int agent) {
      const geometry::KinematicChain& chain = *scenario.agents[agent].chain;
      return geometry::Vec3(chain.link_poses(plant.q(agent))[chain.end_effector_link()].translation());
    };
    geometry::Pose X_WO = geometry::Pose::Identity();  // the bar's long axis is its frame's y axis
    X_WO.translation() = (end_effector(a1) + end_effector(a2)) / 2;
    plant.set_object_pose(bar, X_WO);
    dynamics::CooperativeGroup group(plant, {a1, a2}, bar);
    std::vector<Eigen::VectorXd> tau = group.gravity_compensation();
    tau[0] += Eigen::Vector3d(6.0, -4.0, 25.0);
    tau[1] += Eigen::Vector3d(-5.0, 3.0, -10.0);
    if (project) {
      const std::vector<Eigen::VectorXd> projected = dynamics::without_internal_load(plant, {a1, a2}, tau);
      const double removed_power = qd.dot(tau[0] - projected[0]) + qd.dot(tau[1] - projected[1]);
      EXPECT_NEAR(removed_power, 0.0, 1e-9);  // W: the removed torques are Aᵀν, A q̇ = 0
      tau = projected;
    }
    plant.set_torques(a1, tau[0]);
    plant.set_torques(a2, tau[1]);
    plant.step();
    return plant.closing_load(a2).force;
  };
  const double unprojected = closing_force(false), projected = closing_force(true);
  std::cout << "closing force in one step: " << unprojected << " N without the projection, " << projected << " N with it\n";
  EXPECT_GT(unprojected, 1.0);
  EXPECT_LT(projected, 1e-3);
}

}  // namespace
}  // namespace ferry::navfn
