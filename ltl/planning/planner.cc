#include "ltl/planning/planner.h"

#include <algorithm>
#include <chrono>
#include <functional>
#include <unordered_map>
#include <cmath>
#include <limits>
#include <new>
#include <queue>
#include <set>

#include "common/echoed.h"
#include "common/errors.h"
#include "ltl/automata/formula.h"
#include "ltl/planning/internal/lasso_search.h"
#include "ltl/planning/internal/pair_key_table.h"
#include "ltl/planning/internal/region_relaxation.h"
#include "ltl/automata/translate.h"

namespace ferry::ltl {
namespace {

constexpr std::uint64_t kPrefixLayer = ~std::uint64_t{0};
constexpr std::uint32_t kNoNode = ~std::uint32_t{0};

// A node of the two-layer search graph. Prefix layer: key (product state, kPrefixLayer). Cycle
// layer: key (anchor product state, TS state << 32 | moved bit | lap relation id).
struct Node {
  std::uint64_t key_a, key_b;
  double g;
  double h;  // the lower bound, computed once
  std::uint32_t parent;
};

// Node store: nodes by number, indexed by key.
class NodeTable {
 public:
  // The node with this key, or kNoNode.
  std::uint32_t find(std::uint64_t a, std::uint64_t b) const {
    const std::uint32_t* id = index_.find(a, b);
    return id == nullptr ? kNoNode : *id;
  }
  // A new node (the key must not exist yet) with g = +inf.
  std::uint32_t add(std::uint64_t a, std::uint64_t b, double h) {
    FERRY_CHECK(nodes_.size() < kNoNode);
    const auto id = static_cast<std::uint32_t>(nodes_.size());
    bool created;
    index_.find_or_add(a, b, id, created);
    nodes_.push_back({a, b, std::numeric_limits<double>::infinity(), h, kNoNode});
    return id;
  }
  Node& operator[](std::uint32_t id) { return nodes_[id]; }
  std::size_t size() const { return nodes_.size(); }

 private:
  std::vector<Node> nodes_;
  internal::PairKeyTable<std::uint32_t> index_;
};

// Lower bounds of keys that were not made nodes (their bound already reached the search's limit),
// so that a key relaxed again from another parent is not estimated again: direct mapped, a newer
// key replaces an older one.
class EstimateCache {
 public:
  explicit EstimateCache(std::size_t min_entries) {
    std::size_t size = 256;
    while (size < min_entries && size < (std::size_t{1} << 20)) size *= 2;
    entries_.resize(size);
  }
  const double* find(std::uint64_t a, std::uint64_t b) const {
    const Entry& e = entries_[internal::mix_pair(a, b) & (entries_.size() - 1)];
    return e.used && e.a == a && e.b == b ? &e.h : nullptr;
  }
  void put(std::uint64_t a, std::uint64_t b, double h) {
    entries_[internal::mix_pair(a, b) & (entries_.size() - 1)] = {a, b, h, true};
  }

 private:
  struct Entry {
    std::uint64_t a = 0, b = 0;
    double h = 0;
    bool used = false;
  };
  std::vector<Entry> entries_;
};

struct QueueEntry {
  double f;  // g + h
  double g;
  std::uint32_t node;
  // Smallest f first; among equal f the deepest (largest g), which reaches a goal without expanding
  // every node of the last f level; then by node number, the deterministic discovery order.
  bool operator<(const QueueEntry& o) const {
    if (f != o.f) return f > o.f;
    if (g != o.g) return g < o.g;
    return node > o.node;
  }
};

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace

void canonicalize(std::vector<int>& prefix, std::vector<int>& cycle) {
  FERRY_CHECK(!cycle.empty());
  const std::size_t length = cycle.size();
  for (std::size_t period = 1; period <= length; ++period) {
    if (length % period != 0) continue;
    bool repeats = true;
    for (std::size_t i = period; i < length && repeats; ++i) repeats = cycle[i] == cycle[i - period];
    if (repeats) {
      cycle.resize(period);
      break;
    }
  }
  // prefix = u·p and cycle = v·p give the same run as prefix u and cycle p·v.
  while (!prefix.empty() && prefix.back() == cycle.back()) {
    cycle.insert(cycle.begin(), cycle.back());
    cycle.pop_back();
    prefix.pop_back();
  }
}

double lasso_prefix_cost(const TransitionSystem& ts, const std::vector<int>& prefix, const std::vector<int>& cycle) {
  double cost = 0;
  for (std::size_t i = 0; i < prefix.size(); ++i)
    cost += ts.cost(prefix[i], i + 1 < prefix.size() ? prefix[i + 1] : cycle.front());
  return cost;
}

double lasso_cycle_cost(const TransitionSystem& ts, const std::vector<int>& cycle) {
  double cost = 0;
  for (std::size_t i = 0; i < cycle.size(); ++i) cost += ts.cost(cycle[i], cycle[(i + 1) % cycle.size()]);
  return cost;
}

namespace {

// Lap relations: what one traversal of a TS walk does to the automaton. Entry [i][j] of a relation
// (|Q| × |Q| words) has kReachBit set if reading the walk's labels can lead from state i to state j,
// and in bits 0 … 30 the union of the marks over all such automaton paths. Relations are interned
// (equal relations share an id) and their compositions cached.
class LapRelations {
 public:
  static constexpr std::uint32_t kReachBit = 1u << 31;

