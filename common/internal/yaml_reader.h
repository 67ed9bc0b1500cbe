#pragma once
// Typed, located reading of a YAML document, the one reader of Ferry's YAML inputs (scenario files in
// scenario/, campaign specs in campaign/): every error is an InputError "FILE:LINE:COL: FIELD: problem",
// FIELD a path such as `regions[2].radius`, and a problem with a value ends "(got VALUE)", VALUE cut
// by echoed(). It exposes yaml-cpp types, so it is included only from .cc files and internal/ headers
// (docs/architecture.md), and the target that builds it, ferry::common_yaml, carries yaml-cpp for its
// users.
#include <yaml-cpp/yaml.h>

#include <Eigen/Core>
#include <cstdint>
#include <set>
#include <string>

namespace ferry {

class YamlReader {
 public:
  explicit YamlReader(std::string file) : file_(std::move(file)) {}

  /// `text` as one YAML document whose top is a map. `what` names the document in the messages
  /// ("a scenario": "a scenario must be a YAML map", "a scenario file holds one YAML document").
  YAML::Node load_map(const std::string& text, const std::string& what) const;

  /// Throws InputError "FILE:LINE:COL: field: problem" (without LINE:COL for a node with no position).
  [[noreturn]] void fail(const YAML::Node& node, const std::string& field, const std::string& problem) const;
  /// "'text'" (cut by echoed()), "a list", "a map" or "nothing", for messages.
  static std::string show(const YAML::Node& node);

  void require_map(const YAML::Node& node, const std::string& field) const;
  void require_sequence(const YAML::Node& node, const std::string& field) const;
  /// `node` is a map whose keys are plain names, all in `allowed`, each once (yaml-cpp keeps a
  /// repeated key silently), with every key of `required`.
  void require_keys(const YAML::Node& node, const std::string& field, const std::set<std::string>& allowed,
                    const std::set<std::string>& required) const;

  std::string text(const YAML::Node& node, const std::string& field) const;  ///< any scalar
  /// A Ferry name, which becomes a file or folder name (out/<scenario name>/, a campaign's folder):
  /// 1-64 letters, digits, '_', '-' or '.', not starting with '.' (no ".", "..", hidden files) or '-'.
  std::string name(const YAML::Node& node, const std::string& field) const;
  double number(const YAML::Node& node, const std::string& field) const;    ///< finite
  double positive(const YAML::Node& node, const std::string& field) const;  ///< finite and > 0
  /// A whole number in [lo, hi], written in decimal digits with an optional '-'.
  std::int64_t integer(const YAML::Node& node, const std::string& field, std::int64_t lo, std::int64_t hi) const;
  /// A whole number from 0 to 10^19 - 1 (a seed takes any 64-bit value up to there).
  std::uint64_t unsigned_integer(const YAML::Node& node, const std::string& field) const;
  bool boolean(const YAML::Node& node, const std::string& field) const;  ///< `true` or `false`
  /// One of `choices`.
  std::string choice(const YAML::Node& node, const std::string& field, const std::set<std::string>& choices) const;
  Eigen::Vector3d vec3(const YAML::Node& node, const std::string& field) const;    ///< [x, y, z], finite
  Eigen::VectorXd vector(const YAML::Node& node, const std::string& field) const;  ///< a list of finite numbers

 private:
  std::string file_;
};

}  // namespace ferry
