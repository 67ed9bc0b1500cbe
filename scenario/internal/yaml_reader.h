#pragma once
// Typed, located access to a YAML document: every error names the file, the line and column, the
// field path (e.g. `regions[2].radius`) and the offending value. yaml-cpp stays inside scenario/.
#include <yaml-cpp/yaml.h>

#include <Eigen/Core>
#include <set>
#include <string>
#include <vector>

namespace ferry::scenario::internal {

class YamlReader {
 public:
  explicit YamlReader(std::string file) : file_(std::move(file)) {}

  /// Throws InputError "file:line:col: path: message".
  [[noreturn]] void fail(const YAML::Node& node, const std::string& path, const std::string& message) const;
  [[noreturn]] void fail_file(const std::string& message) const;

  /// The node's scalar text, for messages ("…" for non-scalars).
  static std::string show(const YAML::Node& node);

  void require_map(const YAML::Node& node, const std::string& path) const;
  void require_sequence(const YAML::Node& node, const std::string& path) const;
  /// Rejects keys outside `allowed` and duplicate keys (yaml-cpp keeps duplicates silently).
  void require_keys(const YAML::Node& map, const std::string& path, const std::set<std::string>& allowed,
                    const std::set<std::string>& required) const;

  std::string string(const YAML::Node& node, const std::string& path) const;
  /// A name: non-empty, letters, digits, '_', '-', '.'; no spaces or control characters.
  std::string name(const YAML::Node& node, const std::string& path) const;
  double number(const YAML::Node& node, const std::string& path) const;  ///< finite
  double positive(const YAML::Node& node, const std::string& path) const;  ///< finite and > 0
  bool boolean(const YAML::Node& node, const std::string& path) const;
  std::uint64_t unsigned_integer(const YAML::Node& node, const std::string& path) const;
  Eigen::Vector3d vec3(const YAML::Node& node, const std::string& path) const;
  Eigen::VectorXd vector(const YAML::Node& node, const std::string& path) const;  ///< finite entries

  const std::string& file() const { return file_; }

 private:
  std::string file_;
};

}  // namespace ferry::scenario::internal
