#include "common/output_folder.h"

#include <fcntl.h>
#include <signal.h>
#include <stdio.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <iostream>
#include <optional>
#include <regex>
#include <set>
#include <system_error>

#include "common/atomic_file.h"
#include "common/errors.h"
#include "common/input_files.h"
#include "common/utc_time.h"

namespace ferry {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

// What a Ferry manifest says a folder holds; empty when the folder has no valid manifest.
struct Manifest {
  bool valid = false;
  bool complete = false;
  std::set<std::string> files;
};

Manifest read_manifest(const fs::path& folder) {
  Manifest manifest;
  std::ifstream stream(folder / kOutputManifestName, std::ios::binary);
  if (!stream) return manifest;
  const json content = json::parse(stream, nullptr, /*allow_exceptions=*/false);
  if (!content.is_object() || content.value("ferry_output_folder", 0) != 1 || !content.contains("files") ||
      !content["files"].is_array())
    return manifest;
  for (const json& name : content["files"]) {
    if (name.is_string()) manifest.files.insert(name.get<std::string>());
  }
  manifest.complete = content.value("complete", false);
  manifest.valid = true;
  return manifest;
}

// The temporaries of common/atomic_file.cc: ".~STEM.PID.N[.EXT]" (a writer killed mid-write leaves one).
bool is_ferry_temporary(const std::string& name) {
  static const std::regex pattern(R"(\.~.*\.[0-9]+\.[0-9]+(\.[^.]*)?)");
  return std::regex_match(name, pattern);
}

// The entries of `folder` that Ferry did not write, by its manifest (all of them without one). In a
// staging folder (created exclusively by a Ferry process) the temporaries of atomic writes are Ferry's
// even before its first manifest exists: a process killed while writing that manifest leaves one.
std::vector<std::string> foreign_entries(const fs::path& folder, const Manifest& manifest, bool staging = false) {
  std::vector<std::string> foreign;
  std::error_code error;
  for (const fs::directory_entry& entry : fs::directory_iterator(folder, error)) {
    const std::string name = entry.path().filename().string();
    const bool ours = (staging && is_ferry_temporary(name)) ||
                      (manifest.valid && (name == kOutputManifestName || manifest.files.count(name) || is_ferry_temporary(name)));
    if (!ours) foreign.push_back(name);
  }
  std::sort(foreign.begin(), foreign.end());
  return foreign;
}

std::string some_names(const std::vector<std::string>& names) {
  std::string text;
  for (std::size_t i = 0; i < names.size() && i < 5; ++i) text += (i ? ", " : "") + names[i];
  if (names.size() > 5) text += ", … (" + std::to_string(names.size()) + " in all)";
  return text;
}

bool process_alive(long pid) { return pid > 0 && (::kill(static_cast<pid_t>(pid), 0) == 0 || errno == EPERM); }

void warn(const std::string& message) { std::cerr << "ferry: warning: " << message << std::endl; }

// Removes what Ferry wrote into `folder` (by its manifest) and moves the other entries into
// `destination` where it has none of that name. An emptied folder is removed; one still holding
// files is renamed to `keep_as` so that nothing of the user's is lost, and the user is told.
void dissolve(const fs::path& folder, const std::optional<fs::path>& destination, const fs::path& keep_as, bool staging) {
  const Manifest manifest = read_manifest(folder);
  std::error_code error;
  std::vector<std::string> kept;
  for (const std::string& name : foreign_entries(folder, manifest, staging)) {
    if (destination && !fs::exists(fs::symlink_status(*destination / name, error))) {
      fs::rename(folder / name, *destination / name, error);
      if (!error) continue;
    }
    kept.push_back(name);
  }
  if (manifest.valid) {
    for (const std::string& name : manifest.files) fs::remove(folder / name, error);
    fs::remove(folder / kOutputManifestName, error);
  }
  if (manifest.valid || staging) {
    for (const fs::directory_entry& entry : fs::directory_iterator(folder, error)) {
      if (is_ferry_temporary(entry.path().filename().string())) fs::remove(entry.path(), error);
    }
  }
  if (kept.empty() && fs::remove(folder, error)) return;
  fs::rename(folder, keep_as, error);
  warn("kept " + some_names(kept) + " (files Ferry did not write, or whose names the new run uses) in " +
       (error ? folder : keep_as).string());
}

}  // namespace

