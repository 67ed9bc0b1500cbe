#include "campaign/mpi.h"

#include <mpi.h>

#include <map>
#include <exception>
#include <iostream>

#include "campaign/results.h"
#include "campaign/worker.h"
#include "common/errors.h"

namespace ferry::campaign {
namespace {

// Messages: a worker sends kReady (empty) or kResult (index, then the result line); rank 0 answers
// with kTask (an instance index) or kStop.
enum Tag : int { kReady = 1, kResult = 2, kTask = 3, kStop = 4 };

void send_text(const std::string& text, int to, int tag) {
  MPI_Send(text.data(), static_cast<int>(text.size()), MPI_CHAR, to, tag, MPI_COMM_WORLD);
}

std::string receive_text(int from, int tag, MPI_Status& status) {
  MPI_Probe(from, tag, MPI_COMM_WORLD, &status);
  int size = 0;
  MPI_Get_count(&status, MPI_CHAR, &size);
  std::string text(static_cast<std::size_t>(size), '\0');
  MPI_Recv(text.data(), size, MPI_CHAR, status.MPI_SOURCE, status.MPI_TAG, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
  return text;
}

// Rank 0: claims the folder, answers every request with the next unfinished instance, records
// each result as it arrives, and stops each worker when nothing is left.
CampaignCounts coordinate(const Campaign& campaign, const ExecuteOptions& options, int ranks) {
  CampaignFolder folder(options.output_dir, campaign, shard_name(options), options.force);
  PendingInstances pending(folder, campaign, options);
  {
    Progress progress(pending.mine(), pending.skipped(), options.quiet);
    std::map<int, Instance> handed_out;  // by index: at most one per worker rank
    int working = ranks - 1;
    while (working > 0) {
      MPI_Status status;
      MPI_Probe(MPI_ANY_SOURCE, MPI_ANY_TAG, MPI_COMM_WORLD, &status);
      const int from = status.MPI_SOURCE;
      const std::string message = receive_text(from, status.MPI_TAG, status);
      if (status.MPI_TAG == kResult) {
        const std::size_t space = message.find(' ');
        const int index = std::stoi(message.substr(0, space));
        const auto it = handed_out.find(index);
        require_input(it != handed_out.end(), "rank " + std::to_string(from) + ": sent a result for instance " + std::to_string(index) + ", which it was not given");
        progress.instance_done(record_instance(folder, campaign.spec, it->second, parse_result_line(message.substr(space + 1), "rank " + std::to_string(from))));
        handed_out.erase(it);
      }
      if (pending.empty()) {
        send_text("", from, kStop);
        --working;
        continue;
      }
      Instance next = pending.pop();
      prepare_instance(folder, campaign.spec, next);
      send_text(std::to_string(next.index), from, kTask);
      handed_out.emplace(next.index, std::move(next));
    }
  }
  ExecuteOptions reported = options;
  reported.jobs = ranks - 1;
  CampaignCounts counts = finish_campaign(folder, campaign, reported);
  counts.skipped = pending.skipped();
  return counts;
}

// Ranks 1 … P−1: ask, run the instance in a worker process, send the result, ask again.
void work(const Campaign& campaign, const InstanceRunner& runner, const ExecuteOptions& options) {
  const std::filesystem::path root = std::filesystem::absolute(options.output_dir).lexically_normal();
  WorkerPool pool(runner, campaign.spec.limits);
  send_text("", 0, kReady);
  for (;;) {
    MPI_Status status;
    MPI_Probe(0, MPI_ANY_TAG, MPI_COMM_WORLD, &status);
    const std::string message = receive_text(0, status.MPI_TAG, status);
    if (status.MPI_TAG == kStop) return;
    const int index = std::stoi(message);
    const std::string id = campaign.instance_id(index);
    // The same paths as CampaignFolder's (scenarios/ID.yaml, work/ID), which rank 0 prepared.
    const std::filesystem::path work_dir = root / "work" / id;
    const InstanceTask task{root / "scenarios" / (id + ".yaml"), work_dir / "run", campaign.spec.cycles, campaign.spec.figures};
    pool.start(index, task, work_dir / "worker.log");
    const InstanceResult result = pool.wait_one().second;
    send_text(std::to_string(index) + " " + result_line(result), 0, kResult);
  }
}

}  // namespace

bool run_mpi(const Campaign& campaign, const ExecuteOptions& options, const InstanceRunner& runner, CampaignCounts& counts) {
  MPI_Init(nullptr, nullptr);
  int rank = 0, ranks = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &ranks);
  if (ranks == 1) {
    MPI_Finalize();
    ExecuteOptions single = options;
    single.jobs = 1;
    counts = run_local(campaign, single, runner);
    return true;
  }
  try {
    if (rank == 0) counts = coordinate(campaign, options, ranks);
    else work(campaign, runner, options);
  } catch (const std::exception& error) {
    // A bad folder on rank 0 (exit 2 on its own) must not leave the other ranks waiting forever.
    std::cerr << "ferry: error: " << error.what() << std::endl;
    MPI_Abort(MPI_COMM_WORLD, dynamic_cast<const InputError*>(&error) ? 2 : 3);
  }
  MPI_Finalize();
  return rank == 0;
}

}  // namespace ferry::campaign
