// `ferry campaign SPEC [-o DIR] [-j N] [--shard I/N] [--mpi]` and `ferry campaign merge DIR... -o OUT`:
// many instances of one experiment, each run through the whole loop in a worker process of its own,
// with statistics (docs/campaigns.md).
#include <CLI/CLI.hpp>
#include <unistd.h>

#include <iostream>
#include <regex>

#include "apps/campaign_runner.h"
#include "apps/command_registry.h"
#include "apps/full_program.h"
#include "apps/option_checks.h"
#include "campaign/execute.h"
#include "campaign/spec.h"
#include "common/errors.h"
#ifdef FERRY_WITH_MPI
#include "campaign/mpi.h"
#endif

#ifndef FERRY_VERSION
#define FERRY_VERSION "unknown"
#endif

namespace ferry::app {
namespace {

void parse_shard(const std::string& text, campaign::ExecuteOptions& options) {
  static const std::regex pattern("([0-9]{1,6})/([0-9]{1,6})");
  std::smatch match;
  require_input(std::regex_match(text, match, pattern), "--shard: must be I/N, e.g. 3/10 (got '" + text + "')");
  options.shard_index = std::stoi(match[1]);
  options.shard_count = std::stoi(match[2]);
  require_input(options.shard_count >= 1 && options.shard_index >= 1 && options.shard_index <= options.shard_count,
                "--shard: I must be from 1 to N (got '" + text + "')");
}

ExitCode report(const campaign::CampaignCounts& counts, const std::string& folder, bool quiet) {
  if (!quiet)
    std::cout << "campaign: " << counts.total << " instances (" << counts.skipped << " already done): " << counts.pass << " pass, "
              << counts.fail << " fail, " << counts.unsatisfiable << " unsatisfiable, " << counts.invalid << " invalid, " << counts.error
              << " error\n  summary: " << folder << "/summary.md" << std::endl;
  return counts.all_passed() ? kSuccess : kCheckFailed;
}

const CommandRegistration registration{
    full_program_command("campaign"),
    [](CLI::App& command) -> std::function<int()> {
      auto spec = std::make_shared<std::string>();
      auto output = std::make_shared<std::string>();
      auto shard = std::make_shared<std::string>("1/1");
      auto options = std::make_shared<campaign::ExecuteOptions>();
      auto mpi = std::make_shared<bool>(false);
      auto folders = std::make_shared<std::vector<std::string>>();
      options->jobs = std::max(1, static_cast<int>(::sysconf(_SC_NPROCESSORS_ONLN)));
      command.add_option("SPEC", *spec, "campaign spec YAML (docs/campaigns.md)");
      command.add_option("-o,--output", *output, "campaign folder (default out/<campaign name>); rerunning into it resumes");
      command.add_option("-j,--jobs", options->jobs, "worker processes at a time (default: all cores, from 1 to 1024)")
          ->check(finite_number(1, Bound::kIncluded, 1024));
      command.add_option("--shard", *shard, "run only shard I of N (instances i with i mod N = I - 1), e.g. 3/10");
      command.add_flag("--mpi", *mpi, "under mpirun: rank 0 hands out instances to the other ranks and writes the folder");
      command.add_flag("--quiet", options->quiet, "no progress display");
      command.add_flag("--force", options->force, "also write into a folder holding other files; they are kept");
      CLI::App* merge = command.add_subcommand("merge", "Combine shard folders of one spec into one campaign folder");
      merge->add_option("FOLDER", *folders, "shard folders")->required();
      merge->add_option("-o,--output", *output, "the merged campaign folder")->required();
      merge->add_flag("--force", options->force, "also write into a folder holding other files; they are kept");
      command.footer(
          "Expands SPEC (a base scenario or a generator, parameter sweeps, seeds) into instances, writes each as\n"
          "a complete scenario (DIR/scenarios/ID.yaml, runnable alone with `ferry run`), and runs each through\n"
          "plan, simulation and strict verification in a worker process of its own, -j at a time, under the\n"
          "spec's time and memory limits. Results are appended to DIR/results.jsonl as instances finish;\n"
          "running the same command again skips finished instances. At the end: campaign.csv, campaign.json,\n"
          "summary.md (success rates with Wilson 95 % intervals, quantiles, plots) and failures/ID/ with the\n"
          "command that reproduces each failing instance.\n"
          "Exit status: 0 every instance passed, 1 some did not, 2 bad input (nothing is written).");
      return [=]() -> int {
        options->ferry_version = FERRY_VERSION;
        if (merge->parsed()) {
          options->output_dir = *output;
          std::vector<std::filesystem::path> paths(folders->begin(), folders->end());
          std::vector<std::string> missing;
          const campaign::CampaignCounts counts = campaign::merge_folders(paths, *options, missing);
          if (!missing.empty()) {
            std::cout << "merge: " << missing.size() << " instances missing:";
            for (std::size_t i = 0; i < missing.size() && i < 20; ++i) std::cout << " " << missing[i];
            std::cout << (missing.size() > 20 ? " …" : "") << std::endl;
          }
          return report(counts, *output, false) == kSuccess && missing.empty() ? kSuccess : kCheckFailed;
        }
        require_input(!spec->empty(), "campaign: give a campaign spec (or `ferry campaign merge FOLDER... -o OUT`)");
        parse_shard(*shard, *options);
        const campaign::Campaign loaded = campaign::load_campaign(*spec);
        options->output_dir = output->empty() ? std::filesystem::path("out") / loaded.spec.name : std::filesystem::path(*output);
        const RunPipelineInstanceRunner runner;
        if (*mpi) {
#ifdef FERRY_WITH_MPI
          campaign::CampaignCounts counts;
          if (!campaign::run_mpi(loaded, *options, runner, counts)) return kSuccess;  // a worker rank
          return report(counts, options->output_dir.string(), options->quiet);
#else
          throw InputError("--mpi: this build of Ferry has no MPI (CMake found no MPI; install openmpi-bin and libopenmpi-dev and rebuild)");
#endif
        }
        return report(campaign::run_local(loaded, *options, runner), options->output_dir.string(), options->quiet);
      };
    }};

}  // namespace
}  // namespace ferry::app