OutputFolder::OutputFolder(fs::path target, OutputOwner owner, bool force) : owner_(std::move(owner)) {
  const std::string shown = target.string();
  target = fs::absolute(target).lexically_normal();
  if (target.filename().empty()) target = target.parent_path();  // "out/run/" names out/run
  require_input(target.has_parent_path() && target != target.root_path(), shown + ": cannot write a run into the root folder");
  target_ = target;
  const fs::path parent = target_.parent_path();
  const std::string name = target_.filename().string();

  std::error_code error;
  const fs::path here = fs::canonical(fs::current_path(), error);
  // Checks that do not depend on other Ferry processes; they are repeated under the lock below.
  auto check_target = [&]() {
    const fs::file_status status = fs::symlink_status(target_, error);
    if (!fs::exists(status)) return;
    require_input(!fs::is_symlink(status),
                  shown + ": is a symbolic link; give the folder it points to (" + fs::read_symlink(target_, error).string() + ")");
    require_input(fs::is_directory(status),
                  shown + ": exists and is not a folder; Ferry writes a run only into a new folder, an empty one or one it wrote (nothing was changed)");
    const fs::path real = fs::canonical(target_, error);
    require_input(!path_is_within(here, real), shown + ": is the current folder or one above it; choose a folder of its own for the run");
    for (const fs::path& input : input_files()) {
      require_input(!path_is_within(input, real), shown + ": holds " + input.string() +
                                                 ", an input of this run; choose a folder of its own for the run");
    }
    const std::vector<std::string> foreign = foreign_entries(target_, read_manifest(target_));
    require_input(force || foreign.empty(),
                  shown + ": holds files Ferry did not write (" + some_names(foreign) +
                      "); choose a new or empty folder, or add --force to write the run there and keep those files");
  };
  check_target();

  fs::create_directories(parent, error);
  require_input(fs::is_directory(parent, error), shown + ": cannot create the output folder's parent '" + parent.string() + "'");
  require_input(::access(parent.c_str(), W_OK) == 0, shown + ": the folder '" + parent.string() + "' is not writable");

  // The lock: a file beside the target, held with flock for the life of this object. After locking,
  // the path must still name the locked file (a finishing process unlinks it).
  lock_path_ = parent / ("." + name + ".lock");
  for (int attempt = 0; attempt < 100 && lock_fd_ < 0; ++attempt) {
    const int fd = ::open(lock_path_.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    require_input(fd >= 0, shown + ": cannot write into the folder '" + parent.string() + "' (" + std::strerror(errno) + ")");
    if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
      char pid[32] = {0};
      const ssize_t got = ::pread(fd, pid, sizeof pid - 1, 0);
      ::close(fd);
      throw InputError(shown + ": another ferry process" + (got > 0 ? " (pid " + std::string(pid, static_cast<std::size_t>(got)) + ")" : "") +
                       " is writing this folder; wait until it has finished or choose another folder");
    }
    struct stat locked {}, named {};
    if (::fstat(fd, &locked) == 0 && ::stat(lock_path_.c_str(), &named) == 0 && locked.st_ino == named.st_ino &&
        locked.st_dev == named.st_dev) {
      lock_fd_ = fd;
    } else {
      ::close(fd);
    }
  }
  require_input(lock_fd_ >= 0, shown + ": could not take the lock " + lock_path_.string());
  const std::string pid = std::to_string(::getpid());
  if (::ftruncate(lock_fd_, 0) == 0) (void)!::pwrite(lock_fd_, pid.data(), pid.size(), 0);

  try {
    check_target();
    // What dead runs into this place left: staging folders (".NAME.partial-PID") and folders swapped
    // out but not yet dissolved (".NAME.replaced-PID"). A complete one is put back if the target is gone.
    static const std::regex leftover("\\.(.*)\\.(partial|replaced)-([0-9]{1,9})");
    for (const fs::directory_entry& entry : fs::directory_iterator(parent, error)) {
      std::smatch match;
      const std::string entry_name = entry.path().filename().string();
      if (!std::regex_match(entry_name, match, leftover) || match[1] != name || !entry.is_directory()) continue;
      const long owner_pid = std::stol(match[3]);
      if (owner_pid != ::getpid() && process_alive(owner_pid)) continue;
      std::error_code ignored;
      if (!fs::exists(fs::symlink_status(target_, ignored)) && read_manifest(entry.path()).complete) {
        fs::rename(entry.path(), target_, ignored);
        if (!ignored) continue;
      }
      const bool target_is_folder = fs::is_directory(fs::symlink_status(target_, ignored));
      dissolve(entry.path(), target_is_folder ? std::optional<fs::path>(target_) : std::nullopt,
               parent / ("." + name + ".kept-" + match[3].str()), /*staging=*/match[2] == "partial");
    }
    staging_ = parent / ("." + name + ".partial-" + pid);
    require_input(fs::create_directory(staging_, error) && !error,
                  shown + ": cannot create the staging folder " + staging_.string() + (error ? " (" + error.message() + ")" : ""));
    write_manifest(false);
  } catch (...) {
    ::unlink(lock_path_.c_str());
    ::close(lock_fd_);
    throw;
  }
}

