// Characterization test of the accuracy contract in docs/accuracy.md ("Pair queries"): recomputes every
// `pair.*` row of the table on the same seeded samples and fails when an error grows past the table
// (a regression) or shrinks below a tenth of it (the table is stale: tighten it). Count rows (sign
// mismatches) must match exactly.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <functional>
#include <map>
#include <random>
#include <sstream>
#include <string>

#include "geometry/internal/fcl_adapter.h"
#include "geometry/pair_queries.h"
#include "accuracy_table.h"
#include "pair_test_support.h"

namespace ferry::geometry {
namespace {

using testing::ConstructedPair;
using testing::PairFamily;

constexpr int kSamples = 10000;


// Worst |distance − gap| (m) and sign mismatches over near-contact pairs of a family.
struct NearContactStats {
  double ours = 0.0;
  double fcl = 0.0;
  int separated_mismatches = 0;
};

NearContactStats near_contact_stats(PairFamily family, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  NearContactStats stats;
  for (int i = 0; i < kSamples; ++i) {
    const ConstructedPair p = testing::pair_at_gap(family, testing::random_signed_gap(rng), rng);
    stats.separated_mismatches += separated(p.A, p.B) != (p.gap > 0.0);
    if (p.gap > 0.0) {
      stats.ours = std::max(stats.ours, std::abs(distance(p.A, p.B) - p.gap));
      stats.fcl = std::max(stats.fcl, std::abs(internal::fcl_distance(p.A, p.B) - p.gap));
    }
  }
  return stats;
}

// The Wang–Wang–Kim classification alone (two distinct negative real roots), without the fallback.
bool raw_wang_wang_kim(const Ellipsoid& A, const Ellipsoid& B) {
  const Eigen::Vector4cd roots = separation_pencil_roots(A, B);
  int negative_real = 0;
  for (int k = 0; k < 4; ++k) negative_real += roots[k].real() < 0.0 && roots[k].imag() == 0.0;
  return negative_real == 2;
}

std::map<std::string, double> measured_rows() {
  std::map<std::string, double> rows;
  const struct {
    PairFamily family;
    const char* name;
    std::uint64_t seed;
  } families[] = {{PairFamily::kGeneric, "generic", 1001}, {PairFamily::kNeedle, "needle", 1002},
                  {PairFamily::kFlat, "flat", 1003}};
  int near_contact_mismatches = 0;
  for (const auto& f : families) {
    const NearContactStats stats = near_contact_stats(f.family, f.seed);
    rows[std::string("pair.distance.near_contact.") + f.name] = stats.ours;
    rows[std::string("pair.fcl_distance.near_contact.") + f.name] = stats.fcl;
    near_contact_mismatches += stats.separated_mismatches;
  }
  rows["pair.separated.near_contact.mismatches"] = near_contact_mismatches;

  // Gaps 1e-12..1e-7 m, every family: the fallback must keep the answer exact. The construction
  // rounds at a few ulps of the pair scale (< 1e-14 m), below the smallest gap.
  std::mt19937_64 rng(1004);
  std::uniform_real_distribution<double> exponent(-12.0, -7.0);
  const PairFamily all[] = {PairFamily::kGeneric, PairFamily::kNeedle, PairFamily::kFlat};
  int tiny_mismatches = 0;
  int raw_mismatches = 0;
  double tiny_distance = 0.0;
  for (int i = 0; i < kSamples; ++i) {
    const double magnitude = std::pow(10.0, exponent(rng));
    const ConstructedPair p = testing::pair_at_gap(all[i % 3], i % 2 ? magnitude : -magnitude, rng);
    tiny_mismatches += separated(p.A, p.B) != (p.gap > 0.0);
    raw_mismatches += raw_wang_wang_kim(p.A, p.B) != (p.gap > 0.0);
    if (p.gap > 0.0) tiny_distance = std::max(tiny_distance, std::abs(distance(p.A, p.B) - p.gap));
  }
  rows["pair.separated.tiny_gap.mismatches"] = tiny_mismatches;
  rows["pair.wwk_without_fallback.tiny_gap.mismatches"] = raw_mismatches;
  rows["pair.distance.tiny_gap"] = tiny_distance;

  // Ellipsoid–ball distance against a ball placed at a known gap.
  std::mt19937_64 ball_rng(1005);
  double ball_error = 0.0;
  for (int i = 0; i < kSamples; ++i) {
    const Ellipsoid A = testing::random_ellipsoid(ball_rng, 2.0);
    const double gap = std::abs(testing::random_signed_gap(ball_rng));
    ball_error = std::max(ball_error, std::abs(distance(A, testing::ball_at_gap(A, gap, ball_rng)) - gap));
  }
  rows["pair.distance.ellipsoid_ball"] = ball_error;

  // Perram–Wertheim: relative residual of the touching condition of the √F-scaled ellipsoids at the
  // contact point x = c_A + (1−λ*) P_A w, over generic pairs (axis ratios up to 100 within a body).
  std::mt19937_64 pw_rng(1006);
  double pw_residual = 0.0;
  for (int i = 0; i < kSamples; ++i) {
    const ConstructedPair p = testing::generic_pair(pw_rng);
    const PerramWertheim pw = perram_wertheim_contact(p.A, p.B);
    if (pw.F == 0.0) continue;
    const Vec3 w = pw.dF_dcenter_B / (2.0 * pw.lambda * (1.0 - pw.lambda));
    const Vec3 x = p.A.center() + (1.0 - pw.lambda) * (p.A.shape_matrix() * w);
    pw_residual = std::max({pw_residual, std::abs((p.A.level(x) + 1.0) / pw.F - 1.0),
                            std::abs((p.B.level(x) + 1.0) / pw.F - 1.0)});
  }
  rows["pair.perram_wertheim.contact_residual"] = pw_residual;
  return rows;
}

TEST(PairAccuracyTest, TableInDocsMatchesMeasurement) {
  testing::expect_matches_accuracy_table(testing::documented_accuracy_rows({"pair."}), measured_rows());
}

}  // namespace
}  // namespace ferry::geometry
