// Parser and printer of ltl/automata/formula.h: both syntaxes, Spot's precedences, located diagnostics,
// bounded recursion, printing that parses back to the same formula.
#include "ltl/automata/formula.h"

#include <gtest/gtest.h>

#include <random>

#include "random_formulas.h"

namespace ferry::ltl {
namespace {

FormulaPtr parse(const std::string& text) {
  ParseResult r = parse_formula(text);
  EXPECT_TRUE(r.formula) << text << ": " << (r.diagnostics.empty() ? "" : r.diagnostics[0].to_string());
  return r.formula ? *r.formula : make_false();
}

std::string error_of(const std::string& text) {
  ParseResult r = parse_formula(text);
  EXPECT_FALSE(r.formula) << text;
  return r.diagnostics.empty() ? "" : r.diagnostics[0].to_string();
}

TEST(FormulaTest, ReadsSpotOperatorsWithSpotPrecedence) {
  EXPECT_TRUE(equal(*parse("a & b | c"), *make_or(make_and(make_atom("a"), make_atom("b")), make_atom("c"))));
  EXPECT_TRUE(equal(*parse("a | b & c"), *make_or(make_atom("a"), make_and(make_atom("b"), make_atom("c")))));
  EXPECT_TRUE(equal(*parse("a -> b -> c"), *parse("a -> (b -> c)")));  // right associative
  EXPECT_TRUE(equal(*parse("a U b U c"), *parse("a U (b U c)")));      // right associative
  EXPECT_TRUE(equal(*parse("F a U b"), *parse("(F a) U b")));           // prefix binds tighter
  EXPECT_TRUE(equal(*parse("a U b & c"), *parse("(a U b) & c")));       // U binds tighter than &
  EXPECT_TRUE(equal(*parse("a xor b | c"), *parse("(a xor b) | c")));   // xor tighter than |
  EXPECT_TRUE(equal(*parse("a & b xor c"), *parse("(a & b) xor c")));   // & tighter than xor
  EXPECT_TRUE(equal(*parse("a <-> b -> c"), *parse("a <-> (b -> c)")));
  EXPECT_TRUE(equal(*parse("GFa"), *parse("G F a")));
  EXPECT_TRUE(equal(*parse("a && b || !c"), *parse("(a & b) | !c")));
  EXPECT_EQ(parse("1")->op(), Op::kTrue);
  EXPECT_EQ(parse("false")->op(), Op::kFalse);
  EXPECT_EQ(parse("a W b")->op(), Op::kWeakUntil);
  EXPECT_EQ(parse("a M b")->op(), Op::kStrongRelease);
  EXPECT_EQ(parse("a R b")->op(), Op::kRelease);
  EXPECT_EQ(parse("X a")->op(), Op::kNext);
}

TEST(FormulaTest, ReadsSpinSyntax) {
  EXPECT_TRUE(equal(*parse("[]<>p && <>[]q"), *parse("G F p & F G q")));
  EXPECT_TRUE(equal(*parse("p V q"), *parse("p R q")));
  EXPECT_TRUE(equal(*parse("[](p -> <>q)"), *parse("G(p -> F q)")));
}

TEST(FormulaTest, ReadsPropositionNames) {
  const FormulaPtr f = parse("goal_1 & r2.d2 & agent@room & \"Red Light\" & \"G\"");
  EXPECT_EQ(atomic_propositions(f),
            (std::vector<std::string>{"G", "Red Light", "agent@room", "goal_1", "r2.d2"}));
  EXPECT_EQ(parse("\"a\\\"b\"")->name(), "a\"b");
}

TEST(FormulaTest, PrintsWhatItReadsBack) {
  std::mt19937_64 rng(7);
  for (int i = 0; i < 500; ++i) {
    const FormulaPtr f = testing::random_formula(rng, 1 + static_cast<int>(rng() % 20), 3);
    const FormulaPtr again = parse(f->to_string());
    EXPECT_TRUE(equal(*f, *again)) << f->to_string() << " read back as " << again->to_string();
  }
  const FormulaPtr quoted = parse("\"X\" U \"a b\"");
  EXPECT_EQ(quoted->to_string(), "\"X\" U \"a b\"");
  EXPECT_TRUE(equal(*parse(quoted->to_string()), *quoted));
}

TEST(FormulaTest, ReportsLocatedErrors) {
  EXPECT_EQ(error_of("G (a & "), "1:8: expected formula");
  EXPECT_EQ(error_of("a &\n  & b"), "2:3: expected formula but found '&'");
  EXPECT_EQ(error_of("(a | b"), "1:7: missing ')' for the '(' at 1:1");
  EXPECT_EQ(error_of("a b"), "1:3: unexpected 'b' after a complete formula");
  EXPECT_EQ(error_of("a)"), "1:2: unmatched ')'");
  EXPECT_EQ(error_of("a # b"), "1:3: unexpected character '#'");
  EXPECT_EQ(error_of("\"open"), "1:1: unterminated double-quoted proposition");
  EXPECT_EQ(error_of("Q a"), "1:1: unexpected character 'Q'");
  EXPECT_EQ(error_of(""), "1:1: expected formula");
  EXPECT_EQ(error_of("12"), "1:1: a proposition must start with a lowercase letter or '_'");
}

TEST(FormulaTest, DeepNestingIsAnErrorNotACrash) {
  for (const char* op : {"!", "X ", "G ", "("}) {
    std::string text;
    for (int i = 0; i < 10000; ++i) text += op;
    text += "a";
    const std::string message = error_of(text);
    EXPECT_NE(message.find("nested more than 1000 levels"), std::string::npos) << message;
  }
  std::string chain = "a";
  for (int i = 0; i < 10000; ++i) chain += " U a";
  EXPECT_NE(error_of(chain).find("nested more than"), std::string::npos);
  // Long flat conjunctions are not nesting.
  std::string flat = "a0";
  for (int i = 1; i < 3000; ++i) flat += " & a" + std::to_string(i);
  EXPECT_EQ(parse(flat)->children().size(), 3000u);
  // Moderate depth is fine.
  std::string moderate;
  for (int i = 0; i < 300; ++i) moderate += "X ";
  EXPECT_EQ(parse(moderate + "a")->size(), 301);
}

TEST(FormulaTest, ConjunctionsAreCanonical) {
  EXPECT_TRUE(equal(*parse("b & a & b"), *parse("a & b")));
  EXPECT_TRUE(equal(*parse("(a & b) & c"), *parse("a & (b & c)")));
  EXPECT_EQ(parse("a & true")->op(), Op::kAtom);
  EXPECT_EQ(parse("a & false")->op(), Op::kFalse);
  EXPECT_EQ(parse("a | true")->op(), Op::kTrue);
  EXPECT_EQ(parse("!!a")->op(), Op::kAtom);
  EXPECT_EQ(parse("a & b")->hash(), parse("b & a")->hash());
}

}  // namespace
}  // namespace ferry::ltl
