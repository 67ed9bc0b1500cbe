#include "pipeline/number_text.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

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

std::string grouped(std::uint64_t count) {
  std::string digits = std::to_string(count);
  for (int at = static_cast<int>(digits.size()) - 3; at > 0; at -= 3) digits.insert(static_cast<std::size_t>(at), ",");
  return digits;
}

std::string plural(std::size_t n, const std::string& word) { return std::to_string(n) + " " + word + (n == 1 ? "" : "s"); }

std::string eta_text(double seconds) {
  const long whole = std::lround(std::max(0.0, seconds));
  if (whole < 60) return "ETA " + std::to_string(whole) + " s";
  return "ETA " + std::to_string(whole / 60) + " min " + std::to_string(whole % 60) + " s";
}

}  // namespace ferry::pipeline
