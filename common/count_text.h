#pragma once
// Counts as Ferry's reports, progress lines and figure titles print them (one rule for all).
#include <cstdint>
#include <string>

namespace ferry {

/// A count with thousands separated by commas: 215880 → "215,880".
inline std::string grouped(std::uint64_t count) {
  std::string digits = std::to_string(count);
  for (int at = static_cast<int>(digits.size()) - 3; at > 0; at -= 3) digits.insert(static_cast<std::size_t>(at), ",");
  return digits;
}

}  // namespace ferry
