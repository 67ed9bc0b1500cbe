#include "viz/clearance.h"

#include <algorithm>
#include <limits>

#include "geometry/pair_queries.h"
#include "geometry/region_queries.h"

namespace ferry::viz {
namespace {

// The distance between two ellipsoids is at least that between balls around them: centre distance
// minus the largest semi-axes. Only pairs whose bound is below `best` need the exact distance, which
// leaves one or two exact pairs per sample in a workspace where the bodies are metres apart.
double lower_bound(const geometry::Ellipsoid& a, const geometry::Ellipsoid& b) {
  return (a.center() - b.center()).norm() - a.max_semi_axis() - b.max_semi_axis();
}

void lower_union_distance(const std::vector<geometry::Ellipsoid>& a, const std::vector<geometry::Ellipsoid>& b, double& best) {
  for (const geometry::Ellipsoid& ea : a) {
    for (const geometry::Ellipsoid& eb : b) {
      if (lower_bound(ea, eb) < best) best = std::min(best, geometry::distance(ea, eb));
    }
  }
}

}  // namespace

Clearances clearances(const scenario::Scenario& scenario, const scenario::TrajectorySample& sample) {
  const std::size_t n = scenario.agents.size(), m = scenario.objects.size();
  std::vector<std::vector<geometry::Ellipsoid>> bodies;
  for (std::size_t i = 0; i < n; ++i) {
    const geometry::KinematicChain& chain = *scenario.agents[i].chain;
    bodies.push_back(chain.posed_ellipsoids(chain.link_poses(sample.q[i])));
  }
  for (std::size_t j = 0; j < m; ++j) {
    const geometry::KinematicChain& chain = *scenario.objects[j].chain;
    bodies.push_back(chain.posed_ellipsoids(
        chain.link_poses(Eigen::VectorXd::Zero(chain.num_positions()), sample.object_pose[j])));
  }
  // holder[b]: the agent a body moves with (an object held by agent i counts as part of i).
  std::vector<int> holder(n + m);
  for (std::size_t b = 0; b < n + m; ++b) holder[b] = static_cast<int>(b);
  for (std::size_t i = 0; i < n && i < sample.grasp.size(); ++i) {
    if (sample.grasp[i] >= 0) holder[n + sample.grasp[i]] = static_cast<int>(i);
  }
  Clearances result;
  result.between_bodies = std::numeric_limits<double>::infinity();
  result.to_workspace_boundary = std::numeric_limits<double>::infinity();
  for (std::size_t a = 0; a < bodies.size(); ++a) {
    if (!bodies[a].empty())
      result.to_workspace_boundary = std::min(result.to_workspace_boundary, geometry::containment_margin(bodies[a], scenario.workspace));
    for (std::size_t b = a + 1; b < bodies.size(); ++b) {
      if (holder[a] != holder[b]) lower_union_distance(bodies[a], bodies[b], result.between_bodies);
    }
  }
  return result;
}

}  // namespace ferry::viz
