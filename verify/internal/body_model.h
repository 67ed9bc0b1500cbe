#pragma once
// Every rigid body of a scenario as a flat list of ellipsoids ("elements"): the agents' links posed by
// the verifier's own forward kinematics (urdf_model.h) from a recorded q, the objects posed from their
// recorded X_WO. The ellipsoids themselves (in their link frames) are the scenario's. For strict mode,
// each agent element also carries configuration-independent lever arms that bound how far it moves
// when a joint moves (docs/verification.md §3).
#include <Eigen/Core>
#include <memory>
#include <vector>

#include "geometry/ellipsoid.h"
#include "scenario/scenario.h"
#include "verify/internal/urdf_model.h"

namespace ferry::verify::internal {

/// How much one coordinate q_j moves an ellipsoid: for a prismatic joint the lever is 1; for a
/// revolute joint it bounds the distance from the joint's axis to any point of the ellipsoid, for any
/// configuration: `fixed` plus |q_p| of each prismatic joint p between the joint and the ellipsoid.
struct LeverTerm {
  int q_index = -1;
  double fixed = 0;              ///< m (1, dimensionless, for a prismatic joint)
  std::vector<int> prismatic_below;
};

/// Where an element is: the pose of its ellipsoid in the world (its semi-axes are the element's).
/// Kept apart from geometry::Ellipsoid, whose validating constructor is too slow to run for every
/// ellipsoid of every sample.
struct PosedEllipsoid {
  geometry::Vec3 center = geometry::Vec3::Zero();     ///< m
  geometry::Mat3 rotation = geometry::Mat3::Identity();  ///< principal axes as columns
};

struct Element {
  int agent = -1;   ///< owning agent, or -1 for an object element
  int object = -1;  ///< owning object, or -1 for an agent element
  int link = -1;    ///< link of the scenario's chain (for names in reports)
  int model_link = -1;  ///< the same link in the verifier's UrdfModel
  int index = -1;   ///< ellipsoid index within the link
  double bound_radius = 0;  ///< largest semi-axis (m): the ellipsoid lies in B(centre, bound_radius)
  bool sphere = false;      ///< all semi-axes equal: closed-form region queries are exact
  /// Agent elements: lever arms of the joints above the ellipsoid's link.
  std::vector<LeverTerm> levers;
  /// Object elements: max distance from the object frame origin to a point of the ellipsoid (m).
  double reach_from_origin = 0;
};

class BodyModel {
 public:
  explicit BodyModel(const scenario::Scenario& scenario);

  const std::vector<Element>& elements() const { return elements_; }
  int num_elements() const { return static_cast<int>(elements_.size()); }
  /// Elements [first, last) of agent i / object j.
  int agent_first(int i) const { return agent_first_[i]; }
  int agent_last(int i) const { return agent_first_[i + 1]; }
  int object_first(int j) const { return object_first_[j]; }
  int object_last(int j) const { return object_first_[j + 1]; }
  /// The ellipsoids in their link frames (semi-axes define the FCL shapes).
  const std::vector<geometry::Ellipsoid>& reference_ellipsoids() const { return reference_; }
  /// Element e posed as a geometry::Ellipsoid (for exact queries and reports).
  geometry::Ellipsoid ellipsoid(int e, const PosedEllipsoid& pose) const;

  /// Writes agent i's posed ellipsoids at configuration q into out[agent_first(i) .. agent_last(i)).
  void pose_agent(int i, const Eigen::VectorXd& q, std::vector<PosedEllipsoid>& out) const;
  /// Writes object j's posed ellipsoids at X_WO.
  void pose_object(int j, const geometry::Pose& X_WO, std::vector<PosedEllipsoid>& out) const;
  /// ½ q̇ᵀB̄(q)q̇ of agent i holding `held` (−1: none) at X_WO: the object's links are rigid with the
  /// end-effector (Def. 4), mass properties from the object's URDF.
  double kinetic_energy(int i, const Eigen::VectorXd& q, const Eigen::VectorXd& qd, int held, const geometry::Pose& X_WO) const;
  /// The links of object `held` at X_WO as inertias rigid with agent i's end-effector at q (none if −1).
  std::vector<AttachedInertia> held_inertia(int i, const Eigen::VectorXd& q, int held, const geometry::Pose& X_WO) const;
  /// X_WE of agent i's end-effector at q.
  geometry::Pose end_effector_pose(int i, const Eigen::VectorXd& q) const;
  /// Lever arms of object element e while rigidly held by agent i: the ellipsoid is `reach` (m) from
  /// the end-effector frame origin at most.
  std::vector<LeverTerm> carried_levers(int agent, double reach) const;
  /// The verifier's model of agent i's URDF, and the end-effector's link in it.
  const UrdfModel& agent_model(int i) const { return *agent_models_[i]; }
  int end_effector_model_link(int i) const { return end_effector_[i]; }
  /// Self-contact rules: two elements of one agent are checked against each other unless their links
  /// are the same or joined by one joint (adjacent links touch at their joint by design); an element of
  /// an agent is checked against the object it carries unless its link is rigidly fixed to the
  /// end-effector (the grasp is made there).
  bool self_pair_checked(int element_a, int element_b) const;
  bool carried_pair_checked(int agent_element) const;

 private:
  std::vector<LeverTerm> levers_to_link(int agent, int model_link, double tail) const;
  void pose_elements(int first, int last, const std::vector<geometry::Pose>& X_WL, std::vector<PosedEllipsoid>& out) const;

  std::vector<std::shared_ptr<const UrdfModel>> agent_models_, object_models_;
  std::vector<int> end_effector_;
  std::vector<std::vector<char>> end_effector_body_;  // per agent, per model link: rigid with the end-effector
  mutable std::vector<geometry::Pose> X_WL_;  // scratch of pose_agent / pose_object
  std::vector<Element> elements_;
  std::vector<geometry::Ellipsoid> reference_;
  std::vector<int> agent_first_, object_first_;
};

/// Upper bound (in m) of how far any point of an agent element moves away from where it is at the
/// anchor configuration q_anchor, when every coordinate j stays within deviation[j] of q_anchor[j].
double element_displacement_bound(const std::vector<LeverTerm>& levers, const Eigen::VectorXd& q_anchor,
                                  const Eigen::VectorXd& deviation);

}  // namespace ferry::verify::internal
