#pragma once
// The verifier's own reading of a URDF: the kinematic tree (joint origins, axes, types, limits) and the
// links' mass properties, with its own forward kinematics and mass matrix. It shares no code with
// geometry::KinematicChain (which the controller uses), so a bug in one cannot fool both; a test
// compares the two on random configurations (docs/verification.md §1).
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <filesystem>
#include <string>
#include <vector>

namespace ferry::verify::internal {

using Pose = Eigen::Isometry3d;

struct UrdfJoint {
  enum class Type { kFixed, kPrismatic, kRevolute } type = Type::kFixed;
  std::string name;
  int parent_link = -1, child_link = -1;
  Pose X_PJ = Pose::Identity();  ///< joint frame in the parent link frame (<origin>)
  Eigen::Vector3d axis_J = Eigen::Vector3d::UnitX();  ///< unit axis in the joint frame
  int q_index = -1;  ///< -1 for fixed joints
  /// <limit>: position limits (m or rad; ±inf for continuous joints or when absent), effort (N or N·m),
  /// velocity (m/s or rad/s); effort and velocity are +inf when not given.
  double lower = -INFINITY, upper = INFINITY, effort = INFINITY, velocity = INFINITY;
};

struct UrdfLink {
  std::string name;
  int parent_joint = -1;
  double mass = 0;                                 ///< kg
  Eigen::Vector3d p_LCm = Eigen::Vector3d::Zero();  ///< centre of mass in the link frame (m)
  Eigen::Matrix3d I_Cm_L = Eigen::Matrix3d::Zero();  ///< inertia about the CoM, link axes (kg·m²)
};

/// A rigid body fixed to a link (a held object): its mass properties in that link's frame.
struct AttachedInertia {
  int link = -1;
  double mass = 0;                                  ///< kg
  Eigen::Vector3d p_LCm = Eigen::Vector3d::Zero();   ///< m, in the link frame
  Eigen::Matrix3d I_Cm_L = Eigen::Matrix3d::Zero();  ///< kg·m², about the CoM, link axes
};

class UrdfModel {
 public:
  /// Reads the file (tinyxml2). Throws ferry::InputError naming the file and element on a missing or
  /// malformed element. The coordinates are the movable joints in depth-first order from the root,
  /// children in document order (docs/formats.md), as the trajectory's q columns are.
  static UrdfModel read(const std::filesystem::path& path);

  const std::string& name() const { return name_; }  ///< <robot name>
  int num_positions() const { return num_positions_; }
  const std::vector<UrdfLink>& links() const { return links_; }
  /// Topological order: a joint's parent link is the root or the child of an earlier joint.
  const std::vector<UrdfJoint>& joints() const { return joints_; }
  const UrdfJoint& joint_of_position(int i) const { return joints_[joint_of_position_[i]]; }
  int link_index(const std::string& name) const;  ///< -1 if absent

  /// X_WL of every link into X_WL (resized), the root at X_WR.
  void link_poses(const Eigen::VectorXd& q, std::vector<Pose>& X_WL, const Pose& X_WR = Pose::Identity()) const;
  /// Joint-space mass matrix B(q) = Σ_bodies m J_vᵀJ_v + J_ωᵀ I_W J_ω (Jacobians of the bodies' centres
  /// of mass), so that the kinetic energy is ½ q̇ᵀB(q)q̇. The bodies are the links and `attached` ones
  /// (a held object, rigid with one link: the coupled B̄ of Def. 4).
  Eigen::MatrixXd mass_matrix(const Eigen::VectorXd& q, const std::vector<AttachedInertia>& attached = {}) const;
  /// ½ q̇ᵀB(q)q̇ without forming B: link velocities propagated from the root (the per-sample check
  /// of Lemma 1). X_WL: scratch, the link poses at q on return.
  double kinetic_energy(const Eigen::VectorXd& q, const Eigen::VectorXd& qd, const std::vector<AttachedInertia>& attached,
                        std::vector<Pose>& X_WL) const;

 private:
  std::string name_;
  std::vector<UrdfLink> links_;
  std::vector<UrdfJoint> joints_;
  std::vector<int> joint_of_position_;
  int num_positions_ = 0;
};

}  // namespace ferry::verify::internal
