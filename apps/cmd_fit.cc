// `ferry fit MESH [--ellipsoids K] [-o out.yaml]`: cover a mesh by K enclosing ellipsoids (geometry/fit.h)
// and report each ellipsoid, the over-approximation factor and the worst vertex excess.
#include <CLI/CLI.hpp>

#include <iostream>
#include <sstream>

#include "apps/command_registry.h"
#include "common/atomic_file.h"
#include "common/errors.h"
#include "common/output_ownership.h"
#include "geometry/fit.h"
#include "geometry/mesh.h"

namespace ferry::app {
namespace {

using geometry::Ellipsoid;
using geometry::Vec3;

std::string number(double value) { return full_precision(value); }

std::string list(std::initializer_list<double> values) {
  std::string out = "[";
  for (double v : values) out += (out.size() > 1 ? ", " : "") + number(v);
  return out + "]";
}

// Unit quaternion of the rotation with w ≥ 0 (the two signs are the same rotation).
Eigen::Quaterniond canonical_quaternion(const geometry::Mat3& rotation) {
  Eigen::Quaterniond q(rotation);
  q.normalize();
  if (q.w() < 0) q.coeffs() = -q.coeffs();
  return q;
}

// The same ellipsoid as a URDF extension element (roll-pitch-yaw: R = Rz(yaw) Ry(pitch) Rx(roll)).
std::string urdf_element(const Ellipsoid& e) {
  const Vec3 ypr = e.rotation().eulerAngles(2, 1, 0);
  std::ostringstream out;
  out.precision(9);
  out << "<ferry_ellipsoid xyz=\"" << e.center().x() << " " << e.center().y() << " " << e.center().z() << "\" rpy=\""
      << ypr[2] << " " << ypr[1] << " " << ypr[0] << "\" radii=\"" << e.semi_axes().x() << " " << e.semi_axes().y()
      << " " << e.semi_axes().z() << "\"/>";
  return out.str();
}

std::string volume_method(const geometry::MeshFit& fit, const geometry::FitOptions& options) {
  if (fit.union_volume_exact) return "exact";
  return "monte_carlo (seed " + std::to_string(options.seed) + ", " + std::to_string(options.volume_samples) +
         " samples per ellipsoid, standard error " + number(fit.union_volume_standard_error) + " m^3)";
}

void print_report(const std::string& mesh_file, const geometry::MeshFit& fit, const geometry::FitOptions& options) {
  std::cout << mesh_file << ": " << fit.ellipsoids.size() << " ellipsoid(s)";
  if (static_cast<int>(fit.ellipsoids.size()) < fit.requested) {
    std::cout << " (" << fit.requested << " requested; no further cut reduced the union volume)";
  }
  std::cout << "\n";
  for (std::size_t k = 0; k < fit.ellipsoids.size(); ++k) {
    const geometry::FittedEllipsoid& f = fit.ellipsoids[k];
    const Eigen::Quaterniond q = canonical_quaternion(f.ellipsoid.rotation());
    const Vec3& c = f.ellipsoid.center();
    const Vec3& a = f.ellipsoid.semi_axes();
    std::cout << "  [" << k << "] centre " << list({c.x(), c.y(), c.z()}) << " m\n"
              << "      semi-axes " << list({a.x(), a.y(), a.z()}) << " m\n"
              << "      rotation (quaternion w x y z) " << list({q.w(), q.x(), q.y(), q.z()}) << "\n"
              << "      volume " << number(f.volume) << " m^3, " << f.num_points << " points, worst excess "
              << number(f.worst_excess) << "\n"
              << "      urdf " << urdf_element(f.ellipsoid) << "\n";
  }
  std::cout << "  mesh volume          " << number(fit.mesh_volume) << " m^3 (divergence theorem)\n"
            << "  union volume         " << number(fit.union_volume) << " m^3 (" << volume_method(fit, options) << ")\n"
            << "  over-approximation   " << number(fit.over_approximation) << " (union volume / mesh volume)\n"
            << "  worst vertex excess  " << number(fit.worst_vertex_excess)
            << " (max over vertices of the smallest ellipsoid level; <= 0: all enclosed)\n";
}

std::string yaml_report(const std::string& mesh_file, const geometry::MeshFit& fit,
                        const geometry::FitOptions& options) {
  std::ostringstream out;
  out << "# " << kWrittenByFerry << " (ferry fit): enclosing ellipsoids of a mesh (lengths in m, volumes in m^3)\n"
      << "mesh: \"" << mesh_file << "\"\n"
      << "requested_ellipsoids: " << fit.requested << "\n"
      << "ellipsoids:\n";
  for (const geometry::FittedEllipsoid& f : fit.ellipsoids) {
    const Eigen::Quaterniond q = canonical_quaternion(f.ellipsoid.rotation());
    const Vec3& c = f.ellipsoid.center();
    const Vec3& a = f.ellipsoid.semi_axes();
    out << "  - center: " << list({c.x(), c.y(), c.z()}) << "\n"
        << "    semi_axes: " << list({a.x(), a.y(), a.z()}) << "\n"
        << "    rotation_wxyz: " << list({q.w(), q.x(), q.y(), q.z()}) << "\n"
        << "    volume: " << number(f.volume) << "\n"
        << "    points: " << f.num_points << "\n"
        << "    worst_excess: " << number(f.worst_excess) << "\n";
  }
  out << "mesh_volume: " << number(fit.mesh_volume) << "\n"
      << "union_volume: " << number(fit.union_volume) << "\n"
      << "union_volume_method: " << (fit.union_volume_exact ? "exact" : "monte_carlo") << "\n";
  if (!fit.union_volume_exact) {
    out << "union_volume_standard_error: " << number(fit.union_volume_standard_error) << "\n"
        << "monte_carlo_seed: " << options.seed << "\n"
        << "monte_carlo_samples_per_ellipsoid: " << options.volume_samples << "\n";
  }
  out << "over_approximation: " << number(fit.over_approximation) << "\n"
      << "worst_vertex_excess: " << number(fit.worst_vertex_excess) << "\n";
  return out.str();
}

const CommandRegistration registration{
    "fit", "Cover a mesh (OBJ, STL, PLY, glTF, DAE) by K minimum-volume enclosing ellipsoids", 40,
    [](CLI::App& command) -> std::function<int()> {
      struct Arguments {
        std::string mesh, output;
        std::vector<double> scale{1.0, 1.0, 1.0};
        geometry::FitOptions options;
      };
      auto args = std::make_shared<Arguments>();
      command.add_option("MESH", args->mesh, "Mesh file (any format assimp reads: OBJ, STL, PLY, glTF, DAE, ...)")
          ->required();
      command.add_option("-k,--ellipsoids", args->options.ellipsoids,
                         "Number K of ellipsoids, 1 to " + std::to_string(geometry::kMaxFitEllipsoids) +
                             " (default 1: the minimum-volume enclosing ellipsoid)")
          ->check(CLI::Range(1, geometry::kMaxFitEllipsoids));
      command.add_option("-o,--output", args->output, "Write the result as YAML to this file (atomically)");
      command.add_option("--scale", args->scale, "Scale factors x y z applied to the mesh (as URDF <mesh scale>)")
          ->expected(3);
      command.add_option("--seed", args->options.seed, "Seed of the Monte Carlo union volume (K > 1)");
      command.add_option("--samples", args->options.volume_samples,
                         "Monte Carlo samples per ellipsoid for the union volume, 100 to " +
                             std::to_string(geometry::kMaxVolumeSamples) + " (default 20000)")
          ->check(CLI::Range(100, geometry::kMaxVolumeSamples));
      command.footer(
          "Every vertex of the mesh lies in the union. With K > 1 the mesh is cut recursively (each cut\n"
          "through a part's centroid across a principal axis, keeping the cut that shrinks the union most);\n"
          "when no cut helps, fewer than K ellipsoids are returned, so more never gives a worse factor.\n"
          "Each ellipsoid is also printed as a <ferry_ellipsoid> element for a URDF <link>.\n"
          "Exit code 0 on success, 1 if a vertex were left outside, 2 on a bad mesh or bad arguments.");
      return [args]() {
        const geometry::TriangleMesh mesh =
            geometry::load_mesh(args->mesh, Vec3(args->scale[0], args->scale[1], args->scale[2]));
        const geometry::MeshFit fit = geometry::fit_mesh(mesh, args->options, args->mesh);
        print_report(args->mesh, fit, args->options);
        if (!args->output.empty()) {
          write_file_atomically(args->output, yaml_report(args->mesh, fit, args->options));
          std::cout << "  wrote " << args->output << "\n";
        }
        return fit.worst_vertex_excess <= 0 ? kSuccess : kCheckFailed;
      };
    }};

}  // namespace
}  // namespace ferry::app
