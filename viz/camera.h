#pragma once
// Cameras for the renderer: a pinhole (perspective) or an orthographic view, with presets that fit
// a ball (the workspace) into the picture.
#include <Eigen/Core>

#include "geometry/ellipsoid.h"

namespace ferry::viz {

struct Camera {
  enum class Projection { kPerspective, kOrthographic };
  Projection projection = Projection::kPerspective;
  geometry::Vec3 eye = geometry::Vec3(0, -10, 10);  ///< camera position in the world (m)
  geometry::Vec3 target = geometry::Vec3::Zero();   ///< point looked at (m)
  geometry::Vec3 up = geometry::Vec3::UnitZ();      ///< world direction shown upwards
  double fov_y = 0.6;         ///< vertical field of view (rad), perspective only
  double half_height = 10;    ///< half the visible height at the target (m), orthographic only
  double near_plane = 0.1;    ///< m
  double far_plane = 100;     ///< m

  /// World → camera (OpenGL convention: the camera looks down its −z axis).
  Eigen::Matrix4d view_matrix() const;
  /// Camera → clip coordinates for an image of the given width/height ratio.
  Eigen::Matrix4d projection_matrix(double aspect) const;
  /// Unit vector from the eye towards the target.
  geometry::Vec3 forward() const { return (target - eye).normalized(); }

  /// Orthographic view straight down the −z axis onto `region` (x to the right, y up), with the whole
  /// ball plus `margin` (a fraction of its radius) visible at the given aspect ratio.
  static Camera top_down(const geometry::Ball& region, double aspect, double margin = 0.08);
  /// Perspective view of `region` from the direction given by `azimuth` (rad, from +x towards +y) and
  /// `elevation` (rad above the x–y plane), at the distance where the ball just fits, plus `margin`.
  static Camera perspective(const geometry::Ball& region, double aspect, double azimuth = -1.9,
                            double elevation = 0.75, double margin = 0.05);
};

}  // namespace ferry::viz
