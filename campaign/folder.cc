#include "campaign/folder.h"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <set>

#include "campaign/results.h"
#include "common/atomic_file.h"
#include "common/errors.h"
#include "common/input_files.h"
#include "common/utc_time.h"
#include "common/output_folder.h"

namespace ferry::campaign {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

// Everything a campaign may write at the top of its folder (files, then folders).
const std::set<std::string> kFiles = {kOutputManifestName, kResultsName, "campaign.csv", "campaign.json", "summary.md",
                                      "success_rate.png", "clearance_histogram.png", "wall_time_vs_ts.png"};
const std::set<std::string> kFolders = {"scenarios", "work", "instances", "failures"};

json read_json_file(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return json();
  return json::parse(in, nullptr, /*allow_exceptions=*/false);
}

// The result lines of `path`: complete lines only. A last line without its newline is what a
// process killed mid-append leaves; `complete_bytes` gets the length up to the last newline.
std::vector<InstanceResult> read_results(const fs::path& path, std::uintmax_t& complete_bytes) {
  std::vector<InstanceResult> results;
  complete_bytes = 0;
  std::ifstream in(path, std::ios::binary);
  int number = 0;
  // Line by line, so that reading back a large campaign's records holds no copy of the file.
  for (std::string line; std::getline(in, line) && !in.eof();) {
    results.push_back(parse_result_line(line, path.string() + ":" + std::to_string(++number)));
    complete_bytes += line.size() + 1;
  }
  return results;
}

}  // namespace

CampaignFolder::CampaignFolder(fs::path target, const Campaign& campaign, const std::string& shard, bool force)
    : spec_path_(campaign.spec.source.string()), name_(campaign.spec.name), fingerprint_(campaign.fingerprint), shard_(shard),
      instances_(campaign.instance_count), finished_(static_cast<std::size_t>(campaign.instance_count), false) {
  const std::string shown = target.string();
  target = fs::absolute(target).lexically_normal();
  if (target.filename().empty()) target = target.parent_path();
  require_input(target.has_parent_path() && target != target.root_path(), shown + ": cannot write a campaign into the root folder");
  root_ = target;
  std::error_code error;
  const fs::file_status status = fs::symlink_status(root_, error);
  const bool exists = fs::exists(status);
  require_input(!fs::is_symlink(status), shown + ": is a symbolic link; give the folder it points to");
  require_input(!exists || fs::is_directory(status), shown + ": exists and is not a folder (nothing was changed)");
  if (exists) {
    const fs::path real = fs::canonical(root_, error);
    require_input(!path_is_within(fs::canonical(fs::current_path(), error), real),
                  shown + ": is the current folder or one above it; choose a folder of its own for the campaign");
    for (const fs::path& input : input_files())
      require_input(!path_is_within(input, real), shown + ": holds " + input.string() + ", an input of this campaign; choose a folder of its own");
  }
  const fs::path parent = root_.parent_path();
  fs::create_directories(parent, error);
  require_input(fs::is_directory(parent, error) && ::access(parent.c_str(), W_OK) == 0, shown + ": cannot write into the folder '" + parent.string() + "'");

  // The lock beside the folder, the same one `ferry run -o` takes (common/output_folder.h).
  // A finishing writer unlinks the lock file, so a lock taken on a file no longer at that path
  // excludes nobody: it is retaken until the path names the locked file.
  lock_path_ = parent / ("." + root_.filename().string() + ".lock");
  for (int attempt = 0; attempt < 100 && lock_fd_ < 0; ++attempt) {
    const int fd = ::open(lock_path_.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    require_input(fd >= 0, shown + ": cannot create the lock " + lock_path_.string() + " (" + std::strerror(errno) + ")");
    if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
      ::close(fd);
      throw InputError(shown + ": another ferry process is writing this folder; wait until it has finished or choose another folder");
    }
    struct stat held {}, named {};
    const bool same = ::fstat(fd, &held) == 0 && ::stat(lock_path_.c_str(), &named) == 0 && held.st_ino == named.st_ino && held.st_dev == named.st_dev;
    if (same) lock_fd_ = fd;
    else ::close(fd);
  }
  require_input(lock_fd_ >= 0, shown + ": could not take the lock " + lock_path_.string());
  try {
    if (exists) {
      const json manifest = read_json_file(root_ / kOutputManifestName);
      if (manifest.is_object() && manifest.value("ferry_output_folder", 0) == 1) {
        const std::string command = manifest.value("command", "");
        require_input(command == "campaign", shown + ": holds the output of `ferry " + command + "`; choose another folder for the campaign");
        require_input(manifest.value("fingerprint", "") == fingerprint_ && manifest.value("shard", "") == shard_,
                      shown + ": holds campaign '" + manifest.value("campaign", "") + "' (shard " + manifest.value("shard", "") +
                          ") of another spec or shard (fingerprint " + manifest.value("fingerprint", "") + ", this one " + fingerprint_ +
                          "); choose another folder");
      } else {
        std::vector<std::string> foreign, clashing;
        for (const fs::directory_entry& entry : fs::directory_iterator(root_, error)) {
          const std::string name = entry.path().filename().string();
          foreign.push_back(name);
          if (kFiles.count(name) || kFolders.count(name)) clashing.push_back(name);
        }
        std::sort(foreign.begin(), foreign.end());
        require_input(foreign.empty() || force, shown + ": holds files Ferry did not write (" + foreign.front() +
                                                    (foreign.size() > 1 ? ", …" : "") + "); choose a new or empty folder, or add --force to keep them there");
        require_input(clashing.empty(), shown + ": holds '" + (clashing.empty() ? "" : clashing.front()) +
                                            "', a name the campaign writes; Ferry never replaces a file it did not write");
      }
    }
    fs::create_directories(root_, error);
    for (const std::string& folder : kFolders) fs::create_directories(root_ / folder, error);
    require_input(!error, shown + ": cannot create the campaign folder (" + error.message() + ")");

    std::uintmax_t complete_bytes = 0;
    const fs::path results = root_ / kResultsName;
    for (const InstanceResult& r : read_results(results, complete_bytes)) {
      require_input(r.index >= 0 && r.index < instances_ && campaign.instance_id(r.index) == r.id,
                    results.string() + ": instance " + r.id + " is not one of this campaign's");
      if (!finished_[static_cast<std::size_t>(r.index)]) ++finished_count_;
      finished_[static_cast<std::size_t>(r.index)] = true;
    }
    if (fs::exists(results, error) && fs::file_size(results, error) != complete_bytes) fs::resize_file(results, complete_bytes, error);
    results_fd_ = ::open(results.c_str(), O_WRONLY | O_APPEND | O_CREAT | O_CLOEXEC, 0644);
    require_input(results_fd_ >= 0, results.string() + ": cannot open for appending (" + std::strerror(errno) + ")");
    write_manifest(false);
  } catch (...) {
    if (results_fd_ >= 0) ::close(results_fd_);
    ::unlink(lock_path_.c_str());
    ::close(lock_fd_);
    throw;
  }
}

