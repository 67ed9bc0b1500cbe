#include "ltl/transition_system.h"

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
  std::uint64_t result = 1;
  for (int i = 1; i <= k; ++i) result = result * static_cast<std::uint64_t>(n - k + i) / i;  // exact at each step
  return result;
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

std::uint64_t occupancy_state_count(int K, int N, int M) {
  return saturating_mul(saturating_mul(falling(K, N), falling(K, M)), power(M + 1, N));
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
                         " MiB was reached (an estimated " + std::to_string(bytes >> 20) + " MiB in use)");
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
      distance_(problem.region_distance),
      propositions_(std::move(propositions)) {
  validate(problem);
  require_input(static_cast<int>(propositions_.size()) <= kMaxPropositions,
                "planning problem: the formulas use " + std::to_string(propositions_.size()) +
                    " propositions, at most " + std::to_string(kMaxPropositions) + " are supported");
  require_input(num_regions_ <= 32, "planning problem: at most 32 regions are supported (got " +
                                        std::to_string(num_regions_) + ")");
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

// Def. 7 (iii) by backtracking over agents: each agent picks one action compatible with the rounds
// chosen so far. `agent_used` / `object_used` are the regions already taken at the end of the round
// (objects nobody holds are in object_used from the start, since they cannot move).
void TransitionSystem::enumerate_rounds(int i, std::uint64_t next, std::uint32_t agent_used,
                                        std::uint32_t object_used, const int* region, const int* grasp,
                                        std::vector<std::uint64_t>& out) const {
  if (i == num_agents_) {
    out.push_back(next);
    // One state of many agents may have billions of rounds (about K^N): bound them as they come.
    if ((out.size() & 0xffff) == 0) check_budget();
    return;
  }
  const int here = region[i];
  const int held = grasp[i];
  const std::uint32_t here_bit = 1u << here;
  if (held < 0) {
    if (!(agent_used & here_bit)) {
      enumerate_rounds(i + 1, next, agent_used | here_bit, object_used, region, grasp, out);  // idle
      // (3) grasp: the object resting here, if any (nobody else can hold it: only one agent per region).
      for (int j = 0; j < num_objects_; ++j) {
        if (object_region(next, j) != here) continue;
        bool free = true;
        for (int other = 0; other < num_agents_; ++other) free = free && grasp[other] != j;
        if (free) enumerate_rounds(i + 1, with_grasp(next, i, j), agent_used | here_bit, object_used, region, grasp, out);
      }
    }
    for (int to = 0; to < num_regions_; ++to) {  // (1) transition π_k →_i π_k'
      if (to == here || (agent_used & (1u << to))) continue;
      enumerate_rounds(i + 1, with_agent_region(next, i, to), agent_used | (1u << to), object_used, region,
                       grasp, out);
    }
  } else {
    if (!(agent_used & here_bit) && !(object_used & here_bit)) {
      // idle holding, then (4) release: both keep the object where it is.
      enumerate_rounds(i + 1, next, agent_used | here_bit, object_used | here_bit, region, grasp, out);
      enumerate_rounds(i + 1, with_grasp(next, i, -1), agent_used | here_bit, object_used | here_bit, region,
                       grasp, out);
    }
    for (int to = 0; to < num_regions_; ++to) {  // (2) transportation π_k →T_{i,j} π_k'
      const std::uint32_t to_bit = 1u << to;
      if (to == here || (agent_used & to_bit) || (object_used & to_bit)) continue;
      enumerate_rounds(i + 1, with_object_region(with_agent_region(next, i, to), held, to), agent_used | to_bit,
                       object_used | to_bit, region, grasp, out);
    }
  }
}

void TransitionSystem::enumerate_successors(int state) {
  const std::uint64_t packed = packed_[state];
  int region[64], grasp[64];
  std::uint32_t resting = 0;  // regions of objects nobody holds
  for (int i = 0; i < num_agents_; ++i) {
    region[i] = agent_region(packed, i);
    grasp[i] = grasp_of(packed, i);
  }
  for (int j = 0; j < num_objects_; ++j) {
    bool held = false;
    for (int i = 0; i < num_agents_; ++i) held = held || grasp[i] == j;
    if (!held) resting |= 1u << object_region(packed, j);
  }
  rounds_.clear();
  enumerate_rounds(0, packed, 0, resting, region, grasp, rounds_);
}

void TransitionSystem::expand(int state) {
  enumerate_successors(state);
  const std::size_t count = rounds_.size();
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
  for (int i = 0; i < num_agents_; ++i)
    if (grasp_of(packed_[id], i) == j) return i;
  return -1;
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

int TransitionSystem::explore_all() {
  if (explored_) return num_discovered();
  // Breadth first, interning successors in the order successors() lists them, so ids are the same
  // as if every state had been expanded; the lists themselves are not kept (they can be ~2,000 per
  // state), successors() regenerates those the search asks for.
  transitions_ = self_loops_ = 0;
  for (int s = 0; s < num_discovered(); ++s) {
    if ((s & 255) == 0) check_budget();
    enumerate_successors(s);
    for (std::uint64_t successor : rounds_) {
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
  return bytes(packed_) + bytes(labels_) + bytes(edges_first_) + bytes(edges_count_) + bytes(rounds_) + bytes(seen_) +
         bytes(slot_key_) + bytes(slot_id_) + edge_block_bytes_;
}

TsCounts TransitionSystem::counts() {
  TsCounts counts;
  counts.bound = state_bound(num_regions_, num_agents_, num_objects_);
  counts.occupancy = occupancy_state_count(num_regions_, num_agents_, num_objects_);
  counts.reachable = static_cast<std::uint64_t>(explore_all());
  counts.transitions = transitions_;
  counts.self_loops = self_loops_;
  return counts;
}

}  // namespace ferry::ltl
