#include "geometry/kinematic_chain.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>

#include "common/errors.h"

#include "support/scratch_folder.h"

namespace ferry::geometry {
namespace {

namespace fs = std::filesystem;
using ::testing::AllOf;
using ::testing::HasSubstr;

fs::path test_folder() {
  static const test::ScratchFolder folder("kinematic_chain_test");
  return folder.path();
}

fs::path write_file(const std::string& name, const std::string& text) {
  const fs::path path = test_folder() / name;
  std::ofstream(path) << text;
  return path;
}

// world →(prismatic x, axis x)→ slider →(revolute a, axis z, 0.5 m up)→ l1 →(revolute b, axis y,
// 1 m along x, yaw π/2)→ l2 →(fixed, 0.5 m along x)→ tool.
const char* const kArmUrdf = R"(<?xml version="1.0"?>
<robot name="arm">
  <link name="world"/>
  <link name="slider">
    <inertial><origin xyz="0 0 0.1" rpy="0 0 1.5707963267948966"/><mass value="2"/>
      <inertia ixx="0.1" ixy="0" ixz="0" iyy="0.2" iyz="0" izz="0.3"/></inertial>
    <collision><geometry><box size="0.2 0.4 0.6"/></geometry></collision>
    <visual><geometry><box size="0.2 0.4 0.6"/></geometry><material name="red"><color rgba="1 0 0 1"/></material></visual>
  </link>
  <link name="l1">
    <collision><origin xyz="0.5 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.05" length="1.0"/></geometry></collision>
  </link>
  <link name="l2">
    <collision><origin xyz="0.25 0 0"/><geometry><sphere radius="0.1"/></geometry></collision>
    <collision><origin xyz="0.5 0 0"/><geometry><sphere radius="0.05"/></geometry></collision>
  </link>
  <link name="tool">
    <collision><geometry><sphere radius="0.3"/></geometry></collision>
    <ferry_ellipsoid xyz="0.1 0 0" rpy="0 0 0" radii="0.2 0.1 0.05"/>
  </link>
  <joint name="x" type="prismatic">
    <parent link="world"/><child link="slider"/><axis xyz="1 0 0"/>
    <limit lower="-5" upper="5" effort="100" velocity="2"/>
  </joint>
  <joint name="a" type="continuous">
    <parent link="slider"/><child link="l1"/><origin xyz="0 0 0.5"/><axis xyz="0 0 1"/>
  </joint>
  <joint name="b" type="revolute">
    <parent link="l1"/><child link="l2"/><origin xyz="1 0 0" rpy="0 0 1.5707963267948966"/><axis xyz="0 1 0"/>
    <limit lower="-2" upper="2" effort="10" velocity="1"/>
  </joint>
  <joint name="tool_mount" type="fixed">
    <parent link="l2"/><child link="tool"/><origin xyz="0.5 0 0"/>
  </joint>
</robot>
)";

KinematicChain load_arm() { return KinematicChain::load_urdf(write_file("arm.urdf", kArmUrdf)); }

Mat3 rot_z(double angle) { return Eigen::AngleAxisd(angle, Vec3::UnitZ()).toRotationMatrix(); }
Mat3 rot_y(double angle) { return Eigen::AngleAxisd(angle, Vec3::UnitY()).toRotationMatrix(); }

TEST(KinematicChain, LoadsStructureLimitsAndCollisionEllipsoids) {
  const KinematicChain chain = load_arm();
  EXPECT_EQ(chain.name(), "arm");
  ASSERT_EQ(chain.num_positions(), 3);
  ASSERT_EQ(chain.links().size(), 5u);
  EXPECT_EQ(chain.links()[0].name, "world");
  EXPECT_EQ(chain.joint_of_position(0).name, "x");
  EXPECT_EQ(chain.joint_of_position(1).name, "a");
  EXPECT_EQ(chain.joint_of_position(2).name, "b");
  EXPECT_EQ(chain.joint_of_position(0).type, JointType::kPrismatic);
  EXPECT_EQ(chain.joint_of_position(1).type, JointType::kRevolute);
  EXPECT_EQ(chain.joint_of_position(1).upper, 1e300);  // continuous: revolute without limits
  EXPECT_EQ(chain.joint_of_position(2).lower, -2.0);
  EXPECT_EQ(chain.joint_of_position(0).effort, 100.0);
  EXPECT_EQ(chain.links()[chain.end_effector_link()].name, "tool");  // last leaf, no extension element

  // Box 0.2 × 0.4 × 0.6 → MVEE half-extents · √3.
  const Link& slider = chain.links()[chain.link_index("slider")];
  ASSERT_EQ(slider.ellipsoids_L.size(), 1u);
  EXPECT_TRUE(slider.ellipsoids_L[0].semi_axes().isApprox(std::sqrt(3.0) * Vec3(0.1, 0.2, 0.3), 1e-15));
  EXPECT_EQ(slider.visuals.size(), 1u);
  EXPECT_EQ(slider.visuals[0].rgba, Eigen::Vector4d(1, 0, 0, 1));
  EXPECT_DOUBLE_EQ(slider.inertial.mass, 2.0);
  // The inertial frame is yawed by π/2: ixx and iyy swap in the link frame.
  EXPECT_NEAR(slider.inertial.I_Cm_L(0, 0), 0.2, 1e-15);  // ulps of 0.3 kg·m²
  EXPECT_NEAR(slider.inertial.I_Cm_L(1, 1), 0.1, 1e-15);
  EXPECT_NEAR(slider.inertial.I_Cm_L(2, 2), 0.3, 1e-15);
  EXPECT_EQ(slider.inertial.p_LCm, Vec3(0, 0, 0.1));

  // Cylinder r = 0.05, L = 1 along the pitched z axis → (r√1.5, r√1.5, L/2·√3).
  const Link& l1 = chain.links()[chain.link_index("l1")];
  ASSERT_EQ(l1.ellipsoids_L.size(), 1u);
  EXPECT_TRUE(l1.ellipsoids_L[0].semi_axes().isApprox(Vec3(0.05 * std::sqrt(1.5), 0.05 * std::sqrt(1.5),
                                                           0.5 * std::sqrt(3.0)), 1e-15));
  EXPECT_TRUE((l1.ellipsoids_L[0].rotation() * Vec3::UnitZ()).isApprox(Vec3::UnitX(), 1e-15));
  EXPECT_EQ(l1.ellipsoids_L[0].center(), Vec3(0.5, 0, 0));

  EXPECT_EQ(chain.links()[chain.link_index("l2")].ellipsoids_L.size(), 2u);
  // <ferry_ellipsoid> replaces the collision sphere of the tool.
  const Link& tool = chain.links()[chain.link_index("tool")];
  ASSERT_EQ(tool.ellipsoids_L.size(), 1u);
  EXPECT_EQ(tool.ellipsoids_L[0].semi_axes(), Vec3(0.2, 0.1, 0.05));
  EXPECT_EQ(chain.num_ellipsoids(), 5);
  EXPECT_DOUBLE_EQ(chain.total_mass(), 2.0);
  ASSERT_EQ(chain.ellipsoid_ids().size(), 5u);
  EXPECT_EQ(chain.ellipsoid_ids()[2].link, chain.link_index("l2"));
  EXPECT_EQ(chain.ellipsoid_ids()[2].index, 0);
}

TEST(KinematicChain, ForwardKinematicsMatchesHandComputedPoses) {
  const KinematicChain chain = load_arm();
  const double x = 0.3, a = 0.7, b = -0.4;
  const std::vector<Pose> X_WL = chain.link_poses(Eigen::Vector3d(x, a, b));
  // By hand: tool origin = (x, 0, 0.5) + Rz(a)·[(1, 0, 0) + Rz(π/2)·Ry(b)·(0.5, 0, 0)], with
  // Rz(π/2)·Ry(b)·(0.5, 0, 0) = (0, 0.5 cos b, −0.5 sin b).
  const Vec3 p_WTool(x + std::cos(a) - 0.5 * std::cos(b) * std::sin(a), std::sin(a) + 0.5 * std::cos(b) * std::cos(a),
                     0.5 - 0.5 * std::sin(b));
  const Mat3 R_WTool = rot_z(a + M_PI / 2) * rot_y(b);
  const Pose& X_WTool = X_WL[chain.link_index("tool")];
  // Each pose is a product of four rotations and translations of ~1 m: a few ulps each.
  constexpr double kTolerance = 1e-14;
  EXPECT_LT((X_WTool.translation() - p_WTool).norm(), kTolerance);
  EXPECT_LT((X_WTool.linear() - R_WTool).norm(), kTolerance);
  EXPECT_LT((X_WL[chain.link_index("l1")].translation() - Vec3(x, 0, 0.5)).norm(), kTolerance);
  EXPECT_LT((X_WL[chain.link_index("slider")].translation() - Vec3(x, 0, 0)).norm(), kTolerance);

  // The root can be placed anywhere.
  Pose X_WR = Pose::Identity();
  X_WR.translation() = Vec3(1, 2, 3);
  const std::vector<Pose> shifted = chain.link_poses(Eigen::Vector3d(x, a, b), X_WR);
  EXPECT_LT((shifted[chain.link_index("tool")].translation() - p_WTool - Vec3(1, 2, 3)).norm(), kTolerance);

  const std::vector<Ellipsoid> posed = chain.posed_ellipsoids(X_WL);
  ASSERT_EQ(posed.size(), 5u);
  EXPECT_LT((posed.back().center() - (p_WTool + R_WTool * Vec3(0.1, 0, 0))).norm(), kTolerance);
  EXPECT_THROW(chain.link_poses(Eigen::Vector2d(0, 0)), InputError);
}

// ω from two rotations: R(q + h) R(q − h)ᵀ ≈ exp(2h [ω]×).
Vec3 angular_velocity_fd(const Mat3& R_plus, const Mat3& R_minus, double h) {
  const Eigen::AngleAxisd delta(R_plus * R_minus.transpose());
  return delta.axis() * delta.angle() / (2 * h);
}

TEST(KinematicChain, JacobianMatchesCentralDifferences) {
  const KinematicChain chain = load_arm();
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> angle(-2.0, 2.0);
  const int tool = chain.link_index("tool");
  const Vec3 p_Tool(0.1, 0.2, 0.3);
  // Central differences err by O(h²)·|∂³p| ≈ 1e-12·(~2 m) from truncation and ε·|p|/h ≈ 2e-16·3/1e-6 ≈
  // 6e-10 from rounding; 1e-8 covers both with margin, while any wrong column is off by O(0.1).
  constexpr double kStep = 1e-6, kTolerance = 1e-8;
  for (int k = 0; k < 20; ++k) {
    const Eigen::Vector3d q(angle(rng), angle(rng), angle(rng));
    const std::vector<Pose> X_WL = chain.link_poses(q);
    const Vec3 p_W = X_WL[tool] * p_Tool;
    const Eigen::Matrix<double, 6, Eigen::Dynamic> J = chain.jacobian(q, X_WL, tool, p_W);
    ASSERT_EQ(J.cols(), 3);
    for (int i = 0; i < 3; ++i) {
      Eigen::Vector3d q_plus = q, q_minus = q;
      q_plus[i] += kStep;
      q_minus[i] -= kStep;
      const Pose X_plus = chain.link_poses(q_plus)[tool], X_minus = chain.link_poses(q_minus)[tool];
      const Vec3 linear = (X_plus * p_Tool - X_minus * p_Tool) / (2 * kStep);
      const Vec3 angular = angular_velocity_fd(X_plus.linear(), X_minus.linear(), kStep);
      EXPECT_LT((J.block<3, 1>(0, i) - linear).norm(), kTolerance) << "column " << i << " q " << q.transpose();
      EXPECT_LT((J.block<3, 1>(3, i) - angular).norm(), kTolerance) << "column " << i << " q " << q.transpose();
    }
  }
  // A link before the revolute joints only moves with x.
  const Eigen::Vector3d q(0.1, 0.2, 0.3);
  const std::vector<Pose> X_WL = chain.link_poses(q);
  const auto J_slider = chain.jacobian(q, X_WL, chain.link_index("slider"), X_WL[1].translation());
  EXPECT_EQ(J_slider.col(0), (Eigen::Matrix<double, 6, 1>() << 1, 0, 0, 0, 0, 0).finished());
  EXPECT_TRUE(J_slider.rightCols(2).isZero());
}

// The in-place overloads (per-step callers reuse their buffers): a buffer left over from another
// configuration or another size must give what an empty one gives, bit for bit.
TEST(KinematicChain, InPlaceOverloadsIgnoreWhatTheBuffersHeld) {
  const KinematicChain chain = load_arm();
  const Eigen::Vector3d q_before(0.7, -1.1, 0.4), q(0.1, 0.2, 0.3);
  std::vector<Pose> X_WL(chain.links().size() + 3, Pose(Eigen::Translation3d(5, 5, 5)));  // wrong size, junk
  chain.link_poses(q, Pose::Identity(), X_WL);
  std::vector<Pose> fresh_X_WL;
  chain.link_poses(q, Pose::Identity(), fresh_X_WL);
  ASSERT_EQ(X_WL.size(), chain.links().size());
  for (size_t l = 0; l < X_WL.size(); ++l) EXPECT_EQ(X_WL[l].matrix(), fresh_X_WL[l].matrix()) << "link " << l;

  // The tool's Jacobian fills every column; the slider's, written over it, must leave only column 0.
  const int tool = chain.link_index("tool"), slider = chain.link_index("slider");
  const std::vector<Pose> X_WL_before = chain.link_poses(q_before);
  Eigen::Matrix<double, 6, Eigen::Dynamic> J;
  chain.jacobian(q_before, X_WL_before, tool, X_WL_before[tool].translation(), J);
  ASSERT_FALSE(J.rightCols(2).isZero());
  chain.jacobian(q, X_WL, slider, X_WL[slider].translation(), J);
  EXPECT_EQ(J.col(0), (Eigen::Matrix<double, 6, 1>() << 1, 0, 0, 0, 0, 0).finished());
  EXPECT_TRUE(J.rightCols(2).isZero());

  // J_vᵀ f without forming J: bit for bit the product of the formed J's linear rows, into a junk buffer.
  const Eigen::Vector3d f(0.3, -1.7, 2.9);
  Eigen::VectorXd tau = Eigen::VectorXd::Constant(7, 42.0);
  for (const int link : {tool, slider}) {
    chain.linear_jacobian_transpose_times(X_WL, link, X_WL[tool].translation(), f, tau);
    chain.jacobian(q, X_WL, link, X_WL[tool].translation(), J);
    const Eigen::VectorXd expected = J.topRows<3>().transpose() * f;
    EXPECT_EQ(tau, expected) << "link " << link;
  }
}

// Every rejected URDF names the file and the offending element.
void expect_rejected(const std::string& name, const std::string& urdf, const std::string& element,
                     const std::string& problem) {
  const fs::path path = write_file(name, urdf);
  try {
    KinematicChain::load_urdf(path);
    ADD_FAILURE() << name << " was accepted";
  } catch (const InputError& error) {
    EXPECT_THAT(error.what(), AllOf(HasSubstr(path.string()), HasSubstr(element), HasSubstr(problem))) << name;
  }
}

std::string robot(const std::string& body) { return "<robot name=\"bad\">\n" + body + "\n</robot>\n"; }
std::string joint(const std::string& name, const std::string& type, const std::string& parent,
                  const std::string& child, const std::string& extra = "") {
  return "<joint name=\"" + name + "\" type=\"" + type + "\"><parent link=\"" + parent + "\"/><child link=\"" +
         child + "\"/>" + extra + "</joint>";
}

TEST(KinematicChain, RejectsBadUrdfsWithMessagesNamingFileAndElement) {
  expect_rejected("cycle.urdf",
                  robot("<link name=\"a\"/><link name=\"b\"/><link name=\"c\"/>" + joint("j1", "fixed", "a", "b") +
                        joint("j2", "fixed", "b", "c") + joint("j3", "fixed", "c", "b")),
                  "joint 'j3'", "already has parent joint 'j1'");
  expect_rejected("loop.urdf",
                  robot("<link name=\"a\"/><link name=\"b\"/>" + joint("j1", "fixed", "a", "b") +
                        joint("j2", "fixed", "b", "a")),
                  "no root link", "cycle");
  expect_rejected("detached_cycle.urdf",
                  robot("<link name=\"a\"/><link name=\"b\"/><link name=\"c\"/>" + joint("j1", "fixed", "b", "c") +
                        joint("j2", "fixed", "c", "b")),
                  "link 'b'", "not connected to the root link 'a'");
  expect_rejected("two_roots.urdf", robot("<link name=\"a\"/><link name=\"b\"/>"), "link 'b'", "several root links");
  expect_rejected("planar.urdf", robot("<link name=\"a\"/><link name=\"b\"/>" + joint("p", "planar", "a", "b")),
                  "joint 'p'", "'planar' is not supported");
  expect_rejected("floating.urdf",
                  robot("<link name=\"a\"/><link name=\"b\"/>" + joint("f", "floating", "a", "b")), "joint 'f'",
                  "'floating' is not supported");
  expect_rejected("unknown_type.urdf",
                  robot("<link name=\"a\"/><link name=\"b\"/>" + joint("s", "spherical", "a", "b")), "joint 's'",
                  "unknown type 'spherical'");
  expect_rejected("missing_child.urdf", robot("<link name=\"a\"/>" + joint("j", "fixed", "a", "ghost")), "joint 'j'",
                  "child link 'ghost' does not exist");
  expect_rejected("no_limits.urdf",
                  robot("<link name=\"a\"/><link name=\"b\"/>" + joint("r", "revolute", "a", "b", "<axis xyz=\"0 0 1\"/>")),
                  "r", "limits");
  expect_rejected("negative_mass.urdf",
                  robot("<link name=\"a\"><inertial><mass value=\"-1\"/><inertia ixx=\"1\" ixy=\"0\" ixz=\"0\" "
                        "iyy=\"1\" iyz=\"0\" izz=\"1\"/></inertial></link>"),
                  "link 'a'", "mass");
  expect_rejected("nan_mass.urdf",
                  robot("<link name=\"a\"><inertial><mass value=\"nan\"/><inertia ixx=\"1\" ixy=\"0\" ixz=\"0\" "
                        "iyy=\"1\" iyz=\"0\" izz=\"1\"/></inertial></link>"),
                  "a", "mass");
  expect_rejected("indefinite_inertia.urdf",
                  robot("<link name=\"a\"><inertial><mass value=\"1\"/><inertia ixx=\"1\" ixy=\"2\" ixz=\"0\" "
                        "iyy=\"1\" iyz=\"0\" izz=\"1\"/></inertial></link>"),
                  "link 'a'", "positive definite");
  expect_rejected("package_mesh.urdf",
                  robot("<link name=\"a\"><visual><geometry><mesh filename=\"package://robot/m.stl\"/></geometry>"
                        "</visual></link>"),
                  "link 'a'", "package://");
  expect_rejected("missing_mesh.urdf",
                  robot("<link name=\"a\"><collision><geometry><mesh filename=\"meshes/none.stl\"/></geometry>"
                        "</collision></link>"),
                  "link 'a'", "none.stl: file not found");
  expect_rejected("bad_radii.urdf", robot("<link name=\"a\"><ferry_ellipsoid radii=\"0.1 -0.2 0.1\"/></link>"),
                  "<ferry_ellipsoid> of link 'a'", "radii must be > 0");
  expect_rejected("short_radii.urdf", robot("<link name=\"a\"><ferry_ellipsoid radii=\"0.1 0.2\"/></link>"),
                  "<ferry_ellipsoid> of link 'a'", "three finite numbers");
  expect_rejected("bad_end_effector.urdf", robot("<link name=\"a\"/><ferry_end_effector link=\"hand\"/>"),
                  "<ferry_end_effector>", "link 'hand' does not exist");
  expect_rejected("not_xml.urdf", "<robot name=\"x\"><link name=\"a\"></robot>", "not_xml.urdf:", "not well-formed");
  expect_rejected("limits_reversed.urdf",
                  robot("<link name=\"a\"/><link name=\"b\"/>" +
                        joint("r", "revolute", "a", "b",
                              "<axis xyz=\"0 0 1\"/><limit lower=\"1\" upper=\"-1\" effort=\"1\" velocity=\"1\"/>")),
                  "joint 'r'", "exceeds upper");
  try {
    KinematicChain::load_urdf(test_folder() / "does_not_exist.urdf");
    ADD_FAILURE() << "a missing file was accepted";
  } catch (const InputError& error) {
    EXPECT_THAT(error.what(), HasSubstr("does_not_exist.urdf"));
  }
}

TEST(KinematicChain, ExtensionEndEffectorAndRelativeMeshPaths) {
  fs::create_directories(test_folder() / "meshes");
  write_file("meshes/shell.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  const KinematicChain chain = KinematicChain::load_urdf(write_file(
      "relative_mesh.urdf",
      robot("<link name=\"a\"><visual><geometry><mesh filename=\"meshes/shell.obj\" scale=\"2 2 2\"/></geometry>"
            "</visual><ferry_ellipsoid radii=\"0.1 0.1 0.1\"/></link><link name=\"b\"/><link name=\"c\"/>" +
            joint("j1", "fixed", "a", "b") + joint("j2", "fixed", "a", "c") + "<ferry_end_effector link=\"b\"/>")));
  EXPECT_EQ(chain.links()[chain.end_effector_link()].name, "b");
  const Visual& visual = chain.links()[0].visuals.at(0);
  EXPECT_EQ(visual.shape, Visual::Shape::kMesh);
  EXPECT_EQ(visual.mesh, test_folder() / "meshes/shell.obj");
  EXPECT_EQ(visual.scale, Vec3(2, 2, 2));
  EXPECT_EQ(chain.num_positions(), 0);
}

