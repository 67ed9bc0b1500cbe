// Property tests of geometry/pair_queries.h: ≥ 10 000 seeded random pairs per family, checked against
// the gap known by construction (pair_test_support.h), against FCL (geometry/internal/fcl_adapter.h),
// for (A,B) vs (B,A), and for invariance under a random rigid motion of both bodies.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <random>
#include <sstream>
#include <string>

#include "common/errors.h"
#include "geometry/internal/fcl_adapter.h"
#include "geometry/pair_queries.h"
#include "geometry/random_rotation.h"
#include "pair_test_support.h"

namespace ferry::geometry {
namespace {

using testing::ConstructedPair;
using testing::PairFamily;

constexpr int kPairsPerFamily = 10000;
constexpr double kUlp = 2.220446049250313e-16;

// Our distance: the dual certificate stops at 64 ulps of the pair's length scale (pair_queries.cc);
// the construction of the pair adds a few ulps, the rigid motion a few more.
double our_distance_tolerance(const Ellipsoid& A, const Ellipsoid& B) {
  return 128 * kUlp * testing::pair_scale(A, B);
}
// FCL (GST_INDEP, tolerance 1e-12, see fcl_adapter.h) overestimates the gap; worst seen over these
// families 1.4e-8 m (needles, docs/accuracy.md). 1e-7 m is the reference's contract used here.
constexpr double kFclDistanceError = 1e-7;

std::string describe(const Ellipsoid& E) {
  std::ostringstream out;
  out.precision(17);
  out << "{c=" << E.center().transpose() << " a=" << E.semi_axes().transpose() << " R=" << E.rotation().row(0)
      << "; " << E.rotation().row(1) << "; " << E.rotation().row(2) << "}";
  return out.str();
}

std::string describe(const ConstructedPair& p) {
  return "A=" + describe(p.A) + " B=" + describe(p.B) + " gap=" + full_precision(p.gap);
}

struct FamilyCase {
  PairFamily family;
  const char* name;
  std::uint64_t seed;
};

class NearContactTest : public ::testing::TestWithParam<FamilyCase> {};

TEST_P(NearContactTest, SeparationAndDistanceMatchTheConstruction) {
  std::mt19937_64 rng(GetParam().seed);
  int fcl_sign_mismatches = 0;
  int fallbacks = 0;
  double worst_ours = 0.0;
  double worst_fcl = 0.0;
  double fcl_under = 0.0;
  for (int i = 0; i < kPairsPerFamily; ++i) {
    const ConstructedPair p = testing::pair_at_gap(GetParam().family, testing::random_signed_gap(rng), rng);
    const bool truth = p.gap > 0.0;
    const SeparationResult ab = separation_test(p.A, p.B);
    fallbacks += ab.method == SeparationMethod::kPerramWertheimFallback;
    ASSERT_EQ(ab.separated, truth) << describe(p);
    ASSERT_EQ(separated(p.B, p.A), ab.separated) << describe(p);
    ASSERT_EQ(perram_wertheim(p.A, p.B) > 1.0, truth) << describe(p);
    fcl_sign_mismatches += internal::fcl_separated(p.A, p.B) != truth;

    const double d = distance(p.A, p.B);
    ASSERT_EQ(distance(p.B, p.A), d) << describe(p);
    const double fcl = internal::fcl_distance(p.A, p.B);
    if (truth) {
      worst_ours = std::max(worst_ours, std::abs(d - p.gap));
      worst_fcl = std::max(worst_fcl, std::abs(fcl - p.gap));
      fcl_under = std::min(fcl_under, fcl - p.gap);
      ASSERT_NEAR(d, p.gap, our_distance_tolerance(p.A, p.B)) << describe(p);
      ASSERT_NEAR(fcl, p.gap, kFclDistanceError) << describe(p);
    } else {
      ASSERT_EQ(d, 0.0) << describe(p);
    }

    // A rigid motion of both bodies changes no answer (beyond rounding of the moved poses).
    const Pose X = uniform_random_pose(rng, 2.0);
    const Ellipsoid A_moved = p.A.transformed(X);
    const Ellipsoid B_moved = p.B.transformed(X);
    ASSERT_EQ(separated(A_moved, B_moved), truth) << describe(p);
    ASSERT_NEAR(distance(A_moved, B_moved), d, our_distance_tolerance(A_moved, B_moved)) << describe(p);
  }
  std::cout << GetParam().name << ": worst |distance − gap| ours " << worst_ours << " m, FCL " << worst_fcl
            << " m (most negative FCL − gap " << fcl_under << ")"
            << "; FCL sign mismatches " << fcl_sign_mismatches << "/" << kPairsPerFamily
            << "; PW fallbacks " << fallbacks << "\n";
  // FCL's GJK decides contact to its tolerance (1e-9 m); gaps here are ≥ 1e-6 m, so it must agree.
  EXPECT_EQ(fcl_sign_mismatches, 0);
}

INSTANTIATE_TEST_SUITE_P(Families, NearContactTest,
                         ::testing::Values(FamilyCase{PairFamily::kGeneric, "generic", 101},
                                           FamilyCase{PairFamily::kNeedle, "needle", 202},
                                           FamilyCase{PairFamily::kFlat, "flat", 303}),
                         [](const auto& param_info) { return std::string(param_info.param.name); });

TEST(GenericPairsTest, AgreeWithFcl) {
  std::mt19937_64 rng(404);
  int separated_count = 0;
  int fcl_sign_mismatches = 0;
  double worst = 0.0;
  for (int i = 0; i < kPairsPerFamily; ++i) {
    const ConstructedPair p = testing::generic_pair(rng);
    const bool ours = separated(p.A, p.B);
    const double fcl = internal::fcl_distance(p.A, p.B);
    separated_count += ours;
    ASSERT_EQ(separated(p.B, p.A), ours);
    ASSERT_EQ(perram_wertheim(p.A, p.B) > 1.0, ours) << describe(p);
    // Away from contact (> FCL's error), FCL's answer is a reference for the sign.
    if (fcl > kFclDistanceError || fcl == 0.0) {
      fcl_sign_mismatches += internal::fcl_separated(p.A, p.B) != ours;
    }
    const double d = distance(p.A, p.B);
    worst = std::max(worst, std::abs(d - fcl));
    ASSERT_NEAR(d, fcl, kFclDistanceError) << describe(p);
  }
  std::cout << "generic: separated " << separated_count << "/" << kPairsPerFamily << ", worst |ours − FCL| "
            << worst << " m, FCL sign mismatches " << fcl_sign_mismatches << "\n";
  EXPECT_EQ(fcl_sign_mismatches, 0);
  EXPECT_GT(separated_count, kPairsPerFamily / 10);  // both outcomes must be well represented
  EXPECT_LT(separated_count, kPairsPerFamily * 9 / 10);
}

TEST(EllipsoidBallPairsTest, DistanceMatchesTheConstructionAndFcl) {
  std::mt19937_64 rng(505);
  double worst_ours = 0.0;
  double worst_fcl = 0.0;
  for (int i = 0; i < kPairsPerFamily; ++i) {
    const Ellipsoid A = testing::random_ellipsoid(rng, 2.0);
    const double gap = std::abs(testing::random_signed_gap(rng));
    const Ball ball = testing::ball_at_gap(A, gap, rng);
    const Ellipsoid sphere = Ellipsoid::sphere(ball.center, ball.radius);
    const double d = distance(A, ball);
    ASSERT_EQ(distance(ball, A), d);
    ASSERT_TRUE(separated(A, ball));
    ASSERT_TRUE(internal::fcl_separated(A, ball));
    // The closest-point route (point_queries) is exact to rounding of the secular-equation root.
    ASSERT_NEAR(d, gap, our_distance_tolerance(A, sphere)) << describe(A) << " ball " << ball.center.transpose();
    const double fcl = internal::fcl_distance(A, ball);
    ASSERT_NEAR(fcl, gap, kFclDistanceError);
    worst_ours = std::max(worst_ours, std::abs(d - gap));
    worst_fcl = std::max(worst_fcl, std::abs(fcl - gap));
  }
  std::cout << "ellipsoid-ball: worst |distance − gap| ours " << worst_ours << " m, FCL " << worst_fcl << " m\n";
}

TEST(TinyGapTest, SeparationStaysExactBelowFclResolution) {
  // Gaps of 1e-13..1e-7 m, far below FCL's resolution: only the construction is a reference. Its
  // rounding is a few ulps of the pair scale (~1e-15 m here), below the smallest gap.
  std::mt19937_64 rng(606);
  std::uniform_real_distribution<double> exponent(-13.0, -7.0);
  int fallbacks = 0;
  const PairFamily families[] = {PairFamily::kGeneric, PairFamily::kNeedle, PairFamily::kFlat};
  for (int i = 0; i < kPairsPerFamily; ++i) {
    const double magnitude = std::pow(10.0, exponent(rng));
    const double gap = i % 2 ? magnitude : -magnitude;
    const ConstructedPair p = testing::pair_at_gap(families[i % 3], gap, rng);
    const SeparationResult result = separation_test(p.A, p.B);
    fallbacks += result.method == SeparationMethod::kPerramWertheimFallback;
    ASSERT_EQ(result.separated, p.gap > 0.0) << describe(p);
    if (p.gap > 0.0) {
      ASSERT_NEAR(distance(p.A, p.B), p.gap, our_distance_tolerance(p.A, p.B)) << describe(p);
    }
  }
  std::cout << "tiny gaps: PW fallbacks " << fallbacks << "/" << kPairsPerFamily << "\n";
}

}  // namespace
}  // namespace ferry::geometry
