#pragma once
// A JSON value (nlohmann::json or nlohmann::ordered_json) as an error message echoes it. The value's
// own dump() recurses once per nesting level and overflows the stack on 200 KB of '['; this writes
// at most kMaxEchoedBytes of the compact text, so its recursion depth is bounded by that too.
#include <exception>
#include <string>

#include "common/echoed.h"
#include "common/errors.h"

namespace ferry {

namespace detail {
template <class Json>
void append_json_prefix(const Json& value, std::string& out) {
  if (out.size() > kMaxEchoedBytes) return;  // each level appends a byte first: depth <= the bound
  if (value.is_array() || value.is_object()) {
    out += value.is_array() ? '[' : '{';
    bool first = true;
    for (auto it = value.begin(); it != value.end() && out.size() <= kMaxEchoedBytes; ++it) {
      if (!first) out += ',';
      first = false;
      if (value.is_object()) out += Json(std::string(echoed(it.key()))).dump() + ':';
      append_json_prefix(it.value(), out);
    }
    out += value.is_array() ? ']' : '}';
  } else if (value.is_string()) {
    out += Json(std::string(echoed(value.template get_ref<const std::string&>()))).dump();
  } else {
    out += value.dump();  // a number, a boolean or null: short
  }
}
}  // namespace detail

/// The compact JSON text of `value`, cut like echoed_start() when longer than kMaxEchoedBytes.
template <class Json>
std::string echoed_json(const Json& value) {
  std::string out;
  detail::append_json_prefix(value, out);
  return echoed_start(out);
}

/// What a nlohmann::json exception says, without its "[json.exception.parse_error.101] " tag and with
/// the input it quotes ("last read: '…'", which can be a whole 60 MB number) cut like echoed().
inline std::string json_error_text(const std::exception& error) {
  std::string text = error.what();
  const std::size_t tag_end = text.find("] ");
  if (text.rfind("[json.exception.", 0) == 0 && tag_end != std::string::npos) text.erase(0, tag_end + 2);
  const std::string marker = "; last read: '";
  const std::size_t start = text.find(marker);
  if (start == std::string::npos) return text;
  const std::size_t token = start + marker.size();
  std::size_t token_end = text.rfind("'; expected ");
  if (token_end == std::string::npos || token_end < token) token_end = text.size() - 1;  // the closing quote
  if (token_end < token) return text;
  return text.substr(0, token) + echoed(std::string_view(text).substr(token, token_end - token)) + text.substr(token_end);
}

}  // namespace ferry
