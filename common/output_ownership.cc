#include "common/output_ownership.h"

#include <algorithm>
#include <cctype>
#include <fstream>
#include <nlohmann/json.hpp>
#include <system_error>

#include "common/errors.h"
#include "common/read_file.h"

namespace ferry {
namespace fs = std::filesystem;

namespace {
// Far enough for a video's index at the front (1 MiB holds the tags of hours of frames).
constexpr std::uintmax_t kHeadBytes = kMiB;
constexpr std::uintmax_t kTailBytes = kMiB;

std::string bytes_at(std::ifstream& in, std::uintmax_t offset, std::uintmax_t count) {
  std::string bytes(count, '\0');
  in.seekg(static_cast<std::streamoff>(offset));
  in.read(bytes.data(), static_cast<std::streamsize>(count));
  bytes.resize(static_cast<std::size_t>(std::max<std::streamsize>(in.gcount(), 0)));
  in.clear();
  return bytes;
}

bool ferry_json(const fs::path& path, std::uintmax_t size) {
  // Parsed whole: Ferry's JSON outputs are far below the trajectory limit, a larger file is not one.
  if (size > kMaxTrajectoryBytes) return false;
  std::ifstream in(path, std::ios::binary);
  const nlohmann::json document = nlohmann::json::parse(in, nullptr, /*allow_exceptions=*/false);
  if (document.is_object()) {
    const auto format = document.find("format");
    return format != document.end() && format->is_string() && format->get<std::string>().rfind("ferry-", 0) == 0;
  }
  // `ferry query -o`: [{"id": …, "value": …}, …] (geometry/query_io.h).
  return document.is_array() && std::all_of(document.begin(), document.end(), [](const nlohmann::json& answer) {
           return answer.is_object() && answer.size() == 2 && answer.contains("id") && answer.contains("value");
         });
}
}  // namespace

bool replaceable_by_ferry(const fs::path& path) {
  std::error_code error;
  const std::uintmax_t size = fs::file_size(path, error);
  if (error) return false;
  if (size == 0) return true;
  std::ifstream in(path, std::ios::binary);
  if (!in) return false;
  const std::string head = bytes_at(in, 0, kHeadBytes);
  const auto first = std::find_if(head.begin(), head.end(), [](char c) { return !std::isspace(static_cast<unsigned char>(c)); });
  if (first != head.end() && (*first == '{' || *first == '[')) return ferry_json(path, size);
  if (head.rfind("t,round,", 0) == 0) return true;  // scenario/trajectory.h's CSV header
  if (head.find(kWrittenByFerry) != std::string::npos) return true;
  return size > kHeadBytes && bytes_at(in, size > kTailBytes ? size - kTailBytes : 0, kTailBytes).find(kWrittenByFerry) != std::string::npos;
}

void require_replaceable(const fs::path& path) {
  std::error_code error;
  const fs::file_status status = fs::symlink_status(path, error);
  if (error || status.type() == fs::file_type::not_found) return;
  const std::string advice = "; Ferry replaces only files it wrote: choose another name or move it away";
  require_input(status.type() != fs::file_type::symlink, path.string() + ": is a symbolic link" + advice);
  require_input(status.type() == fs::file_type::regular, path.string() + ": exists and is not a regular file" + advice);
  require_input(replaceable_by_ferry(path), path.string() + ": exists and is not a file Ferry wrote" + advice);
}

}  // namespace ferry