  explicit LapRelations(const Product& product) : product_(product), n_(product.num_automaton_states()) {
    reserve_matrix();
    std::vector<std::uint32_t> identity(static_cast<std::size_t>(n_) * n_, 0);
    for (int i = 0; i < n_; ++i) identity[static_cast<std::size_t>(i) * n_ + i] = kReachBit;
    identity_ = intern(identity);
  }
  int identity() const { return identity_; }

  // The letter (automaton step matrix) of a label; labels with equal letters share an id.
  int letter_id(PropSet label) {
    auto it = letter_of_label_.find(label);
    if (it != letter_of_label_.end()) return it->second;
    reserve_matrix();
    std::vector<std::uint32_t> matrix(static_cast<std::size_t>(n_) * n_, 0);
    for (int j = 0; j < n_; ++j)
      for (const Product::Edge& edge : product_.automaton_edges(j))
        if (edge.guard->matches(label)) matrix[static_cast<std::size_t>(j) * n_ + edge.target] |= kReachBit | edge.marks;
    const int id = static_cast<int>(letters_.size());
    std::uint32_t marks = 0;
    for (std::uint32_t entry : matrix) marks |= entry & ~kReachBit;
    letter_marks_.push_back(marks);
    letters_.push_back(std::move(matrix));
    bytes_ += matrix_bytes();
    letter_of_label_.emplace(label, id);
    return id;
  }

  // The relation of the walk extended by one step that reads `letter`.
  int step(int relation, int letter) {
    std::vector<int>& row = step_cache_[relation];
    if (static_cast<int>(row.size()) <= letter) row.resize(letters_.size(), -1);
    if (row[letter] >= 0) return row[letter];
    const std::vector<std::uint32_t>& r = relations_[relation];
    const std::vector<std::uint32_t>& e = letters_[letter];
    reserve_matrix();
    std::vector<std::uint32_t> result(r.size(), 0);
    for (int i = 0; i < n_; ++i) {
      if ((i & 63) == 0) product_.ts().check_budget(bytes_);  // |Q|³ steps: a large automaton is slow
      for (int j = 0; j < n_; ++j) {
        const std::uint32_t rij = r[static_cast<std::size_t>(i) * n_ + j];
        if (!rij) continue;
        for (int k = 0; k < n_; ++k) {
          const std::uint32_t ejk = e[static_cast<std::size_t>(j) * n_ + k];
          if (ejk) result[static_cast<std::size_t>(i) * n_ + k] |= rij | ejk;
        }
      }
    }
    const int id = intern(result);
    step_cache_[relation][letter] = id;  // `row` may have moved: intern() grows step_cache_
    return id;
  }

  /// The marks that some automaton edge reading the letter carries.
  std::uint32_t letter_marks(int letter) const { return letter_marks_[letter]; }

  /// Entry [from][to] of a letter's step matrix (kReachBit | marks, or 0 without an edge).
  std::uint32_t letter_entry(int letter, int from, int to) const {
    return letters_[letter][static_cast<std::size_t>(from) * n_ + to];
  }
  int num_automaton_states() const { return n_; }

  /// Bytes held by letters and relations (each |Q|² words; a relation is kept twice, as a value
  /// and as its key).
  std::uint64_t bytes() const { return bytes_; }

  /// Marks carried by some entry of the relation (the walk has collected them somewhere).
  std::uint32_t marks_seen(int relation) const { return marks_seen_[relation]; }

  // Whether the word (walk)^ω is accepted from automaton state q: in the graph whose edges are the
  // reachable pairs of the relation, q reaches a non-trivial SCC whose internal pairs carry every
  // mark. (Each pair stands for automaton paths along one lap; inside an SCC a run can take every
  // one of them infinitely often, so the union of their marks is what counts.)
  bool accepts_from(int relation, int q) {
    auto cached = accepting_.find(relation);
    if (cached == accepting_.end()) cached = accepting_.emplace(relation, accepting_states(relation)).first;
    return cached->second[q];
  }

 private:
  struct VectorHash {
    std::size_t operator()(const std::vector<std::uint32_t>& v) const {
      std::uint64_t h = 0x84222325cbf29ce4ULL;
      for (std::uint32_t x : v) h = (h ^ x) * 0x100000001b3ULL;
      return static_cast<std::size_t>(h);
    }
  };

