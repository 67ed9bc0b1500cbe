#include "common/atomic_file.h"

#include <atomic>
#include <fstream>
#include <sstream>
#include <system_error>
#include <unistd.h>

#include "common/errors.h"
#include "common/input_files.h"
#include "common/output_ownership.h"

namespace ferry {
namespace fs = std::filesystem;

namespace {
// A name unique within this process and across processes: pid plus a counter.
fs::path temporary_beside(const fs::path& target) {
  static std::atomic<unsigned> counter{0};
  const fs::path folder = target.has_parent_path() ? target.parent_path() : fs::path(".");
  const std::string stem = ".~" + target.stem().string() + "." + std::to_string(::getpid()) + "." +
                           std::to_string(counter++);
  return folder / (stem + target.extension().string());
}

void require_writable_folder(const fs::path& target) {
  const fs::path folder = target.has_parent_path() ? target.parent_path() : fs::path(".");
  std::error_code error;
  require_input(fs::is_directory(folder, error),
                target.string() + ": output folder '" + folder.string() + "' does not exist");
}
}  // namespace

void write_file_atomically(const fs::path& path, const std::string& content, Replace replace) {
  require_writable_folder(path);
  AtomicOutputPath output(path, replace);
  {
    std::ofstream stream(output.temporary(), std::ios::binary | std::ios::trunc);
    require_input(static_cast<bool>(stream), path.string() + ": cannot write (permission denied?)");
    stream.write(content.data(), static_cast<std::streamsize>(content.size()));
    stream.flush();
    require_input(static_cast<bool>(stream), path.string() + ": write failed (disk full?)");
  }
  output.commit();
}

void require_output_path(const fs::path& path, Replace replace) {
  require_writable_folder(path);
  require_not_an_input(path);
  if (replace == Replace::kOnlyFerryOutputs) require_replaceable(path);
}

AtomicOutputPath::AtomicOutputPath(fs::path target, Replace replace)
    : target_(std::move(target)), temporary_(temporary_beside(target_)) {
  require_output_path(target_, replace);
}

AtomicOutputPath::~AtomicOutputPath() {
  if (!committed_) {
    std::error_code ignored;
    fs::remove(temporary_, ignored);
  }
}

void AtomicOutputPath::commit() {
  std::error_code error;
  require_input(fs::exists(temporary_, error), target_.string() + ": the writer produced no output");
  fs::rename(temporary_, target_, error);
  require_input(!error, target_.string() + ": cannot replace file (" + error.message() + ")");
  committed_ = true;
}

}  // namespace ferry
