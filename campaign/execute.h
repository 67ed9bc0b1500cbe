#pragma once
// Running a campaign's instances: locally with -j N worker processes, a deterministic shard of them
// (--shard I/N), or handed out by MPI rank 0 (campaign/mpi.h). Whatever the way, each instance's
// record depends only on the spec: results are stored in any order and reported by instance.
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "campaign/folder.h"
#include "campaign/instance_runner.h"
#include "campaign/spec.h"

namespace ferry::campaign {

struct ExecuteOptions {
  std::filesystem::path output_dir;
  int jobs = 1;                       ///< worker processes at a time
  int shard_index = 1, shard_count = 1;  ///< run instances i with i mod N = I − 1
  bool quiet = false;                 ///< no progress display
  bool force = false;                 ///< write into a folder holding other files (kept)
  std::string ferry_version;          ///< recorded in campaign.json
};

/// Counts by status of this shard's instances, after the run.
struct CampaignCounts {
  int total = 0, skipped = 0, pass = 0, fail = 0, unsatisfiable = 0, invalid = 0, error = 0;
  bool all_passed() const { return pass == total; }
};

/// "I/N" of the options.
std::string shard_name(const ExecuteOptions& options);
/// How many instances shard I of N has (instances i with i mod N = I − 1).
int shard_size(const Campaign& campaign, int shard_index, int shard_count);

/// Runs what `folder` has not finished of this shard with `options.jobs` workers, then writes the
/// reports. Throws InputError on bad input (before any instance runs).
CampaignCounts run_local(const Campaign& campaign, const ExecuteOptions& options, const InstanceRunner& runner);

/// `ferry campaign merge`: combines shard folders of one spec into `options.output_dir` (a campaign
/// folder of shard 1/1, so that running the spec into it later fills in what is missing). Refuses
/// folders of different specs, a spec that changed since, and an instance found in two folders;
/// `missing` gets the ids no folder has.
CampaignCounts merge_folders(const std::vector<std::filesystem::path>& folders, const ExecuteOptions& options,
                             std::vector<std::string>& missing);

// The steps every way of running shares (local and MPI).

/// The instances of this shard that `folder` has not finished, in index order: the work of a run,
/// which skips what an earlier run of the same campaign recorded. A cursor over the indices, so
/// that nothing per instance is held.
class PendingInstances {
 public:
  PendingInstances(const CampaignFolder& folder, const Campaign& campaign, const ExecuteOptions& options);
  bool empty() const { return next_ >= campaign_.instance_count; }
  /// The next unfinished instance, made from the spec; requires !empty().
  Instance pop();
  int mine() const { return mine_; }        ///< instances of this shard
  int skipped() const { return skipped_; }  ///< of those, finished by an earlier run

 private:
  void skip_finished();
  const CampaignFolder& folder_;
  const Campaign& campaign_;
  int step_, next_, mine_, skipped_ = 0;
};
/// Writes the instance's scenario file, clears what an interrupted attempt left and returns the task.
InstanceTask prepare_instance(const CampaignFolder& folder, const Spec& spec, const Instance& instance);
/// Keeps, moves or removes the instance's working folder as the spec's `keep` says, then appends
/// the record (the runner's fields completed with the instance's) to the folder's results and
/// returns it.
InstanceResult record_instance(CampaignFolder& folder, const Spec& spec, const Instance& instance, InstanceResult result);
/// The reports of the folder (campaign.csv, campaign.json, summary.md, plots) and its counts.
CampaignCounts finish_campaign(CampaignFolder& folder, const Campaign& campaign, const ExecuteOptions& options);

/// Progress on a terminal (one updating line: done/total, counts, ETA) or plain lines otherwise.
class Progress {
 public:
  Progress(int total, int already_done, bool quiet);
  void instance_done(const InstanceResult& result);
  ~Progress();

 private:
  int total_, done_, started_with_, pass_ = 0, other_ = 0;
  bool quiet_, terminal_;
  double start_;
};

}  // namespace ferry::campaign
