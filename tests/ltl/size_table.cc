// Automaton sizes of ferry's translator next to a reference translator's, over a corpus of formulas.
//
//   ltl_size_table CORPUS.csv [--each | --csv]
//
// CORPUS.csv: see size_corpus.h. tests/ltl/data/spot29_pattern_sizes.csv holds Spot 2.9 ltl2tgba,
// measured (ltl2tgba for the TGBA columns, ltl2tgba -B for the BA columns), for 320 pattern
// formulas. Prints, for the TGBA and the BA, the sums of states and edges of both translators and
// their ratio, how many formulas each translator gives the smaller automaton for, and how many
// formulas get a ferry TGBA with more states than ferry's BA. --each adds one line per formula.
// --csv prints instead the corpus in its own format with ferry's sizes in place of the reference's
// (how tests/ltl/data/randltl_ferry_sizes.csv, the upper bounds of size_corpus_test, is written).
// The sizes are deterministic; only the printed times vary.
#include <chrono>
#include <cstdio>
#include <iostream>
#include <string>

#include "common/errors.h"
#include "ltl/automata/formula.h"
#include "ltl/automata/translate.h"
#include "size_corpus.h"

namespace {

struct Totals {
  long ours_states = 0, ours_edges = 0, ref_states = 0, ref_edges = 0;
  int ours_smaller = 0, ref_smaller = 0;
  void add(int states, int edges, int reference_states, int reference_edges) {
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
  const std::string mode = argc == 3 ? argv[2] : "";
  if (argc < 2 || argc > 3 || (argc == 3 && mode != "--each" && mode != "--csv")) {
    std::cerr << "usage: ltl_size_table CORPUS.csv [--each | --csv]\n";
    return 2;
  }
  const bool each = mode == "--each", csv = mode == "--csv";
  try {
    const auto rows = ferry::ltl::testing::read_size_corpus(argv[1]);
    Totals tgba, ba;
    int tgba_larger_than_ba = 0;
    double seconds = 0;
    if (csv) std::printf("formula,tgba_states,tgba_edges,tgba_sets,ba_states,ba_edges\n");
    for (const auto& row : rows) {
      const ferry::ltl::ParseResult parsed = ferry::ltl::parse_formula(row.formula);
      ferry::require_input(parsed.formula.has_value(),
                           std::string(argv[1]) + ": formula '" + row.formula + "' does not parse");
      const auto start = std::chrono::steady_clock::now();
      const auto [t, b] = ferry::ltl::translate(*parsed.formula);
      const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      seconds += elapsed;
      tgba.add(t.num_states(), t.num_edges(), row.tgba_states, row.tgba_edges);
      ba.add(b.num_states(), b.num_edges(), row.ba_states, row.ba_edges);
      if (t.num_states() > b.num_states()) ++tgba_larger_than_ba;
      if (csv)
        std::printf("%s,%d,%d,%d,%d,%d\n", row.formula.c_str(), t.num_states(), t.num_edges(),
                    t.num_acceptance_sets, b.num_states(), b.num_edges());
      if (each)
        std::printf("tgba %3d/%4d/%2d ref %3d/%4d/%2d   ba %3d/%4d ref %3d/%4d   %7.1f ms   %s\n",
                    t.num_states(), t.num_edges(), t.num_acceptance_sets, row.tgba_states,
                    row.tgba_edges, row.tgba_sets, b.num_states(), b.num_edges(), row.ba_states,
                    row.ba_edges, 1000 * elapsed, row.formula.c_str());
    }
    if (csv) return 0;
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
