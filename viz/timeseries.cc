// The time-series figure: φ(t), V(t) and the minimum clearance, drawn with OpenCV as three stacked
// plots sharing the time axis.
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "common/errors.h"
#include "viz/clearance.h"
#include "viz/figures.h"
#include "viz/internal/cv_image.h"
#include "viz/internal/overlay.h"

namespace ferry::viz {
namespace {

using internal::kText;
const cv::Scalar kAxis(60, 60, 60);
const cv::Scalar kGrid(225, 225, 225);
const cv::Scalar kBand(244, 240, 236);
constexpr int kShift = 4;  // sub-pixel precision of the curves (1/16 px)
const Color kBoundaryColor{0.55, 0.42, 0.25};
const Color kContactColor{0.82, 0.16, 0.16};
const Color kNoteColor{0.45, 0.45, 0.45};  // texts in a plot that explain what is not drawn

struct Range {
  double lo = 0, hi = 1;
};

// Axis ticks at 1, 2 or 5 times a power of ten, about `target` of them over the range.
std::vector<double> nice_ticks(const Range& range, int target = 5) {
  const double raw = (range.hi - range.lo) / target;
  const double magnitude = std::pow(10.0, std::floor(std::log10(raw)));
  double step = magnitude;
  for (double factor : {1.0, 2.0, 5.0, 10.0}) {
    step = factor * magnitude;
    if (step >= raw) break;
  }
  std::vector<double> ticks;
  for (double v = std::ceil(range.lo / step) * step; v <= range.hi + step * 1e-9; v += step) {
    ticks.push_back(std::abs(v) < step * 1e-9 ? 0.0 : v);
  }
  return ticks;
}

std::string tick_text(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), "%g", value);
  return buffer;
}

Range data_range(const std::vector<double>& values, bool include_zero) {
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (double v : values) {
    if (std::isfinite(v)) {
      lo = std::min(lo, v);
      hi = std::max(hi, v);
    }
  }
  if (!std::isfinite(lo)) return {0, 1};
  if (include_zero) lo = std::min(lo, 0.0);
  if (hi - lo < 1e-12 * std::max(1.0, std::abs(hi))) {
    lo -= 0.5;
    hi += 0.5;
  }
  const double pad = 0.06 * (hi - lo);
  return {include_zero && lo == 0.0 ? 0.0 : lo - pad, hi + pad};
}

/// One plot: a frame at `box`, a time range shared by all plots, a value range of its own.
struct Axes {
  cv::Rect box;
  Range t, y;
  cv::Point2d to_pixel(double time, double value) const {
    return {box.x + (time - t.lo) / (t.hi - t.lo) * box.width, box.y + box.height - (value - y.lo) / (y.hi - y.lo) * box.height};
  }
};

cv::Point fixed(const cv::Point2d& p) {
  return {static_cast<int>(std::lround(p.x * (1 << kShift))), static_cast<int>(std::lround(p.y * (1 << kShift)))};
}

void draw_frame(cv::Mat& canvas, const Axes& axes, const std::string& name, double text_px, bool time_labels) {
  for (double v : nice_ticks(axes.y)) {
    const cv::Point2d p = axes.to_pixel(axes.t.lo, v);
    cv::line(canvas, fixed(p), fixed({double(axes.box.x + axes.box.width), p.y}), kGrid, 1, cv::LINE_AA, kShift);
    cv::line(canvas, fixed(p), fixed({p.x - 6, p.y}), kAxis, 1, cv::LINE_AA, kShift);
    const std::string text = tick_text(v);
    const cv::Size size = internal::text_size(text, text_px);
    internal::draw_text(canvas, text, {p.x - 10 - size.width, p.y + text_px / 2}, text_px, kText);
  }
  for (double v : nice_ticks(axes.t, 8)) {
    const cv::Point2d p = axes.to_pixel(v, axes.y.lo);
    cv::line(canvas, fixed(p), fixed({p.x, double(axes.box.y)}), kGrid, 1, cv::LINE_AA, kShift);
    cv::line(canvas, fixed(p), fixed({p.x, p.y + 6}), kAxis, 1, cv::LINE_AA, kShift);
    if (time_labels) internal::draw_text(canvas, tick_text(v), {p.x, p.y + 10 + text_px / 2}, text_px, kText, true);
  }
  cv::rectangle(canvas, axes.box, kAxis, 1);
  internal::draw_text(canvas, name, {double(axes.box.x), axes.box.y - text_px * 0.6}, text_px * 1.1, kText, false, true);
}

