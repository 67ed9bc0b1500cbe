#include "tests/navfn/round_family.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>
#include <sstream>

#include "common/errors.h"

namespace ferry::navfn::family {
namespace {

// The bundled agent's Assumption 1 configurations and the cube's rest spot, as in the paper's scenarios.
constexpr const char* kPark = "[-0.17, 0.0, 1.5707963267948966]";
constexpr const char* kCarry = "[-0.17, 0.0, -0.9038499822912326]";
constexpr const char* kSpot = "[0.3465063509461096, 0.0, 0.05]";
constexpr double kRegionRadius = 1.0;
// Centres at least 4.5 m apart: the partition condition |p_k − p_k'| > 4 max r_k with 0.5 m to spare.
constexpr double kSpacing = 4.5;
// Workspace radius = farthest region centre + this: |p_k − p_0| < r_0 − 3 r_k with 0.5 m to spare.
constexpr double kWorkspaceMargin = 3.5;

struct Point {
  double x = 0, y = 0;
};

std::vector<Point> region_centres(const Case& c, std::mt19937_64& rng) {
  std::vector<Point> centres;
  if (c.layout == Layout::kRing) {
    // Neighbours 2 R sin(π/K) apart. Random rounds: a random rotation of the whole ring. The symmetric
    // patterns are placed exactly mirror-symmetric about the x axis (a head-on pair on the y axis, a
    // rotation with a region on the +x axis): every agent faces +x, so y → −y maps the round onto itself
    // with the agents exchanged, and a symmetric saddle is not broken by the layout.
    const double radius = std::max(kSpacing / 2, kSpacing / (2 * std::sin(M_PI / c.regions)));
    const double offset = c.pattern == Pattern::kRandom ? std::uniform_real_distribution<double>(0, 2 * M_PI / c.regions)(rng)
                          : c.pattern == Pattern::kHeadOn ? M_PI / 2
                                                          : 0.0;
    for (int k = 0; k < c.regions; ++k) {
      const double angle = offset + 2 * M_PI * k / c.regions;
      centres.push_back({radius * std::cos(angle), radius * std::sin(angle)});
    }
    return centres;
  }
  const int rows = std::max(1, static_cast<int>(std::floor(std::sqrt(c.regions))));
  const int cols = (c.regions + rows - 1) / rows;
  for (int k = 0; k < c.regions; ++k) {
    centres.push_back({kSpacing * (k % cols - (cols - 1) / 2.0), kSpacing * (k / cols - (rows - 1) / 2.0)});
  }
  return centres;
}

// Start and goal region of every agent: distinct starts, distinct goals, each goal ≠ its start.
void starts_and_goals(const Case& c, std::mt19937_64& rng, std::vector<int>& start, std::vector<int>& goal) {
  std::vector<int> regions(c.regions);
  std::iota(regions.begin(), regions.end(), 0);
  if (c.pattern != Pattern::kRandom) {  // head-on and rotation: every region holds an agent, goal opposite
    start = regions;
    goal.clear();
    for (int k = 0; k < c.agents; ++k) goal.push_back((k + c.regions / 2) % c.regions);
    return;
  }
  std::shuffle(regions.begin(), regions.end(), rng);
  start.assign(regions.begin(), regions.begin() + c.agents);
  for (int attempt = 0;; ++attempt) {
    FERRY_CHECK(attempt < 10000);
    std::shuffle(regions.begin(), regions.end(), rng);
    goal.assign(regions.begin(), regions.begin() + c.agents);
    bool moves = true;
    for (int i = 0; i < c.agents; ++i) moves = moves && goal[i] != start[i];
    if (moves) return;
  }
}

std::string number(double value) {
  std::ostringstream out;
  out.precision(17);
  out << value;
  return out.str();
}

const char* layout_name(Layout layout) { return layout == Layout::kRing ? "ring" : "grid"; }
const char* pattern_name(Pattern pattern) {
  switch (pattern) {
    case Pattern::kRandom: return "random";
    case Pattern::kHeadOn: return "headon";
    case Pattern::kRotation: return "rotation";
  }
  return "";
}

}  // namespace

std::string Case::name() const {
  std::ostringstream out;
  out << layout_name(layout) << "-" << pattern_name(pattern) << "-n" << agents << "-k" << regions << "-o" << objects
      << "-t" << transports << "-s" << seed;
  return out.str();
}

std::vector<Case> standard_family() {
  std::vector<Case> cases;
  const auto add = [&](Layout layout, Pattern pattern, int agents, int regions, int objects, int transports,
                       std::uint64_t seed) {
    cases.push_back({layout, pattern, agents, regions, objects, transports, seed});
  };
  // Symmetric worst cases: with and without a transport and free objects.
  const int object_mix[4][2] = {{0, 0}, {1, 1}, {1, 0}, {2, 1}};  // {objects, transports}
  for (std::uint64_t s = 1; s <= 12; ++s) {
    const int* mix = object_mix[s % 4];
    add(Layout::kRing, Pattern::kHeadOn, 2, 2, std::min(mix[0], 2), mix[1], s);
  }
  for (const int n : {4, 6}) {
    for (std::uint64_t s = 1; s <= 12; ++s) {
      const int* mix = object_mix[s % 4];
      add(Layout::kRing, Pattern::kRotation, n, n, mix[0] + (s > 8), mix[1], s);
    }
  }
  // Random rounds: N = 2…8 agents, K = N+1 … N+4 regions, 0–3 objects, some transported.
  std::mt19937_64 rng(2026);
  for (const Layout layout : {Layout::kRing, Layout::kGrid}) {
    const int per_size = layout == Layout::kRing ? 16 : 8;
    for (int n = 2; n <= 8; ++n) {
      for (int k = 0; k < per_size; ++k) {
        const int regions = n + 1 + static_cast<int>(rng() % 4);
        const int objects = static_cast<int>(rng() % 4);
        const int transports = objects == 0 ? 0 : static_cast<int>(rng() % (std::min(objects, n) + 1));
        add(layout, Pattern::kRandom, n, regions, objects, transports, rng() % 100000);
      }
    }
  }
  return cases;
}

std::string scenario_yaml(const Case& c, const std::filesystem::path& assets_dir) {
  FERRY_CHECK(c.agents >= 2 && c.regions >= c.agents && c.transports <= c.objects && c.transports <= c.agents);
  std::mt19937_64 rng(c.seed);
  const std::vector<Point> centres = region_centres(c, rng);
  std::vector<int> start, goal;
  starts_and_goals(c, rng, start, goal);
  // Transports: the first `transports` agents (in a random order) hold an object in their start region.
  std::vector<int> order(c.agents);
  std::iota(order.begin(), order.end(), 0);
  std::shuffle(order.begin(), order.end(), rng);
  std::vector<int> carried_by_agent(c.agents, -1);
  std::vector<int> object_region;
  std::vector<bool> region_taken(c.regions, false);  // holds an object before or after the round
  for (int t = 0; t < c.transports; ++t) {
    const int agent = order[t];
    carried_by_agent[agent] = t;
    object_region.push_back(start[agent]);
    region_taken[start[agent]] = region_taken[goal[agent]] = true;
  }
  // Free objects stay where they are: in regions no transported object leaves or reaches.
  std::vector<int> free_regions;
  for (int k = 0; k < c.regions; ++k) {
    if (!region_taken[k]) free_regions.push_back(k);
  }
  std::shuffle(free_regions.begin(), free_regions.end(), rng);
  for (int j = c.transports; j < c.objects && j - c.transports < static_cast<int>(free_regions.size()); ++j) {
    object_region.push_back(free_regions[j - c.transports]);
  }

  double farthest = 0;
  for (const Point& p : centres) farthest = std::max(farthest, std::hypot(p.x, p.y));
  const std::string agent_model = (assets_dir / "models" / "paper_agent.urdf").string();
  const std::string cube_model = (assets_dir / "models" / "cube_0.1.urdf").string();
  std::ostringstream y;
  y << "# Generated by tests/navfn/round_family.cc (case " << c.name() << "): regenerate, do not edit.\n";
  y << "name: " << c.name() << "\n";
  y << "workspace: {center: [0, 0, 0], radius: " << number(farthest + kWorkspaceMargin) << "}\n";
  y << "regions:\n";
  for (int k = 0; k < c.regions; ++k) {
    y << "  - {name: r" << k << ", center: [" << number(centres[k].x) << ", " << number(centres[k].y)
      << ", 0.2], radius: " << number(kRegionRadius) << "}\n";
  }
  y << "agents:\n";
  for (int i = 0; i < c.agents; ++i) {
    y << "  - {name: a" << i << ", model: " << agent_model << ", start: r" << start[i] << ", park: " << kPark
      << ", carry: " << kCarry << "}\n";
  }
  if (!object_region.empty()) {
    y << "objects:\n";
    for (size_t j = 0; j < object_region.size(); ++j) {
      y << "  - {name: o" << j << ", model: " << cube_model << ", start: r" << object_region[j] << ", spot: " << kSpot
        << "}\n";
    }
  }
  y << "grasped: {";
  for (int i = 0, written = 0; i < c.agents; ++i) {
    if (carried_by_agent[i] >= 0) y << (written++ ? ", " : "") << "a" << i << ": o" << carried_by_agent[i];
  }
  y << "}\n";
  y << "rounds:\n  - {";
  for (int i = 0; i < c.agents; ++i) {
    y << (i ? ", " : "") << "a" << i << ": ";
    if (carried_by_agent[i] >= 0) {
      y << "{transport: o" << carried_by_agent[i] << ", to: r" << goal[i] << "}";
    } else {
      y << "{goto: r" << goal[i] << "}";
    }
  }
  y << "}\n";
  y << "control: {kappa: 7, k: 30, d: 10}\n";
  // Samples every 2 ms, as the bundled scenarios: strict verification needs them (docs/verification.md §4).
  y << "simulation: {dt: 0.001, max_round_time: 120, sample_period: 0.002, epsilon: 0.01}\n";
  y << "seed: " << c.seed << "\n";
  return y.str();
}

}  // namespace ferry::navfn::family
