#pragma once
// Images as plain bytes, so that callers need no image library: 8-bit RGB, top row first.
#include <array>
#include <cstdint>
#include <filesystem>
#include <vector>

#include "common/atomic_file.h"

namespace ferry::viz {

/// A colour with components in [0, 1] (sRGB, as written to the image) and an opacity `a`.
struct Color {
  double r = 0, g = 0, b = 0, a = 1;
  Color with_alpha(double alpha) const { return {r, g, b, alpha}; }
};

/// An 8-bit RGB image, rows top to bottom, 3 bytes per pixel.
struct Image {
  int width = 0, height = 0;
  std::vector<std::uint8_t> rgb;

  Image() = default;
  Image(int w, int h, const Color& fill = {1, 1, 1});
  /// The pixel in column x and row y (row 0 at the top); aborts when outside the image.
  std::array<std::uint8_t, 3> pixel(int x, int y) const;
};

/// Converts a [0, 1] colour to 8-bit components (rounded, clamped).
std::array<std::uint8_t, 3> to_bytes(const Color& color);

/// Writes a PNG (or JPEG, by the extension `.jpg`) atomically, marked as Ferry's (viz/internal/signature.h).
/// Throws ferry::InputError naming the path when the folder is missing, the extension unknown, the
/// encoder fails, or `replace` does not allow replacing the file there (common/atomic_file.h).
void write_image(const std::filesystem::path& path, const Image& image, Replace replace = Replace::kOnlyFerryOutputs);
/// Reads an image file as RGB. Throws ferry::InputError naming the path when it cannot be decoded.
Image read_image(const std::filesystem::path& path);

}  // namespace ferry::viz
