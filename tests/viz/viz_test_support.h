#pragma once
// Shared by the viz tests: a renderer that skips the test (not fails) when EGL cannot start, and a
// colour comparison with a stated tolerance.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <memory>
#include <string>

#include "viz/image.h"
#include "viz/renderer.h"

namespace ferry::viz::testing {

/// Creates a renderer; on RenderUnavailable the calling test is skipped with EGL's reason.
#define FERRY_MAKE_RENDERER_OR_SKIP(name, ...)                                           \
  std::unique_ptr<::ferry::viz::Renderer> name;                                         \
  try {                                                                                 \
    name = std::make_unique<::ferry::viz::Renderer>(__VA_ARGS__);                       \
  } catch (const ::ferry::viz::RenderUnavailable& error) {                              \
    GTEST_SKIP() << "headless EGL rendering cannot start on this machine: " << error.what(); \
  }

/// Tolerance of colour_distance: 8-bit rounding (±0.5 level) on each side and area averaging of
/// 2×2 supersamples that all see the same surface; 3 levels covers both with margin. Anything
/// systematic (wrong shading, wrong blend) is tens of levels off.
constexpr int kColourTolerance = 3;

/// Largest per-channel difference between a pixel and an expected colour (0–255 levels).
inline int colour_distance(const std::array<std::uint8_t, 3>& pixel, const Color& expected) {
  const auto want = to_bytes(expected);
  int worst = 0;
  for (int c = 0; c < 3; ++c) worst = std::max(worst, std::abs(int(pixel[c]) - int(want[c])));
  return worst;
}

inline std::string describe(const std::array<std::uint8_t, 3>& pixel) {
  return "(" + std::to_string(pixel[0]) + ", " + std::to_string(pixel[1]) + ", " + std::to_string(pixel[2]) + ")";
}

/// Saves `image` as <name>.png in the folder named by the environment variable FERRY_VIZ_TEST_IMAGES,
/// when it is set, so that a person can look at what a test checked. Does nothing otherwise.
void save_for_inspection(const Image& image, const std::string& name);

/// Number of distinct RGB values in the image (a blank image has one).
int distinct_colours(const Image& image);

}  // namespace ferry::viz::testing
