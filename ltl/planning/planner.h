#pragma once
// High-level planning of Sec. 4.2: φ = ∧ φ_i ∧ ∧ φ_Oj is translated into a generalized Büchi
// automaton, the product with the TS of Def. 7 is searched on the fly, and the cheapest accepting
// lasso prefix · suffix^ω is returned as TS states.
//
// Cost of a lasso (docs/planning.md): cost(prefix) + β · cost(one period of the suffix), both summed
// over TS transitions (CostModel), where the prefix runs from the initial state to the first suffix
// state and the suffix is the primitive period of the cycle. It depends only on the TS run, never on
// the automaton.
#include <cstdint>
#include <string>
#include <vector>

#include "ltl/automata/automaton.h"
#include "ltl/planning/planning_problem.h"
#include "ltl/planning/transition_system.h"

namespace ferry::ltl {

enum class PlanStatus {
  kSatisfied,           ///< a plan was found
  kUnsatisfiable,       ///< no run of the TS satisfies φ (or a task is unsatisfiable by itself)
  kUnknownProposition,  ///< a task mentions a service that no region's label set provides
  kBudgetExceeded,      ///< the run reached a PlanningLimits bound (memory or time) before an answer
};
/// "satisfied", "unsatisfiable", "unknown_proposition", "budget_exceeded".
const char* status_name(PlanStatus status);

struct PlanTiming {
  double translate = 0;  ///< LTL → TGBA (s)
  double explore = 0;    ///< TS generation and counts (s)
  double search = 0;     ///< product search (s)
  double total = 0;      ///< all of plan() (s)
};

struct Plan {
  PlanStatus status = PlanStatus::kUnsatisfiable;
  /// For a failed status: what went wrong, naming the formulas involved.
  std::string message;
  /// The conjunction φ that was planned for, in Spot syntax (empty for plan_with_automaton).
  std::string formula;
  /// Where the automaton came from when it was given rather than translated (plan_with_automaton),
  /// e.g. the HOA file's path; empty otherwise.
  std::string automaton_source;
  std::vector<DiscreteState> prefix;  ///< prefix[0] is the initial state (unless the prefix is empty)
  std::vector<DiscreteState> suffix;  ///< one period; after suffix.back() the run continues at suffix[0]
  double prefix_cost = 0, suffix_cost = 0, total_cost = 0;  ///< total = prefix + beta · suffix
  double beta = 10;
  TsCounts ts;
  int automaton_states = 0, automaton_edges = 0, acceptance_sets = 0;
  std::uint64_t product_states = 0, search_nodes = 0;
  PlanTiming timing;
};

/// Plans for the problem: parses every task (a syntax error throws ferry::InputError naming the
/// agent or object and the location), checks that every proposition is provided by some label set,
/// translates φ to a TGBA, explores the TS and searches the product. Expected failures come back
/// as the status, never as an exception; problem.limits bounds memory and time (kBudgetExceeded,
/// the message naming the limit and the TS size reached). `progress` (may be empty) hears how far the
/// TS exploration and the search have got (PlanningProgress); it does not change the plan.
Plan plan(const PlanningProblem& problem, const PlanningProgressCallback& progress = {});

/// Plans against a given automaton instead of the problem's tasks (which are ignored): for example
/// one that Spot made, read with read_hoa. Its propositions are services of the label sets; one
/// that no label set provides gives kUnknownProposition, an automaton without accepting runs
/// kUnsatisfiable. `source` names it in messages and in the plan (automaton_source).
Plan plan_with_automaton(const PlanningProblem& problem, const Automaton& automaton, const std::string& source,
                         const PlanningProgressCallback& progress = {});

/// The TS the plan refers to, built with the propositions of the problem's tasks (the same one
/// plan() searches; for DOT output and for checking a plan read from a file).
TransitionSystem transition_system_for(const PlanningProblem& problem);

}  // namespace ferry::ltl
