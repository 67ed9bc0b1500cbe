#include "geometry/point_queries.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "common/errors.h"
#include "geometry/random_rotation.h"
#include "random_ellipsoids.h"

namespace ferry::geometry {
namespace {

using testing::query_scale;
using testing::random_ellipsoid;
using testing::random_query_point;
using testing::random_surface_points;

// Rounding budget of the exact queries, relative to the query's length scale: the formulas lose a few
// ulps (≈ 1e-16) per operation over a few dozen operations; 1e-12 leaves three orders of magnitude of
// head room while an algorithmic error (a wrong root or a wrong branch) shows up far above it.
constexpr double kRounding = 1e-12;

TEST(PointQueries, SphereMatchesClosedForm) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int k = 0; k < 2000; ++k) {
    const double radius = 0.01 + 3.0 * unit(rng);
    const Ellipsoid sphere(Vec3(unit(rng), unit(rng), unit(rng)), uniform_random_rotation(rng),
                           Vec3::Constant(radius));
    const Vec3 p = sphere.center() + 4.0 * radius * unit(rng) * testing::random_direction(rng);
    const double offset = (p - sphere.center()).norm();
    const double tolerance = kRounding * query_scale(sphere, p);
    EXPECT_NEAR(distance_to_point(sphere, p), std::max(0.0, offset - radius), tolerance);
    EXPECT_NEAR(farthest_distance(sphere, p), offset + radius, tolerance);
  }
}

TEST(PointQueries, PointsOnAxesHitTheTips) {
  const Ellipsoid e(Vec3(1, 2, 3), Mat3::Identity(), Vec3(3.0, 2.0, 0.5));
  for (int axis = 0; axis < 3; ++axis) {
    for (double x : {-7.0, -3.5, 0.6, 3.01, 10.0}) {
      Vec3 p = e.center();
      p[axis] += x;
      const double a = e.semi_axes()[axis];
      EXPECT_NEAR(distance_to_point(e, p), std::max(0.0, std::abs(x) - a), 1e-14)  // a few ulps of 10 m
          << "axis " << axis << " x " << x;
      if (std::abs(x) > a) {
        Vec3 tip = e.center();
        tip[axis] += std::copysign(a, x);
        EXPECT_LT((closest_point(e, p) - tip).norm(), 1e-14);  // a few ulps of 10 m
      }
    }
  }
  EXPECT_EQ(distance_to_point(e, e.center()), 0.0);
  EXPECT_EQ(closest_point(e, e.center()), e.center());
}

TEST(PointQueries, FarthestInTheDegenerateCase) {
  // a = (2, 1, 1), p = (0, 0, h) on a minor axis: maximizing |y − p|² on the surface by hand gives
  // 4 + 4h²/3 at z = −h/3 while |z| ≤ 1 (h ≤ 3); beyond, the regular root applies.
  const Ellipsoid e(Vec3::Zero(), Mat3::Identity(), Vec3(2.0, 1.0, 1.0));
  for (double h : {0.0, 0.1, 1.0, 2.5, 2.999}) {
    EXPECT_NEAR(farthest_distance(e, Vec3(0, 0, h)), std::sqrt(4.0 + 4.0 * h * h / 3.0), 1e-14)  // ulps of 4 m
        << "h " << h;
    const Vec3 y = farthest_point(e, Vec3(0, 0, h));
    EXPECT_NEAR(y.z(), -h / 3.0, 1e-14);  // ulps of 1 m
    EXPECT_NEAR(e.level(y), 0.0, 1e-14);  // ulps of the unit level
  }
  // Centre of an oblate spheroid (two major axes): any point of the equator, at distance a_max.
  std::mt19937_64 rng(5);
  const Ellipsoid disc(Vec3(1, 1, 1), uniform_random_rotation(rng), Vec3(1.0, 1.0, 0.01));
  EXPECT_NEAR(farthest_distance(disc, disc.center()), 1.0, 1e-15);  // ulps of 1 m
}

// For each random case, the two one-sided oracles together pin the answer down:
//  * the reported closest (farthest) point lies on the surface at the reported distance and satisfies the
//    first-order condition (p − y parallel to the outward normal, pointing out for closest and in for
//    farthest), so the distance is attained;
//  * no sampled surface point is closer (farther), so it is the global optimum, not another
//    stationary point.
TEST(PointQueries, RandomCasesAgainstSurfaceSamplingAndOptimality) {
  std::mt19937_64 rng(20260101);
  constexpr int kCases = 10000;
  constexpr int kSamples = 400;
  for (int k = 0; k < kCases; ++k) {
    const Ellipsoid e = random_ellipsoid(rng);
    const Vec3 p = random_query_point(e, rng);
    const double tolerance = kRounding * query_scale(e, p);
    const double d = distance_to_point(e, p);
    const double d_max = farthest_distance(e, p);
    const Vec3 y = closest_point(e, p);
    const Vec3 z = farthest_point(e, p);
    SCOPED_TRACE(::testing::Message() << "case " << k << " centre " << e.center().transpose() << " axes "
                                      << e.semi_axes().transpose() << " p " << p.transpose());

    const bool inside = e.level(p) <= 0;
    if (inside) {
      EXPECT_EQ(d, 0.0);
      EXPECT_EQ(y, p);
    } else {
      EXPECT_NEAR((y - p).norm(), d, tolerance);
      // The level function has gradient ~2/a_min on the surface: a point `tolerance` off the surface
      // changes it by ~2·tolerance/a_min.
      EXPECT_NEAR(e.level(y), 0.0, 2.0 * tolerance / e.min_semi_axis());
      // First-order condition: p − y along the outward normal. y carries a rounding error
      // δ ≈ kRounding·(|c| + a_max) (its world coordinates), which turns the normal by up to δ·κ_max,
      // κ_max = a_max/a_min² the largest normal curvature of an ellipsoid.
      const Vec3 normal = (e.inverse_shape_matrix() * (y - e.center())).normalized();
      const double position_error = kRounding * (e.center().norm() + e.max_semi_axis());
      const double angle_error = position_error * e.max_semi_axis() / std::pow(e.min_semi_axis(), 2);
      EXPECT_LE((p - y).cross(normal).norm(), d * angle_error + tolerance);
      EXPECT_GE((p - y).dot(normal), -tolerance);
    }
    EXPECT_NEAR((z - p).norm(), d_max, tolerance);
    EXPECT_NEAR(e.level(z), 0.0, 2.0 * tolerance / e.min_semi_axis());
    EXPECT_GE(d_max, d);

    for (const Vec3& x : random_surface_points(e, kSamples, rng)) {
      const double sample = (x - p).norm();
      ASSERT_LE(d, sample + tolerance);
      ASSERT_GE(d_max, sample - tolerance);
    }
  }
}