TEST(KinematicChain, CollisionMeshesBecomeTheirEnclosingEllipsoid) {
  // A 0.3 m cube as OBJ, 12 outward triangles: its MVEE is the sphere of radius 0.15·√3 (docs/math.md §4.5).
  fs::create_directories(test_folder() / "meshes");
  write_file("meshes/cube.obj",
             "v -0.15 -0.15 -0.15\nv 0.15 -0.15 -0.15\nv -0.15 0.15 -0.15\nv 0.15 0.15 -0.15\n"
             "v -0.15 -0.15 0.15\nv 0.15 -0.15 0.15\nv -0.15 0.15 0.15\nv 0.15 0.15 0.15\n"
             "f 1 3 4\nf 1 4 2\nf 5 6 8\nf 5 8 7\nf 1 2 6\nf 1 6 5\nf 3 7 8\nf 3 8 4\nf 1 5 7\nf 1 7 3\n"
             "f 2 4 8\nf 2 8 6\n");
  const KinematicChain chain = KinematicChain::load_urdf(write_file(
      "mesh_collision.urdf",
      robot("<link name=\"a\"><collision><origin xyz=\"1 2 3\"/><geometry><mesh filename=\"meshes/cube.obj\" "
            "scale=\"1 1 2\"/></geometry></collision></link>")));
  const std::vector<Ellipsoid>& ellipsoids = chain.links()[0].ellipsoids_L;
  ASSERT_EQ(ellipsoids.size(), 1u);
  // The scaled cube is a 0.3 × 0.3 × 0.6 box: semi-axes √3·(0.15, 0.15, 0.3), up to assimp's float
  // coordinates (relative 6e-8).
  std::vector<double> axes{ellipsoids[0].semi_axes().x(), ellipsoids[0].semi_axes().y(), ellipsoids[0].semi_axes().z()};
  std::sort(axes.begin(), axes.end());
  EXPECT_NEAR(axes[0], 0.15 * std::sqrt(3.0), 1e-7);
  EXPECT_NEAR(axes[1], 0.15 * std::sqrt(3.0), 1e-7);
  EXPECT_NEAR(axes[2], 0.30 * std::sqrt(3.0), 1e-7);
  EXPECT_LT((ellipsoids[0].center() - Vec3(1, 2, 3)).norm(), 1e-7);
}

