// The verifier's own URDF reading and forward kinematics (verify/internal/urdf_model.h) against
// geometry::KinematicChain, which the controller uses: the same link poses to 1e-12 on random
// configurations of every bundled and test model, the same limits, and a mass matrix whose kinetic
// energy matches the one from geometry's Jacobians.
#include "verify/internal/urdf_model.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <random>

#include "geometry/kinematic_chain.h"

namespace ferry::verify::internal {
namespace {

// Every URDF shipped with Ferry or used by its tests, except the deliberately broken ones.
std::vector<std::filesystem::path> models() {
  std::vector<std::filesystem::path> found;
  for (const char* root : {FERRY_ASSETS_DIR, FERRY_SOURCE_DIR "/tests"})
    for (const auto& entry : std::filesystem::recursive_directory_iterator(root))
      if (entry.path().extension() == ".urdf" && entry.path().parent_path().filename() != "bad_inputs")
        found.push_back(entry.path());
  std::sort(found.begin(), found.end());
  return found;
}

Eigen::VectorXd random_q(const geometry::KinematicChain& chain, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  Eigen::VectorXd q(chain.num_positions());
  for (int i = 0; i < q.size(); ++i) q[i] = 3.0 * unit(rng);
  return q;
}

TEST(UrdfModel, LinkPosesMatchGeometryOnEveryModel) {
  const std::vector<std::filesystem::path> files = models();
  ASSERT_GE(files.size(), 4u);  // the agent, the cube, the skew arm, the branching tree
  std::mt19937_64 rng(13);
  for (const std::filesystem::path& file : files) {
    SCOPED_TRACE(file.string());
    const geometry::KinematicChain chain = geometry::KinematicChain::load_urdf(file);
    const UrdfModel model = UrdfModel::read(file);
    ASSERT_EQ(model.num_positions(), chain.num_positions());
    ASSERT_EQ(model.links().size(), chain.links().size());
    for (int i = 0; i < chain.num_positions(); ++i) {
      const geometry::Joint& theirs = chain.joint_of_position(i);
      const UrdfJoint& ours = model.joint_of_position(i);
      EXPECT_EQ(ours.name, theirs.name);
      if (theirs.lower > -1e300) {
        EXPECT_EQ(ours.lower, theirs.lower);
      }
      if (theirs.upper < 1e300) {
        EXPECT_EQ(ours.upper, theirs.upper);
      }
      EXPECT_EQ(ours.effort, theirs.effort);
    }
    std::vector<Pose> X_WL;
    double worst = 0;
    for (int trial = 0; trial < 500; ++trial) {
      const Eigen::VectorXd q = random_q(chain, rng);
      Pose X_WR = Pose::Identity();
      X_WR.translation() = Eigen::Vector3d::Random();
      X_WR.linear() = Eigen::Quaterniond::UnitRandom().toRotationMatrix();
      const std::vector<geometry::Pose> expected = chain.link_poses(q, X_WR);
      model.link_poses(q, X_WL, X_WR);
      for (std::size_t l = 0; l < chain.links().size(); ++l) {
        const int ours = model.link_index(chain.links()[l].name);
        ASSERT_GE(ours, 0);
        worst = std::max(worst, (X_WL[ours].matrix() - expected[l].matrix()).cwiseAbs().maxCoeff());
      }
    }
    EXPECT_LE(worst, 1e-12);
  }
}

TEST(UrdfModel, KineticEnergyMatchesGeometryJacobians) {
  std::mt19937_64 rng(14);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  for (const std::filesystem::path& file : models()) {
    SCOPED_TRACE(file.string());
    const geometry::KinematicChain chain = geometry::KinematicChain::load_urdf(file);
    const UrdfModel model = UrdfModel::read(file);
    for (int trial = 0; trial < 100; ++trial) {
      const Eigen::VectorXd q = random_q(chain, rng);
      Eigen::VectorXd qd(q.size());
      for (int i = 0; i < qd.size(); ++i) qd[i] = 2.0 * unit(rng);
      const std::vector<geometry::Pose> X_WL = chain.link_poses(q);
      double expected = 0;  // Σ ½ m |v_Cm|² + ½ ωᵀ I_W ω, per link
      for (std::size_t l = 0; l < chain.links().size(); ++l) {
        const geometry::Inertial& inertial = chain.links()[l].inertial;
        const Eigen::Vector3d p_W = X_WL[l] * inertial.p_LCm;
        const Eigen::Matrix<double, 6, 1> twist = chain.jacobian(q, X_WL, static_cast<int>(l), p_W) * qd;
        const Eigen::Matrix3d R = X_WL[l].linear();
        expected += 0.5 * inertial.mass * twist.head<3>().squaredNorm() +
                    0.5 * twist.tail<3>().dot(R * inertial.I_Cm_L * R.transpose() * twist.tail<3>());
      }
      const double ours = 0.5 * qd.dot(model.mass_matrix(q) * qd);
      EXPECT_NEAR(ours, expected, 1e-12 * (1.0 + expected));
      std::vector<Pose> X_WL_scratch;
      EXPECT_NEAR(model.kinetic_energy(q, qd, {}, X_WL_scratch), expected, 1e-12 * (1.0 + expected));
    }
  }
}

}  // namespace
}  // namespace ferry::verify::internal
