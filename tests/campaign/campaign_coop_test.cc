// The cooperative generator (objects with `carriers`, regions with `capacity`): the bundled
// coop_ring campaign expands to valid scenarios whose plans need the joint grasp and cooperative
// transports, and the generator refuses what cannot be cooperative.
#include <gtest/gtest.h>

#include <fstream>
#include <set>

#include "campaign/spec.h"
#include "common/errors.h"
#include "planning_bridge/plan_problem.h"
#include "scenario/scenario.h"
#include "support/scratch_folder.h"

namespace {
namespace fs = std::filesystem;
using ferry::campaign::Campaign;
using ferry::campaign::load_campaign;

TEST(CampaignCoop, CoopRingInstancesAreCooperativeScenariosThatPlan) {
  ferry::test::ScratchFolder dir;
  const Campaign c = load_campaign(fs::path(FERRY_ASSETS_DIR) / "campaigns" / "coop_ring.yaml");
  ASSERT_EQ(c.instance_count, 50);
  std::set<std::string> starts;
  for (int i = 0; i < c.instance_count; ++i) {
    const ferry::campaign::Instance instance = c.instance(i);
    const ferry::scenario::Scenario s = ferry::scenario::load_scenario_text(instance.scenario_yaml, dir / "i.yaml");
    ASSERT_EQ(s.objects.size(), 1u);
    EXPECT_EQ(s.objects[0].carriers, 2) << instance.id;
    EXPECT_EQ(s.regions.size(), i < 25 ? 4u : 5u) << instance.id;
    for (const auto& region : s.regions) EXPECT_EQ(region.capacity, 2) << instance.id;
    EXPECT_TRUE(s.rounds.empty()) << instance.id;
    starts.insert(std::to_string(s.agents[0].start_region) + std::to_string(s.agents[1].start_region) + std::to_string(s.objects[0].start_region));

    const ferry::ltl::Plan plan = ferry::planning_bridge::plan_for(ferry::planning_bridge::planning_problem_from(s), {});
    ASSERT_EQ(plan.status, ferry::ltl::PlanStatus::kSatisfied) << instance.id << ": " << plan.message;
    // The bar's recurrence G F (x & F y) makes the period carry it between two regions, which only
    // both agents holding it together can do.
    bool both_hold = false;
    std::set<int> bar_regions;
    for (const ferry::DiscreteState& state : plan.suffix) {
      both_hold = both_hold || (state.grasp[0] == 0 && state.grasp[1] == 0);
      bar_regions.insert(state.object_region[0]);
    }
    EXPECT_TRUE(both_hold) << instance.id << ": no state of the period has both agents holding the bar";
    EXPECT_GE(bar_regions.size(), 2u) << instance.id << ": the bar does not move in the period";
  }
  EXPECT_GT(starts.size(), 10u) << "the seeds gave few distinct starts";
}

// The two-group family (docs/control.md, "Two groups at once"): its instances are valid scenarios
// (every pair of the four agents can form a group around either bar, scenario/cooperative_grasp.h)
// with two bars for two carriers each and the long round time the spec sets.
TEST(CampaignCoop, TwoBarsInstancesAreValidScenariosWithTwoCooperativeObjects) {
  ferry::test::ScratchFolder dir;
  const Campaign c = load_campaign(fs::path(FERRY_ASSETS_DIR) / "campaigns" / "coop_two_bars.yaml");
  ASSERT_EQ(c.instance_count, 4);
  for (int i = 0; i < c.instance_count; ++i) {
    const ferry::campaign::Instance instance = c.instance(i);
    const ferry::scenario::Scenario s = ferry::scenario::load_scenario_text(instance.scenario_yaml, dir / "i.yaml");
    ASSERT_EQ(s.agents.size(), 4u) << instance.id;
    ASSERT_EQ(s.objects.size(), 2u) << instance.id;
    for (const auto& object : s.objects) EXPECT_EQ(object.carriers, 2) << instance.id;
    EXPECT_EQ(s.regions.size(), 6u) << instance.id;
    EXPECT_EQ(s.simulation.max_round_time, 240) << instance.id;
  }
}

TEST(CampaignCoop, GeneratorRefusesCarriersBeyondTheTeamOrTheCapacity) {
  ferry::test::ScratchFolder dir;
  const std::string agents = std::string("  agents: {count: 2, model: ") + FERRY_ASSETS_DIR +
                             "/models/paper_agent.urdf, park: [[-0.9, 0.7, 1.5707963267948966], [-0.9, -0.7, 1.5707963267948966]]}\n";
  const std::string bar = std::string("  objects: {count: 1, model: ") + FERRY_ASSETS_DIR + "/models/bar_1.0.urdf, spot: [0.3, -0.95, 0.04], carriers: 2}\n";
  auto error_of = [&](const std::string& layout, const std::string& extra) {
    std::ofstream(dir / "spec.yaml") << "name: t\ngenerator:\n  layout: " << layout << "\n" << agents << bar << extra;
    try {
      load_campaign(dir / "spec.yaml");
    } catch (const ferry::InputError& error) {
      return std::string(error.what());
    }
    return std::string("(no error)");
  };
  const std::string f = (dir / "spec.yaml").string();
  // The column of carriers' value on line 5 depends on where the checkout is (FERRY_ASSETS_DIR).
  const std::string carriers_column = std::to_string(bar.find("carriers: ") + std::string("carriers: ").size() + 1);
  EXPECT_EQ(error_of("{shape: ring, regions: 4, radius: 1.6}", "  object_tasks: recurrence\n"),
            f + ":5:" + carriers_column + ": generator.objects.carriers: needs that many agents and a layout.capacity of at least that many (2 agents, capacity 1)");
  EXPECT_EQ(error_of("{shape: ring, regions: 4, radius: 1.6, capacity: 2}", "  grasped: 1\n  object_tasks: recurrence\n"),
            f + ":6:12: generator.grasped: is for objects with one carrier (these take 2)");
  EXPECT_EQ(error_of("{shape: ring, regions: 4, radius: 1.6, capacity: 2}", "  object_tasks: always\n"),
            f + ":6:17: generator.object_tasks: must be one of recurrence, safety, sequence, until (got 'always')");
}

}  // namespace
