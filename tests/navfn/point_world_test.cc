// The point-world substitute (navfn/point_world.h) against exact geometry and FCL: the images coincide
// exactly at contact, the signed separation has the sign of the FCL gap on 10,000+ random pairs, it
// is monotone in the FCL gap along rays, and its analytic derivatives match finite differences.
#include "navfn/point_world.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "geometry/internal/fcl_adapter.h"
#include "geometry/random_rotation.h"

namespace ferry::navfn {
namespace {

using geometry::Mat3;

// Ellipsoids with axes in [0.05, 1] m (axis ratios up to 20), centres in a 3 m cube: the regime of
// robot links and objects, where FCL's GJK/EPA is reliable.
Ellipsoid random_body(std::mt19937_64& rng, double half_extent = 1.5) {
  std::uniform_real_distribution<double> axis(0.05, 1.0);
  std::uniform_real_distribution<double> coordinate(-half_extent, half_extent);
  const Vec3 centre(coordinate(rng), coordinate(rng), coordinate(rng));
  if (std::uniform_int_distribution<int>(0, 4)(rng) == 0) return Ellipsoid::sphere(centre, axis(rng));
  return Ellipsoid(centre, geometry::uniform_random_rotation(rng), Vec3(axis(rng), axis(rng), axis(rng)));
}

Ellipsoid moved(const Ellipsoid& e, const Vec3& translation, const Vec3& rotation_vector) {
  const double angle = rotation_vector.norm();
  const Mat3 R = angle > 0 ? Eigen::AngleAxisd(angle, rotation_vector / angle).toRotationMatrix() : Mat3::Identity();
  return Ellipsoid(e.center() + translation, R * e.rotation(), e.semi_axes());
}

TEST(PointWorld, SpheresGiveTheExactGapAndSurfacePoints) {
  const Ellipsoid A = Ellipsoid::sphere(Vec3(0, 0, 0), 1.0);
  const Ellipsoid B = Ellipsoid::sphere(Vec3(3, 0, 0), 0.5);
  const PointWorldPair pair = point_world_pair(A, B);
  EXPECT_DOUBLE_EQ(pair.F, 4.0);          // |r|²/(ρ_A+ρ_B)² = 9/2.25
  EXPECT_DOUBLE_EQ(pair.separation, 1.5);  // 3 − 1 − 0.5
  EXPECT_TRUE(pair.h_A.isApprox(Vec3(1, 0, 0), 1e-15));
  EXPECT_TRUE(pair.h_B.isApprox(Vec3(2.5, 0, 0), 1e-15));
  EXPECT_TRUE(pair.ds_dcenter_B.isApprox(Vec3(1, 0, 0), 1e-15));
}

TEST(PointWorld, ImagesCoincideExactlyAtContact) {
  std::mt19937_64 rng(11);
  for (int trial = 0; trial < 200; ++trial) {
    const Ellipsoid A = random_body(rng);
    const Ellipsoid B0 = random_body(rng);
    // Scale the offset so that F = 1 exactly (F is homogeneous of degree 2 in r = c_B − c_A).
    const double F0 = point_world_pair(A, B0).F;
    const Vec3 r = (B0.center() - A.center()) / std::sqrt(F0);
    const Ellipsoid B(A.center() + r, B0.rotation(), B0.semi_axes());
    const PointWorldPair pair = point_world_pair(A, B);
    // F and s are exact up to the PW solver's rounding (a few ulps of |r|).
    EXPECT_NEAR(pair.F, 1.0, 1e-12);
    EXPECT_NEAR(pair.separation, 0.0, 1e-12 * r.norm());
    EXPECT_LT((pair.h_B - pair.h_A).norm(), 1e-12 * r.norm());
    // At contact both images lie on both surfaces: the common touching point.
    EXPECT_NEAR(A.level(pair.h_A), 0.0, 1e-9);
    EXPECT_NEAR(B.level(pair.h_B), 0.0, 1e-9);
  }
}

TEST(PointWorld, SignAgreesWithFclOnRandomPairs) {
  std::mt19937_64 rng(20261213);
  int separated = 0, overlapping = 0, undecidable = 0;
  for (int trial = 0; trial < 10000; ++trial) {
    const Ellipsoid A = random_body(rng);
    const Ellipsoid B = random_body(rng);
    const PointWorldPair pair = point_world_pair(A, B);
    const double gap = geometry::internal::fcl_distance(A, B);
    const bool fcl_disjoint = geometry::internal::fcl_separated(A, B);
    // FCL's GJK resolves gaps to ~1e-9 m (fcl_adapter.h); inside that band it cannot decide a sign.
    if (fcl_disjoint && gap < 1e-7) {
      ++undecidable;
      continue;
    }
    if (fcl_disjoint) {
      ++separated;
      EXPECT_GT(pair.separation, 0.0) << "trial " << trial << " gap " << gap;
      // h_A and h_B lie on the surfaces, so their distance bounds the Euclidean gap from above
      // (FCL overestimates the gap by at most ~2e-9 m).
      EXPECT_GE(pair.separation, gap - 1e-8) << "trial " << trial;
    } else {
      ++overlapping;
      EXPECT_LT(pair.separation, 0.0) << "trial " << trial;
    }
  }
  EXPECT_GT(separated, 1000);
  EXPECT_GT(overlapping, 1000);
  EXPECT_LT(undecidable, 10);
}

TEST(PointWorld, MonotoneInFclDistanceAlongRays) {
  std::mt19937_64 rng(7);
  for (int ray = 0; ray < 200; ++ray) {
    const Ellipsoid A = random_body(rng);
    const Ellipsoid B = random_body(rng);
    const Vec3 direction = (B.center() - A.center()).normalized();
    double previous_s = -std::numeric_limits<double>::infinity();
    double previous_gap = -1.0;
    for (int k = 0; k < 50; ++k) {
      const Ellipsoid Bk = moved(B, 0.05 * k * direction, Vec3::Zero());
      const double s = point_world_pair(A, Bk).separation;
      const double gap = geometry::internal::fcl_distance(A, Bk);
      // Moving B away from A's centre along r: the gap is convex and zero at coincident centres, so
      // non-decreasing; s = |r| − |r|/√F is affine and increasing in |r|. Where FCL sees the gap grow
      // beyond its tolerance, s must grow too.
      if (gap > previous_gap + 1e-8) {
        EXPECT_GT(s, previous_s) << "ray " << ray << " step " << k;
      }
      EXPECT_GE(s, previous_s) << "ray " << ray << " step " << k;
      previous_s = s;
      previous_gap = gap;
    }
  }
}

TEST(PointWorld, AnalyticDerivativesMatchCentralDifferences) {
  std::mt19937_64 rng(3);
  int checked = 0;
  while (checked < 300) {
    std::uniform_real_distribution<double> axis(0.2, 1.0);
    const Ellipsoid A(Vec3::Zero(), geometry::uniform_random_rotation(rng), Vec3(axis(rng), axis(rng), axis(rng)));
    const Ellipsoid B0 = random_body(rng, 3.0);
    const Ellipsoid B(B0.center(), B0.rotation(), Vec3(axis(rng), axis(rng), axis(rng)));
    const PointWorldPair pair = point_world_pair(A, B);
    if (pair.separation < 0.1) continue;  // well separated: s is smooth with bounded derivatives
    ++checked;
    // Central differences with h = 1e-5 m (rad): truncation h²/6·|s'''| ≲ 1e-10 · (1/0.2 m)² and
    // rounding ~ε|s|/h ≲ 1e-10 for |s| ≲ 10 m; 1e-7 leaves two orders of margin.
    const double h = 1e-5;
    for (int i = 0; i < 3; ++i) {
      const Vec3 e = Vec3::Unit(i) * h;
      const double dcB = (point_world_pair(A, moved(B, e, Vec3::Zero())).separation -
                          point_world_pair(A, moved(B, -e, Vec3::Zero())).separation) / (2 * h);
      const double dcA = (point_world_pair(moved(A, e, Vec3::Zero()), B).separation -
                          point_world_pair(moved(A, -e, Vec3::Zero()), B).separation) / (2 * h);
      const double dwA = (point_world_pair(moved(A, Vec3::Zero(), e), B).separation -
                          point_world_pair(moved(A, Vec3::Zero(), -e), B).separation) / (2 * h);
      const double dwB = (point_world_pair(A, moved(B, Vec3::Zero(), e)).separation -
                          point_world_pair(A, moved(B, Vec3::Zero(), -e)).separation) / (2 * h);
      EXPECT_NEAR(pair.ds_dcenter_B[i], dcB, 1e-7);
      EXPECT_NEAR(pair.ds_dcenter_A[i], dcA, 1e-7);
      EXPECT_NEAR(pair.ds_drotation_A[i], dwA, 1e-7);
      EXPECT_NEAR(pair.ds_drotation_B[i], dwB, 1e-7);
    }
  }
}

TEST(PointWorld, SaturationIsATwiceDifferentiableContactZero) {
  const double cutoff = 0.05;
  EXPECT_EQ(saturate(0.0, cutoff).value, 0.0);
  EXPECT_DOUBLE_EQ(saturate(0.0, cutoff).derivative, 3.0 / cutoff);
  EXPECT_LT(saturate(-1e-3, cutoff).value, 0.0);
  EXPECT_EQ(saturate(cutoff, cutoff).value, 1.0);
  EXPECT_EQ(saturate(2 * cutoff, cutoff).derivative, 0.0);
  // Just below the cutoff the value approaches 1 like δ³ and the derivative like δ² (C² join).
  const double delta = 1e-3 * cutoff;
  EXPECT_NEAR(saturate(cutoff - delta, cutoff).value, 1.0, 1e-8);
  EXPECT_NEAR(saturate(cutoff - delta, cutoff).derivative, 0.0, 1e-4);
  for (double u = 0.001; u < cutoff; u += 0.001) {  // increasing on [0, u_c)
    EXPECT_GT(saturate(u, cutoff).value, saturate(u - 0.001, cutoff).value);
  }
}

}  // namespace
}  // namespace ferry::navfn
