#pragma once
// An exact solid ellipsoid as a Bullet convex shape. Bullet's btMultiSphereShape with non-uniform
// scaling only approximates one: its support point in direction v is S·v̂ (a surface point, but not
// the extreme one), so GJK under-reports penetration. Here the support map is the exact
// s(v) = S² v / |S v|, S = diag(a, b, c), in the ellipsoid's principal frame.
#include <BulletCollision/CollisionShapes/btConvexInternalShape.h>

namespace ferry::dynamics::internal {

class EllipsoidShape : public btConvexInternalShape {
 public:
  /// Semi-axes (m) along the local x, y, z axes. Margin 0: the shape is the ellipsoid itself.
  explicit EllipsoidShape(const btVector3& semi_axes);

  btVector3 localGetSupportingVertexWithoutMargin(const btVector3& v) const override;
  void batchedUnitVectorGetSupportingVertexWithoutMargin(const btVector3* vectors, btVector3* support,
                                                         int count) const override;
  void getAabb(const btTransform& t, btVector3& aabb_min, btVector3& aabb_max) const override;
  void calculateLocalInertia(btScalar mass, btVector3& inertia) const override;
  const char* getName() const override { return "FerryEllipsoid"; }

 private:
  btVector3 semi_axes_;
};

}  // namespace ferry::dynamics::internal
