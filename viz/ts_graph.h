#pragma once
// Figure 3: the transition system of Def. 7 as a graph laid out by Graphviz, read from the DOT file
// the planner writes (`ferry plan --dot`, ltl/planning/plan_io.h), restyled like the paper's figure: states
// labelled (π_k1, π_k2, π_ko1, AG_1, AG_2), the initial state green, unreachable states red, the
// plan's prefix and cycle highlighted. docs/figures.md lists what is read from the DOT:
//   - node `s0`, or a node with initial="true": the initial state;
//   - a node with reachable="false": an unreachable state;
//   - an edge labelled with planner round names "p<i>" (prefix) and/or "s<i>" (suffix), or with an
//     attribute plan="prefix" / "cycle": a plan round; its tail state is on the prefix / cycle.
#include <cstdint>
#include <filesystem>
#include <string>

#include "ltl/planning/planner.h"

namespace ferry::viz {

/// The largest graph drawn: beyond it Graphviz's layout takes minutes for a figure nobody can read
/// (measured with `dot` on random graphs on a busy 2-core machine: 64 states with 160 edges 10 s, 60
/// with 400 edges 80 s, the 168 states and 4,728 transitions of issue 16 over 120 s; edges dominate).
inline constexpr int kMaxDrawnStates = 100;
inline constexpr int kMaxDrawnEdges = 150;

/// True when Graphviz may draw the whole reachable TS of these counts (self-loops are not drawn);
/// beyond kMaxDrawnStates or kMaxDrawnEdges, Fig. 3 is the plan's neighbourhood instead.
bool drawable_whole(const ltl::TsCounts& ts);

struct TsGraphSummary {
  int states = 0;              ///< nodes of the graph
  int transitions = 0;         ///< edges between distinct states
  int self_loops = 0;          ///< edges from a state to itself
  int unreachable_states = 0;  ///< nodes marked reachable=false
  int prefix_states = 0;       ///< nodes on the plan's prefix
  int cycle_states = 0;        ///< nodes on the plan's cycle
};

/// Reads `dot_path`, styles it and writes `output` (.png, .svg or .pdf by the extension) atomically.
/// Self-loops that are not plan rounds (the all-idle rounds) are counted but not drawn, as in the
/// paper. When `plan_path` is not empty, the plan.json of the same planner run is read and the graph
/// must agree with it: as many states as its TS has reachable states, as many transitions, and as
/// many prefix and cycle states as the plan has. Throws ferry::InputError naming the file when one is
/// missing or malformed (any Graphviz parse error), too large (kMaxDrawnStates, kMaxDrawnEdges),
/// when they disagree, or when the output extension is unknown.
TsGraphSummary render_transition_system(const std::filesystem::path& dot_path, const std::filesystem::path& plan_path,
                                        const std::filesystem::path& output);

/// The same for DOT text in memory (for example ltl::transition_system_dot's); `dot_name` stands for
/// it in messages.
TsGraphSummary render_transition_system_text(const std::string& dot_text, const std::string& dot_name,
                                             const std::filesystem::path& plan_path, const std::filesystem::path& output);

/// Everything render_transition_system_text does but the layout and the file: parse, size bounds,
/// styling and the check against `plan_path`; the same summary and the same errors. The DOT fuzzer
/// (tests/fuzz/fuzz_dot_graph.cc) drives the reading of a user's DOT file through it.
TsGraphSummary read_transition_system_text(const std::string& dot_text, const std::string& dot_name,
                                           const std::filesystem::path& plan_path);

/// Fig. 3 for a transition system too large to draw whole (docs/figures.md): the plan's
/// neighbourhood. Drawn are the states of the plan's prefix and cycle with their rounds (blue, orange),
/// and of each plan state up to kNeighbourhoodSuccessors direct successors outside the plan (grey, in
/// the TS's deterministic successor order), then one dashed node saying how many successors are left
/// out; within kMaxDrawnStates nodes and kMaxDrawnEdges edges (a plan of more than half as many
/// states is refused, as a whole graph would be). `plan` must be satisfied; a plan whose TS counts
/// or states are not those of `problem`'s TS (a plan.json made for another scenario) throws
/// ferry::InputError naming `output`.
inline constexpr int kNeighbourhoodSuccessors = 3;
struct NeighbourhoodSummary {
  int plan_states = 0;               ///< distinct states of the prefix and cycle
  int successors_drawn = 0;          ///< successor states outside the plan that are drawn
  std::uint64_t successors_left_out = 0;  ///< direct successors of plan states not drawn
  std::uint64_t reachable = 0, transitions = 0;  ///< the whole TS's counts (Remark 2)
};
NeighbourhoodSummary render_plan_neighbourhood(const ltl::PlanningProblem& problem, const ltl::Plan& plan,
                                               const std::filesystem::path& output);

}  // namespace ferry::viz
