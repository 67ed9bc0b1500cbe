#include "pipeline/number_text.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace ferry::pipeline {

std::string fixed(double value, int digits) {
  if (!std::isfinite(value)) return "–";
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.*f", digits, value);
  return buffer;
}

std::string short_number(double value) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.4g", value);
  return buffer;
}

std::string readable_numbers(const std::string& text) {
  const auto in_name = [](char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; };
  const auto digit = [&](std::size_t at) { return at < text.size() && std::isdigit(static_cast<unsigned char>(text[at])); };
  std::string out;
  std::size_t at = 0;
  while (at < text.size()) {
    const bool starts = digit(at) || (text[at] == '-' && digit(at + 1));
    // Within a name or a dotted word ("pi2", "v1.2", "1.2.3") a digit is not a number.
    if (!starts || (at > 0 && (in_name(text[at - 1]) || text[at - 1] == '.'))) {
      out += text[at++];
      continue;
    }
    const char* begin = text.c_str() + at;
    char* end = nullptr;
    const double value = std::strtod(begin, &end);
    const std::string token(begin, static_cast<std::size_t>(end - begin));
    const std::size_t next = at + token.size();
    const bool decimal = token.find_first_of(".eE") != std::string::npos && token.find_first_of("xX") == std::string::npos;  // not hex
    const bool whole = next == text.size() || (!in_name(text[next]) && !(text[next] == '.' && digit(next + 1)));
    out += decimal && whole ? short_number(value) : token;
    at = next;
  }
  return out;
}

std::string plural(std::size_t n, const std::string& word) { return std::to_string(n) + " " + word + (n == 1 ? "" : "s"); }

}  // namespace ferry::pipeline
