// A cooperative round end to end (navfn/round_executor.cc with navfn/cooperative_navigation.h and
// dynamics/cooperative_group.h): in assets/scenarios/coop_transport.yaml, a1 and a2 grasp the 1 m
// bar together, each at its own grasp point, transport it from bay_a to bay_b as one closed chain
// on the group's navigation function, and release it together, while a3 shuttles the cube. The
// verifier's clauses hold (below).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>

#include "navfn/round_executor.h"
#include "scenario/scenario.h"
#include "verify/verifier.h"

namespace ferry::navfn {
namespace {

using scenario::ActionType;

struct CooperativeRun {
  scenario::Scenario scenario;
  std::vector<scenario::Round> rounds;
  scenario::Trajectory trajectory;
};

const CooperativeRun& cooperative_run() {
  static const CooperativeRun run = [] {
    CooperativeRun r;
    r.scenario = scenario::load_scenario(FERRY_ASSETS_DIR "/scenarios/coop_transport.yaml");
    const scenario::Scenario& s = r.scenario;
    const int a1 = s.agent_index("a1"), a2 = s.agent_index("a2"), a3 = s.agent_index("a3");
    const int bar = s.object_index("bar"), box = s.object_index("box");
    const int bay_a = s.region_index("bay_a"), bay_b = s.region_index("bay_b");
    const int cell_c = s.region_index("cell_c"), cell_d = s.region_index("cell_d");
    r.rounds = {{{ActionType::kGrasp, a1, bar, bay_a, bay_a},
                 {ActionType::kGrasp, a2, bar, bay_a, bay_a},
                 {ActionType::kGrasp, a3, box, cell_c, cell_c}},
                {{ActionType::kTransport, a1, bar, bay_a, bay_b},
                 {ActionType::kTransport, a2, bar, bay_a, bay_b},
                 {ActionType::kTransport, a3, box, cell_c, cell_d}},
                {{ActionType::kRelease, a1, bar, bay_b, bay_b},
                 {ActionType::kRelease, a2, bar, bay_b, bay_b},
                 {ActionType::kRelease, a3, box, cell_d, cell_d}}};
    r.trajectory = run_rounds(s, r.rounds);
    return r;
  }();
  return run;
}

TEST(CooperativeRound, GraspTransportAndReleaseTogether) {
  const CooperativeRun& run = cooperative_run();
  ASSERT_EQ(run.trajectory.rounds.size(), 3u);
  for (const scenario::RoundRecord& record : run.trajectory.rounds) {
    std::cout << "round " << record.index << ": " << status_name(record.status) << " " << record.detail << ", "
              << record.t_end - record.t_start << " s simulated in " << record.wall_time << " s\n";
    EXPECT_TRUE(round_succeeded(record.status)) << record.detail;
    EXPECT_EQ(record.saturated_steps, 0);
  }
  // The grasp columns: both holders hold the bar from their joint grasp until the joint release.
  const scenario::Scenario& s = run.scenario;
  const int a1 = s.agent_index("a1"), a2 = s.agent_index("a2"), bar = s.object_index("bar");
  bool held_in_transport = true;
  for (const scenario::TrajectorySample& sample : run.trajectory.samples) {
    if (sample.round == 1) held_in_transport = held_in_transport && sample.grasp[a1] == bar && sample.grasp[a2] == bar;
  }
  EXPECT_TRUE(held_in_transport);
  EXPECT_EQ(run.trajectory.samples.back().grasp[a1], -1);
  EXPECT_EQ(run.trajectory.samples.back().grasp[a2], -1);
}

// V = Φ₀ φ + T_group never rises over the transport (Lemma 1 for the group), beyond the verifier's tolerance.
TEST(CooperativeRound, GroupLyapunovFunctionDecreases) {
  const CooperativeRun& run = cooperative_run();
  double V_min = std::numeric_limits<double>::infinity(), worst_rise = 0;
  for (const scenario::TrajectorySample& sample : run.trajectory.samples) {
    if (sample.round != 1 || !std::isfinite(sample.V)) continue;
    worst_rise = std::max(worst_rise, sample.V - V_min);
    V_min = std::min(V_min, sample.V);
  }
  std::cout << "transport: V fell to " << V_min << " J, largest rise above its running minimum " << worst_rise << " J\n";
  EXPECT_LE(worst_rise, 1e-9 + 1e-6 * std::abs(V_min));
}

// The verifier (sample mode) passes the run: the second holder's grasp drifts 1.5e-6 m in the
// transport's first 50 ms, while the group accelerates, within closed_grasp_tolerance (1e-5 m, the
// closing constraint's accuracy: docs/verification.md §6); the first holder's within 1e-6 m.
TEST(CooperativeRound, VerifierPassesTheRun) {
  const CooperativeRun& run = cooperative_run();
  const verify::Report report = verify::verify(run.scenario, run.trajectory, run.rounds, verify::Options{});
  std::cout << verify::report_summary(report);
  EXPECT_EQ(report.verdict, verify::Verdict::kPass) << verify::report_summary(report);
}

}  // namespace
}  // namespace ferry::navfn
