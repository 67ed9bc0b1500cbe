#include "campaign/internal/spec_reader.h"

#include <cctype>
#include <cmath>
#include <cstdlib>

#include "common/echoed.h"
#include "common/errors.h"

namespace ferry::campaign::internal {

void SpecReader::fail(const YAML::Node& node, const std::string& field, const std::string& problem) const {
  // A node looked up under a missing key has no position (Mark() would throw on it).
  const YAML::Mark mark = node.IsDefined() ? node.Mark() : YAML::Mark::null_mark();
  const std::string where = mark.line >= 0 ? ":" + std::to_string(mark.line + 1) + ":" + std::to_string(mark.column + 1) : "";
  throw InputError(file_ + where + ": " + field + ": " + problem);
}

std::string SpecReader::show(const YAML::Node& node) {
  if (!node.IsDefined() || node.IsNull()) return "nothing";
  if (node.IsScalar()) return "'" + echoed(node.Scalar()) + "'";
  return node.IsSequence() ? "a list" : "a map";
}

void SpecReader::keys(const YAML::Node& node, const std::string& field, const std::set<std::string>& allowed,
                      const std::set<std::string>& required) const {
  if (!node.IsMap()) fail(node, field, "must be a map (got " + show(node) + ")");
  const std::string prefix = field.empty() ? "" : field + ".";
  std::set<std::string> seen;
  for (const auto& entry : node) {
    const std::string key = entry.first.IsScalar() ? entry.first.Scalar() : "";
    if (!allowed.count(key)) {
      std::string known;
      for (const std::string& k : allowed) known += (known.empty() ? "" : ", ") + k;
      fail(entry.first, prefix + echoed(key), "unknown key (known keys: " + known + ")");
    }
    // yaml-cpp keeps a repeated key silently; the second would shadow nothing and surprise.
    if (!seen.insert(key).second) fail(entry.first, prefix + key, "key given twice");
  }
  for (const std::string& key : required) {
    if (!seen.count(key)) fail(node, prefix + key, "missing (required)");
  }
}

std::string SpecReader::text(const YAML::Node& node, const std::string& field) const {
  if (!node.IsScalar()) fail(node, field, "must be a text value (got " + show(node) + ")");
  return node.Scalar();
}

std::string SpecReader::name(const YAML::Node& node, const std::string& field) const {
  const std::string value = text(node, field);
  bool ok = !value.empty() && value.size() <= 64 && value.front() != '.' && value.front() != '-';
  for (unsigned char c : value) ok = ok && (std::isalnum(c) || c == '_' || c == '-' || c == '.');
  if (!ok) fail(node, field, "must be a name of 1-64 letters, digits, '_', '-' or '.' that starts with a letter, digit or '_' (got " + show(node) + ")");
  return value;
}

double SpecReader::number(const YAML::Node& node, const std::string& field) const {
  if (!node.IsScalar()) fail(node, field, "must be a number (got " + show(node) + ")");
  const std::string& value = node.Scalar();
  char* end = nullptr;
  const double parsed = std::strtod(value.c_str(), &end);
  if (value.empty() || end != value.c_str() + value.size() || std::isspace(static_cast<unsigned char>(value[0])))
    fail(node, field, "must be a number (got " + show(node) + ")");
  if (!std::isfinite(parsed)) fail(node, field, "must be finite (got " + show(node) + ")");
  return parsed;
}

double SpecReader::positive(const YAML::Node& node, const std::string& field) const {
  const double value = number(node, field);
  if (!(value > 0)) fail(node, field, "must be > 0 (got " + show(node) + ")");
  return value;
}

std::int64_t SpecReader::integer(const YAML::Node& node, const std::string& field, std::int64_t lo, std::int64_t hi) const {
  const std::string value = text(node, field);
  bool digits = !value.empty() && value.size() <= 18;
  for (std::size_t i = 0; i < value.size(); ++i) digits = digits && (std::isdigit(static_cast<unsigned char>(value[i])) || (i == 0 && value[i] == '-' && value.size() > 1));
  const std::int64_t parsed = digits ? std::stoll(value) : 0;
  if (!digits || parsed < lo || parsed > hi)
    fail(node, field, "must be a whole number from " + std::to_string(lo) + " to " + std::to_string(hi) + " (got " + show(node) + ")");
  return parsed;
}

bool SpecReader::boolean(const YAML::Node& node, const std::string& field) const {
  return choice(node, field, {"true", "false"}) == "true";
}

std::string SpecReader::choice(const YAML::Node& node, const std::string& field, const std::set<std::string>& choices) const {
  const std::string value = text(node, field);
  if (choices.count(value)) return value;
  std::string known;
  for (const std::string& c : choices) known += (known.empty() ? "" : ", ") + c;
  fail(node, field, "must be one of " + known + " (got " + show(node) + ")");
}

}  // namespace ferry::campaign::internal
