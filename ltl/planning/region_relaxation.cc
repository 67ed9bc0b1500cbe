#include "ltl/planning/internal/region_relaxation.h"

#include <algorithm>
#include <limits>

#include "common/errors.h"

namespace ferry::ltl {
namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();

}  // namespace

RegionRelaxation::RegionRelaxation(const TransitionSystem& ts, const std::vector<std::vector<int>>& collecting)
    : ts_(ts),
      num_regions_(ts.num_regions()),
      num_agents_(ts.num_agents()),
      num_objects_(ts.num_objects()),
      requirement_(collecting.size()) {
  const int marks = static_cast<int>(collecting.size());
  FERRY_CHECK(marks <= 32);
  for (int k = 0; k < marks; ++k) unclassified_ |= 1u << k;
  enabled_ = num_regions_ <= kMaxRegions && num_agents_ <= 64 && num_objects_ <= 64;
  if (!enabled_) return;
  while ((1 << region_bits_) < num_regions_) ++region_bits_;
  while ((1 << object_bits_) < num_objects_) ++object_bits_;

  // A mark is "entity e in region set R" when its collecting states are exactly the states that
  // put e in R; only singletons give a region to visit, and R = every region needs nothing.
  const int num_states = ts.num_discovered();
  const int entities = num_agents_ + num_objects_;
  auto region_of = [&](int s, int e) { return e < num_agents_ ? ts.region_of_agent(s, e) : ts.region_of_object(s, e - num_agents_); };
  std::vector<std::vector<int>> states_in(entities, std::vector<int>(num_regions_, 0));
  for (int s = 0; s < num_states; ++s)
    for (int e = 0; e < entities; ++e) ++states_in[e][region_of(s, e)];
  for (int k = 0; k < marks; ++k) {
    for (int e = 0; e < entities; ++e) {
      std::vector<int> count(num_regions_, 0);
      for (int s : collecting[k]) ++count[region_of(s, e)];
      bool exact = true;
      int regions = 0, occupied = 0, region = -1;
      for (int r = 0; r < num_regions_; ++r) {
        if (states_in[e][r] > 0) ++occupied;
        if (count[r] == 0) continue;
        exact = exact && count[r] == states_in[e][r];
        ++regions;
        region = r;
      }
      if (!exact || regions == 0) continue;
      if (regions == occupied) {  // collected in every state: nothing to visit
        unclassified_ &= ~(1u << k);
        break;
      }
      if (regions == 1) {
        requirement_[k] = {e, region};
        unclassified_ &= ~(1u << k);
        required_marks_ |= 1u << k;
        break;
      }
    }
  }

  // Region distances closed under shortest paths, then the walk tables by dynamic programming over
  // visited sets: best[S][v] = cheapest walk from a that has visited S and stands at v ∈ S.
  const int K = num_regions_;
  std::vector<double> distance(static_cast<std::size_t>(K) * K);
  for (int a = 0; a < K; ++a)
    for (int b = 0; b < K; ++b) distance[a * K + b] = a == b ? 0.0 : ts.motion_cost_between(a, b);
  for (int via = 0; via < K; ++via)
    for (int a = 0; a < K; ++a)
      for (int b = 0; b < K; ++b) distance[a * K + b] = std::min(distance[a * K + b], distance[a * K + via] + distance[via * K + b]);
  const std::size_t sets = std::size_t{1} << K;
  closed_.assign(static_cast<std::size_t>(K) * K * sets, kInfinity);
  open_.assign(static_cast<std::size_t>(K) * sets, kInfinity);
  std::vector<double> best(sets * K);
  for (int a = 0; a < K; ++a) {
    std::fill(best.begin(), best.end(), kInfinity);
    for (int v = 0; v < K; ++v) best[(std::size_t{1} << v) * K + v] = distance[a * K + v];
    for (std::size_t S = 1; S < sets; ++S)
      for (int v = 0; v < K; ++v) {
        const double here = best[S * K + v];
        if (!(S >> v & 1) || here == kInfinity) continue;
        for (int w = 0; w < K; ++w) {
          if (S >> w & 1) continue;
          double& next = best[(S | std::size_t{1} << w) * K + w];
          next = std::min(next, here + distance[v * K + w]);
        }
      }
    for (std::size_t S = 0; S < sets; ++S) {
      double any_end = S == 0 ? 0.0 : kInfinity;
      for (int v = 0; v < K; ++v)
        if (S >> v & 1) any_end = std::min(any_end, best[S * K + v]);
      open_[a * sets + S] = any_end;
      for (int b = 0; b < K; ++b) {
        double to_b = S == 0 ? distance[a * K + b] : kInfinity;
        for (int v = 0; v < K; ++v)
          if (S >> v & 1) to_b = std::min(to_b, best[S * K + v] + distance[v * K + b]);
        closed_[(static_cast<std::size_t>(a) * K + b) * sets + S] = to_b;
      }
    }
  }
}

