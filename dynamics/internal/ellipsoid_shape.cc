#include "dynamics/internal/ellipsoid_shape.h"

#include <BulletCollision/BroadphaseCollision/btBroadphaseProxy.h>

namespace ferry::dynamics::internal {

EllipsoidShape::EllipsoidShape(const btVector3& semi_axes) : semi_axes_(semi_axes) {
  m_shapeType = CUSTOM_CONVEX_SHAPE_TYPE;
  setMargin(0);
}

btVector3 EllipsoidShape::localGetSupportingVertexWithoutMargin(const btVector3& v) const {
  // Maximizing vᵀx over xᵀS⁻²x ≤ 1 gives x = S²v / |Sv|.
  const btVector3 sv = semi_axes_ * v;
  const btScalar norm = sv.length();
  if (norm < SIMD_EPSILON) return btVector3(semi_axes_.x(), 0, 0);  // any surface point for v = 0
  return semi_axes_ * sv / norm;
}

void EllipsoidShape::batchedUnitVectorGetSupportingVertexWithoutMargin(const btVector3* vectors,
                                                                       btVector3* support, int count) const {
  for (int k = 0; k < count; ++k) support[k] = localGetSupportingVertexWithoutMargin(vectors[k]);
}

void EllipsoidShape::getAabb(const btTransform& t, btVector3& aabb_min, btVector3& aabb_max) const {
  // The world-frame half extent along axis k of a rotated ellipsoid is |S·(row k of R)|.
  const btMatrix3x3& R = t.getBasis();
  btVector3 half;
  for (int k = 0; k < 3; ++k) half[k] = (semi_axes_ * R[k]).length();
  aabb_min = t.getOrigin() - half;
  aabb_max = t.getOrigin() + half;
}

void EllipsoidShape::calculateLocalInertia(btScalar mass, btVector3& inertia) const {
  const btVector3 s2 = semi_axes_ * semi_axes_;
  inertia = btVector3(s2.y() + s2.z(), s2.x() + s2.z(), s2.x() + s2.y()) * (mass / 5);
}

}  // namespace ferry::dynamics::internal
