#include "planning/internal/search_graph.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

namespace rail_planner::planning::internal {

SearchGraph buildSearchGraph(const track::TrackMap& map, const timing::WindowModel& model,
                             const std::vector<double>& occupancy) {
  const std::size_t stations = map.stationCount();
  if (2 * map.segmentCount() >= std::numeric_limits<std::uint32_t>::max()) {
    throw std::length_error("[buildSearchGraph] too many segments for 32-bit arc indices");
  }
  const double turn_angle = model.kinematics().turn_angle_deg;
  SearchGraph g;
  g.arc_begin.reserve(stations + 1);
  const std::size_t arcs = 2 * map.segmentCount();
  g.arc_source.reserve(arcs);
  g.arc_target.reserve(arcs);
  g.arc_segment.reserve(arcs);
  g.arc_length.reserve(arcs);
  g.arc_gap.reserve(arcs);
  g.arc_weighted.reserve(arcs);
  g.arc_allowed.reserve(arcs);
  for (common::StationIndex s = 0; s < stations; ++s) {
    g.arc_begin.push_back(static_cast<std::uint32_t>(g.arc_target.size()));
    for (const track::Adjacent& adjacent : map.neighbours(s)) {
      const double length = map.segments()[adjacent.segment].length_m;
      g.arc_source.push_back(s);
      g.arc_target.push_back(adjacent.station);
      g.arc_segment.push_back(adjacent.segment);
      g.arc_length.push_back(length);
      g.arc_gap.push_back(model.segmentGap(length));
      const double f = occupancy.empty() ? 0.0 : occupancy[adjacent.station];
      g.arc_weighted.push_back((1.0 + f) * length);
      g.arc_allowed.push_back(adjacent.drivable ? 1 : 0);
    }
  }
  g.arc_begin.push_back(static_cast<std::uint32_t>(g.arc_target.size()));

  g.arc_reverse.assign(g.arcCount(), 0);
  for (std::uint32_t a = 0; a < g.arcCount(); ++a) {
    const common::StationIndex p = g.arc_target[a];
    for (std::uint32_t b = g.arc_begin[p]; b < g.arc_begin[p + 1]; ++b) {
      if (g.arc_segment[b] == g.arc_segment[a]) g.arc_reverse[a] = b;
    }
  }
  g.turn_offset.resize(g.arcCount());
  g.arc_classes.assign(g.arcCount(), 0);
  for (std::uint32_t a = 0; a < g.arcCount(); ++a) {
    const common::StationIndex q = g.arc_source[a];
    const common::StationIndex p = g.arc_target[a];
    g.turn_offset[a] = static_cast<std::uint32_t>(g.turn_flag.size());
    for (std::uint32_t b = g.arc_begin[p]; b < g.arc_begin[p + 1]; ++b) {
      const bool turn = map.isTurn(q, p, g.arc_target[b], turn_angle);
      g.turn_flag.push_back(turn ? 1 : 0);
      if (g.arc_allowed[b] != 0) g.arc_classes[a] |= turn ? 2 : 1;
    }
  }
  // Lattice detection (for the turn bound): one segment length, stations on
  // multiples of it, every arc one lattice step along an axis.
  g.lattice = g.arcCount() > 0;
  const double cell = g.lattice ? g.arc_length.front() : 0.0;
  for (std::size_t a = 0; g.lattice && a < g.arcCount(); ++a) g.lattice = g.arc_length[a] == cell;
  if (g.lattice) {
    g.lattice_x.resize(stations);
    g.lattice_y.resize(stations);
    for (common::StationIndex s = 0; g.lattice && s < stations; ++s) {
      const auto& position = map.station(s).position_m;
      const double x = position.x() / cell;
      const double y = position.y() / cell;
      if (std::abs(x - std::round(x)) > 1e-6 || std::abs(y - std::round(y)) > 1e-6 ||
          std::abs(x) > 1e9 || std::abs(y) > 1e9) {
        g.lattice = false;
        break;
      }
      g.lattice_x[s] = static_cast<std::int32_t>(std::lround(x));
      g.lattice_y[s] = static_cast<std::int32_t>(std::lround(y));
    }
  }
  if (g.lattice) {
    g.arc_heading.resize(g.arcCount());
    for (std::size_t a = 0; g.lattice && a < g.arcCount(); ++a) {
      const int dx = g.lattice_x[g.arc_target[a]] - g.lattice_x[g.arc_source[a]];
      const int dy = g.lattice_y[g.arc_target[a]] - g.lattice_y[g.arc_source[a]];
      if (dx == 1 && dy == 0) g.arc_heading[a] = 0;
      else if (dx == 0 && dy == 1) g.arc_heading[a] = 1;
      else if (dx == -1 && dy == 0) g.arc_heading[a] = 2;
      else if (dx == 0 && dy == -1) g.arc_heading[a] = 3;
      else g.lattice = false;
    }
  }
  if (!g.lattice) {
    g.lattice_x.clear();
    g.lattice_y.clear();
    g.arc_heading.clear();
  }
  return g;
}

}  // namespace rail_planner::planning::internal