double RegionRelaxation::walk(int from, int to, std::uint32_t visit) const {
  const std::size_t sets = std::size_t{1} << num_regions_;
  return to < 0 ? open_[from * sets + visit] : closed_[(static_cast<std::size_t>(from) * num_regions_ + to) * sets + visit];
}

RegionRelaxation::Needs RegionRelaxation::needs(int x, int y, std::uint32_t needed) const {
  Needs result;
  auto add_visit = [&](int object, int region) {
    for (int v = 0; v < result.visits; ++v)
      if (result.visit_object[v] == object && result.visit_region[v] == region) return;
    if (result.visits == kMaxVisits) return;  // left out: a weaker bound, still a bound
    result.visit_object[result.visits] = object;
    result.visit_region[result.visits++] = region;
  };
  std::uint64_t moving = 0;  // objects that must change region
  for (std::uint32_t bits = needed & required_marks_; bits != 0; bits &= bits - 1) {
    const Requirement& r = requirement_[__builtin_ctz(bits)];
    if (r.entity < num_agents_) {
      if (ts_.region_of_agent(y, r.entity) != r.region) result.own[r.entity] |= 1u << r.region;
    } else if (ts_.region_of_object(y, r.entity - num_agents_) != r.region) {
      add_visit(r.entity - num_agents_, r.region);
      moving |= std::uint64_t{1} << (r.entity - num_agents_);
    }
  }
  for (int j = 0; j < num_objects_; ++j) {
    const int at = ts_.region_of_object(y, j);
    if (x >= 0 && ts_.region_of_object(x, j) != at) {  // the cycle brings it back
      add_visit(j, ts_.region_of_object(x, j));
      moving |= std::uint64_t{1} << j;
    }
    const std::uint64_t holders = ts_.holders_of_object(y, j);
    for (std::uint64_t bits = holders; bits != 0; bits &= bits - 1) {
      result.held[__builtin_ctzll(bits)] |= std::uint64_t{1} << j;
      ++result.credit;  // it needs no grasp
    }
    if (holders == 0 && (moving >> j & 1)) add_visit(j, at);  // its carriers come to grasp it
    const std::uint64_t holders_at_end = x >= 0 ? ts_.holders_of_object(x, j) : 0;
    for (std::uint64_t bits = holders_at_end; bits != 0; bits &= bits - 1) {
      result.held[__builtin_ctzll(bits)] |= std::uint64_t{1} << j;
      ++result.credit;  // it needs no release
    }
  }
  return result;
}

