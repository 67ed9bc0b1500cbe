#pragma once
// Corpora of formulas with automaton sizes, one CSV line per formula:
// formula,tgba_states,tgba_edges,tgba_sets,ba_states,ba_edges (tests/ltl/data/*.csv). Read by the
// size table tool (size_table.cc) and size_corpus_test.cc.
#include <string>
#include <vector>

namespace ferry::ltl::testing {

struct SizedFormula {
  std::string formula;
  int tgba_states = 0, tgba_edges = 0, tgba_sets = 0, ba_states = 0, ba_edges = 0;
};

/// The rows after the header line. Throws InputError naming the file and line of a bad row. The
/// formula may contain commas: the five numbers are the last fields.
std::vector<SizedFormula> read_size_corpus(const std::string& path);

}  // namespace ferry::ltl::testing
