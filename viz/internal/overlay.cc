#include "viz/internal/overlay.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>

#include "viz/internal/cv_image.h"

namespace ferry::viz::internal {
namespace {

constexpr int kFont = cv::FONT_HERSHEY_SIMPLEX;

// Hershey fonts are sized by a scale factor; this converts a wanted cap height to that factor.
double font_scale(double height_px, int thickness) {
  int baseline = 0;
  const cv::Size unit = cv::getTextSize("H", kFont, 1.0, thickness, &baseline);
  return height_px / unit.height;
}

int thickness_for(double height_px, bool bold) {
  const int base = std::max(1, static_cast<int>(std::lround(height_px / 12)));
  return bold ? base + 1 : base;
}

// Draws shapes at 16× sub-pixel precision (OpenCV's `shift`), so small markers sit exactly.
constexpr int kShift = 4;
cv::Point fixed_point(const cv::Point2d& p) {
  return {static_cast<int>(std::lround(p.x * (1 << kShift))), static_cast<int>(std::lround(p.y * (1 << kShift)))};
}

}  // namespace

cv::Size text_size(const std::string& text, double height_px, bool bold) {
  const int thickness = thickness_for(height_px, bold);
  int baseline = 0;
  const cv::Size size = cv::getTextSize(text, kFont, font_scale(height_px, thickness), thickness, &baseline);
  return {size.width, static_cast<int>(std::lround(height_px))};
}

int draw_text(cv::Mat& bgr, const std::string& text, const cv::Point2d& anchor, double height_px,
              const Color& color, bool centered, bool bold) {
  const int thickness = thickness_for(height_px, bold);
  const double scale = font_scale(height_px, thickness);
  int baseline = 0;
  const cv::Size size = cv::getTextSize(text, kFont, scale, thickness, &baseline);
  cv::Point2d origin = anchor;
  if (centered) origin += cv::Point2d(-size.width / 2.0, height_px / 2.0);
  cv::putText(bgr, text, cv::Point(static_cast<int>(std::lround(origin.x)), static_cast<int>(std::lround(origin.y))),
              kFont, scale, to_scalar(color), thickness, cv::LINE_AA);
  return size.width;
}

void draw_marker(cv::Mat& bgr, const cv::Point2d& centre, MarkerShape shape, double size_px, const Color& color) {
  const double r = size_px / 2;
  const cv::Scalar fill = to_scalar(color);
  const cv::Scalar edge(40, 40, 40);
  std::vector<cv::Point2d> corners;
  switch (shape) {
    case MarkerShape::kCircle: {
      const int radius = static_cast<int>(std::lround(r * (1 << kShift)));
      cv::circle(bgr, fixed_point(centre), radius, fill, cv::FILLED, cv::LINE_AA, kShift);
      cv::circle(bgr, fixed_point(centre), radius, edge, 1, cv::LINE_AA, kShift);
      return;
    }
    case MarkerShape::kSquare:
      corners = {{-r, -r}, {r, -r}, {r, r}, {-r, r}};
      break;
    case MarkerShape::kTriangle:
      corners = {{0, -r * 1.15}, {r, r * 0.85}, {-r, r * 0.85}};
      break;
    case MarkerShape::kDiamond:
      corners = {{0, -r * 1.2}, {r, 0}, {0, r * 1.2}, {-r, 0}};
      break;
  }
  std::vector<cv::Point> polygon;
  for (const cv::Point2d& c : corners) polygon.push_back(fixed_point(centre + c));
  cv::fillPoly(bgr, std::vector<std::vector<cv::Point>>{polygon}, fill, cv::LINE_AA, kShift);
  cv::polylines(bgr, std::vector<std::vector<cv::Point>>{polygon}, true, edge, 1, cv::LINE_AA, kShift);
}

namespace {

// The legend's proportions, in units of its text height.
struct LegendMetrics {
  int row, sample, pad;
  explicit LegendMetrics(double height_px)
      : row(static_cast<int>(std::lround(height_px * 1.8))),
        sample(static_cast<int>(std::lround(height_px * 2.2))),
        pad(static_cast<int>(std::lround(height_px * 0.7))) {}
};

// The title's largest cap height for a legend text height.
double title_height(double text_height) { return text_height * 1.2; }

}  // namespace

cv::Size legend_size(const std::vector<LegendEntry>& entries, double height_px) {
  if (entries.empty()) return {0, 0};
  const LegendMetrics m(height_px);
  int text_width = 0;
  for (const LegendEntry& entry : entries) text_width = std::max(text_width, text_size(entry.text, height_px).width);
  return {m.pad + m.sample + m.pad + text_width + m.pad, m.pad + m.row * static_cast<int>(entries.size()) + m.pad / 2};
}

OverlayLayout overlay_layout(const DrawScene& scene, int rows) {
  OverlayLayout layout;
  layout.text_height = std::max(11.0, rows / 52.0);
  layout.margin = static_cast<int>(std::lround(layout.text_height));
  layout.legend = legend_size(scene.legend, layout.text_height);
  // Descenders reach about a third of the cap height below the baseline.
  if (!scene.title.empty()) layout.title_bottom = static_cast<int>(std::ceil(layout.margin + title_height(layout.text_height) * 1.4));
  return layout;
}

int draw_legend(cv::Mat& bgr, const std::vector<LegendEntry>& entries, const cv::Point& top_right, double height_px) {
  if (entries.empty()) return 0;
  const LegendMetrics m(height_px);
  const int row = m.row, sample = m.sample, pad = m.pad;
  const cv::Size size = legend_size(entries, height_px);
  const cv::Rect box(top_right.x - size.width, top_right.y, size.width, size.height);
  // A translucent white box keeps the legend readable over any background.
  cv::Mat roi = bgr(box & cv::Rect(0, 0, bgr.cols, bgr.rows));
  const cv::Mat white(roi.size(), roi.type(), cv::Scalar::all(255));
  cv::addWeighted(roi, 0.15, white, 0.85, 0, roi);
  cv::rectangle(bgr, box, cv::Scalar(90, 90, 90), 1, cv::LINE_AA);
  for (std::size_t i = 0; i < entries.size(); ++i) {
    const LegendEntry& entry = entries[i];
    const double y = box.y + pad + row * (i + 0.5);
    const double x0 = box.x + pad, x1 = x0 + sample;
    switch (entry.kind) {
      case LegendEntry::Kind::kLine:
        cv::line(bgr, fixed_point({x0, y}), fixed_point({x1, y}), to_scalar(entry.color),
                 std::max(2, static_cast<int>(std::lround(height_px / 5))), cv::LINE_AA, kShift);
        break;
      case LegendEntry::Kind::kPatch:
        cv::rectangle(bgr, cv::Point(static_cast<int>(x0), static_cast<int>(y - height_px / 2)),
                      cv::Point(static_cast<int>(x1), static_cast<int>(y + height_px / 2)), to_scalar(entry.color),
                      cv::FILLED);
        break;
      case LegendEntry::Kind::kMarker:
        draw_marker(bgr, {(x0 + x1) / 2, y}, entry.marker, height_px, entry.color);
        break;
    }
    draw_text(bgr, entry.text, {x1 + pad, y + height_px / 2}, height_px, Color{0.1, 0.1, 0.1});
  }
  return size.width;
}

void draw_overlay(cv::Mat& bgr, const DrawScene& scene, const Projector& project) {
  for (const Marker& marker : scene.markers) {
    const Eigen::Vector3d p = project(marker.p_W);
    if (p.z() > 0) draw_marker(bgr, {p.x(), p.y()}, marker.shape, marker.size_px, marker.color);
  }
  for (const Label& label : scene.labels) {
    const Eigen::Vector3d p = project(label.p_W);
    if (p.z() <= 0) continue;
    draw_text(bgr, label.text, {p.x() + label.offset_px.x(), p.y() + label.offset_px.y()}, label.height_px,
              label.color, label.centered);
  }
  const OverlayLayout layout = overlay_layout(scene, bgr.rows);
  const double text_height = layout.text_height;
  const int margin = layout.margin;
  const int legend_width = draw_legend(bgr, scene.legend, {bgr.cols - margin, margin}, text_height);
  if (!scene.title.empty()) {
    // Left-aligned beside the legend, shrunk until it fits the width left to it.
    const double room = bgr.cols - legend_width - 3.0 * margin;
    double height = title_height(text_height);
    const double width = text_size(scene.title, height, true).width;
    if (width > room) height = std::max(8.0, height * room / width);
    draw_text(bgr, scene.title, {double(margin), margin + height}, height, Color{0.05, 0.05, 0.05}, false, true);
  }
}

}  // namespace ferry::viz::internal