TEST(KinematicChain, PaperAgentLoadsWhenBundled) {
  const fs::path path = fs::path(FERRY_ASSETS_DIR) / "models" / "paper_agent.urdf";
  if (!fs::exists(path)) GTEST_SKIP() << path << " is not bundled yet";
  const KinematicChain agent = KinematicChain::load_urdf(path);
  ASSERT_EQ(agent.num_positions(), 3);
  EXPECT_EQ(agent.joint_of_position(0).name, "x");
  EXPECT_EQ(agent.joint_of_position(1).name, "y");
  EXPECT_EQ(agent.joint_of_position(2).name, "theta");
  EXPECT_EQ(agent.joint_of_position(0).type, JointType::kPrismatic);
  EXPECT_EQ(agent.joint_of_position(2).type, JointType::kRevolute);
  EXPECT_EQ(agent.links()[agent.end_effector_link()].name, "ee");
  EXPECT_GT(agent.num_ellipsoids(), 0);
  // The prismatic joints carry the base: at q = [x, y, θ] its origin moves by (x, y) in the plane.
  const int base = agent.link_index("base");
  ASSERT_GE(base, 0);
  const Vec3 rest = agent.link_poses(Eigen::Vector3d::Zero())[base].translation();
  const Vec3 moved = agent.link_poses(Eigen::Vector3d(1.5, -0.5, 0.3))[base].translation();
  EXPECT_LT((moved - rest - Vec3(1.5, -0.5, 0)).norm(), 1e-14);  // ulps of 2 m
}

}  // namespace
}  // namespace ferry::geometry