// Dense parametric sampling as in docs/math.md §4.1: the exact values never lose against the grid and stay
// within its resolution. A grid point lies within a_max·√((Δθ/2)² + (Δφ/2)²) of any surface point
// (the map (θ, φ) ↦ x has derivatives bounded by a_max), and distances are 1-Lipschitz.
TEST(PointQueries, DenseSurfaceGrid) {
  std::mt19937_64 rng(7);
  constexpr int kPolar = 200, kAzimuth = 400;
  const double resolution = std::hypot(M_PI / kPolar / 2.0, 2.0 * M_PI / kAzimuth / 2.0);
  for (int k = 0; k < 100; ++k) {
    const Ellipsoid e = random_ellipsoid(rng);
    const Vec3 p = random_query_point(e, rng);
    const double tolerance = kRounding * query_scale(e, p);
    double grid_min = std::numeric_limits<double>::infinity(), grid_max = 0;
    for (int i = 0; i <= kPolar; ++i) {
      for (int j = 0; j < kAzimuth; ++j) {
        const double distance =
            (testing::surface_point(e, M_PI * i / kPolar, 2.0 * M_PI * j / kAzimuth) - p).norm();
        grid_min = std::min(grid_min, distance);
        grid_max = std::max(grid_max, distance);
      }
    }
    const double grid_error = e.max_semi_axis() * resolution;
    const double d_max = farthest_distance(e, p);
    EXPECT_LE(d_max - grid_max, grid_error);
    EXPECT_GE(d_max - grid_max, -tolerance);
    if (e.level(p) > 0) {
      const double d = distance_to_point(e, p);
      EXPECT_LE(grid_min - d, grid_error);
      EXPECT_GE(grid_min - d, -tolerance);
    }
  }
}

TEST(PointQueries, InvariantUnderRigidMotion) {
  std::mt19937_64 rng(99);
  for (int k = 0; k < 10000; ++k) {
    const Ellipsoid e = random_ellipsoid(rng);
    const Vec3 p = random_query_point(e, rng);
    const Pose X = uniform_random_pose(rng, 10.0);
    const Ellipsoid moved = e.transformed(X);
    const Vec3 p_moved = X * p;
    // The moved problem is at most ~10√3 m farther from the origin: scale the rounding budget with it.
    const double tolerance = kRounding * (query_scale(e, p) + query_scale(moved, p_moved));
    // A point within rounding of the surface may switch between inside (0) and a tiny positive distance.
    EXPECT_NEAR(distance_to_point(moved, p_moved), distance_to_point(e, p), tolerance) << "case " << k;
    EXPECT_NEAR(farthest_distance(moved, p_moved), farthest_distance(e, p), tolerance) << "case " << k;
    EXPECT_LT((closest_point(moved, p_moved) - X * closest_point(e, p)).norm(), 10 * tolerance) << "case " << k;
  }
}

TEST(PointQueries, UnionsTakeTheExtremes) {
  const std::vector<Ellipsoid> body{Ellipsoid::sphere(Vec3(0, 0, 0), 1.0), Ellipsoid::sphere(Vec3(4, 0, 0), 0.5)};
  EXPECT_DOUBLE_EQ(distance_to_point(body, Vec3(3, 0, 0)), 0.5);
  EXPECT_DOUBLE_EQ(farthest_distance(body, Vec3(3, 0, 0)), 4.0);
  EXPECT_THROW(distance_to_point(std::vector<Ellipsoid>{}, Vec3::Zero()), InputError);
  EXPECT_THROW(farthest_distance(std::vector<Ellipsoid>{}, Vec3::Zero()), InputError);
}

TEST(PointQueries, RejectsNonFinitePoints) {
  const Ellipsoid e = Ellipsoid::sphere(Vec3::Zero(), 1.0);
  const Vec3 bad(std::numeric_limits<double>::quiet_NaN(), 0, 0);
  EXPECT_THROW(distance_to_point(e, bad), InputError);
  EXPECT_THROW(farthest_distance(e, bad), InputError);
  EXPECT_THROW(closest_point(e, bad), InputError);
}

}  // namespace
}  // namespace ferry::geometry
