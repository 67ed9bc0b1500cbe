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

namespace {

// The left end of the baseline of a text `width` wide drawn at `anchor` (draw_text): the anchor
// itself, or for a centred text half a cap height below and half the width left of it.
cv::Point2d baseline_origin(const cv::Point2d& anchor, double width, double height_px, bool centered) {
  return centered ? anchor + cv::Point2d(-width / 2.0, height_px / 2.0) : anchor;
}

// Where a free label's text is anchored in the picture, from its projected point.
cv::Point2d label_anchor(const Label& label, const Eigen::Vector3d& p) {
  return {p.x() + label.offset_px.x(), p.y() + label.offset_px.y()};
}

}  // namespace

int draw_text(cv::Mat& bgr, const std::string& text, const cv::Point2d& anchor, double height_px,
              const Color& color, bool centered, bool bold) {
  const int thickness = thickness_for(height_px, bold);
  const double scale = font_scale(height_px, thickness);
  int baseline = 0;
  const cv::Size size = cv::getTextSize(text, kFont, scale, thickness, &baseline);
  const cv::Point2d origin = baseline_origin(anchor, size.width, height_px, centered);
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

namespace {

// The lines of a label block with cap height `height` (the block's own, or smaller where it has no
// room): the first 15 % larger, one pitch of 1.6 cap heights per line.
double block_line_height(double height, std::size_t line) { return line == 0 ? height * 1.15 : height; }
double block_pitch(double height) { return 1.6 * height; }

cv::Size2d block_size(const LabelBlock& block, double height) {
  double width = 0;
  for (std::size_t line = 0; line < block.lines.size(); ++line)
    width = std::max(width, double(text_size(block.lines[line], block_line_height(height, line)).width));
  return {width + height, block_pitch(height) * static_cast<double>(block.lines.size()) + 0.4 * height};
}

// The bounding box in pixels of a ball's picture (its horizontal rim, top and bottom); empty when a
// point is behind the camera.
cv::Rect2d ball_box(const geometry::Vec3& centre, double radius, const Projector& project) {
  std::vector<geometry::Vec3> points = {centre + geometry::Vec3(0, 0, radius), centre - geometry::Vec3(0, 0, radius)};
  for (int k = 0; k < 16; ++k) {
    const double angle = 2 * M_PI * k / 16;
    points.push_back(centre + radius * geometry::Vec3(std::cos(angle), std::sin(angle), 0));
  }
  double x0 = 1e300, y0 = 1e300, x1 = -1e300, y1 = -1e300;
  for (const geometry::Vec3& point : points) {
    const Eigen::Vector3d p = project(point);
    if (p.z() <= 0) return {};
    x0 = std::min(x0, p.x()), y0 = std::min(y0, p.y()), x1 = std::max(x1, p.x()), y1 = std::max(y1, p.y());
  }
  return {x0, y0, x1 - x0, y1 - y0};
}

// Whether the segment a–b passes through `box`.
bool crosses(const cv::Rect2d& box, const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  if (a.z() <= 0 || b.z() <= 0) return false;
  // Clip the parameter range of a + t (b − a) to the box's four sides (Liang–Barsky).
  double t0 = 0, t1 = 1;
  const double d[2] = {b.x() - a.x(), b.y() - a.y()};
  const double low[2] = {box.x - a.x(), box.y - a.y()}, high[2] = {box.x + box.width - a.x(), box.y + box.height - a.y()};
  for (int axis = 0; axis < 2; ++axis) {
    if (d[axis] == 0) {
      if (low[axis] > 0 || high[axis] < 0) return false;
      continue;
    }
    double enter = low[axis] / d[axis], leave = high[axis] / d[axis];
    if (enter > leave) std::swap(enter, leave);
    t0 = std::max(t0, enter), t1 = std::min(t1, leave);
    if (t0 > t1) return false;
  }
  return true;
}

}  // namespace

cv::Rect2d label_box(const Label& label, const Projector& project) {
  const Eigen::Vector3d p = project(label.p_W);
  if (p.z() <= 0) return {};
  const double height = label.height_px, width = text_size(label.text, height).width;
  const double descent = height / 3;  // descenders reach about a third of the cap height below the baseline
  const cv::Point2d origin = baseline_origin(label_anchor(label, p), width, height, label.centered);
  return {origin.x, origin.y - height, width, height + descent};
}

std::vector<PlacedLabelBlock> place_label_blocks(const DrawScene& scene, const Projector& project, const cv::Size& picture) {
  std::vector<cv::Rect2d> balls;
  for (const LabelBlock& block : scene.label_blocks) balls.push_back(ball_box(block.centre_W, block.radius_W, project));
  std::vector<std::vector<Eigen::Vector3d>> keep_off;
  for (const Polyline& line : scene.polylines) {
    if (!line.keeps_labels_off) continue;
    keep_off.emplace_back();
    for (const geometry::Vec3& point : line.points_W) keep_off.back().push_back(project(point));
  }
  const cv::Rect2d whole(0, 0, picture.width, picture.height);
  // The title and the legend (draw_overlay's layout) are in place before any label.
  std::vector<PlacedLabelBlock> placed;
  const OverlayLayout layout = overlay_layout(scene, picture.height);
  if (layout.title_bottom > 0) {
    const double title_width = text_size(scene.title, title_height(layout.text_height), true).width;
    placed.push_back({cv::Rect2d(0, 0, std::min<double>(picture.width, title_width + 2.0 * layout.margin), layout.title_bottom), 0});
  }
  if (layout.legend.width > 0)
    placed.push_back({cv::Rect2d(picture.width - layout.margin - layout.legend.width, layout.margin, layout.legend.width, layout.legend.height), 0});
  // Free labels (a cooperative group's "a1+a2 carry bar") are drawn where their point puts them.
  for (const Label& label : scene.labels) placed.push_back({label_box(label, project), 0});
  const std::size_t obstacles = placed.size();
  // A hard conflict (another block, a free label, an outline that keeps labels off, the picture's
  // edge) weighs more than any covering of other balls, which weighs ten times the fraction of the
  // box it covers.
  constexpr double kHard = 1e3;
  const auto cost_of = [&](const cv::Rect2d& box, std::size_t own) {
    double cost = (box & whole).area() < box.area() ? kHard : 0;
    for (const PlacedLabelBlock& other : placed) cost += (box & other.box).area() > 0 ? kHard : 0;
    for (const std::vector<Eigen::Vector3d>& line : keep_off)
      for (std::size_t k = 1; k < line.size(); ++k) {
        if (crosses(box, line[k - 1], line[k])) {
          cost += kHard;
          break;
        }
      }
    for (std::size_t other = 0; other < balls.size(); ++other)
      if (other != own) cost += 10 * (box & balls[other]).area() / box.area();
    return cost;
  };
  // The best place of block b given the boxes in `placed`.
  const auto centre_of = [](const cv::Rect2d& r) { return cv::Point2d(r.x + r.width / 2, r.y + r.height / 2); };
  const auto best_place = [&](std::size_t b) {
    const LabelBlock& block = scene.label_blocks[b];
    const cv::Rect2d& ball = balls[b];
    const cv::Point2d ball_centre = centre_of(ball);
    PlacedLabelBlock best{{}, block.height_px};
    double best_cost = 1e300;
    // At the block's own text height, else smaller (down to 60 %, never below 8 px) while no place
    // is free of hard conflicts and clear of the other balls; the best of all those sizes is kept.
    for (const double scale : {1.0, 0.85, 0.72, 0.6}) {
      const double height = block.height_px * scale;
      if (scale < 1 && height < 8) break;
      const cv::Size2d size = block_size(block, height);
      const double gap = 0.4 * height;
      // 16 directions from the ball, starting straight below and alternating sides; in each, the box
      // just clear of the ball's picture, and once more half its height farther out.
      for (int k = 0; k < 16; ++k) {
        const double angle = M_PI / 2 + (k % 2 == 0 ? 1 : -1) * M_PI / 8 * ((k + 1) / 2);
        const cv::Point2d u(std::cos(angle), std::sin(angle));
        const double reach_x = std::abs(u.x) > 1e-9 ? (ball.width / 2 + size.width / 2 + gap) / std::abs(u.x) : 1e300;
        const double reach_y = std::abs(u.y) > 1e-9 ? (ball.height / 2 + size.height / 2 + gap) / std::abs(u.y) : 1e300;
        const double reach = std::min(reach_x, reach_y);
        for (const double extra : {0.0, 0.5 * size.height}) {
          const cv::Point2d centre = ball_centre + (reach + extra) * u;
          const cv::Rect2d box(centre.x - size.width / 2, centre.y - size.height / 2, size.width, size.height);
          // A label read as another region's (nearer that region's centre) costs as much as covering
          // half of another region; the tiny last term prefers the nearer places, then the earlier ones.
          double cost = cost_of(box, b);
          const double own = cv::norm(centre - ball_centre);
          for (std::size_t other = 0; other < balls.size(); ++other)
            if (other != b && cv::norm(centre - centre_of(balls[other])) < own) cost += 5;
          cost += 1e-4 * (reach + extra) / height + 1e-6 * k;
          if (cost < best_cost) best_cost = cost, best = {box, height};
        }
      }
      if (best_cost < 1) break;  // nothing hard, and at most a tenth of another ball covered
    }
    return best;
  };
  // How many of a block's places at its own height are free of hard conflicts with no label placed.
  const auto cost_of_alone = [&](std::size_t b) {
    const LabelBlock& block = scene.label_blocks[b];
    const cv::Size2d size = block_size(block, block.height_px);
    const cv::Point2d ball_centre = centre_of(balls[b]);
    double free_places = 0;
    for (int k = 0; k < 16; ++k) {
      const double angle = 2 * M_PI * k / 16;
      const cv::Point2d u(std::cos(angle), std::sin(angle));
      const double reach = std::min(std::abs(u.x) > 1e-9 ? (balls[b].width / 2 + size.width / 2) / std::abs(u.x) : 1e300,
                                    std::abs(u.y) > 1e-9 ? (balls[b].height / 2 + size.height / 2) / std::abs(u.y) : 1e300);
      const cv::Point2d centre = ball_centre + reach * u;
      free_places += cost_of(cv::Rect2d(centre.x - size.width / 2, centre.y - size.height / 2, size.width, size.height), b) < kHard;
    }
    return free_places;
  };
  // Greedy, the blocks with the least room first (the fewest places free of hard conflicts when no
  // other label is there yet: near the outline or the picture's edge), then a few passes that move
  // each block to its best place given all the others.
  const std::size_t n = scene.label_blocks.size();
  std::vector<std::size_t> order(n);
  std::vector<double> room(n, 0);
  for (std::size_t b = 0; b < n; ++b) {
    order[b] = b;
    room[b] = cost_of_alone(b);
  }
  std::stable_sort(order.begin(), order.end(), [&](std::size_t x, std::size_t y) { return room[x] < room[y]; });
  placed.resize(obstacles + n, PlacedLabelBlock{cv::Rect2d(-1e9, -1e9, 0, 0), 0});
  for (const std::size_t b : order) placed[obstacles + b] = best_place(b);
  for (int pass = 0; pass < 3; ++pass) {
    for (const std::size_t b : order) {
      placed[obstacles + b].box = cv::Rect2d(-1e9, -1e9, 0, 0);  // out of the way while its own place is chosen
      placed[obstacles + b] = best_place(b);
    }
  }
  placed.erase(placed.begin(), placed.begin() + static_cast<std::ptrdiff_t>(obstacles));
  return placed;
}

void draw_overlay(cv::Mat& bgr, const DrawScene& scene, const Projector& project) {
  for (const Marker& marker : scene.markers) {
    const Eigen::Vector3d p = project(marker.p_W);
    if (p.z() > 0) draw_marker(bgr, {p.x(), p.y()}, marker.shape, marker.size_px, marker.color);
  }
  for (const Label& label : scene.labels) {
    const Eigen::Vector3d p = project(label.p_W);
    if (p.z() <= 0) continue;
    draw_text(bgr, label.text, label_anchor(label, p), label.height_px, label.color, label.centered);
  }
  const std::vector<PlacedLabelBlock> placed = place_label_blocks(scene, project, bgr.size());
  for (std::size_t b = 0; b < placed.size(); ++b) {
    const LabelBlock& block = scene.label_blocks[b];
    const cv::Rect2d& box = placed[b].box;
    const double height = placed[b].height_px;
    for (std::size_t line = 0; line < block.lines.size(); ++line) {
      // Centred on the line's middle (draw_text's `centered`).
      const double middle = box.y + 0.2 * height + block_pitch(height) * (static_cast<double>(line) + 0.5);
      draw_text(bgr, block.lines[line], {box.x + box.width / 2, middle}, block_line_height(height, line), block.color, true);
    }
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
