// Campaign specs: validation with located messages, generators that satisfy the paper's partition
// conditions, sweeps and seeds in a fixed order, and the statistics of the summary.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "campaign/report.h"
#include "campaign/spec.h"
#include "common/errors.h"
#include "scenario/scenario.h"
#include "support/scratch_folder.h"

namespace {
namespace fs = std::filesystem;
using ferry::InputError;
using ferry::campaign::Campaign;
using ferry::campaign::load_campaign;

const std::string kAgent = std::string("{count: 1, model: ") + FERRY_ASSETS_DIR +
                           "/models/paper_agent.urdf, park: [-0.17, 0.0, 1.5707963267948966], carry: [-0.17, 0.0, -0.9038499822912326]}";
const std::string kObjects = std::string("{count: 1, model: ") + FERRY_ASSETS_DIR + "/models/cube_0.1.urdf, spot: [0.3465063509461096, 0.0, 0.05]}";

fs::path write(const ferry::test::ScratchFolder& dir, const std::string& text, const std::string& name = "spec.yaml") {
  std::ofstream(dir / name) << text;
  return dir / name;
}

std::string ring_spec(const std::string& extra) {
  return "name: t\ngenerator:\n  layout: {shape: ring, regions: 3}\n  agents: " + kAgent + "\n  goals: permutation\n" + extra;
}

std::string error_of(const fs::path& spec) {
  try {
    load_campaign(spec);
  } catch (const InputError& error) {
    return error.what();
  }
  return "(no error)";
}

TEST(CampaignSpec, SweepsAndSeedsExpandInOrderWithTheFirstSweepSlowest) {
  ferry::test::ScratchFolder dir;
  const Campaign c = load_campaign(write(dir, ring_spec("sweep:\n  control.kappa: [5, 7]\n  control.k: {from: 10, to: 30, step: 10}\nseeds: {from: 1, to: 2}\n")));
  ASSERT_EQ(c.instance_count, 12);
  EXPECT_EQ(c.instance(0).id, "0000");
  EXPECT_EQ(c.instance(11).id, "0011");
  EXPECT_EQ(c.instance(0).values, (std::vector<std::string>{"5", "10"}));
  EXPECT_EQ(c.instance(1).values, (std::vector<std::string>{"5", "10"}));
  EXPECT_EQ(c.instance(1).seed, 2u);
  EXPECT_EQ(c.instance(2).values, (std::vector<std::string>{"5", "20"}));
  EXPECT_EQ(c.instance(6).values, (std::vector<std::string>{"7", "10"}));
  // The swept values land in the scenario, which is a valid scenario on its own.
  const ferry::scenario::Scenario s = ferry::scenario::load_scenario_text(c.instance(11).scenario_yaml, dir / "i.yaml");
  EXPECT_EQ(s.control.kappa, 7);
  EXPECT_EQ(s.control.k, 30);
  EXPECT_EQ(s.simulation.seed, 2u);
  EXPECT_EQ(s.name, "t-0011");
}

TEST(CampaignSpec, ExpansionIsDeterministicAndSeedsChangeTheDraws) {
  ferry::test::ScratchFolder dir;
  const fs::path spec = write(dir, ring_spec("seeds: {from: 1, to: 8}\n"));
  const Campaign a = load_campaign(spec), b = load_campaign(spec);
  EXPECT_EQ(a.fingerprint, b.fingerprint);
  std::set<std::string> rounds;
  for (int i = 0; i < a.instance_count; ++i) {
    // Made again on each call, from the spec alone: the same text from one load and from another.
    const std::string text = a.instance(i).scenario_yaml;
    EXPECT_EQ(text, a.instance(i).scenario_yaml);
    EXPECT_EQ(text, b.instance(i).scenario_yaml);
    rounds.insert(text.substr(text.find("start:")));
  }
  EXPECT_GT(rounds.size(), 1u) << "eight seeds gave one start and goal";
}

TEST(CampaignSpec, RingAndGridLayoutsMeetThePartitionConditions) {
  ferry::test::ScratchFolder dir;
  for (const std::string& layout : {std::string("{shape: ring, regions: 7, radius: 0.8, spacing: 1.2}"),
                                    std::string("{shape: grid, rows: 2, columns: 3}")}) {
    const Campaign c = load_campaign(write(dir, "name: t\ngenerator:\n  layout: " + layout + "\n  agents: " + kAgent +
                                                    "\n  objects: " + kObjects + "\n  grasped: 1\n  goals: rotate\n"));
    const ferry::scenario::Scenario s = ferry::scenario::load_scenario_text(c.instance(0).scenario_yaml, dir / "i.yaml");
    double nearest = 1e9, farthest = 0;
    for (std::size_t k = 0; k < s.regions.size(); ++k) {
      farthest = std::max(farthest, (s.regions[k].ball.center - s.workspace.center).norm() + 3 * s.regions[k].ball.radius);
      for (std::size_t m = k + 1; m < s.regions.size(); ++m) nearest = std::min(nearest, (s.regions[k].ball.center - s.regions[m].ball.center).norm());
    }
    const double r = s.regions[0].ball.radius;
    EXPECT_GT(nearest, 4 * r) << layout;              // ‖p_k − p_k'‖ > 4 max r
    EXPECT_LT(farthest, s.workspace.radius) << layout;  // ‖p_k − p_0‖ < r_0 − 3 r_k
    EXPECT_EQ(s.initial_grasp[0], 0) << layout;
    ASSERT_EQ(s.rounds.size(), 1u);
    EXPECT_EQ(s.rounds[0][0].type, ferry::ActionType::kTransport) << layout;
  }
}

TEST(CampaignSpec, TaskTemplatesGiveEachAgentATaskOverItsOwnServices) {
  ferry::test::ScratchFolder dir;
  for (const std::string kind : {"recurrence", "sequence", "safety", "until"}) {
    const Campaign c = load_campaign(write(dir, "name: t\ngenerator:\n  layout: {shape: ring, regions: 4}\n  agents: " +
                                                    std::string("{count: 2, model: ") + FERRY_ASSETS_DIR +
                                                    "/models/paper_agent.urdf, park: [-0.17, 0.0, 1.5707963267948966]}\n  tasks: " + kind + "\n"));
    const ferry::scenario::Scenario s = ferry::scenario::load_scenario_text(c.instance(0).scenario_yaml, dir / "i.yaml");
    EXPECT_TRUE(s.rounds.empty());
    EXPECT_NE(s.agents[0].task.find("a1r"), std::string::npos) << kind << ": " << s.agents[0].task;
    EXPECT_NE(s.agents[1].task.find("a2r"), std::string::npos) << kind << ": " << s.agents[1].task;
  }
}

TEST(CampaignSpec, GeneratorSweepsChangeTheTeam) {
  ferry::test::ScratchFolder dir;
  const Campaign c = load_campaign(write(dir, ring_spec("sweep:\n  generator.agents.count: [1, 2, 3]\n")));
  ASSERT_EQ(c.instance_count, 3);
  EXPECT_EQ(c.instance(0).agents, 1);
  EXPECT_EQ(c.instance(2).agents, 3);
}

TEST(CampaignSpec, BaseScenarioInstancesRunFromAnyFolder) {
  ferry::test::ScratchFolder dir;
  const Campaign c = load_campaign(write(dir, std::string("name: b\nbase: ") + FERRY_ASSETS_DIR +
                                                  "/scenarios/paper_sec5_transitions.yaml\nsweep:\n  simulation.dt: [0.001, 0.002]\n"));
  ASSERT_EQ(c.instance_count, 2);
  // Model paths are absolute, so the scenario loads from a folder the base never saw.
  const ferry::scenario::Scenario s = ferry::scenario::load_scenario_text(c.instance(1).scenario_yaml, dir / "elsewhere" / "i.yaml");
  EXPECT_EQ(s.simulation.dt, 0.002);
}

TEST(CampaignSpec, ErrorsNameFileLineColumnFieldAndValue) {
  ferry::test::ScratchFolder dir;
  const std::string f = (dir / "spec.yaml").string();
  EXPECT_EQ(error_of(write(dir, ring_spec("cycles: 0\n"))), f + ":6:9: cycles: must be a whole number from 1 to 1000 (got '0')");
  EXPECT_EQ(error_of(write(dir, ring_spec("sweep:\n  control.kapa: [1]\n"))),
            f + ":7:3: sweep.control.kapa: the scenario has no single value at this path (paths look like control.kappa, simulation.dt, regions[0].radius)");
  EXPECT_EQ(error_of(write(dir, ring_spec("sweep:\n  control.kappa: [-1]\n"))),
            f + ":7:3: instances: instance 0000 (control.kappa = -1, seed 1) is not a valid scenario: control.kappa: must be > 0 (got '-1')");
  EXPECT_EQ(error_of(write(dir, ring_spec("sweep:\n  generator.agents.cuont: [1]\n"))),
            f + ":7:3: sweep.generator.agents.cuont: the generator has no such field (docs/campaigns.md lists them)");
  EXPECT_EQ(error_of(write(dir, "name: t\ngenerator:\n  layout: {shape: ring, regions: 3, spacing: 0.9}\n  agents: " + kAgent + "\n  goals: permutation\n")),
            f + ":3:46: generator.layout.spacing: must be > 1 and at most 100 (got '0.9')");
  EXPECT_EQ(error_of(write(dir, ring_spec("seeds: {from: 1, to: 200000}\n"))),
            f + ":6:22: seeds.to: must be a whole number from 1 to 100000 (got '200000')");
}

TEST(CampaignStatistics, WilsonIntervalsMatchHandComputedValues) {
  // k = 8 of n = 10: p = 0.8, z² = 3.841459; centre (0.8 + 0.192073) / 1.384146 = 0.716740,
  // half-width 1.959964 √(0.016 + 0.009604) / 1.384146 = 0.226578 → [0.490162, 0.943318].
  const ferry::campaign::Interval i = ferry::campaign::wilson_interval(8, 10);
  EXPECT_NEAR(i.low, 0.490162, 2e-6);
  EXPECT_NEAR(i.high, 0.943318, 2e-6);
  // 0 of 5: [0, z²/(n + z²)] = [0, 3.841459 / 8.841459] = [0, 0.434482].
  const ferry::campaign::Interval none = ferry::campaign::wilson_interval(0, 5);
  EXPECT_NEAR(none.low, 0, 1e-12);
  EXPECT_NEAR(none.high, 0.434482, 2e-6);
  const ferry::campaign::Interval empty = ferry::campaign::wilson_interval(0, 0);
  EXPECT_EQ(empty.low, 0);
  EXPECT_EQ(empty.high, 1);
}

TEST(CampaignStatistics, QuantilesInterpolateBetweenOrderStatistics) {
  const std::vector<double> values = {4, 1, 3, 2};  // sorted 1 2 3 4
  EXPECT_DOUBLE_EQ(ferry::campaign::quantile(values, 0), 1);
  EXPECT_DOUBLE_EQ(ferry::campaign::quantile(values, 0.5), 2.5);   // h = 1.5
  EXPECT_DOUBLE_EQ(ferry::campaign::quantile(values, 0.25), 1.75);  // h = 0.75
  EXPECT_DOUBLE_EQ(ferry::campaign::quantile(values, 1), 4);
  EXPECT_TRUE(std::isnan(ferry::campaign::quantile({}, 0.5)));
}

}  // namespace
