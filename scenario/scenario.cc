#include "scenario/scenario.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <cctype>
#include <sstream>

#include "common/echoed.h"
#include "common/internal/yaml_reader.h"
#include "common/read_file.h"
#include "common/errors.h"
#include "geometry/pair_queries.h"
#include "geometry/point_queries.h"
#include "geometry/region_queries.h"
#include "scenario/cooperative_grasp.h"
#include "scenario/derived_configurations.h"
#include "scenario/self_contact.h"

namespace ferry::scenario {
namespace fs = std::filesystem;
using geometry::Pose;
using geometry::Vec3;

namespace {

Eigen::VectorXd offset_by_region(const Agent& agent, const Eigen::VectorXd& offset, const Region& region) {
  Eigen::VectorXd q = offset;
  q[agent.base_x] += region.ball.center.x();
  q[agent.base_y] += region.ball.center.y();
  return q;
}

template <typename Named>
int index_of(const std::vector<Named>& items, const std::string& name) {
  for (std::size_t i = 0; i < items.size(); ++i)
    if (items[i].name == name) return static_cast<int>(i);
  return -1;
}

std::string text(const Vec3& v) {
  std::ostringstream out;
  out.precision(17);
  out << "[" << v.x() << ", " << v.y() << ", " << v.z() << "]";
  return out.str();
}

// World-frame axis of a prismatic joint at q = 0 (the planar base drive is identified by it).
Vec3 joint_axis_at_zero(const geometry::KinematicChain& chain, const geometry::Joint& joint) {
  const std::vector<Pose> X_WL = chain.link_poses(Eigen::VectorXd::Zero(chain.num_positions()));
  return (X_WL[joint.parent_link] * joint.X_PJ).linear() * joint.axis_J;
}

// True iff two ellipsoids share no point; the balls of their largest semi-axes decide most pairs of
// a scenario's far-apart bodies without the exact test.
bool ellipsoids_disjoint(const geometry::Ellipsoid& a, const geometry::Ellipsoid& b) {
  return (a.center() - b.center()).norm() > a.max_semi_axis() + b.max_semi_axis() || geometry::separated(a, b);
}

// True iff two ellipsoid unions share no point.
bool bodies_disjoint(const std::vector<geometry::Ellipsoid>& a, const std::vector<geometry::Ellipsoid>& b) {
  for (const geometry::Ellipsoid& ea : a)
    for (const geometry::Ellipsoid& eb : b)
      if (!ellipsoids_disjoint(ea, eb)) return false;
  return true;
}

class Loader {
 public:
  Loader(const fs::path& path, std::string content)
      : path_(fs::absolute(path).lexically_normal()), content_(std::move(content)), reader_(path.string()) {}

  Scenario load();

 private:
  fs::path model_path(const YAML::Node& node, const std::string& field) const;
  std::vector<std::vector<std::string>> labels(const YAML::Node& node, const std::string& field) const;
  int region(const YAML::Node& node, const std::string& field) const;
  int count_from_1(const YAML::Node& node, const std::string& field, int largest, const std::string& of_what) const;
  std::vector<geometry::Pose> grasp_frames(const YAML::Node& node, const std::string& field, const Object& object) const;
  void check_counts(const YAML::Node& root) const;
  void load_workspace_and_regions(const YAML::Node& root);
  void load_agents(const YAML::Node& root);
  void load_objects(const YAML::Node& root);
  void check_services(const YAML::Node& root) const;
  void load_grasps(const YAML::Node& root);
  void derive_configurations(const YAML::Node& root);
  void compute_grasp_transforms();
  void check_assumption_1(const YAML::Node& root) const;
  void check_shared_regions(const YAML::Node& root) const;
  void check_cooperative_groups(const YAML::Node& root) const;
  YAML::Node agent_key(const YAML::Node& root, std::size_t i, const char* key) const;
  void load_rounds(const YAML::Node& root);
  void load_parameters(const YAML::Node& root);
  // Def. 7 (i): at most one agent and one object per region, here at the start.
  template <typename Body>
  void require_distinct_starts(const std::vector<Body>& bodies, const YAML::Node& list, const std::string& field,
                               const std::string& kind) const {
    for (std::size_t i = 0; i < bodies.size(); ++i) {
      for (std::size_t m = 0; m < i; ++m) {
        if (bodies[i].start_region != bodies[m].start_region) continue;
        reader_.fail(list[i]["start"], field + "[" + std::to_string(i) + "].start",
                     field + " " + bodies[m].name + " and " + bodies[i].name + " both start in region " +
                         s_.regions[bodies[i].start_region].name + " (at most one " + kind + " per region, Def. 7)");
      }
    }
  }

