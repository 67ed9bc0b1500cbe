// State counts of the Def. 7 transition system: Remark 2's bound, the one-per-region count, the
// grasp-consistent closed form of docs/math.md §6.1, and the reachable count, against brute force.
#include <gtest/gtest.h>

#include <tuple>

#include "ltl/planning/transition_system.h"
#include "planning_fixtures.h"

namespace ferry::ltl {
namespace {

struct BruteCounts {
  std::uint64_t bound = 0, occupancy = 0, consistent = 0;
};

// Enumerates every tuple (regions of agents, regions of objects, grasps) and applies the definitions
// literally: Def. 7 (i) (distinct agent regions, distinct object regions), then grasp consistency
// (a held object shares its holder's region and has one holder).
BruteCounts brute_force_counts(int K, int N, int M) {
  BruteCounts counts;
  const int fields = N + M + N;
  std::vector<int> value(fields, 0), radix(fields, K);
  for (int i = 0; i < N; ++i) radix[N + M + i] = M + 1;
  while (true) {
    ++counts.bound;
    bool distinct = true;
    for (int a = 0; a < N; ++a)
      for (int b = a + 1; b < N; ++b) distinct = distinct && value[a] != value[b];
    for (int a = 0; a < M; ++a)
      for (int b = a + 1; b < M; ++b) distinct = distinct && value[N + a] != value[N + b];
    if (distinct) {
      ++counts.occupancy;
      bool consistent = true;
      for (int i = 0; i < N; ++i) {
        const int held = value[N + M + i] - 1;
        if (held < 0) continue;
        consistent = consistent && value[i] == value[N + held];
        for (int other = 0; other < i; ++other) consistent = consistent && value[N + M + other] - 1 != held;
      }
      if (consistent) ++counts.consistent;
    }
    int f = 0;
    while (f < fields && ++value[f] == radix[f]) value[f++] = 0;
    if (f == fields) break;
  }
  return counts;
}

TEST(TsCounts, Figure3Is32Then16Then8WithSixteenTransitions) {
  TransitionSystem ts(testing::fig3_problem(), {});
  const TsCounts counts = ts.counts();
  EXPECT_EQ(counts.bound, 32u);
  EXPECT_EQ(counts.occupancy, 16u);
  EXPECT_EQ(counts.reachable, 8u);
  EXPECT_EQ(counts.transitions, 16u);  // docs/math.md §6.2 table
  EXPECT_EQ(counts.self_loops, 8u);    // the all-idle round at every state
}

TEST(TsCounts, ClosedFormsMatchBruteForceAndReachability) {
  // Triples of docs/math.md §6.1 (its checked values: 8, 30, 168, 312, 3000) plus edge cases (no objects,
  // no agents, K == N with several objects).
  const std::vector<std::tuple<int, int, int, std::uint64_t>> cases = {
      {2, 2, 1, 8}, {3, 2, 1, 30}, {4, 3, 1, 168}, {4, 2, 2, 312}, {5, 3, 2, 3000},
      {3, 3, 2, 0}, {4, 1, 0, 0},  {3, 0, 2, 0},   {2, 1, 2, 0},   {1, 1, 1, 0}};
  for (const auto& [K, N, M, expected] : cases) {
    SCOPED_TRACE("K=" + std::to_string(K) + " N=" + std::to_string(N) + " M=" + std::to_string(M));
    const BruteCounts brute = brute_force_counts(K, N, M);
    EXPECT_EQ(state_bound(K, N, M), brute.bound);
    EXPECT_EQ(occupancy_state_count(K, N, M), brute.occupancy);
    EXPECT_EQ(grasp_consistent_state_count(K, N, M), brute.consistent);
    if (expected != 0) {
      EXPECT_EQ(brute.consistent, expected);
    }
    // Every consistent state is reachable once some agent can carry objects into a free region;
    // otherwise (no agents, or every region holds an object) the objects are stuck.
    TransitionSystem ts(testing::bare_problem(K, N, M), {});
    const auto reachable = static_cast<std::uint64_t>(ts.explore_all());
    if (N >= 1 && K > M) {
      EXPECT_EQ(reachable, brute.consistent);
    } else {
      EXPECT_LE(reachable, brute.consistent);
    }
  }
}

TEST(TsCounts, ScalingFamilyK8N4M2Has208320States) {
  // The size the benchmark brief states for its largest case; the closed form is cheap, the TS is
  // explored in the benchmark, not here.
  EXPECT_EQ(grasp_consistent_state_count(8, 4, 2), 208320u);
  EXPECT_EQ(grasp_consistent_state_count(6, 3, 3), 45360u);  // docs/math.md §6.1
}

TEST(TsCounts, SaturatesInsteadOfOverflowing) {
  EXPECT_EQ(state_bound(32, 12, 12), std::numeric_limits<std::uint64_t>::max());
}

}  // namespace
}  // namespace ferry::ltl
