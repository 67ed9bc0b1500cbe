#include "size_corpus.h"

#include <fstream>

#include "common/errors.h"

namespace ferry::ltl::testing {

std::vector<SizedFormula> read_size_corpus(const std::string& path) {
  std::ifstream in(path);
  require_input(in.good(), path + ": cannot be read");
  std::vector<SizedFormula> rows;
  std::string line;
  std::getline(in, line);  // header
  for (int line_number = 2; std::getline(in, line); ++line_number) {
    if (line.empty()) continue;
    int numbers[5];
    size_t end = line.size();
    for (int field = 4; field >= 0; --field) {
      const size_t comma = end == 0 ? std::string::npos : line.rfind(',', end - 1);
      require_input(comma != std::string::npos, path + ":" + std::to_string(line_number) + ": expected 6 fields");
      const std::string number = line.substr(comma + 1, end - comma - 1);
      try {
        numbers[field] = std::stoi(number);
      } catch (const std::exception&) {
        throw InputError(path + ":" + std::to_string(line_number) + ": '" + number + "' is not a number");
      }
      end = comma;
    }
    rows.push_back(SizedFormula{line.substr(0, end), numbers[0], numbers[1], numbers[2], numbers[3], numbers[4]});
  }
  return rows;
}

}  // namespace ferry::ltl::testing
