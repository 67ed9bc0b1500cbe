#include "viz/scenario_scene.h"

#include <algorithm>
#include <cmath>
#include <set>

#include "common/count_text.h"
#include "common/errors.h"

namespace ferry::viz {
using geometry::Pose;
using geometry::Vec3;
namespace {

// Qualitative palettes (colour-blind friendly hues): agents saturated, objects warm, regions soft.
const std::vector<Color> kAgentColors = {{0.12, 0.39, 0.80}, {0.17, 0.63, 0.17}, {0.58, 0.30, 0.74},
                                         {0.84, 0.15, 0.16}, {0.09, 0.65, 0.70}, {0.55, 0.34, 0.29},
                                         {0.89, 0.47, 0.76}, {0.50, 0.50, 0.50}};
const std::vector<Color> kObjectColors = {{0.98, 0.55, 0.05}, {0.80, 0.70, 0.10}, {0.65, 0.35, 0.10},
                                          {0.95, 0.35, 0.35}};
const std::vector<Color> kRegionColors = {{0.95, 0.40, 0.35}, {0.35, 0.60, 0.95}, {0.40, 0.80, 0.45},
                                          {0.95, 0.75, 0.25}, {0.70, 0.45, 0.90}, {0.30, 0.80, 0.80}};

const Color kFloor{0.93, 0.93, 0.91};
const Color kBoundary{0.35, 0.35, 0.35};

Color mix(const Color& a, const Color& b, double t) {
  return {a.r + (b.r - a.r) * t, a.g + (b.g - a.g) * t, a.b + (b.b - a.b) * t, a.a};
}

Eigen::Affine3d scaled(const Pose& X, const Vec3& scale) {
  Eigen::Affine3d result(X.matrix());
  result.scale(scale);
  return result;
}


}  // namespace

Color agent_color(int agent) { return kAgentColors[static_cast<std::size_t>(agent) % kAgentColors.size()]; }
Color object_color(int object) { return kObjectColors[static_cast<std::size_t>(object) % kObjectColors.size()]; }
Color region_color(int region) { return kRegionColors[static_cast<std::size_t>(region) % kRegionColors.size()]; }

scenario::TrajectorySample initial_sample(const scenario::Scenario& scenario) {
  scenario::TrajectorySample sample;
  for (std::size_t i = 0; i < scenario.agents.size(); ++i) {
    sample.q.push_back(scenario.initial_configuration(static_cast<int>(i)));
    sample.qd.push_back(Eigen::VectorXd::Zero(sample.q.back().size()));
  }
  for (std::size_t j = 0; j < scenario.objects.size(); ++j) {
    sample.object_pose.push_back(scenario.initial_object_pose(static_cast<int>(j)));
  }
  sample.grasp = scenario.initial_grasp;
  return sample;
}

ScenarioScene::ScenarioScene(const scenario::Scenario& scenario) : scenario_(scenario) {
  auto parts_of = [](const geometry::KinematicChain& chain) {
    std::vector<PartMesh> parts;
    for (std::size_t l = 0; l < chain.links().size(); ++l) {
      for (const geometry::Visual& visual : chain.links()[l].visuals) {
        PartMesh part;
        part.link = static_cast<int>(l);
        part.primary = parts.empty();
        switch (visual.shape) {
          case geometry::Visual::Shape::kMesh:
            part.mesh = load_mesh(visual.mesh);
            part.X_LM = scaled(visual.X_LV, visual.scale);
            break;
          case geometry::Visual::Shape::kBox:
            part.mesh = unit_box();
            part.X_LM = scaled(visual.X_LV, visual.size);
            break;
          case geometry::Visual::Shape::kSphere:
            part.mesh = unit_sphere();
            part.X_LM = scaled(visual.X_LV, Vec3::Constant(visual.size.x()));
            break;
          case geometry::Visual::Shape::kCylinder:
            part.mesh = unit_cylinder();
            part.X_LM = scaled(visual.X_LV, Vec3(visual.size.x(), visual.size.x(), visual.size.y()));
            break;
        }
        parts.push_back(part);
      }
    }
    return parts;
  };
  for (const scenario::Agent& agent : scenario.agents) {
    agent_parts_.push_back(parts_of(*agent.chain));
    // The base is the link moved by whichever planar joint comes later in the tree.
    int link = agent.chain->end_effector_link();
    if (agent.base_x >= 0 && agent.base_y >= 0) {
      const geometry::Joint& jx = agent.chain->joint_of_position(agent.base_x);
      const geometry::Joint& jy = agent.chain->joint_of_position(agent.base_y);
      link = std::max(jx.child_link, jy.child_link);
    }
    base_link_.push_back(link);
  }
  for (const scenario::Object& object : scenario.objects) object_parts_.push_back(parts_of(*object.chain));
}

std::vector<std::string> ScenarioScene::region_label_lines(int region) const {
  std::vector<std::string> services;
  auto collect = [&](const std::vector<std::vector<std::string>>& labels) {
    if (region < static_cast<int>(labels.size())) {
      for (const std::string& service : labels[region]) {
        if (std::find(services.begin(), services.end(), service) == services.end()) services.push_back(service);
      }
    }
  };
  for (const scenario::Agent& agent : scenario_.agents) collect(agent.labels);
  for (const scenario::Object& object : scenario_.objects) collect(object.labels);
  std::vector<std::string> lines = {scenario_.regions[region].name};
  if (services.empty()) return lines;
  // Wrapped after kServicesPerLine characters, so that a long label set stays a compact block.
  constexpr std::size_t kServicesPerLine = 24;
  std::string line = "{";
  for (std::size_t s = 0; s < services.size(); ++s) {
    if (s > 0 && line.size() + services[s].size() + 2 > kServicesPerLine) {
      lines.push_back(line + ",");
      line.clear();
    } else if (s > 0) {
      line += ", ";
    }
    line += services[s];
  }
  lines.push_back(line + "}");
  return lines;
}

void ScenarioScene::add_environment(DrawScene& scene, const SceneOptions& options) const {
  const geometry::Ball& workspace = scenario_.workspace;
  // The floor is the ground plane z = 0 cut to the workspace's footprint.
  const Vec3 floor_centre(workspace.center.x(), workspace.center.y(), 0);
  Eigen::Affine3d X_WF = Eigen::Affine3d::Identity();
  X_WF.translate(floor_centre);
  X_WF.scale(Vec3(workspace.radius, workspace.radius, 1));
  scene.meshes.push_back({unit_disc(), X_WF, kFloor});
  Polyline boundary{{}, kBoundary, 2.5, true};
  constexpr int kSegments = 256;
  for (int s = 0; s <= kSegments; ++s) {
    const double angle = 2 * M_PI * s / kSegments;
    boundary.points_W.push_back(floor_centre + workspace.radius * Vec3(std::cos(angle), std::sin(angle), 0.002));
  }
  scene.polylines.push_back(boundary);

  for (std::size_t k = 0; k < scenario_.regions.size(); ++k) {
    const geometry::Ball& ball = scenario_.regions[k].ball;
    Eigen::Affine3d X_WR = Eigen::Affine3d::Identity();
    X_WR.translate(ball.center);
    X_WR.scale(ball.radius);
    scene.meshes.push_back({unit_sphere(), X_WR, region_color(static_cast<int>(k)).with_alpha(options.region_opacity)});
    if (!options.region_labels) continue;
    std::vector<std::string> lines = region_label_lines(static_cast<int>(k));
    if (!options.region_services) lines.resize(1);
    scene.label_blocks.push_back({ball.center, ball.radius, lines, Color{0.1, 0.1, 0.1}, options.label_height_px});
  }
}

void ScenarioScene::add_parts(DrawScene& scene, const std::vector<PartMesh>& parts, const std::vector<Pose>& X_WL,
                              const Color& color, double opacity) const {
  for (const PartMesh& part : parts) {
    // The body colour on its first visual (the base), a lighter shade of it on the others.
    const Color shade = part.primary ? color : mix(color, Color{0.85, 0.85, 0.85}, 0.55);
    scene.meshes.push_back({part.mesh, Eigen::Affine3d(X_WL[part.link].matrix()) * part.X_LM, shade.with_alpha(opacity)});
  }
}

void ScenarioScene::add_ellipsoids(DrawScene& scene, const geometry::KinematicChain& chain,
                                   const std::vector<Pose>& X_WL, const Color& color, double opacity) const {
  for (const geometry::Ellipsoid& e : chain.posed_ellipsoids(X_WL)) {
    Eigen::Affine3d X_WE = Eigen::Affine3d::Identity();
    X_WE.translate(e.center());
    X_WE.rotate(e.rotation());
    X_WE.scale(e.semi_axes());
    scene.meshes.push_back({unit_sphere(), X_WE, color.with_alpha(opacity)});
  }
}

void ScenarioScene::add_bodies(DrawScene& scene, const scenario::TrajectorySample& sample,
                               const SceneOptions& options) const {
  require_input(sample.q.size() == scenario_.agents.size() && sample.object_pose.size() == scenario_.objects.size(),
                "trajectory sample at t = " + std::to_string(sample.t) + " has " + grouped(sample.q.size()) + " agents and " +
                    grouped(sample.object_pose.size()) + " objects, the scenario " + grouped(scenario_.agents.size()) + " and " +
                    grouped(scenario_.objects.size()));
  for (std::size_t i = 0; i < scenario_.agents.size(); ++i) {
    const geometry::KinematicChain& chain = *scenario_.agents[i].chain;
    const std::vector<Pose> X_WL = chain.link_poses(sample.q[i]);
    const Color color = agent_color(static_cast<int>(i));
    if (options.ellipsoids || agent_parts_[i].empty()) add_ellipsoids(scene, chain, X_WL, color, options.body_opacity);
    else add_parts(scene, agent_parts_[i], X_WL, color, options.body_opacity);
  }
  for (std::size_t j = 0; j < scenario_.objects.size(); ++j) {
    const geometry::KinematicChain& chain = *scenario_.objects[j].chain;
    const std::vector<Pose> X_WL = chain.link_poses(Eigen::VectorXd::Zero(chain.num_positions()), sample.object_pose[j]);
    const Color color = object_color(static_cast<int>(j));
    if (options.ellipsoids || object_parts_[j].empty()) add_ellipsoids(scene, chain, X_WL, color, options.body_opacity);
    else add_parts(scene, object_parts_[j], X_WL, color, options.body_opacity);
  }
  add_groups(scene, sample, options);
}

void ScenarioScene::add_groups(DrawScene& scene, const scenario::TrajectorySample& sample, const SceneOptions& options) const {
  if (sample.grasp.size() != scenario_.agents.size()) return;  // a trajectory without grasp columns
  for (std::size_t j = 0; j < scenario_.objects.size(); ++j) {
    std::vector<int> holders;
    for (std::size_t i = 0; i < sample.grasp.size(); ++i)
      if (sample.grasp[i] == static_cast<int>(j)) holders.push_back(static_cast<int>(i));
    if (holders.size() < 2) continue;
    // The group's ellipsoids, on the floor: the ring's centre is their mean, its radius reaches past
    // the farthest one's largest semi-axis.
    const geometry::KinematicChain& object = *scenario_.objects[j].chain;
    std::vector<geometry::Ellipsoid> bodies =
        object.posed_ellipsoids(object.link_poses(Eigen::VectorXd::Zero(object.num_positions()), sample.object_pose[j]));
    std::string members;
    for (const int i : holders) {
      const geometry::KinematicChain& chain = *scenario_.agents[i].chain;
      const std::vector<geometry::Ellipsoid> agent = chain.posed_ellipsoids(chain.link_poses(sample.q[i]));
      bodies.insert(bodies.end(), agent.begin(), agent.end());
      members += (members.empty() ? "" : "+") + scenario_.agents[i].name;
    }
    Eigen::Vector2d centre = Eigen::Vector2d::Zero();
    for (const geometry::Ellipsoid& e : bodies) centre += e.center().head<2>();
    centre /= static_cast<double>(bodies.size());
    double radius = 0;
    for (const geometry::Ellipsoid& e : bodies) radius = std::max(radius, (e.center().head<2>() - centre).norm() + e.semi_axes().maxCoeff());
    const Color color = object_color(static_cast<int>(j)).with_alpha(options.body_opacity);
    Polyline ring{{}, color, 3.0, true};  // the regions' names are placed off it, so that it crosses none
    constexpr int kSegments = 96;
    for (int k = 0; k <= kSegments; ++k) {
      const double angle = 2 * M_PI * k / kSegments;
      ring.points_W.push_back(Vec3(centre.x() + radius * std::cos(angle), centre.y() + radius * std::sin(angle), 0.004));
    }
    scene.polylines.push_back(ring);
    if (options.body_opacity >= 1.0)
      scene.labels.push_back({Vec3(centre.x(), centre.y() + radius, 0.004), members + " carry " + scenario_.objects[j].name,
                              mix(object_color(static_cast<int>(j)), Color{0, 0, 0}, 0.4), options.label_height_px, Eigen::Vector2d(0, -0.8 * options.label_height_px), true});
  }
}

Vec3 ScenarioScene::end_effector_position(int agent, const Eigen::VectorXd& q) const {
  const geometry::KinematicChain& chain = *scenario_.agents[agent].chain;
  return chain.link_poses(q)[chain.end_effector_link()].translation();
}

Vec3 ScenarioScene::base_position(int agent, const Eigen::VectorXd& q) const {
  const geometry::KinematicChain& chain = *scenario_.agents[agent].chain;
  return chain.link_poses(q)[base_link_[agent]].translation();
}

}  // namespace ferry::viz
