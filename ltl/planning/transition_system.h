#pragma once
// The coupled transition system TS of Def. 7, generated lazily: a state is packed into one 64-bit
// word (region of every agent, region of every object, grasp of every agent) and receives a dense id
// when first discovered; its successors are enumerated on the first request and then cached.
//
// Semantics (docs/planning.md, docs/math.md §6.4): frame axioms (whoever does not act keeps its region
// and grasp, objects nobody carries stay put); at most one agent and one object per region after
// every round; grasp only with a co-located free object, release mirrors grasp; transport moves
// agent and object together; one transition = one synchronized round of simultaneous compatible
// actions, so swaps (an agent entering a region another agent leaves) are allowed; an agent may idle
// while holding; the all-idle round is a self-loop with positive cost (CostModel::idle_round).
// Grasp consistency (a held object shares its holder's region) is a state invariant.
//
// Cooperative objects and region capacities (beyond the paper, docs/planning.md "Cooperative
// objects"): "one agent per region" becomes "at most capacity(k) agents in π_k"; an object with n
// carriers is free or held by exactly n agents (an invariant); its n carriers grasp it in one round
// (joint grasp), and its holders act as one: they idle, release it (joint release) or transport it
// to one region (cooperative transport), which must have room for all n.
#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "common/discrete.h"
#include "ltl/automata/automaton.h"
#include "ltl/planning/planning_problem.h"

namespace ferry::ltl {

// States and rounds are common/discrete.h's DiscreteState and Round (actions in agent order), shared
// with the scenario's rounds, so that a plan's round is executed as it is.
using ferry::Action;
using ferry::ActionType;
using ferry::DiscreteState;
using ferry::Round;
using ferry::action_name;

/// The sizes of Remark 2 and Fig. 3.
struct TsCounts {
  std::uint64_t bound = 0;        ///< K^{N+M} (M+1)^N (saturates at UINT64_MAX)
  std::uint64_t occupancy = 0;    ///< states within the capacity rule (capacity(k) agents, one object per region)
  std::uint64_t reachable = 0;    ///< states reachable from the initial state
  std::uint64_t transitions = 0;  ///< transitions between reachable states, self-loops excluded
  std::uint64_t self_loops = 0;   ///< all-idle rounds (one per reachable state)
};

/// K^{N+M}(M+1)^N, saturating at UINT64_MAX.
std::uint64_t state_bound(int K, int N, int M);
/// K!/(K−N)! · K!/(K−M)! · (M+1)^N: Def. 7 (i) without grasp consistency (saturating).
std::uint64_t occupancy_state_count(int K, int N, int M);
/// The same under the capacity rule: (ways to place N agents with at most region_capacity[k] in
/// region k) · K!/(K−M)! · (M+1)^N, saturating. With every capacity 1 it is the count above.
std::uint64_t occupancy_state_count(const std::vector<int>& region_capacity, int N, int M);
/// N! M! Σ_c C(K,c) C(K−c,N−c) C(K−N,M−c) 2^c (docs/math.md §6.1): states that also satisfy grasp
/// consistency (c = regions holding both an agent and an object; each such agent may hold its
/// object or not), saturating. All of them are reachable when N ≥ 1 and K > M (tested up to K = 5).
std::uint64_t grasp_consistent_state_count(int K, int N, int M);

/// How far a planning run has got, for a progress display (plan() reports it every few hundred states
/// or thousand search nodes). Neither phase knows its end in advance: the TS's reachable size is
/// known only once explored (Remark 2's state_bound() caps it), and the search stops at the first
/// optimal lasso; planning's time limit (PlanningLimits) caps both.
struct PlanningProgress {
  enum class Phase {
    kExplore,  ///< breadth-first generation of the reachable TS
    kSearch,   ///< best-first search of the product for the cheapest lasso
  };
  Phase phase = Phase::kExplore;
  std::uint64_t done = 0;   ///< kExplore: TS states expanded; kSearch: search nodes expanded
  std::uint64_t known = 0;  ///< kExplore: TS states discovered so far (≥ done); kSearch: product states reached
};
using PlanningProgressCallback = std::function<void(const PlanningProgress&)>;

/// Thrown when a planning run reaches one of its PlanningLimits; plan() turns it into the status
/// budget_exceeded, the message naming the limit.
class BudgetExceeded : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The clock and memory limit of one planning run, checked as its data structures grow.
class PlanningBudget {
 public:
  explicit PlanningBudget(const PlanningLimits& limits,
                          std::chrono::steady_clock::time_point start = std::chrono::steady_clock::now());
  /// Throws BudgetExceeded when `bytes` (an estimate, from its structures' sizes, of what the run
  /// holds and is about to allocate) exceeds the memory limit or the time is up.
  void check(std::uint64_t bytes) const;
  const PlanningLimits& limits() const { return limits_; }