  // Checks the budget for one more |Q|² matrix before it is allocated (with |Q| = 65,536 one
  // would take 16 GiB): the new one and, when it is interned, its two stored copies.
  void reserve_matrix() const { product_.ts().check_budget(bytes_ + 3 * matrix_bytes()); }
  std::uint64_t matrix_bytes() const { return static_cast<std::uint64_t>(n_) * n_ * sizeof(std::uint32_t); }

  int intern(const std::vector<std::uint32_t>& relation) {
    auto it = ids_.find(relation);
    if (it != ids_.end()) return it->second;
    bytes_ += 2 * matrix_bytes();
    const int id = static_cast<int>(relations_.size());
    FERRY_CHECK(relations_.size() < (1u << 31) - 1);  // ids share a word with the search's moved bit
    relations_.push_back(relation);
    ids_.emplace(relation, id);
    std::uint32_t marks = 0;
    for (std::uint32_t entry : relation) marks |= entry & ~kReachBit;
    marks_seen_.push_back(marks);
    step_cache_.emplace_back();
    return id;
  }

  std::vector<bool> accepting_states(int relation) const {
    const std::vector<std::uint32_t>& r = relations_[relation];
    std::vector<std::vector<int>> graph(n_);
    for (int i = 0; i < n_; ++i)
      for (int j = 0; j < n_; ++j)
        if (r[static_cast<std::size_t>(i) * n_ + j]) graph[i].push_back(j);
    const std::vector<int> component = strongly_connected_components(graph);
    const int count = n_ == 0 ? 0 : *std::max_element(component.begin(), component.end()) + 1;
    std::vector<std::uint32_t> marks(count, 0);
    std::vector<bool> nontrivial(count, false);
    for (int i = 0; i < n_; ++i)
      for (int j : graph[i])
        if (component[i] == component[j]) {
          nontrivial[component[i]] = true;
          marks[component[i]] |= r[static_cast<std::size_t>(i) * n_ + j] & ~kReachBit;
        }
    std::vector<bool> accepts(n_, false);
    for (int i = 0; i < n_; ++i) accepts[i] = nontrivial[component[i]] && marks[component[i]] == product_.all_marks();
    for (bool changed = true; changed;) {  // backward closure: states that reach an accepting SCC
      changed = false;
      for (int i = 0; i < n_; ++i)
        for (int j : graph[i])
          if (!accepts[i] && accepts[j]) accepts[i] = changed = true;
    }
    return accepts;
  }

