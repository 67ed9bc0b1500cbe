#include "viz_test_support.h"

#include <cstdlib>
#include <filesystem>
#include <set>

namespace ferry::viz::testing {

void save_for_inspection(const Image& image, const std::string& name) {
  const char* folder = std::getenv("FERRY_VIZ_TEST_IMAGES");
  if (folder == nullptr || *folder == 0) return;
  write_image(std::filesystem::path(folder) / (name + ".png"), image);
}

int distinct_colours(const Image& image) {
  std::set<std::uint32_t> colours;
  for (std::size_t i = 0; i < image.rgb.size(); i += 3) {
    colours.insert(std::uint32_t(image.rgb[i]) << 16 | std::uint32_t(image.rgb[i + 1]) << 8 | image.rgb[i + 2]);
  }
  return static_cast<int>(colours.size());
}

}  // namespace ferry::viz::testing

// Under AddressSanitizer, Mesa's EGL/llvmpipe leaks a few bytes per process (docs/dependencies.md), which
// would fail every viz test at exit; leak checking is therefore off in the viz test programs only.
// Without ASan nothing calls this.
extern "C" const char* __asan_default_options() { return "detect_leaks=0"; }
