// Automaton sizes over two corpora (size_corpus.h): the 320 pattern formulas with Spot 2.9's sizes
// (tests/ltl/data/spot29_pattern_sizes.csv: Spot 2.9 ltl2tgba, measured) and 300 seeded random
// formulas with upper bounds (tests/ltl/data/random_formula_sizes.csv, written by
// ltl_random_corpus, see random_corpus.cc). Language correctness is crosscheck_test's business.
#include <gtest/gtest.h>

#include "ltl/automata/translate.h"
#include "size_corpus.h"

namespace ferry::ltl {
namespace {

std::vector<testing::SizedFormula> corpus(const std::string& name) {
  return testing::read_size_corpus(std::string(FERRY_SOURCE_DIR) + "/tests/ltl/data/" + name);
}

FormulaPtr parse(const std::string& text) { return *parse_formula(text).formula; }

TEST(SizeCorpusTest, PatternFormulasAreWithinTenPercentOfSpot) {
  long tgba_states = 0, ba_states = 0, spot_tgba_states = 0, spot_ba_states = 0;
  for (const testing::SizedFormula& row : corpus("spot29_pattern_sizes.csv")) {
    const FormulaPtr f = parse(row.formula);
    const auto [tgba, ba] = translate(f);
    EXPECT_LE(tgba.num_states(), ba.num_states()) << row.formula;
    tgba_states += tgba.num_states();
    ba_states += ba.num_states();
    spot_tgba_states += row.tgba_states;
    spot_ba_states += row.ba_states;
  }
  EXPECT_EQ(spot_tgba_states, 1128);  // the corpus is the one measured
  EXPECT_LE(10 * tgba_states, 11 * spot_tgba_states) << tgba_states << " vs Spot's " << spot_tgba_states;
  EXPECT_LE(10 * ba_states, 11 * spot_ba_states) << ba_states << " vs Spot's " << spot_ba_states;
}

TEST(SizeCorpusTest, RandomFormulasStayWithinTheirRecordedSizes) {
  const auto rows = corpus("random_formula_sizes.csv");
  EXPECT_EQ(rows.size(), 300u);
  for (const testing::SizedFormula& row : rows) {
    const FormulaPtr f = parse(row.formula);
    const auto [tgba, ba] = translate(f);
    EXPECT_LE(tgba.num_states(), row.tgba_states) << row.formula;
    EXPECT_LE(tgba.num_edges(), row.tgba_edges) << row.formula;
    EXPECT_LE(ba.num_states(), row.ba_states) << row.formula;
    EXPECT_LE(ba.num_edges(), row.ba_edges) << row.formula;
    EXPECT_LE(tgba.num_states(), ba.num_states()) << row.formula;
  }
}

}  // namespace
}  // namespace ferry::ltl
