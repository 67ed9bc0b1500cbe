// The verifier's FCL distances near a threshold (docs/dependencies.md, docs/verification.md §6): a
// non-spherical pair close to its threshold is measured at tolerance 1e-12, so FCL's overestimate stays
// far below the 1e-8 m clearance slack even for ellipsoids of axis ratio 100.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <random>

#include "geometry/pair_queries.h"
#include "verify/internal/fcl_distance.h"

namespace ferry::verify::internal {
namespace {

using geometry::Ellipsoid;
using geometry::Mat3;
using geometry::Vec3;

Mat3 random_rotation(std::mt19937& rng) {
  std::normal_distribution<double> normal;
  return Eigen::Quaterniond(normal(rng), normal(rng), normal(rng), normal(rng)).normalized().toRotationMatrix();
}

TEST(FclDistance, RefinedGapOfElongatedEllipsoidsIsWithinTheSlack) {
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> unit(0, 1);
  double worst_refined = 0;
  for (int trial = 0; trial < 300; ++trial) {
    // Semi-axes 0.1 m to 10 m (axis ratio up to 100), a gap of 1e-9 to 1e-6 m along the separating normal.
    auto axes = [&] { return Vec3(0.1, 0.1 + 9.9 * unit(rng), 0.1 + 9.9 * unit(rng)); };
    const Ellipsoid A(Vec3::Zero(), random_rotation(rng), axes());
    const Vec3 direction = Eigen::Quaterniond(random_rotation(rng)) * Vec3::UnitX();
    Ellipsoid B(25.0 * direction, random_rotation(rng), axes());
    const geometry::EllipsoidGap far = geometry::distance_with_witnesses(A, B);
    const double gap = std::pow(10.0, -9 + 3 * unit(rng));
    B = Ellipsoid(B.center() - (far.distance - gap) * far.normal, B.rotation(), B.semi_axes());
    const geometry::EllipsoidGap exact = geometry::distance_with_witnesses(A, B);
    ASSERT_GT(exact.lower_bound, 0);
    FclElementShapes shapes({A, B});
    const double refined = shapes.signed_distance(0, A.center(), A.rotation(), 1, B.center(), B.rotation(), 1.0);
    // The certified lower bound of the exact gap: FCL may not exceed it by more than a small part of the slack.
    worst_refined = std::max(worst_refined, refined - exact.lower_bound);
  }
  EXPECT_LT(worst_refined, 1e-9) << "largest refined overestimate " << worst_refined << " m";
}

}  // namespace
}  // namespace ferry::verify::internal
