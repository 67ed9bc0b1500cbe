#include "dynamics/manipulation.h"

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

#include "geometry/region_queries.h"
#include "scenario/scenario.h"

namespace ferry::dynamics {
namespace {

// The Fig. 2 scene: a1 parked in pi1 holding o1 at its spot, a2 in pi2, a3 in pi3.
constexpr int kA1 = 0, kA2 = 1, kO1 = 0, kPi1 = 0, kPi2 = 1;

scenario::Scenario sec5() { return scenario::load_scenario(FERRY_ASSETS_DIR "/scenarios/paper_sec5_transitions.yaml"); }

// Runs the controller to its end, the other agents held by gravity compensation; returns the time (s).
double run(Plant& plant, ManipulationController& controller, int agent) {
  const double start = plant.time();
  while (controller.status() == ManipulationStatus::kRunning) {
    for (int i = 0; i < plant.num_agents(); ++i) {
      plant.set_torques(i, i == agent ? controller.update(plant) : plant.gravity_compensation(i));
    }
    plant.step();
  }
  return plant.time() - start;
}

std::vector<geometry::Ellipsoid> object_volume(const Plant& plant, int object) {
  const geometry::KinematicChain& chain = *plant.scenario().objects[object].chain;
  return chain.posed_ellipsoids(chain.link_poses(Eigen::VectorXd(0), plant.object_pose(object)));
}

TEST(ManipulationTest, ReleaseThenGraspInARegionOfTheBundledScenario) {
  const scenario::Scenario scenario = sec5();
  Plant plant(scenario);
  const scenario::Region& pi1 = scenario.regions[kPi1];

  ManipulationController release;
  release.start_release(plant, kA1, kPi1);
  const double release_time = run(plant, release, kA1);
  ASSERT_EQ(release.status(), ManipulationStatus::kSucceeded) << release.failure();
  EXPECT_LE(release_time, release.time_bound());
  EXPECT_EQ(plant.grasped_object(kA1), -1);
  // Settled within the controller's tolerances at the parking configuration.
  EXPECT_LT((plant.q(kA1) - scenario.agents[kA1].parking_configuration(pi1)).cwiseAbs().maxCoeff(), 2e-3);
  EXPECT_TRUE(geometry::inside_ball(object_volume(plant, kO1), pi1.ball, scenario.simulation.epsilon));
  // The object stayed at its rest pose: released where it rested, and nothing pushed it.
  const geometry::Vec3 rest = scenario.initial_object_pose(kO1).translation();
  EXPECT_LT((plant.object_pose(kO1).translation() - rest).norm(), 1e-3);

  ManipulationController grasp;
  grasp.start_grasp(plant, kA1, kO1, kPi1);
  const double grasp_time = run(plant, grasp, kA1);
  ASSERT_EQ(grasp.status(), ManipulationStatus::kSucceeded) << grasp.failure();
  EXPECT_LE(grasp_time, grasp.time_bound());
  EXPECT_EQ(plant.grasped_object(kA1), kO1);
  std::cout << "[ measured ] release " << release_time << " s, grasp " << grasp_time << " s (bound "
            << grasp.time_bound() << " s)\n";
  // The grasp matches the scenario's X_EO (same carrying configuration, object where it rested),
  // within the controller's settling tolerance of 2e-3 rad × 0.3 m arm.
  EXPECT_LT((plant.grasp_transform(kA1).translation() - scenario.grasp_transform[kA1][kO1].translation()).norm(),
            1e-3);
  // Holding on: the controller keeps returning torques that hold the goal with the object attached.
  for (int s = 0; s < 500; ++s) {
    for (int i = 0; i < plant.num_agents(); ++i)
      plant.set_torques(i, i == kA1 ? grasp.update(plant) : plant.gravity_compensation(i));
    plant.step();
  }
  EXPECT_LT((plant.q(kA1) - grasp.goal()).cwiseAbs().maxCoeff(), 2e-3);
  EXPECT_TRUE(plant.contacts().empty());
}

TEST(ManipulationTest, GraspFailsWhenTheObjectIsOutOfReach) {
  const scenario::Scenario scenario = sec5();
  Plant plant(scenario);
  ManipulationController release;
  release.start_release(plant, kA1, kPi1);
  run(plant, release, kA1);
  ASSERT_EQ(release.status(), ManipulationStatus::kSucceeded) << release.failure();
  // Slide the cube 0.15 m further out (still inside pi1): the arm tip no longer reaches it.
  geometry::Pose X_WO = plant.object_pose(kO1);
  X_WO.translation().x() += 0.15;
  plant.set_object_pose(kO1, X_WO);
  ManipulationController grasp;
  grasp.start_grasp(plant, kA1, kO1, kPi1);
  const double time = run(plant, grasp, kA1);
  EXPECT_EQ(grasp.status(), ManipulationStatus::kFailed);
  EXPECT_NE(grasp.failure().find("not reachable"), std::string::npos) << grasp.failure();
  EXPECT_LE(time, grasp.time_bound());
  EXPECT_EQ(plant.grasped_object(kA1), -1);
}

TEST(ManipulationTest, ImpossibleActionsFailAtOnceWithTheReason) {
  const scenario::Scenario scenario = sec5();
  Plant plant(scenario);
  ManipulationController release;
  release.start_release(plant, kA2, kPi2);
  EXPECT_EQ(release.status(), ManipulationStatus::kFailed);
  EXPECT_NE(release.failure().find("holds nothing"), std::string::npos) << release.failure();
  ManipulationController grasp;
  grasp.start_grasp(plant, kA2, kO1, kPi2);
  EXPECT_EQ(grasp.status(), ManipulationStatus::kFailed);
  EXPECT_NE(grasp.failure().find("held by a1"), std::string::npos) << grasp.failure();
  // a1 is in pi1, not pi2: the containment check of Def. 2 refuses to start there.
  ManipulationController elsewhere;
  elsewhere.start_release(plant, kA1, kPi2);
  EXPECT_EQ(elsewhere.status(), ManipulationStatus::kFailed);
  EXPECT_NE(elsewhere.failure().find("left region pi2"), std::string::npos) << elsewhere.failure();
  EXPECT_EQ(plant.grasped_object(kA1), kO1);  // refused before detaching
  // A failed controller still returns finite holding torques.
  EXPECT_TRUE(grasp.update(plant).allFinite());
}

}  // namespace
}  // namespace ferry::dynamics
