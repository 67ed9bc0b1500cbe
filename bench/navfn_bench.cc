// Speed of the navigation function (5) with its gradient on the paper's Fig. 2 scene (a one-off
// evaluate_navigation, and the round executor's NavigationEvaluator that reuses its memory), and the
// real-time factor (simulated seconds per wall second, and per CPU second) of the whole Fig. 2 round
// at dt = 1 ms.
// Deterministic scene, no randomness (seed: the scenario's, 1).
#include <benchmark/benchmark.h>

#include <chrono>
#include <ctime>
#include <string>

#include "navfn/navigation_function.h"
#include "navfn/round_executor.h"
#include "scenario/scenario.h"
#ifdef FERRY_HAVE_ROUND_FAMILY
#include "tests/navfn/round_family.h"
#endif

namespace {

using namespace ferry;

const scenario::Scenario& fig2() {
  static const scenario::Scenario s =
      scenario::load_scenario(std::string(FERRY_ASSETS_DIR) + "/scenarios/paper_sec5_transitions.yaml");
  return s;
}

// The Fig. 2 scene, with the moving agents either at their start or near the crossing at the origin
// (pair terms active: the expensive case).
struct Fig2Scene {
  navfn::NavigationScene scene;
  std::vector<Eigen::VectorXd> q;
};

Fig2Scene fig2_scene(bool near_crossing) {
  const scenario::Scenario& s = fig2();
  std::vector<Eigen::VectorXd> q_all;
  std::vector<geometry::Pose> poses;
  for (size_t i = 0; i < s.agents.size(); ++i) q_all.push_back(s.initial_configuration(static_cast<int>(i)));
  for (size_t j = 0; j < s.objects.size(); ++j) poses.push_back(s.initial_object_pose(static_cast<int>(j)));
  navfn::NavigationOptions options;
  options.kappa = s.control.kappa;
  Fig2Scene fig;
  fig.scene = navfn::build_navigation_scene(s, s.initial_state(), s.rounds[0], q_all, poses, options);
  fig.q = navfn::moving_configurations(fig.scene, q_all);
  navfn::normalize_gamma_at(fig.scene, fig.q);
  if (near_crossing) {  // a1, a2 and a3 within ~0.6 m of each other
    fig.q[0] << -0.4, -0.3, 0.0;
    fig.q[1] << 0.5, 0.2, 1.5;
    fig.q[2] << 0.1, 0.6, 1.5;
  }
  return fig;
}

// One call of evaluate_navigation (sets up its working memory each time).
void BM_NavigationFunctionAndGradient(benchmark::State& state) {
  const Fig2Scene fig = fig2_scene(state.range(0) == 1);
  int factors = 0;
  for (auto _ : state) {
    const navfn::NavigationValue value = navfn::evaluate_navigation(fig.scene, fig.q);
    factors = value.num_factors;
    benchmark::DoNotOptimize(value.phi);
  }
  state.counters["evaluated_factors"] = factors;
  state.SetLabel(state.range(0) == 1 ? "near the crossing" : "at the start");
}
BENCHMARK(BM_NavigationFunctionAndGradient)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

// The round executor's per-step evaluation: a NavigationEvaluator reusing its working memory.
void BM_NavigationEvaluator(benchmark::State& state) {
  const Fig2Scene fig = fig2_scene(state.range(0) == 1);
  navfn::NavigationEvaluator evaluator(fig.scene);
  int factors = 0;
  for (auto _ : state) {
    const navfn::NavigationValue& value = evaluator.evaluate(fig.q);
    factors = value.num_factors;
    benchmark::DoNotOptimize(value.phi);
  }
  state.counters["evaluated_factors"] = factors;
  state.SetLabel(state.range(0) == 1 ? "near the crossing" : "at the start");
}
BENCHMARK(BM_NavigationEvaluator)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

// The rounds of `s` once per iteration (plant construction included); rtf = simulated time / wall time,
// rtf_cpu = simulated time / process CPU time (the meaningful figure on a shared, loaded machine), and
// the same as µs of wall and CPU time per simulated step of dt.
void measure_rounds(benchmark::State& state, const scenario::Scenario& s) {
  double simulated = 0, wall = 0, cpu = 0;
  for (auto _ : state) {
    const auto start = std::chrono::steady_clock::now();
    const std::clock_t cpu_start = std::clock();
    const scenario::Trajectory trajectory = navfn::run_rounds(s, s.rounds);
    cpu += static_cast<double>(std::clock() - cpu_start) / CLOCKS_PER_SEC;
    wall += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    simulated += trajectory.rounds.back().t_end - trajectory.rounds.front().t_start;
    if (trajectory.rounds.back().status != ferry::RoundStatus::kReached) state.SkipWithError("the round did not end reached");
  }
  const double steps = simulated / s.simulation.dt;
  state.counters["simulated_s"] = simulated / state.iterations();
  state.counters["rtf"] = simulated / wall;
  state.counters["rtf_cpu"] = simulated / cpu;
  state.counters["us_per_step"] = wall / steps * 1e6;
  state.counters["us_per_step_cpu"] = cpu / steps * 1e6;
  state.counters["dt_ms"] = s.simulation.dt * 1e3;
}

// One whole Fig. 2 round per iteration (target: ≥ 100× real time, ≤ 10 µs per step).
void BM_Fig2RoundRealTimeFactor(benchmark::State& state) { measure_rounds(state, fig2()); }
BENCHMARK(BM_Fig2RoundRealTimeFactor)->Iterations(5)->Unit(benchmark::kSecond);

#ifdef FERRY_HAVE_ROUND_FAMILY
// 8 agents on a ring of 12 regions, 2 of them transporting a cube, at dt = 1 ms: a case of the generated
// round family (tests/navfn/round_family.h; target: ≥ 40× real time).
void BM_EightAgentRoundRealTimeFactor(benchmark::State& state) {
  const navfn::family::Case eight{navfn::family::Layout::kRing, navfn::family::Pattern::kRandom, 8, 12, 2, 2, 1};
  static const scenario::Scenario s =
      scenario::load_scenario_text(navfn::family::scenario_yaml(eight, FERRY_ASSETS_DIR), "/bench/" + eight.name() + ".yaml");
  measure_rounds(state, s);
}
BENCHMARK(BM_EightAgentRoundRealTimeFactor)->Iterations(2)->Unit(benchmark::kSecond);
#endif

// The cooperative round of assets/scenarios/coop_transport.yaml (issue 19): after their joint grasp
// (2 s of the ~57 s simulated), a1 and a2 carry the beam bay_a → bay_b as one closed chain on the
// group's navigation function while a3 carries the cube cell_c → cell_d (target: ≥ 50× real time).
void BM_CooperativeRoundRealTimeFactor(benchmark::State& state) {
  static const scenario::Scenario s = [] {
    scenario::Scenario c = scenario::load_scenario(FERRY_ASSETS_DIR "/scenarios/coop_transport.yaml");
    const int bar = c.object_index("bar"), box = c.object_index("box");
    const int bay_a = c.region_index("bay_a"), bay_b = c.region_index("bay_b");
    const int cell_c = c.region_index("cell_c"), cell_d = c.region_index("cell_d");
    using scenario::ActionType;
    c.rounds = {{{ActionType::kGrasp, 0, bar, bay_a, bay_a}, {ActionType::kGrasp, 1, bar, bay_a, bay_a},
                 {ActionType::kGrasp, 2, box, cell_c, cell_c}},
                {{ActionType::kTransport, 0, bar, bay_a, bay_b}, {ActionType::kTransport, 1, bar, bay_a, bay_b},
                 {ActionType::kTransport, 2, box, cell_c, cell_d}}};
    return c;
  }();
  measure_rounds(state, s);
}
BENCHMARK(BM_CooperativeRoundRealTimeFactor)->Iterations(2)->Unit(benchmark::kSecond);

}  // namespace
