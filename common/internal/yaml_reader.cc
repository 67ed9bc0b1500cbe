#include "common/internal/yaml_reader.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <sstream>

#include "common/echoed.h"
#include "common/errors.h"

namespace ferry {

namespace {

// The line (1-based) at which a second YAML document starts in `text`, or 0. yaml-cpp's Load() reads
// the first document only and would ignore a second without a word; its LoadAll() does not end on
// some malformed inputs (found by fuzz_scenario_yaml), so the markers are found here: a "---" line
// after content, or content after a "..." line (YAML 1.2, 9.1: markers stand at the start of a line).
int second_document_line(const std::string& text) {
  bool seen_content = false, ended = false;
  int number = 0;
  std::istringstream lines(text);
  for (std::string line; std::getline(lines, line);) {
    ++number;
    auto marker = [&](const char* m) { return line.rfind(m, 0) == 0 && (line.size() == 3 || std::isspace(static_cast<unsigned char>(line[3]))); };
    if (marker("---")) {
      if (seen_content || ended) return number;
      seen_content = true;  // what follows the marker on its line belongs to the document
      continue;
    }
    if (marker("...")) {
      ended = true;
      continue;
    }
    const std::size_t first = line.find_first_not_of(" \t\r");
    const bool content = first != std::string::npos && line[first] != '#' && !(first == 0 && line[0] == '%');
    if (content && ended) return number;
    seen_content = seen_content || content;
  }
  return 0;
}

// `text` is a whole number in decimal digits, with a leading '-' where `sign` allows one, and of at
// most `digits` digits, so that it fits the type it is read into.
bool whole_number(const std::string& text, bool sign, std::size_t digits) {
  const std::size_t start = sign && text.size() > 1 && text[0] == '-' ? 1 : 0;
  if (text.size() == start || text.size() - start > digits) return false;
  return std::all_of(text.begin() + static_cast<std::ptrdiff_t>(start), text.end(),
                     [](unsigned char c) { return std::isdigit(c) != 0; });
}

std::string comma_list(const std::set<std::string>& words) {
  std::string list;
  for (const std::string& w : words) list += (list.empty() ? "" : ", ") + w;
  return list;
}

}  // namespace

YAML::Node YamlReader::load_map(const std::string& text, const std::string& what) const {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& error) {
    throw InputError(file_ + ":" + std::to_string(error.mark.line + 1) + ":" + std::to_string(error.mark.column + 1) +
                     ": malformed YAML: " + error.msg);
  }
  if (const int line = second_document_line(text))
    throw InputError(file_ + ":" + std::to_string(line) + ":1: " + what + " file holds one YAML document (a second one starts here)");
  if (!root.IsMap()) throw InputError(file_ + ": " + what + " must be a YAML map (got " + show(root) + ")");
  return root;
}

void YamlReader::fail(const YAML::Node& node, const std::string& field, const std::string& problem) const {
  // A node looked up under a missing key has no position (and Mark() would throw on it).
  const YAML::Mark mark = node.IsDefined() ? node.Mark() : YAML::Mark::null_mark();
  const std::string where = mark.line >= 0 ? ":" + std::to_string(mark.line + 1) + ":" + std::to_string(mark.column + 1) : "";
  throw InputError(file_ + where + ": " + field + ": " + problem);
}

std::string YamlReader::show(const YAML::Node& node) {
  if (!node.IsDefined() || node.IsNull()) return "nothing";
  if (node.IsScalar()) return "'" + echoed(node.Scalar()) + "'";
  return node.IsSequence() ? "a list" : "a map";
}

void YamlReader::require_map(const YAML::Node& node, const std::string& field) const {
  if (!node.IsMap()) fail(node, field, "must be a map (got " + show(node) + ")");
}

void YamlReader::require_sequence(const YAML::Node& node, const std::string& field) const {
  if (!node.IsSequence()) fail(node, field, "must be a list (got " + show(node) + ")");
}

void YamlReader::require_keys(const YAML::Node& node, const std::string& field, const std::set<std::string>& allowed,
                              const std::set<std::string>& required) const {
  require_map(node, field);
  std::set<std::string> seen;
  const std::string prefix = field.empty() ? "" : field + ".";
  for (const auto& entry : node) {
    if (!entry.first.IsScalar())
      fail(entry.first, field.empty() ? "(top level)" : field, "keys must be plain names (got " + show(entry.first) + ")");
    const std::string key = entry.first.Scalar();
    if (!allowed.count(key)) fail(entry.first, prefix + echoed(key), "unknown key (known keys: " + comma_list(allowed) + ")");
    if (!seen.insert(key).second) fail(entry.first, prefix + key, "key given twice");
  }
  for (const std::string& key : required) {
    if (!seen.count(key)) fail(node, prefix + key, "missing (required)");
  }
}

