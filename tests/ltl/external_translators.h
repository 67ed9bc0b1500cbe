#pragma once
// Independent LTL translators from Debian, used as references in the cross-check tests:
//  - Spin (`spin -f`, an LTL2BA-derived translator; no X operator), whose Promela never claim is
//    parsed here;
//  - LBT (`lbt`, the GPVW tableau), whose LBTT output is parsed here.
// Both return state-based (generalized) Büchi automata as ferry::ltl::Automaton.
#include <optional>
#include <string>

#include "ltl/automata/automaton.h"
#include "ltl/automata/formula.h"

namespace ferry::ltl::testing {

/// True when `program` is an executable in PATH.
bool program_available(const std::string& program);

/// `f` in Spin's syntax, or nothing if `f` uses X (Spin's -f does not accept it).
std::optional<std::string> to_spin_syntax(const FormulaPtr& f);
/// Runs `spin -f` on `f` (which must be X-free) and parses the never claim; nothing if spin needs
/// more than `timeout_seconds` (its translation is exponential in bad cases, e.g. nested <->).
std::optional<Automaton> translate_with_spin(const FormulaPtr& f, int timeout_seconds);
/// Parses a never claim as printed by `spin -f`; `propositions` names the automaton's alphabet.
Automaton parse_never_claim(const std::string& text, const std::vector<std::string>& propositions);

/// Runs `lbt` on `f` and parses its LBTT output. Propositions keep their names.
Automaton translate_with_lbt(const FormulaPtr& f);

/// The number of reachable states of Spin's never claim for `f` (the size LTL2BA-style translation
/// gives), counting Spin's "accept everything" endings as one state.
int spin_state_count(const FormulaPtr& f);

}  // namespace ferry::ltl::testing
