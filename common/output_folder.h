#pragma once
// Output folders that cannot lose a user's data (docs/formats.md, "Output folders").
//
// A run is assembled in a staging folder beside its target and swapped into place only when
// complete; the folder carries a manifest (.ferry-run.json) naming the command, the scenario, the
// time and every file Ferry wrote into it. A target may be written only if it does not exist, is
// empty, or is a folder Ferry wrote itself; with `force`, also a folder holding other files, which
// are kept. Ferry removes only files its manifests list. A lock beside the target keeps a second
// process out, and what a killed process left beside the target is cleaned up by the next one.
#include <filesystem>
#include <string>
#include <vector>

namespace ferry {

/// What the manifest says of the run that wrote a folder.
struct OutputOwner {
  std::string command;   ///< e.g. "run"
  std::string scenario;  ///< the scenario file the run read
};

/// The manifest's file name inside every Ferry output folder.
inline constexpr const char* kOutputManifestName = ".ferry-run.json";

class OutputFolder {
 public:
  /// Claims `target`: checks that it may be written (throws InputError naming the reason, exit 2,
  /// and creates nothing otherwise), takes its lock, cleans up after dead runs into the same place,
  /// and creates the staging folder.
  OutputFolder(std::filesystem::path target, OutputOwner owner, bool force);
  /// Without commit(), the staging folder's files are removed and the target stays as it was.
  ~OutputFolder();
  OutputFolder(const OutputFolder&) = delete;
  OutputFolder& operator=(const OutputFolder&) = delete;

  /// Where to write the output file `name` (a plain file name); recorded in the manifest.
  std::filesystem::path file(const std::string& name);
  /// Puts the finished folder at the target in one atomic swap, then removes the files of the
  /// folder it replaced that Ferry had written; other files of that folder move into the new one.
  /// Anything that cannot be put back (a file of the user's whose name the new run uses) is kept in
  /// a folder ".NAME.kept-PID" beside the target, and a warning on stderr says so.
  void commit();

  const std::filesystem::path& target() const { return target_; }
  /// The names passed to file() whose files exist in the staging folder now, in the order first named.
  std::vector<std::string> written_files() const;

 private:
  void write_manifest(bool complete) const;

  std::filesystem::path target_, staging_;
  OutputOwner owner_;
  std::vector<std::string> files_;
  int lock_fd_ = -1;
  std::filesystem::path lock_path_;
  bool committed_ = false;
};

}  // namespace ferry
