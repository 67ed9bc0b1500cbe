// The closed-chain plant of a cooperative group (issue 19, item 2): two paper agents carry the 1 m
// bar of assets/scenarios/coop_transport.yaml, side by side with parallel arms, each at one end.
#include "dynamics/cooperative_group.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <iostream>

#include "scenario/scenario.h"

namespace ferry::dynamics {
namespace {

using geometry::Pose;
using geometry::Vec3;

constexpr int kA1 = 0, kA2 = 1, kBar = 0;

scenario::Scenario coop_transport() {
  return scenario::load_scenario(FERRY_ASSETS_DIR "/scenarios/coop_transport.yaml");
}

Pose end_effector_pose(const Plant& plant, int agent) {
  const geometry::KinematicChain& chain = *plant.scenario().agents[agent].chain;
  return chain.link_poses(plant.q(agent))[chain.end_effector_link()];
}

// a1 and a2 in bay_a, 1 m apart along y with their arms at θ (parallel, so their θ axes are one
// line), and the bar across their end-effectors, its long axis along world y, its ends at their
// end-effector frames' origins: the configuration in which the two carriers hold it.
void place_group(Plant& plant, double theta) {
  const Eigen::VectorXd q1 = plant.q(kA1), q2 = plant.q(kA2);
  const double x = q1[0], y = (q1[1] + q2[1]) / 2;
  plant.set_agent_state(kA1, Eigen::Vector3d(x, y + 0.5, theta), Eigen::Vector3d::Zero());
  plant.set_agent_state(kA2, Eigen::Vector3d(x, y - 0.5, theta), Eigen::Vector3d::Zero());
  Pose X_WO = Pose::Identity();  // bar_1.0_along_y.urdf: its long axis is its frame's y axis
  X_WO.translation() = (end_effector_pose(plant, kA1).translation() + end_effector_pose(plant, kA2).translation()) / 2;
  plant.set_object_pose(kBar, X_WO);
}

double quintic(double tau) {  // 0 → 1 with zero velocity and acceleration at both ends
  tau = std::clamp(tau, 0.0, 1.0);
  return tau * tau * tau * (10 - 15 * tau + 6 * tau * tau);
}
double quintic_rate(double tau) {
  if (tau <= 0 || tau >= 1) return 0;
  return 30 * tau * tau * (1 - tau) * (1 - tau);
}

TEST(CooperativeGroupTest, LoadSharesHaveNoInternalWrenchAndHoldTheWeight) {
  Plant plant(coop_transport());
  place_group(plant, 0.0);
  CooperativeGroup group(plant, {kA1, kA2}, kBar);
  const std::vector<Vector6d> shares = group.load_shares();
  const double weight = 4.0 * 9.81;  // bar_1.0_along_y.urdf: 4 kg
  // Symmetric grasps: each end carries half the weight, straight up, and no moment.
  for (const Vector6d& w : shares) {
    EXPECT_NEAR(w[2], weight / 2, 1e-9);
    EXPECT_NEAR(w.head<2>().norm(), 0, 1e-9);
    EXPECT_NEAR(w.tail<3>().norm(), 0, 1e-9);
  }
}

// What a group run measured: the worst grasp error of any holder and the worst load on the closing
// constraint, and the bar's displacement.
struct GroupRun {
  double worst_distance = 0, worst_angle = 0, worst_force = 0, worst_torque = 0;
  Vec3 bar_moved = Vec3::Zero();
  long saturated_steps = 0;
};

// The group moves the bar along a quintic joint reference, the same Δq for both holders (a rigid
// motion of the chain: their θ axes are one line) plus `squeeze` m of y on the second holder's only,
// which the rigid bar cannot follow, then holds still; PD gains kp, kd on top of the group's gravity
// compensation.
GroupRun move_group(const Eigen::Vector3d& delta, double squeeze, double duration, double hold) {
  Plant plant(coop_transport());
  place_group(plant, 0.0);
  CooperativeGroup group(plant, {kA1, kA2}, kBar);
  const std::vector<Eigen::VectorXd> start = {plant.q(kA1), plant.q(kA2)};
  const Vec3 bar_start = plant.object_pose(kBar).translation();
  constexpr double kp = 1000, kd = 200;
  GroupRun run;
  const long steps = std::lround((duration + hold) / plant.dt());
  for (long s = 0; s < steps; ++s) {
    const double tau = static_cast<double>(s) * plant.dt() / duration;
    std::vector<Eigen::VectorXd> q_ref, qd_ref;
    for (const Eigen::VectorXd& q0 : start) {
      q_ref.push_back(q0 + quintic(tau) * delta);
      qd_ref.push_back(quintic_rate(tau) / duration * delta);
    }
    q_ref[1][1] += squeeze;
    const std::vector<Eigen::VectorXd> torques = group.tracking_torques(q_ref, qd_ref, kp, kd);
    plant.set_torques(kA1, torques[0]);
    plant.set_torques(kA2, torques[1]);
    plant.step();
    for (int k = 0; k < 2; ++k) {
      const auto [distance, angle] = group.grasp_error(k);
      run.worst_distance = std::max(run.worst_distance, distance);
      run.worst_angle = std::max(run.worst_angle, angle);
    }
    const ClosingLoad load = plant.closing_load(kA2);
    run.worst_force = std::max(run.worst_force, load.force);
    run.worst_torque = std::max(run.worst_torque, load.torque);
  }
  run.bar_moved = plant.object_pose(kBar).translation() - bar_start;
  run.saturated_steps = plant.saturated_steps(kA1) + plant.saturated_steps(kA2);
  std::cout << "worst grasp error " << run.worst_distance << " m, " << run.worst_angle << " rad; worst closing load "
            << run.worst_force << " N, " << run.worst_torque << " N m; bar moved " << run.bar_moved.transpose() << "\n";
  return run;
}

// "The closed-chain plant keeps grasp points within 1 mm over a round": the bar goes 0.4 m in x,
// 0.3 m in y and turns 0.35 rad about the arms' common axis in 2 s, then the group holds it still
// for 2 s.
TEST(CooperativeGroupTest, ClosedChainKeepsGraspPointsWithinAMillimetreOverARound) {
  const Eigen::Vector3d delta(0.4, 0.3, 0.35);
  const GroupRun run = move_group(delta, 0.0, 2.0, 2.0);
  EXPECT_LT(run.worst_distance, 1e-3);
  EXPECT_LT(run.worst_angle, 1e-3);
  // No internal-force blow-up: with the least-norm shares each holder carries its half of the
  // weight itself, so the closing constraint transmits at most a fraction of it (its force and
  // moment are equivalent here, the holders' θ axes being one line: 19.6 N at the grasp point or
  // 5.9 N·m about it).
  EXPECT_LT(run.worst_force, 4.0 * 9.81);
  EXPECT_LT(run.worst_torque, 4.0 * 9.81 * 0.3);
  EXPECT_EQ(run.saturated_steps, 0);
  // The bar went where the chain took it: its centre line is the end-effectors' origins, 0.3 m from
  // the θ axis (paper_agent.urdf), which turned by 0.35 rad.
  EXPECT_NEAR(run.bar_moved.x(), delta.x() + 0.3 * (std::cos(delta.z()) - 1), 1e-3);
  EXPECT_NEAR(run.bar_moved.y(), delta.y(), 1e-3);
  EXPECT_NEAR(run.bar_moved.z(), 0.3 * std::sin(delta.z()), 1e-3);
}

// The holders' references disagree by 5 mm across the bar: the chain cannot follow both, the
// closing constraint takes the squeeze (about kp · 5 mm shared by the two PDs) and the grasps hold.
TEST(CooperativeGroupTest, ClosingConstraintTakesAnInconsistentReferenceWithoutSlipping) {
  const GroupRun run = move_group(Eigen::Vector3d(0.2, 0.0, 0.0), 0.005, 1.0, 1.0);
  EXPECT_LT(run.worst_distance, 1e-3);
  EXPECT_LT(run.worst_angle, 1e-3);
  EXPECT_GT(run.worst_force, 1.0);  // it does squeeze
  EXPECT_LT(run.worst_force, 1000 * 0.005 * 2);
  EXPECT_NEAR(run.bar_moved.y(), 0.005 / 2, 1e-4);  // the two PDs meet halfway
  EXPECT_EQ(run.saturated_steps, 0);
}

}  // namespace
}  // namespace ferry::dynamics
