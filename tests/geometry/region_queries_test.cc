#include "geometry/region_queries.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "common/errors.h"
#include "geometry/point_queries.h"
#include "geometry/random_rotation.h"
#include "random_ellipsoids.h"

namespace ferry::geometry {
namespace {

using testing::query_scale;
using testing::random_direction;
using testing::random_ellipsoid;
using testing::random_surface_points;

// Rounding budget relative to the problem's length scale (see point_queries_test.cc: a few dozen
// operations of ≈ 1e-16 each, with three orders of magnitude of head room).
constexpr double kRounding = 1e-12;

double problem_scale(const Ellipsoid& e, const Ball& ball) {
  return query_scale(e, ball.center) + ball.radius;
}

// A ball whose sphere passes close to the ellipsoid in one of several ways: enclosing it, cutting it,
// inside it, or away from it.
Ball random_ball_near(const Ellipsoid& e, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const double a_max = e.max_semi_axis();
  const Vec3 centre = e.center() + a_max * 3.0 * unit(rng) * random_direction(rng);
  const double reach = farthest_distance(e, centre);
  switch (std::uniform_int_distribution<int>(0, 3)(rng)) {
    case 0: return Ball(centre, reach * (1.0 + (unit(rng) - 0.5) * 1e-6));  // tight around E
    case 1: return Ball(centre, reach * (0.2 + 2.0 * unit(rng)));
    case 2: return Ball(centre, 1e-3 * a_max + a_max * unit(rng) * 0.1);    // small
    default: return Ball(centre, std::max(1e-6, distance_to_point(e, centre)) * (1.0 + (unit(rng) - 0.5) * 1e-6));
  }
}

TEST(RegionQueries, SpheresMatchClosedForm) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int k = 0; k < 5000; ++k) {
    const double rho = 0.05 + unit(rng);
    const Ellipsoid sphere(Vec3(unit(rng), unit(rng), unit(rng)), uniform_random_rotation(rng), Vec3::Constant(rho));
    const Ball ball(sphere.center() + 3.0 * unit(rng) * random_direction(rng), 0.05 + 2.0 * unit(rng));
    const double offset = (sphere.center() - ball.center).norm();
    const double tolerance = kRounding * problem_scale(sphere, ball);
    const double far = offset + rho, near = std::max(0.0, offset - rho);
    EXPECT_NEAR(containment_margin(sphere, ball), ball.radius - far, tolerance);
    EXPECT_NEAR(sphere_clearance(sphere, ball), std::max(ball.radius - far, near - ball.radius), tolerance);
    EXPECT_NEAR(distance_ellipsoid_ball(sphere, ball), std::max(0.0, offset - rho - ball.radius), tolerance);
    const double edge = std::min(std::abs(far - ball.radius), std::abs(near - ball.radius));
    if (edge > tolerance) {
      EXPECT_EQ(meets_sphere(sphere, ball), near <= ball.radius && ball.radius <= far);
      EXPECT_EQ(inside_ball(sphere, ball, 0.0), far <= ball.radius);
    }
  }
}

TEST(RegionQueries, PaperCubeInRegion) {
  // The 0.3 m cube of the paper's agents as its MVEE (a sphere of radius 0.15·√3 ≈ 0.26 m, docs/math.md
  // §4.5) in a region of radius 0.5 m: inside with a margin of 0.5 − 0.26 m, not with a larger one.
  const Ellipsoid cube = Ellipsoid::sphere(Vec3(1.0, 2.0, 0.15), 0.15 * std::sqrt(3.0));
  const Ball region(Vec3(1.0, 2.0, 0.0), 0.5);
  const double expected_margin = 0.5 - (0.15 + 0.15 * std::sqrt(3.0));
  EXPECT_NEAR(containment_margin(cube, region), expected_margin, 1e-15);  // ulps of 1 m
  EXPECT_TRUE(inside_ball(cube, region, expected_margin - 1e-9));
  EXPECT_FALSE(inside_ball(cube, region, expected_margin + 1e-9));
  EXPECT_FALSE(meets_sphere(cube, region));
  EXPECT_NEAR(sphere_clearance(cube, region), expected_margin, 1e-15);  // ulps of 1 m
}

