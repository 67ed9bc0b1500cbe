// The scenario loader: both bundled scenarios load as the paper describes them, and every kind of
// bad input is rejected with a message naming the field and the value.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "common/errors.h"
#include "geometry/region_queries.h"
#include "scenario/scenario.h"
#include "rejection_fixture.h"
#include "support/scratch_folder.h"

namespace ferry::scenario {
namespace {
namespace fs = std::filesystem;

const fs::path kScenarios = fs::path(FERRY_ASSETS_DIR) / "scenarios";

TEST(BundledScenarios, TransitionsMatchesSec5) {
  const Scenario s = load_scenario(kScenarios / "paper_sec5_transitions.yaml");
  EXPECT_EQ(s.name, "paper-sec5-transitions");
  EXPECT_DOUBLE_EQ(s.workspace.radius, 10.0);
  ASSERT_EQ(s.regions.size(), 4u);
  EXPECT_EQ(s.regions[2].ball.center, geometry::Vec3(6, -4, 0.2));
  ASSERT_EQ(s.agents.size(), 3u);
  ASSERT_EQ(s.objects.size(), 1u);
  EXPECT_EQ(s.agents[0].chain->num_positions(), 3);
  EXPECT_EQ(s.agents[0].chain->num_ellipsoids(), 6);  // the paper's 6 spheres per agent
  EXPECT_EQ(s.objects[0].chain->num_ellipsoids(), 1);
  EXPECT_EQ(s.initial_grasp, (std::vector<int>{0, -1, -1}));
  ASSERT_EQ(s.rounds.size(), 1u);
  EXPECT_EQ(s.rounds[0][0].type, ActionType::kTransport);
  EXPECT_EQ(s.rounds[0][0].to, 1);
  EXPECT_EQ(s.rounds[0][1].type, ActionType::kGoto);
  EXPECT_EQ(s.rounds[0][1].to, 0);
  EXPECT_EQ(s.rounds[0][2].to, 3);
  EXPECT_DOUBLE_EQ(s.control.kappa, 7);
  EXPECT_DOUBLE_EQ(s.control.k, 30);
  EXPECT_DOUBLE_EQ(s.control.d, 10);
  const DiscreteState after = s.apply(s.initial_state(), s.rounds[0]);
  EXPECT_EQ(after.agent_region, (std::vector<int>{1, 0, 3}));
  EXPECT_EQ(after.object_region, (std::vector<int>{1}));
}

TEST(BundledScenarios, LtlMatchesSec5) {
  const Scenario s = load_scenario(kScenarios / "paper_sec5_ltl.yaml");
  EXPECT_EQ(s.regions.size(), 2u);
  EXPECT_EQ(s.agents[0].task, "G F (red & F blue)");
  EXPECT_EQ(s.agents[1].labels[1], (std::vector<std::string>{"yellow"}));
  EXPECT_EQ(s.objects[0].labels[0], (std::vector<std::string>{"goal1"}));
  EXPECT_TRUE(s.rounds.empty());
}

TEST(BundledScenarios, InitialBodiesAreInsideTheirRegions) {
  const Scenario s = load_scenario(kScenarios / "paper_sec5_transitions.yaml");
  for (std::size_t i = 0; i < s.agents.size(); ++i) {
    const auto& chain = *s.agents[i].chain;
    const auto body = chain.posed_ellipsoids(chain.link_poses(s.initial_configuration(static_cast<int>(i))));
    EXPECT_TRUE(geometry::inside_ball(body, s.regions[s.agents[i].start_region].ball, s.simulation.epsilon));
  }
  // The held object sits where the end-effector's grasp transform puts it.
  const auto& chain = *s.agents[0].chain;
  const auto X_WL = chain.link_poses(s.initial_configuration(0));
  const geometry::Pose X_WO = X_WL[chain.end_effector_link()] * s.grasp_transform[0][0];
  EXPECT_LT((X_WO.translation() - s.initial_object_pose(0).translation()).norm(), 1e-12);
}

// A valid base scenario (the LTL one, with absolute model paths) that each test breaks in one place.
std::string base_yaml() {
  const std::string models = (fs::path(FERRY_ASSETS_DIR) / "models").string();
  return "name: test\n"
         "workspace: {center: [0, 0, 0], radius: 6.0}\n"
         "regions:\n"
         "  - {name: pi1, center: [-2, -3, 0.2], radius: 1.0}\n"
         "  - {name: pi2, center: [2, 3, 0.2], radius: 1.0}\n"
         "checks: {region_workspace_clearance: false}\n"
         "agents:\n"
         "  - name: a1\n"
         "    model: " + models + "/paper_agent.urdf\n"
         "    start: pi1\n"
         "    park: [-0.17, 0.0, 1.5707963267948966]\n"
         "    carry: [-0.17, 0.0, -0.9038499822912326]\n"
         "    labels: {pi1: [red], pi2: [blue]}\n"
         "    task: \"G F (red & F blue)\"\n"
         "  - name: a2\n"
         "    model: " + models + "/paper_agent.urdf\n"
         "    start: pi2\n"
         "    park: [-0.17, 0.0, 1.5707963267948966]\n"
         "    carry: [-0.17, 0.0, -0.9038499822912326]\n"
         "    labels: {pi1: [green], pi2: [yellow]}\n"
         "objects:\n"
         "  - name: o1\n"
         "    model: " + models + "/cube_0.1.urdf\n"
         "    start: pi1\n"
         "    spot: [0.3465063509461096, 0.0, 0.05]\n"
         "grasped: {}\n"
         "control: {kappa: 7, k: 30, d: 10}\n"
         "simulation: {dt: 0.001, max_round_time: 60, sample_period: 0.01, epsilon: 0.01}\n";
}

class Rejection : public testing::RejectionFixture {
 protected:
  // Replaces the first occurrence of `from` (which must exist) in the base scenario.
  static std::string edit(const std::string& from, const std::string& to) { return edited(base_yaml(), from, to); }
};

TEST_F(Rejection, BaseScenarioIsValid) { EXPECT_NO_THROW(load_scenario(write(base_yaml()))); }

TEST_F(Rejection, MalformedYamlGivesLineAndColumn) {
  expect_rejected(edit("radius: 6.0}", "radius: [6.0}"), {"scenario.yaml:2:", "malformed YAML"});
}
TEST_F(Rejection, UnknownKey) { expect_rejected(edit("grasped: {}", "grasped: {}\ncolour: red"), {"colour", "unknown key"}); }
TEST_F(Rejection, MissingKey) { expect_rejected(edit("    start: pi2\n", ""), {"agents[1].start", "missing"}); }
TEST_F(Rejection, NonFiniteRadius) {
  expect_rejected(edit("center: [2, 3, 0.2], radius: 1.0", "center: [2, 3, 0.2], radius: .nan"), {"regions[1].radius", "finite", ".nan"});
}
TEST_F(Rejection, NonPositiveRadius) {
  expect_rejected(edit("center: [2, 3, 0.2], radius: 1.0", "center: [2, 3, 0.2], radius: -1"), {"regions[1].radius", "> 0", "-1"});
}
TEST_F(Rejection, DuplicateRegionName) { expect_rejected(edit("name: pi2,", "name: pi1,"), {"regions[1].name", "duplicate", "pi1"}); }
TEST_F(Rejection, DuplicateAgentName) { expect_rejected(edit("name: a2", "name: a1"), {"agents[1].name", "duplicate", "a1"}); }
TEST_F(Rejection, UnknownRegion) { expect_rejected(edit("start: pi2", "start: pi9"), {"agents[1].start", "unknown region", "pi9"}); }
TEST_F(Rejection, UnknownGraspedObject) { expect_rejected(edit("grasped: {}", "grasped: {a1: o7}"), {"grasped.a1", "unknown object", "o7"}); }
TEST_F(Rejection, RegionsTooClose) {
  expect_rejected(edit("center: [2, 3, 0.2]", "center: [0, -1, 0.2]"), {"regions[1]", "4 max r", "pi1"});
}
TEST_F(Rejection, RegionTooCloseToWorkspaceBoundary) {
  expect_rejected(edit("checks: {region_workspace_clearance: false}\n", ""), {"regions[0]", "r_0 - 3 r_k", "3.611"});
}
TEST_F(Rejection, RegionOutsideWorkspace) {
  expect_rejected(edit("center: [2, 3, 0.2]", "center: [2, 5.5, 0.2]"), {"regions[1]", "inside the workspace"});
}
TEST_F(Rejection, TwoAgentsStartInOneRegion) {
  expect_rejected(edit("start: pi2", "start: pi1"), {"agents[1].start", "a1 and a2", "pi1", "one agent per region"});
}
TEST_F(Rejection, TwoObjectsStartInOneRegion) {
  std::string text = base_yaml();
  const std::string object = text.substr(text.find("  - name: o1"), text.find("grasped:") - text.find("  - name: o1"));
  std::string second = object;
  second.replace(second.find("o1"), 2, "o2");
  text.insert(text.find("grasped:"), second);
  expect_rejected(text, {"objects[1].start", "o1 and o2", "one object per region"});
}
TEST_F(Rejection, StartDoesNotContainTheBody) {
  expect_rejected(edit("park: [-0.17, 0.0, 1.5707963267948966]", "park: [-0.9, 0.0, 1.5707963267948966]"),
                  {"agents[0].park", "not inside the region", "pi1", "margin"});
}
TEST_F(Rejection, ParkedAgentTouchesObject) {
  expect_rejected(edit("spot: [0.3465063509461096, 0.0, 0.05]", "spot: [0.0, 0.0, 0.05]"),
                  {"agents[0].park", "touches object o1", "Assumption 1"});
}
TEST_F(Rejection, GraspOfObjectNotColocated) {
  expect_rejected(edit("grasped: {}", "grasped: {a2: o1}"), {"grasped.a2", "co-location", "pi2", "pi1"});
}
TEST_F(Rejection, MissingModelFile) {
  expect_rejected(edit("cube_0.1.urdf", "no_such_cube.urdf"), {"objects[0].model", "not found", "no_such_cube.urdf"});
}
TEST_F(Rejection, UnreadableModelFile) {
  std::ofstream(dir_ / "broken.urdf") << "<robot name='x'><link name=";
  expect_rejected(edit((fs::path(FERRY_ASSETS_DIR) / "models" / "cube_0.1.urdf").string(), (dir_ / "broken.urdf").string()),
                  {"objects[0].model", "broken.urdf"});
}
TEST_F(Rejection, SharedServiceBetweenAgents) {
  expect_rejected(edit("pi1: [green]", "pi1: [red]"), {"agents[1].labels", "'red'", "a1", "a2", "disjoint"});
}
TEST_F(Rejection, RoundWithGotoWhileHolding) {
  expect_rejected(edit("grasped: {}", "grasped: {a1: o1}\nrounds:\n  - {a1: {goto: pi2}, a2: {goto: pi1}}"),
                  {"rounds[0]", "a1 holds o1"});
}
TEST_F(Rejection, RoundGraspOfDistantObject) {
  expect_rejected(edit("grasped: {}", "grasped: {}\nrounds:\n  - {a2: {grasp: o1}}"), {"rounds[0]", "a2", "o1", "co-location"});
}
TEST_F(Rejection, SamplePeriodNotAMultipleOfDt) {
  expect_rejected(edit("sample_period: 0.01", "sample_period: 0.0105"), {"simulation.sample_period", "multiple of dt"});
}
// Without simulation.sample_period the trajectory is sampled as densely as strict verification needs
// (every step up to 2 ms, docs/verification.md "Sampling"), whatever dt is.
TEST_F(Rejection, OmittedSamplePeriodIsTheStrictOneForTheGivenDt) {
  const auto period_for = [&](const std::string& simulation) {
    return load_scenario(write(edit("simulation: {dt: 0.001, max_round_time: 60, sample_period: 0.01, epsilon: 0.01}",
                                    simulation)))
        .simulation.sample_period;
  };
  EXPECT_DOUBLE_EQ(period_for(""), 0.002);
  EXPECT_DOUBLE_EQ(period_for("simulation: {dt: 0.001}"), 0.002);
  EXPECT_DOUBLE_EQ(period_for("simulation: {dt: 0.0005}"), 0.002);
  EXPECT_DOUBLE_EQ(period_for("simulation: {dt: 0.0003}"), 0.0018);
  EXPECT_DOUBLE_EQ(period_for("simulation: {dt: 0.005}"), 0.005);
  EXPECT_DOUBLE_EQ(period_for("simulation: {dt: 0.001, sample_period: 0.01}"), 0.01);
}
TEST_F(Rejection, ServiceNameNotAProposition) {
  expect_rejected(edit("pi2: [blue]", "pi2: [Blue]"), {"agents[0].labels.pi2[0]", "lowercase", "Blue"});
}

}  // namespace
}  // namespace ferry::scenario