void draw_curve(cv::Mat& canvas, const Axes& axes, const std::vector<double>& t, const std::vector<double>& y,
                const Color& color, int thickness) {
  std::vector<cv::Point> run;
  auto flush = [&] {
    if (run.size() >= 2) cv::polylines(canvas, run, false, internal::to_scalar(color), thickness, cv::LINE_AA, kShift);
    else if (run.size() == 1) cv::circle(canvas, run[0], thickness << kShift, internal::to_scalar(color), cv::FILLED, cv::LINE_AA, kShift);
    run.clear();
  };
  for (std::size_t k = 0; k < t.size(); ++k) {
    if (std::isfinite(y[k])) run.push_back(fixed(axes.to_pixel(t[k], y[k])));
    else flush();  // φ and V are undefined in grasp and release rounds: the curve breaks there
  }
  flush();
}

}  // namespace

Image render_timeseries(const scenario::Scenario& s, const scenario::Trajectory& trajectory, const FigureOptions& options) {
  require_input(trajectory.samples.size() >= 2, "timeseries needs a trajectory with at least 2 samples");
  require_input(options.width >= 320 && options.height >= 320,
                "timeseries needs at least 320x320 pixels (got " + std::to_string(options.width) + "x" +
                    std::to_string(options.height) + ")");
  const int W = options.width, H = options.height;
  // More samples than pixel columns add nothing to a line plot; the clearance is costly per sample.
  const std::size_t n = trajectory.samples.size();
  const std::size_t stride = std::max<std::size_t>(1, n / (2 * static_cast<std::size_t>(W)));
  std::vector<double> t, phi, V, between_bodies, to_boundary;
  auto add = [&](const scenario::TrajectorySample& sample) {
    t.push_back(sample.t);
    phi.push_back(sample.phi);
    V.push_back(sample.V);
    const Clearances c = clearances(s, sample);
    between_bodies.push_back(c.between_bodies);
    to_boundary.push_back(c.to_workspace_boundary);
  };
  for (std::size_t k = 0; k < n; k += stride) add(trajectory.samples[k]);
  if ((n - 1) % stride != 0) add(trajectory.samples.back());
  // The clearance plot's range covers both of its curves.
  std::vector<double> clearance = between_bodies;
  clearance.insert(clearance.end(), to_boundary.begin(), to_boundary.end());

  cv::Mat canvas(H, W, CV_8UC3, cv::Scalar(255, 255, 255));
  const double text_px = std::max(11.0, H / 60.0);
  const int left = static_cast<int>(text_px * 6), right = static_cast<int>(text_px * 1.5);
  // From the top: title, round indices, then per plot its name above its frame.
  const int top = static_cast<int>(text_px * 6.5), bottom = static_cast<int>(text_px * 4.5);
  const int gap = static_cast<int>(text_px * 2.6);
  const int plot_height = (H - top - bottom - 2 * gap) / 3;
  const Range time{t.front(), t.back() > t.front() ? t.back() : t.front() + 1};

  std::vector<Axes> axes;
  const std::vector<const std::vector<double>*> series = {&phi, &V, &clearance};
  const char* names[] = {"phi(t)  (navigation function, eq. 5)", "V(t)  (Lyapunov function of Lemma 1, J: k r0 phi + kinetic energy)",
                         "clearance (m): the smallest gap between two bodies, and to the workspace boundary"};
  const Color colors[] = {{0.12, 0.39, 0.80}, {0.58, 0.30, 0.74}, {0.17, 0.55, 0.17}};
  for (int p = 0; p < 3; ++p) {
    axes.push_back({cv::Rect(left, top + p * (plot_height + gap), W - left - right, plot_height), time,
                    data_range(*series[p], p == 2)});
  }
  // What the clearance plot's lines are; with a single body (one agent, perhaps holding its object)
  // there is no pair, and the legend says so instead of leaving the plot unexplained. The plot's
  // range grows upwards so that the legend, at its top right, covers no curve.
  const bool pairs = std::any_of(between_bodies.begin(), between_bodies.end(), [](double v) { return std::isfinite(v); });
  const std::vector<LegendEntry> legend = {
      {pairs ? "between two bodies (a held object is part of its agent)" : "between two bodies: none, there is only one body",
       colors[2], LegendEntry::Kind::kLine, MarkerShape::kCircle},
      {"to the workspace boundary", kBoundaryColor, LegendEntry::Kind::kLine, MarkerShape::kCircle},
      {"0: contact (a grasp touches its object)", kContactColor, LegendEntry::Kind::kLine, MarkerShape::kCircle}};
  const double legend_text_px = text_px * 0.85;
  const int legend_room = internal::legend_size(legend, legend_text_px).height + 8;
  Axes& clearance_axes = axes[2];
  if (legend_room < plot_height / 2) {
    const Range& y = clearance_axes.y;
    clearance_axes.y.hi = y.lo + (y.hi - y.lo) * plot_height / (plot_height - legend_room);
  }

  // Alternate rounds get a band behind every plot; the round index sits above the first plot.
  const std::vector<int> rounds = rounds_in(trajectory);
  for (std::size_t r = 0; r < rounds.size(); ++r) {
    const auto [begin, end] = round_samples(trajectory, rounds[r]);
    const double r0 = trajectory.samples[begin].t;
    const double r1 = end < n ? trajectory.samples[end].t : trajectory.samples.back().t;
    for (const Axes& a : axes) {
      if (r % 2 == 1) {
        const cv::Point2d p0 = a.to_pixel(r0, a.y.hi), p1 = a.to_pixel(r1, a.y.lo);
        cv::rectangle(canvas, cv::Point(int(p0.x), int(p0.y)), cv::Point(int(p1.x), int(p1.y)), kBand, cv::FILLED);
      }
    }
    const cv::Point2d label = axes[0].to_pixel((r0 + r1) / 2, axes[0].y.hi);
    const double band_width = axes[0].to_pixel(r1, 0).x - axes[0].to_pixel(r0, 0).x;
    if (band_width > text_px * 2.2) {
      internal::draw_text(canvas, "r" + std::to_string(rounds[r]), {label.x, text_px * 3.6}, text_px * 0.85, kText, true);
    }
    // phi and V are undefined while nobody moves (grasp and release rounds): the empty stretch of their
    // plots says so itself, in the longest of these texts that fits the round's band.
    const bool moving = std::any_of(trajectory.samples.begin() + static_cast<std::ptrdiff_t>(begin),
                                    trajectory.samples.begin() + static_cast<std::ptrdiff_t>(end),
                                    [](const scenario::TrajectorySample& sample) { return std::isfinite(sample.phi); });
    if (!moving) {
      for (const char* note : {"no motion in this round: grasp/release only", "grasp/release only", "no motion"}) {
        if (internal::text_size(note, text_px * 0.85).width > band_width - 4) continue;
        for (int p = 0; p < 2; ++p) {
          const cv::Point2d middle = axes[p].to_pixel((r0 + r1) / 2, (axes[p].y.lo + axes[p].y.hi) / 2);
          internal::draw_text(canvas, note, middle, text_px * 0.85, kNoteColor, true);
        }
        break;
      }
    }
  }
  for (int p = 0; p < 3; ++p) draw_frame(canvas, axes[p], names[p], text_px, p == 2);
  // Clearance 0 is contact: a red line marks it.
  const cv::Point2d zero0 = axes[2].to_pixel(time.lo, 0), zero1 = axes[2].to_pixel(time.hi, 0);
  cv::line(canvas, fixed(zero0), fixed(zero1), internal::to_scalar(kContactColor), 1, cv::LINE_AA, kShift);
  for (int p = 0; p < 2; ++p) draw_curve(canvas, axes[p], t, *series[p], colors[p], 2);
  draw_curve(canvas, axes[2], t, to_boundary, kBoundaryColor, 2);
  draw_curve(canvas, axes[2], t, between_bodies, colors[2], 2);
  internal::draw_legend(canvas, legend, {clearance_axes.box.x + clearance_axes.box.width - 4, clearance_axes.box.y + 4}, legend_text_px);

  internal::draw_text(canvas, "t (s)", {W / 2.0, H - text_px * 1.2}, text_px, kText, true);
  internal::draw_text(canvas, s.name + ": phi, V and clearance over time (bands: rounds)", {W / 2.0, text_px * 1.7},
                      text_px * 1.25, kText, true, true);
  return internal::from_bgr(canvas);
}

}  // namespace ferry::viz
