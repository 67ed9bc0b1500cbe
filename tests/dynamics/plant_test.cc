#include "dynamics/plant.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <iostream>

#include "scenario/scenario.h"

namespace ferry::dynamics {
namespace {

using geometry::Pose;
using geometry::Vec3;

// The Fig. 2 scene: a1 parked in pi1 holding o1 (carrying configuration), a2 in pi2, a3 in pi3.
constexpr int kA1 = 0, kA2 = 1, kA3 = 2, kO1 = 0;

scenario::Scenario sec5() { return scenario::load_scenario(FERRY_ASSETS_DIR "/scenarios/paper_sec5_transitions.yaml"); }

Eigen::VectorXd with_theta(Eigen::VectorXd q, double theta) {
  q[2] = theta;
  return q;
}

void step_with_gravity_compensation(Plant& plant, double seconds) {
  const long steps = std::lround(seconds / plant.dt());
  for (long s = 0; s < steps; ++s) {
    for (int i = 0; i < plant.num_agents(); ++i) plant.set_torques(i, plant.gravity_compensation(i));
    plant.step();
  }
}

Pose end_effector_pose(const Plant& plant, int agent) {
  const geometry::KinematicChain& chain = *plant.scenario().agents[agent].chain;
  return chain.link_poses(plant.q(agent))[chain.end_effector_link()];
}

// Where the grasp says the object is (X_WE·X_EO) vs where it is: position error (m), angle (rad).
std::pair<double, double> grasp_error(const Plant& plant, int agent, int object) {
  const Pose expected = end_effector_pose(plant, agent) * plant.grasp_transform(agent);
  const Pose actual = plant.object_pose(object);
  const double position = (expected.translation() - actual.translation()).norm();
  const double angle = Eigen::AngleAxisd(geometry::Mat3(expected.linear().transpose() * actual.linear())).angle();
  return {position, angle};
}

TEST(PlantTest, StartsFromTheScenarioInitialState) {
  const scenario::Scenario scenario = sec5();
  Plant plant(scenario);
  EXPECT_EQ(plant.num_agents(), 3);
  EXPECT_EQ(plant.num_objects(), 1);
  EXPECT_EQ(plant.dt(), scenario.simulation.dt);
  Eigen::VectorXd q, qd = Eigen::VectorXd::Ones(7);  // joint_state resizes what it is given
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(plant.q(i), scenario.initial_configuration(i));  // set exactly, read back exactly
    EXPECT_TRUE(plant.qd(i).isZero(0));
    plant.joint_state(i, q, qd);
    EXPECT_EQ(q, plant.q(i));
    EXPECT_EQ(qd, plant.qd(i));
    const geometry::KinematicChain& chain = *scenario.agents[i].chain;
    EXPECT_EQ(plant.gravity_compensation(i, chain.link_poses(q)), plant.gravity_compensation(i));  // ḡ for a1
  }
  EXPECT_EQ(plant.grasped_object(kA1), kO1);
  EXPECT_EQ(plant.grasped_object(kA2), -1);
  // The object settled onto the ground before the run (Plant::Plant): within 1e-8 m (and 1e-7 in its
  // rotation matrix, Frobenius norm) of the pose it was placed at.
  const Pose X_WO = plant.object_pose(kO1);
  EXPECT_LT((X_WO.translation() - scenario.initial_object_pose(kO1).translation()).norm(), 1e-8);
  EXPECT_LT((X_WO.linear() - scenario.initial_object_pose(kO1).linear()).norm(), 1e-7);
  // attach() measures X_EO in Bullet's frames; Ferry's forward kinematics must agree with them up to
  // round-off of a few frame compositions (1e-12 m on lengths of 1–10 m).
  const Pose X_EO_fk = end_effector_pose(plant, kA1).inverse() * X_WO;
  EXPECT_LT((X_EO_fk.translation() - plant.grasp_transform(kA1).translation()).norm(), 1e-12);
  EXPECT_LT((X_EO_fk.linear() - plant.grasp_transform(kA1).linear()).norm(), 1e-12);
  // The scenario's X_EO describes the same grasp (the carrying configuration holds o1 at its spot).
  EXPECT_LT((scenario.grasp_transform[kA1][kO1].translation() - X_EO_fk.translation()).norm(), 1e-9);
}

TEST(PlantTest, GravityCompensationHoldsFreeArmsStill) {
  const scenario::Scenario scenario = sec5();
  for (double theta : {-0.6, 0.0, 0.7, 1.4}) {
    Plant plant(scenario);
    const Eigen::VectorXd q0 = with_theta(plant.q(kA2), theta);
    plant.set_agent_state(kA2, q0, Eigen::VectorXd::Zero(3));
    step_with_gravity_compensation(plant, 5.0);
    const double drift = (plant.q(kA2) - q0).cwiseAbs().maxCoeff();
    std::cout << "[ measured ] free arm theta0 = " << theta << ": max |q - q0| after 5 s = " << drift << "\n";
    // g(q) is exact up to round-off and the arm starts at rest, so only integration round-off
    // accumulates: 5000 steps × ~1e-16 relative. 1e-9 rad leaves room for the solver's tolerances.
    EXPECT_LT(drift, 1e-9) << "theta0 = " << theta;
  }
}

TEST(PlantTest, CoupledGravityCompensationHoldsAnArmWithItsObjectStill) {
  const scenario::Scenario scenario = sec5();
  for (double theta : {-0.3, 0.3, 1.0}) {  // object lifted off the ground
    Plant plant(scenario);
    const Eigen::VectorXd q0 = with_theta(plant.q(kA1), theta);
    plant.set_agent_state(kA1, q0, Eigen::VectorXd::Zero(3));
    step_with_gravity_compensation(plant, 5.0);
    const double drift = (plant.q(kA1) - q0).cwiseAbs().maxCoeff();
    const auto [position_error, angle_error] = grasp_error(plant, kA1, kO1);
    std::cout << "[ measured ] held object theta0 = " << theta << ": max |q - q0| after 5 s = " << drift
              << ", grasp error " << position_error << " m, " << angle_error << " rad\n";
    // The held object is a fixed link of the agent's multibody (no constraint, no sag), so ḡ is exact
    // and, as for the free arm, only integration round-off accumulates (measured 0): 1e-9 rad. The
    // grasp error compares Ferry's forward kinematics with Bullet's: round-off of a few frame
    // compositions (1e-12 m, 1e-12 rad on lengths of 1–10 m).
    EXPECT_LT(drift, 1e-9) << "theta0 = " << theta;
    EXPECT_LT(position_error, 1e-12);
    EXPECT_LT(angle_error, 1e-12);
  }
}

TEST(PlantTest, MassMatrixMatchesBulletsResponseToAUnitTorque) {
  const scenario::Scenario scenario = sec5();
  PlantOptions options;
  options.gravity = Vec3::Zero();
  for (double theta : {-0.9, 0.0, 0.5, 1.5}) {
    for (int agent : {kA2, kA1}) {
      Plant plant(scenario, options);
      const Eigen::VectorXd q0 = with_theta(plant.q(agent), theta);
      for (int k = 0; k < 3; ++k) {
        plant.set_agent_state(agent, q0, Eigen::VectorXd::Zero(3));
        const Eigen::MatrixXd B = plant.mass_matrix(agent);
        const Eigen::VectorXd tau = Eigen::VectorXd::Unit(3, k);
        plant.set_torques(agent, tau);
        plant.step();
        plant.set_torques(agent, Eigen::VectorXd::Zero(3));
        // From rest the semi-implicit Euler step gives q̇(dt) = dt · B⁻¹ τ exactly (no Coriolis at q̇ = 0).
        const Eigen::VectorXd qdd_bullet = plant.qd(agent) / plant.dt();
        const Eigen::VectorXd qdd_ferry = B.ldlt().solve(tau);
        const double relative = (qdd_bullet - qdd_ferry).norm() / qdd_ferry.norm();
        // Two independent O(n) algorithms (Featherstone's vs Jacobian sums): round-off only. a1 holds
        // o1 as a fixed link of its multibody, so its response is B̄⁻¹τ of eq. (6b) just as exactly.
        if (agent == kA1) {
          std::cout << "[ measured ] coupled response theta = " << theta << " k = " << k << ": relative error "
                    << relative << "\n";
        }
        EXPECT_LT(relative, 1e-9) << "agent " << agent << ", theta = " << theta << ", k = " << k;
      }
    }
  }
}

TEST(PlantTest, AttachedObjectStaysAtTheGraspTransformWhileMoving) {
  const scenario::Scenario scenario = sec5();
  Plant plant(scenario);
  const Eigen::VectorXd q0 = plant.q(kA1);
  double worst_position = 0, worst_angle = 0;
  // Computed-torque tracking of a brisk path: 0.4 m along x and y and a 1.6 rad swing of the arm in 3 s.
  const double T = 3.0, kp = 100, kd = 20;
  for (long s = 0; s < std::lround(T / plant.dt()); ++s) {
    const double t = plant.time(), w = 2 * M_PI / T;
    const Eigen::Vector3d amplitude(0.4, 0.4, 1.6);  // θ from −0.90 up to 0.70 and back
    const Eigen::VectorXd q_ref = q0 + amplitude * (1 - std::cos(w * t)) / 2;
    const Eigen::VectorXd qd_ref = amplitude * w * std::sin(w * t) / 2;
    const Eigen::VectorXd qdd_ref = amplitude * w * w * std::cos(w * t) / 2;
    const Eigen::VectorXd accel = qdd_ref + kd * (qd_ref - plant.qd(kA1)) + kp * (q_ref - plant.q(kA1));
    plant.set_torques(kA1, plant.gravity_compensation(kA1) + plant.mass_matrix(kA1) * accel);
    for (int i : {kA2, kA3}) plant.set_torques(i, plant.gravity_compensation(i));
    plant.step();
    const auto [position, angle] = grasp_error(plant, kA1, kO1);
    worst_position = std::max(worst_position, position);
    worst_angle = std::max(worst_angle, angle);
  }
  std::cout << "[ measured ] grasp drift while moving: max " << worst_position << " m, " << worst_angle << " rad\n";
  // A fixed link does not sag (a soft btMultiBodyFixedConstraint did, by 0.05–0.7 mm): what is left is
  // the round-off of Ferry's vs Bullet's forward kinematics (measured 9e-16 m): 1e-12 m and rad.
  EXPECT_LT(worst_position, 1e-12);
  EXPECT_LT(worst_angle, 1e-12);
  EXPECT_GT((plant.q(kA1) - q0).norm(), 0.0);  // it did move
  // Re-attaching after the motion measures X_EO in Bullet's frames of the moved arm: they must agree
  // with Ferry's forward kinematics to round-off (1e-12 m).
  plant.detach(kA1);
  plant.attach(kA1, kO1);
  const Pose X_EO_fk = end_effector_pose(plant, kA1).inverse() * plant.object_pose(kO1);
  EXPECT_LT((X_EO_fk.translation() - plant.grasp_transform(kA1).translation()).norm(), 1e-12);
  EXPECT_LT((X_EO_fk.linear() - plant.grasp_transform(kA1).linear()).norm(), 1e-12);
}

TEST(PlantTest, DetachedObjectFallsAndRestsOnTheGround) {
  const scenario::Scenario scenario = sec5();
  Plant plant(scenario);
  plant.set_agent_state(kA1, with_theta(plant.q(kA1), 0.2), Eigen::VectorXd::Zero(3));
  const double lifted_z = plant.object_pose(kO1).translation().z();
  ASSERT_GT(lifted_z, 0.15);
  plant.ignore_collisions(kA1, kO1, true);  // the arm's spheres overlap the cube where it is held
  plant.detach(kA1);
  EXPECT_EQ(plant.grasped_object(kA1), -1);
  step_with_gravity_compensation(plant, 2.0);
  const Pose X_WO = plant.object_pose(kO1);
  std::cout << "[ measured ] after release: z = " << X_WO.translation().z() << " m, |v| = "
            << plant.object_twist(kO1).norm() << "\n";
  // A 0.1 m cube resting on z = 0 has its centre at 0.05 m; Bullet's contacts rest with a penetration
  // of a fraction of a millimetre.
  EXPECT_NEAR(X_WO.translation().z(), 0.05, 1e-3);
  EXPECT_LT(plant.object_twist(kO1).norm(), 1e-2);
  // It fell straight down: no agent touched it.
  EXPECT_LT((X_WO.translation().head<2>() - scenario.initial_object_pose(kO1).translation().head<2>()).norm(), 0.12);
}

// While a held box is far above the ground the plant skips its narrow phase against the ground plane
// (it would find nothing there); when the arm drops it back, the ground must still stop it.
TEST(PlantTest, HeldBoxDroppedByTheArmIsStoppedByTheGround) {
  const scenario::Scenario scenario = sec5();
  Plant plant(scenario);
  plant.set_agent_state(kA1, with_theta(plant.q(kA1), 0.2), Eigen::VectorXd::Zero(3));
  ASSERT_GT(plant.object_pose(kO1).translation().z(), 0.15);  // 0.1 m clear of the ground
  double lowest = plant.object_pose(kO1).translation().z();
  for (long s = 0; s < std::lround(1.0 / plant.dt()); ++s) {
    for (int i : {kA2, kA3}) plant.set_torques(i, plant.gravity_compensation(i));
    plant.set_torques(kA1, Eigen::VectorXd::Zero(3));  // the arm falls with the box
    plant.step();
    lowest = std::min(lowest, plant.object_pose(kO1).translation().z());
  }
  const double z = plant.object_pose(kO1).translation().z();
  std::cout << "[ measured ] held cube dropped from 0.1 m: lowest centre z = " << lowest << " m, after 1 s " << z << " m\n";
  // The 0.1 m cube rests with its centre at 0.05 m; velocity-level contacts leave the overshoot of the
  // impact step (about a millimetre at ~1.4 m/s). Without the ground it would fall through.
  EXPECT_GT(lowest, 0.05 - 5e-3);
  EXPECT_LT(z, 0.05 + 5e-3);
}

TEST(PlantTest, ContactsReportPenetratingAgentsByName) {
  const scenario::Scenario scenario = sec5();
  Plant plant(scenario);
  step_with_gravity_compensation(plant, 0.01);
  // At rest nothing touches: the object lies on the ground (excluded) and is held by a1 (excluded).
  EXPECT_TRUE(plant.contacts().empty());
  // Park a2 with its base 0.3 m beside a3's: the two base spheres (r = 0.26 m) overlap by 0.22 m.
  Eigen::VectorXd q2 = plant.q(kA3);
  q2[1] += 0.3;
  plant.set_agent_state(kA2, q2, Eigen::VectorXd::Zero(3));
  plant.step();
  const std::vector<Contact> contacts = plant.contacts();
  ASSERT_FALSE(contacts.empty());
  bool bases = false;
  for (const Contact& c : contacts) {
    EXPECT_GT(c.penetration, 0);
    EXPECT_NE(c.name_a, "ground");
    if (c.name_a == "a2/base" && c.name_b == "a3/base") {
      bases = true;
      EXPECT_NEAR(c.penetration, 2 * 0.2598076211353316 - 0.3, 0.01);  // less whatever they moved in 1 ms
    }
  }
  EXPECT_TRUE(bases);
}

// Bullet simulates each rigid group (links joined by fixed joints) as one link with one collider;
// contacts must still name the chain link whose ellipsoid touches. a2's boom is fixed to its base.
TEST(PlantTest, ContactsNameTheLinkInsideARigidGroup) {
  const scenario::Scenario scenario = sec5();
  Plant plant(scenario);
  plant.detach(kA1);
  // o1's 0.1 m box just beyond the outer boom sphere of a2 (centre 0.225 m ahead of the base's and
  // 0.325 m up, r = 0.083 m), overlapping it by 7 cm; its nearest point is 0.287 m from the base
  // sphere's centre (r = 0.26 m).
  Pose X_WO = Pose::Identity();
  X_WO.translation() << plant.q(kA2)[0] + 0.285, plant.q(kA2)[1], 0.365;
  plant.set_object_pose(kO1, X_WO);
  const int boom_link = scenario.agents[kA2].chain->link_index("boom");
  plant.step();
  bool boom = false;
  for (const Contact& c : plant.contacts()) {
    EXPECT_NE(c.name_a, "a2/base");  // the base sphere is not touched
    boom = boom || (c.name_a == "a2/boom" && c.name_b == "o1" && c.a.link == boom_link);
  }
  EXPECT_TRUE(boom);
}

// An agent gets its load link at its first grasp: its multibody is rebuilt mid-motion. The rebuild
// must keep the state exactly, and the massless load link left after a release must not change the
// agent's dynamics.
TEST(PlantTest, GraspRebuildsKeepTheStateAndChangeNothing) {
  const scenario::Scenario scenario = sec5();
  Plant reference(scenario), rebuilt(scenario);
  Pose far = Pose::Identity();
  far.translation() << 0, -8, 0.05;  // o1 on the ground, far from every agent
  for (Plant* plant : {&reference, &rebuilt}) {
    plant->detach(kA1);
    plant->set_object_pose(kO1, far);
  }
  const auto drive = [](Plant& plant) {  // a2 accelerates along x and swings its arm
    for (int i = 0; i < plant.num_agents(); ++i) plant.set_torques(i, plant.gravity_compensation(i));
    plant.set_torques(kA2, plant.gravity_compensation(kA2) + Eigen::Vector3d(20, -10, 2));
    plant.step();
  };
  for (int s = 0; s < 200; ++s) {
    drive(reference);
    drive(rebuilt);
  }
  const Eigen::VectorXd q = rebuilt.q(kA2), qd = rebuilt.qd(kA2);
  ASSERT_GT(qd.norm(), 0.1);  // moving
  rebuilt.attach(kA2, kO1);  // a2's grasp: rebuilt with a load link (o1's)
  EXPECT_EQ(rebuilt.q(kA2), q);  // exactly
  EXPECT_EQ(rebuilt.qd(kA2), qd);
  rebuilt.detach(kA2);  // rebuilt without it
  EXPECT_EQ(rebuilt.q(kA2), q);
  EXPECT_EQ(rebuilt.qd(kA2), qd);
  double worst = 0;
  for (int s = 0; s < 1000; ++s) {
    drive(reference);
    drive(rebuilt);
    worst = std::max(worst, (rebuilt.q(kA2) - reference.q(kA2)).cwiseAbs().maxCoeff());
    worst = std::max(worst, (rebuilt.qd(kA2) - reference.qd(kA2)).cwiseAbs().maxCoeff());
  }
  std::cout << "[ measured ] a2 after a grasp and release vs never grasping, 1 s: max |Δq|, |Δq̇| = " << worst << "\n";
  // Exactly the same dynamics (the rebuilds keep the state bit for bit, and the link that was added
  // massless is gone again).
  EXPECT_EQ(worst, 0.0);
}

// A general serial chain (tests/dynamics/data/skew_arm.urdf: rotated joint and inertial frames,
// off-axis joints, full inertia tensors) replaces a2: Bullet's model of it must have Ferry's B and g.
TEST(PlantTest, GeneralChainHasFerrysMassMatrixAndGravityVector) {
  scenario::Scenario scenario = sec5();
  scenario::Agent& agent = scenario.agents[kA2];
  agent.chain = std::make_shared<geometry::KinematicChain>(
      geometry::KinematicChain::load_urdf(FERRY_SOURCE_DIR "/tests/dynamics/data/skew_arm.urdf"));
  ASSERT_EQ(agent.chain->num_positions(), 4);
  agent.base_x = 0;
  agent.base_y = 1;
  agent.park_offset = Eigen::Vector4d(0, 0, 0.3, -0.5);
  agent.carry_offset = agent.park_offset;
  PlantOptions no_gravity;
  no_gravity.gravity = Vec3::Zero();
  // Bullet's step feeds the velocity it has just produced into velocity-dependent (Coriolis) terms,
  // which adds an O(dt²) relative term to the one-step response: measured 5e-6 at dt = 1 ms and 5e-8 at
  // 0.1 ms for this chain (the paper agent's is far smaller). At 10 µs it is below round-off level.
  no_gravity.dt = 1e-5;
  for (const Eigen::Vector4d& joints : {Eigen::Vector4d(0.1, -0.2, 0.3, -0.5), Eigen::Vector4d(-0.3, 0.4, 1.2, 0.9)}) {
    Plant plant(scenario, no_gravity);
    const Eigen::VectorXd q0 = plant.q(kA2) + joints;
    for (int k = 0; k < 4; ++k) {
      plant.set_agent_state(kA2, q0, Eigen::VectorXd::Zero(4));
      const Eigen::VectorXd tau = Eigen::VectorXd::Unit(4, k);
      plant.set_torques(kA2, tau);
      plant.step();
      const Eigen::VectorXd qdd_bullet = plant.qd(kA2) / plant.dt();
      const Eigen::VectorXd qdd_ferry = plant.mass_matrix(kA2).ldlt().solve(tau);
      // As for the paper agent: two exact algorithms, round-off only.
      EXPECT_LT((qdd_bullet - qdd_ferry).norm() / qdd_ferry.norm(), 1e-9) << "k = " << k;
    }
  }
  Plant plant(scenario);
  const Eigen::VectorXd q0 = plant.q(kA2) + Eigen::Vector4d(0, 0, 0.4, 0.7);
  plant.set_agent_state(kA2, q0, Eigen::VectorXd::Zero(4));
  step_with_gravity_compensation(plant, 2.0);
  const double drift = (plant.q(kA2) - q0).cwiseAbs().maxCoeff();
  std::cout << "[ measured ] general chain: max |q - q0| after 2 s of gravity compensation = " << drift << "\n";
  // Exact g and a start at rest: only integration round-off (cf. the paper agent's ≤ 2e-12).
  EXPECT_LT(drift, 1e-9);
}

// Same inputs, same trajectories, bit for bit.
TEST(PlantTest, TorquesAreClampedToTheUrdfEffortLimits) {
  const scenario::Scenario scenario = sec5();
  PlantOptions no_saturation;
  no_saturation.saturate_torques = false;
  Plant commanded(scenario), at_limit(scenario), unclamped(scenario, no_saturation);
  EXPECT_EQ(commanded.effort_limits(kA2), Eigen::Vector3d(1000, 1000, 100));  // paper_agent.urdf's <limit effort>
  EXPECT_TRUE(std::isinf(unclamped.effort_limits(kA2)[2]));
  // 5 kN on x and −500 N·m on θ are beyond the limits; 10 N on y is not.
  const Eigen::Vector3d excessive(5000, 10, -500), clamped(1000, 10, -100);
  for (int s = 0; s < 20; ++s) {
    commanded.set_torques(kA2, excessive);
    at_limit.set_torques(kA2, clamped);
    unclamped.set_torques(kA2, excessive);
    commanded.step();
    at_limit.step();
    unclamped.step();
  }
  EXPECT_EQ(commanded.q(kA2), at_limit.q(kA2));    // what was applied is exactly the clamped torque
  EXPECT_EQ(commanded.qd(kA2), at_limit.qd(kA2));
  EXPECT_EQ(commanded.torques(kA2), excessive);     // the command itself is kept as given
  EXPECT_EQ(commanded.saturated_steps(kA2), 20);
  EXPECT_EQ(at_limit.saturated_steps(kA2), 0);      // a torque exactly at the limit is not clamped
  EXPECT_EQ(commanded.saturated_steps(kA1), 0);
  EXPECT_GT(unclamped.qd(kA2)[0], 4 * commanded.qd(kA2)[0]);  // unclamped, 5 kN accelerates 5 times as fast
}

// coop_transport.yaml's bar lies free in bay_a: a 0.08 x 1 x 0.16 m box along y centred at
// (-3.7, -4, 0.08); its corner edge nearest to (+x, +y) is at (-3.66, -3.5). a1 starts in bay_a too.
constexpr int kBar = 0;
const Eigen::Vector2d kBarCorner(-3.66, -3.5);

scenario::Scenario coop_transport() {
  return scenario::load_scenario(FERRY_ASSETS_DIR "/scenarios/coop_transport.yaml");
}

bool poses_identical(const Pose& a, const Pose& b) { return a.matrix() == b.matrix(); }

// a1's base sphere (r = 0.26 m, centre 0.15 m above the ground) passes the bar's corner edge diagonally
// at 0.30 m: its bounding box overlaps the bar's by ~5 cm on x and y, so Bullet pairs the two bodies,
// but no contact point forms. A sleeping bar used to be woken by the pair alone and then tipped.
TEST(PlantTest, RestingObjectKeepsItsPoseWhileABasePassesNextToIt) {
  const scenario::Scenario scenario = coop_transport();
  Plant plant(scenario);
  const Pose X_WO_before = plant.object_pose(kBar);
  const Eigen::Vector2d closest = kBarCorner + 0.3 * Eigen::Vector2d(1, 1).normalized();
  const Eigen::Vector2d direction = Eigen::Vector2d(1, -1).normalized();
  const double speed = 0.5;  // m/s along the pass
  const long steps = std::lround(1.0 / plant.dt());
  Eigen::VectorXd q = plant.q(kA1), qd = Eigen::VectorXd::Zero(q.size());
  qd.head<2>() = speed * direction;
  for (long s = 0; s < steps; ++s) {
    q.head<2>() = closest + (s * plant.dt() - 0.5) * speed * direction;  // from 0.25 m before to 0.25 m after
    plant.set_agent_state(kA1, q, qd);
    for (int i = 0; i < plant.num_agents(); ++i) plant.set_torques(i, plant.gravity_compensation(i));
    plant.step();
    for (const Contact& c : plant.contacts()) ADD_FAILURE() << "contact " << c.name_a << " - " << c.name_b;
  }
  EXPECT_TRUE(poses_identical(plant.object_pose(kBar), X_WO_before));
  EXPECT_EQ(plant.object_twist(kBar), Vector6d::Zero());
}

// a1's base, 1 cm from the bar's +x face, is pushed against it with 100 N along −x (more than the
// bar's 31 N of ground friction): the contact is reported, and the bar, a free body again from the
// step after the first contact, is pushed along.
TEST(PlantTest, RestingObjectIsPushedByARealContact) {
  const scenario::Scenario scenario = coop_transport();
  Plant plant(scenario);
  const Pose X_WO_before = plant.object_pose(kBar);
  Eigen::VectorXd q = plant.q(kA1);
  q.head<2>() = Eigen::Vector2d(kBarCorner.x() + 0.27, -4.0);
  plant.set_agent_state(kA1, q, Eigen::VectorXd::Zero(q.size()));
  bool reported = false;
  for (long s = 0; s < std::lround(0.3 / plant.dt()); ++s) {
    for (int i = 0; i < plant.num_agents(); ++i) plant.set_torques(i, plant.gravity_compensation(i));
    Eigen::VectorXd push = plant.gravity_compensation(kA1);
    push[0] -= 100;
    plant.set_torques(kA1, push);
    plant.step();
    for (const Contact& c : plant.contacts()) reported = reported || (c.name_a == "a1/base" && c.name_b == "bar");
  }
  EXPECT_TRUE(reported);
  const double pushed = X_WO_before.translation().x() - plant.object_pose(kBar).translation().x();
  std::cout << "[ measured ] bar pushed " << pushed << " m along -x in 0.3 s\n";
  EXPECT_GT(pushed, 1e-2);
}

TEST(PlantTest, IsDeterministic) {
  const scenario::Scenario scenario = sec5();
  auto run = [&] {
    Plant plant(scenario);
    for (long s = 0; s < 1500; ++s) {
      for (int i = 0; i < plant.num_agents(); ++i) {
        Eigen::VectorXd tau = plant.gravity_compensation(i);
        tau += Eigen::Vector3d(std::sin(0.01 * s + i), std::cos(0.013 * s), 0.5 * std::sin(0.02 * s));
        plant.set_torques(i, tau);
      }
      if (s == 700) plant.detach(kA1);
      plant.step();
    }
    std::vector<double> state;
    for (int i = 0; i < plant.num_agents(); ++i) {
      for (double v : plant.q(i)) state.push_back(v);
      for (double v : plant.qd(i)) state.push_back(v);
    }
    const Pose X_WO = plant.object_pose(kO1);
    for (int k = 0; k < 16; ++k) state.push_back(X_WO.matrix()(k / 4, k % 4));
    return state;
  };
  EXPECT_EQ(run(), run());
}

}  // namespace
}  // namespace ferry::dynamics
