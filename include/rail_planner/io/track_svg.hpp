#pragma once

#include <string>
#include <vector>

#include "rail_planner/common/types.hpp"
#include "rail_planner/track/track_map.hpp"

namespace rail_planner::io {

/// A route drawn over the map: one colour, a triangle at the start and a circle
/// at the target (the paper's Figures 9a/b and 10).
struct RouteOverlay {
  std::vector<common::StationIndex> stations;
  std::string label;   ///< legend text, e.g. "r1 (P1)"
  std::string colour;  ///< empty: seriesColour(i)
  bool dashed = false;
};

/// What to draw and how.
struct TrackSvgOptions {
  double width_px = 960.0;        ///< the canvas width; the height follows the map's aspect
  bool label_all_stations = false;///< label every station (default: material and workstations)
  std::string title;              ///< drawn at the top when not empty
  std::vector<RouteOverlay> routes;
  /// Stations or segments to mark as closed (a faulted robot), drawn in black with a cross.
  std::vector<common::StationIndex> closed_stations;
  std::vector<common::SegmentIndex> closed_segments;
};

/// Renders the track (segments, stations by kind, numbers) with optional routes;
/// a one-way segment gets an arrowhead at its middle pointing its driving way
/// (in a <g class="one-way"> group; none on a two-way map).
/// @return the SVG document text
std::string renderTrackSvg(const track::TrackMap& map, const TrackSvgOptions& options);

}  // namespace rail_planner::io
