// The generated round family (tests/navfn/round_family.h): the generator's cases are valid scenarios,
// deterministic for their seed; and two of its symmetric worst cases end to end — a 2-agent head-on
// swap on one line and a 4-agent rotation through the centre — reach their goals and pass the strict
// verifier. (The whole family is measured by the round_family tool, docs/control.md.)
#include "tests/navfn/round_family.h"

#include <gtest/gtest.h>

#include <set>

#include "navfn/round_executor.h"
#include "scenario/scenario.h"
#include "verify/verifier.h"

namespace ferry::navfn::family {
namespace {

scenario::Scenario load(const Case& c) {
  return scenario::load_scenario_text(scenario_yaml(c, FERRY_ASSETS_DIR), std::string("/nonexistent/") + c.name() + ".yaml");
}

TEST(RoundFamily, EveryCaseIsAValidDeterministicScenario) {
  const std::vector<Case> cases = standard_family();
  EXPECT_GE(cases.size(), 200u);
  std::set<std::string> names;
  for (const Case& c : cases) {
    EXPECT_TRUE(names.insert(c.name()).second) << c.name();
    const scenario::Scenario s = load(c);  // throws on any invalid scenario, round included
    EXPECT_EQ(static_cast<int>(s.agents.size()), c.agents);
    EXPECT_EQ(static_cast<int>(s.regions.size()), c.regions);
    ASSERT_EQ(s.rounds.size(), 1u);
    int transports = 0;
    for (const scenario::Action& action : s.rounds[0]) {
      EXPECT_NE(action.from, action.to) << c.name();  // every agent moves
      transports += action.type == scenario::ActionType::kTransport;
    }
    EXPECT_EQ(transports, c.transports) << c.name();
    EXPECT_LE(static_cast<int>(s.objects.size()), c.objects);
  }
  EXPECT_EQ(scenario_yaml(cases[40], FERRY_ASSETS_DIR), scenario_yaml(cases[40], FERRY_ASSETS_DIR));
}

void expect_reached_and_verified(const Case& c) {
  const scenario::Scenario s = load(c);
  const scenario::Trajectory trajectory = run_rounds(s, s.rounds);
  ASSERT_EQ(trajectory.rounds.size(), 1u);
  EXPECT_EQ(trajectory.rounds[0].status, RoundStatus::kReached) << trajectory.rounds[0].detail;
  verify::Options options;
  options.strict = true;
  const verify::Report report = verify::verify(s, trajectory, s.rounds, options);
  EXPECT_TRUE(report.pass) << verify::report_summary(report);
}

TEST(RoundFamily, HeadOnSwapOnOneLineReachesAndVerifies) {
  expect_reached_and_verified({Layout::kRing, Pattern::kHeadOn, 2, 2, 0, 0, 1});
}

TEST(RoundFamily, FourAgentRotationThroughTheCentreReachesAndVerifies) {
  expect_reached_and_verified({Layout::kRing, Pattern::kRotation, 4, 4, 0, 0, 1});
}

}  // namespace
}  // namespace ferry::navfn::family
