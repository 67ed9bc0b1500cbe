#pragma once
// Conversions between viz::Image (RGB) and OpenCV matrices (BGR), for viz's .cc files only.
#include <opencv2/core.hpp>

#include "viz/image.h"

namespace ferry::viz::internal {

cv::Mat to_bgr(const Image& image);
Image from_bgr(const cv::Mat& bgr);
/// A colour as an OpenCV BGR scalar in 0–255.
cv::Scalar to_scalar(const Color& color);

}  // namespace ferry::viz::internal
