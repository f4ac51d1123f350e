#include "rail_planner/io/track_svg.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "rail_planner/io/svg_document.hpp"

namespace rail_planner::io {
namespace {

using common::StationIndex;
using track::StationKind;

/// Maps workshop metres to canvas pixels, keeping the aspect ratio.
struct Frame {
  double min_x = 0, min_y = 0, scale = 1, margin = 40, top = 40;
  double x(double metres) const { return margin + (metres - min_x) * scale; }
  double y(double metres) const { return top + (metres - min_y) * scale; }
};

Frame makeFrame(const track::TrackMap& map, double width_px, bool has_title) {
  Frame frame;
  double max_x = 0, max_y = 0;
  frame.min_x = frame.min_y = std::numeric_limits<double>::max();
  max_x = max_y = std::numeric_limits<double>::lowest();
  for (const auto& station : map.stations()) {
    frame.min_x = std::min(frame.min_x, station.position_m.x());
    frame.min_y = std::min(frame.min_y, station.position_m.y());
    max_x = std::max(max_x, station.position_m.x());
    max_y = std::max(max_y, station.position_m.y());
  }
  if (map.stationCount() == 0) frame.min_x = frame.min_y = max_x = max_y = 0;
  const double span = std::max({max_x - frame.min_x, max_y - frame.min_y, 1e-9});
  frame.top = has_title ? 56 : 40;
  // The right margin is wider: station labels run to the right of their marker.
  frame.scale = (width_px - frame.margin - 90.0) / std::max(max_x - frame.min_x, span * 0.25);
  return frame;
}

double canvasHeight(const track::TrackMap& map, const Frame& frame, std::size_t legend_rows) {
  double max_y = 0;
  for (const auto& station : map.stations()) max_y = std::max(max_y, station.position_m.y());
  return frame.y(max_y) + frame.margin + 18.0 * static_cast<double>(legend_rows);
}

/// Typical spacing between neighbouring stations, for marker sizes.
double typicalSpacingPx(const track::TrackMap& map, const Frame& frame) {
  if (map.segmentCount() == 0) return 20.0;
  std::vector<double> lengths;
  for (const auto& segment : map.segments()) {
    lengths.push_back((map.station(segment.a).position_m - map.station(segment.b).position_m).norm());
  }
  std::nth_element(lengths.begin(), lengths.begin() + lengths.size() / 2, lengths.end());
  return std::max(2.0, lengths[lengths.size() / 2] * frame.scale);
}

/// The arrowhead of a one-way segment: a triangle at its middle pointing a → b.
std::string oneWayArrow(const Frame& frame, const common::Point2& a, const common::Point2& b,
                        double size) {
  const double ax = frame.x(a.x()), ay = frame.y(a.y());
  const double bx = frame.x(b.x()), by = frame.y(b.y());
  const double length = std::max(std::hypot(bx - ax, by - ay), 1e-9);
  const double ux = (bx - ax) / length, uy = (by - ay) / length;  // along the segment
  const double mx = 0.5 * (ax + bx), my = 0.5 * (ay + by);
  const double tip_x = mx + ux * size, tip_y = my + uy * size;
  const double back_x = mx - ux * size, back_y = my - uy * size;
  const auto point = [](double x, double y) { return SvgDocument::num(x) + "," + SvgDocument::num(y); };
  return point(tip_x, tip_y) + " " + point(back_x - uy * size, back_y + ux * size) + " " +
         point(back_x + uy * size, back_y - ux * size);
}

}  // namespace

std::string renderTrackSvg(const track::TrackMap& map, const TrackSvgOptions& options) {
  const Frame frame = makeFrame(map, options.width_px, !options.title.empty());
  const std::size_t legend_rows = options.routes.empty() ? 1 : options.routes.size() + 1;
  SvgDocument svg(options.width_px, canvasHeight(map, frame, legend_rows));
  const double spacing = typicalSpacingPx(map, frame);
  const double rail_width = std::clamp(spacing * 0.18, 1.0, 4.0);
  const double marker = std::clamp(spacing * 0.28, 1.5, 7.0);
  const double font = std::clamp(spacing * 0.42, 6.0, 11.0);

  if (!options.title.empty()) svg.text(frame.margin, 28, options.title, 16, "start", "#111");

  for (const auto& segment : map.segments()) {
    const auto& a = map.station(segment.a).position_m;
    const auto& b = map.station(segment.b).position_m;
    svg.line(frame.x(a.x()), frame.y(a.y()), frame.x(b.x()), frame.y(b.y()), "#b8b8b8",
             rail_width, "stroke-linecap=\"round\"");
  }
  // One-way segments: an arrowhead in the driving direction (none on a
  // two-way map, whose drawing stays as it was).
  if (map.oneWayCount() > 0) {
    svg.raw("<g class=\"one-way\">");
    for (const auto& segment : map.segments()) {
      if (segment.direction != track::SegmentDirection::Forward) continue;
      svg.polygon(oneWayArrow(frame, map.station(segment.a).position_m,
                              map.station(segment.b).position_m, std::max(3.0, rail_width * 1.8)),
                  "#555");
    }
    svg.raw("</g>");
  }
  for (const common::SegmentIndex index : options.closed_segments) {
    const auto& segment = map.segment(index);
    const auto& a = map.station(segment.a).position_m;
    const auto& b = map.station(segment.b).position_m;
    svg.line(frame.x(a.x()), frame.y(a.y()), frame.x(b.x()), frame.y(b.y()), "#000",
             rail_width * 2.2, "stroke-dasharray=\"3,2\"");
  }

  for (StationIndex i = 0; i < map.stationCount(); ++i) {
    const auto& station = map.station(i);
    const double x = frame.x(station.position_m.x());
    const double y = frame.y(station.position_m.y());
    switch (station.kind) {
      case StationKind::MaterialStation:
        svg.rect(x - marker * 1.3, y - marker * 1.3, marker * 2.6, marker * 2.6, "#f5a623",
                 "#8a5a00", 0.8);
        break;
      case StationKind::Workstation:
        svg.rect(x - marker, y - marker, marker * 2, marker * 2, "#6a51a3", "#3f007d", 0.8);
        break;
      case StationKind::Junction:
        svg.circle(x, y, marker * 0.45, "#8c8c8c");
        break;
    }
    const bool label = options.label_all_stations || station.kind != StationKind::Junction;
    if (label) {
      const std::string text = station.name.empty() ? std::to_string(station.id)
                                                    : station.name + " " + std::to_string(station.id);
      svg.text(x + marker * 1.4, y - marker * 1.2, text, font, "start", "#333");
    }
  }
  for (const StationIndex index : options.closed_stations) {
    const auto& p = map.station(index).position_m;
    const double x = frame.x(p.x()), y = frame.y(p.y()), r = marker * 1.8;
    svg.line(x - r, y - r, x + r, y + r, "#000", 2.5);
    svg.line(x - r, y + r, x + r, y - r, "#000", 2.5);
  }

  // Routes: each offset a little so overlapping routes stay visible.
  const std::size_t route_count = options.routes.size();
  for (std::size_t r = 0; r < route_count; ++r) {
    const RouteOverlay& route = options.routes[r];
    if (route.stations.empty()) continue;
    const std::string colour = route.colour.empty() ? seriesColour(r) : route.colour;
    const double offset =
        (static_cast<double>(r) - 0.5 * static_cast<double>(route_count - 1)) * rail_width * 1.3;
    std::string points;
    for (const StationIndex s : route.stations) {
      const auto& p = map.station(s).position_m;
      points += SvgDocument::num(frame.x(p.x()) + offset) + "," +
                SvgDocument::num(frame.y(p.y()) + offset) + " ";
    }
    svg.polyline(points, colour, rail_width * 1.4,
                 route.dashed ? "stroke-dasharray=\"6,4\" opacity=\"0.9\"" : "opacity=\"0.9\"");
    const auto& start = map.station(route.stations.front()).position_m;
    const auto& goal = map.station(route.stations.back()).position_m;
    const double sx = frame.x(start.x()) + offset, sy = frame.y(start.y()) + offset;
    const double size = marker * 2.4;
    svg.polygon(SvgDocument::num(sx) + "," + SvgDocument::num(sy - size) + " " +
                    SvgDocument::num(sx - size * 0.87) + "," + SvgDocument::num(sy + size * 0.5) +
                    " " + SvgDocument::num(sx + size * 0.87) + "," +
                    SvgDocument::num(sy + size * 0.5),
                colour, "#fff", 1.0);
    svg.circle(frame.x(goal.x()) + offset, frame.y(goal.y()) + offset, size * 0.8, colour, "#fff",
               1.0);
  }

  // Legend.
  double legend_y = canvasHeight(map, frame, legend_rows) - 18.0 * legend_rows + 4;
  double x = frame.margin;
  svg.rect(x, legend_y - 8, 10, 10, "#f5a623", "#8a5a00", 0.8);
  svg.text(x + 14, legend_y + 1, "material station", 10);
  x += 120;
  svg.rect(x, legend_y - 8, 10, 10, "#6a51a3", "#3f007d", 0.8);
  svg.text(x + 14, legend_y + 1, "workstation", 10);
  x += 95;
  svg.circle(x + 4, legend_y - 3, 3, "#8c8c8c");
  svg.text(x + 14, legend_y + 1, "rail station", 10);
  x += 95;
  if (map.oneWayCount() > 0) {
    svg.polygon(SvgDocument::num(x + 10) + "," + SvgDocument::num(legend_y - 3) + " " +
                    SvgDocument::num(x) + "," + SvgDocument::num(legend_y - 8) + " " +
                    SvgDocument::num(x) + "," + SvgDocument::num(legend_y + 2),
                "#555");
    svg.text(x + 14, legend_y + 1, "one-way", 10);
    x += 75;
  }
  if (!options.routes.empty()) {
    svg.text(x, legend_y + 1, "triangle = start, circle = target", 10, "start", "#555");
  }
  for (std::size_t r = 0; r < route_count; ++r) {
    legend_y += 18;
    const std::string colour =
        options.routes[r].colour.empty() ? seriesColour(r) : options.routes[r].colour;
    svg.line(frame.margin, legend_y - 3, frame.margin + 24, legend_y - 3, colour, 4);
    svg.text(frame.margin + 30, legend_y + 1, options.routes[r].label, 11);
  }
  return svg.str();
}

}  // namespace rail_planner::io
