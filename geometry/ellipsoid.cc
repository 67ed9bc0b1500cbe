#include "geometry/ellipsoid.h"

#include <cmath>
#include <sstream>

#include "common/errors.h"

namespace ferry::geometry {
namespace {
std::string vec_text(const Vec3& v) {
  std::ostringstream out;
  out.precision(17);
  out << "[" << v.x() << ", " << v.y() << ", " << v.z() << "]";
  return out.str();
}
}  // namespace

Ellipsoid::Ellipsoid(const Vec3& center, const Mat3& rotation, const Vec3& semi_axes)
    : center_(center), rotation_(rotation), semi_axes_(semi_axes) {
  // Messages are built only on failure: ellipsoids are constructed on hot paths (posing bodies).
  if (!center.allFinite()) throw InputError("ellipsoid centre must be finite (got " + vec_text(center) + ")");
  if (!(semi_axes.array() > 0).all() || !semi_axes.allFinite())
    throw InputError("ellipsoid semi-axes must be finite and > 0 (got " + vec_text(semi_axes) + ")");
  // Orthonormality to 1e-9 allows rotations that went through a few float conversions.
  const double orthonormality_error = (rotation.transpose() * rotation - Mat3::Identity()).cwiseAbs().maxCoeff();
  if (!(rotation.allFinite() && orthonormality_error < 1e-9 && rotation.determinant() > 0))
    throw InputError("ellipsoid rotation must be a proper rotation matrix (orthonormality error " +
                     full_precision(orthonormality_error) + ", determinant " + full_precision(rotation.determinant()) + ")");
}

Ellipsoid Ellipsoid::sphere(const Vec3& center, double radius) {
  return Ellipsoid(center, Mat3::Identity(), Vec3::Constant(radius));
}

bool Ellipsoid::is_sphere() const {
  return (semi_axes_.maxCoeff() - semi_axes_.minCoeff()) <= 1e-12 * semi_axes_.maxCoeff();
}

Mat3 Ellipsoid::shape_matrix() const {
  return rotation_ * semi_axes_.cwiseAbs2().asDiagonal() * rotation_.transpose();
}

Mat3 Ellipsoid::inverse_shape_matrix() const {
  return rotation_ * semi_axes_.cwiseAbs2().cwiseInverse().asDiagonal() * rotation_.transpose();
}

double Ellipsoid::level(const Vec3& x) const {
  const Vec3 u = rotation_.transpose() * (x - center_);
  return u.cwiseQuotient(semi_axes_).squaredNorm() - 1.0;
}

double Ellipsoid::volume() const { return 4.0 / 3.0 * M_PI * semi_axes_.prod(); }

Ellipsoid Ellipsoid::transformed(const Pose& X_WF) const {
  return Ellipsoid(X_WF * center_, X_WF.linear() * rotation_, semi_axes_);
}

Ball::Ball(const Vec3& c, double r) : center(c), radius(r) {
  if (!c.allFinite()) throw InputError("ball centre must be finite (got " + vec_text(c) + ")");
  if (!(std::isfinite(r) && r > 0)) throw InputError("ball radius must be finite and > 0 (got " + full_precision(r) + ")");
}

}  // namespace ferry::geometry
