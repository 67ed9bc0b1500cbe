// Rewriting (ltl/automata/rewrite.h): the rules named in the header, and equivalence of every rewritten
// formula with its original on random lassos judged by the independent evaluator.
#include "ltl/automata/rewrite.h"

#include <gtest/gtest.h>

#include <random>

#include "lasso_evaluator.h"
#include "ltl/automata/containment.h"
#include "random_formulas.h"

namespace ferry::ltl {
namespace {

FormulaPtr parse(const std::string& text) { return *parse_formula(text).formula; }
std::string simplified(const std::string& text) { return simplify(parse(text))->to_string(); }

TEST(RewriteTest, AppliesTheDocumentedRules) {
  EXPECT_EQ(simplified("F F a"), "F a");
  EXPECT_EQ(simplified("G G a"), "G a");
  EXPECT_EQ(simplified("F G F a"), "G F a");
  EXPECT_EQ(simplified("X G F a"), "G F a");
  EXPECT_EQ(simplified("G F (a & F b)"), parse("G F a & G F b")->to_string());
  EXPECT_EQ(simplified("G F a | G F b"), "G F(a | b)");
  EXPECT_EQ(simplified("F G a & F G b"), parse("F G(a & b)")->to_string());
  EXPECT_EQ(simplified("a U F b"), "F b");
  EXPECT_EQ(simplified("a R G b"), "G b");
  EXPECT_EQ(simplified("a & !a"), "false");
  EXPECT_EQ(simplified("F a & G F a"), "G F a");
  EXPECT_EQ(simplified("!(a U b)"), "!a R !b");
  EXPECT_EQ(simplified("a W b"), "b R (a | b)");
  EXPECT_EQ(simplified("G(a -> F b)"), "G(!a | F b)");
  EXPECT_EQ(simplified("true U a"), "F a");
  EXPECT_EQ(simplified("false R a"), "G a");
  EXPECT_EQ(simplified("G a | a U b"), "b R (a | b)");
  EXPECT_EQ(simplified("F a & a R b"), parse("b U (a & b)")->to_string());
  EXPECT_EQ(simplified("F G a | F G b"), "F(G a | G b)");
  // The paper's φ becomes six G F conjuncts (one-state TGBA).
  const FormulaPtr phi = simplify(parse("G F (red & F blue) & G F (green & F yellow) & G F (goal1 & F goal2)"));
  ASSERT_EQ(phi->op(), Op::kAnd);
  EXPECT_EQ(phi->children().size(), 6u);
  for (const FormulaPtr& c : phi->children()) EXPECT_TRUE(c->op() == Op::kGlobally && c->child(0)->op() == Op::kFinally);
}

std::string simplified_by_language(const std::string& text) {
  return simplify_by_language(parse(text))->to_string();
}

TEST(RewriteTest, LanguageChecksCollapseTautologiesAndContradictions) {
  // Tautologies and contradictions that the syntactic rules keep (found by ltlcross against Spot).
  EXPECT_EQ(simplified_by_language("((X p0) U (X p1)) | !(X(p0 U p1))"), "true");
  EXPECT_EQ(simplified_by_language("!(F(!(((p0 | p4) -> (p4 M p1)) -> (p1 -> ((p3 R p2) W F p1)))))"),
            "true");
  EXPECT_EQ(simplified_by_language("G(p0 -> F((!p0 & p1 & p2 & p3) -> F p4))"), "true");
  EXPECT_EQ(simplified_by_language("G p0 & F(!p0 & X p1) & G p1"), "false");
  // Implied operands go: (a U b) implies F b; a U b = F b when !b implies a.
  EXPECT_EQ(simplified_by_language("(a U b) & F b"), "a U b");
  EXPECT_EQ(simplified_by_language("(a | !b) U b"), "F b");
  EXPECT_EQ(simplified_by_language("(a & !b) R b"), "G b");
  // The paper's φ is unchanged: nothing in it is redundant.
  EXPECT_EQ(simplified_by_language("G F red & G F blue"), "G F blue & G F red");
}

TEST(RewriteTest, ClassifiesEventualAndUniversalFormulas) {
  EXPECT_TRUE(is_eventual(parse("F a")));
  EXPECT_TRUE(is_eventual(parse("G F a")));
  EXPECT_TRUE(is_eventual(parse("a U F b")));
  EXPECT_FALSE(is_eventual(parse("a U b")));
  EXPECT_TRUE(is_universal(parse("G a")));
  EXPECT_TRUE(is_universal(parse("F G a")));
  EXPECT_FALSE(is_universal(parse("a R b")));
  EXPECT_TRUE(syntactically_implies(parse("G a"), parse("X a")));
  EXPECT_TRUE(syntactically_implies(parse("a & b"), parse("a U b")));
  EXPECT_FALSE(syntactically_implies(parse("F a"), parse("a")));
}

// Seeded random formulas: simplify(f), simplify_state(f), simplify_by_language(f) and the NNF of f
// agree with f on random lassos. The evaluator shares no code with the rewriting.
TEST(RewriteTest, RewritingPreservesTheLanguage) {
  std::mt19937_64 rng(42);
  int checked = 0;
  for (int i = 0; i < 400; ++i) {
    const FormulaPtr f = testing::random_formula(rng, 2 + static_cast<int>(rng() % 16), 3);
    const FormulaPtr variants[] = {simplify(f), simplify_state(f), negation_normal_form(f),
                                   negated_normal_form(make_unary(Op::kNot, f)),
                                   simplify_by_language(f)};
    for (int w = 0; w < 8; ++w) {
      testing::Lasso word;
      const int prefix = static_cast<int>(rng() % 3), cycle = 1 + static_cast<int>(rng() % 3);
      for (int k = 0; k < prefix + cycle; ++k) {
        testing::Letter letter;
        for (const char* p : {"p0", "p1", "p2"})
          if (rng() & 1U) letter.insert(p);
        (k < prefix ? word.prefix : word.cycle).push_back(letter);
      }
      const bool expected = testing::satisfies(word, f);
      for (const FormulaPtr& v : variants) {
        EXPECT_EQ(testing::satisfies(word, v), expected)
            << f->to_string() << " rewritten to " << v->to_string() << " on " << testing::to_string(word);
        ++checked;
      }
    }
  }
  EXPECT_EQ(checked, 400 * 8 * 5);
}

}  // namespace
}  // namespace ferry::ltl
