#pragma once
// The verifier's own use of FCL: one FCL shape per body ellipsoid, built once (fcl::Sphered where the
// ellipsoid is a sphere, fcl::Ellipsoidd otherwise), posed per query. Kept separate from
// geometry/internal/fcl_adapter.h because the verifier queries the same shapes millions of times and
// must not rebuild them per query. FCL types stay in fcl_distance.cc.
#include <memory>
#include <vector>

#include "geometry/ellipsoid.h"

namespace ferry::verify::internal {

class FclElementShapes {
 public:
  /// One shape per ellipsoid; `ellipsoids` gives the semi-axes (their poses are ignored).
  explicit FclElementShapes(const std::vector<geometry::Ellipsoid>& ellipsoids);
  ~FclElementShapes();
  FclElementShapes(const FclElementShapes&) = delete;
  FclElementShapes& operator=(const FclElementShapes&) = delete;

  /// Signed distance (in m) between shape a and shape b, each posed by its centre and principal axes
  /// (the ellipsoid's rotation; columns = axes of its semi-axes): the Euclidean gap
  /// when separated (GJK, tolerance 1e-9 m, and 1e-12 m for a non-spherical pair whose gap is below
  /// `refine_below`); when overlapping, minus the penetration depth for two spheres and 0 otherwise
  /// (see the .cc).
  double signed_distance(int a, const geometry::Vec3& center_a, const geometry::Mat3& rotation_a, int b,
                         const geometry::Vec3& center_b, const geometry::Mat3& rotation_b, double refine_below) const;

 private:
  struct Shapes;
  std::unique_ptr<Shapes> shapes_;
};

}  // namespace ferry::verify::internal
