// Speed of the pairwise geometric queries (ns per query): Ferry's analytic routines against FCL 0.7,
// on generic poses and on near-contact poses (gap 1e-6..1 m, either sign). Each benchmark cycles over
// a fixed set of pairs drawn from a seeded std::mt19937_64; the seed is in every benchmark's label.
//
//   build-x/bench/geometry_bench --benchmark_min_time=0.2
#include <benchmark/benchmark.h>

#include <random>
#include <string>
#include <vector>

#include "geometry/internal/fcl_adapter.h"
#include "geometry/pair_queries.h"
#include "geometry/region_queries.h"
#include "tests/geometry/pair_test_support.h"

namespace ferry::geometry {
namespace {

constexpr std::uint64_t kSeed = 20261213;
constexpr int kPairCount = 1024;

struct PairSet {
  std::vector<Ellipsoid> A;
  std::vector<Ellipsoid> B;
  std::vector<Ball> balls;  // a ball per pair, at a near-contact gap from A (ellipsoid–ball queries)
};

PairSet make_pairs(bool near_contact) {
  std::mt19937_64 rng(kSeed + (near_contact ? 1 : 0));
  PairSet set;
  for (int i = 0; i < kPairCount; ++i) {
    const testing::ConstructedPair p =
        near_contact ? testing::pair_at_gap(testing::PairFamily::kGeneric, testing::random_signed_gap(rng), rng)
                     : testing::generic_pair(rng);
    set.A.push_back(p.A);
    set.B.push_back(p.B);
    set.balls.push_back(near_contact ? testing::ball_at_gap(p.A, std::abs(testing::random_signed_gap(rng)), rng)
                                     : Ball(p.B.center(), p.B.max_semi_axis()));
  }
  return set;
}

const PairSet& pairs(bool near_contact) {
  static const PairSet generic = make_pairs(false);
  static const PairSet near = make_pairs(true);
  return near_contact ? near : generic;
}

template <typename Query>
void run(benchmark::State& state, Query query) {
  const bool near_contact = state.range(0) != 0;
  const PairSet& set = pairs(near_contact);
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(query(set, i));
    i = (i + 1) % kPairCount;
  }
  state.SetLabel(std::string(near_contact ? "near-contact" : "generic") + " seed=" + std::to_string(kSeed));
}

void BM_PerramWertheimWithGradients(benchmark::State& state) {
  run(state, [](const PairSet& s, std::size_t i) { return perram_wertheim_contact(s.A[i], s.B[i]).F; });
}
void BM_Separated(benchmark::State& state) {
  run(state, [](const PairSet& s, std::size_t i) { return separated(s.A[i], s.B[i]); });
}
void BM_FclSeparated(benchmark::State& state) {
  run(state, [](const PairSet& s, std::size_t i) { return internal::fcl_separated(s.A[i], s.B[i]); });
}
void BM_Distance(benchmark::State& state) {
  run(state, [](const PairSet& s, std::size_t i) { return distance(s.A[i], s.B[i]); });
}
void BM_FclDistance(benchmark::State& state) {
  run(state, [](const PairSet& s, std::size_t i) { return internal::fcl_distance(s.A[i], s.B[i]); });
}
void BM_DistanceEllipsoidBall(benchmark::State& state) {
  run(state, [](const PairSet& s, std::size_t i) { return distance(s.A[i], s.balls[i]); });
}
void BM_FclDistanceEllipsoidBall(benchmark::State& state) {
  run(state, [](const PairSet& s, std::size_t i) { return internal::fcl_distance(s.A[i], s.balls[i]); });
}
void BM_SeparatedEllipsoidBall(benchmark::State& state) {
  run(state, [](const PairSet& s, std::size_t i) { return separated(s.A[i], s.balls[i]); });
}
void BM_FclSeparatedEllipsoidBall(benchmark::State& state) {
  run(state, [](const PairSet& s, std::size_t i) { return internal::fcl_separated(s.A[i], s.balls[i]); });
}

// Argument: 0 generic poses, 1 near-contact poses.
BENCHMARK(BM_PerramWertheimWithGradients)->Arg(0)->Arg(1);
BENCHMARK(BM_Separated)->Arg(0)->Arg(1);
BENCHMARK(BM_FclSeparated)->Arg(0)->Arg(1);
BENCHMARK(BM_Distance)->Arg(0)->Arg(1);
BENCHMARK(BM_FclDistance)->Arg(0)->Arg(1);
BENCHMARK(BM_DistanceEllipsoidBall)->Arg(0)->Arg(1);
BENCHMARK(BM_FclDistanceEllipsoidBall)->Arg(0)->Arg(1);
BENCHMARK(BM_SeparatedEllipsoidBall)->Arg(0)->Arg(1);
BENCHMARK(BM_FclSeparatedEllipsoidBall)->Arg(0)->Arg(1);

}  // namespace
}  // namespace ferry::geometry