 private:
  PlanningLimits limits_;
  std::chrono::steady_clock::time_point deadline_;
};

class TransitionSystem {
 public:
  /// `propositions` fixes the meaning of the PropSet labels (bit p = propositions[p]), normally the
  /// automaton's; services not listed do not appear in labels. Validates the problem.
  /// The budget's clock (problem.limits) runs from `start`.
  TransitionSystem(const PlanningProblem& problem, std::vector<std::string> propositions,
                   std::chrono::steady_clock::time_point start = std::chrono::steady_clock::now());

  int num_regions() const { return num_regions_; }
  int num_agents() const { return num_agents_; }
  int num_objects() const { return num_objects_; }
  const std::vector<std::string>& propositions() const { return propositions_; }

  /// The id of the initial state of Def. 7 (ii) (always 0).
  int initial_state() const { return 0; }
  /// States discovered so far (ids are 0 … num_discovered()−1, in discovery order).
  int num_discovered() const { return static_cast<int>(packed_.size()); }

  struct Successors {
    const std::uint32_t* first;
    const std::uint32_t* last;
    const std::uint32_t* begin() const { return first; }
    const std::uint32_t* end() const { return last; }
    std::size_t size() const { return static_cast<std::size_t>(last - first); }
  };
  /// The successor ids of `state`, including the all-idle self-loop, in a deterministic order.
  /// Generated on the first call; the range stays valid as long as the TS.
  Successors successors(int state);
  /// Cost of the round from `from` to its successor `to` (CostModel, sum over agents).
  double cost(int from, int to) const;
  /// Agent i's share of that cost (its own action's cost; 0 when it idles). cost() is the sum of the
  /// shares, or CostModel::idle_round when every share is 0.
  double agent_cost(int from, int to, int agent) const;
  /// L(π_s) of Def. 7 (v): union of the agents' and objects' services at their regions.
  PropSet label(int state) const { return labels_[state]; }

  DiscreteState state(int id) const;
  /// Region of agent i / object j in state `id`, and the agent holding object j (-1 if none).
  int region_of_agent(int id, int i) const { return agent_region(packed_[id], i); }
  int region_of_object(int id, int j) const { return object_region(packed_[id], j); }
  int holder_of_object(int id, int j) const;
  /// Every holder of object j in state `id` (bit i = agent i); 0 when it is free.
  std::uint64_t holders_of_object(int id, int j) const;
  /// How many agents carry object j together, and how many agents region k takes.
  int carriers(int j) const { return carriers_[j]; }
  int capacity(int k) const { return capacity_[k]; }
  /// Cost of one agent's motion between two regions, and of one grasp or release (CostModel).
  double motion_cost_between(int from_region, int to_region) const { return motion_cost(from_region, to_region); }
  double manipulation_cost() const { return cost_model_.manipulation; }
  /// The id of `state` if it has been discovered.
  std::optional<int> find(const DiscreteState& state) const;

  /// Discovers every reachable state (breadth first, ids in the order successors() would give them)
  /// and counts the transitions. Successor lists are not kept: successors() makes them on demand.
  /// Returns the reachable count. `progress` (may be empty) hears of it every 256 states.
  int explore_all(const PlanningProgressCallback& progress = {});
  /// Explores everything (explore_all) and returns the counts of Remark 2.
  TsCounts counts(const PlanningProgressCallback& progress = {});
  /// The smallest cost of any round that is not the all-idle self-loop (or idle_round if smaller):
  /// a lower bound for every transition.
  double min_transition_cost() const { return min_transition_cost_; }

