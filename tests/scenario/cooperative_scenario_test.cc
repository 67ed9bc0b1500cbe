// The scenario fields of cooperative transportation (docs/scenario.md, "Cooperative objects"):
// region capacities, object carriers and grasp frames, the capacity rule at the start and in
// `grasped` and `rounds`, parked agents side by side, and the refusal to execute such a scenario.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "common/errors.h"
#include "scenario/scenario.h"
#include "rejection_fixture.h"

namespace ferry::scenario {
namespace {
namespace fs = std::filesystem;

const fs::path kBundled = fs::path(FERRY_ASSETS_DIR) / "scenarios" / "coop_transport.yaml";

// The bundled cooperative scenario with absolute model paths, which each test edits in one place.
std::string bundled_yaml() {
  std::ifstream in(kBundled);
  std::stringstream text;
  text << in.rdbuf();
  std::string yaml = text.str();
  const std::string relative = "../models/", absolute = (fs::path(FERRY_ASSETS_DIR) / "models").string() + "/";
  for (std::size_t at = yaml.find(relative); at != std::string::npos; at = yaml.find(relative, at + absolute.size()))
    yaml.replace(at, relative.size(), absolute);
  return yaml;
}

class Cooperative : public testing::RejectionFixture {
 protected:
  static std::string edit(const std::string& from, const std::string& to) { return edited(bundled_yaml(), from, to); }
};

TEST_F(Cooperative, BundledScenarioLoadsWithItsCapacitiesCarriersAndGrasps) {
  const Scenario s = load_scenario(kBundled);
  ASSERT_EQ(s.regions.size(), 4u);
  EXPECT_EQ(s.regions[0].capacity, 2);
  EXPECT_EQ(s.regions[2].capacity, 1);
  ASSERT_EQ(s.objects.size(), 2u);
  const Object& bar = s.objects[0];
  EXPECT_EQ(bar.carriers, 2);
  EXPECT_TRUE(bar.grasps_derived);
  ASSERT_EQ(bar.grasps.size(), 2u);
  // Derived at the centres of the end faces of the 1 m bar (its long axis is y), each frame's x axis into the bar.
  EXPECT_LT((bar.grasps[0].translation() - geometry::Vec3(0, -0.5, 0)).norm(), 1e-12);
  EXPECT_LT((bar.grasps[1].translation() - geometry::Vec3(0, 0.5, 0)).norm(), 1e-12);
  EXPECT_LT((bar.grasps[0].linear().col(0) - geometry::Vec3(0, 1, 0)).norm(), 1e-12);
  EXPECT_LT((bar.grasps[1].linear().col(0) - geometry::Vec3(0, -1, 0)).norm(), 1e-12);
  EXPECT_EQ(s.objects[1].carriers, 1);
  EXPECT_TRUE(s.objects[1].grasps.empty());
  // The discrete rules carry them, so every check_round of the scenario applies the capacity rule.
  const DiscreteNames names = s.names();
  EXPECT_EQ(names.region_capacity, (std::vector<int>{2, 2, 1, 1}));
  EXPECT_EQ(names.object_carriers, (std::vector<int>{2, 1}));
  EXPECT_EQ(s.initial_state().agent_region, (std::vector<int>{0, 0, 2}));
}

// cooperative_feature names the first cooperative feature (`ferry check` reports it).
TEST_F(Cooperative, TheFirstCooperativeFeatureIsNamed) {
  const Scenario s = load_scenario(kBundled);
  EXPECT_EQ(cooperative_feature(s), "objects[0].carriers is 2");
  // A capacity alone is a cooperative feature too.
  std::string without_bar = bundled_yaml();
  without_bar.erase(without_bar.find("  - name: bar"), without_bar.find("  - name: box") - without_bar.find("  - name: bar"));
  const Scenario capacity_only = load_scenario(write(without_bar));
  EXPECT_EQ(cooperative_feature(capacity_only), "regions[0].capacity is 2");
  const Scenario paper = load_scenario(fs::path(FERRY_ASSETS_DIR) / "scenarios" / "paper_sec5_ltl.yaml");
  EXPECT_EQ(cooperative_feature(paper), "");
}

TEST_F(Cooperative, GivenGraspFramesAreReadInTheObjectFrame) {
  const Scenario s = load_scenario(write(edit("    carriers: 2\n", "    carriers: 2\n    grasps:\n      - {xyz: [0, -0.45, 0]}\n"
                                                                  "      - {xyz: [0, 0.45, 0.04], rpy: [0, 0, -1.5707963267948966]}\n")));
  const Object& bar = s.objects[0];
  EXPECT_FALSE(bar.grasps_derived);
  ASSERT_EQ(bar.grasps.size(), 2u);
  EXPECT_LT((bar.grasps[1].translation() - geometry::Vec3(0, 0.45, 0.04)).norm(), 1e-12);
  EXPECT_LT((bar.grasps[1].linear().col(0) - geometry::Vec3(0, -1, 0)).norm(), 1e-12);
}

TEST_F(Cooperative, BadValuesNameTheFieldAndTheValue) {
  expect_rejected(edit("carriers: 2", "carriers: 0"), {"objects[0].carriers", "must be from 1 to 3 (the scenario has 3 agents) (got 0)"});
  expect_rejected(edit("carriers: 2", "carriers: 4"), {"objects[0].carriers", "must be from 1 to 3 (the scenario has 3 agents) (got 4)"});
  expect_rejected(edit("carriers: 2", "carriers: 3"),
                  {"objects[0].carriers", "3 carriers exceed every region's capacity (largest 2)", "give some region a capacity of 3"});
  expect_rejected(edit("carriers: 2", "carriers: two"), {"objects[0].carriers", "two"});
  expect_rejected(edit("capacity: 2}", "capacity: 0}"), {"regions[0].capacity", "must be from 1 to 64 agents (got 0)"});
  expect_rejected(edit("capacity: 2}", "capacity: 65}"), {"regions[0].capacity", "must be from 1 to 64 agents (got 65)"});
  expect_rejected(edit("    carriers: 2\n", "    carriers: 2\n    grasps: [{xyz: [0, -0.5, 0]}]\n"),
                  {"objects[0].grasps", "has 1 grasp frames, expected one per carrier (carriers: 2)"});
  expect_rejected(edit("    carriers: 2\n", "    carriers: 2\n    grasps: [{xyz: [0, -0.5, 0]}, {xyz: [0.3, 0.5, 0]}]\n"),
                  {"objects[0].grasps[1].xyz", "from the object's collision volume; a grasp needs at most 0.02 m"});
  expect_rejected(edit("    carriers: 2\n", "    carriers: 2\n    grasps: [{xyz: [0, -0.5, 0]}, {at: [0, 0.5, 0]}]\n"),
                  {"objects[0].grasps[1]", "at"});
  expect_rejected(edit("    spot: [0.3465063509461096, 0.0, 0.05]\n", "    spot: [0.3465063509461096, 0.0, 0.05]\n    grasps: [{xyz: [0, 0, 0]}]\n"),
                  {"objects[1].grasps", "grasp points are for objects with carriers >= 2"});
}

TEST_F(Cooperative, TheCapacityRuleHoldsAtTheStartAndInGrasped) {
  expect_rejected(edit("start: cell_c\n    park", "start: bay_a\n    park"),
                  {"agents[2].start", "more agents start in region bay_a than its capacity 2 (capacity rule, Def. 7 (i))"});
  expect_rejected(edit("grasped: {}", "grasped: {a1: bar}"), {"grasped", "object bar is held by 1 agents, it takes 2 carriers (all of them or none)"});
  const Scenario held = load_scenario(write(edit("grasped: {}", "grasped: {a1: bar, a2: bar}")));
  EXPECT_EQ(held.initial_state().grasp, (std::vector<int>{0, 0, -1}));
  // Two agents parked at the same offset cannot share a region of capacity 2.
  expect_rejected(edit("park: [-0.9, -0.7, 1.5707963267948966]", "park: [-0.9, 0.7, 1.5707963267948966]"),
                  {"agents[1].park", "parked in region bay_a (capacity 2) the agent touches agent a1 parked there"});
}

// Any `carriers` of the agents may grasp the object together (scenario/cooperative_grasp.h): the
// loader builds every such group at its grasp configurations and refuses one that cannot be formed
// or carried, naming the agents (docs/scenario.md, "Cooperative objects").
TEST_F(Cooperative, EveryChoiceOfCarriersMustFormAGroupThatFits) {
  const auto two_bays_of = [](std::string yaml, const std::string& capacity) {
    yaml = edited(yaml, "capacity: 2}", "capacity: " + capacity + "}");
    return edited(yaml, "capacity: 2}", "capacity: " + capacity + "}");
  };
  // Three carriers on the 1 m bar: the third holder, at the middle of its side, stands on the first.
  expect_rejected(two_bays_of(edit("carriers: 2", "carriers: 3"), "3"),
                  {"objects[0].carriers", "when a1, a2 and a3 grasp bar together in region bay_a",
                   "at their grasp configurations link 'base' of a3 touches link 'base' of a1"});
  // Grasp points 0.4 m apart put the two holders' bases into each other.
  expect_rejected(edit("    carriers: 2\n", "    carriers: 2\n    grasps: [{xyz: [0, -0.2, 0.04]}, {xyz: [0, 0.2, 0.04]}]\n"),
                  {"objects[0].grasps", "when a1 and a2 grasp bar together in region bay_a",
                   "link 'base' of a2 touches link 'base' of a1"});
  // A grasp point 0.05 m above the floor is below what the arm reaches inside its joint limits.
  expect_rejected(edit("    carriers: 2\n", "    carriers: 2\n    grasps: [{xyz: [0, -0.5, 0]}, {xyz: [0, 0.5, -0.13]}]\n"),
                  {"objects[0].grasps", "a1 cannot reach its grasp point 1 (at [-3.7000000000000002, -3.5, -0.05",
                   "within its joint limits"});
  // A bay that takes three agents: the third one, parked where a holder will stand, is in the way.
  expect_rejected(two_bays_of(edit("park: [-0.9, 0.0, 1.5707963267948966]", "park: [-0.17, 0.0, 1.5707963267948966]"), "3"),
                  {"objects[0].carriers", "when a1 and a2 grasp bar together in region bay_a",
                   "link 'base' of a1 touches agent a3 parked beside them"});
  // Two agents parked close to the bar fit a 0.9 m bay, the group they form around it does not.
  std::string pair = edit("  - name: a3\n", "  - name: a3_removed\n");
  pair = edited(pair, pair.substr(pair.find("  - name: a3_removed\n"), pair.find("objects:") - pair.find("  - name: a3_removed\n")), "");
  pair = edited(pair, pair.substr(pair.find("  - name: box\n"), pair.find("grasped:") - pair.find("  - name: box\n")), "");
  pair = edited(pair, "park: [-0.9, 0.7, 1.5707963267948966]", "park: [0.35, 0.3, 1.5707963267948966]");
  pair = edited(pair, "park: [-0.9, -0.7, 1.5707963267948966]", "park: [0.35, -0.3, 1.5707963267948966]");
  pair = edited(pair, "spot: [0.3, 0.0, 0.08]", "spot: [0.0, 0.0, 0.08]");
  EXPECT_NO_THROW(load_scenario(write(pair)));
  expect_rejected(edited(pair, "center: [4, 4, 0.2], radius: 1.6", "center: [4, 4, 0.2], radius: 0.9"),
                  {"objects[0].carriers", "when a1 and a2 grasp bar together in region bay_a and carry it to region bay_b",
                   "link 'base' of a1 sticks out of that region", "margin epsilon = 0.01 m"});
  // Three agents parked clear of where any two of them stand as holders: accepted.
  EXPECT_NO_THROW(load_scenario(write(two_bays_of(bundled_yaml(), "3"))));
}

// The check of every choice of carriers is exhaustive, so its size is bounded before it starts: 32
// agents in two large shared regions pass with 2 carriers (496 choices, each clear of the 30 agents
// parked around it) and are refused with 5 (201,376 choices) before any is built.
TEST_F(Cooperative, TheNumberOfChoicesOfCarriersIsBounded) {
  const std::string models = (fs::path(FERRY_ASSETS_DIR) / "models").string() + "/";
  const auto crowd = [&](int carriers) {
    std::ostringstream yaml;
    yaml << "name: crowd\nworkspace: {center: [0, 0, 0], radius: 30.0}\n"
         << "checks: {region_workspace_clearance: false, region_separation: false}\nregions:\n"
         << "  - {name: a, center: [-7, 0, 0.2], radius: 6, capacity: 64}\n"
         << "  - {name: b, center: [7, 0, 0.2], radius: 6, capacity: 64}\nagents:\n";
    for (int row = 0; row < 4; ++row)
      for (int column = 0; column < 8; ++column)
        yaml << "  - {name: r" << row << "c" << column << ", model: " << models << "paper_agent.urdf, start: a, park: ["
             << -3.5 + column << ", " << (row < 2 ? -3.0 + 1.5 * row : 1.5 * (row - 1)) << ", 1.5707963267948966], "
             << "carry: [-0.17, 0.0, -0.9038499822912326]}\n";
    yaml << "objects:\n  - {name: bar, model: " << models << "bar_1.0_along_y.urdf, start: a, carriers: " << carriers
         << ", grasps: [";
    for (int g = 0; g < carriers; ++g) yaml << (g ? ", " : "") << "{xyz: [0, " << (g % 2 ? 0.5 : -0.5) << ", " << 0.02 * g << "]}";
    yaml << "], spot: [0.3, 0.0, 0.08]}\n";
    return yaml.str();
  };
  EXPECT_NO_THROW(load_scenario(write(crowd(2))));
  expect_rejected(crowd(5), {"objects[0].grasps", "32 agents give 201376 choices of 5 carriers", "supports at most 20000"});
}

TEST_F(Cooperative, ExplicitRoundsFollowTheJointRules) {
  const Scenario s = load_scenario(write(edit("grasped: {}", "grasped: {}\nrounds:\n  - {a1: {grasp: bar}, a2: {grasp: bar}}\n"
                                                             "  - {a1: {transport: bar, to: bay_b}, a2: {transport: bar, to: bay_b}}\n"
                                                             "  - {a1: {release: bar}, a2: {release: bar}}\n")));
  ASSERT_EQ(s.rounds.size(), 3u);
  EXPECT_EQ(describe_round(s.names(), s.rounds[1]), "a1+a2 transport bar bay_a->bay_b");
  expect_rejected(edit("grasped: {}", "grasped: {}\nrounds:\n  - {a1: {grasp: bar}}\n"),
                  {"rounds[0]", "bar takes 2 carriers, 1 grasp it in this round"});
  expect_rejected(edit("grasped: {}", "grasped: {a1: bar, a2: bar}\nrounds:\n  - {a1: {transport: bar, to: bay_b}}\n"),
                  {"rounds[0]", "a1 and a2 hold bar together: they transport it to one region, release it or idle together"});
}

}  // namespace
}  // namespace ferry::scenario
