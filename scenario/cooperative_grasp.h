#pragma once
// The joint grasp of a cooperative object (docs/scenario.md, "Cooperative objects"): which grasp point
// each holder takes and the configuration that puts its end-effector there. The round executor grasps
// by it, and the loader uses it to check, before anything runs, that any `carriers` agents can grasp
// each cooperative object together and carry it into every region that takes them.
#include <Eigen/Core>
#include <vector>

#include "geometry/kinematic_chain.h"
#include "scenario/scenario.h"

namespace ferry::scenario {

/// A configuration of `chain` near q_start (least change, by damped Newton steps on the position
/// only) that puts the end-effector frame's origin at p_W (a holder's grasp configuration). Empty
/// when none is found within 1e-9 m inside the joint limits.
Eigen::VectorXd reach_point(const geometry::KinematicChain& chain, const Eigen::VectorXd& q_start, const geometry::Vec3& p_W);

/// A joint grasp of one object by its holders, in the holders' order.
struct JointGrasp {
  std::vector<int> grasp_point;       ///< index into Object::grasps
  std::vector<geometry::Vec3> p_W;    ///< that grasp point in the world (m)
  std::vector<Eigen::VectorXd> q;     ///< the grasp configuration; empty where reach_point found none
};

/// The joint grasp of `object` at pose X_WO in `region` by `holders` (agent indices, in agent order)
/// in configurations `q_holders`: in that order, each holder takes the grasp point nearest to its
/// end-effector that no earlier holder has (the verifier's grasp-point rule), and its grasp
/// configuration is reach_point from its carrying configuration in `region`.
JointGrasp plan_joint_grasp(const Scenario& scenario, int object, int region, const geometry::Pose& X_WO,
                            const std::vector<int>& holders, const std::vector<Eigen::VectorXd>& q_holders);

}  // namespace ferry::scenario
