// The campaign's own cost per instance: fork a worker, write the scenario file, collect the record,
// append it, remove the working folder — with a runner that does no work, so that what is measured
// is the overhead beyond the instance's own work (target: ≤ 50 ms; docs/campaigns.md).
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "campaign/execute.h"

namespace {
namespace fs = std::filesystem;

class NoWork : public ferry::campaign::InstanceRunner {
 public:
  ferry::campaign::InstanceResult run(const ferry::campaign::InstanceTask&) const override {
    ferry::campaign::InstanceResult r;
    r.status = ferry::campaign::InstanceStatus::kPass;
    return r;
  }
};

// A scratch folder of this benchmark run's own, with a spec of `instances` one-agent instances. A
// folder already there is somebody else's, and the removal at the end must not reach it: empty then.
fs::path make_scratch_spec(benchmark::State& state, int instances) {
  const fs::path dir = fs::temp_directory_path() / ("ferry_campaign_bench_" + std::to_string(::getpid()) + "_" +
                                                    std::to_string(instances));
  if (!fs::create_directory(dir)) {
    state.SkipWithError(("the scratch folder " + dir.string() + " already exists").c_str());
    return {};
  }
  std::ofstream(dir / "spec.yaml") << "name: bench\ngenerator:\n  layout: {shape: ring, regions: 3}\n  agents: {count: 1, model: "
                                   << FERRY_ASSETS_DIR << "/models/paper_agent.urdf, park: [-0.17, 0.0, 1.5707963267948966]}\n"
                                   << "  goals: permutation\nseeds: {from: 1, to: " << instances << "}\nkeep: summaries\n";
  return dir;
}

// A line of /proc/self/status in bytes: "VmRSS:" the resident set now, "VmHWM:" its peak so far.
double status_bytes(const std::string& field) {
  std::ifstream status("/proc/self/status");
  std::string key;
  double kib = 0;
  while (status >> key) {
    if (key == field) {
      status >> kib;
      break;
    }
  }
  return kib * 1024.0;
}
double resident_bytes() { return status_bytes("VmRSS:"); }

void BM_CampaignOverheadPerInstance(benchmark::State& state) {
  const fs::path dir = make_scratch_spec(state, 20);
  if (dir.empty()) return;
  const ferry::campaign::Campaign campaign = ferry::campaign::load_campaign(dir / "spec.yaml");
  const NoWork runner;
  int run = 0;
  for (auto _ : state) {
    ferry::campaign::ExecuteOptions options;
    options.output_dir = dir / ("run" + std::to_string(run++));
    options.jobs = static_cast<int>(state.range(0));
    options.quiet = true;
    ferry::campaign::run_local(campaign, options, runner);
  }
  // items_per_second: instances per second; its inverse is the overhead per instance.
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(campaign.instance_count));
  fs::remove_all(dir);
}
BENCHMARK(BM_CampaignOverheadPerInstance)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

// The campaign process's memory against the campaign's size (issue: no growth with campaign size):
// the resident set it gains by loading the spec (which makes, validates and drops every instance)
// and running every instance (with a runner that does no work, so the workers' own memory is not in
// it). Flat across 200, 2,000 and 20,000 instances when the campaign holds nothing per instance.
// 20,000 takes about 15 minutes (every instance is validated at load and forks a worker).
void BM_CampaignMemoryPerInstance(benchmark::State& state) {
  const int instances = static_cast<int>(state.range(0));
  const fs::path dir = make_scratch_spec(state, instances);
  if (dir.empty()) return;
  const NoWork runner;
  double expansion = 0, growth = 0;
  for (auto _ : state) {
    const double before = resident_bytes();
    const ferry::campaign::Campaign campaign = ferry::campaign::load_campaign(dir / "spec.yaml");
    expansion = resident_bytes() - before;
    ferry::campaign::ExecuteOptions options;
    options.output_dir = dir / "run";
    options.jobs = 2;
    options.quiet = true;
    ferry::campaign::run_local(campaign, options, runner);
    growth = resident_bytes() - before;
  }
  state.counters["expansion_growth_MB"] = expansion / 1e6;
  state.counters["peak_resident_MB"] = status_bytes("VmHWM:") / 1e6;  // of the whole process, expansion included
  state.counters["resident_growth_MB"] = growth / 1e6;
  state.counters["bytes_per_instance"] = growth / instances;
  fs::remove_all(dir);
}
BENCHMARK(BM_CampaignMemoryPerInstance)->Arg(200)->Arg(2000)->Arg(20000)->Iterations(1)->Unit(benchmark::kSecond)->UseRealTime();

}  // namespace
