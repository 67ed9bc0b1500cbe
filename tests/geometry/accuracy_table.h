#pragma once
// The accuracy contract of docs/accuracy.md, shared by the characterization tests: read the rows a
// test owns, then compare every measurement with its row in both directions (Drake-style): an error
// that grows past the table is a regression; one that falls below a tenth of it means the table no
// longer describes the code. Rows documented as exactly 0 and count rows (`….mismatches`) must match
// exactly.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

namespace ferry::geometry::testing {

/// Rows "| `key` | … | value |" of docs/accuracy.md whose key starts with one of `prefixes`.
inline std::map<std::string, double> documented_accuracy_rows(const std::vector<std::string>& prefixes) {
  std::ifstream file(std::string(FERRY_SOURCE_DIR) + "/docs/accuracy.md");
  EXPECT_TRUE(file.good()) << "docs/accuracy.md is missing";
  std::map<std::string, double> rows;
  for (std::string line; std::getline(file, line);) {
    bool ours = false;
    for (const std::string& prefix : prefixes) ours = ours || line.rfind("| `" + prefix, 0) == 0;
    if (!ours) continue;
    const std::size_t key_end = line.find('`', 3);
    const std::string key = line.substr(3, key_end - 3);
    const std::size_t last_cell = line.rfind('|', line.size() - 2);
    std::istringstream cell(line.substr(last_cell + 1));
    double value = std::nan("");
    cell >> value;
    EXPECT_TRUE(std::isfinite(value)) << "unreadable error bound in: " << line;
    rows[key] = value;
  }
  return rows;
}

/// Every measured row is documented and within [bound / 10, bound] (exact for 0 and count rows),
/// and every documented row is measured.
inline void expect_matches_accuracy_table(const std::map<std::string, double>& documented,
                                          const std::map<std::string, double>& measured) {
  for (const auto& [key, value] : measured) {
    std::cout << key << " = " << value << "\n";
    const auto row = documented.find(key);
    if (row == documented.end()) {
      ADD_FAILURE() << "docs/accuracy.md has no row `" << key << "` (measured " << value << ")";
      continue;
    }
    const double bound = row->second;
    const bool count_row = key.size() > 11 && key.compare(key.size() - 11, 11, ".mismatches") == 0;
    if (bound == 0 || count_row) {
      EXPECT_EQ(value, bound) << key << ": documented exactly, measured differently";
      continue;
    }
    EXPECT_LE(value, bound) << key << ": the error grew past docs/accuracy.md";
    EXPECT_GE(value, bound / 10) << key << ": the error fell below a tenth of docs/accuracy.md (tighten the table)";
  }
  for (const auto& [key, bound] : documented) {
    EXPECT_TRUE(measured.count(key)) << "docs/accuracy.md row `" << key << "` is not measured";
  }
}

}  // namespace ferry::geometry::testing
