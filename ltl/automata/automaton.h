#pragma once
// ω-automata shared by the translator (LTL → TGBA → BA), the HOA reader/writer and the product
// search. Guards are DNFs of cubes over at most 64 atomic propositions, so that a TS label is one
// 64-bit set and a guard test is a few mask operations.
#include <cstdint>
#include <string>
#include <vector>

namespace ferry::ltl {

/// A set of atomic propositions: bit i is proposition i of the automaton's `propositions`.
using PropSet = std::uint64_t;
/// The largest number of distinct atomic propositions one automaton may use.
inline constexpr int kMaxPropositions = 64;

/// A conjunction of literals: every proposition in `positive` holds and none in `negative`.
struct Cube {
  PropSet positive = 0;
  PropSet negative = 0;
  bool matches(PropSet valuation) const {
    return (valuation & positive) == positive && (valuation & negative) == 0;
  }
  bool operator==(const Cube& other) const {
    return positive == other.positive && negative == other.negative;
  }
};

/// A disjunction of cubes. Empty means false; one empty cube means true.
struct Guard {
  std::vector<Cube> cubes;
  bool matches(PropSet valuation) const {
    for (const Cube& cube : cubes)
      if (cube.matches(valuation)) return true;
    return false;
  }
  static Guard always() { return Guard{{Cube{}}}; }
  static Guard never() { return Guard{}; }
};

struct Transition {
  int target = 0;
  Guard guard;
  /// Transition-based acceptance: bit k set when this edge is in acceptance set k (TGBA).
  std::uint32_t marks = 0;
};

/// A (generalized) Büchi automaton. Acceptance is either transition-based (`state_based_acceptance`
/// false: a run is accepting iff it takes, for every set k < num_acceptance_sets, an edge with bit k
/// infinitely often) or state-based (true: num_acceptance_sets == 1 and a run is accepting iff it
/// visits a state with accepting[s] infinitely often). num_acceptance_sets == 0 accepts every
/// infinite run.
struct Automaton {
  std::vector<std::string> propositions;
  int initial_state = 0;
  std::vector<std::vector<Transition>> out;  ///< out[s]: edges leaving state s
  int num_acceptance_sets = 0;
  bool state_based_acceptance = false;
  std::vector<bool> accepting;  ///< per state; used only when state_based_acceptance
  std::string name;             ///< e.g. the formula it was translated from

  int num_states() const { return static_cast<int>(out.size()); }
  int num_edges() const {
    int count = 0;
    for (const auto& edges : out) count += static_cast<int>(edges.size());
    return count;
  }
};

}  // namespace ferry::ltl

namespace ferry::ltl {
/// A guard as Boolean text over the automaton's proposition names ("a & !b | c", "true", "false").
std::string guard_text(const Guard& guard, const std::vector<std::string>& propositions);
}  // namespace ferry::ltl
