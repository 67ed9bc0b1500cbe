#include "navfn/cooperative_navigation.h"

#include <algorithm>
#include <map>

#include "common/errors.h"
#include "geometry/region_queries.h"

namespace ferry::navfn {

std::vector<Eigen::VectorXd> group_goal_configurations(const scenario::Scenario& scenario,
                                                       const std::vector<int>& holders,
                                                       const std::vector<Eigen::VectorXd>& q, int from, int to) {
  const geometry::Vec3 offset = scenario.regions.at(to).ball.center - scenario.regions.at(from).ball.center;
  std::vector<Eigen::VectorXd> goals;
  for (const int i : holders) {
    const scenario::Agent& agent = scenario.agents.at(i);
    require_input(agent.base_x >= 0 && agent.base_y >= 0,
                  scenario.source.string() + ": agent " + agent.name +
                      " has no prismatic base joints along x and y: a cooperative group moves by translating them");
    Eigen::VectorXd goal = q.at(i);
    goal[agent.base_x] += offset.x();
    goal[agent.base_y] += offset.y();
    goals.push_back(std::move(goal));
  }
  return goals;
}

void add_cooperative_group(NavigationScene& scene, const scenario::Scenario& scenario, const std::vector<int>& holders,
                           int object, const geometry::Pose& X_WO, int from, int to,
                           const std::vector<Eigen::VectorXd>& q, int group) {
  FERRY_CHECK(holders.size() >= 2);
  const std::vector<Eigen::VectorXd> goals = group_goal_configurations(scenario, holders, q, from, to);
  const geometry::KinematicChain& object_chain = *scenario.objects.at(object).chain;
  const geometry::Ball& goal_region = scenario.regions.at(to).ball;
  for (size_t k = 0; k < holders.size(); ++k) {
    const scenario::Agent& agent = scenario.agents.at(holders[k]);
    MovingAgent moving;
    moving.agent = holders[k];
    moving.name = agent.name;
    moving.chain = agent.chain.get();
    moving.start_region = from;
    moving.goal_region = to;
    if (k == 0) {  // the first holder carries the object's bodies: its tracked point is the object's origin
      moving.carried_object = object;
      moving.carried_name = scenario.objects[object].name;
      moving.carried_ellipsoids_O =
          object_chain.posed_ellipsoids(object_chain.link_poses(Eigen::VectorXd::Zero(object_chain.num_positions())));
      const geometry::Pose X_WE = moving.chain->link_poses(q.at(holders[k]))[moving.chain->end_effector_link()];
      moving.X_EO = X_WE.inverse() * X_WO;
    }
    moving.q_goal = goals[k];
    moving.goal_point_W = tracked_point(moving, moving.q_goal);
    for (int r = 0; r < static_cast<int>(scenario.regions.size()); ++r) {
      if (r != from && r != to) moving.avoided_regions.push_back(r);
    }
    moving.self_pairs = self_collision_pairs(*moving.chain, static_cast<int>(moving.carried_ellipsoids_O.size()));
    moving.group = group;
    const std::vector<bool> rigid = rigid_with_end_effector(*moving.chain);
    for (const geometry::EllipsoidId& id : moving.chain->ellipsoid_ids()) moving.grasp_fixed.push_back(rigid[id.link]);
    moving.grasp_fixed.resize(moving.grasp_fixed.size() + moving.carried_ellipsoids_O.size(), true);
    // Defs. 1–2 at the goal: the translated group must fit the goal region (e.g. a smaller one may not).
    require_input(geometry::inside_ball(moving_bodies(moving, moving.q_goal), goal_region, scenario.simulation.epsilon),
                  scenario.source.string() + ": the group carrying " + scenario.objects[object].name +
                      " does not fit region " + scenario.regions[to].name + " with margin epsilon = " +
                      full_precision(scenario.simulation.epsilon) + " m: " + agent.name +
                      (k == 0 ? " or the object" : "") + " would stick out at the group's goal configuration");
    scene.agents.push_back(std::move(moving));
  }
}

std::vector<TransportedGroup> cooperative_transports(const scenario::Scenario& scenario, const scenario::Round& round) {
  std::map<int, TransportedGroup> by_object;
  for (const scenario::Action& action : round) {
    if (action.type != scenario::ActionType::kTransport || scenario.objects.at(action.object).carriers < 2) continue;
    TransportedGroup& group = by_object[action.object];
    group.object = action.object;
    group.holders.push_back(action.agent);
    group.from = action.from;
    group.to = action.to;
  }
  std::vector<TransportedGroup> groups;
  for (auto& [object, group] : by_object) {
    std::sort(group.holders.begin(), group.holders.end());
    groups.push_back(std::move(group));
  }
  return groups;
}

}  // namespace ferry::navfn