  const Product& product_;
  int n_;
  std::uint64_t bytes_ = 0;
  int identity_;
  std::vector<std::vector<std::uint32_t>> relations_;
  std::unordered_map<std::vector<std::uint32_t>, int, VectorHash> ids_;
  std::vector<std::vector<std::uint32_t>> letters_;
  std::vector<std::uint32_t> letter_marks_;  // by letter id
  std::unordered_map<PropSet, int> letter_of_label_;
  std::vector<std::uint32_t> marks_seen_;      // by relation id
  std::vector<std::vector<int>> step_cache_;  // [relation][letter] → relation, −1 if not computed
  std::unordered_map<int, std::vector<bool>> accepting_;
};

// D_T(s): the least cost, counting only agent `agent`'s share of each round, from s to any state
// of `targets` (+inf if none is reachable). Rounds are reversible at equal cost
// (transition_system.h), so this is also the least such cost from T to s.
std::vector<double> agent_distances_to(TransitionSystem& ts, const std::vector<int>& targets, int agent) {
  std::vector<double> distance(ts.num_discovered(), std::numeric_limits<double>::infinity());
  using Entry = std::pair<double, int>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> queue;
  for (int t : targets) {
    distance[t] = 0;
    queue.push({0.0, t});
  }
  while (!queue.empty()) {
    const auto [d, s] = queue.top();
    queue.pop();
    if (d > distance[s]) continue;
    for (std::uint32_t t : ts.successors(s)) {
      const double candidate = d + ts.agent_cost(s, static_cast<int>(t), agent);
      if (candidate < distance[t]) {
        distance[t] = candidate;
        queue.push({candidate, static_cast<int>(t)});
      }
    }
  }
  return distance;
}

}  // namespace

// The search graph has two layers. Prefix layer: product states (s, q) with TS costs, so a node's
// distance is the cheapest prefix reaching (s, q). From (x, q) the search may enter the cycle layer
// at no cost, as (anchor (x, q), TS state x, identity relation); a cycle-layer node (anchor, y, R)
// walks the TS with β · TS costs while R tracks the lap relation of the walk from x. It is a goal
// when the walk is back at x, has moved, and walk^ω is accepted from q. A TS lasso u v^ω is accepted
// iff such a pair exists (prefix reading u to (x, q), cycle v), so the first goal popped is the
// cheapest c(u) + β c(v) over all accepted TS lassos, whatever automaton recognizes φ.
//
// The search is A* with consistent lower bounds. Marks collected where one entity stands in one
// region are bounded by the region relaxation (region_relaxation.h): the agents' walks through the
// regions that they and the objects still need, back to the anchor's regions, plus unavoidable
// grasps and releases. For any other mark k, D_ik is agent i's share of the cost to reach a state
// whose label lets the automaton collect k: on a cycle at anchor x that still misses k, agent i pays
// ≥ D_ik(y) + D_ik(x) (reach T_k and come back); to get back to x it pays ≥ |D_ik(y) − D_ik(x)|
// (triangle inequality on the reversible TS); the shares of the agents add up. The cycle needs one
// more round unless it is at x already. A prefix node must still pay for a cycle and for reaching
// every mark (prefix_bound below). Each bound is the optimum of a relaxation, so it drops by at most
// the cost of a round; nodes are reopened anyway if a cheaper path turns up.
namespace {

constexpr std::uint32_t kMoved = 1u << 31;  // cycle layer: the walk has made at least one round

// The lower bounds of the search (the comment above): per TS state its letter and, per mark, the
// states that collect it; the region relaxation for marks of the form "entity in region" and the
// agents' shares D[i][k] of the cost to reach the others.
class LassoBounds {
 public:
  LassoBounds(Product& product, LapRelations& laps, double beta)
      : ts_(product.ts()), beta_(beta), num_states_(ts_.num_discovered()),
        min_round_(ts_.min_transition_cost()), letter_(num_states_), collecting_(product.num_marks()),
        relaxation_(ts_, collect_marks(laps)), other_marks_(relaxation_.unclassified_marks()),
        prefix_bound_of_(num_states_, std::numeric_limits<double>::quiet_NaN()) {
    const int m = product.num_marks();
    for (int k = 0; k < m; ++k) every_mark_reachable_ = every_mark_reachable_ && !collecting_[k].empty();
    // A round's cost is the sum of the agents' shares, so these bounds of the agents add up: agent
    // i must itself pay D[i][k] to help reach T_k, whoever else moves.
    D_.assign(ts_.num_agents(), std::vector<std::vector<double>>(m));
    for (int k = 0; k < m; ++k)
      if ((other_marks_ >> k & 1) && !collecting_[k].empty())
        for (int i = 0; i < ts_.num_agents(); ++i) D_[i][k] = agent_distances_to(ts_, collecting_[k], i);
    // Every cycle costs at least `least_cycle_` (the bound at its own start); a prefix node s must
    // still pay for one: d(s, x) + β·C(x) ≥ [d(s, x) + C(x)] + (β − 1)·C(x), where the bracket is a
    // run from s that collects every mark (≥ future_cost(s)) and C(x) ≥ least_cycle_.
    if (every_mark_reachable_)
      for (int x = 0; x < num_states_; ++x)
        least_cycle_ = std::min(least_cycle_, cycle_bound(x, x, product.all_marks(), false) / beta_);
  }

  int letter(int state) const { return letter_[state]; }

  // A cycle at anchor x, now at y, still missing the marks `unseen`; `moved`: it made a round.
  double cycle_bound(int x, int y, std::uint32_t unseen, bool moved) {
    const double walk = std::max(other_marks_cycle(x, y, unseen), relaxation_.cycle_cost(x, y, unseen));
    return beta_ * std::max(walk, (moved && y == x) ? 0.0 : min_round_);
  }

  // A prefix node at TS state s: it must still reach every mark and pay for a cycle (cached).
  double prefix_bound(int s) {
    if (std::isnan(prefix_bound_of_[s])) prefix_bound_of_[s] = prefix_bound_uncached(s);
    return prefix_bound_of_[s];
  }

 private:
  // Fills letter_ and collecting_[k], the states whose label lets the automaton collect mark k.
  const std::vector<std::vector<int>>& collect_marks(LapRelations& laps) {
    for (int s = 0; s < num_states_; ++s) letter_[s] = laps.letter_id(ts_.label(s));
    for (int s = 0; s < num_states_; ++s)
      for (std::uint32_t bits = laps.letter_marks(letter_[s]); bits != 0; bits &= bits - 1)
        collecting_[__builtin_ctz(bits)].push_back(s);
    return collecting_;
  }

  double other_marks_cycle(int x, int y, std::uint32_t unseen) const {
    double agents = 0;
    for (int i = 0; i < ts_.num_agents(); ++i) {
      double share = 0;
      for (std::uint32_t bits = other_marks_; bits != 0; bits &= bits - 1) {
        const int k = __builtin_ctz(bits);
        if (collecting_[k].empty()) continue;
        const double dy = D_[i][k][y], dx = D_[i][k][x];
        if (unseen >> k & 1) share = std::max(share, dy + dx);  // reach T_k, then back to x
        // landmarks: the walk must get back to x
        if (std::isfinite(dy) && std::isfinite(dx)) share = std::max(share, std::abs(dy - dx));
      }
      agents += share;
    }
    return agents;
  }

