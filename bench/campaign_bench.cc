// The campaign's own cost per instance: fork a worker, write the scenario file, collect the record,
// append it, remove the working folder — with a runner that does no work, so that what is measured
// is the overhead beyond the instance's own work (target: ≤ 50 ms; docs/campaigns.md).
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "campaign/execute.h"

namespace {
namespace fs = std::filesystem;

class NoWork : public ferry::campaign::InstanceRunner {
 public:
  ferry::campaign::InstanceResult run(const ferry::campaign::InstanceTask&) const override {
    ferry::campaign::InstanceResult r;
    r.status = "pass";
    return r;
  }
};

void BM_CampaignOverheadPerInstance(benchmark::State& state) {
  const fs::path dir = fs::temp_directory_path() / ("ferry_campaign_bench_" + std::to_string(::getpid()));
  // A folder of this run's own: one already there is somebody else's, and the removal at the end
  // must not reach it.
  if (!fs::create_directory(dir)) {
    state.SkipWithError(("the scratch folder " + dir.string() + " already exists").c_str());
    return;
  }
  std::ofstream(dir / "spec.yaml") << "name: bench\ngenerator:\n  layout: {shape: ring, regions: 3}\n  agents: {count: 1, model: "
                                   << FERRY_ASSETS_DIR << "/models/paper_agent.urdf, park: [-0.17, 0.0, 1.5707963267948966]}\n"
                                   << "  goals: permutation\nseeds: {from: 1, to: 20}\nkeep: summaries\n";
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
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(campaign.instances.size()));
  fs::remove_all(dir);
}
BENCHMARK(BM_CampaignOverheadPerInstance)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
