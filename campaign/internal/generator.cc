#include "campaign/internal/generator.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <vector>

#include "common/errors.h"

namespace ferry::campaign::internal {
namespace fs = std::filesystem;

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr int kMaxRegions = 32;  // the scenario's limit (scenario/scenario.h, kMaxRegions)

// A uniform index in [0, n) from the raw 64-bit stream, by rejection: the standard distributions
// may differ between library implementations, and a campaign must expand identically everywhere.
std::size_t uniform_index(std::mt19937_64& rng, std::size_t n) {
  const std::uint64_t limit = std::mt19937_64::max() - std::mt19937_64::max() % n;
  std::uint64_t draw;
  do draw = rng();
  while (draw >= limit);
  return static_cast<std::size_t>(draw % n);
}

// Fisher–Yates with uniform_index: a uniformly random order of 0 … n-1.
std::vector<int> shuffled(std::mt19937_64& rng, int n) {
  std::vector<int> order(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) order[static_cast<std::size_t>(i)] = i;
  for (std::size_t i = order.size(); i > 1; --i) std::swap(order[i - 1], order[uniform_index(rng, i)]);
  return order;
}

YAML::Node flow(YAML::Node node) {
  node.SetStyle(YAML::EmitterStyle::Flow);
  return node;
}

YAML::Node number_list(const std::vector<double>& values) {
  YAML::Node list;
  for (double v : values) list.push_back(full_precision(v));
  return flow(list);
}

// Field access with the sweep's overrides in front; records which generator fields were read.
class Fields {
 public:
  Fields(const YamlReader& reader, const Overrides& overrides, std::set<std::string>& read)
      : reader_(reader), overrides_(overrides), read_(read) {}

  YAML::Node at(const YAML::Node& parent, const std::string& parent_path, const std::string& key) const {
    const std::string path = parent_path + "." + key;
    read_.insert(path);
    const auto it = overrides_.find(path);
    return it != overrides_.end() ? it->second : parent[key];
  }
  std::vector<double> numbers(const YAML::Node& node, const std::string& path) const {
    if (!node.IsSequence() || node.size() == 0) reader_.fail(node, path, "must be a list of numbers (got " + YamlReader::show(node) + ")");
    const Eigen::VectorXd values = reader_.vector(node, path);  // the shared reader's element checks
    return {values.data(), values.data() + values.size()};
  }
  const YamlReader& reader() const { return reader_; }

