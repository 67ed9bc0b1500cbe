#include "common/input_files.h"

#include <algorithm>
#include <mutex>
#include <system_error>

#include "common/errors.h"

namespace ferry {
namespace fs = std::filesystem;

namespace {
std::mutex& registry_mutex() {
  static std::mutex mutex;
  return mutex;
}
std::vector<fs::path>& registry() {
  static std::vector<fs::path> files;
  return files;
}
}  // namespace

void note_input_file(const fs::path& path) {
  std::error_code error;
  const fs::path canonical = fs::canonical(path, error);
  if (error) return;
  std::lock_guard<std::mutex> lock(registry_mutex());
  std::vector<fs::path>& files = registry();
  if (std::find(files.begin(), files.end(), canonical) == files.end()) files.push_back(canonical);
}

std::vector<fs::path> input_files() {
  std::lock_guard<std::mutex> lock(registry_mutex());
  return registry();
}

void require_not_an_input(const fs::path& output) {
  std::error_code error;
  const fs::path canonical = fs::canonical(output, error);
  if (error) return;  // does not exist yet: it cannot be an input
  for (const fs::path& input : input_files()) {
    require_input(canonical != input, output.string() + ": is an input of this command; refusing to overwrite it (choose another -o)");
  }
}

bool path_is_within(const fs::path& inner, const fs::path& outer) {
  auto o = outer.begin(), i = inner.begin();
  for (; o != outer.end(); ++o, ++i) {
    if (i == inner.end() || *o != *i) return false;
  }
  return true;
}

}  // namespace ferry