OutputFolder::~OutputFolder() {
  if (!committed_ && !staging_.empty()) {
    std::error_code ignored;
    for (const std::string& name : files_) fs::remove(staging_ / name, ignored);
    for (const fs::directory_entry& entry : fs::directory_iterator(staging_, ignored)) {
      if (is_ferry_temporary(entry.path().filename().string())) fs::remove(entry.path(), ignored);
    }
    fs::remove(staging_ / kOutputManifestName, ignored);
    fs::remove(staging_, ignored);  // only if empty: anything else in it was not ours
  }
  ::unlink(lock_path_.c_str());
  ::close(lock_fd_);
}

fs::path OutputFolder::file(const std::string& name) {
  // An output name is a plain file name of Ferry's choosing, never the manifest's.
  FERRY_CHECK(!name.empty() && name != "." && name != ".." && name.find('/') == std::string::npos && name != kOutputManifestName);
  if (std::find(files_.begin(), files_.end(), name) == files_.end()) {
    files_.push_back(name);
    write_manifest(false);
  }
  return staging_ / name;
}

std::vector<std::string> OutputFolder::written_files() const {
  std::vector<std::string> written;
  std::error_code error;
  for (const std::string& name : files_) {
    if (fs::exists(staging_ / name, error)) written.push_back(name);
  }
  return written;
}

void OutputFolder::write_manifest(bool complete) const {
  const json manifest = {{"ferry_output_folder", 1},
                         {"command", owner_.command},
                         {"scenario", owner_.scenario},
                         {"created_utc", utc_now()},
                         {"pid", ::getpid()},
                         {"complete", complete},
                         {"files", files_}};
  write_file_atomically(staging_ / kOutputManifestName, manifest.dump(2) + "\n", Replace::kFileOfOwnedFolder);
}

void OutputFolder::commit() {
  FERRY_CHECK(!committed_);
  write_manifest(true);
  const fs::path parent = target_.parent_path();
  const std::string name = target_.filename().string();
  const std::string pid = std::to_string(::getpid());
  std::error_code error;
  if (!fs::exists(fs::symlink_status(target_, error))) {
    fs::rename(staging_, target_, error);
    require_input(!error, target_.string() + ": cannot move the finished run into place (" + error.message() + ")");
    committed_ = true;
    return;
  }
  // One atomic swap: at every instant the target is either the old folder or the new one, whole.
  fs::path old_folder = staging_;
  if (::renameat2(AT_FDCWD, staging_.c_str(), AT_FDCWD, target_.c_str(), RENAME_EXCHANGE) != 0) {
    // File systems without RENAME_EXCHANGE: two renames; a kill in between leaves both folders
    // complete beside the target, and the next run into the same place puts the old one back.
    require_input(errno == EINVAL || errno == ENOSYS || errno == EOPNOTSUPP,
                  target_.string() + ": cannot move the finished run into place (" + std::strerror(errno) + ")");
    old_folder = parent / ("." + name + ".replaced-" + pid);
    fs::rename(target_, old_folder, error);
    require_input(!error, target_.string() + ": cannot move the previous folder aside (" + error.message() + ")");
    fs::rename(staging_, target_, error);
    if (error) fs::rename(old_folder, target_, error);
    require_input(!error, target_.string() + ": cannot move the finished run into place");
  }
  committed_ = true;
  dissolve(old_folder, target_, parent / ("." + name + ".kept-" + pid), /*staging=*/false);
}

}  // namespace ferry
