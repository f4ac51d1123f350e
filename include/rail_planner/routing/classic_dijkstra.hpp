#pragma once

#include <cstdint>
#include <vector>

#include <boost/graph/compressed_sparse_row_graph.hpp>

#include "rail_planner/common/types.hpp"
#include "rail_planner/routing/track_graph.hpp"
#include "rail_planner/timing/window_model.hpp"
#include "rail_planner/track/kinematics.hpp"
#include "rail_planner/track/track_map.hpp"

namespace rail_planner::routing {

/// A route found by ClassicDijkstra; found == false (and the rest empty) when
/// no route joins the two stations. "No path" is an outcome, not an error.
struct Route {
  bool found = false;
  std::vector<common::StationIndex> stations;  ///< from .. to; {from} when from == to
  double length_m = 0.0;                       ///< sum of segment lengths
  common::Duration travel_time_s = 0.0;        ///< timing::computeRouteTiming(...).travel_time
  int turns = 0;                               ///< turn passes (Table 1, t_g)
  double cost = 0.0;  ///< the minimised sum: metres, seconds or the caller's weights

  explicit operator bool() const { return found; }
};

/// Bundled edge property of the arc-state graph: the time the transition adds.
struct TransitionProperties {
  double time_s = 0.0;
};

/**
 * The line graph used by ClassicDijkstra::fastest(): vertices [0, A) are the
 * arcs of the TrackGraph (state "arrived at arcTarget(a) via arc a"), vertices
 * [A, A + N) are "standing at station s" start states. An edge a → b (b leaves
 * the station a arrives at) costs the time of driving b plus the turn surcharge
 * t_g − t_s when the pass a → b turns; a start state s → b costs L_b / v_s.
 */
using ArcStateGraph =
    boost::compressed_sparse_row_graph<boost::directedS, boost::no_property, TransitionProperties,
                                       boost::no_property, std::uint32_t, std::uint32_t>;

/**
 * The paper's traditional Dijkstra baseline, on Boost.Graph
 * (boost::dijkstra_shortest_paths with an early stop at the goal).
 *
 * Travel time follows the Table 1 model (ERRATA 4-5). For a route s0..sn it is
 * t_0 + Σ t_jk + Σ_inner (t_s or t_g) + t_e, which telescopes to
 * Σ L_jk / v_s + turns · (t_g − t_s): every move costs L / v_s and each turn
 * pass adds t_g − t_s. Whether a pass turns depends on the station before it,
 * so fastest() searches over arc states (the line graph) and its times are
 * exact. The fastest route is the fastest walk: it may pass a station twice
 * when a loop avoids a slow turn (it never drives an arc twice in one direction).
 *
 * Built once per map (graph views plus the arc-state graph); queries are
 * const and allocate their own buffers, so one instance may serve several
 * threads. The map must outlive the instance and not change.
 */
class ClassicDijkstra {
 public:
  /// @param map the track (referenced)
  /// @param kinematics the Table 1 parameters
  /// @throw std::invalid_argument when kinematics.problems() is not empty or a
  ///        segment is shorter than L_a + L_n (not drivable, ERRATA 5)
  /// @throw std::length_error when the map is too large for 32-bit indices
  ClassicDijkstra(const track::TrackMap& map, const track::Kinematics& kinematics);

  /**
   * Shortest route by length.
   * @param from start station index
   * @param to goal station index
   * @return the route (cost = length_m), or found == false when none exists
   * @throw std::out_of_range when either index is not a station
   */
  Route shortestByLength(common::StationIndex from, common::StationIndex to) const;

  /**
   * Fastest route by Table 1 travel time, turn costs included exactly.
   * @param from start station index
   * @param to goal station index
   * @return the route (cost = travel time as summed by the search; it equals
   *         travel_time_s up to rounding), or found == false when none exists
   * @throw std::out_of_range when either index is not a station
   */
  Route fastest(common::StationIndex from, common::StationIndex to) const;

  /**
   * Shortest route under caller-supplied arc weights (the hook for eq. (8) and
   * later weightings). The weight is evaluated once per arc per query.
   * @param from start station index
   * @param to goal station index
   * @param weight weight of each directed arc; >= 0, +infinity forbids the arc
   * @return the route (cost = sum of the weights), or found == false
   * @throw std::out_of_range when either index is not a station
   * @throw std::invalid_argument when weight is empty or returns NaN or a
   *        negative value
   */
  Route shortestByWeights(common::StationIndex from, common::StationIndex to,
                          const EdgeWeightFunction& weight) const;

  const TrackGraph& trackGraph() const { return graph_; }
  const ArcStateGraph& arcStateGraph() const { return arc_states_; }
  const timing::WindowModel& windowModel() const { return model_; }

 private:
  void checkStations(const char* method, common::StationIndex from,
                     common::StationIndex to) const;
  Route finishRoute(std::vector<common::StationIndex> stations, double cost) const;
  Route searchStations(common::StationIndex from, common::StationIndex to,
                       const std::vector<double>& arc_weights) const;

  TrackGraph graph_;
  timing::WindowModel model_;
  ArcStateGraph arc_states_;
  std::vector<double> arc_lengths_;  // per ArcIndex, the weights of shortestByLength()
};

}  // namespace rail_planner::routing
