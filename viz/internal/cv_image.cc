#include "viz/internal/cv_image.h"

#include <opencv2/imgproc.hpp>

#include "common/errors.h"

namespace ferry::viz::internal {

cv::Mat to_bgr(const Image& image) {
  FERRY_CHECK(image.rgb.size() == static_cast<std::size_t>(image.width) * image.height * 3);
  // The const_cast is safe: cvtColor reads the wrapped buffer and writes into a fresh matrix.
  const cv::Mat rgb(image.height, image.width, CV_8UC3, const_cast<std::uint8_t*>(image.rgb.data()));
  cv::Mat bgr;
  cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
  return bgr;
}

Image from_bgr(const cv::Mat& bgr) {
  FERRY_CHECK(bgr.type() == CV_8UC3);
  Image image;
  image.width = bgr.cols;
  image.height = bgr.rows;
  image.rgb.resize(static_cast<std::size_t>(bgr.cols) * bgr.rows * 3);
  cv::Mat rgb(bgr.rows, bgr.cols, CV_8UC3, image.rgb.data());
  cv::cvtColor(bgr, rgb, cv::COLOR_BGR2RGB);
  return image;
}

cv::Scalar to_scalar(const Color& color) {
  const auto bytes = to_bytes(color);
  return cv::Scalar(bytes[2], bytes[1], bytes[0]);
}

}  // namespace ferry::viz::internal
