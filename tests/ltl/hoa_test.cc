// HOA v1 writer and reader (ltl/automata/hoa.h).
#include <fstream>
#include <iterator>
#include "ltl/automata/hoa.h"

#include <gtest/gtest.h>

#include "common/errors.h"
#include "ltl/automata/translate.h"
#include "omega_oracle.h"

namespace ferry::ltl {
namespace {

FormulaPtr parse(const std::string& text) { return *parse_formula(text).formula; }

std::string read_error(const std::string& text) {
  try {
    read_hoa(text, "in.hoa");
  } catch (const InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << "accepted:\n" << text;
  return "";
}

bool same_language(const Automaton& a, const std::string& formula) {
  return testing::intersection_is_empty(a, translate_to_ba(make_unary(Op::kNot, parse(formula)))) &&
         testing::intersection_is_empty(translate_to_ba(parse(formula)),
                                        translate_to_tgba(make_unary(Op::kNot, parse(formula)))) &&
         !testing::intersection_is_empty(a, translate_to_ba(parse(formula)));
}

TEST(HoaTest, WritesTheHeadersAndBody) {
  const std::string text = write_hoa(translate_to_ba(parse("G F a")));
  EXPECT_EQ(text,
            "HOA: v1\nname: \"G F a\"\nStates: 2\nStart: 0\nAP: 1 \"a\"\nacc-name: Buchi\n"
            "Acceptance: 1 Inf(0)\nproperties: trans-labels explicit-labels state-acc\n--BODY--\n"
            "State: 0 {0}\n[0] 0\n[!0] 1\nState: 1\n[0] 0\n[!0] 1\n--END--\n");
  const std::string tgba = write_hoa(translate_to_tgba(parse("G F a & G F b")));
  EXPECT_NE(tgba.find("Acceptance: 2 Inf(0)&Inf(1)"), std::string::npos) << tgba;
  EXPECT_NE(tgba.find("acc-name: generalized-Buchi 2"), std::string::npos) << tgba;
  EXPECT_NE(tgba.find("trans-acc"), std::string::npos) << tgba;
}

TEST(HoaTest, RoundTripsOurAutomata) {
  for (const char* f : {"G F a & G F b", "a U (b U c)", "G(a -> F b)", "F G a | G F b", "false", "true"}) {
    for (const Automaton& a : {translate_to_ba(parse(f)), translate_to_tgba(parse(f))}) {
      const Automaton back = read_hoa(write_hoa(a), "roundtrip");
      EXPECT_EQ(back.num_states(), a.num_states()) << f;
      EXPECT_EQ(back.num_edges(), a.num_edges()) << f;
      EXPECT_EQ(back.state_based_acceptance, a.state_based_acceptance) << f;
      EXPECT_EQ(write_hoa(back), write_hoa(a)) << f;
    }
  }
}

// As printed by Spot's ltl2tgba (2.x): aliases, comments, several properties, tool, a
// transition-based generalized Büchi condition; and a state-based Büchi automaton with two
// initial states written by hand in HOA syntax.
TEST(HoaTest, ReadsSpotStyleAutomata) {
  const std::string spot_tgba = R"(HOA: v1
name: "GFa & GFb"
States: 1
Start: 0
AP: 2 "a" "b"
acc-name: generalized-Buchi 2
Acceptance: 2 Inf(0)&Inf(1)
properties: trans-labels explicit-labels trans-acc complete
properties: deterministic stutter-invariant
tool: "spot" "2.11.6"
Alias: @a 0
Alias: @b 1
--BODY--
State: 0 /* the only state */
[!@a&!@b] 0
[@a&!@b] 0 {0}
[!@a&@b] 0 {1}
[@a&@b] 0 {0 1}
--END--
)";
  const Automaton tgba = read_hoa(spot_tgba, "spot.hoa");
  EXPECT_EQ(tgba.num_states(), 1);
  EXPECT_EQ(tgba.num_acceptance_sets, 2);
  EXPECT_FALSE(tgba.state_based_acceptance);
  EXPECT_TRUE(same_language(tgba, "G F a & G F b"));

  const std::string state_based = R"(HOA: v1
States: 3
Start: 0
Start: 1
AP: 1 "p"
acc-name: Buchi
Acceptance: 1 Inf(0)
--BODY--
State: 0
[0] 2
State: 1
[!0] 1
[t] 2
State: 2 {0}
[(0 | !0) & t] 2
--END--
)";
  const Automaton ba = read_hoa(state_based, "ba.hoa");
  EXPECT_TRUE(ba.state_based_acceptance);
  EXPECT_EQ(ba.num_states(), 4);  // a fresh initial state joins the two
  EXPECT_TRUE(same_language(ba, "true"));

