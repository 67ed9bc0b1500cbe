// Planning benchmark (brief of ltl/): the scaling family of ltl::scaling_family_problem — agent i
// alternates between two regions, object j is carried between two others — planned end to end
// (translation, TS exploration, product search). Counters: TS states, product states reached,
// search nodes (both passes), automaton size, plan cost, CPU time of plan() (getrusage), peak
// resident memory of the process (run one case per process, --benchmark_filter, for a per-case
// figure) and the speed-up, by wall and by CPU time, over the measured times of the Python P_MAS_TG
// planner where the brief gives one.
#include <benchmark/benchmark.h>
#include <sys/resource.h>

#include "ltl/planning/planner.h"

namespace {

double process_cpu_seconds() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return static_cast<double>(usage.ru_utime.tv_sec + usage.ru_stime.tv_sec) +
         1e-6 * static_cast<double>(usage.ru_utime.tv_usec + usage.ru_stime.tv_usec);
}

double peak_resident_mib() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return static_cast<double>(usage.ru_maxrss) / 1024.0;  // ru_maxrss is in KiB on Linux
}

void plan_scaling_family(benchmark::State& state) {
  const int K = static_cast<int>(state.range(0)), N = static_cast<int>(state.range(1)),
            M = static_cast<int>(state.range(2));
  const double python_seconds = static_cast<double>(state.range(3)) / 10.0;  // 0 = not measured
  const ferry::ltl::PlanningProblem problem = ferry::ltl::scaling_family_problem(K, N, M);
  ferry::ltl::Plan result;
  double cpu_seconds = 0;  // the machine is shared: CPU time is the fairer comparison
  for (auto _ : state) {
    const double cpu_start = process_cpu_seconds();
    result = ferry::ltl::plan(problem);
    cpu_seconds += process_cpu_seconds() - cpu_start;
  }
  cpu_seconds /= static_cast<double>(state.iterations());
  if (result.status != ferry::ltl::PlanStatus::kSatisfied) state.SkipWithError(result.message.c_str());
  state.counters["ts_states"] = static_cast<double>(result.ts.reachable);
  state.counters["ts_transitions"] = static_cast<double>(result.ts.transitions);
  state.counters["product_states"] = static_cast<double>(result.product_states);
  state.counters["search_nodes"] = static_cast<double>(result.search_nodes);
  state.counters["automaton_states"] = result.automaton_states;
  state.counters["acceptance_sets"] = result.acceptance_sets;
  state.counters["plan_cost"] = result.total_cost;
  state.counters["cpu_s"] = cpu_seconds;
  state.counters["explore_s"] = result.timing.explore;
  state.counters["search_s"] = result.timing.search;
  state.counters["total_s"] = result.timing.total;
  state.counters["peak_rss_MiB"] = peak_resident_mib();
  if (python_seconds > 0) {
    state.counters["speedup_wall"] = python_seconds / result.timing.total;
    state.counters["speedup_cpu"] = python_seconds / cpu_seconds;
  }
}

// Arguments: K, N, M, Python time in tenths of a second (0 = none given).
BENCHMARK(plan_scaling_family)
    ->Args({2, 2, 1, 0})
    ->Args({5, 2, 1, 25})
    ->Args({6, 2, 1, 66})
    ->Args({7, 2, 1, 225})
    ->Args({4, 2, 2, 74})
    ->Args({4, 3, 1, 42})
    ->Args({5, 3, 1, 2400})
    ->Args({6, 3, 2, 0})
    ->Args({7, 4, 2, 0})
    ->Args({8, 4, 2, 0})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace
