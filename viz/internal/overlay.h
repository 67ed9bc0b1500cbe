#pragma once
// 2-D drawing over a rendered picture with OpenCV: markers, labels, legend, title, and text helpers
// shared by the figures that are drawn entirely in 2-D (plots).
#include <opencv2/core.hpp>

#include <functional>
#include <string>
#include <vector>

#include "viz/draw_scene.h"

namespace ferry::viz::internal {

/// The colour of text drawn over the plots and figures (near-black, readable on white and on the floor).
inline const Color kText{0.1, 0.1, 0.1};

/// Projects a world point to output pixels (x, y) and view depth (m); depth ≤ 0 is behind the camera.
using Projector = std::function<Eigen::Vector3d(const geometry::Vec3&)>;

/// Draws the scene's markers, labels, legend and title onto `bgr`.
void draw_overlay(cv::Mat& bgr, const DrawScene& scene, const Projector& project);

/// Where draw_overlay draws one of the scene's label blocks: its box (pixels) and cap height.
struct PlacedLabelBlock {
  cv::Rect2d box;
  double height_px = 0;
};
/// The box (pixels) a free label covers as draw_overlay draws it, descenders included; empty when its
/// point is behind the camera.
cv::Rect2d label_box(const Label& label, const Projector& project);

/// Where draw_overlay draws each of the scene's label blocks in a picture of `picture` pixels, in the
/// scene's order. Greedy, block by block, then three passes that move each block to its best place
/// given all the others: of the candidate places beside the block's ball (in 16
/// directions, from straight below, just clear of the ball's picture or a little farther), the one
/// that overlaps no block placed before and no free label, crosses no polyline that keeps labels off, lies inside the
/// picture, covers the least of the other balls, is nearer its own ball than any other, and is
/// nearest; when no place is free of the first three conflicts and clear of the other balls, the same
/// at 85 %, 72 % and 60 % of the text height (not below 8 px), keeping the best place of all.
std::vector<PlacedLabelBlock> place_label_blocks(const DrawScene& scene, const Projector& project, const cv::Size& picture);

/// Draws a marker symbol centred at `centre` (pixels).
void draw_marker(cv::Mat& bgr, const cv::Point2d& centre, MarkerShape shape, double size_px, const Color& color);

/// Text with anti-aliasing, with its cap height `height_px`; `anchor` is the left end of the baseline
/// unless `centered` (then the text's centre). Returns the drawn width in pixels.
int draw_text(cv::Mat& bgr, const std::string& text, const cv::Point2d& anchor, double height_px,
              const Color& color, bool centered = false, bool bold = false);
/// Width and cap height in pixels of `text` drawn by draw_text.
cv::Size text_size(const std::string& text, double height_px, bool bold = false);

/// The legend box, its top-right corner at `top_right`. Returns its width in pixels (0 when empty).
int draw_legend(cv::Mat& bgr, const std::vector<LegendEntry>& entries, const cv::Point& top_right, double height_px);
/// The size of that box in pixels (0 × 0 when empty).
cv::Size legend_size(const std::vector<LegendEntry>& entries, double height_px);

/// Where draw_overlay puts the title and the legend in a picture of `rows` pixel rows: the legend
/// box at the top right, `margin` from the edges, the title left of it on one line.
struct OverlayLayout {
  double text_height = 0;  ///< cap height of legend text (px)
  int margin = 0;          ///< from the picture's edges (px)
  cv::Size legend;         ///< the legend box (0 × 0 without entries)
  int title_bottom = 0;    ///< the lowest row the title reaches, its descenders included (0 without a title)
};
OverlayLayout overlay_layout(const DrawScene& scene, int rows);

}  // namespace ferry::viz::internal
