#include "scenario/cooperative_grasp.h"

#include <Eigen/Dense>

#include "common/errors.h"

namespace ferry::scenario {

using geometry::Pose;
using geometry::Vec3;

Eigen::VectorXd reach_point(const geometry::KinematicChain& chain, const Eigen::VectorXd& q_start, const Vec3& p_W) {
  Eigen::VectorXd q = q_start;
  const int ee = chain.end_effector_link();
  for (int iteration = 0; iteration < 100; ++iteration) {
    const std::vector<Pose> X_WL = chain.link_poses(q);
    const Vec3 error = p_W - X_WL[ee].translation();
    if (error.norm() <= 1e-9) break;
    const Eigen::MatrixXd J = chain.jacobian(q, X_WL, ee, Vec3(X_WL[ee].translation())).topRows<3>();
    // Damped least squares: the smallest step (Levenberg–Marquardt, λ = 1e-6) that removes the error.
    const Eigen::MatrixXd JJt = J * J.transpose() + 1e-6 * Eigen::Matrix3d::Identity();
    q += J.transpose() * JJt.ldlt().solve(error);
  }
  const Vec3 residual = p_W - chain.link_poses(q)[ee].translation();
  bool inside_limits = true;
  for (int j = 0; j < chain.num_positions(); ++j) {
    const geometry::Joint& joint = chain.joint_of_position(j);
    inside_limits = inside_limits && q[j] >= joint.lower && q[j] <= joint.upper;
  }
  if (residual.norm() > 1e-9 || !inside_limits) return {};
  return q;
}

JointGrasp plan_joint_grasp(const Scenario& scenario, int object, int region, const Pose& X_WO,
                            const std::vector<int>& holders, const std::vector<Eigen::VectorXd>& q_holders) {
  FERRY_CHECK(holders.size() == q_holders.size());
  const Object& o = scenario.objects[object];
  FERRY_CHECK(holders.size() <= o.grasps.size());  // one grasp frame per carrier (scenario validation)
  JointGrasp grasp;
  std::vector<bool> taken(o.grasps.size(), false);
  for (std::size_t k = 0; k < holders.size(); ++k) {
    const Agent& agent = scenario.agents[holders[k]];
    const geometry::KinematicChain& chain = *agent.chain;
    const Vec3 p_WE = chain.link_poses(q_holders[k])[chain.end_effector_link()].translation();
    int nearest = -1;
    double nearest_distance = 0;
    for (std::size_t g = 0; g < o.grasps.size(); ++g) {
      const double distance = (X_WO * Vec3(o.grasps[g].translation()) - p_WE).norm();
      if (!taken[g] && (nearest < 0 || distance < nearest_distance)) {
        nearest = static_cast<int>(g);
        nearest_distance = distance;
      }
    }
    taken[nearest] = true;
    const Vec3 target = X_WO * Vec3(o.grasps[nearest].translation());
    grasp.grasp_point.push_back(nearest);
    grasp.p_W.push_back(target);
    grasp.q.push_back(reach_point(chain, agent.carrying_configuration(scenario.regions[region]), target));
  }
  return grasp;
}

}  // namespace ferry::scenario