  double prefix_bound_uncached(int s) {
    if (!every_mark_reachable_) return std::numeric_limits<double>::infinity();
    double agents = 0;
    for (int i = 0; i < ts_.num_agents(); ++i) {
      double farthest = 0;
      for (std::uint32_t bits = other_marks_; bits != 0; bits &= bits - 1) farthest = std::max(farthest, D_[i][__builtin_ctz(bits)][s]);
      agents += farthest;
    }
    const double future = std::min(1.0, beta_) * relaxation_.future_cost(s) + std::max(0.0, beta_ - 1) * least_cycle_;
    return std::max({std::min(1.0, 2 * beta_) * agents, beta_ * least_cycle_, future});
  }

  TransitionSystem& ts_;
  double beta_;
  int num_states_;
  double min_round_;
  std::vector<int> letter_;
  std::vector<std::vector<int>> collecting_;
  bool every_mark_reachable_ = true;
  RegionRelaxation relaxation_;
  std::uint32_t other_marks_;
  std::vector<std::vector<std::vector<double>>> D_;
  double least_cycle_ = std::numeric_limits<double>::infinity();
  std::vector<double> prefix_bound_of_;
};

// A lasso found by one search, canonical, with its cost.
struct FoundLasso {
  std::vector<int> prefix, cycle;
  double cost = std::numeric_limits<double>::infinity();
};

// One best-first search. f = g + weight · h: weight 1 is exact A*, a larger weight finds a good
// lasso fast. Nodes whose admissible estimate g + h reaches `bound` are never created, since they
// cannot beat a lasso already known to cost `bound`. Counts into `stats` (product states, nodes).
FoundLasso search_lasso(Product& product, LapRelations& laps, LassoBounds& bounds, double beta, double weight, double bound,
                        Lasso& stats, const PlanningProgressCallback& progress) {
  TransitionSystem& ts = product.ts();
  // A node and its slot in the table's index (at most half full: two slots of a key pair and id).
  constexpr std::uint64_t kBytesPerNode = sizeof(Node) + 2 * (2 * sizeof(std::uint64_t) + sizeof(std::uint32_t));
  NodeTable nodes;
  EstimateCache pruned(4 * static_cast<std::size_t>(ts.num_discovered()));
  std::priority_queue<QueueEntry> queue;
  // `estimate()` gives the node's lower bound; it is called only for keys never estimated before.
  auto relax = [&](std::uint64_t a, std::uint64_t b, double g, auto&& estimate, std::uint32_t parent) {
    std::uint32_t id = nodes.find(a, b);
    if (id == kNoNode) {
      const double* known = pruned.find(a, b);
      const double h = known != nullptr ? *known : estimate();
      if (!(g + h < bound)) {  // also drops h = inf: some mark is out of reach this way
        if (known == nullptr) pruned.put(a, b, h);
        return;
      }
      id = nodes.add(a, b, h);
      if (b == kPrefixLayer) ++stats.product_states;
    }
    Node& n = nodes[id];
    if (g < n.g && g + n.h < bound) {
      n.g = g;
      n.parent = parent;
      queue.push({g + weight * n.h, g, id});
    }
  };
  for (ProductState p : product.initial_states())
    relax(p, kPrefixLayer, 0.0, [&] { return bounds.prefix_bound(product.ts_state(p)); }, kNoNode);

  std::uint32_t goal = kNoNode;
  while (!queue.empty()) {
    const QueueEntry top = queue.top();
    queue.pop();
    Node& node = nodes[top.node];
    if (top.g > node.g) continue;  // a stale entry
    if ((++stats.search_nodes & 1023) == 0) {
      ts.check_budget(laps.bytes() + nodes.size() * kBytesPerNode + queue.size() * sizeof(QueueEntry));
      if (progress) progress({PlanningProgress::Phase::kSearch, stats.search_nodes, stats.product_states});
    }
    const double g = node.g;
    const std::uint64_t key_a = node.key_a, key_b = node.key_b;  // `node` may move while relaxing

    if (key_b == kPrefixLayer) {
      // Product successors (label of the entered state), one per distinct (s', q') whatever the
      // number of parallel automaton edges.
      const ProductState at = key_a;
      const int s = product.ts_state(at), q = product.automaton_state(at);
      for (std::uint32_t next : ts.successors(s)) {
        const double cost = ts.cost(s, static_cast<int>(next));
        const auto h = [&] { return bounds.prefix_bound(static_cast<int>(next)); };
        for (int q_next = 0; q_next < laps.num_automaton_states(); ++q_next)
          if (laps.letter_entry(bounds.letter(static_cast<int>(next)), q, q_next))
            relax(product.make(static_cast<int>(next), q_next), kPrefixLayer, g + cost, h, top.node);
      }
      if (product.may_reach_acceptance(q))
        relax(at, static_cast<std::uint64_t>(s) << 32 | laps.identity(), g,
              [&] { return bounds.cycle_bound(s, s, product.all_marks() & ~laps.marks_seen(laps.identity()), false); },
              top.node);
      continue;
    }

    const ProductState anchor = key_a;
    const int x = product.ts_state(anchor);
    const int at = static_cast<int>(key_b >> 32);
    const auto word = static_cast<std::uint32_t>(key_b & 0xffffffffu);
    const int relation = static_cast<int>(word & ~kMoved);
    if ((word & kMoved) && at == x && laps.accepts_from(relation, product.automaton_state(anchor))) {
      goal = top.node;
      break;
    }
    for (std::uint32_t next : ts.successors(at)) {
      const int next_relation = laps.step(relation, bounds.letter(static_cast<int>(next)));
      const std::uint32_t unseen = product.all_marks() & ~laps.marks_seen(next_relation);
      relax(anchor, static_cast<std::uint64_t>(next) << 32 | kMoved | static_cast<std::uint32_t>(next_relation),
            g + beta * ts.cost(at, static_cast<int>(next)),
            [&] { return bounds.cycle_bound(x, static_cast<int>(next), unseen, true); }, top.node);
    }
  }
  FoundLasso found;
  if (goal == kNoNode) return found;
  // Walk back: cycle-layer nodes down to the anchor's entry node, then the prefix layer.
  std::vector<int> cycle_reversed, prefix_reversed;
  std::uint32_t id = nodes[goal].parent;
  for (; nodes[id].key_b != kPrefixLayer; id = nodes[id].parent)
    cycle_reversed.push_back(static_cast<int>(nodes[id].key_b >> 32));
  // `id` is the prefix node of the anchor itself: the cycle starts there, the prefix ends before.
  for (id = nodes[id].parent; id != kNoNode; id = nodes[id].parent)
    prefix_reversed.push_back(product.ts_state(nodes[id].key_a));
  found.cycle.assign(cycle_reversed.rbegin(), cycle_reversed.rend());
  found.prefix.assign(prefix_reversed.rbegin(), prefix_reversed.rend());
  canonicalize(found.prefix, found.cycle);
  found.cost = lasso_prefix_cost(ts, found.prefix, found.cycle) + beta * lasso_cycle_cost(ts, found.cycle);
  // The canonical form is the same run, never dearer than the product lasso it came from.
  FERRY_CHECK(found.cost <= nodes[goal].g + 1e-9 * (1 + nodes[goal].g));
  return found;
}

}  // namespace

Lasso find_cheapest_lasso(Product& product, double beta, const PlanningProgressCallback& progress) {
  TransitionSystem& ts = product.ts();
  ts.explore_all();
  Lasso result;
  LapRelations laps(product);
  LassoBounds bounds(product, laps, beta);
  // A quick weighted search gives an upper bound; the exact search then only creates nodes that
  // could beat it. If it finds nothing cheaper, the first lasso was optimal.
  constexpr double kQuickWeight = 1.5;
  FoundLasso best = search_lasso(product, laps, bounds, beta, kQuickWeight, std::numeric_limits<double>::infinity(), result, progress);
  if (!best.cycle.empty()) {
    // Strictly cheaper by more than summation noise (1e-9 relative).
    FoundLasso better = search_lasso(product, laps, bounds, beta, 1.0, best.cost - 1e-9 * (1 + best.cost), result, progress);
    if (!better.cycle.empty()) best = std::move(better);
  }
  if (best.cycle.empty()) return result;
  result.prefix = std::move(best.prefix);
  result.cycle = std::move(best.cycle);
  result.prefix_cost = lasso_prefix_cost(ts, result.prefix, result.cycle);
  result.cycle_cost = lasso_cycle_cost(ts, result.cycle);
  return result;
}

const char* status_name(PlanStatus status) {
  switch (status) {
    case PlanStatus::kSatisfied: return "satisfied";
    case PlanStatus::kUnsatisfiable: return "unsatisfiable";
    case PlanStatus::kUnknownProposition: return "unknown_proposition";
    case PlanStatus::kBudgetExceeded: return "budget_exceeded";
  }
  return "unsatisfiable";
}

namespace {

struct Task {
  std::string owner;  // "agent 'a1'" or "object 'o1'"
  std::string text;
  FormulaPtr formula;
};

std::vector<Task> parse_tasks(const PlanningProblem& problem) {
  std::vector<Task> tasks;
  auto add = [&](const std::string& owner, const std::string& field, const std::string& text) {
    if (text.find_first_not_of(" \t\r\n") == std::string::npos) return;  // no task
    ParseResult parsed = parse_formula(text);
    if (!parsed.formula) {
      std::string message = "planning problem: " + field + " '" + echoed(text) + "' of " + owner + ":";
      for (const Diagnostic& d : parsed.diagnostics) message += " " + d.to_string() + ";";
      message.pop_back();
      throw InputError(message);
    }
    tasks.push_back({owner, text, *parsed.formula});
  };
  for (size_t i = 0; i < problem.agents.size(); ++i)
    add("agent '" + problem.agents[i].name + "'", "agents[" + std::to_string(i) + "].task", problem.agents[i].task);
  for (size_t j = 0; j < problem.objects.size(); ++j)
    add("object '" + problem.objects[j].name + "'", "objects[" + std::to_string(j) + "].task",
        problem.objects[j].task);
  return tasks;
}

FormulaPtr conjunction(const std::vector<Task>& tasks) {
  std::vector<FormulaPtr> parts;
  for (const Task& task : tasks) parts.push_back(task.formula);
  return make_and(parts);
}

std::string describe(const Task& task) { return "the task of " + task.owner + " (" + task.text + ")"; }

}  // namespace

TransitionSystem transition_system_for(const PlanningProblem& problem) {
  return TransitionSystem(problem, atomic_propositions(conjunction(parse_tasks(problem))));
}

namespace {

// Every service some agent or object has in some region (Def. 7 (iv)): the propositions a plan can use.
std::set<std::string> provided_services(const PlanningProblem& problem) {
  std::set<std::string> provided;
  for (const AgentSpec& agent : problem.agents)
    for (const auto& services : agent.services) provided.insert(services.begin(), services.end());
  for (const ObjectSpec& object : problem.objects)
    for (const auto& services : object.services) provided.insert(services.begin(), services.end());
  return provided;
}

// "'a', 'b'" for the propositions not in `provided`, or "".
std::string missing_propositions(const std::vector<std::string>& propositions, const std::set<std::string>& provided) {
  std::string missing;
  for (const std::string& p : propositions)
    if (!provided.count(p)) missing += (missing.empty() ? "'" : ", '") + p + "'";
  return missing;
}

// The automaton without the edges that no reachable TS state can take. A product edge reads the label
// of the TS state it enters (product.h), so an edge whose guard holds on no reachable label never
// appears in the product; state ids are kept. Tasks that ask for a combination the TS never shows
// (e.g. F (a1_r1 & a1_r2): one agent in two regions) then have an empty language, decided without the
// product search, which explores the whole product before it can say so (a budget stop, for 3 agents
// and 2 objects in 5 regions).
Automaton restricted_to_reachable_labels(const Automaton& automaton, const TransitionSystem& ts) {
  std::vector<PropSet> labels;
  for (int s = 0; s < ts.num_discovered(); ++s) labels.push_back(ts.label(s));
  std::sort(labels.begin(), labels.end());
  labels.erase(std::unique(labels.begin(), labels.end()), labels.end());
  Automaton restricted = automaton;
  for (std::vector<Transition>& edges : restricted.out)
    edges.erase(std::remove_if(edges.begin(), edges.end(),
                               [&](const Transition& t) {
                                 return std::none_of(labels.begin(), labels.end(), [&](PropSet l) { return t.guard.matches(l); });
                               }),
                edges.end());
  return restricted;
}

// Ends a run stopped by its memory or time limit: status budget_exceeded, with the TS size reached,
// which says how far the problem is from fitting (Remark 2's bound: how far it can go).
void stop_for_budget(const std::string& why, bool explored, const TransitionSystem& ts,
                     std::chrono::steady_clock::time_point clock, Plan& result) {
  const std::string reached =
      explored ? "all " + std::to_string(result.ts.reachable) + " reachable states"
               : std::to_string(ts.num_discovered()) + (ts.num_discovered() == 1 ? " state" : " states") +
                     " discovered (Remark 2's bound: " +
                     std::to_string(state_bound(ts.num_regions(), ts.num_agents(), ts.num_objects())) + ")";
  result.status = PlanStatus::kBudgetExceeded;
  result.ts = TsCounts{};
  result.message = "planning stopped: " + why + ", with the TS at " + reached;
  result.timing.explore = seconds_since(clock);
}

// The part shared by plan() and plan_with_automaton() once the automaton is known to accept some word:
// the TS, the product and the cheapest lasso. `what` names the specification in a failure message.
void search_product(const PlanningProblem& problem, const Automaton& automaton, const std::string& what,
                    std::chrono::steady_clock::time_point start, const PlanningProgressCallback& progress, Plan& result) {
  auto clock = std::chrono::steady_clock::now();
  TransitionSystem ts(problem, automaton.propositions, start);
  Lasso lasso;
  bool explored = false;
  try {
    result.ts = ts.counts(progress);
    explored = true;
    result.timing.explore = seconds_since(clock);
    clock = std::chrono::steady_clock::now();
    // The search runs on the automaton itself, so that a plan does not depend on this shortcut.
    if (!language_empty(restricted_to_reachable_labels(automaton, ts))) {
      Product product(ts, automaton);
      lasso = find_cheapest_lasso(product, problem.beta, progress);
    }
  } catch (const BudgetExceeded& exceeded) {
    stop_for_budget(exceeded.what(), explored, ts, clock, result);
    return;
  } catch (const std::bad_alloc&) {
    // The operating system's limit (ulimit -v, the machine's free memory) came before the run's own:
    // the same outcome as reaching --max-memory, not a bug.
    stop_for_budget("the system refused more memory before the memory limit of " +
                        std::to_string(problem.limits.max_memory_bytes >> 20) + " MiB was reached (an estimated " +
                        std::to_string(ts.memory_bytes() >> 20) +
                        " MiB in use; the process's memory limit or the machine's free memory is lower)",
                    explored, ts, clock, result);
    return;
  }
  result.timing.search = seconds_since(clock);
  result.product_states = lasso.product_states;
  result.search_nodes = lasso.search_nodes;
  if (lasso.cycle.empty()) {
    result.status = PlanStatus::kUnsatisfiable;
    result.message = "no run of the transition system satisfies " + what;
    return;
  }
  result.status = PlanStatus::kSatisfied;
  for (int s : lasso.prefix) result.prefix.push_back(ts.state(s));
  for (int s : lasso.cycle) result.suffix.push_back(ts.state(s));
  result.prefix_cost = lasso.prefix_cost;
  result.suffix_cost = lasso.cycle_cost;
  result.total_cost = lasso.prefix_cost + problem.beta * lasso.cycle_cost;
}

void record_automaton_size(const Automaton& automaton, Plan& result) {
  result.automaton_states = automaton.num_states();
  result.automaton_edges = automaton.num_edges();
  result.acceptance_sets = automaton.num_acceptance_sets;
}

}  // namespace

Plan plan(const PlanningProblem& problem, const PlanningProgressCallback& progress) {
  const auto start = std::chrono::steady_clock::now();
  validate(problem);
  Plan result;
  result.beta = problem.beta;
  const std::vector<Task> tasks = parse_tasks(problem);
  const FormulaPtr phi = conjunction(tasks);
  result.formula = phi->to_string();

  const std::set<std::string> provided = provided_services(problem);
  for (const Task& task : tasks) {
    const std::string missing = missing_propositions(atomic_propositions(task.formula), provided);
    if (!missing.empty()) {
      result.status = PlanStatus::kUnknownProposition;
      result.message += (result.message.empty() ? "" : "; ") + describe(task) + " uses " + missing +
                        ", which no region's label set provides";
    }
  }
  if (result.status == PlanStatus::kUnknownProposition) {
    result.timing.total = seconds_since(start);
    return result;
  }

  const auto clock = std::chrono::steady_clock::now();
  const Automaton automaton = translate_to_tgba(phi);
  result.timing.translate = seconds_since(clock);
  record_automaton_size(automaton, result);
  std::string all_tasks;
  for (const Task& task : tasks) all_tasks += (all_tasks.empty() ? "" : ", ") + describe(task);
  if (language_empty(automaton)) {
    // Name the culprits: tasks unsatisfiable by themselves, else the contradiction between them.
    result.status = PlanStatus::kUnsatisfiable;
    for (const Task& task : tasks)
      if (language_empty(translate_to_tgba(task.formula)))
        result.message += (result.message.empty() ? "" : "; ") + describe(task) + " is unsatisfiable by itself";
    if (result.message.empty())
      result.message = "the tasks contradict each other: no word satisfies the conjunction of " + all_tasks;
  } else {
    search_product(problem, automaton, "the conjunction of " + (all_tasks.empty() ? std::string("no tasks") : all_tasks),
                   start, progress, result);
  }
  result.timing.total = seconds_since(start);
  return result;
}

Plan plan_with_automaton(const PlanningProblem& problem, const Automaton& automaton, const std::string& source,
                         const PlanningProgressCallback& progress) {
  const auto start = std::chrono::steady_clock::now();
  validate(problem);
  Plan result;
  result.beta = problem.beta;
  result.automaton_source = source;
  record_automaton_size(automaton, result);
  const std::string missing = missing_propositions(automaton.propositions, provided_services(problem));
  if (!missing.empty()) {
    result.status = PlanStatus::kUnknownProposition;
    result.message = "the automaton " + source + " uses " + missing + ", which no region's label set provides";
  } else if (language_empty(automaton)) {
    result.status = PlanStatus::kUnsatisfiable;
    result.message = "the automaton " + source + " accepts no word";
  } else {
    search_product(problem, automaton, "the automaton " + source, start, progress, result);
  }
  result.timing.total = seconds_since(start);
  return result;
}

}  // namespace ferry::ltl