 private:
  const YamlReader& reader_;
  const Overrides& overrides_;
  std::set<std::string>& read_;
};

// Region centres (m) of the layout and their common radius. The partition conditions of Sec. 3 are
// ‖p_k − p_k'‖ > 4 max r (regions far enough apart for the navigation function's point-world
// terms) and ‖p_k − p_0‖ < r_0 − 3 r_k (each region well inside the workspace): the nearest pair
// is placed `spacing` (> 1) times 4 r apart and the workspace radius is the farthest centre's
// distance plus (3 + spacing) r.
struct Layout {
  std::vector<std::array<double, 3>> centres;
  double radius = 1, workspace_radius = 0;
  int capacity = 1;  // agents per region at once (docs/scenario.md, "Regions")
};

Layout read_layout(const Fields& f, const YAML::Node& generator) {
  const YamlReader& r = f.reader();
  const YAML::Node node = f.at(generator, "generator", "layout");
  r.require_keys(node, "generator.layout", {"shape", "regions", "rows", "columns", "radius", "height", "spacing", "capacity"}, {"shape"});
  const std::string shape = r.choice(f.at(node, "generator.layout", "shape"), "generator.layout.shape", {"ring", "grid"});
  Layout layout;
  const YAML::Node radius = f.at(node, "generator.layout", "radius"), height = f.at(node, "generator.layout", "height"),
                   spacing_node = f.at(node, "generator.layout", "spacing");
  layout.radius = radius ? r.positive(radius, "generator.layout.radius") : 1.0;
  if (const YAML::Node capacity = f.at(node, "generator.layout", "capacity"))
    layout.capacity = static_cast<int>(r.integer(capacity, "generator.layout.capacity", 1, 64));
  const double z = height ? r.number(height, "generator.layout.height") : 0.2;
  const double spacing = spacing_node ? r.number(spacing_node, "generator.layout.spacing") : 1.5;
  if (!(spacing > 1 && spacing <= 100)) r.fail(spacing_node, "generator.layout.spacing", "must be > 1 and at most 100 (got " + YamlReader::show(spacing_node) + ")");
  const double pitch = 4 * layout.radius * spacing;  // the nearest centres' distance
  if (shape == "ring") {
    for (const char* key : {"rows", "columns"})
      if (node[key]) r.fail(node[key], std::string("generator.layout.") + key, "is for shape grid (this layout is a ring)");
    const int count = static_cast<int>(r.integer(f.at(node, "generator.layout", "regions"), "generator.layout.regions", 2, kMaxRegions));
    // Neighbours on a circle of radius R are 2 R sin(π/K) apart.
    const double ring = pitch / (2 * std::sin(kPi / count));
    for (int k = 0; k < count; ++k) {
      const double angle = 2 * kPi * k / count;
      layout.centres.push_back({ring * std::cos(angle), ring * std::sin(angle), z});
    }
  } else {
    if (node["regions"]) r.fail(node["regions"], "generator.layout.regions", "is for shape ring (a grid has rows and columns)");
    const int rows = static_cast<int>(r.integer(f.at(node, "generator.layout", "rows"), "generator.layout.rows", 1, kMaxRegions));
    const YAML::Node columns_node = f.at(node, "generator.layout", "columns");
    const int columns = static_cast<int>(r.integer(columns_node, "generator.layout.columns", 1, kMaxRegions));
    if (rows * columns > kMaxRegions || rows * columns < 2)
      r.fail(columns_node, "generator.layout.columns", "rows x columns must be from 2 to " + std::to_string(kMaxRegions) + " regions (got " +
                                                           std::to_string(rows * columns) + ")");
    for (int row = 0; row < rows; ++row)
      for (int column = 0; column < columns; ++column)
        layout.centres.push_back({(column - (columns - 1) / 2.0) * pitch, ((rows - 1) / 2.0 - row) * pitch, z});
  }
  double farthest = 0;
  for (const auto& c : layout.centres) farthest = std::max(farthest, std::sqrt(c[0] * c[0] + c[1] * c[1] + c[2] * c[2]));
  layout.workspace_radius = farthest + (3 + spacing) * layout.radius;
  return layout;
}

struct Bodies {
  int count = 0;
  std::string model;
  std::vector<std::vector<double>> parks;  // one for all agents, or agent i's at i
  std::vector<double> carry, spot;
  int carriers = 1;  // objects: agents that carry each one together
  const std::vector<double>& park(int i) const { return parks[parks.size() == 1 ? 0 : static_cast<std::size_t>(i)]; }
};

Bodies read_bodies(const Fields& f, const YAML::Node& generator, const std::string& kind, int most,
                   const fs::path& spec_folder) {
  const YamlReader& r = f.reader();
  const std::string path = "generator." + kind;
  const YAML::Node node = f.at(generator, "generator", kind);
  Bodies bodies;
  if (!node && kind == "objects") return bodies;
  const bool agents = kind == "agents";
  r.require_keys(node, path, agents ? std::set<std::string>{"count", "model", "park", "carry"} : std::set<std::string>{"count", "model", "spot", "carriers"},
                 agents ? std::set<std::string>{"count", "model", "park"} : std::set<std::string>{"count", "model", "spot"});
  const YAML::Node count = f.at(node, path, "count");
  bodies.count = static_cast<int>(r.integer(count, path + ".count", agents ? 1 : 0, kMaxRegions));
  if (bodies.count > most)
    r.fail(count, path + ".count", "at most one per region: the layout has " + std::to_string(most) + " regions (got " + YamlReader::show(count) + ")");
  const fs::path model = r.text(f.at(node, path, "model"), path + ".model");
  bodies.model = (model.is_absolute() ? model : spec_folder / model).lexically_normal().string();
  if (agents) {
    // One configuration for every agent, or a list of them, agent i parking in the i-th: agents
    // that may share a region of capacity ≥ 2 need parks that do not touch.
    const YAML::Node park = f.at(node, path, "park");
    if (park.IsSequence() && park.size() > 0 && park[0].IsSequence()) {
      for (std::size_t i = 0; i < park.size(); ++i) bodies.parks.push_back(f.numbers(park[i], path + ".park[" + std::to_string(i) + "]"));
      if (static_cast<int>(bodies.parks.size()) < bodies.count)
        r.fail(park, path + ".park", "gives " + std::to_string(bodies.parks.size()) + " configurations for " + std::to_string(bodies.count) +
                                         " agents (one configuration for all, or one per agent)");
    } else {
      bodies.parks.push_back(f.numbers(park, path + ".park"));
    }
    const YAML::Node carry = f.at(node, path, "carry");
    if (carry) bodies.carry = f.numbers(carry, path + ".carry");
  } else {
    bodies.spot = f.numbers(f.at(node, path, "spot"), path + ".spot");
    if (const YAML::Node carriers = f.at(node, path, "carriers"))
      bodies.carriers = static_cast<int>(r.integer(carriers, path + ".carriers", 1, kMaxRegions));
  }
  return bodies;
}

std::string region_name(int k) { return "r" + std::to_string(k + 1); }

// LTL tasks from a template over one body's own services: one service per region ("a1r3": agent a1
// in region r3, "o1r3": object o1 there), so that the services of different bodies stay disjoint
// (the paper's Ψ_i are).
std::string task_from_template(const std::string& kind, const std::string& x, const std::string& y) {
  if (kind == "recurrence") return "G F (" + x + " & F " + y + ")";
  if (kind == "sequence") return "F (" + x + " & F " + y + ")";
  if (kind == "safety") return "G F " + x + " & G !" + y;
  return "!" + y + " U " + x;  // until: reach x without passing y first
}

// Gives `body` (an agent or an object named `name`, starting in region `start`) one service per
// region and a task of template `kind` over two regions drawn at random among the others.
void add_task(std::mt19937_64& rng, YAML::Node body, const std::string& name, int start, int regions, const std::string& kind) {
  for (int k = 0; k < regions; ++k) body["labels"][region_name(k)] = flow(YAML::Node(std::vector<std::string>{name + region_name(k)}));
  body["labels"].SetStyle(YAML::EmitterStyle::Flow);
  std::vector<int> others;
  for (int k : shuffled(rng, regions))
    if (k != start) others.push_back(k);
  body["task"] = task_from_template(kind, name + region_name(others[0]), name + region_name(others[1]));
}

}  // namespace

