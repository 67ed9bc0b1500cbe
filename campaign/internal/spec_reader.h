#pragma once
// Located reading of the campaign spec's YAML: every error is "FILE:LINE:COL: field: problem". The
// scenario module keeps its own reader internal, so campaign/ has this small one for its few types.
#include <yaml-cpp/yaml.h>

#include <cstdint>
#include <set>
#include <string>

namespace ferry::campaign::internal {

class SpecReader {
 public:
  explicit SpecReader(std::string file) : file_(std::move(file)) {}

  [[noreturn]] void fail(const YAML::Node& node, const std::string& field, const std::string& problem) const;
  /// "'text'", "a list", "a map" or "nothing", for messages.
  static std::string show(const YAML::Node& node);

  /// `node` is a map whose keys are all in `allowed`, each once, with every key of `required`.
  void keys(const YAML::Node& node, const std::string& field, const std::set<std::string>& allowed,
            const std::set<std::string>& required) const;
  std::string text(const YAML::Node& node, const std::string& field) const;
  /// A Ferry name (it becomes a file name): 1–64 letters, digits, '_', '-', '.', not starting with '.' or '-'.
  std::string name(const YAML::Node& node, const std::string& field) const;
  double number(const YAML::Node& node, const std::string& field) const;  ///< finite
  double positive(const YAML::Node& node, const std::string& field) const;
  /// A whole number in [lo, hi].
  std::int64_t integer(const YAML::Node& node, const std::string& field, std::int64_t lo, std::int64_t hi) const;
  bool boolean(const YAML::Node& node, const std::string& field) const;
  /// One of `choices`.
  std::string choice(const YAML::Node& node, const std::string& field, const std::set<std::string>& choices) const;

  const std::string& file() const { return file_; }

 private:
  std::string file_;
};

}  // namespace ferry::campaign::internal
