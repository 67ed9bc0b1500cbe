// The strict-mode acceleration bound (verify/internal/acceleration_bound.h) against Bullet: on random
// states and torques within the URDF efforts, the plant's joint accelerations never exceed the bound the
// verifier derives from the URDF alone, also for the holders of a closed chain, whose closing
// constraint's wrench is bounded by the plant's clamp. (The test may use dynamics/; the verifier
// library does not.)
#include "verify/internal/acceleration_bound.h"

#include <gtest/gtest.h>

#include <random>

#include "dynamics/cooperative_group.h"
#include "dynamics/plant.h"
#include "dynamics/rigid_body_terms.h"
#include "scenario/cooperative_grasp.h"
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

// The wrench term alone, against eq. (1) with an external wrench, q̈ = B⁻¹(τ − g + J(p)ᵀ w) at rest
// (Ferry's own rigid-body terms): random configurations over the whole joint range, torques within
// the efforts, a wrench of norms up to the bound at a random point within the reach of the
// end-effector frame origin, with and without the cube held.
TEST(AccelerationBound, ExternalWrenchTermHoldsAgainstTheRigidBodyModel) {
  const scenario::Scenario s =
      scenario::load_scenario(std::string(FERRY_ASSETS_DIR) + "/scenarios/paper_sec5_transitions.yaml");
  const BodyModel model(s);
  const geometry::KinematicChain& chain = *s.agents[0].chain;
  const int ee = chain.end_effector_link();
  Eigen::VectorXd effort(3);
  for (int k = 0; k < 3; ++k) effort[k] = chain.joint_of_position(k).effort;
  constexpr double kForce = 500, kMoment = 80, kReach = 0.7;
  const geometry::Vec3 gravity = dynamics::standard_gravity();
  // The cube held at a fixed transform from the end-effector (its inertia joins B and g).
  dynamics::HeldLoad load{s.objects[0].chain->links()[0].inertial, geometry::Pose::Identity()};
  load.X_EO.translation() = geometry::Vec3(0.05, 0, -0.02);
  const Eigen::VectorXd q_ref = s.initial_configuration(0);
  const geometry::Pose X_WE_ref = chain.link_poses(q_ref)[ee];
  const AccelerationBound bare(model.agent_model(0), {}, effort, gravity,
                               {{model.end_effector_model_link(0), kReach, kForce, kMoment}});
  const AccelerationBound holding(model.agent_model(0), model.held_inertia(0, q_ref, 0, X_WE_ref * load.X_EO), effort,
                                  gravity, {{model.end_effector_model_link(0), kReach, kForce, kMoment}});
  std::mt19937_64 rng(2323);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  const geometry::Joint& theta = chain.joint_of_position(2);
  Eigen::Vector3d tightest = Eigen::Vector3d::Zero();
  for (int trial = 0; trial < 2000; ++trial) {
    const bool held = trial % 2;
    Eigen::VectorXd q(3), tau(3);
    q << 5 * unit(rng), 5 * unit(rng), theta.lower + (theta.upper - theta.lower) * 0.5 * (unit(rng) + 1);
    for (int k = 0; k < 3; ++k) tau[k] = effort[k] * (unit(rng) > 0 ? 1.0 : -1.0);
    const std::vector<geometry::Pose> X_WL = chain.link_poses(q);
    const geometry::Vec3 offset = geometry::Vec3(unit(rng), unit(rng), unit(rng)).normalized() * kReach * std::abs(unit(rng));
    const geometry::Vec3 p_W = X_WL[ee] * offset;
    dynamics::Vector6d w;
    w << geometry::Vec3(unit(rng), unit(rng), unit(rng)).normalized() * kForce,
        geometry::Vec3(unit(rng), unit(rng), unit(rng)).normalized() * kMoment;
    const std::optional<dynamics::HeldLoad> with = held ? std::optional<dynamics::HeldLoad>(load) : std::nullopt;
    const Eigen::VectorXd generalized =
        tau - dynamics::gravity_vector(chain, q, gravity, with) + chain.jacobian(q, X_WL, ee, p_W).transpose() * w;
    const Eigen::VectorXd acceleration = dynamics::mass_matrix(chain, q, with).ldlt().solve(generalized);
    const Eigen::VectorXd bound = (held ? holding : bare).bound(Eigen::Vector3d::Zero());
    for (int j = 0; j < 3; ++j) {
      EXPECT_LE(std::abs(acceleration[j]), bound[j]) << "trial " << trial << ", coordinate " << j;
      tightest[j] = std::max(tightest[j], std::abs(acceleration[j]) / bound[j]);
    }
  }
  std::cout << "external wrench: largest |qdd| / bound per coordinate " << tightest.transpose() << "\n";
  EXPECT_GT(tightest.minCoeff(), 0.05);
}

