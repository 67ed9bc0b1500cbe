#pragma once
// Seeded random rigid motions for tests and benchmarks: rotations uniform on SO(3) (the convention of
// the project: never uniform Euler angles, which crowd near the poles).
#include <random>

#include "geometry/ellipsoid.h"

namespace ferry::geometry {

/// A rotation drawn uniformly (Haar measure) on SO(3): a normalized 4-D Gaussian as unit quaternion.
Mat3 uniform_random_rotation(std::mt19937_64& rng);

/// A rigid motion with a uniform rotation and a translation uniform in the cube [−half_extent, half_extent]³
/// (in m).
Pose uniform_random_pose(std::mt19937_64& rng, double half_extent);

}  // namespace ferry::geometry
