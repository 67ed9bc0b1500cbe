#include "dynamics/rigid_body_terms.h"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>

namespace ferry::dynamics {
namespace {

// The paper's agent (assets/models/paper_agent.urdf): q = [x, y, θ]; the arm (2 kg, CoM 0.15 m from
// the joint, I_yy = 0.0154166667) and the end-effector (0.01 kg, 0.3 m, I = 1e-6) are the only links
// moved by θ. The masses and lengths below are that file's.
constexpr double kArmMass = 2.0, kArmCom = 0.15, kArmIyy = 0.0154166667;
constexpr double kEeMass = 0.01, kArmLength = 0.3, kEeI = 1e-6;
constexpr double kTotalMass = 0.5 + 13.5 + 2.0 + 2.0 + 0.01;

// Sums of a handful of products of O(1) numbers: round-off is a few ulps of 1e2.
constexpr double kRoundOff = 1e-12;

class RigidBodyTermsTest : public ::testing::Test {
 protected:
  geometry::KinematicChain agent = geometry::KinematicChain::load_urdf(FERRY_ASSETS_DIR "/models/paper_agent.urdf");
  geometry::KinematicChain cube = geometry::KinematicChain::load_urdf(FERRY_ASSETS_DIR "/models/cube_0.1.urdf");
};

TEST_F(RigidBodyTermsTest, GravityVectorIsTheArmMomentAboutTheJoint) {
  for (double theta : {-0.9038, 0.0, 0.4, 1.2, M_PI / 2}) {
    const Eigen::Vector3d q(1.5, -2.0, theta);
    const Eigen::VectorXd g = gravity_vector(agent, q);
    // θ > 0 raises the tip: holding the arm takes +m·g·l·cos θ.
    const double expected = 9.81 * (kArmMass * kArmCom + kEeMass * kArmLength) * std::cos(theta);
    EXPECT_NEAR(g[0], 0, kRoundOff);
    EXPECT_NEAR(g[1], 0, kRoundOff);
    EXPECT_NEAR(g[2], expected, kRoundOff) << "theta = " << theta;
  }
}

// A controller that has the link poses passes them instead of q: the same computation, bit for bit.
TEST_F(RigidBodyTermsTest, GravityVectorFromLinkPosesEqualsTheOneFromQ) {
  HeldLoad load{cube.links()[0].inertial, geometry::Pose::Identity()};
  load.X_EO.translation() << 0.05, 0.0, -0.02;
  for (double theta : {-0.9038, 0.4, 1.2}) {
    const Eigen::Vector3d q(1.5, -2.0, theta);
    EXPECT_EQ(gravity_vector(agent, agent.link_poses(q), standard_gravity(), load),
              gravity_vector(agent, q, standard_gravity(), load));
    EXPECT_EQ(gravity_vector(agent, agent.link_poses(q), standard_gravity(), std::nullopt), gravity_vector(agent, q));
  }
}

TEST_F(RigidBodyTermsTest, MassMatrixFromLinkPosesEqualsTheOneFromQ) {
  HeldLoad load{cube.links()[0].inertial, geometry::Pose::Identity()};
  load.X_EO.translation() << 0.05, 0.0, -0.02;
  Eigen::MatrixXd B = Eigen::MatrixXd::Constant(5, 2, 42.0);  // the wrong size and junk: overwritten
  for (double theta : {-0.9038, 0.4, 1.2}) {
    const Eigen::Vector3d q(1.5, -2.0, theta);
    mass_matrix(agent, q, agent.link_poses(q), load, B);
    EXPECT_EQ(B, mass_matrix(agent, q, load));
    mass_matrix(agent, q, agent.link_poses(q), std::nullopt, B);
    EXPECT_EQ(B, mass_matrix(agent, q));
  }
}

TEST_F(RigidBodyTermsTest, CoupledGravityAddsTheHeldObjectAtItsCentreOfMass) {
  HeldLoad load{cube.links()[0].inertial, geometry::Pose::Identity()};
  load.X_EO.translation() = geometry::Vec3(0.03, 0, -0.04);  // object centre 5 cm from the tip
  for (double theta : {-0.9038, 0.0, 0.8}) {
    const Eigen::Vector3d q(0.0, 0.0, theta);
    const Eigen::VectorXd free = gravity_vector(agent, q);
    const Eigen::VectorXd held = gravity_vector(agent, q, standard_gravity(), load);
    // The object's CoM lies at horizontal distance (0.3 + 0.03) cos θ + 0.04 sin θ from the joint
    // (E is the arm frame: x along the arm, z its normal rotated with θ about −y).
    const double lever = (kArmLength + 0.03) * std::cos(theta) + 0.04 * std::sin(theta);
    EXPECT_NEAR(held[2] - free[2], 0.5 * 9.81 * lever, kRoundOff) << "theta = " << theta;
    EXPECT_NEAR(held[0], 0, kRoundOff);
  }
}

TEST_F(RigidBodyTermsTest, MassMatrixOfThePaperAgent) {
  const double theta = 0.6;
  const Eigen::MatrixXd B = mass_matrix(agent, Eigen::Vector3d(0.3, 0.2, theta));
  ASSERT_EQ(B.rows(), 3);
  EXPECT_NEAR(B(0, 0), kTotalMass, kRoundOff);
  EXPECT_NEAR(B(1, 1), kTotalMass - 0.5, kRoundOff);  // the x carriage does not move along y
  EXPECT_NEAR(B(0, 1), 0, kRoundOff);
  const double B_thth = kArmIyy + kArmMass * kArmCom * kArmCom + kEeI + kEeMass * kArmLength * kArmLength;
  EXPECT_NEAR(B(2, 2), B_thth, kRoundOff);
  // Coupling x–θ: ∂(x-velocity of each CoM)/∂θ̇ = −l sin θ (the tip moves back as it rises).
  EXPECT_NEAR(B(0, 2), -(kArmMass * kArmCom + kEeMass * kArmLength) * std::sin(theta), kRoundOff);
  EXPECT_NEAR(B(1, 2), 0, kRoundOff);
  EXPECT_TRUE(B.isApprox(B.transpose(), 0));
}

TEST_F(RigidBodyTermsTest, CoupledMassMatrixIsPositiveDefiniteAndLarger) {
  HeldLoad load{cube.links()[0].inertial, geometry::Pose::Identity()};
  load.X_EO.translation() = geometry::Vec3(0.03, 0, -0.04);
  const Eigen::Vector3d q(0.0, 0.0, -0.3);
  const Eigen::MatrixXd B = mass_matrix(agent, q);
  const Eigen::MatrixXd B_bar = mass_matrix(agent, q, load);
  // Proposition 1: B̄ is positive definite; B̄ − B = Ḡᵀ M_o Ḡ is positive semidefinite.
  EXPECT_GT(Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(B_bar).eigenvalues().minCoeff(), 0);
  EXPECT_GT(Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(B_bar - B).eigenvalues().minCoeff(), -kRoundOff);
  EXPECT_NEAR(B_bar(0, 0) - B(0, 0), 0.5, kRoundOff);  // the whole object moves with x
}

// The executor's V takes the kinetic energy from the bodies' twists: it equals ½ q̇ᵀ B q̇ of the mass
// matrix, free and holding, for the paper agent and for a general chain with rotated joint frames.
TEST_F(RigidBodyTermsTest, KineticEnergyFromTwistsEqualsTheMassMatrixQuadraticForm) {
  HeldLoad load{cube.links()[0].inertial, geometry::Pose::Identity()};
  load.X_EO.translation() << 0.03, 0.01, -0.04;
  for (double theta : {-0.9038, 0.4, 1.2}) {
    const Eigen::Vector3d q(1.5, -2.0, theta), qd(0.7, -1.1, 2.3);
    for (const std::optional<HeldLoad>& held : {std::optional<HeldLoad>(), std::optional<HeldLoad>(load)}) {
      const double expected = 0.5 * qd.dot(mass_matrix(agent, q, held) * qd);
      EXPECT_NEAR(kinetic_energy(agent, q, agent.link_poses(q), qd, held), expected, kRoundOff * expected);
    }
  }
  const geometry::KinematicChain skew =
      geometry::KinematicChain::load_urdf(FERRY_SOURCE_DIR "/tests/dynamics/data/skew_arm.urdf");
  Eigen::VectorXd q(skew.num_positions()), qd(skew.num_positions());
  for (int k = 0; k < q.size(); ++k) {
    q[k] = 0.3 + 0.4 * k;
    qd[k] = 1.0 - 0.7 * k;
  }
  const double expected = 0.5 * qd.dot(mass_matrix(skew, q) * qd);
  EXPECT_GT(expected, 0.0);
  EXPECT_NEAR(kinetic_energy(skew, q, skew.link_poses(q), qd), expected, kRoundOff * expected);
}

}  // namespace
}  // namespace ferry::dynamics
