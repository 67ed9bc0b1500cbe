#pragma once
// Small PNG charts for the campaign summary: points with optional error bars, or a histogram,
// with axes, ticks and labels (OpenCV draws them; viz::write_image writes the PNG). Built only with
// FERRY_WITH_RENDERING, like viz/.
#include <filesystem>
#include <string>
#include <vector>

namespace ferry::campaign {

struct Chart {
  std::string title, x_label, y_label;
  std::vector<double> x, y;
  std::vector<double> y_low, y_high;  ///< error bars (empty: none)
  bool lines = false;                  ///< join the points
  bool y_from_zero = false;
  double y_max = 0;                    ///< > 0: fixed top of the y axis
};

/// A scatter or line chart of `chart`.
void write_chart(const std::filesystem::path& path, const Chart& chart);
/// A histogram of `values` in `bins` equal bins.
void write_histogram(const std::filesystem::path& path, const std::string& title, const std::string& x_label,
                     const std::vector<double>& values, int bins);

}  // namespace ferry::campaign
