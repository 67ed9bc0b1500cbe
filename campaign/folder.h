#pragma once
// The campaign folder (docs/campaigns.md, "The campaign folder"). Unlike a `ferry run` folder, which
// appears whole in one swap (common/output_folder.h), a campaign folder grows instance by instance
// and is resumed: results.jsonl is the store, one line appended atomically per finished instance,
// and a rerun of the same spec and shard skips what it lists. The manifest (.ferry-run.json, the
// same file name and format as a run's, command "campaign") names the spec's fingerprint and shard,
// so that a folder is never resumed with another spec; Ferry removes only what it wrote.
#include <filesystem>
#include <string>
#include <vector>

#include "campaign/instance_runner.h"
#include "campaign/spec.h"

namespace ferry::campaign {

/// The top-level names a campaign writes into its folder.
inline constexpr const char* kResultsName = "results.jsonl";

class CampaignFolder {
 public:
  /// Claims `target` for `campaign`'s shard `shard` ("I/N"): a new or empty folder, or one this
  /// spec and shard wrote before (resumed); with `force`, also a folder of other files whose names
  /// the campaign does not use (they are kept). Throws InputError (exit 2, nothing changed) otherwise,
  /// and when another process is writing the folder.
  CampaignFolder(std::filesystem::path target, const Campaign& campaign, const std::string& shard, bool force);
  ~CampaignFolder();
  CampaignFolder(const CampaignFolder&) = delete;
  CampaignFolder& operator=(const CampaignFolder&) = delete;

  const std::filesystem::path& root() const { return root_; }
  /// Whether results.jsonl lists instance `index` (read when the folder was claimed, or appended
  /// since). The records themselves stay on disk: results() reads them back.
  bool finished(int index) const { return finished_[static_cast<std::size_t>(index)]; }
  int finished_count() const { return finished_count_; }
  /// Appends one result line in one write and syncs it.
  void append(const InstanceResult& result);
  /// The records of results.jsonl, in file order.
  std::vector<InstanceResult> results() const;
  /// Records the folder as complete (every instance of the shard finished) or not.
  void set_complete(bool complete);

  std::filesystem::path scenario_file(const Instance& instance) const;  ///< scenarios/ID.yaml
  std::filesystem::path work_dir(const Instance& instance) const;       ///< work/ID
  /// Where a finished instance's folder is kept: failures/ID, or instances/ID for a pass.
  std::filesystem::path kept_dir(const Instance& instance, bool failed) const;

 private:
  void write_manifest(bool complete) const;

  std::filesystem::path root_;
  std::string spec_path_, name_, fingerprint_, shard_;
  int instances_ = 0;
  std::vector<bool> finished_;  // by instance index: one bit per instance, the campaign's only per-instance state
  int finished_count_ = 0;
  int lock_fd_ = -1, results_fd_ = -1;
  std::filesystem::path lock_path_;
};

/// A folder a campaign wrote and what its manifest says (for `ferry campaign merge`).
struct CampaignFolderInfo {
  std::string spec, name, fingerprint, shard;
  int instances = 0;
  bool complete = false;
  std::vector<InstanceResult> results;  ///< results.jsonl in file order
};
/// Reads a campaign folder without claiming it; throws InputError naming the folder when it is not one.
CampaignFolderInfo read_campaign_folder(const std::filesystem::path& folder);

/// Removes a finished instance's working folder, only the files Ferry wrote there (the run folder's
/// manifest lists its files); anything else is left where it is.
void remove_instance_folder(const std::filesystem::path& folder);

}  // namespace ferry::campaign
