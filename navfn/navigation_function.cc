#include "navfn/navigation_function.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>

#include "common/errors.h"
#include "navfn/point_world.h"

namespace ferry::navfn {
namespace {

using geometry::Ellipsoid;
using geometry::Pose;
using geometry::Vec3;
using Jacobian = Eigen::Matrix<double, 6, Eigen::Dynamic>;

// A body at the current configuration, with the geometric Jacobian of its centre (6 × n_agent).
struct PosedBody {
  Ellipsoid ellipsoid;
  Jacobian J;
  std::string label;
};

struct PosedAgent {
  std::vector<PosedBody> bodies;
  Vec3 tracked = Vec3::Zero();
  Eigen::Matrix<double, 3, Eigen::Dynamic> J_tracked;
};

std::string chain_body_label(const MovingAgent& agent, const geometry::EllipsoidId& id) {
  return agent.name + "/" + agent.chain->links()[id.link].name + "#" + std::to_string(id.index);
}

Pose end_effector_pose(const MovingAgent& agent, const std::vector<Pose>& X_WL) {
  return X_WL[agent.chain->end_effector_link()];
}

PosedAgent pose_agent(const MovingAgent& agent, const Eigen::VectorXd& q, bool with_jacobians) {
  const geometry::KinematicChain& chain = *agent.chain;
  const std::vector<Pose> X_WL = chain.link_poses(q);
  const std::vector<Ellipsoid> ellipsoids = chain.posed_ellipsoids(X_WL);
  const std::vector<geometry::EllipsoidId> ids = chain.ellipsoid_ids();
  const int ee = chain.end_effector_link();
  const Pose X_WE = end_effector_pose(agent, X_WL);

  PosedAgent posed;
  for (size_t k = 0; k < ellipsoids.size(); ++k) {
    Jacobian J = with_jacobians ? chain.jacobian(q, X_WL, ids[k].link, ellipsoids[k].center()) : Jacobian();
    posed.bodies.push_back({ellipsoids[k], std::move(J), chain_body_label(agent, ids[k])});
  }
  const Pose X_WO = X_WE * agent.X_EO;
  for (size_t k = 0; k < agent.carried_ellipsoids_O.size(); ++k) {
    Ellipsoid e = agent.carried_ellipsoids_O[k].transformed(X_WO);
    Jacobian J = with_jacobians ? chain.jacobian(q, X_WL, ee, e.center()) : Jacobian();
    posed.bodies.push_back({std::move(e), std::move(J), agent.carried_name + "#" + std::to_string(k)});
  }
  posed.tracked = agent.carried_object >= 0 ? X_WO.translation() : X_WE.translation();
  if (with_jacobians) posed.J_tracked = chain.jacobian(q, X_WL, ee, posed.tracked).topRows<3>();
  return posed;
}

// Σ log of the factors of β_obs·Πδ and Σ ∇log factor per agent (math.md §1.4), with the smallest
// factor remembered for reporting. A factor ≤ 0 is a contact: it is recorded, never multiplied.
class FactorSum {
 public:
  FactorSum(const NavigationScene& scene, NavigationValue& value) : scene_(scene), value_(value) {
    value_.gradient_log_beta.clear();
    for (const MovingAgent& agent : scene.agents) {
      value_.gradient_log_beta.push_back(Eigen::VectorXd::Zero(agent.chain->num_positions()));
    }
    r0_ = scene.workspace.radius;
    cutoff_ = scene.options.cutoff;
  }

  // Pair term of moving body A (agent a) and body B (agent b, or −1 for a static body).
  void add_pair(int a, const PosedBody& A, int b, const PosedBody& B) {
    // s ≥ Euclidean gap ≥ |r| − a_max(A) − a_max(B) (h_A, h_B lie on the surfaces), so a pair whose
    // bounding spheres are farther apart than the cutoff has a factor of exactly 1: skip it.
    const double bound = (B.ellipsoid.center() - A.ellipsoid.center()).norm() - A.ellipsoid.max_semi_axis() -
                         B.ellipsoid.max_semi_axis();
    if (bound >= cutoff_ * r0_) return;
    const PointWorldPair pair = point_world_pair(A.ellipsoid, B.ellipsoid);
    const Saturated psi = saturate(pair.separation / r0_, cutoff_);
    if (!record(psi.value, pair.separation, A.label, B.label)) return;
    if (psi.derivative == 0.0) return;
    const double weight = psi.derivative / (psi.value * r0_);
    value_.gradient_log_beta[a] +=
        weight * (A.J.topRows<3>().transpose() * pair.ds_dcenter_A + A.J.bottomRows<3>().transpose() * pair.ds_drotation_A);
    if (b >= 0) {
      value_.gradient_log_beta[b] += weight * (B.J.topRows<3>().transpose() * pair.ds_dcenter_B +
                                               B.J.bottomRows<3>().transpose() * pair.ds_drotation_B);
    }
  }

