#pragma once
// Solid ellipsoids and balls, the collision primitives of the paper (Sec. 3: every rigid body is a
// union of ellipsoids; regions and the workspace are balls).
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <string>
#include <vector>

namespace ferry::geometry {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;
using Pose = Eigen::Isometry3d;

/// The solid ellipsoid {x : |D⁻¹ Rᵀ (x − c)| ≤ 1}, D = diag(semi_axes), R's columns the principal
/// axes. Note the paper's eq. (2) omits the squares: the quadratic form is (x−c)ᵀ R D⁻² Rᵀ (x−c).
class Ellipsoid {
 public:
  /// Throws ferry::InputError if a semi-axis is not finite and > 0, or if `rotation` is not a proper
  /// rotation (orthonormal to 1e-9, determinant +1).
  Ellipsoid(const Vec3& center, const Mat3& rotation, const Vec3& semi_axes);
  /// A sphere of the given radius (in m).
  static Ellipsoid sphere(const Vec3& center, double radius);

  /// Centre (in m).
  const Vec3& center() const { return center_; }
  /// Principal axes as columns.
  const Mat3& rotation() const { return rotation_; }
  /// Semi-axis lengths along the principal axes (in m).
  const Vec3& semi_axes() const { return semi_axes_; }
  double max_semi_axis() const { return semi_axes_.maxCoeff(); }
  double min_semi_axis() const { return semi_axes_.minCoeff(); }
  /// True when all semi-axes are equal to 1e-12 relative.
  bool is_sphere() const;

  /// P = R D² Rᵀ, so that the solid is {x : (x−c)ᵀ P⁻¹ (x−c) ≤ 1} (in m²).
  Mat3 shape_matrix() const;
  /// P⁻¹ = R D⁻² Rᵀ (in 1/m²).
  Mat3 inverse_shape_matrix() const;
  /// (x−c)ᵀ P⁻¹ (x−c) − 1: negative inside, zero on the surface, positive outside (dimensionless).
  double level(const Vec3& x) const;
  /// Volume (in m³).
  double volume() const;

  /// This ellipsoid, given in frame F, expressed in frame W: X_WF · E.
  Ellipsoid transformed(const Pose& X_WF) const;

 private:
  Vec3 center_;
  Mat3 rotation_;
  Vec3 semi_axes_;
};

/// The closed ball B(center, radius): regions of interest and the workspace (Sec. 3).
struct Ball {
  Vec3 center = Vec3::Zero();  ///< in m
  double radius = 1.0;         ///< in m
  /// Throws ferry::InputError unless the centre is finite and the radius finite and > 0.
  Ball(const Vec3& c, double r);
  Ball() = default;
};

}  // namespace ferry::geometry
