#pragma once
// The search behind ltl::plan (planner.cc): the cheapest accepting lasso of the product of the TS of
// Def. 7 and a Büchi automaton, split into its lower bounds and its best-first search. Internal to
// ltl/ (its tests use it directly).
#include <cstdint>
#include <vector>

#include "ltl/planning/internal/product.h"
#include "ltl/planning/transition_system.h"

namespace ferry::ltl {

/// A TS lasso prefix · cycle^ω by state ids; `cycle` is empty when none was found.
struct Lasso {
  std::vector<int> prefix;  ///< s0 … up to (excluding) cycle[0]; empty when the cycle starts at s0
  std::vector<int> cycle;   ///< the period; the run returns from cycle.back() to cycle[0]
  double prefix_cost = 0;   ///< TS cost of the prefix rounds, including the one into cycle[0]
  double cycle_cost = 0;    ///< TS cost of one period, including cycle.back() → cycle[0]
  std::uint64_t product_states = 0;  ///< product states (s, q) reached, summed over both passes
  std::uint64_t search_nodes = 0;    ///< search nodes expanded (both layers, both passes)
};

/// The cheapest accepting TS lasso: minimizes cost(prefix) + β · cost(cycle) over all TS runs
/// prefix · cycle^ω whose word the automaton accepts, returned canonically (shortest prefix,
/// primitive period; see canonicalize). Exact, whatever automaton recognizes φ: A* over a two-layer
/// graph — the product (s, q) with TS costs for the prefix, then, from any (x, q), a TS walk with
/// β · TS costs that tracks its lap relation over the automaton and ends when it is back at x with
/// walk^ω accepted from q (planner.cc explains the relation and the lower bounds). A quick weighted
/// pass supplies an upper bound for the exact pass. Explores the whole TS first (the bounds need
/// TS distances). `cycle` is empty when no accepting lasso exists.
/// Checks the TS's budget as the search grows (throws BudgetExceeded); `progress` (may be empty)
/// hears of the search every 1,024 nodes.
Lasso find_cheapest_lasso(Product& product, double beta, const PlanningProgressCallback& progress = {});

/// Rewrites prefix · cycle^ω without changing the run: the cycle becomes its primitive period and the
/// prefix is shortened while its last state equals the cycle's last state.
void canonicalize(std::vector<int>& prefix, std::vector<int>& cycle);

/// prefix · cycle^ω costs as planner.h defines them.
double lasso_prefix_cost(const TransitionSystem& ts, const std::vector<int>& prefix, const std::vector<int>& cycle);
double lasso_cycle_cost(const TransitionSystem& ts, const std::vector<int>& cycle);

}  // namespace ferry::ltl
