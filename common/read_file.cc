#include "common/read_file.h"

#include <array>
#include <fstream>
#include <system_error>

#include "common/errors.h"
#include "common/input_files.h"

namespace ferry {
namespace fs = std::filesystem;

namespace {
std::string too_large(std::uintmax_t max_bytes) {
  const std::string limit = max_bytes % kMiB == 0 ? std::to_string(max_bytes / kMiB) + " MiB" : std::to_string(max_bytes) + " bytes";
  return "is larger than " + limit + " (the limit for this input)";
}
}  // namespace

std::string input_file_problem(const fs::path& path, std::uintmax_t max_bytes) {
  std::error_code error;
  const fs::file_status status = fs::status(path, error);  // follows symbolic links
  if (status.type() == fs::file_type::not_found || status.type() == fs::file_type::none) return "file not found";
  if (status.type() == fs::file_type::directory) return "is a folder, expected a file";
  if (status.type() != fs::file_type::regular) return "is not a regular file (a device, FIFO or socket)";
  const std::uintmax_t size = fs::file_size(path, error);
  if (error) return "cannot read its size (" + error.message() + ")";
  if (size > max_bytes) return too_large(max_bytes);
  return "";
}

void require_input_file(const fs::path& path, const std::string& what, std::uintmax_t max_bytes) {
  const std::string problem = input_file_problem(path, max_bytes);
  require_input(problem.empty(), path.string() + ": " + problem + " (" + what + ")");
  note_input_file(path);  // no output of this command may land on it (common/input_files.h)
}

std::string read_input_file(const fs::path& path, const std::string& what, std::uintmax_t max_bytes) {
  require_input_file(path, what, max_bytes);
  std::ifstream stream(path, std::ios::binary);
  require_input(static_cast<bool>(stream), path.string() + ": cannot open for reading (" + what + ")");
  std::string content;
  std::error_code error;
  content.reserve(static_cast<std::size_t>(fs::file_size(path, error)));
  // Chunks up to the limit, not the size seen above: the file may grow or shrink meanwhile.
  std::array<char, 1 << 16> chunk;
  while (stream.read(chunk.data(), chunk.size()) || stream.gcount() > 0) {
    content.append(chunk.data(), static_cast<std::size_t>(stream.gcount()));
    require_input(content.size() <= max_bytes, path.string() + ": " + too_large(max_bytes) + " (" + what + ")");
  }
  require_input(!stream.bad(), path.string() + ": read error (" + what + ")");
  return content;
}

}  // namespace ferry