  // The paper's workspace term δ = (r_0 − a_max)² − |c − p_0|², normalized and divided by 2(1 − â) so
  // that it approximates the gap to the boundary near it, then saturated like a pair term.
  void add_boundary(int a, const PosedBody& A) {
    const double a_hat = A.ellipsoid.max_semi_axis() / r0_;
    const Vec3 c_hat = (A.ellipsoid.center() - scene_.workspace.center) / r0_;
    const double scale = 2.0 * (1.0 - a_hat);
    const double delta = ((1.0 - a_hat) * (1.0 - a_hat) - c_hat.squaredNorm()) / scale;
    const Saturated psi = saturate(delta, cutoff_);
    if (!record(psi.value, delta * r0_, A.label, "workspace boundary")) return;
    if (psi.derivative == 0.0) return;
    const Vec3 ddelta_dc = -2.0 * c_hat / (scale * r0_);  // ∂δ/∂c in 1/m
    value_.gradient_log_beta[a] += (psi.derivative / psi.value) * (A.J.topRows<3>().transpose() * ddelta_dc);
  }

 private:
  // Adds log(factor); returns false when the factor means contact.
  bool record(double factor, double separation, const std::string& label_A, const std::string& label_B) {
    ++value_.num_factors;
    if (factor < value_.min_factor) {
      value_.min_factor = factor;
      value_.min_factor_pair = label_A + " – " + label_B;
      value_.min_factor_separation = separation;
    }
    if (!(factor > 0.0)) {
      value_.contact = true;
      return false;
    }
    value_.log_beta += std::log(factor);
    return true;
  }

