#pragma once
// Seeded generators of test ellipsoids and query points for the point and region query tests: general
// shapes plus the hard families (needles of aspect ratio 100, flat discs, nearly round, exact spheres)
// and points near the centre, near the surface, near the axes and far away.
#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "geometry/ellipsoid.h"
#include "geometry/random_rotation.h"

namespace ferry::geometry::testing {

/// The surface point with spherical parameters (polar θ ∈ [0, π], azimuth φ ∈ [0, 2π)), world frame.
inline Vec3 surface_point(const Ellipsoid& e, double theta, double phi) {
  const Vec3 direction(std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), std::cos(theta));
  return e.center() + e.rotation() * e.semi_axes().cwiseProduct(direction);
}

/// A uniformly random unit vector.
inline Vec3 random_direction(std::mt19937_64& rng) {
  std::normal_distribution<double> gaussian(0.0, 1.0);
  Vec3 v;
  do {
    v = Vec3(gaussian(rng), gaussian(rng), gaussian(rng));
  } while (v.squaredNorm() < 1e-12);
  return v.normalized();
}

/// `count` surface points: images of uniformly random unit vectors under the ellipsoid's affine map.
inline std::vector<Vec3> random_surface_points(const Ellipsoid& e, int count, std::mt19937_64& rng) {
  std::vector<Vec3> points;
  points.reserve(count);
  for (int k = 0; k < count; ++k) {
    points.push_back(e.center() + e.rotation() * e.semi_axes().cwiseProduct(random_direction(rng)));
  }
  return points;
}

/// Semi-axes from one of the families, in shuffled order, scaled by a random length in [0.05, 5] m.
inline Vec3 random_semi_axes(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  Vec3 a;
  switch (std::uniform_int_distribution<int>(0, 5)(rng)) {
    case 0: a = Vec3(1.0, 0.01, 0.01); break;                          // needle, ratio 100
    case 1: a = Vec3(1.0, 1.0, 0.01); break;                           // flat disc, ratio 100
    case 2: a = Vec3(1.0, 0.5 + 0.5 * unit(rng), 0.01); break;         // flat, three distinct axes
    case 3: a = Vec3(1.0, 1.0 + 1e-9 * unit(rng), 1.0 - 1e-9 * unit(rng)); break;  // nearly round
    case 4: a = Vec3::Ones(); break;                                    // exact sphere
    default: a = Vec3(0.1 + unit(rng), 0.1 + unit(rng), 0.1 + unit(rng)); break;  // general
  }
  std::vector<double> axes{a.x(), a.y(), a.z()};
  std::shuffle(axes.begin(), axes.end(), rng);
  const double scale = 0.05 * std::pow(100.0, unit(rng));
  return scale * Vec3(axes[0], axes[1], axes[2]);
}

inline Ellipsoid random_ellipsoid(std::mt19937_64& rng, double centre_half_extent = 3.0) {
  std::uniform_real_distribution<double> coordinate(-centre_half_extent, centre_half_extent);
  return Ellipsoid(Vec3(coordinate(rng), coordinate(rng), coordinate(rng)), uniform_random_rotation(rng),
                   random_semi_axes(rng));
}

/// A query point in one of the hard regimes relative to `e`.
inline Vec3 random_query_point(const Ellipsoid& e, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const Vec3& a = e.semi_axes();
  const Vec3 direction = random_direction(rng);
  Vec3 u;  // local coordinates
  switch (std::uniform_int_distribution<int>(0, 6)(rng)) {
    case 0: u = 1e-6 * a.minCoeff() * direction; break;                            // near the centre
    case 1: u = a.cwiseProduct(direction) * (1.0 + (unit(rng) - 0.5) * 1e-6); break;  // near the surface
    case 2: u = a.cwiseProduct(direction) * unit(rng); break;                      // inside
    case 3: u = a.cwiseProduct(direction) * (1.0 + 4.0 * unit(rng)); break;        // outside, close
    case 4: u = a.maxCoeff() * (2.0 + 1000.0 * unit(rng)) * direction; break;       // far
    case 5: {                                                                      // on or near an axis
      const int axis = std::uniform_int_distribution<int>(0, 2)(rng);
      u = 1e-9 * a.minCoeff() * direction;
      u[axis] = a[axis] * 3.0 * (unit(rng) - 0.5) * 2.0;
      break;
    }
    default: {  // exactly in a principal plane, the degenerate farthest-point case for the minor axes
      u = a.cwiseProduct(direction) * (0.2 + 2.0 * unit(rng));
      u[std::uniform_int_distribution<int>(0, 2)(rng)] = 0.0;
      break;
    }
  }
  return e.center() + e.rotation() * u;
}

/// A length scale of the query: used to make absolute rounding tolerances relative.
inline double query_scale(const Ellipsoid& e, const Vec3& p) {
  return e.center().norm() + e.max_semi_axis() + (p - e.center()).norm();
}

}  // namespace ferry::geometry::testing
