// The exact ellipsoid collider of dynamics/internal: its support map against the ellipsoid's own
// definition, its bounding box, and Bullet's GJK distance with it against Ferry's certified
// ellipsoid–ellipsoid distance (geometry/pair_queries.h), which is the independent oracle.
#include "dynamics/internal/ellipsoid_shape.h"

#include <gtest/gtest.h>

#include <BulletCollision/CollisionShapes/btMultiSphereShape.h>
#include <BulletCollision/NarrowPhaseCollision/btGjkEpa2.h>

#include <iostream>
#include <random>

#include "geometry/pair_queries.h"
#include "geometry/random_rotation.h"

namespace ferry::dynamics::internal {
namespace {

using geometry::Vec3;

btVector3 to_bt(const Vec3& v) { return btVector3(v.x(), v.y(), v.z()); }
Vec3 from_bt(const btVector3& v) { return Vec3(v.x(), v.y(), v.z()); }

btTransform to_bt(const geometry::Mat3& R, const Vec3& p) {
  return btTransform(btMatrix3x3(R(0, 0), R(0, 1), R(0, 2), R(1, 0), R(1, 1), R(1, 2), R(2, 0), R(2, 1), R(2, 2)),
                     to_bt(p));
}

Vec3 random_semi_axes(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> axis(0.02, 0.3);
  return Vec3(axis(rng), axis(rng), axis(rng));
}

TEST(EllipsoidShapeTest, SupportPointIsTheExtremeSurfacePoint) {
  std::mt19937_64 rng(7);
  std::normal_distribution<double> normal;
  for (int trial = 0; trial < 200; ++trial) {
    const Vec3 semi_axes = random_semi_axes(rng);
    const EllipsoidShape shape(to_bt(semi_axes));
    const Vec3 v = Vec3(normal(rng), normal(rng), normal(rng)).normalized();
    const Vec3 s = from_bt(shape.localGetSupportingVertex(to_bt(v)));
    // On the surface: |D⁻¹ s| = 1 to round-off.
    EXPECT_NEAR(s.cwiseQuotient(semi_axes).norm(), 1.0, 1e-12);
    // Extreme: the support function of an ellipsoid is h(v) = |D v|.
    EXPECT_NEAR(v.dot(s), semi_axes.cwiseProduct(v).norm(), 1e-12);
  }
}

TEST(EllipsoidShapeTest, BoundingBoxIsTight) {
  std::mt19937_64 rng(11);
  for (int trial = 0; trial < 50; ++trial) {
    const Vec3 semi_axes = random_semi_axes(rng);
    const EllipsoidShape shape(to_bt(semi_axes));
    const geometry::Mat3 R = geometry::uniform_random_rotation(rng);
    const Vec3 c(0.3, -0.2, 1.0);
    btVector3 lo, hi;
    shape.getAabb(to_bt(R, c), lo, hi);
    for (int k = 0; k < 3; ++k) {
      // The box face along axis k touches the ellipsoid: h(e_k) = |D Rᵀ e_k|.
      const double half = semi_axes.cwiseProduct(R.row(k).transpose()).norm();
      EXPECT_NEAR(hi[k] - c[k], half, 1e-12);
      EXPECT_NEAR(c[k] - lo[k], half, 1e-12);
    }
  }
}

TEST(EllipsoidShapeTest, GjkDistanceMatchesFerrysEllipsoidDistance) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> offset(-0.8, 0.8);
  double worst = 0, worst_multisphere = 0;
  int separated = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const Vec3 a = random_semi_axes(rng), b = random_semi_axes(rng);
    const geometry::Mat3 Ra = geometry::uniform_random_rotation(rng), Rb = geometry::uniform_random_rotation(rng);
    const Vec3 ca(0, 0, 0), cb(offset(rng), offset(rng), offset(rng));
    const double exact = geometry::distance(geometry::Ellipsoid(ca, Ra, a), geometry::Ellipsoid(cb, Rb, b));
    if (exact <= 1e-3) continue;  // separated pairs: GJK's distance is defined there
    ++separated;
    const EllipsoidShape A(to_bt(a)), B(to_bt(b));
    btGjkEpaSolver2::sResults result;
    ASSERT_TRUE(btGjkEpaSolver2::Distance(&A, to_bt(Ra, ca), &B, to_bt(Rb, cb), btVector3(1, 0, 0), result));
    worst = std::max(worst, std::abs(result.distance - exact));
    // Bullet's own scaled unit sphere, for comparison: its support point is not the extreme one.
    const btVector3 origin(0, 0, 0);
    const btScalar unit = 1;
    btMultiSphereShape As(&origin, &unit, 1), Bs(&origin, &unit, 1);
    As.setLocalScaling(to_bt(a));
    Bs.setLocalScaling(to_bt(b));
    if (btGjkEpaSolver2::Distance(&As, to_bt(Ra, ca), &Bs, to_bt(Rb, cb), btVector3(1, 0, 0), result)) {
      worst_multisphere = std::max(worst_multisphere, std::abs(result.distance - exact));
    }
  }
  std::cout << "[ measured ] " << separated << " separated pairs: |GJK − exact| max " << worst
            << " m (btMultiSphereShape: " << worst_multisphere << " m)\n";
  ASSERT_GT(separated, 100);
  // Measured 2.6e-12 m with the exact support map (GJK converges to round-off on these smooth shapes);
  // 1e-8 m leaves room for other seeds. Bullet's scaled sphere was off by up to 0.14 m.
  EXPECT_LT(worst, 1e-8);
}

}  // namespace
}  // namespace ferry::dynamics::internal
