#include "rail_planner/routing/track_graph.hpp"

#include <limits>
#include <stdexcept>
#include <string>

namespace rail_planner::routing {

using common::StationIndex;

TrackGraph::TrackGraph(const track::TrackMap& map) : map_(&map) {
  const std::size_t stations = map.stationCount();
  const std::size_t arcs = 2 * map.segmentCount();
  if (arcs >= static_cast<std::size_t>(kNoArc) || stations >= common::kNoStation) {
    throw std::length_error("[TrackGraph::TrackGraph] map too large for 32-bit indices");
  }
  arc_begin_.reserve(stations + 1);
  arc_source_.reserve(arcs);
  arc_target_.reserve(arcs);
  arc_segment_.reserve(arcs);
  arc_length_.reserve(arcs);
  std::vector<std::pair<std::uint32_t, std::uint32_t>> edges;
  std::vector<ArcProperties> properties;
  edges.reserve(arcs);
  properties.reserve(arcs);
  // Rows in station order, each row in neighbours() order: already sorted by
  // source, so the CSR keeps our numbering (edge index == ArcIndex).
  for (StationIndex s = 0; s < stations; ++s) {
    arc_begin_.push_back(static_cast<ArcIndex>(arc_target_.size()));
    for (const track::Adjacent& adjacent : map.neighbours(s)) {
      const double length = map.segments()[adjacent.segment].length_m;
      arc_source_.push_back(s);
      arc_target_.push_back(adjacent.station);
      arc_segment_.push_back(adjacent.segment);
      arc_length_.push_back(length);
      edges.emplace_back(s, adjacent.station);
      properties.push_back(ArcProperties{adjacent.segment, length});
    }
  }
  arc_begin_.push_back(static_cast<ArcIndex>(arc_target_.size()));
  graph_ = StationGraph(boost::edges_are_sorted, edges.begin(), edges.end(), properties.begin(),
                        static_cast<std::uint32_t>(stations));
}

std::optional<ArcIndex> TrackGraph::findArc(StationIndex from, StationIndex to) const {
  if (from >= stationCount()) {
    throw std::out_of_range("[TrackGraph::findArc] station index " + std::to_string(from) +
                            " out of range (" + std::to_string(stationCount()) + " stations)");
  }
  for (ArcIndex a = arc_begin_[from]; a < arc_begin_[from + 1]; ++a) {
    if (arc_target_[a] == to) return a;
  }
  return std::nullopt;
}

}  // namespace rail_planner::routing
