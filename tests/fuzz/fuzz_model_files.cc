// The model loading path: the first byte chooses the file kind (URDF, OBJ, STL, PLY, glTF, DAE),
// the rest is its content, written into a scratch folder beside a copy of the bundled meshes so that
// relative mesh references resolve. URDFs load as kinematic chains; meshes load and are fitted.
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <unistd.h>

#include "common/errors.h"
#include "geometry/fit.h"
#include "geometry/kinematic_chain.h"
#include "geometry/mesh.h"

namespace fs = std::filesystem;

namespace {
fs::path scratch_folder() {
  static const fs::path folder = [] {
    const fs::path dir = fs::temp_directory_path() / ("ferry_fuzz_models_" + std::to_string(::getpid()));
    fs::create_directories(dir);
    fs::copy(fs::path(FERRY_ASSETS_DIR) / "models" / "meshes", dir / "meshes", fs::copy_options::recursive | fs::copy_options::overwrite_existing);
    return dir;
  }();
  return folder;
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  static const char* const kExtensions[] = {".urdf", ".obj", ".stl", ".ply", ".gltf", ".dae"};
  const std::string extension = kExtensions[data[0] % 6];
  const fs::path file = scratch_folder() / ("input" + extension);
  std::ofstream(file, std::ios::binary).write(reinterpret_cast<const char*>(data + 1), static_cast<std::streamsize>(size - 1));
  try {
    if (extension == ".urdf") {
      ferry::geometry::KinematicChain::load_urdf(file);
    } else {
      const ferry::geometry::TriangleMesh mesh = ferry::geometry::load_mesh(file);
      // One enclosing ellipsoid: the K-part covering multiplies the work by the number of cuts tried,
      // which under ASan and coverage instrumentation exceeds the 1 s budget per input on meshes of a
      // few dozen vertices; the single fit exercises hull, Khachiyan and the exact rescaling.
      ferry::geometry::FitOptions options;
      ferry::geometry::fit_mesh(mesh, options, file.string());
    }
  } catch (const ferry::InputError&) {
  }
  return 0;
}
