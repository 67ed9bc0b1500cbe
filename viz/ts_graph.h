#pragma once
// Figure 3: the transition system of Def. 7 as a graph laid out by Graphviz, read from the DOT file
// the planner writes (`ferry plan --dot`), restyled like the paper's figure: states labelled
// (π_k1, π_k2, π_ko1, AG_1, AG_2), the initial state green, unreachable states red, the plan's prefix
// and cycle highlighted. docs/figures.md lists the DOT attributes read.
#include <filesystem>

namespace ferry::viz {

struct TsGraphSummary {
  int states = 0;              ///< nodes of the graph
  int transitions = 0;         ///< edges between distinct states
  int self_loops = 0;          ///< edges from a state to itself
  int unreachable_states = 0;  ///< nodes marked reachable=false
  int prefix_states = 0;       ///< nodes on the plan's prefix
  int cycle_states = 0;        ///< nodes on the plan's cycle
};

/// Reads `dot_path`, styles it and writes `output` (.png, .svg or .pdf by the extension) atomically.
/// Self-loops (the all-idle rounds) are counted but not drawn, as in the paper. Throws
/// ferry::InputError naming the file when it is missing, not DOT, or the output extension is unknown.
TsGraphSummary render_transition_system(const std::filesystem::path& dot_path, const std::filesystem::path& output);

}  // namespace ferry::viz