  fs::path path_;
  std::string content_;
  YamlReader reader_;
  Scenario s_;
  bool check_region_workspace_clearance_ = true;
  bool check_region_separation_ = true;
};

fs::path Loader::model_path(const YAML::Node& node, const std::string& field) const {
  const std::string relative = reader_.text(node, field);
  const fs::path model = (path_.parent_path() / relative).lexically_normal();
  const std::string problem = input_file_problem(model, kMaxTextInputBytes);
  if (!problem.empty()) reader_.fail(node, field, "model " + model.string() + ": " + problem);
  return model;
}

int Loader::region(const YAML::Node& node, const std::string& field) const {
  const std::string name = reader_.text(node, field);
  const int k = s_.region_index(name);
  if (k < 0) reader_.fail(node, field, "unknown region '" + echoed(name) + "'");
  return k;
}

// An integer from 1 to `largest`; "(the scenario has N agents)"-style context in `of_what`.
int Loader::count_from_1(const YAML::Node& node, const std::string& field, int largest, const std::string& of_what) const {
  const std::uint64_t value = reader_.unsigned_integer(node, field);
  if (value < 1 || value > static_cast<std::uint64_t>(largest))
    reader_.fail(node, field, "must be from 1 to " + std::to_string(largest) + " " + of_what + " (got " + std::to_string(value) + ")");
  return static_cast<int>(value);
}

std::vector<std::vector<std::string>> Loader::labels(const YAML::Node& node, const std::string& field) const {
  std::vector<std::vector<std::string>> result(s_.regions.size());
  if (!node.IsDefined() || node.IsNull()) return result;
  reader_.require_map(node, field);
  for (const auto& entry : node) {
    const std::string region_name = reader_.text(entry.first, field);
    const std::string entry_field = field + "." + region_name;
    const int k = s_.region_index(region_name);
    if (k < 0) reader_.fail(entry.first, entry_field, "unknown region '" + echoed(region_name) + "'");
    if (!result[k].empty()) reader_.fail(entry.first, entry_field, "region given twice");
    reader_.require_sequence(entry.second, entry_field);
    for (std::size_t i = 0; i < entry.second.size(); ++i) {
      // Services are LTL atomic propositions: start with a lowercase letter (Spot's convention,
      // where an uppercase initial would read as an operator).
      const std::string service = reader_.name(entry.second[i], entry_field + "[" + std::to_string(i) + "]");
      if (!std::islower(static_cast<unsigned char>(service[0])))
        reader_.fail(entry.second[i], entry_field + "[" + std::to_string(i) + "]",
                     "a service must start with a lowercase letter (got '" + echoed(service) + "')");
      result[k].push_back(service);
    }
  }
  return result;
}

void Loader::check_counts(const YAML::Node& root) const {
  const YAML::Node regions = root["regions"], agents = root["agents"], objects = root["objects"];
  if (!regions.IsDefined() || !regions.IsSequence() || regions.size() == 0) return;  // load_workspace_and_regions() reports it
  if (regions.size() > static_cast<std::size_t>(kMaxRegions))
    reader_.fail(regions, "regions", "at most " + std::to_string(kMaxRegions) + " regions are supported (got " +
                                         std::to_string(regions.size()) + ")");
  // Def. 7 (i) with the capacity rule: at most one object per region, agents up to the sum of the
  // capacities (a capacity beyond the largest allowed counts as that; load_workspace_and_regions()
  // reports it).
  if (objects.IsDefined() && objects.IsSequence() && objects.size() > regions.size())
    reader_.fail(objects, "objects", std::to_string(objects.size()) + " objects cannot fit in " + std::to_string(regions.size()) +
                                         " regions (at most one per region, Def. 7 (i))");
  std::uint64_t capacity = 0;
  for (std::size_t k = 0; k < regions.size(); ++k) {
    const YAML::Node given = regions[k].IsMap() ? regions[k]["capacity"] : YAML::Node();
    capacity += given ? std::min<std::uint64_t>(reader_.unsigned_integer(given, "regions[" + std::to_string(k) + "].capacity"), kMaxRegionCapacity) : 1;
  }
  if (agents.IsDefined() && agents.IsSequence() && agents.size() > capacity)
    reader_.fail(agents, "agents", std::to_string(agents.size()) + " agents cannot fit in " + std::to_string(regions.size()) + " regions " +
                                       (capacity == regions.size() ? std::string("(at most one per region, Def. 7 (i))")
                                                                   : "of total capacity " + std::to_string(capacity) + " (capacity rule)"));
}

void Loader::load_workspace_and_regions(const YAML::Node& root) {
  const YAML::Node workspace = root["workspace"];
  reader_.require_keys(workspace, "workspace", {"center", "radius"}, {"center", "radius"});
  s_.workspace = geometry::Ball(reader_.vec3(workspace["center"], "workspace.center"),
                                reader_.positive(workspace["radius"], "workspace.radius"));

  const YAML::Node regions = root["regions"];
  reader_.require_sequence(regions, "regions");
  if (regions.size() == 0) reader_.fail(regions, "regions", "at least one region is needed");
  for (std::size_t k = 0; k < regions.size(); ++k) {
    const std::string field = "regions[" + std::to_string(k) + "]";
    const YAML::Node node = regions[k];
    reader_.require_keys(node, field, {"name", "center", "radius", "capacity"}, {"name", "center", "radius"});
    Region region;
    region.name = reader_.name(node["name"], field + ".name");
    if (s_.region_index(region.name) >= 0) reader_.fail(node["name"], field + ".name", "duplicate region name '" + region.name + "'");
    region.ball = geometry::Ball(reader_.vec3(node["center"], field + ".center"), reader_.positive(node["radius"], field + ".radius"));
    if (node["capacity"]) region.capacity = count_from_1(node["capacity"], field + ".capacity", kMaxRegionCapacity, "agents");
    const double from_centre = (region.ball.center - s_.workspace.center).norm();
    if (from_centre + region.ball.radius >= s_.workspace.radius)
      reader_.fail(node, field, "region must lie inside the workspace: |p_k - p_0| + r_k = " +
                                    full_precision(from_centre + region.ball.radius) + " >= r_0 = " +
                                    full_precision(s_.workspace.radius));
    s_.regions.push_back(region);
  }

  // Sec. 3's partition conditions: |p_k - p_k'| > 4 max r and |p_k - p_0| < r_0 - 3 r_k.
  double max_radius = 0;
  for (const Region& r : s_.regions) max_radius = std::max(max_radius, r.ball.radius);
  for (std::size_t k = 0; k < s_.regions.size(); ++k) {
    const std::string field = "regions[" + std::to_string(k) + "]";
    const Region& r = s_.regions[k];
    const double from_centre = (r.ball.center - s_.workspace.center).norm();
    if (check_region_workspace_clearance_ && !(from_centre < s_.workspace.radius - 3 * r.ball.radius))
      reader_.fail(regions[k], field, "breaks the partition condition |p_k - p_0| < r_0 - 3 r_k (Sec. 3): " +
                                          full_precision(from_centre) + " >= " +
                                          full_precision(s_.workspace.radius - 3 * r.ball.radius) +
                                          " (relax it with checks: {region_workspace_clearance: false})");
    for (std::size_t m = 0; m < k; ++m) {
      const double apart = (r.ball.center - s_.regions[m].ball.center).norm();
      if (check_region_separation_ && !(apart > 4 * max_radius))
        reader_.fail(regions[k], field, "breaks the partition condition |p_k - p_k'| > 4 max r (Sec. 3) with " +
                                            s_.regions[m].name + ": " + full_precision(apart) +
                                            " <= " + full_precision(4 * max_radius));
      if (apart <= r.ball.radius + s_.regions[m].ball.radius)
        reader_.fail(regions[k], field, "overlaps region " + s_.regions[m].name);
    }
  }
}

void Loader::load_agents(const YAML::Node& root) {
  const YAML::Node agents = root["agents"];
  reader_.require_sequence(agents, "agents");
  if (agents.size() == 0) reader_.fail(agents, "agents", "at least one agent is needed");
  std::map<fs::path, std::shared_ptr<const geometry::KinematicChain>> chains;  // one load per file
  for (std::size_t i = 0; i < agents.size(); ++i) {
    const std::string field = "agents[" + std::to_string(i) + "]";
    const YAML::Node node = agents[i];
    reader_.require_keys(node, field, {"name", "model", "start", "labels", "task", "park", "carry"}, {"name", "model", "start"});
    Agent agent;
    agent.name = reader_.name(node["name"], field + ".name");
    if (s_.agent_index(agent.name) >= 0) reader_.fail(node["name"], field + ".name", "duplicate agent name '" + agent.name + "'");
    agent.model = model_path(node["model"], field + ".model");
    auto& chain = chains[agent.model];
    if (!chain) {
      try {
        chain = std::make_shared<const geometry::KinematicChain>(geometry::KinematicChain::load_urdf(agent.model));
      } catch (const InputError& error) {
        reader_.fail(node["model"], field + ".model", error.what());
      }
    }
    agent.chain = chain;
    if (agent.chain->num_positions() == 0) reader_.fail(node["model"], field + ".model", "an agent needs at least one joint");
    // The dynamics (eq. 1) need a positive definite inertia: every movable joint must move some mass.
    const std::vector<double> moved_mass = agent.chain->subtree_masses();
    for (const geometry::Joint& joint : agent.chain->joints())
      if (joint.type != geometry::JointType::kFixed && !(moved_mass[joint.child_link] > 0))
        reader_.fail(node["model"], field + ".model", "joint '" + joint.name + "' moves no mass (the links below it have mass 0)");
    for (int j = 0; j < agent.chain->num_positions(); ++j) {
      const geometry::Joint& joint = agent.chain->joint_of_position(j);
      if (joint.type != geometry::JointType::kPrismatic) continue;
      const Vec3 axis = joint_axis_at_zero(*agent.chain, joint);
      if (agent.base_x < 0 && std::abs(axis.x() - 1) < 1e-9) agent.base_x = j;
      if (agent.base_y < 0 && std::abs(axis.y() - 1) < 1e-9) agent.base_y = j;
    }
    if (agent.base_x < 0 || agent.base_y < 0)
      reader_.fail(node["model"], field + ".model",
                   "the agent needs prismatic joints along world +x and +y (its mobile base in the plane)");
    agent.start_region = region(node["start"], field + ".start");
    agent.labels = labels(node["labels"], field + ".labels");
    if (node["task"]) agent.task = reader_.text(node["task"], field + ".task");
    const int n = agent.chain->num_positions();
    // Omitted configurations are derived once every body is known (derive_configurations()).
    const auto read_offset = [&](const char* key, Eigen::VectorXd& offset) {
      if (!node[key]) return false;
      offset = reader_.vector(node[key], field + "." + key);
      if (offset.size() != n)
        reader_.fail(node[key], field + "." + key, "must have " + std::to_string(n) + " entries, one per joint (got " +
                                                       std::to_string(offset.size()) + ")");
      return true;
    };
    agent.park_derived = !read_offset("park", agent.park_offset);
    agent.carry_derived = !read_offset("carry", agent.carry_offset);
    s_.agents.push_back(std::move(agent));
  }
  // Def. 7 (i) with the capacity rule, at the start.
  std::vector<int> starting(s_.regions.size(), 0);
  for (std::size_t i = 0; i < s_.agents.size(); ++i) {
    const Region& start = s_.regions[s_.agents[i].start_region];
    if (++starting[s_.agents[i].start_region] <= start.capacity) continue;
    if (start.capacity == 1) require_distinct_starts(s_.agents, agents, "agents", "agent");
    reader_.fail(agents[i]["start"], "agents[" + std::to_string(i) + "].start",
                 "more agents start in region " + start.name + " than its capacity " + std::to_string(start.capacity) +
                     " (capacity rule, Def. 7 (i))");
  }
}

// The grasp frames X_OG of a cooperative object, one per carrier: given as [{xyz, rpy}], each origin
// within kGraspReach of the object's collision volume; or derived from its first <visual> box
// (docs/scenario.md, "Cooperative objects"): two carriers at the ends of its longer horizontal axis,
// three or four at the centres of its four side faces; each frame's x axis points into the object.
std::vector<geometry::Pose> Loader::grasp_frames(const YAML::Node& node, const std::string& field, const Object& object) const {
  std::vector<geometry::Pose> frames;
  const std::vector<geometry::Ellipsoid> body = object.chain->posed_ellipsoids(object.chain->link_poses(Eigen::VectorXd(0)));
  if (node.IsDefined()) {
    reader_.require_sequence(node, field);
    if (static_cast<int>(node.size()) != object.carriers)
      reader_.fail(node, field, "has " + std::to_string(node.size()) + " grasp frames, expected one per carrier (carriers: " +
                                    std::to_string(object.carriers) + ")");
    for (std::size_t g = 0; g < node.size(); ++g) {
      const std::string entry = field + "[" + std::to_string(g) + "]";
      reader_.require_keys(node[g], entry, {"xyz", "rpy"}, {"xyz"});
      Pose X_OG = Pose::Identity();
      X_OG.translation() = reader_.vec3(node[g]["xyz"], entry + ".xyz");
      if (node[g]["rpy"]) X_OG.linear() = geometry::rotation_from_rpy(reader_.vec3(node[g]["rpy"], entry + ".rpy"));
      const double gap = geometry::distance_to_point(body, X_OG.translation());
      if (gap > kGraspReach)
        reader_.fail(node[g]["xyz"], entry + ".xyz", "the grasp point " + text(X_OG.translation()) + " is " + full_precision(gap) +
                                                         " m from the object's collision volume; a grasp needs at most " +
                                                         full_precision(kGraspReach) + " m");
      frames.push_back(X_OG);
    }
    return frames;
  }
  const geometry::Link& link = object.chain->links().front();
  const auto box = std::find_if(link.visuals.begin(), link.visuals.end(),
                                [](const geometry::Visual& v) { return v.shape == geometry::Visual::Shape::kBox; });
  if (object.carriers > 4)
    reader_.fail(node, field, "not given, and only up to 4 grasp points are derived from the box (carriers: " +
                                  std::to_string(object.carriers) + "); give them explicitly");
  // Side-face centres of the box in its own frame, the longer horizontal axis first, with the yaw
  // that turns a frame's x axis towards the centre.
  const Vec3 half = box->size / 2;
  const int along = half.x() >= half.y() ? 0 : 1, across = 1 - along;
  struct Face {
    int axis;
    double sign;
  };
  const Face faces[] = {{along, -1}, {along, 1}, {across, -1}, {across, 1}};
  for (int g = 0; g < object.carriers; ++g) {
    Pose X_VG = Pose::Identity();
    X_VG.translation()[faces[g].axis] = faces[g].sign * half[faces[g].axis];
    const double yaw = std::atan2(-faces[g].sign * (faces[g].axis == 1), -faces[g].sign * (faces[g].axis == 0));
    X_VG.linear() = Eigen::AngleAxisd(yaw, Vec3::UnitZ()).toRotationMatrix();
    frames.push_back(box->X_LV * X_VG);
  }
  return frames;
}

void Loader::load_objects(const YAML::Node& root) {
  const YAML::Node objects = root["objects"];
  if (!objects.IsDefined() || objects.IsNull()) return;
  reader_.require_sequence(objects, "objects");
  for (std::size_t j = 0; j < objects.size(); ++j) {
    const std::string field = "objects[" + std::to_string(j) + "]";
    const YAML::Node node = objects[j];
    reader_.require_keys(node, field, {"name", "model", "start", "labels", "task", "spot", "carriers", "grasps"},
                         {"name", "model", "start"});
    Object object;
    object.name = reader_.name(node["name"], field + ".name");
    if (s_.object_index(object.name) >= 0 || s_.agent_index(object.name) >= 0)
      reader_.fail(node["name"], field + ".name", "duplicate name '" + object.name + "' (agents and objects share one namespace)");
    object.model = model_path(node["model"], field + ".model");
    try {
      object.chain = std::make_shared<const geometry::KinematicChain>(geometry::KinematicChain::load_urdf(object.model));
    } catch (const InputError& error) {
      reader_.fail(node["model"], field + ".model", error.what());
    }
    if (object.chain->num_positions() != 0)
      reader_.fail(node["model"], field + ".model", "an object is one rigid body: its URDF must have no movable joints");
    // The simulation makes the object one rigid body (dynamics/plant.h): one link, a mass, and a box
    // for its contact with the ground.
    if (object.chain->links().size() != 1)
      reader_.fail(node["model"], field + ".model", "an object is one rigid body: its URDF must have exactly one link (got " +
                                                        std::to_string(object.chain->links().size()) + ")");
    const geometry::Link& body = object.chain->links().front();
    if (!(body.inertial.mass > 0))
      reader_.fail(node["model"], field + ".model", "link '" + body.name + "' needs an <inertial> mass > 0 kg (got " +
                                                        full_precision(body.inertial.mass) + ")");
    if (std::none_of(body.visuals.begin(), body.visuals.end(),
                     [](const geometry::Visual& v) { return v.shape == geometry::Visual::Shape::kBox; }))
      reader_.fail(node["model"], field + ".model", "link '" + body.name + "' needs a <visual> <box>: the simulation uses it for the object's contact with the ground");
    if (object.chain->num_ellipsoids() == 0)
      reader_.fail(node["model"], field + ".model", "the object has no collision volume");
    object.start_region = region(node["start"], field + ".start");
    object.labels = labels(node["labels"], field + ".labels");
    if (node["task"]) object.task = reader_.text(node["task"], field + ".task");
    object.spot_derived = !node["spot"];
    if (node["spot"]) object.spot = reader_.vec3(node["spot"], field + ".spot");
    if (node["carriers"]) {
      object.carriers = count_from_1(node["carriers"], field + ".carriers", static_cast<int>(s_.agents.size()),
                                     "(the scenario has " + std::to_string(s_.agents.size()) + " agents)");
      int largest = 0;
      for (const Region& r : s_.regions) largest = std::max(largest, r.capacity);
      if (object.carriers > largest)
        reader_.fail(node["carriers"], field + ".carriers", std::to_string(object.carriers) + " carriers exceed every region's capacity (largest " +
                                                            std::to_string(largest) + "): they could never stand with the object; give some region a capacity of " +
                                                            std::to_string(object.carriers));
    }
    if (node["grasps"] && object.carriers == 1)
      reader_.fail(node["grasps"], field + ".grasps",
                   "grasp points are for objects with carriers >= 2; a single carrier holds the object as its agent's carry configuration puts it");
    if (object.carriers > 1) {
      object.grasps_derived = !node["grasps"];
      object.grasps = grasp_frames(node["grasps"], field + ".grasps", object);
    }
    s_.objects.push_back(std::move(object));
  }
  require_distinct_starts(s_.objects, objects, "objects", "object");
}

// Sec. 3: the service sets Psi_i and Psi_Oj of different agents and objects are disjoint.
void Loader::check_services(const YAML::Node& root) const {
  std::map<std::string, std::string> owner;
  auto claim = [&](const std::vector<std::vector<std::string>>& labels, const std::string& who, const YAML::Node& node,
                   const std::string& field) {
    for (const auto& services : labels) {
      for (const std::string& service : services) {
        auto [it, inserted] = owner.emplace(service, who);
        if (!inserted && it->second != who)
          reader_.fail(node, field, "service '" + service + "' belongs to both " + it->second + " and " + who +
                                        " (the paper's service sets are disjoint, Sec. 3)");
      }
    }
  };
  for (std::size_t i = 0; i < s_.agents.size(); ++i)
    claim(s_.agents[i].labels, s_.agents[i].name, root["agents"][i], "agents[" + std::to_string(i) + "].labels");
  for (std::size_t j = 0; j < s_.objects.size(); ++j)
    claim(s_.objects[j].labels, s_.objects[j].name, root["objects"][j], "objects[" + std::to_string(j) + "].labels");
}

void Loader::load_grasps(const YAML::Node& root) {
  s_.initial_grasp.assign(s_.agents.size(), -1);
  const YAML::Node grasped = root["grasped"];
  if (!grasped.IsDefined() || grasped.IsNull()) return;
  reader_.require_map(grasped, "grasped");
  std::vector<int> holders(s_.objects.size(), 0);
  for (const auto& entry : grasped) {
    const std::string agent_name = reader_.text(entry.first, "grasped");
    const std::string field = "grasped." + agent_name;
    const int i = s_.agent_index(agent_name);
    if (i < 0) reader_.fail(entry.first, field, "unknown agent '" + echoed(agent_name) + "'");
    if (s_.initial_grasp[i] >= 0) reader_.fail(entry.first, field, "agent given twice");
    const std::string object_name = reader_.text(entry.second, field);
    const int j = s_.object_index(object_name);
    if (j < 0) reader_.fail(entry.second, field, "unknown object '" + echoed(object_name) + "'");
    if (++holders[j] > s_.objects[j].carriers)
      reader_.fail(entry.second, field, s_.objects[j].carriers == 1 ? "object " + object_name + " is held by two agents"
                                                                    : "object " + object_name + " is held by more than its " +
                                                                          std::to_string(s_.objects[j].carriers) + " carriers");
    if (s_.objects[j].start_region != s_.agents[i].start_region)
      reader_.fail(entry.second, field, "agent " + agent_name + " (in " + s_.regions[s_.agents[i].start_region].name +
                                            ") cannot hold object " + object_name + " (in " +
                                            s_.regions[s_.objects[j].start_region].name + "): a grasp needs co-location (Def. 4)");
    s_.initial_grasp[i] = j;
  }
  for (std::size_t j = 0; j < s_.objects.size(); ++j)
    if (holders[j] != 0 && holders[j] != s_.objects[j].carriers)
      reader_.fail(grasped, "grasped", "object " + s_.objects[j].name + " is held by " + std::to_string(holders[j]) + " agents, it takes " +
                                           std::to_string(s_.objects[j].carriers) + " carriers (all of them or none)");
}

// park, carry and spot where the scenario leaves them out (docs/scenario.md, "Derived
// configurations"): parks first (avoiding the objects whose spots are given), then the first object's
// spot together with the carries, which are solved against it, then the other objects' spots, which
// every agent's carry must reach. Derived values then pass the same checks as given ones.
void Loader::derive_configurations(const YAML::Node& root) {
  const DerivationContext context{&s_.regions, s_.simulation.epsilon};
  const auto field_of = [](const char* kind, std::size_t index, const char* key) {
    return std::string(kind) + "[" + std::to_string(index) + "]." + key;
  };
  std::vector<const Object*> placed;
  for (const Object& object : s_.objects)
    if (!object.spot_derived) placed.push_back(&object);
  for (std::size_t i = 0; i < s_.agents.size(); ++i) {
    Agent& agent = s_.agents[i];
    if (!agent.park_derived) continue;
    Derived park = derive_park(agent, placed, context);
    if (!park.problem.empty())
      reader_.fail(agent_key(root, i, "park"), field_of("agents", i, "park"), "not given, and " + park.problem + "; give it explicitly");
    agent.park_offset = std::move(park.value);
  }
  std::vector<const Agent*> all, carrying, to_derive;
  for (Agent& agent : s_.agents) {
    all.push_back(&agent);
    (agent.carry_derived ? to_derive : carrying).push_back(&agent);
    if (agent.carry_derived && std::all_of(s_.objects.begin(), s_.objects.end(), [](const Object& o) { return o.carriers > 1; }))
      agent.carry_offset = agent.park_offset;  // nothing one agent carries
  }
  // Carries are solved against the first object one agent carries; a cooperative object is held at
  // its grasp points instead, so its spot only keeps clear of the parked agents.
  std::size_t first_single = s_.objects.size();
  for (std::size_t j = s_.objects.size(); j-- > 0;)
    if (s_.objects[j].carriers == 1) first_single = j;
  for (std::size_t j = 0; j < s_.objects.size(); ++j) {
    Object& object = s_.objects[j];
    const YAML::Node node = root["objects"][j];
    std::vector<Eigen::VectorXd> carries;
    const bool cooperative = object.carriers > 1;
    if (object.spot_derived) {
      SpotResult spot = derive_spot(object, cooperative ? std::vector<const Agent*>{} : j == first_single ? carrying : all,
                                    j == first_single ? to_derive : std::vector<const Agent*>{}, all, context);
      if (!spot.problem.empty())
        reader_.fail(node, field_of("objects", j, "spot"), "not given, and " + spot.problem + "; give it explicitly");
      object.spot = spot.spot;
      carries = std::move(spot.carry_out);
    } else if (j == first_single) {
      for (const Agent* agent : to_derive) {
        Derived carry = derive_carry(*agent, object, context);
        if (!carry.problem.empty()) {
          const std::size_t i = static_cast<std::size_t>(agent - s_.agents.data());
          reader_.fail(agent_key(root, i, "carry"), field_of("agents", i, "carry"), "not given, and " + carry.problem + "; give it explicitly");
        }
        carries.push_back(std::move(carry.value));
      }
    }
    for (std::size_t k = 0; k < carries.size(); ++k) s_.agents[static_cast<std::size_t>(to_derive[k] - s_.agents.data())].carry_offset = carries[k];
  }
}

// X_EO is the same in every region: the carrying configuration translates with the region centre
// in x and y only, and the object's rest height is absolute.
void Loader::compute_grasp_transforms() {
  const Region& reference = s_.regions.front();
  s_.grasp_transform.assign(s_.agents.size(), std::vector<Pose>(s_.objects.size(), Pose::Identity()));
  for (std::size_t i = 0; i < s_.agents.size(); ++i) {
    const Agent& agent = s_.agents[i];
    const std::vector<Pose> X_WL = agent.chain->link_poses(agent.carrying_configuration(reference));
    const Pose& X_WE = X_WL[agent.chain->end_effector_link()];
    for (std::size_t j = 0; j < s_.objects.size(); ++j)
      s_.grasp_transform[i][j] = X_WE.inverse() * s_.objects[j].rest_pose(reference);
  }
}

// Assumption 1 and Problem 1: in every region, each agent parked, each agent carrying and each
// object at rest lie inside the region with margin epsilon (Defs. 1-2); at the start nothing touches.
// The node of agents[i].key for error locations, or the agent's own node when the key is absent
// (its default was used).
YAML::Node Loader::agent_key(const YAML::Node& root, std::size_t i, const char* key) const {
  const YAML::Node agent = root["agents"][i];
  return agent[key] ? agent[key] : agent;
}

void Loader::check_assumption_1(const YAML::Node& root) const {
  const double epsilon = s_.simulation.epsilon;
  for (std::size_t i = 0; i < s_.agents.size(); ++i) {
    const Agent& agent = s_.agents[i];
    const std::string field = "agents[" + std::to_string(i) + "]";
    for (const Region& region : s_.regions) {
      for (const bool carrying : {false, true}) {
        const Eigen::VectorXd q = carrying ? agent.carrying_configuration(region) : agent.parking_configuration(region);
        // The configuration must be reachable: every coordinate within its URDF limits (base joints
        // included, which carry the region centre).
        for (int j = 0; j < q.size(); ++j) {
          const geometry::Joint& joint = agent.chain->joint_of_position(j);
          if (q[j] < joint.lower || q[j] > joint.upper)
            reader_.fail(agent_key(root, i, carrying ? "carry" : "park"), field + (carrying ? ".carry" : ".park"),
                         "in region " + region.name + " joint '" + joint.name + "' would be at " + full_precision(q[j]) +
                             ", outside its URDF limits [" + full_precision(joint.lower) + ", " +
                             full_precision(joint.upper) + "] (Assumption 1 configurations must be reachable)");
        }
        if (&region == &s_.regions.front()) {  // self-contact does not depend on the region
          const std::string contact = self_contact(*agent.chain, q);
          if (!contact.empty())
            reader_.fail(agent_key(root, i, carrying ? "carry" : "park"), field + (carrying ? ".carry" : ".park"),
                         std::string("in the ") + (carrying ? "carrying" : "parking") + " configuration " + contact +
                             " (self-contact: links not joined by one joint must stay apart, Sec. 3)");
        }
        const double margin = geometry::containment_margin(agent.chain->posed_ellipsoids(agent.chain->link_poses(q)), region.ball);
        if (margin < epsilon)
          reader_.fail(agent_key(root, i, carrying ? "carry" : "park"), field + (carrying ? ".carry" : ".park"),
                       "in region " + region.name + " the agent's body is not inside the region with margin epsilon = " +
                           full_precision(epsilon) + " m (Defs. 1-2, Assumption 1): margin " + full_precision(margin) + " m");
      }
    }
  }
  for (std::size_t j = 0; j < s_.objects.size(); ++j) {
    const Object& object = s_.objects[j];
    for (const Region& region : s_.regions) {
      const double margin = geometry::containment_margin(object.chain->posed_ellipsoids(object.chain->link_poses(
                                                         Eigen::VectorXd(0), object.rest_pose(region))),
                                                     region.ball);
      if (margin < epsilon)
        reader_.fail(root["objects"][j]["spot"], "objects[" + std::to_string(j) + "].spot",
                     "in region " + region.name + " the object at its spot is not inside the region with margin epsilon (Def. 2): margin " +
                         full_precision(margin) + " m");
    }
    // Assumption 1: a parked agent and an object at rest share a region without touching.
    for (std::size_t i = 0; i < s_.agents.size(); ++i) {
      const Agent& agent = s_.agents[i];
      for (const Region& region : s_.regions) {
        const auto agent_body = agent.chain->posed_ellipsoids(agent.chain->link_poses(agent.parking_configuration(region)));
        const auto object_body = object.chain->posed_ellipsoids(object.chain->link_poses(Eigen::VectorXd(0), object.rest_pose(region)));
        if (!bodies_disjoint(agent_body, object_body))
          reader_.fail(agent_key(root, i, "park"), "agents[" + std::to_string(i) + "].park",
                       "in region " + region.name + " the parked agent touches object " + object.name +
                           " at its spot (Assumption 1 needs them collision-free)");
      }
    }
    // A grasp needs the end-effector at the object (kGraspReach), and the held object may touch
    // only the end-effector's links (self-contact, Sec. 3). Both translate with the region centre,
    // so the first region decides them. A cooperative object is held at its grasp points, which the
    // executor reaches by its own configurations (docs/control.md "Cooperative groups"), not `carry`.
    for (std::size_t i = 0; i < s_.agents.size() && object.carriers == 1; ++i) {
      const Agent& agent = s_.agents[i];
      const Region& region = s_.regions.front();
      const GraspReach reach = grasp_reach(agent, agent.carry_offset, object, region);
      if (reach.to_volume > kGraspReach)
        reader_.fail(agent_key(root, i, "carry"), "agents[" + std::to_string(i) + "].carry",
                     "in the carrying configuration the frame origin of the " + end_effector_phrase(*agent.chain) + " is " +
                         full_precision(reach.to_volume) + " m from the collision volume of object " + object.name +
                         " resting at its spot (object frame at " + text(reach.p_WO) + " in region " + region.name +
                         "); a grasp needs at most " + full_precision(kGraspReach) + " m");
      const std::string contact =
          self_contact(*agent.chain, agent.carrying_configuration(region),
                       object.chain->posed_ellipsoids(object.chain->link_poses(Eigen::VectorXd(0), object.rest_pose(region))), object.name);
      if (!contact.empty())
        reader_.fail(agent_key(root, i, "carry"), "agents[" + std::to_string(i) + "].carry",
                     "in the carrying configuration holding " + object.name + ", " + contact +
                         " (self-contact: a held object may touch only the links rigidly fixed to the " +
                         end_effector_phrase(*agent.chain) + ", Sec. 3)");
    }
  }
}

// The capacity rule in the continuous world: a region that takes several agents must fit any two of
// them parked side by side without contact (Problem 1 (i) among the agents sharing it).
void Loader::check_shared_regions(const YAML::Node& root) const {
  for (const Region& region : s_.regions) {
    if (region.capacity < 2) continue;
    for (std::size_t i = 0; i < s_.agents.size(); ++i)
      for (std::size_t m = 0; m < i; ++m) {
        const Agent& a = s_.agents[i];
        const Agent& b = s_.agents[m];
        if (!bodies_disjoint(a.chain->posed_ellipsoids(a.chain->link_poses(a.parking_configuration(region))),
                             b.chain->posed_ellipsoids(b.chain->link_poses(b.parking_configuration(region)))))
          reader_.fail(agent_key(root, i, "park"), "agents[" + std::to_string(i) + "].park",
                       "parked in region " + region.name + " (capacity " + std::to_string(region.capacity) + ") the agent touches agent " +
                           b.name + " parked there: a region that takes several agents must fit them side by side (capacity rule)");
      }
  }
}

// A cooperative object's group as the round executor forms it (plan_joint_grasp): any `carriers` of
// the agents, parked in a region that takes them, grasp the object at its spot. Each needs its grasp
// configuration; the group must be free of contact except where the grasp fixes it (bodies rigid
// with an end-effector, against the object or another holder's such bodies: docs/control.md
// "Cooperative groups") and of the agents that may be parked beside it (Problem 1 (i)), and it must
// fit every region that takes it with margin epsilon (Defs. 1-2), for a transport translates it
// rigidly. Parks and spots are offsets from the region centre, so the group is built in one region
// and compared with the other regions' balls shifted by the difference of the centres.
void Loader::check_cooperative_groups(const YAML::Node& root) const {
  const int num_agents = static_cast<int>(s_.agents.size());
  for (std::size_t j = 0; j < s_.objects.size(); ++j) {
    const Object& object = s_.objects[j];
    if (object.carriers < 2) continue;
    const char* key = object.grasps_derived ? "carriers" : "grasps";
    const YAML::Node node = root["objects"][j][key];
    const std::string field = "objects[" + std::to_string(j) + "]." + key;
    // The check is exhaustive, so its cost is bounded up front (a scenario with that many agents
    // sharing regions would not plan in reasonable time either).
    constexpr double kMaxChoices = 20000;
    double choices = 1;
    for (int k = 0; k < object.carriers; ++k) choices = choices * (num_agents - k) / (k + 1);
    if (choices > kMaxChoices)
      reader_.fail(node, field, std::to_string(num_agents) + " agents give " + full_precision(std::round(choices)) + " choices of " +
                                    std::to_string(object.carriers) + " carriers; Ferry checks every choice when it reads the scenario and supports at most " +
                                    full_precision(kMaxChoices));
    std::vector<const Region*> taking;
    for (const Region& region : s_.regions)
      if (region.capacity >= object.carriers) taking.push_back(&region);
    const Region& home = *taking.front();  // load_objects refused carriers above every capacity
    const int home_index = static_cast<int>(&home - s_.regions.data());
    const bool others_beside =
        std::any_of(taking.begin(), taking.end(), [&](const Region* r) { return r->capacity > object.carriers; });
    const Pose X_WO = object.rest_pose(home);
    const std::vector<geometry::Ellipsoid> object_body = object.chain->posed_ellipsoids(object.chain->link_poses(Eigen::VectorXd(0), X_WO));
    // Every choice of holders, in agent order (the order the executor assigns grasp points in).
    std::vector<int> holders(object.carriers);
    for (int k = 0; k < object.carriers; ++k) holders[k] = k;
    for (bool more = true; more;) {
      std::vector<Eigen::VectorXd> q_parked;
      std::string names;
      for (std::size_t k = 0; k < holders.size(); ++k) {
        q_parked.push_back(s_.agents[holders[k]].parking_configuration(home));
        names += (k == 0 ? "" : k + 1 == holders.size() ? " and " : ", ") + s_.agents[holders[k]].name;
      }
      const std::string when = "when " + names + " grasp " + object.name + " together in region " + home.name;
      const JointGrasp grasp = plan_joint_grasp(s_, static_cast<int>(j), home_index, X_WO, holders, q_parked);
      struct Body {
        geometry::Ellipsoid ellipsoid;
        int owner;               // the holder's index in `holders`, -1 for the object
        bool rigid_with_object;  // rigid with its holder's end-effector, or the object's own
        std::string name;
      };
      std::vector<Body> group;
      for (const geometry::Ellipsoid& e : object_body) group.push_back({e, -1, true, "object " + object.name});
      for (std::size_t k = 0; k < holders.size(); ++k) {
        const Agent& agent = s_.agents[holders[k]];
        if (grasp.q[k].size() == 0)
          reader_.fail(node, field, when + ", " + agent.name + " cannot reach its grasp point " + std::to_string(grasp.grasp_point[k]) +
                                        " (at " + text(grasp.p_W[k]) + " in the world) from its carrying configuration within its joint limits");
        const std::vector<bool> rigid = links_rigid_with_end_effector(*agent.chain);
        const std::vector<geometry::EllipsoidId> ids = agent.chain->ellipsoid_ids();
        const std::vector<geometry::Ellipsoid> bodies = agent.chain->posed_ellipsoids(agent.chain->link_poses(grasp.q[k]));
        for (std::size_t e = 0; e < bodies.size(); ++e)
          group.push_back({bodies[e], static_cast<int>(k), rigid[ids[e].link], "link '" + agent.chain->links()[ids[e].link].name + "' of " + agent.name});
        const std::string contact = self_contact(*agent.chain, grasp.q[k]);
        if (!contact.empty())
          reader_.fail(node, field, when + ", in its grasp configuration " + agent.name + "'s " + contact + " (self-contact, Sec. 3)");
      }
      for (std::size_t a = 0; a < group.size(); ++a)
        for (std::size_t b = 0; b < a; ++b)
          if (group[a].owner != group[b].owner && !(group[a].rigid_with_object && group[b].rigid_with_object) &&
              !ellipsoids_disjoint(group[a].ellipsoid, group[b].ellipsoid))
            reader_.fail(node, field, when + ", at their grasp configurations " + group[a].name + " touches " + group[b].name +
                                          " (only bodies rigid with the grasps may touch the object and each other)");
      for (int other = 0; other < num_agents && others_beside; ++other) {
        if (std::find(holders.begin(), holders.end(), other) != holders.end()) continue;
        const Agent& agent = s_.agents[other];
        const auto parked = agent.chain->posed_ellipsoids(agent.chain->link_poses(agent.parking_configuration(home)));
        for (const Body& body : group)
          if (!bodies_disjoint(parked, {body.ellipsoid}))
            reader_.fail(node, field, when + ", " + body.name + " touches agent " + agent.name +
                                          " parked beside them (a region that takes more agents than carriers must fit both)");
      }
      for (const Region* region : taking) {
        const Vec3 shifted(home.ball.center.x(), home.ball.center.y(), region->ball.center.z());
        for (const Body& body : group)
          if (!geometry::inside_ball(body.ellipsoid, geometry::Ball(shifted, region->ball.radius), s_.simulation.epsilon))
            reader_.fail(node, field, when + " and carry it to region " + region->name + ", " + body.name +
                                          " sticks out of that region (the group must fit it with margin epsilon = " +
                                          full_precision(s_.simulation.epsilon) + " m, Defs. 1-2)");
      }
      // The next choice of holders in lexicographic order.
      int k = object.carriers - 1;
      while (k >= 0 && holders[k] == num_agents - object.carriers + k) --k;
      more = k >= 0;
      if (more) {
        ++holders[k];
        for (int m = k + 1; m < object.carriers; ++m) holders[m] = holders[m - 1] + 1;
      }
    }
  }
}

Action parse_action(const YamlReader& reader, const Scenario& s, const YAML::Node& node, const std::string& field, int agent,
                    const DiscreteState& state) {
  Action action;
  action.agent = agent;
  action.from = state.agent_region[agent];
  action.to = action.from;
  if (node.IsScalar() && node.Scalar() == "idle") return action;
  reader.require_map(node, field);
  auto object_of = [&](const char* key) {
    const std::string name = reader.text(node[key], field + "." + key);
    const int j = s.object_index(name);
    if (j < 0) reader.fail(node[key], field + "." + key, "unknown object '" + echoed(name) + "'");
    return j;
  };
  auto region_of = [&](const char* key) {
    const std::string name = reader.text(node[key], field + "." + key);
    const int k = s.region_index(name);
    if (k < 0) reader.fail(node[key], field + "." + key, "unknown region '" + echoed(name) + "'");
    return k;
  };
  if (node["goto"]) {
    reader.require_keys(node, field, {"goto"}, {"goto"});
    action.type = ActionType::kGoto;
    action.to = region_of("goto");
  } else if (node["transport"]) {
    reader.require_keys(node, field, {"transport", "to"}, {"transport", "to"});
    action.type = ActionType::kTransport;
    action.object = object_of("transport");
    action.to = region_of("to");
  } else if (node["grasp"]) {
    reader.require_keys(node, field, {"grasp"}, {"grasp"});
    action.type = ActionType::kGrasp;
    action.object = object_of("grasp");
  } else if (node["release"]) {
    reader.require_keys(node, field, {"release"}, {"release"});
    action.type = ActionType::kRelease;
    action.object = object_of("release");
  } else {
    reader.fail(node, field, "must be idle, {goto: REGION}, {transport: OBJECT, to: REGION}, {grasp: OBJECT} or {release: OBJECT}");
  }
  return action;
}

void Loader::load_rounds(const YAML::Node& root) {
  const YAML::Node rounds = root["rounds"];
  if (!rounds.IsDefined() || rounds.IsNull()) return;
  reader_.require_sequence(rounds, "rounds");
  DiscreteState state = s_.initial_state();
  for (std::size_t r = 0; r < rounds.size(); ++r) {
    const std::string field = "rounds[" + std::to_string(r) + "]";
    const YAML::Node node = rounds[r];
    reader_.require_map(node, field);
    Round round(s_.agents.size());
    for (std::size_t i = 0; i < s_.agents.size(); ++i) {
      round[i].agent = static_cast<int>(i);
      round[i].from = round[i].to = state.agent_region[i];
    }
    std::set<int> given;
    for (const auto& entry : node) {
      const std::string agent_name = reader_.text(entry.first, field);
      const int i = s_.agent_index(agent_name);
      if (i < 0) reader_.fail(entry.first, field + "." + echoed(agent_name), "unknown agent '" + echoed(agent_name) + "'");
      if (!given.insert(i).second) reader_.fail(entry.first, field + "." + agent_name, "agent given twice");
      round[i] = parse_action(reader_, s_, entry.second, field + "." + agent_name, i, state);
    }
    const std::string problem = check_round(s_, state, round);
    if (!problem.empty()) reader_.fail(node, field, problem);
    state = s_.apply(state, round);
    s_.rounds.push_back(std::move(round));
  }
}

void Loader::load_parameters(const YAML::Node& root) {
  if (const YAML::Node control = root["control"]) {
    reader_.require_keys(control, "control", {"kappa", "k", "d"}, {});
    if (control["kappa"]) s_.control.kappa = reader_.positive(control["kappa"], "control.kappa");
    if (control["k"]) s_.control.k = reader_.positive(control["k"], "control.k");
    if (control["d"]) s_.control.d = reader_.positive(control["d"], "control.d");
  }
  if (const YAML::Node sim = root["simulation"]) {
    reader_.require_keys(sim, "simulation", {"dt", "max_round_time", "sample_period", "epsilon"}, {});
    if (sim["dt"]) s_.simulation.dt = reader_.positive(sim["dt"], "simulation.dt");
    if (sim["max_round_time"]) s_.simulation.max_round_time = reader_.positive(sim["max_round_time"], "simulation.max_round_time");
    if (sim["sample_period"])
      s_.simulation.sample_period = reader_.positive(sim["sample_period"], "simulation.sample_period");
    else  // the largest whole multiple of dt up to kStrictSamplePeriod, and at least one step
      s_.simulation.sample_period = s_.simulation.dt * std::max(1.0, std::floor(kStrictSamplePeriod / s_.simulation.dt + 1e-9));
    if (sim["epsilon"]) s_.simulation.epsilon = reader_.positive(sim["epsilon"], "simulation.epsilon");
    if (s_.simulation.dt > 0.1) reader_.fail(sim["dt"], "simulation.dt", "must be at most 0.1 s (got " + full_precision(s_.simulation.dt) + ")");
    const double steps = s_.simulation.sample_period / s_.simulation.dt;
    if (steps < 1 - 1e-9 || std::abs(steps - std::round(steps)) > 1e-6 * steps)
      reader_.fail(root["simulation"], "simulation.sample_period",
                   "must be a whole multiple of dt (got " + full_precision(s_.simulation.sample_period) + " with dt " +
                       full_precision(s_.simulation.dt) + ")");
    if (s_.simulation.max_round_time / s_.simulation.dt > 1e8)
      reader_.fail(root["simulation"], "simulation.max_round_time", "more than 10^8 steps per round");
  }
  if (root["seed"]) s_.simulation.seed = reader_.unsigned_integer(root["seed"], "seed");
}

Scenario Loader::load() {
  const YAML::Node root = reader_.load_map(content_, "a scenario");
  reader_.require_keys(root, "",
                       {"name", "description", "workspace", "regions", "agents", "objects", "grasped", "rounds", "control",
                        "simulation", "seed", "checks"},
                       {"name", "workspace", "regions", "agents"});
  s_.source = path_;
  s_.name = reader_.name(root["name"], "name");
  if (root["description"]) reader_.text(root["description"], "description");  // free text, but text
  if (const YAML::Node checks = root["checks"]) {
    reader_.require_keys(checks, "checks", {"region_workspace_clearance", "region_separation"}, {});
    if (checks["region_workspace_clearance"])
      check_region_workspace_clearance_ = reader_.boolean(checks["region_workspace_clearance"], "checks.region_workspace_clearance");
    if (checks["region_separation"]) check_region_separation_ = reader_.boolean(checks["region_separation"], "checks.region_separation");
  }
  check_counts(root);  // before any per-entry work: URDF loading, the pairwise region checks
  load_parameters(root);
  load_workspace_and_regions(root);
  load_agents(root);
  load_objects(root);
  check_services(root);
  load_grasps(root);
  derive_configurations(root);
  compute_grasp_transforms();
  check_assumption_1(root);
  check_shared_regions(root);
  check_cooperative_groups(root);
  load_rounds(root);
  return std::move(s_);
}

}  // namespace

Eigen::VectorXd Agent::parking_configuration(const Region& region) const { return offset_by_region(*this, park_offset, region); }

Eigen::VectorXd Agent::carrying_configuration(const Region& region) const { return offset_by_region(*this, carry_offset, region); }

Pose Object::rest_pose(const Region& region) const {
  Pose X_WO = Pose::Identity();
  X_WO.translation() = Vec3(region.ball.center.x() + spot.x(), region.ball.center.y() + spot.y(), spot.z());
  return X_WO;
}

int Scenario::region_index(const std::string& n) const { return index_of(regions, n); }
int Scenario::agent_index(const std::string& n) const { return index_of(agents, n); }
int Scenario::object_index(const std::string& n) const { return index_of(objects, n); }

DiscreteState Scenario::initial_state() const {
  DiscreteState state;
  for (const Agent& a : agents) state.agent_region.push_back(a.start_region);
  for (const Object& o : objects) state.object_region.push_back(o.start_region);
  state.grasp = initial_grasp;
  state.grasp.resize(agents.size(), -1);
  return state;
}

Eigen::VectorXd Scenario::initial_configuration(int agent) const {
  const Agent& a = agents.at(agent);
  const Region& start = regions.at(a.start_region);
  return initial_grasp.at(agent) >= 0 ? a.carrying_configuration(start) : a.parking_configuration(start);
}

Pose Scenario::initial_object_pose(int object) const {
  const Object& o = objects.at(object);
  return o.rest_pose(regions.at(o.start_region));
}

DiscreteNames Scenario::names() const {
  DiscreteNames names;
  for (const Region& r : regions) names.regions.push_back(r.name);
  for (const Agent& a : agents) names.agents.push_back(a.name);
  for (const Object& o : objects) names.objects.push_back(o.name);
  for (const Region& r : regions) names.region_capacity.push_back(r.capacity);
  for (const Object& o : objects) names.object_carriers.push_back(o.carriers);
  return names;
}

std::string check_round(const Scenario& s, const DiscreteState& state, const Round& round) { return ferry::check_round(s.names(), state, round); }

std::string cooperative_feature(const Scenario& s) {
  for (std::size_t j = 0; j < s.objects.size(); ++j)
    if (s.objects[j].carriers > 1) return "objects[" + std::to_string(j) + "].carriers is " + std::to_string(s.objects[j].carriers);
  for (std::size_t k = 0; k < s.regions.size(); ++k)
    if (s.regions[k].capacity > 1) return "regions[" + std::to_string(k) + "].capacity is " + std::to_string(s.regions[k].capacity);
  return "";
}

Scenario load_scenario(const fs::path& path) { return Loader(path, read_input_file(path, "scenario", kMaxScenarioBytes)).load(); }

Scenario load_scenario_text(const std::string& yaml, const fs::path& as_path) { return Loader(as_path, yaml).load(); }

}  // namespace ferry::scenario
