// ltlcross-style cross-checks of the translator (ltl/automata/translate.h) against two independent
// translators from Debian (lbt: GPVW tableau; spin -f: LTL2BA-derived) and against the lasso
// evaluator. For a formula φ with A = ours and B = theirs, both A(φ) × B(¬φ) and B(φ) × A(¬φ)
// must be empty; A(φ) must accept exactly the sampled lassos that satisfy φ.
#include <gtest/gtest.h>

#include <atomic>
#include <exception>
#include <iostream>
#include <random>
#include <thread>

#include "external_translators.h"
#include "lasso_evaluator.h"
#include "ltl/automata/translate.h"
#include "omega_oracle.h"
#include "random_formulas.h"

namespace ferry::ltl::testing {
namespace {

constexpr std::uint64_t kSeed = 20170517;  // fixed: the formula set is the same on every run
constexpr int kRandomFormulas = 320;
constexpr int kLassosPerFormula = 6;

FormulaPtr parse(const std::string& text) {
  ParseResult r = parse_formula(text);
  if (!r.formula) throw std::runtime_error(text + ": " + r.diagnostics[0].to_string());
  return *r.formula;
}

std::vector<FormulaPtr> random_formulas() {
  std::mt19937_64 rng(kSeed);
  std::vector<FormulaPtr> formulas;
  for (int i = 0; i < kRandomFormulas; ++i) {
    const int size = 3 + static_cast<int>(rng() % 13);        // 3 … 15
    const int propositions = 2 + static_cast<int>(rng() % 3);  // 2 … 4
    formulas.push_back(random_formula(rng, size, propositions));
  }
  return formulas;
}

std::string conjunction(const std::string& pattern, int n) {
  std::string text;
  for (int i = 1; i <= n; ++i) {
    std::string term = pattern;
    for (size_t at; (at = term.find('#')) != std::string::npos;) term.replace(at, 1, std::to_string(i));
    text += (i > 1 ? " & " : "") + term;
  }
  return text;
}

std::string until_chain(int n) {
  std::string text = "p" + std::to_string(n);
  for (int i = n - 1; i >= 1; --i) text = "p" + std::to_string(i) + " U (" + text + ")";
  return text;
}

// Standard families (Spot's genltl, Dwyer et al. specification patterns).
std::vector<FormulaPtr> pattern_formulas() {
  std::vector<std::string> texts = {
      "G F (red & F blue) & G F (green & F yellow) & G F (goal1 & F goal2)",  // the paper's φ
      "G(p -> F q)", "G(p -> X F q)", "G(p -> (q U r))", "F G p | G F q", "G F p -> G F q",
      "G(p -> F q) & G(r -> F s)", "(p U q) R r", "!((p U q) U r)", "F(p & X(q & X F r))",
      "G(q -> G !p)", "F r -> (!p U r)", "G((q & !r & F r) -> (p U r))", "G(q -> (p W r))",
      "p W (q W (r W s))", "p M (q M r)", "G(p -> X X q)", "X X X p & F G q", "G(p <-> X q)",
      "(G F p xor G F q)", "F(p & G !q) | G F q", "G(p -> (q R r))", "F p & F !p & G(p | q)"};
  for (int n = 1; n <= 4; ++n) {
    texts.push_back(conjunction("G F p#", n));
    texts.push_back(conjunction("F p#", n));
    texts.push_back(conjunction("F G p#", n));
    texts.push_back(conjunction("G(p# -> F q#)", n > 3 ? 3 : n));
    texts.push_back(until_chain(n + 1));
  }
  std::vector<FormulaPtr> formulas;
  for (const std::string& t : texts) formulas.push_back(parse(t));
  return formulas;
}

Lasso random_lasso(std::mt19937_64& rng, const std::vector<std::string>& propositions) {
  Lasso word;
  const int prefix = static_cast<int>(rng() % 4), cycle = 1 + static_cast<int>(rng() % 3);
  auto letter = [&]() {
    Letter l;
    for (const std::string& p : propositions)
      if (rng() & 1U) l.insert(p);
    return l;
  };
  for (int i = 0; i < prefix; ++i) word.prefix.push_back(letter());
  for (int i = 0; i < cycle; ++i) word.cycle.push_back(letter());
  return word;
}

// spin -f is exponential where LTL2BA-style translation is (nested <-> and xor, conjunctions of
// G F): on the paper's six-proposition φ it needs minutes and gigabytes (measured: > 3 min,
// > 800 MB), on G F p1 & … & G F p4 over a minute. lbt and the lasso check cover those.
bool spin_is_fast_on(const FormulaPtr& phi) {
  return atomic_propositions(phi).size() <= 3 && phi->size() <= 12;
}

struct Tally {
  int formulas = 0;
  int products = 0;
  int lassos = 0;
  int disagreements = 0;
};

struct Reference {
  bool available = false;  ///< false when the tool ran out of time
  Automaton phi;
  Automaton not_phi;
};

constexpr int kSpinTimeout = 5;  // seconds per call; spin is exponential on nested <-> and xor

Reference lbt_reference(const FormulaPtr& phi) {
  return {true, translate_with_lbt(phi), translate_with_lbt(make_unary(Op::kNot, phi))};
}

Reference spin_reference(const FormulaPtr& phi) {
  std::optional<Automaton> positive = translate_with_spin(phi, kSpinTimeout);
  std::optional<Automaton> negative =
      positive ? translate_with_spin(make_unary(Op::kNot, phi), kSpinTimeout) : std::nullopt;
  if (!positive || !negative) return {};
  return {true, *positive, *negative};
}

// Runs the external translator on every φ and ¬φ. Starting a process costs ~0.1 s here and the
// tools are single-threaded and mostly idle during start-up, so several run at once.
std::vector<Reference> translate_all(const std::vector<FormulaPtr>& formulas,
                                     Reference (*translate)(const FormulaPtr&)) {
  std::vector<Reference> result(formulas.size());
  std::vector<std::exception_ptr> errors(formulas.size());
  std::atomic<size_t> next{0};
  auto worker = [&]() {
    for (size_t i; (i = next++) < formulas.size();) {
      try {
        result[i] = translate(formulas[i]);
      } catch (...) {
        errors[i] = std::current_exception();
      }
    }
  };
  std::vector<std::thread> threads;
  for (int t = 0; t < 8; ++t) threads.emplace_back(worker);
  for (std::thread& t : threads) t.join();
  for (const std::exception_ptr& e : errors)
    if (e) std::rethrow_exception(e);
  return result;
}

// Checks φ against a reference translation in both directions, for our BA and TGBA.
void cross_check(const FormulaPtr& phi, const Reference& theirs, Tally& tally) {
  const FormulaPtr not_phi = make_unary(Op::kNot, phi);
  const Automaton& their_phi = theirs.phi;
  const Automaton& their_not_phi = theirs.not_phi;
  const Translation positive = translate(phi), negative = translate(not_phi);
  const Automaton ours[2][2] = {{positive.ba, positive.tgba}, {negative.ba, negative.tgba}};
  ++tally.formulas;
  for (int style = 0; style < 2; ++style) {
    const char* name = style == 0 ? "BA" : "TGBA";
    const bool positive_ok = intersection_is_empty(ours[0][style], their_not_phi);
    const bool negative_ok = intersection_is_empty(their_phi, ours[1][style]);
    tally.products += 2;
    if (!positive_ok || !negative_ok) ++tally.disagreements;
    EXPECT_TRUE(positive_ok) << name << "(φ) × reference(¬φ) is not empty for φ = " << phi->to_string();
    EXPECT_TRUE(negative_ok) << "reference(φ) × " << name << "(¬φ) is not empty for φ = " << phi->to_string();
  }
}

TEST(CrossCheckTest, AgreesWithLbtOnRandomAndPatternFormulas) {
  if (!program_available("lbt")) GTEST_SKIP() << "lbt is not installed (Debian package lbt; see scripts/debian-packages.txt)";
  Tally tally;
  std::vector<FormulaPtr> formulas = random_formulas();
  for (const FormulaPtr& phi : pattern_formulas()) formulas.push_back(phi);
  const std::vector<Reference> references = translate_all(formulas, lbt_reference);
  for (size_t i = 0; i < formulas.size(); ++i) cross_check(formulas[i], references[i], tally);
  std::cout << "lbt cross-check: " << tally.formulas << " formulas, " << tally.products
            << " products, " << tally.disagreements << " disagreements\n";
  EXPECT_EQ(tally.disagreements, 0);
}

TEST(CrossCheckTest, AgreesWithSpinOnXFreeFormulas) {
  if (!program_available("spin")) GTEST_SKIP() << "spin is not installed (Debian package spin; see scripts/debian-packages.txt)";
  Tally tally;
  int skipped_next = 0;
  std::vector<FormulaPtr> candidates = random_formulas();
  for (const FormulaPtr& phi : pattern_formulas())
    if (spin_is_fast_on(phi)) candidates.push_back(phi);
  std::vector<FormulaPtr> formulas;
  for (const FormulaPtr& phi : candidates) {
    if (to_spin_syntax(phi) && spin_is_fast_on(phi)) {
      formulas.push_back(phi);
    } else {
      ++skipped_next;
    }
  }
  const std::vector<Reference> references = translate_all(formulas, spin_reference);
  int timeouts = 0;
  for (size_t i = 0; i < formulas.size(); ++i) {
    if (references[i].available) {
      cross_check(formulas[i], references[i], tally);
    } else {
      ++timeouts;
    }
  }
  std::cout << "spin cross-check: " << tally.formulas << " X-free formulas (" << skipped_next
            << " with X or too large for spin left to lbt, " << timeouts << " where spin needed more than "
            << kSpinTimeout << " s), " << tally.products << " products, " << tally.disagreements
            << " disagreements\n";
  EXPECT_GE(tally.formulas, 100);  // the seeded set has this many small X-free formulas
  EXPECT_EQ(tally.disagreements, 0);
}

TEST(CrossCheckTest, AcceptsExactlyTheSatisfyingLassos) {
  std::mt19937_64 rng(kSeed + 1);
  Tally tally;
  std::vector<FormulaPtr> formulas = random_formulas();
  for (const FormulaPtr& phi : pattern_formulas()) formulas.push_back(phi);
  for (const FormulaPtr& phi : formulas) {
    const auto [tgba, ba] = translate(phi);
    TranslateOptions plain;
    plain.simplify = false;
    plain.reduce = false;
    const Automaton unreduced = translate_to_ba(phi, plain);
    const std::vector<std::string> names = atomic_propositions(phi);
    for (int i = 0; i < kLassosPerFormula; ++i) {
      const Lasso word = random_lasso(rng, names);
      const bool expected = satisfies(word, phi);
      ++tally.lassos;
      const bool ok = accepts(ba, word) == expected && accepts(tgba, word) == expected &&
                      accepts(unreduced, word) == expected;
      if (!ok) ++tally.disagreements;
      EXPECT_TRUE(ok) << phi->to_string() << " on " << to_string(word) << ": evaluator says " << expected;
    }
  }
  std::cout << "lasso check: " << tally.lassos << " lassos, " << tally.disagreements << " disagreements\n";
  EXPECT_EQ(tally.disagreements, 0);
}

// The brief's size bound against classic LTL2BA, whose algorithm is what spin -f implements.
TEST(CrossCheckTest, NoPatternFamilyIsLargerThanSpin) {
  if (!program_available("spin")) GTEST_SKIP() << "spin is not installed (Debian package spin)";
  for (const FormulaPtr& phi : pattern_formulas()) {
    if (!to_spin_syntax(phi) || !spin_is_fast_on(phi)) continue;
    const int ours = translate_to_ba(phi).num_states();
    const int spin = spin_state_count(phi);
    std::cout << "  " << phi->to_string() << ": ours " << ours << ", spin " << spin << "\n";
    EXPECT_LE(ours, spin) << phi->to_string();
  }
}

}  // namespace
}  // namespace ferry::ltl::testing