  // Acceptance "t" and state labels.
  const Automaton all = read_hoa("HOA: v1 States: 1 Start: 0 AP: 1 \"p\" Acceptance: 0 t --BODY-- State: [0] 0 0 --END--", "x");
  EXPECT_TRUE(same_language(all, "G p"));
}

TEST(HoaTest, RejectsWhatItCannotRepresent) {
  const std::string head = "HOA: v1\nStates: 1\nStart: 0\nAP: 1 \"p\"\n";
  EXPECT_EQ(read_error(head + "Acceptance: 1 Fin(0)\n--BODY--\nState: 0\n[t] 0\n--END--\n"),
            "in.hoa:5:15: only Büchi and generalized Büchi acceptance (t or Inf(0)&Inf(1)&…) is supported, found 'Fin'");
  EXPECT_EQ(read_error(head + "Acceptance: 2 Inf(0) | Inf(1)\n--BODY--\nState: 0\n[t] 0\n--END--\n"),
            "in.hoa:5:22: disjunctive acceptance conditions are not supported");
  EXPECT_EQ(read_error(head + "Acceptance: 1 Inf(0)\n--BODY--\nState: 0\n0\n--END--\n"),
            "in.hoa:8:1: implicit labels (edges without [label]) are not supported");
  EXPECT_EQ(read_error(head + "Acceptance: 1 Inf(0)\n--BODY--\nState: 0\n[t] 0&0\n--END--\n"),
            "in.hoa:8:6: alternating automata (targets joined by '&') are not supported");
  EXPECT_EQ(read_error(head + "Acceptance: 1 Inf(0)\n--BODY--\nState: 0\n[1] 0\n--END--\n"),
            "in.hoa:8:2: proposition 1 is not declared in 'AP:'");
  EXPECT_EQ(read_error(head + "Acceptance: 1 Inf(0)\n--BODY--\nState: 0\n[t] 3\n--END--\n"),
            "in.hoa:8:5: state 3 is out of range (States: 1)");
  EXPECT_EQ(read_error(head + "Acceptance: 1 Inf(0)\n--BODY--\nState: 0\n[t] 0\nState: 0\n[t] 0\n--END--\n"),
            "in.hoa:9:8: state 0 is defined twice");
  EXPECT_EQ(read_error("HOA: v2\n"), "in.hoa:1:6: unsupported HOA version 'v2' (expected v1)");
  EXPECT_EQ(read_error(head + "Acceptance: 1 Inf(0)\n--BODY--\nState: 0\n[t] 0\n"),
            "in.hoa:9:1: missing --END--");
  EXPECT_EQ(read_error(head + "Acceptance: 1 Inf(0)\nStart-Ext: 3\n--BODY--\n--END--\n"),
            "in.hoa:6:1: unsupported header 'Start-Ext:'");
  std::string many = "HOA: v1\nStates: 1\nStart: 0\nAP: 65";
  EXPECT_EQ(read_error(many), "in.hoa:4:5: automaton has 65 atomic propositions; at most 64 are supported");
}

// Regression from fuzz_hoa_reader (tests/fuzz/regressions/fuzz_hoa_reader/huge_state_number.hoa):
// without a States: header a target numbered 999999999 made the reader allocate a billion states
// (over 1 s under ASan). Numbers beyond kMaxHoaStates are located errors now. The bound was 2^20 at
// first; state_996030_slow.hoa (a body state 996030) then took 4.8 s under ASan, so it is 2^16.
TEST(HoaRegression, StateNumbersAreBoundedBeforeAllocating) {
  const std::string head = "HOA: v1\nStart: 0\nAP: 1 \"p\"\nAcceptance: 1 Inf(0)\n--BODY--\nState: 0\n";
  EXPECT_EQ(read_error(head + "[0] 999999999\n--END--\n"), "in.hoa:7:5: state 999999999 is beyond the 65536 states supported");
  EXPECT_EQ(read_error(head + "[0] 996030\n--END--\n"), "in.hoa:7:5: state 996030 is beyond the 65536 states supported");
  EXPECT_EQ(read_error("HOA: v1\nStates: 2000000\n"), "in.hoa:2:9: States: 2000000 is more than the 65536 states supported");
}

// Regression from fuzz_hoa_reader (tests/fuzz/regressions/fuzz_hoa_reader/repeated_ap_header.hoa):
// every AP: header appended its propositions, so repeated headers passed the 64-proposition limit
// that each one checked alone, and writing the automaton back hit an internal invariant. HOA v1
// allows these headers once.
TEST(HoaRegression, OnceOnlyHeadersAreRejectedWhenRepeated) {
  const std::string head = "HOA: v1\nStates: 1\nStart: 0\nAP: 40";
  std::string names;
  for (int i = 0; i < 40; ++i) names += " \"p" + std::to_string(i) + "\"";
  EXPECT_EQ(read_error(head + names + "\nAP: 40" + names + "\n"), "in.hoa:5:1: header 'AP:' given twice");
  EXPECT_EQ(read_error("HOA: v1\nStates: 1\nStates: 1\n"), "in.hoa:3:1: header 'States:' given twice");
  EXPECT_EQ(read_error("HOA: v1\nAcceptance: 0 t\nAcceptance: 0 t\n"), "in.hoa:3:1: header 'Acceptance:' given twice");
}

}  // namespace
}  // namespace ferry::ltl

namespace ferry::ltl {
namespace {
// Regression from fuzz_hoa_reader (tests/fuzz/regressions/fuzz_hoa_reader/false_guard_edge.hoa): an
// edge labelled [0 & !0] was kept by the reader but dropped by the writer, so a round trip changed
// the automaton's edge count.
TEST(HoaRegression, EdgesLabelledFalseAreDroppedOnReading) {
  const std::string path = std::string(FERRY_SOURCE_DIR) + "/tests/fuzz/regressions/fuzz_hoa_reader/false_guard_edge.hoa";
  std::ifstream in(path);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  ASSERT_FALSE(text.empty()) << path;
  const Automaton a = read_hoa(text, path);
  EXPECT_EQ(a.out[0].size(), 1u);  // only [1] 1 remains in state 0
  const Automaton again = read_hoa(write_hoa(a), "again.hoa");
  EXPECT_EQ(again.num_states(), a.num_states());
  EXPECT_EQ(again.num_edges(), a.num_edges());
}
}  // namespace
}  // namespace ferry::ltl
