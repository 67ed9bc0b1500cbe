#pragma once
// Outputs are never left half-written: content goes to a temporary file beside the target, which is
// renamed over the target only once it is complete.
#include <filesystem>
#include <string>

namespace ferry {

/// What an atomic write may replace. A single-file output replaces only a file Ferry wrote
/// (common/output_ownership.h). Inside a folder whose manifest makes it Ferry's (a campaign folder,
/// docs/campaigns.md), every file the folder's writer names is its own and is replaced.
enum class Replace { kOnlyFerryOutputs, kFileOfOwnedFolder };

/// Writes `content` to `path` atomically (temporary file in the same folder, then rename).
/// Throws InputError naming the path when the folder is missing or not writable, or when `path` is
/// a file `replace` does not allow to replace.
void write_file_atomically(const std::filesystem::path& path, const std::string& content,
                           Replace replace = Replace::kOnlyFerryOutputs);

/// The checks every atomic write makes before it writes anything: `path`'s folder exists, `path` is
/// not an input of this command (common/input_files.h), and `replace` allows replacing what is there.
/// For commands that write several outputs: checking them all first means a bad later one leaves no
/// earlier one behind.
void require_output_path(const std::filesystem::path& path, Replace replace = Replace::kOnlyFerryOutputs);

/// A temporary path beside `target` for writers that insist on a file name (OpenCV, Graphviz).
/// commit() renames it over the target; if the object dies uncommitted, the temporary is removed.
class AtomicOutputPath {
 public:
  explicit AtomicOutputPath(std::filesystem::path target, Replace replace = Replace::kOnlyFerryOutputs);
  ~AtomicOutputPath();
  AtomicOutputPath(const AtomicOutputPath&) = delete;
  AtomicOutputPath& operator=(const AtomicOutputPath&) = delete;

  /// Where the writer should write. Keeps the target's extension, so format detection still works.
  const std::filesystem::path& temporary() const { return temporary_; }
  const std::filesystem::path& target() const { return target_; }
  /// Renames the temporary over the target; throws InputError if the writer produced no file.
  void commit();

 private:
  std::filesystem::path target_;
  std::filesystem::path temporary_;
  bool committed_ = false;
};

}  // namespace ferry
