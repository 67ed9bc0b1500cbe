// `ferry ltl FORMULA [--hoa] [--ba|--tgba]`: translate an LTL formula to a Büchi automaton.
// With --hoa it is a drop-in translator for Spot's ltlcross: `ltlcross 'ferry ltl %f --hoa > %O'`.
#include <CLI/CLI.hpp>

#include <iostream>
#include <memory>

#include "apps/command_registry.h"
#include "common/echoed.h"
#include "common/errors.h"
#include "ltl/automata/containment.h"
#include "ltl/automata/formula.h"
#include "ltl/automata/hoa.h"
#include "ltl/automata/rewrite.h"
#include "ltl/automata/translate.h"

namespace ferry::app {
namespace {

std::string mark_list(std::uint32_t marks) {
  std::string text;
  for (int k = 0; k < 32; ++k)
    if (marks >> k & 1U) text += (text.empty() ? "" : " ") + std::to_string(k);
  return "{" + text + "}";
}

void print_readable(const ltl::Automaton& a, const ltl::FormulaPtr& formula, bool simplified) {
  std::cout << "formula     " << formula->to_string() << "\n";
  // The formula the translator works on (TranslateOptions: rewriting plus the language-based rules).
  if (simplified) std::cout << "simplified  " << ltl::simplify_by_language(formula)->to_string() << "\n";
  std::cout << "automaton   "
            << (a.state_based_acceptance
                    ? std::string("Büchi, state-based acceptance")
                    : "generalized Büchi, transition-based, " +
                          std::to_string(a.num_acceptance_sets) + " acceptance set(s)")
            << "; " << a.num_states() << " states, " << a.num_edges() << " edges\n";
  std::cout << "propositions";
  for (const std::string& p : a.propositions) std::cout << " " << p;
  std::cout << "\n";
  for (int s = 0; s < a.num_states(); ++s) {
    std::cout << "state " << s;
    if (s == a.initial_state) std::cout << " (initial)";
    if (a.state_based_acceptance && a.accepting[s]) std::cout << " (accepting)";
    std::cout << "\n";
    for (const ltl::Transition& e : a.out[s]) {
      std::cout << "  [" << ltl::guard_text(e.guard, a.propositions) << "] -> " << e.target;
      if (!a.state_based_acceptance && e.marks != 0) std::cout << " " << mark_list(e.marks);
      std::cout << "\n";
    }
  }
}

const CommandRegistration registration{
    "ltl",
    "Translate an LTL formula (Spot or Spin syntax) to a Büchi automaton; text or HOA output",
    60,
    [](CLI::App& command) {
      auto formula_text = std::make_shared<std::string>();
      auto hoa = std::make_shared<bool>(false);
      auto tgba = std::make_shared<bool>(false);
      auto no_simplify = std::make_shared<bool>(false);
      auto no_reduce = std::make_shared<bool>(false);
      command.add_option("FORMULA", *formula_text,
                         "LTL formula, e.g. 'G F (red & F blue)' (Spot: G F X U R W M ! & | -> "
                         "<-> xor, \"quoted\" propositions; Spin: [] <> V && ||)")
          ->required();
      command.add_flag("--hoa", *hoa, "Print the automaton in HOA v1 format (for ltlcross, Spot)");
      auto* tgba_flag = command.add_flag(
          "--tgba", *tgba, "Transition-based generalized Büchi automaton (one set per eventuality)");
      // --ba names the default, so it needs no variable (one the returned action did not capture
      // would be written after it is freed).
      command.add_flag("--ba", "State-based Büchi automaton (the default)")->excludes(tgba_flag);
      command.add_flag("--no-simplify", *no_simplify, "Translate the formula without rewriting it");
      command.add_flag("--no-reduce", *no_reduce, "Skip the automaton state reductions");
      command.footer(
          "Exit codes: 0 translated, 2 syntax error (reported as line:column) or unsupported input.\n"
          "Example: ferry ltl 'G F (red & F blue) & G F (green & F yellow)' --hoa\n");
      return [=]() {
        const ltl::ParseResult parsed = ltl::parse_formula(*formula_text);
        if (!parsed.formula) {
          throw InputError("\"" + echoed(*formula_text) + "\" : " + parsed.diagnostics.front().to_string());
        }
        ltl::TranslateOptions options;
        options.simplify = !*no_simplify;
        options.reduce = !*no_reduce;
        const ltl::Automaton automaton = *tgba ? ltl::translate_to_tgba(*parsed.formula, options)
                                               : ltl::translate_to_ba(*parsed.formula, options);
        if (*hoa) {
          std::cout << ltl::write_hoa(automaton);
        } else {
          print_readable(automaton, *parsed.formula, options.simplify);
        }
        return static_cast<int>(kSuccess);
      };
    }};

}  // namespace
}  // namespace ferry::app