// A cooperative group (docs/verification.md §3.1, closed chains): a1 carries the bar as its load link,
// a2 is fixed to its other end by the closing constraint. Random states of both holders break the
// chain's closure by up to centimetres, so the constraint's error reduction asks for far more than
// its clamp: the rows saturate and the wrench is as large as the plant allows. The accelerations still
// stay within the bounds with the plant's closing force limit and pivot reach.
TEST(AccelerationBound, HoldsForBothHoldersOfAClosedChainInBullet) {
  const scenario::Scenario s = scenario::load_scenario(std::string(FERRY_SOURCE_DIR) + "/tests/verify/data/coop_pair.yaml");
  const BodyModel model(s);
  constexpr int kA1 = 0, kA2 = 1, kBar = 0;
  dynamics::PlantOptions options;
  options.dt = 1e-6;  // one semi-implicit Euler step: Δq̇/dt is the acceleration at the set state
  dynamics::Plant plant(s, options);
  // a1's arm raised forward, the bar's +y grasp point at its end-effector origin, a2 at the −y one:
  // the bar hangs clear of the ground and of both bases.
  const geometry::KinematicChain& chain = *s.agents[kA1].chain;
  Eigen::VectorXd q1 = s.initial_configuration(kA1);
  q1[2] = 1.2;
  plant.set_agent_state(kA1, q1, Eigen::Vector3d::Zero());
  const geometry::Pose X_WE1 = chain.link_poses(q1)[chain.end_effector_link()];
  geometry::Pose X_WO = geometry::Pose::Identity();
  X_WO.translation() = X_WE1.translation() - s.objects[kBar].grasps[1].translation();
  plant.set_object_pose(kBar, X_WO);
  const Eigen::VectorXd q2 = scenario::reach_point(*s.agents[kA2].chain, s.initial_configuration(kA2),
                                                   X_WO * geometry::Vec3(s.objects[kBar].grasps[0].translation()));
  ASSERT_EQ(q2.size(), 3);
  plant.set_agent_state(kA2, q2, Eigen::Vector3d::Zero());
  dynamics::form_group(plant, {kA1, kA2}, kBar);
  const double F = plant.closing_force_limit(), reach = plant.closing_pivot_reach();
  EXPECT_NEAR(F, s.objects[kBar].chain->total_mass() * 9.81, 1e-9);  // the bar's weight
  EXPECT_NEAR(reach, 1.0, 1e-6);                                           // the bar's two grasp points
  Eigen::VectorXd effort(3);
  for (int k = 0; k < 3; ++k) effort[k] = model.agent_model(kA1).joint_of_position(k).effort;
  const double wrench = std::sqrt(3.0) * F;
  const int ee = model.end_effector_model_link(kA1);
  const AccelerationBound first(model.agent_model(kA1), model.held_inertia(kA1, q1, kBar, X_WO), effort, options.gravity,
                                {{ee, reach, wrench, wrench}});
  const AccelerationBound further(model.agent_model(kA2), {}, effort, options.gravity, {{ee, 0.0, wrench, wrench}});
  const Eigen::VectorXd start[2] = {q1, q2};
  std::mt19937_64 rng(1919);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  Eigen::Vector3d tightest = Eigen::Vector3d::Zero();
  int saturated = 0;
  for (int trial = 0; trial < 300; ++trial) {
    Eigen::VectorXd qd_before[2];
    for (int agent : {kA1, kA2}) {
      Eigen::VectorXd q = start[agent], qd(3), tau(3);
      q += Eigen::Vector3d(0.02 * unit(rng), 0.02 * unit(rng), 0.1 * unit(rng));
      qd << 2 * unit(rng), 2 * unit(rng), 3 * unit(rng);
      for (int k = 0; k < 3; ++k) tau[k] = effort[k] * (trial % 2 ? unit(rng) : (unit(rng) > 0 ? 1.0 : -1.0));
      plant.set_agent_state(agent, q, qd);
      plant.set_torques(agent, tau);
      qd_before[agent] = qd;
    }
    plant.step();
    saturated += plant.closing_load(kA2).force >= F;  // at least one force row at its clamp
    for (int agent : {kA1, kA2}) {
      SCOPED_TRACE("agent " + s.agents[agent].name + ", trial " + std::to_string(trial));
      const Eigen::VectorXd acceleration = (plant.qd(agent) - qd_before[agent]) / options.dt;
      const Eigen::VectorXd bound = (agent == kA1 ? first : further).bound(qd_before[agent].cwiseAbs());
      ASSERT_TRUE(bound.allFinite());
      for (int j = 0; j < 3; ++j) {
        EXPECT_LE(std::abs(acceleration[j]), bound[j]) << "coordinate " << j;
        tightest[j] = std::max(tightest[j], std::abs(acceleration[j]) / bound[j]);
      }
    }
  }
  std::cout << "closed chain: largest |qdd| / bound per coordinate " << tightest.transpose() << ", " << saturated
            << " of 300 steps with a saturated row\nfirst holder: " << first.basis() << "\nfurther holder: " << further.basis()
            << "\n";
  EXPECT_GT(saturated, 150);  // the extreme wrenches were exercised
  EXPECT_GT(tightest.minCoeff(), 0.05);
}

}  // namespace
}  // namespace ferry::verify::internal