double RegionRelaxation::share_out(int x, int y, const Needs& needs) {
  const int n = needs.visits;
  if (num_agents_ == 0) return n == 0 ? 0.0 : kInfinity;

  // The relaxed cost is a sum over the agents' walks and does not depend on which agent is which:
  // the agents enter the DP as records (both ends of the walk, own regions, objects held) sorted, so
  // states that differ by a permutation of the agents share one memo entry (with interchangeable
  // carriers most states have such twins) and one sum, added in the same order.
  std::array<Walker, 64> walkers;
  for (int i = 0; i < num_agents_; ++i)
    walkers[i] = {ts_.region_of_agent(y, i), x < 0 ? 0 : ts_.region_of_agent(x, i), needs.own[i], needs.held[i]};
  std::sort(walkers.begin(), walkers.begin() + num_agents_);

  // Memo key: per walker its record; then the visits and whether the walk's end is open; when all
  // of it fits in two words.
  std::uint64_t key[2] = {0, 0};
  int bit = 0;
  auto put = [&](std::uint64_t value, int width) {
    if (bit + width > 128) {
      bit = 129;  // does not fit: no memo
      return;
    }
    for (int done = 0; done < width;) {
      const int word = bit / 64, offset = bit % 64, take = std::min(width - done, 64 - offset);
      const std::uint64_t part = (value >> done) & (take == 64 ? ~std::uint64_t{0} : (std::uint64_t{1} << take) - 1);
      key[word] |= part << offset;
      bit += take;
      done += take;
    }
  };
  for (int i = 0; i < num_agents_; ++i) {
    put(static_cast<std::uint64_t>(walkers[i].from), region_bits_);
    put(static_cast<std::uint64_t>(walkers[i].to), region_bits_);
    put(walkers[i].own, num_regions_);
    put(walkers[i].held, num_objects_);
  }
  put(static_cast<std::uint64_t>(n), 3);
  for (int v = 0; v < n; ++v) {
    put(static_cast<std::uint64_t>(needs.visit_object[v]), object_bits_);
    put(static_cast<std::uint64_t>(needs.visit_region[v]), region_bits_);
  }
  put(x < 0, 1);
  const bool memoizable = bit <= 128;
  if (memoizable)
    if (const double* cached = memo_.find(key[0], key[1])) return *cached - needs.credit * ts_.manipulation_cost();

  // A cover state counts, per visit v, the agents so far that made it (0 … need[v], mixed radix);
  // cover[S]: least cost of the agents so far that reach S. Each agent makes a set T of visits, at
  // most one share of each. An agent that holds objects H (for the visits it makes, or at y or x)
  // grasps and releases each: 2 |H| manipulations in a cycle, |H| grasps for an open end; `credit`
  // takes off those that were not needed. With one carrier per object, S is the set of visits made.
  const double per_holding = (x < 0 ? 1 : 2) * ts_.manipulation_cost();
  const int subsets = 1 << n;
  std::array<int, kMaxVisits> need{}, stride{};
  int states = 1;
  for (int v = 0; v < n; ++v) {  // visits past kMaxCoverStates count as needing one agent
    const int carriers = ts_.carriers(needs.visit_object[v]);
    need[v] = states * (carriers + 1) * (1 << (n - v - 1)) <= kMaxCoverStates ? carriers : 1;
    stride[v] = states;
    states *= need[v] + 1;
  }
  std::array<int, 1 << kMaxVisits> step{};  // step[T]: the cover state of one share of each visit of T
  std::array<double, 1 << kMaxVisits> agent_cost;
  for (int T = 1; T < subsets; ++T) step[T] = step[T & (T - 1)] + stride[__builtin_ctz(T)];
  cover_.assign(states, kInfinity);
  next_cover_.resize(states);
  cover_[0] = 0;
  for (int i = 0; i < num_agents_; ++i) {
    const int from = walkers[i].from, to = x < 0 ? -1 : walkers[i].to;
    for (int T = 0; T < subsets; ++T) {
      std::uint32_t regions = walkers[i].own;
      std::uint64_t holds = walkers[i].held;
      for (int v = 0; v < n; ++v)
        if (T >> v & 1) {
          regions |= 1u << needs.visit_region[v];
          holds |= std::uint64_t{1} << needs.visit_object[v];
        }
      agent_cost[T] = walk(from, to, regions) + per_holding * __builtin_popcountll(holds);
    }
    // The least cost of T ⊆ `made` for agent i on top of the agents before it, at cover state S.
    const auto least_at = [&](int S, int made) {
      double least = kInfinity;
      for (int T = made;; T = (T - 1) & made) {  // T: the visits agent i makes
        least = std::min(least, cover_[S - step[T]] + agent_cost[T]);
        if (T == 0) break;
      }
      return least;
    };
    if (i + 1 == num_agents_) {  // the last agent: only the state with every visit made matters
      cover_[states - 1] = least_at(states - 1, subsets - 1);
      break;
    }
    std::array<int, kMaxVisits> digit{};  // S in mixed radix, counted up with S
    int made = 0;   // visits with at least one share in S: those agent i may have made
    int beyond = 0; // visits with more shares in S than the i + 1 agents so far can make
    for (int S = 0; S < states; ++S) {
      if (S > 0)
        for (int v = 0; v < n; ++v) {
          if (++digit[v] <= need[v]) {
            made |= 1 << v;
            beyond += digit[v] == i + 2;
            break;
          }
          beyond -= need[v] >= i + 2;
          digit[v] = 0;
          made &= ~(1 << v);
        }
      next_cover_[S] = beyond > 0 ? kInfinity : least_at(S, made);
    }
    std::swap(cover_, next_cover_);
  }
  const double result = cover_[states - 1];
  bool created;
  if (memoizable) memo_.find_or_add(key[0], key[1], result, created);
  return result - needs.credit * ts_.manipulation_cost();
}

double RegionRelaxation::cycle_cost(int x, int y, std::uint32_t unseen) {
  if (!enabled_) return 0.0;
  return share_out(x, y, needs(x, y, unseen));
}

double RegionRelaxation::future_cost(int s) {
  if (!enabled_) return 0.0;
  return share_out(-1, s, needs(-1, s, required_marks_));
}

}  // namespace ferry::ltl
