// Verifier throughput (brief of verify/): the Fig. 2 round of paper_sec5_transitions (a1 transports
// o1 pi1 -> pi2, a2 goes pi2 -> pi1, a3 pi3 -> pi4) as a synthetic 1 kHz trajectory of 20 s, built
// from the minimum-jerk Bezier paths of tests/verify/synthetic_trajectory.h (clean: no violation).
// With FERRY_VERIFY_SCENARIO and FERRY_VERIFY_TRAJECTORY set, the trajectory is read from that file
// instead (e.g. `ferry simulate` output at sample_period 0.002: strict mode's derived acceleration bound
// needs samples that dense), and `speedup_vs_simulation` compares with the simulation's wall time
// recorded in its sidecar (wall time of the simulation over CPU time of the verification).
// Counters: samples per second and the real-time factor (simulated seconds verified per second of
// CPU time, so that other load on the machine does not count), in sample and strict mode.
// Deterministic input: no randomness.
#include <benchmark/benchmark.h>

#include <cstdlib>

#include "tests/verify/synthetic_trajectory.h"
#include "verify/verifier.h"

namespace {

using namespace ferry;

const char* recorded_scenario() { return std::getenv("FERRY_VERIFY_SCENARIO"); }
const char* recorded_trajectory() { return std::getenv("FERRY_VERIFY_TRAJECTORY"); }

const scenario::Scenario& transitions() {
  static const scenario::Scenario s = scenario::load_scenario(
      recorded_scenario() ? std::string(recorded_scenario())
                          : std::string(FERRY_ASSETS_DIR) + "/scenarios/paper_sec5_transitions.yaml");
  return s;
}

const scenario::Trajectory& fig2_trajectory() {
  static const scenario::Trajectory trajectory = [] {
    const scenario::Scenario& s = transitions();
    if (recorded_trajectory()) return scenario::read_trajectory(recorded_trajectory(), s);
    verify::testing::SyntheticRound round;
    round.motions = {
        {s.initial_configuration(0), s.agents[0].carrying_configuration(s.regions[s.region_index("pi2")]), 0, 20, 1.0},
        {s.initial_configuration(1), s.agents[1].parking_configuration(s.regions[s.region_index("pi1")]), 0, 20, 1.0},
        {s.initial_configuration(2), s.agents[2].parking_configuration(s.regions[s.region_index("pi4")]), 0, 10, 0.0},
    };
    scenario::Trajectory synthetic = verify::testing::make_trajectory(s, round, verify::testing::uniform_times(0, 20, 0.001));
    verify::testing::fill_lyapunov_columns(s, s.rounds[0], synthetic);
    return synthetic;
  }();
  return trajectory;
}

void verify_fig2(benchmark::State& state) {
  const scenario::Scenario& s = transitions();
  const scenario::Trajectory& trajectory = fig2_trajectory();
  verify::Options options;
  options.strict = state.range(0) != 0;
  // Synthetic paths have no plant behind them: assume their (known) acceleration bound; a recorded
  // trajectory gets the bound derived from its URDFs and sidecar effort limits.
  if (!recorded_trajectory()) options.max_joint_acceleration = 15.0;
  verify::Report report;
  for (auto _ : state) {
    report = verify::verify(s, trajectory, s.rounds, options);
    benchmark::DoNotOptimize(report.pass);
  }
  if (!report.pass) state.SkipWithError(("the clean trajectory did not pass: " + verify::report_summary(report)).c_str());
  const double samples = static_cast<double>(trajectory.samples.size());
  const double simulated = trajectory.samples.back().t - trajectory.samples.front().t;
  state.counters["samples"] = samples;
  state.counters["samples_per_s"] = benchmark::Counter(samples, benchmark::Counter::kIsIterationInvariantRate);
  state.counters["real_time_factor"] = benchmark::Counter(simulated, benchmark::Counter::kIsIterationInvariantRate);
  double simulation_wall = 0;
  for (const scenario::RoundRecord& record : trajectory.rounds) simulation_wall += record.wall_time;
  if (simulation_wall > 0)
    state.counters["speedup_vs_simulation"] = benchmark::Counter(simulation_wall, benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(verify_fig2)->ArgName("strict")->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

}  // namespace
