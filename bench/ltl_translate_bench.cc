// LTL → Büchi translation (ltl/automata/translate.h): time and automaton sizes for the standard families.
// Sizes are reported as counters (tgba_states, tgba_sets, ba_states, ba_edges); they are
// deterministic, so every run reproduces them. The comparison with Spin's LTL2BA-derived
// translator is printed by tests/ltl/crosscheck_test.cc (NoPatternFamilyIsLargerThanSpin).
#include <benchmark/benchmark.h>

#include <string>

#include "ltl/automata/formula.h"
#include "ltl/automata/translate.h"

namespace {

using ferry::ltl::FormulaPtr;

// `pattern` with '#' replaced by 1 … n, joined by `joiner`.
std::string repeated(const std::string& pattern, int n, const std::string& joiner) {
  std::string text;
  for (int i = 1; i <= n; ++i) {
    std::string term = pattern;
    for (size_t at; (at = term.find('#')) != std::string::npos;) term.replace(at, 1, std::to_string(i));
    text += (i > 1 ? joiner : "") + term;
  }
  return text;
}

std::string until_chain(int n) {
  std::string text = "p" + std::to_string(n);
  for (int i = n - 1; i >= 1; --i) text = "p" + std::to_string(i) + " U (" + text + ")";
  return text;
}

void translate(benchmark::State& state, const std::string& text) {
  const FormulaPtr f = *ferry::ltl::parse_formula(text).formula;
  ferry::ltl::Automaton tgba, ba;
  for (auto _ : state) {
    tgba = ferry::ltl::translate_to_tgba(f);
    ba = ferry::ltl::translate_to_ba(f);
    benchmark::DoNotOptimize(ba.out.data());
  }
  state.counters["tgba_states"] = tgba.num_states();
  state.counters["tgba_sets"] = tgba.num_acceptance_sets;
  state.counters["ba_states"] = ba.num_states();
  state.counters["ba_edges"] = ba.num_edges();
  state.SetLabel(text.size() > 60 ? text.substr(0, 57) + "..." : text);
}

void BM_PaperFormula(benchmark::State& state) {
  translate(state, "G F (red & F blue) & G F (green & F yellow) & G F (goal1 & F goal2)");
}
BENCHMARK(BM_PaperFormula);

void BM_GFConjunction(benchmark::State& state) {
  translate(state, repeated("G F p#", static_cast<int>(state.range(0)), " & "));
}
BENCHMARK(BM_GFConjunction)->DenseRange(1, 8);

void BM_GFResponseConjunction(benchmark::State& state) {  // the paper's shape: G F(a & F b) …
  translate(state, repeated("G F (a# & F b#)", static_cast<int>(state.range(0)), " & "));
}
BENCHMARK(BM_GFResponseConjunction)->DenseRange(1, 4);

void BM_FConjunction(benchmark::State& state) {
  translate(state, repeated("F p#", static_cast<int>(state.range(0)), " & "));
}
BENCHMARK(BM_FConjunction)->DenseRange(1, 6);

void BM_FGConjunction(benchmark::State& state) {
  translate(state, repeated("F G p#", static_cast<int>(state.range(0)), " & "));
}
BENCHMARK(BM_FGConjunction)->DenseRange(1, 6);

void BM_UntilChain(benchmark::State& state) { translate(state, until_chain(static_cast<int>(state.range(0)))); }
BENCHMARK(BM_UntilChain)->DenseRange(2, 8);

void BM_ResponseConjunction(benchmark::State& state) {  // G(p1 -> F q1) & …
  translate(state, repeated("G (p# -> F q#)", static_cast<int>(state.range(0)), " & "));
}
BENCHMARK(BM_ResponseConjunction)->DenseRange(1, 4);

void BM_Fairness(benchmark::State& state) {  // (G F p1 -> G F q1) & …  (strong fairness)
  translate(state, repeated("(G F p# -> G F q#)", static_cast<int>(state.range(0)), " & "));
}
BENCHMARK(BM_Fairness)->DenseRange(1, 3);

}  // namespace
