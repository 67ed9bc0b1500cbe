#include "geometry/random_rotation.h"

namespace ferry::geometry {

Mat3 uniform_random_rotation(std::mt19937_64& rng) {
  // The unit quaternions are the 3-sphere and a normalized isotropic Gaussian is uniform on it; the
  // double cover q ↦ R(q) maps the uniform measure to the Haar measure of SO(3) (Shoemake 1992).
  std::normal_distribution<double> gaussian(0.0, 1.0);
  Eigen::Quaterniond q;
  do {
    q = Eigen::Quaterniond(gaussian(rng), gaussian(rng), gaussian(rng), gaussian(rng));
  } while (q.squaredNorm() < 1e-12);
  return q.normalized().toRotationMatrix();
}

Pose uniform_random_pose(std::mt19937_64& rng, double half_extent) {
  std::uniform_real_distribution<double> coordinate(-half_extent, half_extent);
  Pose pose = Pose::Identity();
  pose.linear() = uniform_random_rotation(rng);
  pose.translation() = Vec3(coordinate(rng), coordinate(rng), coordinate(rng));
  return pose;
}

}  // namespace ferry::geometry