std::string YamlReader::text(const YAML::Node& node, const std::string& field) const {
  if (!node.IsScalar()) fail(node, field, "must be a text value (got " + show(node) + ")");
  return node.Scalar();
}

std::string YamlReader::name(const YAML::Node& node, const std::string& field) const {
  const std::string value = text(node, field);
  // No separators, and no leading '.' (which rules out "." and "..") or '-' (it would read as an option).
  bool ok = !value.empty() && value.size() <= 64 && value.front() != '.' && value.front() != '-';
  for (unsigned char c : value) ok = ok && (std::isalnum(c) || c == '_' || c == '-' || c == '.');
  if (!ok)
    fail(node, field,
         "must be a name of 1-64 letters, digits, '_', '-' or '.' that starts with a letter, digit or '_' (got " + show(node) + ")");
  return value;
}

double YamlReader::number(const YAML::Node& node, const std::string& field) const {
  if (!node.IsScalar()) fail(node, field, "must be a number (got " + show(node) + ")");
  const std::string& value = node.Scalar();
  // YAML spells the IEEE specials .nan and .inf; they are numbers, just not acceptable ones.
  static const std::set<std::string> kYamlSpecials = {".nan", ".NaN", ".NAN", ".inf", ".Inf", ".INF",
                                                      "-.inf", "-.Inf", "-.INF", "+.inf", "+.Inf", "+.INF"};
  if (kYamlSpecials.count(value)) fail(node, field, "must be finite (got " + show(node) + ")");
  // strtod() skips leading white space, which a quoted scalar may hold: the whole text must be the number.
  char* end = nullptr;
  const double parsed = std::strtod(value.c_str(), &end);
  if (value.empty() || std::isspace(static_cast<unsigned char>(value[0])) || end != value.c_str() + value.size())
    fail(node, field, "must be a number (got " + show(node) + ")");
  if (!std::isfinite(parsed)) fail(node, field, "must be finite (got " + show(node) + ")");
  return parsed;
}

double YamlReader::positive(const YAML::Node& node, const std::string& field) const {
  const double value = number(node, field);
  if (!(value > 0)) fail(node, field, "must be > 0 (got " + show(node) + ")");
  return value;
}

std::int64_t YamlReader::integer(const YAML::Node& node, const std::string& field, std::int64_t lo, std::int64_t hi) const {
  const std::string value = text(node, field);
  const bool whole = whole_number(value, true, 18);  // 18 digits always fit an int64
  const std::int64_t parsed = whole ? std::stoll(value) : 0;
  if (!whole || parsed < lo || parsed > hi)
    fail(node, field, "must be a whole number from " + std::to_string(lo) + " to " + std::to_string(hi) + " (got " + show(node) + ")");
  return parsed;
}

std::uint64_t YamlReader::unsigned_integer(const YAML::Node& node, const std::string& field) const {
  const std::string value = text(node, field);
  if (!whole_number(value, false, 19)) fail(node, field, "must be a whole number from 0 to 10^19 - 1 (got " + show(node) + ")");
  return std::stoull(value);
}

bool YamlReader::boolean(const YAML::Node& node, const std::string& field) const {
  const std::string value = text(node, field);
  if (value == "true") return true;
  if (value == "false") return false;
  fail(node, field, "must be true or false (got " + show(node) + ")");
}

std::string YamlReader::choice(const YAML::Node& node, const std::string& field, const std::set<std::string>& choices) const {
  const std::string value = text(node, field);
  if (!choices.count(value)) fail(node, field, "must be one of " + comma_list(choices) + " (got " + show(node) + ")");
  return value;
}

Eigen::Vector3d YamlReader::vec3(const YAML::Node& node, const std::string& field) const {
  if (!node.IsSequence() || node.size() != 3) fail(node, field, "must be a list of 3 numbers (got " + show(node) + ")");
  Eigen::Vector3d v;
  for (int i = 0; i < 3; ++i) v[i] = number(node[i], field + "[" + std::to_string(i) + "]");
  return v;
}

Eigen::VectorXd YamlReader::vector(const YAML::Node& node, const std::string& field) const {
  require_sequence(node, field);
  Eigen::VectorXd v(static_cast<Eigen::Index>(node.size()));
  for (std::size_t i = 0; i < node.size(); ++i) v[static_cast<Eigen::Index>(i)] = number(node[i], field + "[" + std::to_string(i) + "]");
  return v;
}

}  // namespace ferry
