#pragma once
// Typed access to the fields of a JSON document (nlohmann::json or nlohmann::ordered_json), the one
// helper of Ferry's JSON readers (plan.json, the trajectory sidecar and its rounds): every error is an
// InputError of the form "SOURCE: FIELD.PATH: what is wrong (got VALUE)", with VALUE cut by
// echoed_json(), and text that is not JSON is "SOURCE: not valid JSON (WHY)".
#include <cmath>
#include <cstdint>
#include <initializer_list>
#include <string>
#include <utility>

#include "common/echoed_json.h"
#include "common/errors.h"

namespace ferry {

template <class Json>
class JsonFields {
 public:
  explicit JsonFields(std::string source) : source_(std::move(source)) {}

  /// The document in `text`; syntax errors, and numbers overflowing a double, throw InputError.
  Json parse(const std::string& text) const {
    try {
      return Json::parse(text);
    } catch (const typename Json::exception& e) {
      throw InputError(source_ + ": not valid JSON (" + json_error_text(e) + ")");
    }
  }

  /// Throws "SOURCE: FIELD: PROBLEM"; the field path holds names from the file, so it is cut too.
  [[noreturn]] void fail(const std::string& field, const std::string& problem) const {
    throw InputError(source_ + ": " + echoed(field) + ": " + problem);
  }

  const Json& object(const Json& value, const std::string& field) const {
    if (!value.is_object()) fail(field, "expected an object, got " + echoed_json(value));
    return value;
  }

  const Json& array(const Json& value, const std::string& field) const {
    if (!value.is_array()) fail(field, "expected an array, got " + echoed_json(value));
    return value;
  }

  /// `object`'s member `key`; `field` names `object` ("" at the top level).
  const Json& member(const Json& value, const std::string& key, const std::string& field) const {
    object(value, field.empty() ? "(top level)" : field);
    const auto it = value.find(key);
    if (it == value.end()) fail(path(field, key), "missing");
    return *it;
  }

  /// Rejects members of `value` other than `allowed`.
  void require_known_keys(const Json& value, const std::string& field, std::initializer_list<const char*> allowed) const {
    object(value, field.empty() ? "(top level)" : field);
    for (auto it = value.begin(); it != value.end(); ++it) {
      bool known = false;
      for (const char* key : allowed) known = known || it.key() == key;
      if (!known) fail(path(field, it.key()), "unknown field");
    }
  }

  std::string string(const Json& value, const std::string& field) const {
    if (!value.is_string()) fail(field, "expected a string, got " + echoed_json(value));
    return value.template get<std::string>();
  }

  /// A finite number (nlohmann rejects non-finite literals; this rejects other types).
  double number(const Json& value, const std::string& field) const {
    if (!value.is_number()) fail(field, "expected a number, got " + echoed_json(value));
    return value.template get<double>();
  }

  std::uint64_t count(const Json& value, const std::string& field) const {
    if (!value.is_number_unsigned() && !(value.is_number_integer() && value.template get<std::int64_t>() >= 0))
      fail(field, "expected a non-negative integer, got " + echoed_json(value));
    return value.template get<std::uint64_t>();
  }

  /// A count that fits an int (counts of states, rounds, indices).
  int small_count(const Json& value, const std::string& field) const {
    const std::uint64_t n = count(value, field);
    if (n > 1000000000) fail(field, "expected at most 10^9, got " + echoed_json(value));
    return static_cast<int>(n);
  }

  static std::string path(const std::string& field, const std::string& key) {
    return field.empty() ? key : field + "." + key;
  }

 private:
  std::string source_;
};

}  // namespace ferry