// Random cases against surface sampling (the surface of E is connected, so E meets ∂B iff its surface
// has points on both sides of the sphere, or the sphere lies inside E) and against the definitions.
TEST(RegionQueries, RandomCasesAgainstSampling) {
  std::mt19937_64 rng(424242);
  constexpr int kCases = 10000;
  constexpr int kSamples = 300;
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int k = 0; k < kCases; ++k) {
    const Ellipsoid e = random_ellipsoid(rng);
    const Ball ball = random_ball_near(e, rng);
    const double tolerance = kRounding * problem_scale(e, ball);
    SCOPED_TRACE(::testing::Message() << "case " << k << " centre " << e.center().transpose() << " axes "
                                      << e.semi_axes().transpose() << " ball " << ball.center.transpose()
                                      << " r " << ball.radius);
    const double margin = containment_margin(e, ball);
    const double clearance = sphere_clearance(e, ball);
    const double distance = distance_ellipsoid_ball(e, ball);

    // inside_ball with its pre-tests agrees with the exact margin away from ties.
    const double epsilon = std::max(0.0, margin + (unit(rng) - 0.5) * 0.1 * ball.radius);
    if (std::abs(margin - epsilon) > tolerance) {
      EXPECT_EQ(inside_ball(e, ball, epsilon), margin >= epsilon);
    }
    if (std::abs(clearance) > tolerance) {
      EXPECT_EQ(meets_sphere(e, ball), clearance < 0);
    }

    bool sample_inside = false, sample_outside = false;
    double nearest_to_sphere = std::numeric_limits<double>::infinity();
    double nearest_to_ball = std::numeric_limits<double>::infinity();
    double farthest_sample = 0;
    for (const Vec3& x : random_surface_points(e, kSamples, rng)) {
      const double from_centre = (x - ball.center).norm();
      sample_inside |= from_centre < ball.radius - tolerance;
      sample_outside |= from_centre > ball.radius + tolerance;
      nearest_to_sphere = std::min(nearest_to_sphere, std::abs(from_centre - ball.radius));
      nearest_to_ball = std::min(nearest_to_ball, std::max(0.0, from_centre - ball.radius));
      farthest_sample = std::max(farthest_sample, from_centre);
    }
    EXPECT_LE(farthest_sample, ball.radius - margin + tolerance);
    EXPECT_LE(distance, nearest_to_ball + tolerance);
    EXPECT_GE(distance, 0.0);
    if (sample_inside && sample_outside) {
      EXPECT_LE(clearance, tolerance);
    }
    if (clearance > 0) {
      EXPECT_GE(nearest_to_sphere, clearance - tolerance);
    }
    // The clearance is attained: by the farthest point (E inside) or the closest point (E outside).
    if (clearance > tolerance) {
      const double attained = std::max(ball.radius - (farthest_point(e, ball.center) - ball.center).norm(),
                                       (closest_point(e, ball.center) - ball.center).norm() - ball.radius);
      EXPECT_NEAR(attained, clearance, tolerance);
    }
  }
}

TEST(RegionQueries, SphereInsideTheSolidMeetsIt) {
  const Ellipsoid e(Vec3::Zero(), Mat3::Identity(), Vec3(2.0, 1.0, 1.0));
  const Ball small(Vec3(0.1, 0, 0), 0.5);
  EXPECT_TRUE(meets_sphere(e, small));
  EXPECT_LT(sphere_clearance(e, small), 0.0);
  EXPECT_EQ(distance_ellipsoid_ball(e, small), 0.0);
}

TEST(RegionQueries, InvariantUnderRigidMotion) {
  std::mt19937_64 rng(17);
  for (int k = 0; k < 10000; ++k) {
    const Ellipsoid e = random_ellipsoid(rng);
    const Ball ball = random_ball_near(e, rng);
    const Pose X = uniform_random_pose(rng, 10.0);
    const Ellipsoid moved = e.transformed(X);
    const Ball moved_ball(X * ball.center, ball.radius);
    // The moved problem is up to ~17 m farther out: the budget scales with both problems.
    const double tolerance = kRounding * (problem_scale(e, ball) + problem_scale(moved, moved_ball));
    EXPECT_NEAR(containment_margin(moved, moved_ball), containment_margin(e, ball), tolerance) << "case " << k;
    EXPECT_NEAR(sphere_clearance(moved, moved_ball), sphere_clearance(e, ball), tolerance) << "case " << k;
    EXPECT_NEAR(distance_ellipsoid_ball(moved, moved_ball), distance_ellipsoid_ball(e, ball), tolerance)
        << "case " << k;
  }
}

TEST(RegionQueries, BodiesCombineTheirEllipsoids) {
  const std::vector<Ellipsoid> body{Ellipsoid::sphere(Vec3(0, 0, 0), 0.5), Ellipsoid::sphere(Vec3(2, 0, 0), 0.5)};
  const Ball region(Vec3::Zero(), 1.0);
  EXPECT_FALSE(inside_ball(body, region, 0.0));
  EXPECT_TRUE(inside_ball(std::vector<Ellipsoid>{body[0]}, region, 0.4));
  EXPECT_DOUBLE_EQ(containment_margin(body, region), 1.0 - 2.5);
  EXPECT_FALSE(meets_sphere(body, Ball(Vec3::Zero(), 0.6)));
  EXPECT_DOUBLE_EQ(sphere_clearance(body, Ball(Vec3::Zero(), 0.6)), 0.1);
  EXPECT_TRUE(meets_sphere(body, Ball(Vec3::Zero(), 1.6)));
  EXPECT_DOUBLE_EQ(distance_ellipsoid_ball(body, Ball(Vec3(5, 0, 0), 1.0)), 1.5);
  EXPECT_THROW(containment_margin(std::vector<Ellipsoid>{}, region), InputError);
  EXPECT_THROW(meets_sphere(std::vector<Ellipsoid>{}, region), InputError);
}

TEST(RegionQueries, RejectsBadMargins) {
  const Ellipsoid e = Ellipsoid::sphere(Vec3::Zero(), 0.1);
  const Ball region(Vec3::Zero(), 1.0);
  EXPECT_THROW(inside_ball(e, region, -0.1), InputError);
  EXPECT_THROW(inside_ball(e, region, std::numeric_limits<double>::quiet_NaN()), InputError);
}

}  // namespace
}  // namespace ferry::geometry
