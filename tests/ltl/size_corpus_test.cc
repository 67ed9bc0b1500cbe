// Automaton sizes over the corpora of size_corpus.h: the 320 pattern formulas with Spot 2.9's sizes
// (tests/ltl/data/spot29_pattern_sizes.csv: Spot 2.9 ltl2tgba, measured), 999 randltl formulas with
// Spot 2.9's sizes (randltl_spot29_sizes.csv) and ferry's as upper bounds (randltl_ferry_sizes.csv,
// written by ltl_size_table --csv), and 300 seeded random formulas with upper bounds
// (random_formula_sizes.csv, written by ltl_random_corpus, see random_corpus.cc). How the Spot
// files were measured: docs/ltl_translator.md. Language correctness is crosscheck_test's business.
#include <gtest/gtest.h>

#include <cstdio>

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

// The translation of row.formula is no larger than the sizes recorded in `row`, and its TGBA has
// no more states than its BA.
Translation expect_within_recorded_sizes(const testing::SizedFormula& row) {
  Translation t = translate(parse(row.formula));
  EXPECT_LE(t.tgba.num_states(), row.tgba_states) << row.formula;
  EXPECT_LE(t.tgba.num_edges(), row.tgba_edges) << row.formula;
  EXPECT_LE(t.ba.num_states(), row.ba_states) << row.formula;
  EXPECT_LE(t.ba.num_edges(), row.ba_edges) << row.formula;
  EXPECT_LE(t.tgba.num_states(), t.ba.num_states()) << row.formula;
  return t;
}

TEST(SizeCorpusTest, RandomFormulasStayWithinTheirRecordedSizes) {
  const auto rows = corpus("random_formula_sizes.csv");
  EXPECT_EQ(rows.size(), 300u);
  for (const testing::SizedFormula& row : rows) expect_within_recorded_sizes(row);
}

TEST(SizeCorpusTest, RandltlFormulasStayWithinTheirRecordedSizes) {
  const auto spot = corpus("randltl_spot29_sizes.csv");
  const auto bounds = corpus("randltl_ferry_sizes.csv");
  ASSERT_EQ(spot.size(), 999u);
  ASSERT_EQ(bounds.size(), spot.size());
  long tgba_states = 0, ba_states = 0, spot_tgba_states = 0, spot_ba_states = 0;
  for (size_t i = 0; i < spot.size(); ++i) {
    ASSERT_EQ(bounds[i].formula, spot[i].formula) << "line " << i + 2;
    const Translation t = expect_within_recorded_sizes(bounds[i]);
    tgba_states += t.tgba.num_states();
    ba_states += t.ba.num_states();
    spot_tgba_states += spot[i].tgba_states;
    spot_ba_states += spot[i].ba_states;
  }
  EXPECT_EQ(spot_tgba_states, 6291);  // the corpus is the one measured
  // Informative: the per-formula bounds above are what can fail; the ratios are in the docs.
  std::printf("randltl set: TGBA %ld states vs Spot's %ld, BA %ld vs %ld\n", tgba_states,
              spot_tgba_states, ba_states, spot_ba_states);
}

}  // namespace
}  // namespace ferry::ltl
