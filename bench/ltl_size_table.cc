// Automaton sizes of ferry's translator next to a reference translator's, over a corpus of formulas.
//
//   ltl_size_table CORPUS.csv [--each]
//
// CORPUS.csv: a header line, then formula,tgba_states,tgba_edges,tgba_sets,ba_states,ba_edges of the
// reference translator per line (the columns of tests/ltl/data/spot29_pattern_sizes.csv: Spot 2.9 ltl2tgba, measured, for the TGBA and
// ltl2tgba -B for the BA). Prints, for the TGBA and the BA, the sums of states and edges of both translators
// and their ratio, how many formulas each translator gives the smaller automaton for, and how many
// formulas get a ferry TGBA with more states than ferry's BA. --each adds one line per formula.
// The sizes are deterministic; only the printed translation time varies.
#include <chrono>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "common/errors.h"
#include "ltl/formula.h"
#include "ltl/translate.h"

namespace {

struct Row {
  std::string formula;
  long reference[5] = {};  // tgba states, tgba edges, tgba sets, ba states, ba edges
};

std::vector<Row> read_corpus(const std::string& path) {
  std::ifstream in(path);
  ferry::require_input(in.good(), path + ": cannot be read");
  std::vector<Row> rows;
  std::string line;
  std::getline(in, line);  // header
  for (int line_number = 2; std::getline(in, line); ++line_number) {
    if (line.empty()) continue;
    // The formula may contain commas: the five numbers are the last fields.
    Row row;
    size_t end = line.size();
    for (int field = 4; field >= 0; --field) {
      const size_t comma = line.rfind(',', end - 1);
      ferry::require_input(comma != std::string::npos,
                           path + ":" + std::to_string(line_number) + ": expected 6 fields");
      const std::string number = line.substr(comma + 1, end - comma - 1);
      try {
        row.reference[field] = std::stol(number);
      } catch (const std::exception&) {
        throw ferry::InputError(path + ":" + std::to_string(line_number) + ": '" + number +
                                "' is not a number");
      }
      end = comma;
    }
    row.formula = line.substr(0, end);
    rows.push_back(std::move(row));
  }
  return rows;
}

struct Totals {
  long ours_states = 0, ours_edges = 0, ref_states = 0, ref_edges = 0;
  int ours_smaller = 0, ref_smaller = 0;
  void add(long states, long edges, long reference_states, long reference_edges) {
    ours_states += states;
    ours_edges += edges;
    ref_states += reference_states;
    ref_edges += reference_edges;
    if (states < reference_states) ++ours_smaller;
    if (states > reference_states) ++ref_smaller;
  }
  void print(const char* mode) const {
    std::printf("%-4s states %6ld vs %6ld (%.3f×)   edges %6ld vs %6ld (%.3f×)   "
                "ferry smaller on %d, larger on %d\n",
                mode, ours_states, ref_states, static_cast<double>(ours_states) / ref_states,
                ours_edges, ref_edges, static_cast<double>(ours_edges) / ref_edges, ours_smaller,
                ref_smaller);
  }
};

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2 || argc > 3 || (argc == 3 && std::string(argv[2]) != "--each")) {
    std::cerr << "usage: ltl_size_table CORPUS.csv [--each]\n";
    return 2;
  }
  const bool each = argc == 3;
  try {
    const std::vector<Row> rows = read_corpus(argv[1]);
    Totals tgba, ba;
    int tgba_larger_than_ba = 0;
    double seconds = 0;
    for (const Row& row : rows) {
      const ferry::ltl::ParseResult parsed = ferry::ltl::parse_formula(row.formula);
      ferry::require_input(parsed.formula.has_value(),
                           std::string(argv[1]) + ": formula '" + row.formula + "' does not parse");
      const auto start = std::chrono::steady_clock::now();
      const ferry::ltl::Automaton t = ferry::ltl::translate_to_tgba(*parsed.formula);
      const ferry::ltl::Automaton b = ferry::ltl::translate_to_ba(*parsed.formula);
      const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      seconds += elapsed;
      tgba.add(t.num_states(), t.num_edges(), row.reference[0], row.reference[1]);
      ba.add(b.num_states(), b.num_edges(), row.reference[3], row.reference[4]);
      if (t.num_states() > b.num_states()) ++tgba_larger_than_ba;
      if (each)
        std::printf("tgba %3d/%4d/%2d ref %3ld/%4ld/%2ld   ba %3d/%4d ref %3ld/%4ld   %7.1f ms   %s\n",
                    t.num_states(), t.num_edges(), t.num_acceptance_sets, row.reference[0],
                    row.reference[1], row.reference[2], b.num_states(), b.num_edges(),
                    row.reference[3], row.reference[4], 1000 * elapsed, row.formula.c_str());
    }
    std::printf("%zu formulas from %s (ferry vs reference)\n", rows.size(), argv[1]);
    tgba.print("TGBA");
    ba.print("BA");
    std::printf("ferry TGBA has more states than ferry BA on %d formulas; translation %.2f s\n",
                tgba_larger_than_ba, seconds);
  } catch (const ferry::InputError& error) {
    std::cerr << error.what() << "\n";
    return 2;
  }
  return 0;
}
