#pragma once
// Cameras for the renderer: a pinhole (perspective) or an orthographic view, with presets that fit
// a ball (the workspace) into the picture.
#include <Eigen/Core>
#include <vector>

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
  /// Where a world point lands in a width × height image (pixels; x to the right, y down, (0, 0) the
  /// top-left corner of the top-left pixel), and its depth in front of the camera (m along the view
  /// direction; negative behind it, and then x, y are 0).
  Eigen::Vector3d project(const geometry::Vec3& p_W, int width, int height) const;
  /// Unit vector from the eye towards the target.
  geometry::Vec3 forward() const { return (target - eye).normalized(); }
  /// Unit vector towards the light used for shading: from the camera, tilted halfway towards +z so
  /// that the ground of an oblique view stays bright; exactly +z for a camera looking straight down.
  geometry::Vec3 light_direction() const { return (geometry::Vec3::UnitZ() - forward()).normalized(); }

  /// Orthographic view straight down the −z axis onto `region` (x to the right, y up), with the whole
  /// ball plus `margin` (a fraction of its radius) visible at the given aspect ratio.
  static Camera top_down(const geometry::Ball& region, double aspect, double margin = 0.08);
  /// A part of a picture in pixels (x to the right, y down from the top-left corner).
  struct PixelRect {
    double x = 0, y = 0, width = 0, height = 0;
  };
  /// The same view for a `width` × `height` picture with the ball (plus `margin`) fitted into and
  /// centred in the part `within`, which leaves the rest of the picture free (for a title or legend).
  static Camera top_down_within(const geometry::Ball& region, double width, double height, const PixelRect& within,
                                double margin = 0.08);
  /// Perspective view of `region` from the direction given by `azimuth` (rad, from +x towards +y) and
  /// `elevation` (rad above the x–y plane), at the distance where the ball just fits, plus `margin`.
  static Camera perspective(const geometry::Ball& region, double aspect, double azimuth = -1.9,
                            double elevation = 0.75, double margin = 0.05);
  /// Perspective view from the same direction, aimed at the centre of `points_W` and moved as close
  /// as possible with every point inside the picture and `margin` (a fraction of the half-size) free
  /// at the tightest side. Needs at least one point.
  static Camera fit_points(const std::vector<geometry::Vec3>& points_W, double aspect, double azimuth = -1.9,
                           double elevation = 0.75, double margin = 0.06);
};

}  // namespace ferry::viz
