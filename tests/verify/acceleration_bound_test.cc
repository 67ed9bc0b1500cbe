// The strict-mode acceleration bound (verify/internal/acceleration_bound.h) against Bullet: on random
// states and torques within the URDF efforts, the plant's joint accelerations never exceed the bound the
// verifier derives from the URDF alone. (The test may use dynamics/; the verifier library does not.)
#include "verify/internal/acceleration_bound.h"

#include <gtest/gtest.h>

#include <random>

#include "dynamics/plant.h"
#include "scenario/scenario.h"
#include "verify/internal/body_model.h"

namespace ferry::verify::internal {
namespace {

TEST(AccelerationBound, HoldsForBulletOnRandomStates) {
  const scenario::Scenario s =
      scenario::load_scenario(std::string(FERRY_ASSETS_DIR) + "/scenarios/paper_sec5_transitions.yaml");
  const BodyModel model(s);
  dynamics::PlantOptions options;
  options.dt = 1e-6;  // one semi-implicit Euler step: Δq̇/dt is the acceleration at the set state
  dynamics::Plant plant(s, options);
  // a3 holds nothing; a1 holds o1 (the scenario's initial grasp), its arm kept raised so that the cube
  // does not touch the ground (the bound assumes no contact force).
  const int free_agent = 2, holder = 0;
  ASSERT_EQ(plant.grasped_object(holder), 0);
  const std::vector<AttachedInertia> cube = model.held_inertia(holder, plant.q(holder), 0, plant.object_pose(0));
  ASSERT_EQ(cube.size(), 1u);
  // The URDF efforts, which the plant clamps the torques to (the sidecar's effort_limits).
  Eigen::VectorXd effort(3);
  for (int k = 0; k < 3; ++k) effort[k] = model.agent_model(holder).joint_of_position(k).effort;
  const AccelerationBound free_bound(model.agent_model(free_agent), {}, effort, options.gravity);
  const AccelerationBound holder_bound(model.agent_model(holder), cube, effort, options.gravity);
  std::mt19937_64 rng(1313);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  Eigen::Vector3d tightest = Eigen::Vector3d::Zero();  // largest |q̈| / bound per coordinate
  for (int trial = 0; trial < 400; ++trial) {
    Eigen::VectorXd qd_before[3];
    for (int agent : {free_agent, holder}) {
      Eigen::VectorXd q = s.initial_configuration(agent), qd(3), tau(3);
      q[2] = agent == holder ? 0.3 + 0.8 * (unit(rng) + 1) : 0.3 + 1.6 * unit(rng);
      qd << 2 * unit(rng), 2 * unit(rng), 3 * unit(rng);
      // Torques at the corners of the effort box half of the time: the extreme accelerations.
      for (int k = 0; k < 3; ++k) {
        const double u = trial % 2 ? unit(rng) : (unit(rng) > 0 ? 1.0 : -1.0);
        tau[k] = s.agents[agent].chain->joint_of_position(k).effort * u;
      }
      plant.set_agent_state(agent, q, qd);
      plant.set_torques(agent, tau);
      qd_before[agent] = qd;
    }
    plant.step();
    for (int agent : {free_agent, holder}) {
      SCOPED_TRACE("agent " + s.agents[agent].name + ", trial " + std::to_string(trial));
      const Eigen::VectorXd acceleration = (plant.qd(agent) - qd_before[agent]) / options.dt;
      const Eigen::VectorXd bound = (agent == holder ? holder_bound : free_bound).bound(qd_before[agent].cwiseAbs());
      ASSERT_TRUE(bound.allFinite());
      for (int j = 0; j < 3; ++j) {
        EXPECT_LE(std::abs(acceleration[j]), bound[j]) << "coordinate " << j;
        tightest[j] = std::max(tightest[j], std::abs(acceleration[j]) / bound[j]);
      }
    }
  }
  // Not a tautology: the bound is within a factor 20 of the largest acceleration seen.
  std::cout << "largest |qdd| / bound per coordinate: " << tightest.transpose() << "\nbound at rest, free: "
            << free_bound.bound(Eigen::Vector3d::Zero()).transpose() << "; holding: "
            << holder_bound.bound(Eigen::Vector3d::Zero()).transpose() << "\n" << holder_bound.basis() << "\n";
  EXPECT_GT(tightest.minCoeff(), 0.05);
}

}  // namespace
}  // namespace ferry::verify::internal
