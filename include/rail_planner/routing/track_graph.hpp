#pragma once

#include <cstdint>
#include <functional>
#include <limits>
#include <optional>
#include <utility>
#include <vector>

#include <boost/graph/compressed_sparse_row_graph.hpp>

#include "rail_planner/common/types.hpp"
#include "rail_planner/track/track_map.hpp"

namespace rail_planner::routing {

/// Index of a directed arc (one driving direction of a segment) in a TrackGraph.
using ArcIndex = std::uint32_t;
inline constexpr ArcIndex kNoArc = std::numeric_limits<ArcIndex>::max();

/// Bundled edge property of the Boost graph: which segment an arc drives, and its length.
struct ArcProperties {
  common::SegmentIndex segment = common::kNoSegment;
  double length_m = 0.0;
};

/// The Boost.Graph type: one vertex per station, one directed edge per driving
/// direction of a segment (two per segment), so that weights may depend on the
/// direction (eq. 8 charges the station entered).
using StationGraph =
    boost::compressed_sparse_row_graph<boost::directedS, boost::no_property, ArcProperties,
                                       boost::no_property, std::uint32_t, std::uint32_t>;

/// A directed arc as a weighting sees it: moving from → to along segment.
struct ArcView {
  common::SegmentIndex segment = common::kNoSegment;
  common::StationIndex from = common::kNoStation;
  common::StationIndex to = common::kNoStation;
  double length_m = 0.0;
};

/**
 * Weight of driving one arc, for ClassicDijkstra::shortestByWeights(). Must
 * return a value >= 0; +infinity means the arc may not be used.
 */
using EdgeWeightFunction = std::function<double(const ArcView&)>;

/**
 * A read-only Boost.Graph view of a TrackMap, built once per map.
 *
 * Arcs are numbered in the order of TrackMap::neighbours(): the k-th neighbour
 * of station s is arc arcsFrom(s).first + k, which is also the Boost edge
 * index. The view keeps a reference to the map: the map must outlive it and
 * must not gain stations or segments after it is built.
 */
class TrackGraph {
 public:
  /// @param map the track; referenced, not copied
  /// @throw std::length_error when the map has more arcs than ArcIndex can number
  explicit TrackGraph(const track::TrackMap& map);

  const track::TrackMap& map() const { return *map_; }
  const StationGraph& graph() const { return graph_; }

  std::size_t stationCount() const { return arc_begin_.size() - 1; }
  std::size_t arcCount() const { return arc_target_.size(); }

  /// The arcs leaving station s, as the half-open range [first, second) (unchecked).
  std::pair<ArcIndex, ArcIndex> arcsFrom(common::StationIndex s) const {
    return {arc_begin_[s], arc_begin_[s + 1]};
  }
  /// Unchecked accessors of an arc (hot path).
  common::StationIndex arcSource(ArcIndex a) const { return arc_source_[a]; }
  common::StationIndex arcTarget(ArcIndex a) const { return arc_target_[a]; }
  common::SegmentIndex arcSegment(ArcIndex a) const { return arc_segment_[a]; }
  double arcLength(ArcIndex a) const { return arc_length_[a]; }
  ArcView arcView(ArcIndex a) const {
    return ArcView{arc_segment_[a], arc_source_[a], arc_target_[a], arc_length_[a]};
  }

  /// The arc from → to, if the two stations are joined.
  /// @throw std::out_of_range when `from` is not a station index
  std::optional<ArcIndex> findArc(common::StationIndex from, common::StationIndex to) const;

 private:
  const track::TrackMap* map_;
  StationGraph graph_;
  std::vector<ArcIndex> arc_begin_;                  // stationCount()+1 row offsets
  std::vector<common::StationIndex> arc_source_;
  std::vector<common::StationIndex> arc_target_;
  std::vector<common::SegmentIndex> arc_segment_;
  std::vector<double> arc_length_;
};

}  // namespace rail_planner::routing
