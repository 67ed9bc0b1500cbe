#include "campaign/plot.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include <opencv2/imgproc.hpp>

#include "viz/image.h"

namespace ferry::campaign {

namespace {

constexpr int kWidth = 800, kHeight = 500;
const cv::Rect kFrame(90, 50, 680, 370);  // the plotting area
const cv::Scalar kInk(40, 40, 40), kGrid(225, 225, 225), kBlue(180, 110, 30), kBar(200, 150, 90);

struct Range {
  double low = 0, high = 1;
};

Range range_of(const std::vector<double>& values, bool from_zero) {
  double low = std::numeric_limits<double>::infinity(), high = -low;
  for (double v : values)
    if (std::isfinite(v)) low = std::min(low, v), high = std::max(high, v);
  if (!std::isfinite(low)) return {0, 1};
  if (from_zero) low = std::min(low, 0.0);
  if (high - low < 1e-12) high = low + 1;
  const double pad = 0.05 * (high - low);
  return {from_zero && low == 0 ? 0 : low - pad, high + pad};
}

// Ticks at 1, 2 or 5 times a power of ten, about five over the range.
std::vector<double> ticks(const Range& r) {
  const double raw = (r.high - r.low) / 5, magnitude = std::pow(10.0, std::floor(std::log10(raw)));
  double step = magnitude;
  for (double f : {1.0, 2.0, 5.0, 10.0})
    if ((step = f * magnitude) >= raw) break;
  std::vector<double> result;
  for (double v = std::ceil(r.low / step) * step; v <= r.high + 1e-9 * step; v += step) result.push_back(std::abs(v) < 1e-9 * step ? 0 : v);
  return result;
}

std::string number_text(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%g", v);
  return buffer;
}

void text(cv::Mat& image, const std::string& s, cv::Point at, double scale, bool centred = false) {
  int baseline = 0;
  const cv::Size size = cv::getTextSize(s, cv::FONT_HERSHEY_SIMPLEX, scale, 1, &baseline);
  if (centred) at.x -= size.width / 2;
  cv::putText(image, s, at, cv::FONT_HERSHEY_SIMPLEX, scale, kInk, 1, cv::LINE_AA);
}

struct Axes {
  Range x, y;
  cv::Point at(double vx, double vy) const {
    return {kFrame.x + static_cast<int>(std::lround((vx - x.low) / (x.high - x.low) * kFrame.width)),
            kFrame.y + kFrame.height - static_cast<int>(std::lround((vy - y.low) / (y.high - y.low) * kFrame.height))};
  }
};

cv::Mat frame(const Axes& axes, const std::string& title, const std::string& x_label, const std::string& y_label) {
  cv::Mat image(kHeight, kWidth, CV_8UC3, cv::Scalar(255, 255, 255));
  for (double t : ticks(axes.x)) {
    const cv::Point p = axes.at(t, axes.y.low);
    cv::line(image, {p.x, kFrame.y}, {p.x, kFrame.y + kFrame.height}, kGrid, 1);
    text(image, number_text(t), {p.x, kFrame.y + kFrame.height + 20}, 0.45, true);
  }
  for (double t : ticks(axes.y)) {
    const cv::Point p = axes.at(axes.x.low, t);
    cv::line(image, {kFrame.x, p.y}, {kFrame.x + kFrame.width, p.y}, kGrid, 1);
    int baseline = 0;
    const int w = cv::getTextSize(number_text(t), cv::FONT_HERSHEY_SIMPLEX, 0.45, 1, &baseline).width;
    text(image, number_text(t), {kFrame.x - 8 - w, p.y + 5}, 0.45);
  }
  cv::rectangle(image, kFrame, kInk, 1);
  text(image, title, {kWidth / 2, 22}, 0.6, true);
  text(image, x_label, {kFrame.x + kFrame.width / 2, kHeight - 25}, 0.5, true);
  // The y label sits above the axis (OpenCV draws no rotated text).
  text(image, y_label, {10, kFrame.y - 8}, 0.5);
  return image;
}

void write(const std::filesystem::path& path, const cv::Mat& bgr) {
  viz::Image image(bgr.cols, bgr.rows);
  for (int y = 0; y < bgr.rows; ++y)
    for (int x = 0; x < bgr.cols; ++x) {
      const cv::Vec3b& p = bgr.at<cv::Vec3b>(y, x);
      const std::size_t at = 3 * (static_cast<std::size_t>(y) * bgr.cols + x);
      image.rgb[at] = p[2], image.rgb[at + 1] = p[1], image.rgb[at + 2] = p[0];
    }
  viz::write_image(path, image, Replace::kFileOfOwnedFolder);  // the campaign folder's own plot
}

}  // namespace

void write_chart(const std::filesystem::path& path, const Chart& chart) {
  std::vector<double> ys = chart.y;
  ys.insert(ys.end(), chart.y_low.begin(), chart.y_low.end());
  ys.insert(ys.end(), chart.y_high.begin(), chart.y_high.end());
  Axes axes{range_of(chart.x, false), range_of(ys, chart.y_from_zero)};
  if (chart.y_max > 0) axes.y.high = chart.y_max * 1.05;
  if (chart.x.size() == 1) axes.x = {chart.x[0] - 1, chart.x[0] + 1};
  cv::Mat image = frame(axes, chart.title, chart.x_label, chart.y_label);
  for (std::size_t i = 0; i < chart.x.size(); ++i) {
    if (!chart.y_low.empty()) {
      const cv::Point low = axes.at(chart.x[i], chart.y_low[i]), high = axes.at(chart.x[i], chart.y_high[i]);
      cv::line(image, low, high, kInk, 1, cv::LINE_AA);
      cv::line(image, {low.x - 6, low.y}, {low.x + 6, low.y}, kInk, 1);
      cv::line(image, {high.x - 6, high.y}, {high.x + 6, high.y}, kInk, 1);
    }
    if (chart.lines && i > 0) cv::line(image, axes.at(chart.x[i - 1], chart.y[i - 1]), axes.at(chart.x[i], chart.y[i]), kBlue, 2, cv::LINE_AA);
    cv::circle(image, axes.at(chart.x[i], chart.y[i]), 5, kBlue, cv::FILLED, cv::LINE_AA);
  }
  write(path, image);
}

void write_histogram(const std::filesystem::path& path, const std::string& title, const std::string& x_label,
                     const std::vector<double>& values, int bins) {
  Range x = range_of(values, false);
  std::vector<int> counts(static_cast<std::size_t>(bins), 0);
  for (double v : values) {
    const int bin = std::clamp(static_cast<int>((v - x.low) / (x.high - x.low) * bins), 0, bins - 1);
    ++counts[static_cast<std::size_t>(bin)];
  }
  const int most = *std::max_element(counts.begin(), counts.end());
  Axes axes{x, {0, most * 1.1 + 0.5}};
  cv::Mat image = frame(axes, title, x_label, "instances");
  const double width = (x.high - x.low) / bins;
  for (int b = 0; b < bins; ++b) {
    if (counts[static_cast<std::size_t>(b)] == 0) continue;
    const cv::Point top_left = axes.at(x.low + b * width, counts[static_cast<std::size_t>(b)]), bottom_right = axes.at(x.low + (b + 1) * width, 0);
    cv::rectangle(image, cv::Rect(top_left, bottom_right), kBar, cv::FILLED);
    cv::rectangle(image, cv::Rect(top_left, bottom_right), kInk, 1);
  }
  write(path, image);
}

}  // namespace ferry::campaign
