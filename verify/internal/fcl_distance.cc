#include "verify/internal/fcl_distance.h"

#include <fcl/fcl.h>

namespace ferry::verify::internal {

struct FclElementShapes::Shapes {
  std::vector<std::shared_ptr<fcl::CollisionGeometryd>> geometry;
};

FclElementShapes::FclElementShapes(const std::vector<geometry::Ellipsoid>& ellipsoids)
    : shapes_(std::make_unique<Shapes>()) {
  for (const geometry::Ellipsoid& e : ellipsoids) {
    const geometry::Vec3& a = e.semi_axes();
    if (e.is_sphere())
      shapes_->geometry.push_back(std::make_shared<fcl::Sphered>(a.x()));
    else
      shapes_->geometry.push_back(std::make_shared<fcl::Ellipsoidd>(a.x(), a.y(), a.z()));
  }
}

FclElementShapes::~FclElementShapes() = default;

namespace {
fcl::Transform3d transform_of(const geometry::Vec3& center, const geometry::Mat3& rotation) {
  fcl::Transform3d X = fcl::Transform3d::Identity();
  X.linear() = rotation;
  X.translation() = center;
  return X;
}
}  // namespace

double FclElementShapes::signed_distance(int a, const geometry::Vec3& center_a, const geometry::Mat3& rotation_a, int b,
                                         const geometry::Vec3& center_b, const geometry::Mat3& rotation_b,
                                         double refine_below) const {
  const fcl::Transform3d X_a = transform_of(center_a, rotation_a), X_b = transform_of(center_b, rotation_b);
  const fcl::CollisionGeometryd* shape_a = shapes_->geometry[a].get();
  const fcl::CollisionGeometryd* shape_b = shapes_->geometry[b].get();
  // Unsigned distance first: fast, and FCL 0.7's signed-distance path asserts on some separated
  // configurations (collinear GJK simplex, measured). Overlap is reported as a negative value.
  fcl::DistanceRequestd request(false, false, 1e-9, 1e-9, 1e-9, fcl::GST_INDEP);
  fcl::DistanceResultd result;
  fcl::distance(shape_a, X_a, shape_b, X_b, request, result);
  const bool spheres = shape_a->getNodeType() == fcl::GEOM_SPHERE && shape_b->getNodeType() == fcl::GEOM_SPHERE;
  if (result.min_distance > 0 && !spheres && result.min_distance < refine_below) {
    // Near the threshold: at tolerance 1e-9 GJK overestimates an ellipsoid gap by up to 2.6e-8 m (axis
    // ratio 100; docs/dependencies.md), more than the clearance slack. At 1e-12 by at most 2.1e-11 m.
    fcl::DistanceRequestd fine(false, false, 1e-12, 1e-12, 1e-12, fcl::GST_INDEP);
    fcl::DistanceResultd fine_result;
    fcl::distance(shape_a, X_a, shape_b, X_b, fine, fine_result);
    result = fine_result;
  }
  if (result.min_distance > 0) return result.min_distance;
  // Overlapping. Two spheres: FCL's closed-form sphere–sphere contact gives the depth. Other pairs:
  // libccd's EPA aborts the process on some overlapping ellipsoid pairs (measured by geo-pair on FCL
  // 0.7.0), so the depth is not computed and the overlap is reported as distance 0.
  if (!spheres) return 0.0;
  fcl::CollisionRequestd collision_request(1, true);
  collision_request.gjk_solver_type = fcl::GST_LIBCCD;
  fcl::CollisionResultd collision_result;
  fcl::collide(shape_a, X_a, shape_b, X_b, collision_request, collision_result);
  if (collision_result.numContacts() == 0) return 0.0;
  return -collision_result.getContact(0).penetration_depth;
}

}  // namespace ferry::verify::internal
