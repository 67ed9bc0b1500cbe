#pragma once
// Kinematic trees loaded from URDF: link frames, the ellipsoids fixed in each link (the paper's
// rigid bodies r_p^i, each a union of ellipsoids, Sec. 3), forward kinematics and geometric
// Jacobians for any q. This is geometry, not dynamics: the controller and the verifier both use it.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <filesystem>
#include <string>
#include <vector>

#include "geometry/ellipsoid.h"

namespace ferry::geometry {

/// URDF's roll-pitch-yaw convention: R = Rz(yaw) Ry(pitch) Rx(roll) (also used for the scenario's
/// grasp frames).
Mat3 rotation_from_rpy(const Vec3& rpy);

enum class JointType { kFixed, kPrismatic, kRevolute };

struct Joint {
  std::string name;
  JointType type = JointType::kFixed;
  int parent_link = -1;   ///< index into KinematicChain::links()
  int child_link = -1;
  Pose X_PJ = Pose::Identity();  ///< joint frame in the parent link frame (URDF <origin>)
  Vec3 axis_J = Vec3::UnitX();   ///< unit axis in the joint frame (URDF <axis>)
  int q_index = -1;              ///< index in q, -1 for fixed joints
  double lower = -1e300, upper = 1e300;  ///< position limits (m or rad); infinite when not given
  double effort = 0, velocity = 0;       ///< URDF limits; 0 when not given
};

/// Mass properties of a link (URDF <inertial>), in the link frame.
struct Inertial {
  double mass = 0;                   ///< kg
  Vec3 p_LCm = Vec3::Zero();         ///< centre of mass in the link frame (m)
  Mat3 I_Cm_L = Mat3::Zero();        ///< rotational inertia about the CoM, link-frame axes (kg·m²)
};

/// What a link looks like (URDF <visual>): a mesh file or a primitive, for rendering only.
struct Visual {
  enum class Shape { kMesh, kBox, kSphere, kCylinder } shape = Shape::kBox;
  Pose X_LV = Pose::Identity();
  std::filesystem::path mesh;        ///< absolute path, for kMesh
  Vec3 scale = Vec3::Ones();         ///< mesh scale
  Vec3 size = Vec3::Zero();          ///< box: full extents; sphere: (r,·,·); cylinder: (r, length, ·)
  Eigen::Vector4d rgba = Eigen::Vector4d(0.6, 0.6, 0.6, 1.0);
};

struct Link {
  std::string name;
  int parent_joint = -1;             ///< -1 for the root link
  Inertial inertial;
  std::vector<Ellipsoid> ellipsoids_L;  ///< the link's collision volume, in the link frame
  std::vector<Visual> visuals;
};

/// Names one ellipsoid of a chain: ellipsoid `index` of link `link`.
struct EllipsoidId {
  int link = -1;
  int index = -1;
};

class KinematicChain {
 public:
  /// Loads a URDF. Collision volumes become ellipsoids: <sphere> exactly; <box> and <cylinder> as
  /// their minimum-volume enclosing ellipsoids; <mesh> by the MVEE fit of geometry/fit.h; a Ferry
  /// extension `<ferry_ellipsoid xyz="…" rpy="…" radii="a b c"/>` inside <link> gives ellipsoids
  /// directly and replaces that link's collision-derived ones. The root link is fixed to the world
  /// frame at the identity; joints must form a tree (no cycles, one root). Throws ferry::InputError
  /// naming the file, the element and the value on any bad input.
  static KinematicChain load_urdf(const std::filesystem::path& urdf_path);

  const std::string& name() const { return name_; }
  const std::filesystem::path& source() const { return source_; }
  /// Number of generalized coordinates (non-fixed joints), n_i in the paper.
  int num_positions() const { return num_positions_; }
  const std::vector<Link>& links() const { return links_; }
  /// Joints in topological order (a joint's parent link is the root or the child of an earlier joint).
  const std::vector<Joint>& joints() const { return joints_; }
  int link_index(const std::string& link_name) const;  ///< -1 if absent
  /// The end-effector: the link named by `<ferry_end_effector link="…"/>`, else the last leaf link.
  int end_effector_link() const { return end_effector_link_; }
  /// True when the URDF names the end-effector with `<ferry_end_effector>` (false: the default was taken).
  bool end_effector_declared() const { return end_effector_declared_; }
  /// Joint of coordinate q[i].
  const Joint& joint_of_position(int i) const;
  /// Total number of ellipsoids over all links.
  int num_ellipsoids() const;
  double total_mass() const;
  /// Per link: its mass plus the mass of every link below it (in kg), the mass its parent joint moves.
  std::vector<double> subtree_masses() const;

  /// X_WL for every link, with the root at X_WR (identity for agents: their prismatic joints move them).
  std::vector<Pose> link_poses(const Eigen::VectorXd& q, const Pose& X_WR = Pose::Identity()) const;
  /// The same into X_WL, reusing its memory (for per-step callers).
  void link_poses(const Eigen::VectorXd& q, const Pose& X_WR, std::vector<Pose>& X_WL) const;
  /// Every ellipsoid posed in the world frame, in the order of `ellipsoid_ids()`.
  std::vector<Ellipsoid> posed_ellipsoids(const std::vector<Pose>& X_WL) const;
  /// (link, index) of each ellipsoid, links in order, ellipsoids in link order.
  std::vector<EllipsoidId> ellipsoid_ids() const;
  /// Geometric Jacobian (6 × n) of a point p_W rigidly attached to `link`: rows 0–2 map q̇ to the
  /// point's linear velocity, rows 3–5 to the link's angular velocity, both in the world frame.
  Eigen::Matrix<double, 6, Eigen::Dynamic> jacobian(const Eigen::VectorXd& q, const std::vector<Pose>& X_WL,
                                                    int link, const Vec3& p_W) const;
  /// The same into J, reusing its memory (for per-step callers).
  void jacobian(const Eigen::VectorXd& q, const std::vector<Pose>& X_WL, int link, const Vec3& p_W,
                Eigen::Matrix<double, 6, Eigen::Dynamic>& J) const;
  /// J_vᵀ f_W into `tau` (n entries, reusing its memory): the generalized force of a force f_W applied at
  /// p_W (rigidly attached to `link`), J_v the linear rows of `jacobian`, without forming J.
  void linear_jacobian_transpose_times(const std::vector<Pose>& X_WL, int link, const Vec3& p_W, const Vec3& f_W,
                                       Eigen::VectorXd& tau) const;

 private:
  [[noreturn]] void throw_position_count_mismatch(Eigen::Index given) const;
  // Calls visit(q_index, linear, angular) for each moving joint between `link` and the root: its column
  // of the Jacobian of p_W (angular 0 for a prismatic joint).
  template <typename Visit>
  void for_each_column(const std::vector<Pose>& X_WL, int link, const Vec3& p_W, Visit visit) const;

  std::string name_;
  std::filesystem::path source_;
  std::vector<Link> links_;
  std::vector<Joint> joints_;
  std::vector<int> joint_of_position_;
  int num_positions_ = 0;
  int end_effector_link_ = -1;
  bool end_effector_declared_ = false;
};

}  // namespace ferry::geometry
