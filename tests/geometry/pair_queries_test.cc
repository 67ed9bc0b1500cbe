// Unit tests of geometry/pair_queries.h against closed forms: spheres and coaxial ellipsoids, the four
// canonical cases of the Wang–Wang–Kim pencil, and finite differences for the PW gradients.
#include "geometry/pair_queries.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "geometry/random_rotation.h"

namespace ferry::geometry {
namespace {

Ellipsoid unit_sphere_at(double x) { return Ellipsoid::sphere(Vec3(x, 0, 0), 1.0); }

Ellipsoid random_ellipsoid(std::mt19937_64& rng, double max_axis_ratio) {
  std::uniform_real_distribution<double> log_axis(0.0, std::log(max_axis_ratio));
  std::uniform_real_distribution<double> coordinate(-1.0, 1.0);
  const Vec3 axes(0.1 * std::exp(log_axis(rng)), 0.1 * std::exp(log_axis(rng)), 0.1 * std::exp(log_axis(rng)));
  return Ellipsoid(Vec3(coordinate(rng), coordinate(rng), coordinate(rng)), uniform_random_rotation(rng), axes);
}

Ellipsoid rotated_about_center(const Ellipsoid& E, const Vec3& omega) {
  const Mat3 R = Eigen::AngleAxisd(omega.norm(), omega.normalized()).toRotationMatrix();
  return Ellipsoid(E.center(), R * E.rotation(), E.semi_axes());
}

Ellipsoid translated(const Ellipsoid& E, const Vec3& delta) {
  return Ellipsoid(E.center() + delta, E.rotation(), E.semi_axes());
}

// ---------------------------------------------------------------------------------------------
// Perram–Wertheim

TEST(PerramWertheimTest, SpheresHaveTheClosedForm) {
  // Two spheres touch after scaling by |r|/(ρ_A+ρ_B), so F = |r|²/(ρ_A+ρ_B)² and λ* = ρ_A/(ρ_A+ρ_B).
  const Ellipsoid A = Ellipsoid::sphere(Vec3(0, 0, 0), 1.0);
  const Ellipsoid B = Ellipsoid::sphere(Vec3(3, 0, 0), 1.0);
  EXPECT_NEAR(perram_wertheim(A, B), 2.25, 1e-15);  // a few ulps of 2.25
  const Ellipsoid C = Ellipsoid::sphere(Vec3(1, 2, 2), 2.0);
  const PerramWertheim pw = perram_wertheim_contact(A, C);
  EXPECT_NEAR(pw.F, 1.0, 1e-15);
  EXPECT_NEAR(pw.lambda, 1.0 / 3.0, 1e-15);
}

TEST(PerramWertheimTest, CoaxialEllipsoidsAlongAnAxis) {
  // Aligned ellipsoids on their common x axis touch at the vertices: F = (d / (a_x + b_x))².
  const Ellipsoid A(Vec3::Zero(), Mat3::Identity(), Vec3(2.0, 1.0, 0.5));
  const Ellipsoid B = unit_sphere_at(3.5);
  EXPECT_NEAR(perram_wertheim(A, B), (3.5 / 3.0) * (3.5 / 3.0), 1e-14);
  const Ellipsoid needle(Vec3(0, 0, 0), Mat3::Identity(), Vec3(1.0, 1e-3, 1e-3));
  const Ellipsoid flat(Vec3(5, 0, 0), Mat3::Identity(), Vec3(1e-3, 1.0, 1.0));
  EXPECT_NEAR(perram_wertheim(needle, flat), std::pow(5.0 / 1.001, 2), 1e-12);
}

TEST(PerramWertheimTest, ConcentricGivesZeroAndZeroGradients) {
  const Ellipsoid A(Vec3(1, 2, 3), Mat3::Identity(), Vec3(1, 2, 3));
  const Ellipsoid B(Vec3(1, 2, 3), Eigen::AngleAxisd(0.3, Vec3::UnitY()).toRotationMatrix(), Vec3(3, 1, 1));
  const PerramWertheim pw = perram_wertheim_contact(A, B);
  EXPECT_EQ(pw.F, 0.0);
  EXPECT_EQ(pw.dF_dcenter_A.norm() + pw.dF_dcenter_B.norm(), 0.0);
  EXPECT_EQ(pw.dF_drotation_A.norm() + pw.dF_drotation_B.norm(), 0.0);
  EXPECT_FALSE(separated(A, B));
}

TEST(PerramWertheimTest, ExtremeAxisRatiosAndTinyOffsets) {
  // A 1e4:1 needle along x against a unit sphere, on and across its axis: F = (d / (a + 1))².
  const Ellipsoid needle(Vec3::Zero(), Mat3::Identity(), Vec3(1.0, 1e-4, 1e-4));
  const Ellipsoid on_axis = Ellipsoid::sphere(Vec3(3, 0, 0), 1.0);
  const Ellipsoid across = Ellipsoid::sphere(Vec3(0, 3, 0), 1.0);
  EXPECT_NEAR(perram_wertheim(needle, on_axis), 2.25, 1e-14);
  EXPECT_NEAR(perram_wertheim(needle, across), std::pow(3.0 / (1.0 + 1e-4), 2), 1e-14);
  EXPECT_NEAR(distance(needle, across), 3.0 - 1e-4 - 1.0, 1e-15);
  EXPECT_TRUE(separated(needle, across));
  // Centres 1e-150 m apart: F underflows gracefully towards 0, λ* stays inside (0, 1).
  const Ellipsoid nearly_concentric = Ellipsoid::sphere(Vec3(0, 1e-150, 0), 1.0);
  const PerramWertheim tiny = perram_wertheim_contact(needle, nearly_concentric);
  EXPECT_GE(tiny.F, 0.0);
  EXPECT_LT(tiny.F, 1e-290);
  EXPECT_GT(tiny.lambda, 0.0);
  EXPECT_LT(tiny.lambda, 1.0);
  EXPECT_TRUE(tiny.dF_dcenter_B.allFinite());
  EXPECT_FALSE(separated(needle, nearly_concentric));
}

TEST(PerramWertheimTest, ScaledEllipsoidsTouchAtTheContactPoint) {
  // At λ*, x = c_A + (1−λ) P_A w lies on both ellipsoids scaled by √F (docs/math.md §2.3b): an independent
  // check of F and λ*, including extreme axis ratios (up to 1e3 between and within the bodies).
  std::mt19937_64 rng(20261213);
  for (int i = 0; i < 2000; ++i) {
    const Ellipsoid A = random_ellipsoid(rng, i % 2 ? 1e3 : 10.0);
    const Ellipsoid B = random_ellipsoid(rng, i % 3 ? 1e3 : 10.0);
    const PerramWertheim pw = perram_wertheim_contact(A, B);
    ASSERT_GT(pw.lambda, 0.0);
    ASSERT_LT(pw.lambda, 1.0);
    const Vec3 w = pw.dF_dcenter_B / (2.0 * pw.lambda * (1.0 - pw.lambda));
    const Vec3 x = A.center() + (1.0 - pw.lambda) * (A.shape_matrix() * w);
    // (x−c)ᵀP⁻¹(x−c) = F on both; rounding grows with the condition number of G (≤ 1e6 here).
    EXPECT_NEAR((A.level(x) + 1.0) / pw.F, 1.0, 1e-8) << "pair " << i;
    EXPECT_NEAR((B.level(x) + 1.0) / pw.F, 1.0, 1e-8) << "pair " << i;
  }
}

TEST(PerramWertheimTest, SymmetricBitForBit) {
  std::mt19937_64 rng(7);
  for (int i = 0; i < 500; ++i) {
    const Ellipsoid A = random_ellipsoid(rng, 100.0);
    const Ellipsoid B = random_ellipsoid(rng, 100.0);
    const PerramWertheim ab = perram_wertheim_contact(A, B);
    const PerramWertheim ba = perram_wertheim_contact(B, A);
    ASSERT_EQ(ab.F, ba.F);
    ASSERT_DOUBLE_EQ(ab.lambda + ba.lambda, 1.0);  // λ ↦ 1 − λ rounds once
    ASSERT_EQ(ab.dF_dcenter_A, ba.dF_dcenter_B);
    ASSERT_EQ(ab.dF_drotation_A, ba.dF_drotation_B);
  }
}

TEST(PerramWertheimTest, GradientsMatchCentralDifferences) {
  std::mt19937_64 rng(11);
  // Central differences with h = 1e-6: truncation O(h²)·F''' ≈ 1e-12 and rounding O(ε F / h) ≈ 1e-10
  // relative to F's scale, so 1e-6 relative to the gradient scale leaves a wide margin.
  const double h = 1e-6;
  for (int i = 0; i < 200; ++i) {
    const Ellipsoid A = random_ellipsoid(rng, 20.0);
    const Ellipsoid B = random_ellipsoid(rng, 20.0);
    const PerramWertheim pw = perram_wertheim_contact(A, B);
    const double scale = pw.dF_dcenter_B.norm() + pw.dF_drotation_A.norm() + pw.dF_drotation_B.norm() + pw.F;
    for (int k = 0; k < 3; ++k) {
      const Vec3 e = h * Vec3::Unit(k);
      const double dcA = (perram_wertheim(translated(A, e), B) - perram_wertheim(translated(A, -e), B)) / (2 * h);
      const double dcB = (perram_wertheim(A, translated(B, e)) - perram_wertheim(A, translated(B, -e))) / (2 * h);
      const double dwA =
          (perram_wertheim(rotated_about_center(A, e), B) - perram_wertheim(rotated_about_center(A, -e), B)) / (2 * h);
      const double dwB =
          (perram_wertheim(A, rotated_about_center(B, e)) - perram_wertheim(A, rotated_about_center(B, -e))) / (2 * h);
      EXPECT_NEAR(dcA, pw.dF_dcenter_A[k], 1e-6 * scale) << "pair " << i;
      EXPECT_NEAR(dcB, pw.dF_dcenter_B[k], 1e-6 * scale) << "pair " << i;
      EXPECT_NEAR(dwA, pw.dF_drotation_A[k], 1e-6 * scale) << "pair " << i;
      EXPECT_NEAR(dwB, pw.dF_drotation_B[k], 1e-6 * scale) << "pair " << i;
    }
  }
}

// ---------------------------------------------------------------------------------------------
// Wang–Wang–Kim: the four canonical cases of docs/math.md §4.2 (the sign convention is the trap)

TEST(WangWangKimTest, SeparatedSpheresHaveTwoDistinctNegativeRoots) {
  // Unit spheres 3 apart: roots 1, 1 and −(7 ± 3√5)/2 = −0.1459…, −6.854….
  const Eigen::Vector4cd roots = separation_pencil_roots(unit_sphere_at(0), unit_sphere_at(3));
  std::vector<double> real;
  for (int i = 0; i < 4; ++i) {
    EXPECT_EQ(roots[i].imag(), 0.0);
    real.push_back(roots[i].real());
  }
  std::sort(real.begin(), real.end());
  EXPECT_NEAR(real[0], -(7 + 3 * std::sqrt(5.0)) / 2, 1e-12);
  EXPECT_NEAR(real[1], -(7 - 3 * std::sqrt(5.0)) / 2, 1e-12);
  EXPECT_NEAR(real[2], 1.0, 1e-7);  // a double root: perturbed by ~√ε
  EXPECT_NEAR(real[3], 1.0, 1e-7);
  const SeparationResult result = separation_test(unit_sphere_at(0), unit_sphere_at(3));
  EXPECT_TRUE(result.separated);
  EXPECT_EQ(result.method, SeparationMethod::kWangWangKim);
}

TEST(WangWangKimTest, TouchingSpheresHaveANegativeDoubleRootAndFallBack) {
  const Eigen::Vector4cd roots = separation_pencil_roots(unit_sphere_at(0), unit_sphere_at(2));
  int near_minus_one = 0;
  for (int i = 0; i < 4; ++i) near_minus_one += std::abs(roots[i] - std::complex<double>(-1.0, 0.0)) < 1e-6;
  EXPECT_EQ(near_minus_one, 2);
  const SeparationResult result = separation_test(unit_sphere_at(0), unit_sphere_at(2));
  EXPECT_EQ(result.method, SeparationMethod::kPerramWertheimFallback);
  EXPECT_FALSE(result.separated);  // touching solids share a point: not disjoint
  EXPECT_TRUE(separated(unit_sphere_at(0), unit_sphere_at(2.0 + 1e-12)));
  EXPECT_FALSE(separated(unit_sphere_at(0), unit_sphere_at(2.0 - 1e-12)));
}

TEST(WangWangKimTest, OverlappingSpheresHaveAComplexPair) {
  const Eigen::Vector4cd roots = separation_pencil_roots(unit_sphere_at(0), unit_sphere_at(1.5));
  int complex_count = 0;
  for (int i = 0; i < 4; ++i) complex_count += std::abs(roots[i].imag()) > 0.1;
  EXPECT_EQ(complex_count, 2);
  const SeparationResult result = separation_test(unit_sphere_at(0), unit_sphere_at(1.5));
  EXPECT_FALSE(result.separated);
  EXPECT_EQ(result.method, SeparationMethod::kWangWangKim);
}

TEST(WangWangKimTest, ContainmentHasFourPositiveRoots) {
  const Ellipsoid big = Ellipsoid::sphere(Vec3::Zero(), 3.0);
  const Ellipsoid small(Vec3(0.5, 0, 0), Mat3::Identity(), Vec3(1.0, 0.5, 0.2));
  const Eigen::Vector4cd roots = separation_pencil_roots(big, small);
  for (int i = 0; i < 4; ++i) {
    EXPECT_GT(roots[i].real(), 0.0);
    EXPECT_NEAR(roots[i].imag(), 0.0, 1e-12);
  }
  EXPECT_FALSE(separated(big, small));
  EXPECT_FALSE(separated(small, big));
}

TEST(WangWangKimTest, SwappingInvertsTheRoots) {
  std::mt19937_64 rng(3);
  for (int i = 0; i < 100; ++i) {
    const Ellipsoid A = random_ellipsoid(rng, 10.0);
    const Ellipsoid B = random_ellipsoid(rng, 10.0);
    std::vector<std::complex<double>> ab, inverted_ba;
    const Eigen::Vector4cd r_ab = separation_pencil_roots(A, B);
    const Eigen::Vector4cd r_ba = separation_pencil_roots(B, A);
    for (int k = 0; k < 4; ++k) {
      ab.push_back(r_ab[k]);
      inverted_ba.push_back(1.0 / r_ba[k]);
    }
    // Every root of (A,B) has a partner 1/λ among the roots of (B,A). Simple roots move by ε·κ,
    // double roots by √ε: 1e-6 relative covers both at these axis ratios.
    for (const auto& root : ab) {
      double best = 1e300;
      for (const auto& other : inverted_ba) best = std::min(best, std::abs(root - other));
      EXPECT_LT(best, 1e-6 * std::abs(root)) << "pair " << i;
    }
  }
}

// ---------------------------------------------------------------------------------------------
// Distance

TEST(DistanceTest, SpheresAndCoaxialEllipsoids) {
  EXPECT_NEAR(distance(unit_sphere_at(0), unit_sphere_at(3)), 1.0, 1e-15);
  EXPECT_EQ(distance(unit_sphere_at(0), unit_sphere_at(1.5)), 0.0);
  // Aligned ellipsoids on the common x axis: the vertices have a common normal, so they are the
  // closest points (docs/math.md §4.3), gap = d − a_x − b_x.
  const Ellipsoid A(Vec3::Zero(), Mat3::Identity(), Vec3(2.0, 1.0, 0.5));
  const Ellipsoid B(Vec3(3.25, 0, 0), Mat3::Identity(), Vec3(1.0, 3.0, 3.0));
  EXPECT_NEAR(distance(A, B), 0.25, 1e-14);
  const Ellipsoid needle(Vec3::Zero(), Mat3::Identity(), Vec3(1.0, 1e-2, 1e-2));
  const Ellipsoid flat(Vec3(1.0 + 1e-2 + 1e-6, 0, 0), Mat3::Identity(), Vec3(1e-2, 1.0, 1.0));
  EXPECT_NEAR(distance(needle, flat), 1e-6, 1e-15);
}

TEST(DistanceTest, CertificateAndWitnesses) {
  std::mt19937_64 rng(5);
  int checked = 0;
  for (int i = 0; i < 4000; ++i) {
    const Ellipsoid A = random_ellipsoid(rng, 100.0);
    const Ellipsoid B = random_ellipsoid(rng, 100.0);
    const EllipsoidGap gap = distance_with_witnesses(A, B);
    if (gap.distance == 0.0) continue;
    ++checked;
    const double scale = (B.center() - A.center()).norm() + A.max_semi_axis() + B.max_semi_axis();
    // The duality gap is the stopping rule: 64 ulps of the length scale.
    EXPECT_LE(gap.upper_bound - gap.lower_bound, 64 * 2.3e-16 * scale) << "pair " << i;
    EXPECT_LE(gap.lower_bound, gap.distance + 64 * 2.3e-16 * scale);  // may cross by rounding
    EXPECT_NEAR((gap.point_B - gap.point_A).norm(), gap.distance, 1e-15 * scale);
    // Witnesses on the surfaces; level = |u|² − 1 with |u| ~ scale / a_min: a few ulps of that.
    EXPECT_NEAR(A.level(gap.point_A), 0.0, 1e-12 * scale / A.min_semi_axis());
    EXPECT_NEAR(B.level(gap.point_B), 0.0, 1e-12 * scale / B.min_semi_axis());
    EXPECT_NEAR(gap.normal.norm(), 1.0, 1e-15);
  }
  EXPECT_GT(checked, 800);  // the sampler must produce many separated pairs for this test to mean much
}

TEST(DistanceTest, BallOverloadsAgreeWithTheEllipsoidRoutine) {
  // Ellipsoid–ball goes through the closest point to the centre (point_queries), ellipsoid–ellipsoid
  // through the dual Newton method: two independent routes that must agree.
  std::mt19937_64 rng(9);
  for (int i = 0; i < 1000; ++i) {
    const Ellipsoid A = random_ellipsoid(rng, 100.0);
    const Ellipsoid S = random_ellipsoid(rng, 1.0);
    const Ball ball(S.center(), S.semi_axes()[0]);
    const Ellipsoid sphere = Ellipsoid::sphere(ball.center, ball.radius);
    const double d = distance(A, ball);
    EXPECT_NEAR(d, distance(A, sphere), 1e-12) << "pair " << i;
    EXPECT_EQ(d, distance(ball, A));
    EXPECT_EQ(separated(A, ball), separated(ball, A));
    if (d > 1e-9) {
      EXPECT_TRUE(separated(A, ball));
    }
    if (d == 0.0) {
      EXPECT_FALSE(separated(A, ball));
    }
  }
  const Ball a(Vec3(0, 0, 0), 1.0), b(Vec3(0, 3, 4), 2.0);
  EXPECT_DOUBLE_EQ(distance(a, b), 2.0);
  EXPECT_TRUE(separated(a, b));
  EXPECT_FALSE(separated(a, Ball(Vec3(0, 3, 4), 4.0)));
  EXPECT_EQ(distance(a, Ball(Vec3(0, 3, 4), 4.0)), 0.0);
}

}  // namespace
}  // namespace ferry::geometry
