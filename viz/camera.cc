#include "viz/camera.h"

#include <algorithm>
#include <cmath>

#include "common/errors.h"

namespace ferry::viz {
using geometry::Vec3;

Eigen::Matrix4d Camera::view_matrix() const {
  const Vec3 f = forward();
  const Vec3 s = f.cross(up).normalized();
  const Vec3 u = s.cross(f);
  Eigen::Matrix4d view = Eigen::Matrix4d::Identity();
  view.block<1, 3>(0, 0) = s.transpose();
  view.block<1, 3>(1, 0) = u.transpose();
  view.block<1, 3>(2, 0) = -f.transpose();
  view(0, 3) = -s.dot(eye);
  view(1, 3) = -u.dot(eye);
  view(2, 3) = f.dot(eye);
  return view;
}

Eigen::Matrix4d Camera::projection_matrix(double aspect) const {
  const double n = near_plane, f = far_plane;
  Eigen::Matrix4d p = Eigen::Matrix4d::Zero();
  if (projection == Projection::kOrthographic) {
    const double top = half_height, right = half_height * aspect;
    p(0, 0) = 1 / right;
    p(1, 1) = 1 / top;
    p(2, 2) = -2 / (f - n);
    p(2, 3) = -(f + n) / (f - n);
    p(3, 3) = 1;
  } else {
    const double focal = 1 / std::tan(fov_y / 2);
    p(0, 0) = focal / aspect;
    p(1, 1) = focal;
    p(2, 2) = -(f + n) / (f - n);
    p(2, 3) = -2 * f * n / (f - n);
    p(3, 2) = -1;
  }
  return p;
}

Camera Camera::top_down(const geometry::Ball& region, double aspect, double margin) {
  FERRY_CHECK(aspect > 0 && margin >= 0);
  const double r = region.radius * (1 + margin);
  Camera camera;
  camera.projection = Projection::kOrthographic;
  camera.target = region.center;
  camera.eye = region.center + Vec3(0, 0, 4 * r);
  camera.up = Vec3::UnitY();
  // The ball must fit both vertically and horizontally.
  camera.half_height = aspect >= 1 ? r : r / aspect;
  camera.near_plane = r;
  camera.far_plane = 7 * r;
  return camera;
}

Camera Camera::perspective(const geometry::Ball& region, double aspect, double azimuth, double elevation,
                           double margin) {
  FERRY_CHECK(aspect > 0 && margin >= 0);
  Camera camera;
  camera.projection = Projection::kPerspective;
  camera.fov_y = 0.6;
  const double fov_x = 2 * std::atan(std::tan(camera.fov_y / 2) * aspect);
  const double half_angle = std::min(camera.fov_y, fov_x) / 2;
  const double r = region.radius * (1 + margin);
  // A ball of radius r fills a cone of half-angle θ seen from distance r / sin θ.
  const double distance = r / std::sin(half_angle);
  const Vec3 direction(std::cos(elevation) * std::cos(azimuth), std::cos(elevation) * std::sin(azimuth),
                       std::sin(elevation));
  camera.target = region.center;
  camera.eye = region.center + distance * direction;
  camera.up = Vec3::UnitZ();
  camera.near_plane = std::max(distance - 2 * r, 0.01 * distance);
  camera.far_plane = distance + 2 * r;
  return camera;
}

}  // namespace ferry::viz