  /// Bytes held by the TS's tables and successor lists (an estimate from their sizes).
  std::uint64_t memory_bytes() const;
  /// The run's budget check with the TS's own bytes plus `other_bytes` (the search's structures).
  void check_budget(std::uint64_t other_bytes = 0) const { budget_.check(memory_bytes() + other_bytes); }

 private:
  std::uint64_t pack(const DiscreteState& state) const;
  int intern(std::uint64_t packed);  // id of a packed state, discovering it if new
  std::optional<int> lookup(std::uint64_t packed) const;
  void expand(int state);
  void enumerate_successors(int state);  // packed successors of `state` into rounds_[0 … num_rounds_)
  bool known(std::uint64_t packed) const;
  // One choice of one actor (a free agent, or the group of an object's holders) for a round, as the
  // change it makes to the packed state: actors own disjoint fields, so a round is the XOR of its
  // actors' changes.
  struct ActorOption {
    std::uint64_t change;       // packed before XOR packed after, on this actor's fields
    int region;                 // where the actor's agents end the round
    int agents;                 // how many agents they are (1, or the group's carriers)
    std::uint32_t object_bit;   // the region its object ends in (a group), 0 for a free agent
    int grasped;                // the object a free agent grasps (joint grasp), −1 otherwise
  };
  struct RoundScratch;  // the round chosen so far (transition_system.cc)
  void enumerate_rounds(int actor, std::uint64_t next, std::uint32_t object_used, RoundScratch& scratch,
                        std::vector<std::uint64_t>& out) const;
  int agent_region(std::uint64_t packed, int i) const;
  int object_region(std::uint64_t packed, int j) const;
  int grasp_of(std::uint64_t packed, int i) const;  // -1 when free
  std::uint64_t with_agent_region(std::uint64_t packed, int i, int region) const;
  std::uint64_t with_object_region(std::uint64_t packed, int j, int region) const;
  std::uint64_t with_grasp(std::uint64_t packed, int i, int object) const;
  double motion_cost(int from, int to) const;

  PlanningBudget budget_;
  std::uint64_t edge_block_bytes_ = 0;
  int num_regions_, num_agents_, num_objects_;
  int region_bits_, grasp_bits_;
  CostModel cost_model_;
  std::vector<int> carriers_, capacity_;  // per object, per region
  std::vector<std::vector<double>> distance_;
  std::vector<std::string> propositions_;
  std::vector<std::vector<PropSet>> agent_labels_, object_labels_;  // [entity][region]
  double min_transition_cost_;

  std::vector<std::uint64_t> packed_;  // by id
  std::vector<PropSet> labels_;        // by id
  static constexpr std::uint64_t kEmptySlot = ~std::uint64_t{0};
  // Successor lists by id (nullptr until expanded), in blocks that never move, so that a list stays
  // valid while others are made.
  std::vector<const std::uint32_t*> edges_first_;
  std::vector<std::uint32_t> edges_count_;
  static constexpr std::size_t kMinEdgeBlock = 1024, kMaxEdgeBlock = std::size_t{1} << 20;
  std::vector<std::unique_ptr<std::uint32_t[]>> edge_blocks_;
  std::size_t block_used_ = 0, block_size_ = 0;
  std::vector<std::uint64_t> rounds_;  // scratch of enumerate_successors(), grown as needed, never shrunk
  std::size_t num_rounds_ = 0;         // the rounds it holds for the last state enumerated
  std::vector<ActorOption> options_;   // scratch of enumerate_successors(): every actor's options
  bool explored_ = false;
  std::uint64_t transitions_ = 0, self_loops_ = 0;  // counted by explore_all()
  // Bit set over packed states, when they have at most kMaxBitmapBits bits (32 MiB): a faster
  // "discovered?" test than the hash table for the hundreds of millions of rounds of explore_all().
  static constexpr int kMaxBitmapBits = 28;
  std::vector<std::uint64_t> seen_;
  // Open-addressing hash table packed state → id (empty slots hold kEmptySlot as key).
  std::vector<std::uint64_t> slot_key_;
  std::vector<std::uint32_t> slot_id_;
  void grow_table();
};

}  // namespace ferry::ltl
