#include "viz/image.h"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <vector>

#include "common/atomic_file.h"
#include "common/errors.h"
#include "viz/internal/cv_image.h"
#include "viz/internal/signature.h"

namespace ferry::viz {

Image::Image(int w, int h, const Color& fill) : width(w), height(h), rgb(static_cast<std::size_t>(w) * h * 3) {
  FERRY_CHECK(w >= 0 && h >= 0);
  const auto bytes = to_bytes(fill);
  for (std::size_t i = 0; i < rgb.size(); i += 3) std::copy(bytes.begin(), bytes.end(), rgb.begin() + i);
}

std::array<std::uint8_t, 3> Image::pixel(int x, int y) const {
  FERRY_CHECK(x >= 0 && x < width && y >= 0 && y < height);
  const std::size_t i = (static_cast<std::size_t>(y) * width + x) * 3;
  return {rgb[i], rgb[i + 1], rgb[i + 2]};
}

std::array<std::uint8_t, 3> to_bytes(const Color& color) {
  auto byte = [](double v) { return static_cast<std::uint8_t>(std::lround(std::clamp(v, 0.0, 1.0) * 255.0)); };
  return {byte(color.r), byte(color.g), byte(color.b)};
}

void write_image(const std::filesystem::path& path, const Image& image, Replace replace) {
  std::string extension = path.extension().string();
  std::transform(extension.begin(), extension.end(), extension.begin(), ::tolower);
  require_input(extension == ".png" || extension == ".jpg" || extension == ".jpeg",
                path.string() + ": image output must end in .png or .jpg (got '" + extension + "')");
  require_input(image.width > 0 && image.height > 0, path.string() + ": refusing to write an empty image");
  require_output_path(path, replace);  // before the encoding work
  const cv::Mat bgr = internal::to_bgr(image);
  std::vector<uchar> encoded;
  bool ok = false;
  try {
    ok = cv::imencode(extension, bgr, encoded);
  } catch (const cv::Exception& error) {
    throw InputError(path.string() + ": image encoder failed (" + error.what() + ")");
  }
  require_input(ok, path.string() + ": image encoder failed");
  const std::string format = extension == ".png" ? "png" : "jpg";
  write_file_atomically(path, internal::with_ferry_signature(std::string(encoded.begin(), encoded.end()), format), replace);
}

Image read_image(const std::filesystem::path& path) {
  const cv::Mat bgr = cv::imread(path.string(), cv::IMREAD_COLOR);
  require_input(!bgr.empty(), path.string() + ": cannot read as an image");
  return internal::from_bgr(bgr);
}

}  // namespace ferry::viz