  const NavigationScene& scene_;
  NavigationValue& value_;
  double r0_ = 1.0;
  double cutoff_ = 0.05;
};

double coordinate_scale(const geometry::KinematicChain& chain, int index, double r0) {
  return chain.joint_of_position(index).type == geometry::JointType::kPrismatic ? r0 : 1.0;
}

}  // namespace

geometry::Vec3 tracked_point(const MovingAgent& agent, const Eigen::VectorXd& q) {
  return pose_agent(agent, q, false).tracked;
}

std::vector<geometry::Ellipsoid> moving_bodies(const MovingAgent& agent, const Eigen::VectorXd& q) {
  std::vector<Ellipsoid> bodies;
  for (PosedBody& body : pose_agent(agent, q, false).bodies) bodies.push_back(std::move(body.ellipsoid));
  return bodies;
}

NavigationValue evaluate_navigation(const NavigationScene& scene, const std::vector<Eigen::VectorXd>& q) {
  FERRY_CHECK(q.size() == scene.agents.size());
  const double r0 = scene.workspace.radius;
  const double kappa = scene.options.kappa;
  NavigationValue value;

  std::vector<PosedAgent> posed;
  for (size_t a = 0; a < scene.agents.size(); ++a) posed.push_back(pose_agent(scene.agents[a], q[a], true));

  // β_obs · Π δ^i: every protected body of every moving agent against its obstacles (Sec. 4.1).
  FactorSum factors(scene, value);
  std::vector<PosedBody> region_bodies;
  for (const scenario::Region& region : scene.regions) {
    region_bodies.push_back({Ellipsoid::sphere(region.ball.center, region.ball.radius), Jacobian(), "region " + region.name});
  }
  std::vector<PosedBody> static_bodies;
  for (const StaticBody& body : scene.obstacles) static_bodies.push_back({body.ellipsoid, Jacobian(), body.name});

  for (size_t a = 0; a < scene.agents.size(); ++a) {
    const MovingAgent& agent = scene.agents[a];
    const std::vector<PosedBody>& bodies = posed[a].bodies;
    for (const PosedBody& body : bodies) {
      for (size_t b = a + 1; b < scene.agents.size(); ++b) {  // other moving agents, each pair once
        for (const PosedBody& other : posed[b].bodies) factors.add_pair(a, body, static_cast<int>(b), other);
      }
      for (const PosedBody& obstacle : static_bodies) factors.add_pair(a, body, -1, obstacle);
      for (int region : agent.avoided_regions) factors.add_pair(a, body, -1, region_bodies[region]);
      factors.add_boundary(a, body);
    }
    for (const auto& [i, j] : agent.self_pairs) {
      // Both bodies belong to agent a: add_pair's "B" gradient goes to the same agent.
      factors.add_pair(a, bodies[i], static_cast<int>(a), bodies[j]);
    }
  }

  // γ: Σ over moving agents of |p − p_goal|²/r_0² plus the joint-space term, divided by gamma_scale.
  double gamma = 0.0;
  value.gradient_gamma.clear();
  for (size_t a = 0; a < scene.agents.size(); ++a) {
    const MovingAgent& agent = scene.agents[a];
    const Vec3 error = posed[a].tracked - agent.goal_point_W;
    Eigen::VectorXd grad = 2.0 * posed[a].J_tracked.transpose() * error / (r0 * r0);
    gamma += error.squaredNorm() / (r0 * r0);
    for (int j = 0; j < agent.chain->num_positions(); ++j) {
      const double scale = coordinate_scale(*agent.chain, j, r0);
      const double dq = (q[a][j] - agent.q_goal[j]) / scale;
      gamma += scene.options.joint_goal_weight * dq * dq;
      grad[j] += 2.0 * scene.options.joint_goal_weight * dq / scale;
    }
    value.gradient_gamma.push_back(grad / scene.options.gamma_scale);
  }
  gamma /= scene.options.gamma_scale;
  value.gamma = gamma;

  for (const MovingAgent& agent : scene.agents) {
    value.gradient.push_back(Eigen::VectorXd::Zero(agent.chain->num_positions()));
  }
  if (value.contact) {
    value.phi = 1.0;
    value.one_minus_phi = 0.0;
    value.log_phi = 0.0;
    return value;
  }
  if (gamma <= 0.0) {  // exactly at the goal: φ = 0, ∇φ = 0
    value.phi = 0.0;
    value.one_minus_phi = 1.0;
    value.log_phi = -std::numeric_limits<double>::infinity();
    return value;
  }
  // log φ = ℓ_γ − L/κ with L = log(γ^κ + β) by a stable log-sum-exp; ∇φ = exp(ℓ_β − (1+1/κ)L)·d(q),
  // d = ∇γ − (γ/κ) Σ ∇β_j/β_j (math.md §1.3–§1.4).
  const double log_gamma = std::log(gamma);
  const double a_term = kappa * log_gamma;
  const double m = std::max(a_term, value.log_beta);
  const double L = m + std::log(std::exp(a_term - m) + std::exp(value.log_beta - m));
  value.log_phi = log_gamma - L / kappa;
  value.phi = std::exp(value.log_phi);
  value.one_minus_phi = -std::expm1(value.log_phi);
  const double scale = std::exp(value.log_beta - (1.0 + 1.0 / kappa) * L);
  for (size_t a = 0; a < scene.agents.size(); ++a) {
    value.gradient[a] = scale * (value.gradient_gamma[a] - (gamma / kappa) * value.gradient_log_beta[a]);
  }
  return value;
}

std::vector<std::pair<int, int>> self_collision_pairs(const geometry::KinematicChain& chain, int carried_count) {
  // Rigid groups: links joined by fixed joints move together.
  const int num_links = static_cast<int>(chain.links().size());
  std::vector<int> group(num_links);
  for (int l = 0; l < num_links; ++l) group[l] = l;
  const auto root_of = [&](int l) {
    while (group[l] != l) l = group[l];
    return l;
  };
  for (const geometry::Joint& joint : chain.joints()) {
    if (joint.type == geometry::JointType::kFixed) group[root_of(joint.child_link)] = root_of(joint.parent_link);
  }
  std::set<std::pair<int, int>> adjacent;  // groups joined by one movable joint
  for (const geometry::Joint& joint : chain.joints()) {
    if (joint.type == geometry::JointType::kFixed) continue;
    const int g1 = root_of(joint.parent_link);
    const int g2 = root_of(joint.child_link);
    adjacent.insert({std::min(g1, g2), std::max(g1, g2)});
  }
  const std::vector<geometry::EllipsoidId> ids = chain.ellipsoid_ids();
  std::vector<std::pair<int, int>> pairs;
  for (size_t i = 0; i < ids.size(); ++i) {
    for (size_t j = i + 1; j < ids.size(); ++j) {
      const int g1 = root_of(ids[i].link);
      const int g2 = root_of(ids[j].link);
      if (g1 == g2 || adjacent.count({std::min(g1, g2), std::max(g1, g2)})) continue;
      pairs.push_back({static_cast<int>(i), static_cast<int>(j)});
    }
  }
  // A held object touches only the end-effector's rigid group; it must avoid the rest of its carrier.
  const int ee_group = root_of(chain.end_effector_link());
  for (int c = 0; c < carried_count; ++c) {
    for (size_t i = 0; i < ids.size(); ++i) {
      if (root_of(ids[i].link) != ee_group) pairs.push_back({static_cast<int>(i), static_cast<int>(ids.size()) + c});
    }
  }
  return pairs;
}

NavigationScene build_navigation_scene(const scenario::Scenario& scenario, const scenario::DiscreteState& state,
                                       const scenario::Round& round, const std::vector<Eigen::VectorXd>& q,
                                       const std::vector<geometry::Pose>& object_poses,
                                       const NavigationOptions& options) {
  FERRY_CHECK(q.size() == scenario.agents.size());
  FERRY_CHECK(object_poses.size() == scenario.objects.size());
  FERRY_CHECK(round.size() == scenario.agents.size());
  NavigationScene scene;
  scene.workspace = scenario.workspace;
  scene.regions = scenario.regions;
  scene.options = options;

  const auto object_ellipsoids_O = [&](int j) {
    const geometry::KinematicChain& chain = *scenario.objects[j].chain;
    return chain.posed_ellipsoids(chain.link_poses(Eigen::VectorXd::Zero(chain.num_positions())));
  };
  // Objects that belong to someone's action or body this round are not free obstacles.
  std::vector<bool> object_taken(scenario.objects.size(), false);
  for (const scenario::Action& action : round) {
    if (action.object >= 0) object_taken[action.object] = true;
  }

  for (const scenario::Action& action : round) {
    const scenario::Agent& agent = scenario.agents[action.agent];
    if (action.type == scenario::ActionType::kGoto || action.type == scenario::ActionType::kTransport) {
      MovingAgent moving;
      moving.agent = action.agent;
      moving.name = agent.name;
      moving.chain = agent.chain.get();
      moving.start_region = action.from;
      moving.goal_region = action.to;
      const scenario::Region& goal = scenario.regions.at(action.to);
      if (action.type == scenario::ActionType::kTransport) {
        moving.carried_object = action.object;
        moving.carried_name = scenario.objects[action.object].name;
        moving.carried_ellipsoids_O = object_ellipsoids_O(action.object);
        moving.X_EO = scenario.grasp_transform[action.agent][action.object];
        moving.q_goal = agent.carrying_configuration(goal);
      } else {
        moving.q_goal = agent.parking_configuration(goal);
      }
      require_input(moving.q_goal.size() == moving.chain->num_positions(),
                    scenario.source.string() + ": agent " + agent.name + " has no goal configuration in region " +
                        goal.name);
      moving.goal_point_W = tracked_point(moving, moving.q_goal);
      for (int k = 0; k < static_cast<int>(scenario.regions.size()); ++k) {
        if (k != action.from && k != action.to) moving.avoided_regions.push_back(k);
      }
      moving.self_pairs = self_collision_pairs(*moving.chain, static_cast<int>(moving.carried_ellipsoids_O.size()));
      scene.agents.push_back(std::move(moving));
    } else if (action.type == scenario::ActionType::kIdle) {
      // An idle agent is a static obstacle, together with whatever it holds (math.md §6.4.2).
      const geometry::KinematicChain& chain = *agent.chain;
      const std::vector<Ellipsoid> ellipsoids = chain.posed_ellipsoids(chain.link_poses(q[action.agent]));
      const std::vector<geometry::EllipsoidId> ids = chain.ellipsoid_ids();
      for (size_t k = 0; k < ellipsoids.size(); ++k) {
        scene.obstacles.push_back(
            {agent.name + "/" + chain.links()[ids[k].link].name + "#" + std::to_string(ids[k].index), ellipsoids[k]});
      }
      const int held = state.grasp[action.agent];
      if (held >= 0) {
        object_taken[held] = true;
        const std::vector<Ellipsoid> object_O = object_ellipsoids_O(held);
        for (size_t k = 0; k < object_O.size(); ++k) {
          scene.obstacles.push_back({scenario.objects[held].name + "#" + std::to_string(k),
                                     object_O[k].transformed(object_poses[held])});
        }
      }
    }
    // Grasping and releasing agents stay inside their regions, which are obstacles (Sec. 4.1).
  }
  for (size_t j = 0; j < scenario.objects.size(); ++j) {
    if (object_taken[j]) continue;
    bool held_by_someone = false;
    for (int g : state.grasp) held_by_someone = held_by_someone || g == static_cast<int>(j);
    if (held_by_someone) continue;
    const std::vector<Ellipsoid> object_O = object_ellipsoids_O(static_cast<int>(j));
    for (size_t k = 0; k < object_O.size(); ++k) {
      scene.obstacles.push_back({scenario.objects[j].name + "#" + std::to_string(k),
                                 object_O[k].transformed(object_poses[j])});
    }
  }
  return scene;
}

std::vector<Eigen::VectorXd> moving_configurations(const NavigationScene& scene,
                                                   const std::vector<Eigen::VectorXd>& q_all) {
  std::vector<Eigen::VectorXd> q;
  for (const MovingAgent& agent : scene.agents) q.push_back(q_all[agent.agent]);
  return q;
}

}  // namespace ferry::navfn
