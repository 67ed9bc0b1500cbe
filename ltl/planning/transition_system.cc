#include "ltl/planning/transition_system.h"

#include <algorithm>
#include <type_traits>
#include <limits>
#include <map>
#include <memory>

#include "common/errors.h"

namespace ferry::ltl {
namespace {

constexpr std::uint64_t kSaturated = std::numeric_limits<std::uint64_t>::max();

std::uint64_t saturating_mul(std::uint64_t a, std::uint64_t b) {
  if (a != 0 && b > kSaturated / a) return kSaturated;
  return a * b;
}
std::uint64_t saturating_add(std::uint64_t a, std::uint64_t b) { return a > kSaturated - b ? kSaturated : a + b; }
std::uint64_t power(std::uint64_t base, int exponent) {
  std::uint64_t result = 1;
  for (int e = 0; e < exponent; ++e) result = saturating_mul(result, base);
  return result;
}
// n!/(n−k)!, 0 when k > n.
std::uint64_t falling(int n, int k) {
  if (k > n) return 0;
  std::uint64_t result = 1;
  for (int i = 0; i < k; ++i) result = saturating_mul(result, static_cast<std::uint64_t>(n - i));
  return result;
}
std::uint64_t binomial(int n, int k) {
  if (k < 0 || n < 0 || k > n) return 0;
  std::vector<std::uint64_t> row(k + 1, 0);  // Pascal's triangle, row by row: exact, saturating
  row[0] = 1;
  for (int r = 1; r <= n; ++r)
    for (int c = std::min(r, k); c >= 1; --c) row[c] = saturating_add(row[c], row[c - 1]);
  return row[k];
}
int bits_for(int values) {  // bits to store 0 … values−1
  int bits = 0;
  while ((1 << bits) < values) ++bits;
  return bits;
}
std::uint64_t splitmix(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

}  // namespace

std::uint64_t state_bound(int K, int N, int M) {
  return saturating_mul(power(K, N + M), power(M + 1, N));
}

std::uint64_t occupancy_state_count(int K, int N, int M) { return occupancy_state_count(std::vector<int>(K, 1), N, M); }

std::uint64_t occupancy_state_count(const std::vector<int>& region_capacity, int N, int M) {
  // placed[n]: ways to put n of the (labelled) agents into the regions seen so far; region k takes m
  // more of them, chosen among the n + m in C(n + m, m) ways.
  std::vector<std::uint64_t> placed(N + 1, 0);
  placed[0] = 1;
  for (int capacity : region_capacity) {
    std::vector<std::uint64_t> next(N + 1, 0);
    for (int n = 0; n <= N; ++n)
      for (int m = 0; m <= capacity && n + m <= N; ++m)
        next[n + m] = saturating_add(next[n + m], saturating_mul(placed[n], binomial(n + m, m)));
    placed.swap(next);
  }
  const int K = static_cast<int>(region_capacity.size());
  return saturating_mul(saturating_mul(placed[N], falling(K, M)), power(M + 1, N));
}

std::uint64_t grasp_consistent_state_count(int K, int N, int M) {
  // Choose c shared regions (agent and object), N−c agent-only and M−c object-only regions, assign
  // agents and objects to their regions (N! M!), and let each shared agent hold its object or not.
  std::uint64_t sum = 0;
  for (int c = 0; c <= std::min(N, M); ++c) {
    std::uint64_t term = saturating_mul(binomial(K, c), binomial(K - c, N - c));
    term = saturating_mul(term, binomial(K - N, M - c));
    term = saturating_mul(term, power(2, c));
    sum = saturating_add(sum, term);
  }
  return saturating_mul(saturating_mul(sum, falling(N, N)), falling(M, M));
}

PlanningBudget::PlanningBudget(const PlanningLimits& limits, std::chrono::steady_clock::time_point start)
    : limits_(limits),
      deadline_(start + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                            std::chrono::duration<double>(std::min(limits.max_seconds, 1e9)))) {}

void PlanningBudget::check(std::uint64_t bytes) const {
  if (bytes > limits_.max_memory_bytes)
    throw BudgetExceeded("the memory limit of " + std::to_string(limits_.max_memory_bytes >> 20) +
                         " MiB was reached (an estimated " + std::to_string(bytes >> 20) + " MiB needed)");
  if (std::chrono::steady_clock::now() > deadline_)
    throw BudgetExceeded("the time limit of " + full_precision(limits_.max_seconds) + " s was reached");
}

TransitionSystem::TransitionSystem(const PlanningProblem& problem, std::vector<std::string> propositions,
                                   std::chrono::steady_clock::time_point start)
    : budget_(problem.limits, start),
      num_regions_(static_cast<int>(problem.regions.size())),
      num_agents_(static_cast<int>(problem.agents.size())),
      num_objects_(static_cast<int>(problem.objects.size())),
      cost_model_(problem.cost),
      capacity_(problem.region_capacity),
      distance_(problem.region_distance),
      propositions_(std::move(propositions)) {
  validate(problem);
  require_input(static_cast<int>(propositions_.size()) <= kMaxPropositions,
                "planning problem: the formulas use " + std::to_string(propositions_.size()) +
                    " propositions, at most " + std::to_string(kMaxPropositions) + " are supported");
  require_input(num_regions_ <= 32, "planning problem: at most 32 regions are supported (got " +
                                        std::to_string(num_regions_) + ")");
  capacity_.resize(num_regions_, 1);
  for (const ObjectSpec& object : problem.objects) carriers_.push_back(object.carriers);
  region_bits_ = std::max(1, bits_for(num_regions_));
  grasp_bits_ = bits_for(num_objects_ + 1);
  const int total_bits = (num_agents_ + num_objects_) * region_bits_ + num_agents_ * grasp_bits_;
  // 63, not 64: the all-ones word must stay free as the hash table's empty marker.
  require_input(total_bits <= 63, "planning problem: K = " + std::to_string(num_regions_) + ", N = " +
                                      std::to_string(num_agents_) + ", M = " + std::to_string(num_objects_) +
                                      " needs " + std::to_string(total_bits) +
                                      " bits per state, at most 63 are supported");

  std::map<std::string, int> bit_of;
  for (size_t p = 0; p < propositions_.size(); ++p) bit_of[propositions_[p]] = static_cast<int>(p);
  auto label_table = [&](const std::vector<std::vector<std::string>>& services) {
    std::vector<PropSet> table(num_regions_, 0);
    for (int k = 0; k < num_regions_; ++k)
      for (const std::string& service : services[k]) {
        auto it = bit_of.find(service);
        if (it != bit_of.end()) table[k] |= PropSet{1} << it->second;
      }
    return table;
  };
  for (const AgentSpec& agent : problem.agents) agent_labels_.push_back(label_table(agent.services));
  for (const ObjectSpec& object : problem.objects) object_labels_.push_back(label_table(object.services));

  min_transition_cost_ = std::min(cost_model_.idle_round, cost_model_.manipulation);
  for (int a = 0; a < num_regions_; ++a)
    for (int b = 0; b < num_regions_; ++b)
      if (a != b) min_transition_cost_ = std::min(min_transition_cost_, motion_cost(a, b));

  DiscreteState initial;
  for (const AgentSpec& agent : problem.agents) initial.agent_region.push_back(agent.start_region);
  for (const ObjectSpec& object : problem.objects) initial.object_region.push_back(object.start_region);
  initial.grasp = problem.initial_grasp.empty() ? std::vector<int>(num_agents_, -1) : problem.initial_grasp;
  if (total_bits <= kMaxBitmapBits) seen_.assign((std::size_t{1} << total_bits) / 64 + 1, 0);
  slot_key_.assign(1024, kEmptySlot);
  slot_id_.assign(1024, 0);
  FERRY_CHECK(intern(pack(initial)) == 0);
}

double TransitionSystem::motion_cost(int from, int to) const {
  return cost_model_.motion == MotionCost::kUnit ? 1.0 : distance_[from][to];
}

int TransitionSystem::agent_region(std::uint64_t packed, int i) const {
  return static_cast<int>((packed >> (i * region_bits_)) & ((std::uint64_t{1} << region_bits_) - 1));
}
int TransitionSystem::object_region(std::uint64_t packed, int j) const {
  return agent_region(packed, num_agents_ + j);
}
int TransitionSystem::grasp_of(std::uint64_t packed, int i) const {
  if (grasp_bits_ == 0) return -1;
  const int shift = (num_agents_ + num_objects_) * region_bits_ + i * grasp_bits_;
  return static_cast<int>((packed >> shift) & ((std::uint64_t{1} << grasp_bits_) - 1)) - 1;
}
std::uint64_t TransitionSystem::with_agent_region(std::uint64_t packed, int i, int region) const {
  const int shift = i * region_bits_;
  const std::uint64_t mask = ((std::uint64_t{1} << region_bits_) - 1) << shift;
  return (packed & ~mask) | (static_cast<std::uint64_t>(region) << shift);
}
std::uint64_t TransitionSystem::with_object_region(std::uint64_t packed, int j, int region) const {
  return with_agent_region(packed, num_agents_ + j, region);
}
std::uint64_t TransitionSystem::with_grasp(std::uint64_t packed, int i, int object) const {
  const int shift = (num_agents_ + num_objects_) * region_bits_ + i * grasp_bits_;
  const std::uint64_t mask = ((std::uint64_t{1} << grasp_bits_) - 1) << shift;
  return (packed & ~mask) | (static_cast<std::uint64_t>(object + 1) << shift);
}

std::uint64_t TransitionSystem::pack(const DiscreteState& state) const {
  std::uint64_t packed = 0;
  for (int i = 0; i < num_agents_; ++i) packed = with_agent_region(packed, i, state.agent_region[i]);
  for (int j = 0; j < num_objects_; ++j) packed = with_object_region(packed, j, state.object_region[j]);
  if (grasp_bits_ > 0)
    for (int i = 0; i < num_agents_; ++i) packed = with_grasp(packed, i, state.grasp[i]);
  return packed;
}

DiscreteState TransitionSystem::state(int id) const {
  const std::uint64_t packed = packed_[id];
  DiscreteState s;
  for (int i = 0; i < num_agents_; ++i) s.agent_region.push_back(agent_region(packed, i));
  for (int j = 0; j < num_objects_; ++j) s.object_region.push_back(object_region(packed, j));
  for (int i = 0; i < num_agents_; ++i) s.grasp.push_back(grasp_of(packed, i));
  return s;
}

std::optional<int> TransitionSystem::lookup(std::uint64_t packed) const {
  const std::size_t mask = slot_key_.size() - 1;
  for (std::size_t slot = splitmix(packed) & mask;; slot = (slot + 1) & mask) {
    if (slot_key_[slot] == packed) return static_cast<int>(slot_id_[slot]);
    if (slot_key_[slot] == kEmptySlot) return std::nullopt;
  }
}

std::optional<int> TransitionSystem::find(const DiscreteState& state) const {
  if (static_cast<int>(state.agent_region.size()) != num_agents_ ||
      static_cast<int>(state.object_region.size()) != num_objects_ ||
      static_cast<int>(state.grasp.size()) != num_agents_)
    return std::nullopt;
  for (int r : state.agent_region)
    if (r < 0 || r >= num_regions_) return std::nullopt;
  for (int r : state.object_region)
    if (r < 0 || r >= num_regions_) return std::nullopt;
  for (int g : state.grasp)
    if (g < -1 || g >= num_objects_) return std::nullopt;
  return lookup(pack(state));
}

void TransitionSystem::grow_table() {
  std::vector<std::uint64_t> keys(slot_key_.size() * 2, kEmptySlot);
  std::vector<std::uint32_t> ids(keys.size(), 0);
  const std::size_t mask = keys.size() - 1;
  for (std::size_t id = 0; id < packed_.size(); ++id) {
    std::size_t slot = splitmix(packed_[id]) & mask;
    while (keys[slot] != kEmptySlot) slot = (slot + 1) & mask;
    keys[slot] = packed_[id];
    ids[slot] = static_cast<std::uint32_t>(id);
  }
  slot_key_.swap(keys);
  slot_id_.swap(ids);
}

bool TransitionSystem::known(std::uint64_t packed) const {
  if (!seen_.empty()) return seen_[packed >> 6] >> (packed & 63) & 1;
  return lookup(packed).has_value();
}

int TransitionSystem::intern(std::uint64_t packed) {
  const std::size_t mask = slot_key_.size() - 1;
  std::size_t slot = splitmix(packed) & mask;
  for (; slot_key_[slot] != kEmptySlot; slot = (slot + 1) & mask)
    if (slot_key_[slot] == packed) return static_cast<int>(slot_id_[slot]);
  const int id = static_cast<int>(packed_.size());
  FERRY_CHECK(packed_.size() < std::numeric_limits<std::uint32_t>::max());
  slot_key_[slot] = packed;
  slot_id_[slot] = static_cast<std::uint32_t>(id);
  packed_.push_back(packed);
  if (!seen_.empty()) seen_[packed >> 6] |= std::uint64_t{1} << (packed & 63);
  PropSet label = 0;
  for (int i = 0; i < num_agents_; ++i) label |= agent_labels_[i][agent_region(packed, i)];
  for (int j = 0; j < num_objects_; ++j) label |= object_labels_[j][object_region(packed, j)];
  labels_.push_back(label);
  edges_first_.push_back(nullptr);
  edges_count_.push_back(0);
  if (2 * packed_.size() > slot_key_.size()) {  // load factor ≤ 1/2
    check_budget(slot_key_.size() * 2 * (sizeof(std::uint64_t) + sizeof(std::uint32_t)));  // the new table
    grow_table();
  } else if ((packed_.size() & 4095) == 0) {
    check_budget();
  }
  return id;
}

struct TransitionSystem::RoundScratch {
  int first_option[65];  // actor a's options are options_[first_option[a] … first_option[a + 1])
  int actors = 0;
  int agents_at[32];     // agents at the end of the round chosen so far, per region
  int grasping[64];      // agents grasping each object in the round so far
  int partial_grasps = 0;  // objects that some but not all of their carriers grasp so far
  std::size_t rounds = 0;  // rounds written to the output so far
};

// Def. 7 (iii) by backtracking over actors: each picks one option compatible with the choices so
// far. `agents_at` counts the agents at the end of the round against the capacities; `object_used`
// marks the regions that hold an object at the end of the round (objects nobody holds are in it
// from the start, since they cannot move); a joint grasp takes all the object's carriers.
void TransitionSystem::enumerate_rounds(int actor, std::uint64_t next, std::uint32_t object_used, RoundScratch& scratch,
                                        std::vector<std::uint64_t>& out) const {
  int* agents_at = scratch.agents_at;
  const int first = scratch.first_option[actor], end = scratch.first_option[actor + 1];
  if (actor + 1 == scratch.actors) {
    // The last actor completes each round: every option is written and kept when it fits (without
    // a branch per option, which mispredicts often here and was most of the enumeration's time).
    std::size_t count = scratch.rounds;
    const std::size_t before = count, most = count + static_cast<std::size_t>(end - first);
    if (most > out.size()) {  // `out` only grows: no refill per state
      const std::size_t grown = std::max(most, 2 * out.size());
      // Checked before the new buffer exists: a growth of gigabytes would otherwise pass the memory
      // limit, and its copy overrun the time limit by seconds.
      check_budget(grown * sizeof(std::uint64_t));
      out.resize(grown);
    }
    std::uint64_t* rounds = out.data();
    for (int o = first; o < end; ++o) {
      const ActorOption& option = options_[o];
      const int j = option.grasped;
      int partial = scratch.partial_grasps;
      bool fits = (agents_at[option.region] + option.agents <= capacity_[option.region]) & !(object_used & option.object_bit);
      if (j >= 0) {
        fits = fits && scratch.grasping[j] < carriers_[j];
        partial += (scratch.grasping[j] == 0) - (scratch.grasping[j] + 1 == carriers_[j]);
      }
      rounds[count] = next ^ option.change;
      count += fits & (partial == 0);
    }
    // One state of many agents may have billions of rounds (about K^N): bound them as they come.
    if ((count >> 16) != (before >> 16)) check_budget();
    scratch.rounds = count;
    return;
  }
  for (int o = first; o < end; ++o) {
    const ActorOption& option = options_[o];
    if (agents_at[option.region] + option.agents > capacity_[option.region] || (object_used & option.object_bit)) continue;
    const int j = option.grasped;
    if (j >= 0 && scratch.grasping[j] == carriers_[j]) continue;
    agents_at[option.region] += option.agents;
    int grasp_change = 0;  // on the number of objects that some but not all of their carriers grasp
    if (j >= 0) {
      grasp_change = (scratch.grasping[j] == 0) - (scratch.grasping[j] + 1 == carriers_[j]);
      ++scratch.grasping[j];
      scratch.partial_grasps += grasp_change;
    }
    enumerate_rounds(actor + 1, next ^ option.change, object_used | option.object_bit, scratch, out);
    if (j >= 0) {
      --scratch.grasping[j];
      scratch.partial_grasps -= grasp_change;
    }
    agents_at[option.region] -= option.agents;
  }
}

void TransitionSystem::enumerate_successors(int state) {
  const std::uint64_t packed = packed_[state];
  int leader[64];             // per object: its lowest-numbered holder, −1 when free
  std::uint64_t holders[64];  // per object: its holders (bit i = agent i)
  int resting_at[32];         // the object nobody holds in each region, −1 if none
  std::fill(leader, leader + num_objects_, -1);
  std::fill(holders, holders + num_objects_, 0);
  std::fill(resting_at, resting_at + num_regions_, -1);
  for (int i = 0; i < num_agents_; ++i) {
    const int j = grasp_of(packed, i);
    if (j < 0) continue;
    if (leader[j] < 0) leader[j] = i;
    holders[j] |= std::uint64_t{1} << i;
  }
  std::uint32_t resting = 0;  // regions of objects nobody holds
  for (int j = 0; j < num_objects_; ++j) {
    if (leader[j] >= 0) continue;
    resting |= 1u << object_region(packed, j);
    resting_at[object_region(packed, j)] = j;
  }
  // The options of every actor, in the order of the rounds' listing: a free agent idles, grasps the
  // object resting in its region (if any), or goes to another region (1); the holders of one object
  // act as one group, decided by its lowest-numbered holder: idle holding, (4) release, or (2)
  // transport to another region.
  options_.clear();
  RoundScratch scratch;
  for (int i = 0; i < num_agents_; ++i) {
    const int here = agent_region(packed, i), held = grasp_of(packed, i);
    if (held >= 0 && leader[held] != i) continue;  // a fellow holder decided for the group
    scratch.first_option[scratch.actors++] = static_cast<int>(options_.size());
    if (held < 0) {
      options_.push_back({0, here, 1, 0, -1});
      if (resting_at[here] >= 0) options_.push_back({with_grasp(packed, i, resting_at[here]) ^ packed, here, 1, 0, resting_at[here]});
      for (int to = 0; to < num_regions_; ++to)
        if (to != here) options_.push_back({with_agent_region(packed, i, to) ^ packed, to, 1, 0, -1});
      continue;
    }
    const int group = carriers_[held];
    std::uint64_t released = packed;
    for (std::uint64_t bits = holders[held]; bits != 0; bits &= bits - 1) released = with_grasp(released, __builtin_ctzll(bits), -1);
    options_.push_back({0, here, group, 1u << here, -1});
    options_.push_back({released ^ packed, here, group, 1u << here, -1});
    for (int to = 0; to < num_regions_; ++to) {
      if (to == here) continue;
      std::uint64_t moved = with_object_region(packed, held, to);
      for (std::uint64_t bits = holders[held]; bits != 0; bits &= bits - 1) moved = with_agent_region(moved, __builtin_ctzll(bits), to);
      options_.push_back({moved ^ packed, to, group, 1u << to, -1});
    }
  }
  scratch.first_option[scratch.actors] = static_cast<int>(options_.size());
  std::fill(scratch.agents_at, scratch.agents_at + num_regions_, 0);
  std::fill(scratch.grasping, scratch.grasping + num_objects_, 0);
  if (scratch.actors == 0) {  // no agents: the all-idle round only
    if (rounds_.empty()) rounds_.resize(1);
    rounds_[scratch.rounds++] = packed;
  } else {
    enumerate_rounds(0, packed, resting, scratch, rounds_);
  }
  num_rounds_ = scratch.rounds;
}

void TransitionSystem::expand(int state) {
  enumerate_successors(state);
  const std::size_t count = num_rounds_;
  if (edge_blocks_.empty() || block_used_ + count > block_size_) {
    // A fresh block, twice the last one up to kMaxEdgeBlock (small systems stay small); old blocks
    // never move. Left uninitialized: every entry is written before it is read.
    block_size_ = std::max(std::min(2 * block_size_, kMaxEdgeBlock), std::max<std::size_t>(kMinEdgeBlock, count));
    check_budget(block_size_ * sizeof(std::uint32_t));
    edge_blocks_.emplace_back(new std::uint32_t[block_size_]);
    edge_block_bytes_ += block_size_ * sizeof(std::uint32_t);
    block_used_ = 0;
  }
  std::uint32_t* first = edge_blocks_.back().get() + block_used_;
  block_used_ += count;
  for (std::size_t e = 0; e < count; ++e) first[e] = static_cast<std::uint32_t>(intern(rounds_[e]));
  edges_first_[state] = first;
  edges_count_[state] = static_cast<std::uint32_t>(count);
}

TransitionSystem::Successors TransitionSystem::successors(int state) {
  if (edges_first_[state] == nullptr) expand(state);
  const std::uint32_t* first = edges_first_[state];
  return {first, first + edges_count_[state]};
}

int TransitionSystem::holder_of_object(int id, int j) const {
  const std::uint64_t holders = holders_of_object(id, j);
  return holders == 0 ? -1 : __builtin_ctzll(holders);
}

std::uint64_t TransitionSystem::holders_of_object(int id, int j) const {
  std::uint64_t holders = 0;
  for (int i = 0; i < num_agents_; ++i)
    if (grasp_of(packed_[id], i) == j) holders |= std::uint64_t{1} << i;
  return holders;
}

double TransitionSystem::agent_cost(int from, int to, int agent) const {
  const std::uint64_t a = packed_[from], b = packed_[to];
  const int ra = agent_region(a, agent), rb = agent_region(b, agent);
  if (ra != rb) return motion_cost(ra, rb);
  return grasp_of(a, agent) != grasp_of(b, agent) ? cost_model_.manipulation : 0.0;
}

double TransitionSystem::cost(int from, int to) const {
  double total = 0;
  for (int i = 0; i < num_agents_; ++i) total += agent_cost(from, to, i);
  return total > 0 ? total : cost_model_.idle_round;
}

int TransitionSystem::explore_all(const PlanningProgressCallback& progress) {
  if (explored_) return num_discovered();
  // Breadth first, interning successors in the order successors() lists them, so ids are the same
  // as if every state had been expanded; the lists themselves are not kept (they can be ~2,000 per
  // state), successors() regenerates those the search asks for.
  transitions_ = self_loops_ = 0;
  for (int s = 0; s < num_discovered(); ++s) {
    if ((s & 255) == 0) {
      check_budget();
      if (progress) progress({PlanningProgress::Phase::kExplore, static_cast<std::uint64_t>(s), static_cast<std::uint64_t>(num_discovered())});
    }
    enumerate_successors(s);
    for (std::size_t e = 0; e < num_rounds_; ++e) {
      const std::uint64_t successor = rounds_[e];
      if (successor == packed_[s])
        ++self_loops_;
      else
        ++transitions_;
      if (!known(successor)) intern(successor);
    }
  }
  explored_ = true;
  return num_discovered();
}

std::uint64_t TransitionSystem::memory_bytes() const {
  auto bytes = [](const auto& vector) {
    return static_cast<std::uint64_t>(vector.capacity()) * sizeof(typename std::decay_t<decltype(vector)>::value_type);
  };
  return bytes(packed_) + bytes(labels_) + bytes(edges_first_) + bytes(edges_count_) + bytes(rounds_) + bytes(options_) + bytes(seen_) +
         bytes(slot_key_) + bytes(slot_id_) + edge_block_bytes_;
}

TsCounts TransitionSystem::counts(const PlanningProgressCallback& progress) {
  TsCounts counts;
  counts.bound = state_bound(num_regions_, num_agents_, num_objects_);
  counts.occupancy = occupancy_state_count(capacity_, num_agents_, num_objects_);
  counts.reachable = static_cast<std::uint64_t>(explore_all(progress));
  counts.transitions = transitions_;
  counts.self_loops = self_loops_;
  return counts;
}

}  // namespace ferry::ltl
