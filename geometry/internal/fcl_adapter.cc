#include "geometry/internal/fcl_adapter.h"

#include <fcl/geometry/shape/ellipsoid.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/distance.h>

#include <algorithm>

namespace ferry::geometry::internal {
namespace {

// A shape with its pose in world, ready for the geometry-level fcl::collide / fcl::distance.
template <typename Shape>
struct Posed {
  Shape shape;
  fcl::Transform3d X_WS;
};

Posed<fcl::Ellipsoidd> to_fcl(const Ellipsoid& e) {
  fcl::Transform3d X_WE = fcl::Transform3d::Identity();
  X_WE.linear() = e.rotation();
  X_WE.translation() = e.center();
  return {fcl::Ellipsoidd(e.semi_axes()), X_WE};
}

Posed<fcl::Sphered> to_fcl(const Ball& b) {
  fcl::Transform3d X_WB = fcl::Transform3d::Identity();
  X_WB.translation() = b.center;
  return {fcl::Sphered(b.radius), X_WB};
}

template <typename SA, typename SB>
bool separated_impl(const Posed<SA>& a, const Posed<SB>& b) {
  const fcl::CollisionRequestd request(1, false, 1, false, true, fcl::GST_LIBCCD, kFclCollisionTolerance);
  fcl::CollisionResultd result;
  fcl::collide(&a.shape, a.X_WS, &b.shape, b.X_WS, request, result);
  return !result.isCollision();
}

template <typename SA, typename SB>
double distance_impl(const Posed<SA>& a, const Posed<SB>& b) {
  const fcl::DistanceRequestd request(false, false, 0.0, 0.0, kFclDistanceTolerance, fcl::GST_INDEP);
  fcl::DistanceResultd result;
  // Unsigned queries report −1 for overlapping shapes.
  return std::max(fcl::distance(&a.shape, a.X_WS, &b.shape, b.X_WS, request, result), 0.0);
}

}  // namespace

bool fcl_separated(const Ellipsoid& A, const Ellipsoid& B) { return separated_impl(to_fcl(A), to_fcl(B)); }
bool fcl_separated(const Ellipsoid& A, const Ball& B) { return separated_impl(to_fcl(A), to_fcl(B)); }
bool fcl_separated(const Ball& A, const Ball& B) { return separated_impl(to_fcl(A), to_fcl(B)); }

double fcl_distance(const Ellipsoid& A, const Ellipsoid& B) { return distance_impl(to_fcl(A), to_fcl(B)); }
double fcl_distance(const Ellipsoid& A, const Ball& B) { return distance_impl(to_fcl(A), to_fcl(B)); }
double fcl_distance(const Ball& A, const Ball& B) { return distance_impl(to_fcl(A), to_fcl(B)); }

}  // namespace ferry::geometry::internal