YAML::Node generate_scenario(const YamlReader& reader, const YAML::Node& generator, const Overrides& overrides,
                             const fs::path& spec_folder, std::uint64_t seed, std::set<std::string>& read) {
  const Fields f(reader, overrides, read);
  reader.require_keys(generator, "generator", {"layout", "agents", "objects", "grasped", "goals", "tasks", "object_tasks"}, {"layout", "agents"});
  const Layout layout = read_layout(f, generator);
  const int regions = static_cast<int>(layout.centres.size());
  const Bodies agents = read_bodies(f, generator, "agents", regions, spec_folder);
  const Bodies objects = read_bodies(f, generator, "objects", regions, spec_folder);
  const YAML::Node grasped_node = f.at(generator, "generator", "grasped");
  const int grasped = grasped_node ? static_cast<int>(reader.integer(grasped_node, "generator.grasped", 0, std::min(agents.count, objects.count))) : 0;
  if (grasped > 0 && objects.carriers > 1)
    reader.fail(grasped_node, "generator.grasped", "is for objects with one carrier (these take " + std::to_string(objects.carriers) + ")");
  if (objects.carriers > std::min(agents.count, layout.capacity))
    reader.fail(f.at(f.at(generator, "generator", "objects"), "generator.objects", "carriers"), "generator.objects.carriers",
                "needs that many agents and a layout.capacity of at least that many (" + std::to_string(agents.count) + " agents, capacity " +
                    std::to_string(layout.capacity) + ")");
  const YAML::Node goals = f.at(generator, "generator", "goals"), tasks = f.at(generator, "generator", "tasks"),
                   object_tasks = f.at(generator, "generator", "object_tasks");
  if (static_cast<bool>(goals) == (tasks || object_tasks))
    reader.fail(generator, "generator", "needs exactly one of goals (one round of random goals) and tasks or object_tasks (LTL tasks from a template)");
  const std::set<std::string> templates = {"recurrence", "sequence", "safety", "until"};
  const std::string goal_kind = goals ? reader.choice(goals, "generator.goals", {"permutation", "rotate"}) : "";
  const std::string task_kind = tasks ? reader.choice(tasks, "generator.tasks", templates) : "";
  const std::string object_task_kind = object_tasks ? reader.choice(object_tasks, "generator.object_tasks", templates) : "";
  if (object_tasks && objects.count == 0) reader.fail(object_tasks, "generator.object_tasks", "needs objects");
  for (const auto& [node, field] : {std::pair{tasks, "generator.tasks"}, std::pair{object_tasks, "generator.object_tasks"}})
    if (node && regions < 3) reader.fail(node, field, "needs at least 3 regions (a task names two regions other than the start)");

  // Random distinct starts; a grasped object starts in its holder's region (Def. 4).
  std::mt19937_64 rng(seed);
  const std::vector<int> agent_order = shuffled(rng, regions);
  std::vector<int> agent_start(agent_order.begin(), agent_order.begin() + agents.count);
  std::vector<int> object_start;
  for (int j = 0; j < grasped; ++j) object_start.push_back(agent_start[static_cast<std::size_t>(j)]);
  for (int k : shuffled(rng, regions)) {
    if (static_cast<int>(object_start.size()) == objects.count) break;
    if (std::find(object_start.begin(), object_start.end(), k) == object_start.end()) object_start.push_back(k);
  }

  YAML::Node s;
  s["name"] = "generated";
  s["workspace"]["center"] = number_list({0, 0, 0});
  s["workspace"]["radius"] = full_precision(layout.workspace_radius);
  s["workspace"].SetStyle(YAML::EmitterStyle::Flow);
  for (int k = 0; k < regions; ++k) {
    YAML::Node region;
    region["name"] = region_name(k);
    const auto& c = layout.centres[static_cast<std::size_t>(k)];
    region["center"] = number_list({c[0], c[1], c[2]});
    region["radius"] = full_precision(layout.radius);
    if (layout.capacity > 1) region["capacity"] = std::to_string(layout.capacity);
    s["regions"].push_back(flow(region));
  }
  for (int i = 0; i < agents.count; ++i) {
    const std::string name = "a" + std::to_string(i + 1);
    YAML::Node agent;
    agent["name"] = name;
    agent["model"] = agents.model;
    agent["start"] = region_name(agent_start[static_cast<std::size_t>(i)]);
    agent["park"] = number_list(agents.park(i));
    if (!agents.carry.empty()) agent["carry"] = number_list(agents.carry);
    if (tasks) add_task(rng, agent, name, agent_start[static_cast<std::size_t>(i)], regions, task_kind);
    s["agents"].push_back(agent);
  }
  for (int j = 0; j < objects.count; ++j) {
    YAML::Node object;
    object["name"] = "o" + std::to_string(j + 1);
    object["model"] = objects.model;
    object["start"] = region_name(object_start[static_cast<std::size_t>(j)]);
    object["spot"] = number_list(objects.spot);
    if (objects.carriers > 1) object["carriers"] = std::to_string(objects.carriers);
    if (object_tasks) add_task(rng, object, object["name"].Scalar(), object_start[static_cast<std::size_t>(j)], regions, object_task_kind);
    s["objects"].push_back(object);
  }
  for (int j = 0; j < grasped; ++j) s["grasped"]["a" + std::to_string(j + 1)] = "o" + std::to_string(j + 1);
  if (grasped > 0) s["grasped"].SetStyle(YAML::EmitterStyle::Flow);

  if (goals) {
    // One round: every agent to a distinct goal region (at least one of them elsewhere); an agent
    // holding an object carries it there, so its goal must hold no resting object (one object per
    // region after the round, Def. 7 (i)).
    std::vector<int> goal(static_cast<std::size_t>(agents.count));
    auto resting_object_in = [&](int k) {
      for (int j = grasped; j < objects.count; ++j)
        if (object_start[static_cast<std::size_t>(j)] == k) return true;
      return false;
    };
    auto feasible = [&]() {
      if (goal_kind == "permutation" && goal == agent_start) return false;  // nobody would move
      for (int i = 0; i < grasped; ++i)
        if (goal[static_cast<std::size_t>(i)] != agent_start[static_cast<std::size_t>(i)] && resting_object_in(goal[static_cast<std::size_t>(i)])) return false;
      return true;
    };
    bool found = false;
    if (goal_kind == "rotate") {
      // Each agent to the next region of the layout (ring order, or row by row on a grid).
      for (int i = 0; i < agents.count; ++i) goal[static_cast<std::size_t>(i)] = (agent_start[static_cast<std::size_t>(i)] + 1) % regions;
      found = feasible();
    } else {
      for (int attempt = 0; attempt < 1000 && !found; ++attempt) {
        const std::vector<int> order = shuffled(rng, regions);
        std::copy(order.begin(), order.begin() + agents.count, goal.begin());
        found = feasible();
      }
    }
    if (!found)
      reader.fail(goals, "generator.goals", "no goal assignment carries every grasped object to a region free of resting objects (seed " +
                                                std::to_string(seed) + "); use fewer objects or more regions");
    YAML::Node round;
    for (int i = 0; i < agents.count; ++i) {
      const std::size_t a = static_cast<std::size_t>(i);
      YAML::Node action;
      if (goal[a] == agent_start[a]) continue;  // stays: idle
      if (i < grasped) {
        action["transport"] = "o" + std::to_string(i + 1);
        action["to"] = region_name(goal[a]);
      } else {
        action["goto"] = region_name(goal[a]);
      }
      round["a" + std::to_string(i + 1)] = flow(action);
    }
    if (round.size() == 0) round["a1"] = "idle";
    s["rounds"].push_back(flow(round));
  }
  s["control"] = flow(YAML::Load("{kappa: 7, k: 30, d: 10}"));
  // Sampled every 2 ms like the bundled scenarios: strict verification proves the intervals between
  // samples from the URDF's joint-acceleration bound, which does not settle over 10 ms
  // (docs/verification.md §4).
  s["simulation"] = flow(YAML::Load("{dt: 0.001, max_round_time: 60, sample_period: 0.002, epsilon: 0.01}"));
  s["seed"] = std::to_string(seed);
  return s;
}

}  // namespace ferry::campaign::internal
