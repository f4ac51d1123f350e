#include "rail_planner/io/svg_plot.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>

#include "rail_planner/io/svg_document.hpp"

namespace rail_planner::io {
namespace {

constexpr double kLeft = 72.0;
constexpr double kRight = 170.0;  // room for the legend
constexpr double kTop = 42.0;
constexpr double kBottom = 56.0;

std::string tickLabel(double value) {
  char buffer[32];
  const double magnitude = std::abs(value);
  if (value == 0.0) return "0";
  if (magnitude >= 1e5 || magnitude < 1e-3) {
    std::snprintf(buffer, sizeof(buffer), "%.0e", value);
  } else {
    std::snprintf(buffer, sizeof(buffer), "%.4g", value);
  }
  return buffer;
}

bool usable(double x, double y, bool log_y) {
  return std::isfinite(x) && std::isfinite(y) && (!log_y || y > 0.0);
}

/// Decade ticks with 2 and 5 in between when the range is short.
std::vector<double> logTicks(double low, double high) {
  std::vector<double> ticks;
  const int first = static_cast<int>(std::floor(std::log10(low)));
  const int last = static_cast<int>(std::ceil(std::log10(high)));
  const bool dense = last - first <= 3;
  for (int e = first; e <= last; ++e) {
    for (double m : {1.0, 2.0, 5.0}) {
      if (!dense && m != 1.0) continue;
      const double value = m * std::pow(10.0, e);
      if (value >= low * (1 - 1e-9) && value <= high * (1 + 1e-9)) ticks.push_back(value);
    }
  }
  return ticks;
}

}  // namespace

std::vector<double> niceTicks(double low, double high, int target) {
  if (!std::isfinite(low) || !std::isfinite(high) || high < low || target < 1) {
    throw std::invalid_argument("[niceTicks] need finite low <= high and target >= 1");
  }
  if (high == low) return {low};
  const double raw = (high - low) / target;
  const double magnitude = std::pow(10.0, std::floor(std::log10(raw)));
  double step = magnitude;
  for (double m : {1.0, 2.0, 5.0, 10.0}) {
    step = m * magnitude;
    if (step >= raw) break;
  }
  std::vector<double> ticks;
  const double start = std::ceil(low / step - 1e-9) * step;
  for (double value = start; value <= high + 1e-9 * step; value += step) {
    ticks.push_back(std::abs(value) < 1e-12 * step ? 0.0 : value);
  }
  return ticks;
}

std::string renderLineChart(const LineChart& chart) {
  double x_low = std::numeric_limits<double>::infinity();
  double x_high = -x_low;
  double y_low = x_low;
  double y_high = -x_low;
  for (const PlotSeries& series : chart.series) {
    if (series.x.size() != series.y.size()) {
      throw std::invalid_argument("[renderLineChart] series '" + series.label + "' has " +
                                  std::to_string(series.x.size()) + " x and " +
                                  std::to_string(series.y.size()) + " y values");
    }
    for (std::size_t i = 0; i < series.x.size(); ++i) {
      if (!usable(series.x[i], series.y[i], chart.log_y)) continue;
      x_low = std::min(x_low, series.x[i]);
      x_high = std::max(x_high, series.x[i]);
      y_low = std::min(y_low, series.y[i]);
      y_high = std::max(y_high, series.y[i]);
    }
  }
  if (!std::isfinite(x_low)) throw std::invalid_argument("[renderLineChart] no finite point to plot");
  if (!chart.log_y && y_low >= 0.0) y_low = 0.0;
  x_low = chart.x_min.value_or(x_low);
  x_high = chart.x_max.value_or(x_high);
  y_low = chart.y_min.value_or(y_low);
  y_high = chart.y_max.value_or(y_high);
  if (x_high <= x_low) x_high = x_low + 1.0;
  if (y_high <= y_low) y_high = y_low + (chart.log_y ? y_low : 1.0);

  std::vector<double> y_ticks;
  if (chart.log_y) {
    // Whole decades around the data unless the caller fixed the range.
    if (!chart.y_min) y_low = std::pow(10.0, std::floor(std::log10(y_low)));
    if (!chart.y_max) y_high = std::pow(10.0, std::ceil(std::log10(y_high)));
    y_ticks = logTicks(y_low, y_high);
  } else {
    y_ticks = niceTicks(y_low, y_high, 6);
    if (!chart.y_max && y_ticks.back() < y_high) {
      y_ticks.push_back(y_ticks.back() + (y_ticks.size() > 1 ? y_ticks[1] - y_ticks[0] : 1.0));
    }
    if (!chart.y_max) y_high = std::max(y_high, y_ticks.back());
  }
  const std::vector<double> x_ticks = niceTicks(x_low, x_high, 6);

  const double plot_w = chart.width_px - kLeft - kRight;
  const double plot_h = chart.height_px - kTop - kBottom;
  const auto px = [&](double x) { return kLeft + (x - x_low) / (x_high - x_low) * plot_w; };
  const auto py = [&](double y) {
    const double f = chart.log_y ? (std::log10(y) - std::log10(y_low)) / (std::log10(y_high) - std::log10(y_low))
                                 : (y - y_low) / (y_high - y_low);
    return kTop + (1.0 - f) * plot_h;
  };

  SvgDocument svg(chart.width_px, chart.height_px);
  svg.raw("<defs><clipPath id=\"plot-area\"><rect x=\"" + SvgDocument::num(kLeft) + "\" y=\"" +
          SvgDocument::num(kTop) + "\" width=\"" + SvgDocument::num(plot_w) + "\" height=\"" +
          SvgDocument::num(plot_h) + "\"/></clipPath></defs>");
  svg.text(kLeft + plot_w / 2, 24, chart.title, 15, "middle", "#111", "font-weight=\"bold\"");
  for (double y : y_ticks) {
    if (y < y_low || y > y_high) continue;
    svg.line(kLeft, py(y), kLeft + plot_w, py(y), "#e3e3e3");
    svg.text(kLeft - 6, py(y) + 4, tickLabel(y), 11, "end", "#333");
  }
  for (double x : x_ticks) {
    svg.line(px(x), kTop, px(x), kTop + plot_h, "#e3e3e3");
    svg.text(px(x), kTop + plot_h + 16, tickLabel(x), 11, "middle", "#333");
  }
  svg.rect(kLeft, kTop, plot_w, plot_h, "none", "#555", 1.0);
  svg.text(kLeft + plot_w / 2, chart.height_px - 14, chart.x_label, 12, "middle", "#222");
  svg.text(18, kTop + plot_h / 2, chart.y_label, 12, "middle", "#222",
           "transform=\"rotate(-90 18 " + SvgDocument::num(kTop + plot_h / 2) + ")\"");

  for (std::size_t s = 0; s < chart.series.size(); ++s) {
    const PlotSeries& series = chart.series[s];
    const std::string colour = series.colour.empty() ? seriesColour(s) : series.colour;
    const std::string dash = series.dashed ? "stroke-dasharray=\"6 4\"" : "";
    std::string points;
    const auto flush = [&]() {
      if (!points.empty()) svg.polyline(points, colour, 2.0, dash + " clip-path=\"url(#plot-area)\"");
      points.clear();
    };
    for (std::size_t i = 0; i < series.x.size(); ++i) {
      if (!usable(series.x[i], series.y[i], chart.log_y)) {
        flush();
        continue;
      }
      points += SvgDocument::num(px(series.x[i])) + "," + SvgDocument::num(py(series.y[i])) + " ";
    }
    flush();
    if (series.markers) {
      for (std::size_t i = 0; i < series.x.size(); ++i) {
        if (!usable(series.x[i], series.y[i], chart.log_y)) continue;
        const double y = std::clamp(series.y[i], y_low, y_high);
        svg.circle(px(series.x[i]), py(y), 3.0, colour);
      }
    }
    // Legend entry.
    const double ly = kTop + 12 + 20.0 * static_cast<double>(s);
    const double lx = kLeft + plot_w + 14;
    svg.line(lx, ly, lx + 26, ly, colour, 2.0, dash);
    if (series.markers) svg.circle(lx + 13, ly, 3.0, colour);
    svg.text(lx + 32, ly + 4, series.label, 11, "start", "#222");
  }
  return svg.str();
}

void saveLineChart(const LineChart& chart, const std::string& path) {
  const std::string text = renderLineChart(chart);
  std::FILE* file = std::fopen(path.c_str(), "w");
  if (!file) throw std::runtime_error("cannot write " + path);
  const bool ok = std::fwrite(text.data(), 1, text.size(), file) == text.size();
  if (std::fclose(file) != 0 || !ok) throw std::runtime_error("cannot write " + path);
}

}  // namespace rail_planner::io
