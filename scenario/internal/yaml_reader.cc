#include "scenario/internal/yaml_reader.h"

#include <cmath>
#include <cstdlib>
#include <sstream>

#include "common/echoed.h"
#include "common/errors.h"

namespace ferry::scenario::internal {

void YamlReader::fail(const YAML::Node& node, const std::string& path, const std::string& message) const {
  std::ostringstream out;
  out << file_;
  // A node looked up under a missing key has no position (and Mark() would throw on it).
  const YAML::Mark mark = node.IsDefined() ? node.Mark() : YAML::Mark::null_mark();
  if (mark.line >= 0) out << ":" << mark.line + 1 << ":" << mark.column + 1;
  out << ": " << path << ": " << message;
  throw InputError(out.str());
}

void YamlReader::fail_file(const std::string& message) const { throw InputError(file_ + ": " + message); }

std::string YamlReader::show(const YAML::Node& node) {
  if (!node.IsDefined() || node.IsNull()) return "nothing";
  if (node.IsScalar()) return "'" + echoed(node.Scalar()) + "'";
  if (node.IsSequence()) return "a list";
  return "a map";
}

void YamlReader::require_map(const YAML::Node& node, const std::string& path) const {
  if (!node.IsMap()) fail(node, path, "must be a map (got " + show(node) + ")");
}

void YamlReader::require_sequence(const YAML::Node& node, const std::string& path) const {
  if (!node.IsSequence()) fail(node, path, "must be a list (got " + show(node) + ")");
}

void YamlReader::require_keys(const YAML::Node& map, const std::string& path, const std::set<std::string>& allowed,
                              const std::set<std::string>& required) const {
  require_map(map, path);
  std::set<std::string> seen;
  const std::string prefix = path.empty() ? "" : path + ".";
  for (const auto& entry : map) {
    if (!entry.first.IsScalar()) fail(entry.first, path, "keys must be plain names");
    const std::string key = entry.first.Scalar();
    if (!allowed.count(key)) {
      std::string known;
      for (const std::string& k : allowed) known += (known.empty() ? "" : ", ") + k;
      fail(entry.first, prefix + echoed(key), "unknown key (known keys: " + known + ")");
    }
    if (!seen.insert(key).second) fail(entry.first, prefix + echoed(key), "key given twice");
  }
  for (const std::string& key : required) {
    if (!seen.count(key)) fail(map, prefix + key, "missing (required)");
  }
}

std::string YamlReader::string(const YAML::Node& node, const std::string& path) const {
  if (!node.IsScalar()) fail(node, path, "must be a text value (got " + show(node) + ")");
  return node.Scalar();
}

std::string YamlReader::name(const YAML::Node& node, const std::string& path) const {
  const std::string text = string(node, path);
  // Names become file and folder names (out/<scenario name>/, fig2_round<k>.png): no separators, and
  // no leading '.', which rules out "." and ".." and hidden files.
  bool ok = !text.empty() && text.size() <= 64 && text.front() != '.' && text.front() != '-';
  for (unsigned char c : text) {
    if (!(std::isalnum(c) || c == '_' || c == '-' || c == '.')) ok = false;
  }
  if (!ok)
    fail(node, path,
         "must be a name of 1-64 letters, digits, '_', '-' or '.' that starts with a letter, digit or '_' (got " + show(node) + ")");
  return text;
}

double YamlReader::number(const YAML::Node& node, const std::string& path) const {
  if (!node.IsScalar()) fail(node, path, "must be a number (got " + show(node) + ")");
  const std::string& text = node.Scalar();
  // YAML spells the IEEE specials .nan and .inf; they are numbers, just not acceptable ones.
  static const std::set<std::string> kYamlSpecials = {".nan", ".NaN", ".NAN", ".inf", ".Inf", ".INF",
                                                      "-.inf", "-.Inf", "-.INF", "+.inf", "+.Inf", "+.INF"};
  if (kYamlSpecials.count(text)) fail(node, path, "must be finite (got " + show(node) + ")");
  char* end = nullptr;
  const double value = std::strtod(text.c_str(), &end);
  if (text.empty() || end != text.c_str() + text.size()) fail(node, path, "must be a number (got " + show(node) + ")");
  if (!std::isfinite(value)) fail(node, path, "must be finite (got " + show(node) + ")");
  return value;
}

double YamlReader::positive(const YAML::Node& node, const std::string& path) const {
  const double value = number(node, path);
  if (!(value > 0)) fail(node, path, "must be > 0 (got " + show(node) + ")");
  return value;
}

bool YamlReader::boolean(const YAML::Node& node, const std::string& path) const {
  const std::string text = string(node, path);
  if (text == "true") return true;
  if (text == "false") return false;
  fail(node, path, "must be true or false (got " + show(node) + ")");
}

std::uint64_t YamlReader::unsigned_integer(const YAML::Node& node, const std::string& path) const {
  const std::string text = string(node, path);
  bool digits = !text.empty() && text.size() <= 19;
  for (unsigned char c : text) digits = digits && std::isdigit(c);
  if (!digits) fail(node, path, "must be a whole number from 0 to 10^19 - 1 (got " + show(node) + ")");
  return std::stoull(text);
}

Eigen::Vector3d YamlReader::vec3(const YAML::Node& node, const std::string& path) const {
  if (!node.IsSequence() || node.size() != 3) fail(node, path, "must be a list of 3 numbers (got " + show(node) + ")");
  Eigen::Vector3d v;
  for (int i = 0; i < 3; ++i) v[i] = number(node[i], path + "[" + std::to_string(i) + "]");
  return v;
}

Eigen::VectorXd YamlReader::vector(const YAML::Node& node, const std::string& path) const {
  require_sequence(node, path);
  Eigen::VectorXd v(static_cast<Eigen::Index>(node.size()));
  for (std::size_t i = 0; i < node.size(); ++i) v[static_cast<Eigen::Index>(i)] = number(node[i], path + "[" + std::to_string(i) + "]");
  return v;
}

}  // namespace ferry::scenario::internal
