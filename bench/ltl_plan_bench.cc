// Planning benchmark (brief of ltl/): the scaling family of ltl::scaling_family_problem — agent i
// alternates between two regions, object j is carried between two others — planned end to end
// (translation, TS exploration, product search). Counters: TS states, product states reached,
// search nodes (both passes), automaton size, plan cost, CPU time of plan() (getrusage), peak
// resident memory of the process (run one case per process, --benchmark_filter, for a per-case
// figure) and the speed-up, by wall and by CPU time, over the measured times of the Python P_MAS_TG
// planner where the brief gives one. A second family plans cooperative transportation (issue 19).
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

// Cooperative transportation (docs/planning.md, "Cooperative objects"): K regions of capacity 2,
// N agents and M objects of two carriers each; agents 2j and 2j+1 (0-based) start with object j in
// region j, free; object j must alternate forever between regions (M + 2j) mod K and (M + 2j + 1)
// mod K, G F (oj_at_rx & F oj_at_ry); the agents have no tasks. Unit costs, β = 10.
ferry::ltl::PlanningProblem cooperative_family_problem(int K, int N, int M) {
  ferry::ltl::PlanningProblem problem;
  for (int k = 1; k <= K; ++k) problem.regions.push_back("r" + std::to_string(k));
  problem.region_capacity.assign(K, 2);
  auto services = [&](const std::string& name) {
    std::vector<std::vector<std::string>> table(K);
    for (int k = 1; k <= K; ++k) table[k - 1] = {name + "_at_r" + std::to_string(k)};
    return table;
  };
  for (int i = 0; i < N; ++i) {
    const std::string name = "a" + std::to_string(i + 1);
    problem.agents.push_back({name, (i / 2) % K, services(name), ""});
  }
  for (int j = 0; j < M; ++j) {
    const std::string name = "o" + std::to_string(j + 1);
    const std::string x = name + "_at_r" + std::to_string((M + 2 * j) % K + 1), y = name + "_at_r" + std::to_string((M + 2 * j + 1) % K + 1);
    problem.objects.push_back({name, j, services(name), "G F (" + x + " & F " + y + ")", 2});
  }
  return problem;
}

void plan_cooperative_family(benchmark::State& state) {
  const ferry::ltl::PlanningProblem problem = cooperative_family_problem(
      static_cast<int>(state.range(0)), static_cast<int>(state.range(1)), static_cast<int>(state.range(2)));
  ferry::ltl::Plan result;
  double cpu_seconds = 0;
  for (auto _ : state) {
    const double cpu_start = process_cpu_seconds();
    result = ferry::ltl::plan(problem);
    cpu_seconds += process_cpu_seconds() - cpu_start;
  }
  if (result.status != ferry::ltl::PlanStatus::kSatisfied) state.SkipWithError(result.message.c_str());
  state.counters["ts_states"] = static_cast<double>(result.ts.reachable);
  state.counters["ts_transitions"] = static_cast<double>(result.ts.transitions);
  state.counters["search_nodes"] = static_cast<double>(result.search_nodes);
  state.counters["plan_cost"] = result.total_cost;
  state.counters["cpu_s"] = cpu_seconds / static_cast<double>(state.iterations());
  state.counters["explore_s"] = result.timing.explore;
  state.counters["search_s"] = result.timing.search;
  state.counters["total_s"] = result.timing.total;
  state.counters["peak_rss_MiB"] = peak_resident_mib();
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

// Arguments: K, N, M. The target: K6N4M2 optimal in under 1 s.
BENCHMARK(plan_cooperative_family)->Args({4, 2, 1})->Args({6, 4, 2})->Args({8, 4, 2})->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
