// Translator sizes and input checks (ltl/automata/translate.h). Language correctness is the business of
// crosscheck_test.cc; here: the size targets of the brief, the error paths and the guard algebra.
#include "ltl/automata/translate.h"

#include <gtest/gtest.h>

#include <random>

#include "common/errors.h"
#include "ltl/automata/guard_algebra.h"
#include "lasso_evaluator.h"
#include "ltl/automata/reduce.h"
#include "ltl/automata/rewrite.h"
#include "ltl/automata/wdba.h"
#include "omega_oracle.h"
#include "random_formulas.h"

namespace ferry::ltl {
namespace {

FormulaPtr parse(const std::string& text) { return *parse_formula(text).formula; }

std::string gf_conjunction(int n) {
  std::string text;
  for (int i = 1; i <= n; ++i) text += (i > 1 ? " & G F p" : "G F p") + std::to_string(i);
  return text;
}

TEST(TranslateTest, PaperFormulaIsSmall) {
  const FormulaPtr phi = parse("G F (red & F blue) & G F (green & F yellow) & G F (goal1 & F goal2)");
  const Automaton tgba = translate_to_tgba(phi);
  const Automaton ba = translate_to_ba(phi);
  EXPECT_EQ(tgba.num_states(), 1);
  EXPECT_EQ(tgba.num_acceptance_sets, 6);
  EXPECT_LE(ba.num_states(), 7);
  EXPECT_TRUE(ba.state_based_acceptance);
  EXPECT_EQ(tgba.propositions, (std::vector<std::string>{"blue", "goal1", "goal2", "green", "red", "yellow"}));
  // A word visiting every region in turn is accepted; one that stops at goal1 is not.
  testing::Lasso tour{{}, {{"red"}, {"blue"}, {"green"}, {"yellow"}, {"goal1"}, {"goal2"}}};
  testing::Lasso stuck{{{"red"}, {"blue"}}, {{"goal1"}}};
  EXPECT_TRUE(testing::accepts(ba, tour));
  EXPECT_FALSE(testing::accepts(ba, stuck));
}

TEST(TranslateTest, GeneralizedBuchiConjunctionsNeedNPlusOneStates) {
  for (int n = 1; n <= 10; ++n) {
    const FormulaPtr f = parse(gf_conjunction(n));
    EXPECT_EQ(translate_to_tgba(f).num_states(), 1) << n;
    EXPECT_EQ(translate_to_ba(f).num_states(), n + 1) << n;
  }
}

TEST(TranslateTest, TgbaIsNeverLargerThanTheBa) {
  // Seeded random formulas of every operator (the cross-check's generator), both polarities.
  std::mt19937_64 rng(20261217);
  for (int i = 0; i < 200; ++i) {
    const FormulaPtr f = testing::random_formula(rng, 4 + i % 12, 3);
    for (const FormulaPtr& g : {f, make_unary(Op::kNot, f)}) {
      const Automaton tgba = translate_to_tgba(g), ba = translate_to_ba(g);
      EXPECT_LE(tgba.num_states(), ba.num_states()) << g->to_string();
      EXPECT_FALSE(tgba.state_based_acceptance);
    }
  }
}

TEST(TranslateTest, ObligationFormulasGetTheirMinimalWeakDeterministicAutomaton) {
  EXPECT_TRUE(is_syntactic_obligation(simplify(parse("G !p0 | F(p0 & F p1)"))));
  EXPECT_TRUE(is_syntactic_obligation(simplify(parse("F p0 <-> F p1"))));
  EXPECT_FALSE(is_syntactic_obligation(simplify(parse("G F p0"))));
  EXPECT_FALSE(is_syntactic_obligation(simplify(parse("G(p0 -> F p1)"))));
  // (formula, BA states): the minimal WDBA's sizes (Spot 2.9 ltl2tgba -B gives the same).
  const std::pair<const char*, int> expected[] = {
      {"G !p0 | F(p0 & F p1)", 3}, {"F p0 <-> F p1", 4}, {"!(F p0 <-> F p1)", 3},
      {"F(p0 & X F p1) -> (!p0 U p2)", 3}};
  for (const auto& [text, states] : expected) {
    const Automaton ba = translate_to_ba(parse(text));
    EXPECT_EQ(ba.num_states(), states) << text;
    const Automaton not_ba = translate_to_ba(make_unary(Op::kNot, parse(text)));
    EXPECT_TRUE(testing::intersection_is_empty(ba, not_ba)) << text;
  }
}

TEST(TranslateTest, ClassicFamiliesHaveTheirKnownSizes) {
  // (formula, BA states): response 2, U-chain n, F-conjunction 2^n (LTL2BA's sizes or better).
  const std::pair<const char*, int> expected[] = {
      {"G(p -> F q)", 2},        {"p1 U (p2 U (p3 U p4))", 4}, {"F p & F q & F r", 8},
      {"F G p", 2},              {"G p", 1},                   {"F p", 2},
      {"true", 1},               {"p U q", 2},                 {"G(p -> X q)", 2},
      {"F G p & F G q & F G r", 2}};
  for (const auto& [text, states] : expected)
    EXPECT_EQ(translate_to_ba(parse(text)).num_states(), states) << text;
}

TEST(TranslateTest, UnsatisfiableFormulasGiveTheEmptyAutomaton) {
  for (const char* text : {"false", "a & !a", "F a & G !a", "G F a & F G !a", "X(a & !a)"}) {
    const Automaton ba = translate_to_ba(parse(text));
    EXPECT_EQ(ba.num_states(), 1) << text;
    EXPECT_EQ(ba.num_edges(), 0) << text;
  }
}

TEST(TranslateTest, OptionsChangeSizeNotLanguage) {
  const FormulaPtr f = parse("G F (a & F b) & G(c -> F a)");
  TranslateOptions plain;
  plain.simplify = false;
  plain.reduce = false;
  const Automaton small = translate_to_ba(f), large = translate_to_ba(f, plain);
  EXPECT_LT(small.num_states(), large.num_states());
  const Automaton not_small = translate_to_ba(make_unary(Op::kNot, f));
  EXPECT_TRUE(testing::intersection_is_empty(large, not_small));
  EXPECT_FALSE(testing::intersection_is_empty(large, small));
}

TEST(TranslateTest, DegeneralizationOfNoAcceptanceSetsMakesEveryStateAccepting) {
  const Automaton ba = translate_to_ba(parse("G(a -> X !a)"));
  for (int s = 0; s < ba.num_states(); ++s) EXPECT_TRUE(ba.accepting[s]);
}

TEST(TranslateTest, RejectsMoreThan64Propositions) {
  std::string text = "p0";
  for (int i = 1; i < 65; ++i) text += " & F p" + std::to_string(i);
  try {
    translate_to_tgba(parse(text));
    FAIL() << "65 propositions accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("65 atomic propositions; at most 64"), std::string::npos) << e.what();
  }
  std::string sixty_four = "p0";
  for (int i = 1; i < 64; ++i) sixty_four += " & p" + std::to_string(i);
  EXPECT_EQ(translate_to_ba(parse(sixty_four)).propositions.size(), 64u);
}

TEST(TranslateTest, TheStateBudgetEndsInAClearError) {
  // F p0 & … & F p13 needs 2^14 states, and its first state 2^14 edges; the default budget stops
  // the tableau at 4096.
  std::string text = "F p0";
  for (int i = 1; i < 14; ++i) text += " & F p" + std::to_string(i);
  try {
    translate_to_tgba(parse(text));
    ADD_FAILURE() << "no error";
  } catch (const InputError& error) {
    EXPECT_NE(std::string(error.what()).find("needs more than 4096 edges from one automaton state"),
              std::string::npos)
        << error.what();
  }
  // A smaller budget refuses a smaller formula; one within it translates.
  TranslateOptions tight;
  tight.max_states = 7;
  EXPECT_THROW(translate_to_ba(parse("F p0 & F p1 & F p2"), tight), InputError);
  EXPECT_THROW(translate_to_ba(parse("G(p0 | p1 | p2 | p3 | p4 | p5 | p6 | p7)"), tight), InputError);
  EXPECT_EQ(translate_to_ba(parse("F p0 & F p1"), tight).num_states(), 4);
}

TEST(TranslateTest, RejectsMoreThan32Eventualities) {
  std::string text = "G F p0";
  for (int i = 1; i < 33; ++i) text += " & G F p" + std::to_string(i);
  EXPECT_THROW(translate_to_tgba(parse(text)), InputError);
}

// Guards are DNFs over the propositions; every operation must agree with the truth table.
TEST(GuardAlgebra, OperationsAgreeWithTheTruthTable) {
  std::mt19937_64 rng(7);  // fixed seed: reproducible guards
  constexpr int kProps = 5;
  auto random_guard = [&] {
    Guard g;
    const int cubes = static_cast<int>(rng() % 4);
    for (int c = 0; c < cubes; ++c) {
      Cube cube;
      for (int p = 0; p < kProps; ++p) {
        const auto roll = rng() % 3;  // absent, positive, negative
        if (roll == 1) cube.positive |= PropSet{1} << p;
        if (roll == 2) cube.negative |= PropSet{1} << p;
      }
      g.cubes.push_back(cube);
    }
    return g;
  };
  for (int trial = 0; trial < 2000; ++trial) {
    const Guard a = random_guard(), b = random_guard();
    const Guard both = conjoin(a, b), either = disjoin(a, b), not_a = negate(a), a_not_b = subtract(a, b);
    bool a_implies_b = true, overlap = false;
    for (PropSet v = 0; v < (PropSet{1} << kProps); ++v) {
      const bool in_a = a.matches(v), in_b = b.matches(v);
      ASSERT_EQ(both.matches(v), in_a && in_b) << "trial " << trial;
      ASSERT_EQ(either.matches(v), in_a || in_b) << "trial " << trial;
      ASSERT_EQ(not_a.matches(v), !in_a) << "trial " << trial;
      ASSERT_EQ(a_not_b.matches(v), in_a && !in_b) << "trial " << trial;
      ASSERT_EQ(simplify_guard(a).matches(v), in_a) << "trial " << trial;
      a_implies_b = a_implies_b && (!in_a || in_b);
      overlap = overlap || (in_a && in_b);
    }
    ASSERT_EQ(implies(a, b), a_implies_b) << "trial " << trial;
    ASSERT_EQ(intersects(a, b), overlap) << "trial " << trial;
  }
}

TEST(ReduceTest, SccsFollowEdges) {
  const Automaton a = translate_to_tgba(parse("a U (G b)"));
  const SccDecomposition scc = strongly_connected_components(a);
  for (int s = 0; s < a.num_states(); ++s)
    for (const Transition& e : a.out[s]) EXPECT_LE(scc.component[e.target], scc.component[s]);
}

// Two states over {p}: 0 loops on true in set 0 and reads p to 1; 1 loops on p in set 0. State 0
// simulates 1 (it reads everything 1 reads, with the same marks, staying where it simulates), not
// conversely (1 cannot read !p). The edge 0 -p-> 1 is a little brother of the loop and goes.
TEST(ReduceTest, SimulationPrunesEdgesTowardSimulatedStates) {
  Automaton a;
  a.propositions = {"p"};
  a.num_acceptance_sets = 1;
  const Cube p{1, 0};
  a.out = {{Transition{0, Guard::always(), 1U}, Transition{1, Guard{{p}}, 1U}},
           {Transition{1, Guard{{p}}, 1U}}};
  const std::vector<std::vector<bool>> simulates = direct_simulation(a);
  EXPECT_TRUE(simulates[1][0]);
  EXPECT_FALSE(simulates[0][1]);
  const Automaton reduced = remove_useless_states(reduce_by_simulation(a));
  EXPECT_EQ(reduced.num_states(), 1);
  EXPECT_EQ(reduced.num_edges(), 1);
  // Without the mark on 0's loop, 0 still simulates 1 (through its edge to 1, which lies on no
  // cycle and so counts as fully marked), and 1 still cannot read !p.
  a.out[0][0].marks = 0;
  EXPECT_TRUE(direct_simulation(a)[1][0]);
  EXPECT_FALSE(direct_simulation(a)[0][1]);
}

// Over {a, b}, two sets: 0 loops on a (no mark), reads a to 1 and !a to 2; 1 loops on a & b in set 0
// and reads !a to 2; 2 loops on true in both sets (the language a U !a). Neither 0 nor 1 is on an
// accepting cycle, so the marks of their loops are free, as are those of the transient edge 0 -a-> 1.
// With the loops unmarked, 0 strictly simulates 1 and its loop dominates the edge to 1: 1 goes. With
// the transient edge fully marked (and the loops' marks kept), that edge is what lets 0 simulate 1,
// and it stays.
TEST(ReduceTest, FreeMarksClearedLetSimulationPruneMore) {
  Automaton a;
  a.propositions = {"a", "b"};
  a.num_acceptance_sets = 2;
  const Guard is_a{{Cube{1, 0}}}, not_a{{Cube{0, 1}}}, a_and_b{{Cube{3, 0}}};
  a.out = {{Transition{0, is_a, 0}, Transition{1, is_a, 0}, Transition{2, not_a, 0}},
           {Transition{1, a_and_b, 1U}, Transition{2, not_a, 0}},
           {Transition{2, Guard::always(), 3U}}};
  const Automaton marked = remove_useless_states(reduce_by_simulation(a, FreeMarks::kAll));
  const Automaton unmarked = remove_useless_states(reduce_by_simulation(a, FreeMarks::kNone));
  EXPECT_EQ(marked.num_states(), 3);
  EXPECT_EQ(unmarked.num_states(), 2);
  for (const Automaton* reduced : {&marked, &unmarked}) {
    EXPECT_TRUE(testing::accepts(*reduced, testing::Lasso{{{"a", "b"}, {"a"}}, {{}}}));
    EXPECT_FALSE(testing::accepts(*reduced, testing::Lasso{{}, {{"a", "b"}}}));
  }
}

// Over {p}: 0 reads true to 1 and to 2; 1 reads p, 2 reads !p to 3, which loops on true in set 0.
// 1 and 2 are reached the same way (reverse simulation both ways) though they read different
// letters (no direct simulation): the quotient has 3 states and accepts every word, as before.
TEST(ReduceTest, ReverseSimulationMergesStatesWithTheSamePast) {
  Automaton a;
  a.propositions = {"p"};
  a.num_acceptance_sets = 1;
  const Guard p{{Cube{1, 0}}}, not_p{{Cube{0, 1}}};
  a.out = {{Transition{1, Guard::always(), 0}, Transition{2, Guard::always(), 0}},
           {Transition{3, p, 0}},
           {Transition{3, not_p, 0}},
           {Transition{3, Guard::always(), 1U}}};
  const std::vector<std::vector<bool>> reverse = reverse_simulation(a);
  EXPECT_TRUE(reverse[1][2]);
  EXPECT_TRUE(reverse[2][1]);
  EXPECT_FALSE(reverse[0][1]);  // only the initial state stands for the initial state
  EXPECT_FALSE(reverse[3][1]);  // 3 is reached after two letters, 1 after one
  EXPECT_FALSE(direct_simulation(a)[1][2]);
  const Automaton reduced = reduce_by_reverse_simulation(a);
  EXPECT_EQ(reduced.num_states(), 3);
  EXPECT_TRUE(testing::accepts(reduced, testing::Lasso{{{"p"}, {}}, {{}}}));
  EXPECT_TRUE(testing::accepts(reduced, testing::Lasso{{{}, {}}, {{"p"}}}));
}

// Over {p}: the initial state 0 reads p to 1 and !p to 2; 1 loops on p (no mark) and reads !p to 2;
// 2 loops on true in set 0 (the language F !p). 0 and 1 read the same letters toward the same
// targets, 0 lies on no cycle: it goes, and 1 becomes initial. Direct simulation cannot merge them:
// 0's edges are transient (fully marked), 1's loop is not marked.
TEST(ReduceTest, TransientStatesMergeWithCyclicStatesOfTheSameEdges) {
  Automaton a;
  a.propositions = {"p"};
  a.num_acceptance_sets = 1;
  const Guard p{{Cube{1, 0}}}, not_p{{Cube{0, 1}}};
  a.out = {{Transition{1, p, 0}, Transition{2, not_p, 0}},
           {Transition{1, p, 0}, Transition{2, not_p, 0}},
           {Transition{2, Guard::always(), 1U}}};
  EXPECT_FALSE(direct_simulation(a)[0][1]);
  const Automaton merged = merge_transient_states(a);
  EXPECT_EQ(merged.num_states(), 2);
  EXPECT_TRUE(testing::accepts(merged, testing::Lasso{{{"p"}, {}}, {{"p"}}}));
  EXPECT_TRUE(testing::accepts(merged, testing::Lasso{{}, {{}}}));
  EXPECT_FALSE(testing::accepts(merged, testing::Lasso{{}, {{"p"}}}));
  // A state on a cycle is never redirected: 1 and 2 stay apart when 0 is gone.
  EXPECT_EQ(merge_transient_states(merged).num_states(), 2);
}

// One state over {p, q}: p & q loops in sets 0 and 1, p & !q in set 0 only, !p in set 2 only.
// Set 1 is never seen without set 0, so set 0 goes; sets 1 and 2 stay (renumbered 0 and 1).
TEST(ReduceTest, RedundantAcceptanceSetsAreDropped) {
  Automaton a;
  a.propositions = {"p", "q"};
  a.num_acceptance_sets = 3;
  a.out = {{Transition{0, Guard{{Cube{3, 0}}}, 3U}, Transition{0, Guard{{Cube{1, 2}}}, 1U},
            Transition{0, Guard{{Cube{0, 1}}}, 4U}}};
  const Automaton reduced = remove_redundant_acceptance_sets(a);
  EXPECT_EQ(reduced.num_acceptance_sets, 2);
  EXPECT_EQ(reduced.out[0][0].marks, 1U);
  EXPECT_EQ(reduced.out[0][1].marks, 0U);
  EXPECT_EQ(reduced.out[0][2].marks, 2U);
}

// State 0 reads p to 1 or !p to 2. 1 loops on true, in set 0 on q; 2 loops on true, in set 1 on
// r (set 0 on all of 2's loops, set 1 on all of 1's). Each component needs one set: they share it.
TEST(ReduceTest, ComponentsShareAcceptanceSets) {
  Automaton a;
  a.propositions = {"p", "q", "r"};
  a.num_acceptance_sets = 2;
  const Guard p{{Cube{1, 0}}}, not_p{{Cube{0, 1}}}, q{{Cube{2, 0}}}, not_q{{Cube{0, 2}}},
      r{{Cube{4, 0}}}, not_r{{Cube{0, 4}}};
  a.out = {{Transition{1, p, 0}, Transition{2, not_p, 0}},
           {Transition{1, q, 3U}, Transition{1, not_q, 2U}},
           {Transition{2, r, 3U}, Transition{2, not_r, 1U}}};
  const Automaton shared = share_acceptance_sets(a);
  EXPECT_EQ(shared.num_acceptance_sets, 1);
  EXPECT_EQ(shared.out[1][0].marks, 1U);
  EXPECT_EQ(shared.out[1][1].marks, 0U);
  EXPECT_EQ(shared.out[2][0].marks, 1U);
  EXPECT_EQ(shared.out[2][1].marks, 0U);
  // Same language: p q^ω and !p r^ω are accepted, p (!q)^ω is not.
  EXPECT_TRUE(testing::accepts(shared, testing::Lasso{{{"p"}}, {{"q"}}}));
  EXPECT_TRUE(testing::accepts(shared, testing::Lasso{{{}}, {{"r"}}}));
  EXPECT_FALSE(testing::accepts(shared, testing::Lasso{{{"p"}}, {{"r"}}}));
}

}  // namespace
}  // namespace ferry::ltl
