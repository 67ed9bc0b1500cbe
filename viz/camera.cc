#include "viz/camera.h"

#include <algorithm>
#include <cmath>
#include <limits>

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

Eigen::Vector3d Camera::project(const Vec3& p_W, int width, int height) const {
  const Eigen::Vector4d p_C = view_matrix() * p_W.homogeneous();
  const Eigen::Vector4d clip = projection_matrix(static_cast<double>(width) / height) * p_C;
  const double depth = -p_C.z();
  if (clip.w() <= 0) return {0, 0, depth};
  const double x_ndc = clip.x() / clip.w(), y_ndc = clip.y() / clip.w();
  return {(x_ndc + 1) / 2 * width, (1 - y_ndc) / 2 * height, depth};
}

Camera Camera::top_down(const geometry::Ball& region, double aspect, double margin) {
  FERRY_CHECK(aspect > 0);
  return top_down_within(region, aspect, 1, {0, 0, aspect, 1}, margin);
}

Camera Camera::top_down_within(const geometry::Ball& region, double width, double height, const PixelRect& within,
                               double margin) {
  FERRY_CHECK(width > 0 && height > 0 && within.width > 0 && within.height > 0 && margin >= 0);
  const double r = region.radius * (1 + margin);
  // The ball must fit both vertically and horizontally in `within`: pixels per metre.
  const double scale = std::min(within.width, within.height) / (2 * r);
  // The ball's centre goes to the centre of `within`: the picture's centre (the target) is that far
  // off it, y flipped (pixels grow downwards, the world's y upwards).
  const double dx = within.x + within.width / 2 - width / 2, dy = within.y + within.height / 2 - height / 2;
  Camera camera;
  camera.projection = Projection::kOrthographic;
  camera.target = region.center + Vec3(-dx / scale, dy / scale, 0);
  camera.eye = camera.target + Vec3(0, 0, 4 * r);
  camera.up = Vec3::UnitY();
  camera.half_height = height / (2 * scale);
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

namespace ferry::viz {

Camera Camera::fit_points(const std::vector<Vec3>& points_W, double aspect, double azimuth, double elevation,
                          double margin) {
  FERRY_CHECK(!points_W.empty() && aspect > 0 && margin >= 0 && margin < 1);
  Vec3 lo = points_W.front(), hi = points_W.front();
  for (const Vec3& p : points_W) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  const Vec3 centre = (lo + hi) / 2;
  const double radius = std::max(0.5 * (hi - lo).norm(), 1e-3);
  Camera camera = perspective(geometry::Ball(centre, radius), aspect, azimuth, elevation, 0);
  // Dolly along the view axis: camera-frame x and y of every point stay fixed and its depth z grows by
  // the move Δ, so a normalized image coordinate u becomes u·z/(z + Δ). The largest of them falls
  // monotonically with Δ: bisect for the Δ that puts it at 1 − margin.
  const Eigen::Matrix4d to_clip = camera.projection_matrix(aspect) * camera.view_matrix();
  std::vector<std::pair<double, double>> extent_depth;  // (max(|u|, |v|), depth z) per point
  double nearest = std::numeric_limits<double>::infinity();
  for (const Vec3& p : points_W) {
    const Eigen::Vector4d clip = to_clip * p.homogeneous();
    extent_depth.emplace_back(std::max(std::abs(clip.x()), std::abs(clip.y())) / clip.w(), clip.w());
    nearest = std::min(nearest, clip.w());
  }
  auto widest = [&](double move) {
    double w = 0;
    for (const auto& [extent, depth] : extent_depth) w = std::max(w, extent * depth / (depth + move));
    return w;
  };
  double closer = -0.9 * nearest, farther = 10 * (camera.eye - centre).norm();
  for (int step = 0; step < 60; ++step) {
    const double move = (closer + farther) / 2;
    (widest(move) > 1 - margin ? closer : farther) = move;
  }
  camera.eye -= farther * camera.forward();
  double near_depth = std::numeric_limits<double>::infinity(), far_depth = 0;
  for (const auto& [extent, depth] : extent_depth) {
    near_depth = std::min(near_depth, depth + farther);
    far_depth = std::max(far_depth, depth + farther);
  }
  camera.near_plane = std::max(0.5 * near_depth, 1e-3);
  camera.far_plane = 2 * far_depth + 1;
  return camera;
}

}  // namespace ferry::viz
