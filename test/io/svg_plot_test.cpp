// io/svg_plot (the line charts of `tdoa-experiment`).
#include <cmath>

#include <gtest/gtest.h>

#include "rail_planner/io/svg_plot.hpp"

namespace rail_planner::io {
namespace {

int count(const std::string& text, const std::string& what) {
  int n = 0;
  for (auto at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

TEST(SvgPlotTest, NiceTicksUseOneTwoFiveSteps) {
  const std::vector<double> ticks = niceTicks(0.1, 0.5, 5);
  ASSERT_EQ(ticks.size(), 5u);
  EXPECT_NEAR(ticks.front(), 0.1, 1e-12);
  EXPECT_NEAR(ticks[1] - ticks[0], 0.1, 1e-12);
  const std::vector<double> wide = niceTicks(0, 37, 4);
  EXPECT_NEAR(wide[1] - wide[0], 10.0, 1e-12);
  EXPECT_EQ(niceTicks(3, 3).size(), 1u);
  EXPECT_THROW(niceTicks(2, 1), std::invalid_argument);
}

TEST(SvgPlotTest, DrawsEverySeriesWithLegendAndEscapedText) {
  LineChart chart;
  chart.title = "Chan <vs> Taylor & co";
  chart.x_label = "σ (m)";
  chart.y_label = "error (m)";
  chart.series.push_back({"chan", {0.1, 0.2, 0.3}, {0.1, 0.25, 0.4}, "", false, true});
  chart.series.push_back({"bound", {0.1, 0.2, 0.3}, {0.08, 0.16, 0.24}, "#000", true, false});
  const std::string svg = renderLineChart(chart);
  EXPECT_EQ(svg.rfind("<?xml", 0), 0u);
  EXPECT_EQ(count(svg, "<polyline"), 2);
  EXPECT_EQ(count(svg, "<circle"), 3 + 1);  // markers + the legend marker of "chan"
  EXPECT_NE(svg.find("Chan &lt;vs&gt; Taylor &amp; co"), std::string::npos);
  EXPECT_NE(svg.find("stroke-dasharray"), std::string::npos);
  EXPECT_NE(svg.find(">bound<"), std::string::npos);
}

TEST(SvgPlotTest, LogScaleDropsNonPositiveAndNonFiniteBreaksTheLine) {
  LineChart chart;
  chart.log_y = true;
  chart.series.push_back({"a", {1, 2, 3, 4, 5}, {0.1, 10, NAN, 100, -1}, "", false, false});
  const std::string svg = renderLineChart(chart);
  EXPECT_EQ(count(svg, "<polyline"), 2);  // (1,2) and (4) : NaN splits, −1 dropped
  EXPECT_NE(svg.find(">100<"), std::string::npos);
  EXPECT_NE(svg.find(">0.1<"), std::string::npos);
}

TEST(SvgPlotTest, RejectsMismatchedOrEmptySeries) {
  LineChart chart;
  chart.series.push_back({"a", {1, 2}, {1}, "", false, true});
  EXPECT_THROW(renderLineChart(chart), std::invalid_argument);
  LineChart empty;
  EXPECT_THROW(renderLineChart(empty), std::invalid_argument);
}

}  // namespace
}  // namespace rail_planner::io
