#pragma once
// The Hanoi Omega-Automata format, version 1 (https://adl.github.io/hoaf/), for (generalized)
// Büchi automata with explicit labels.
#include <string>
#include <string_view>

#include "ltl/automata/automaton.h"

namespace ferry::ltl {

/// HOA v1 text: state-based Büchi (`Acceptance: 1 Inf(0)`, marks on states) when
/// `state_based_acceptance`, otherwise transition-based generalized Büchi
/// (`Acceptance: n Inf(0)&…&Inf(n-1)`, marks on edges; `0 t` when n = 0). Edges carry explicit
/// labels over AP indices, e.g. `[0&!1] 2 {0}`.
std::string write_hoa(const Automaton& automaton);

/// The most states read_hoa() accepts: far beyond what a translator emits for a task formula (tens
/// of states), and small enough that reading, writing back and re-reading a hostile file stays well
/// under the fuzzers' 1 s per input under ASan (a million states took 4.8 s).
constexpr int kMaxHoaStates = 1 << 16;

/// Reads one HOA v1 automaton with acceptance `t` or a conjunction of Inf(k) (Büchi, generalized
/// Büchi), explicit state or edge labels, state or edge marks, aliases, several `Start:` lines.
/// State marks with one set give a state-based automaton; otherwise marks go on edges. Everything
/// else (Fin, disjunctions, alternation, implicit labels) is rejected. Throws ferry::InputError
/// "source_name:line:column: message".
Automaton read_hoa(std::string_view text, const std::string& source_name);

}  // namespace ferry::ltl
