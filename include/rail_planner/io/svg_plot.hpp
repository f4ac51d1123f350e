#pragma once

#include <optional>
#include <string>
#include <vector>

namespace rail_planner::io {

/// One curve of a LineChart.
struct PlotSeries {
  std::string label;
  std::vector<double> x;
  std::vector<double> y;  ///< same size as x; non-finite points break the line
  std::string colour;     ///< empty: seriesColour(index)
  bool dashed = false;
  bool markers = true;
};

/// A line chart: axes with nice ticks, a grid, a legend on the right.
struct LineChart {
  std::string title;
  std::string x_label;
  std::string y_label;
  std::vector<PlotSeries> series;
  double width_px = 680.0;
  double height_px = 420.0;
  /// Logarithmic y axis (non-positive values are dropped).
  bool log_y = false;
  /// Axis ranges; unset: the data's range (linear y starts at 0 for data ≥ 0).
  std::optional<double> x_min, x_max, y_min, y_max;
};

/// Tick values covering [low, high] at a 1-2-5 step, about `target` of them.
/// @return increasing values; one value when low == high
/// @throw std::invalid_argument on non-finite bounds, high < low or target < 1
std::vector<double> niceTicks(double low, double high, int target = 5);

/// The chart as an SVG document (through SvgDocument).
/// @throw std::invalid_argument when a series' x and y differ in size or no
///        series has a finite point
std::string renderLineChart(const LineChart& chart);

/// Writes renderLineChart(chart) to a file.
/// @throw std::invalid_argument as renderLineChart; std::runtime_error when it cannot be written
void saveLineChart(const LineChart& chart, const std::string& path);

}  // namespace rail_planner::io