CampaignFolder::~CampaignFolder() {
  ::close(results_fd_);
  ::unlink(lock_path_.c_str());
  ::close(lock_fd_);
}

void CampaignFolder::append(const InstanceResult& result) {
  const std::string line = result_line(result) + "\n";
  // One write of the whole line: a kill leaves it whole or (rarely, on a full disk) cut short, and a
  // cut line is dropped when the folder is next claimed.
  const ssize_t written = ::write(results_fd_, line.data(), line.size());
  require_input(written == static_cast<ssize_t>(line.size()), (root_ / kResultsName).string() + ": cannot append (" + std::strerror(errno) + ")");
  ::fdatasync(results_fd_);
  if (!finished_[static_cast<std::size_t>(result.index)]) ++finished_count_;
  finished_[static_cast<std::size_t>(result.index)] = true;
}

std::vector<InstanceResult> CampaignFolder::results() const {
  std::uintmax_t complete_bytes = 0;
  return read_results(root_ / kResultsName, complete_bytes);
}

void CampaignFolder::set_complete(bool complete) { write_manifest(complete); }

fs::path CampaignFolder::scenario_file(const Instance& instance) const { return root_ / "scenarios" / (instance.id + ".yaml"); }
fs::path CampaignFolder::work_dir(const Instance& instance) const { return root_ / "work" / instance.id; }
fs::path CampaignFolder::kept_dir(const Instance& instance, bool failed) const {
  return root_ / (failed ? "failures" : "instances") / instance.id;
}

void CampaignFolder::write_manifest(bool complete) const {
  std::vector<std::string> files(kFiles.begin(), kFiles.end());
  files.erase(std::remove(files.begin(), files.end(), std::string(kOutputManifestName)), files.end());
  const json manifest = {{"ferry_output_folder", 1}, {"command", "campaign"},   {"scenario", spec_path_},
                         {"campaign", name_},        {"fingerprint", fingerprint_}, {"shard", shard_},
                         {"instances", instances_},  {"created_utc", utc_now()}, {"pid", ::getpid()},
                         {"complete", complete},     {"files", files},          {"folders", kFolders}};
  write_file_atomically(root_ / kOutputManifestName, manifest.dump(2) + "\n", Replace::kFileOfOwnedFolder);
}

CampaignFolderInfo read_campaign_folder(const fs::path& folder) {
  const json manifest = read_json_file(folder / kOutputManifestName);
  require_input(manifest.is_object() && manifest.value("command", "") == "campaign",
                folder.string() + ": is not a campaign folder (no " + kOutputManifestName + " of `ferry campaign`)");
  CampaignFolderInfo info;
  info.spec = manifest.value("scenario", "");
  info.name = manifest.value("campaign", "");
  info.fingerprint = manifest.value("fingerprint", "");
  info.shard = manifest.value("shard", "");
  info.instances = manifest.value("instances", 0);
  info.complete = manifest.value("complete", false);
  std::uintmax_t complete_bytes = 0;
  info.results = read_results(folder / kResultsName, complete_bytes);
  return info;
}

void remove_instance_folder(const fs::path& folder) {
  std::error_code ignored;
  const fs::path run = folder / "run";
  const json manifest = read_json_file(run / kOutputManifestName);
  if (manifest.is_object() && manifest.value("ferry_output_folder", 0) == 1 && manifest.contains("files") && manifest["files"].is_array()) {
    for (const json& name : manifest["files"])
      // Plain file names only: never a path, and never "." or ".." (which would name a folder).
      if (name.is_string() && name.get<std::string>().find('/') == std::string::npos && name.get<std::string>() != "." &&
          name.get<std::string>() != "..")
        fs::remove(run / name.get<std::string>(), ignored);
    fs::remove(run / kOutputManifestName, ignored);
  }
  fs::remove(run, ignored);  // only when empty
  for (const char* name : {"worker.log", "scenario.yaml", "repro.txt"}) fs::remove(folder / name, ignored);
  fs::remove(folder, ignored);
}

}  // namespace ferry::campaign
