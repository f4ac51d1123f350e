#pragma once

#include <cstdint>
#include <vector>

#include "rail_planner/common/types.hpp"
#include "rail_planner/routing/track_graph.hpp"
#include "rail_planner/track/track_map.hpp"

namespace rail_planner::routing {

/**
 * Node occupancy of eq. (7), as read in ERRATA 2: f(V_i) = K_Vi / Σ_k K_Vk,
 * where K_Vi is how many routes pass station V_i. A route counts once per
 * station it contains, start and goal included, however often it passes it.
 * Stations no route passes have f = 0; with no routes every f is 0.
 */
class NodeOccupancy {
 public:
  /// All counts zero.
  /// @param station_count the number of stations of the map
  explicit NodeOccupancy(std::size_t station_count);

  /// Counts a set of routes.
  /// @param station_count the number of stations of the map
  /// @param routes station sequences
  /// @return the occupancy of those routes
  /// @throw std::out_of_range when a route names a station >= station_count
  static NodeOccupancy fromRoutes(std::size_t station_count,
                                  const std::vector<std::vector<common::StationIndex>>& routes);

  /// Adds one route's stations to the counts.
  /// @param route a station sequence
  /// @throw std::out_of_range on a station index >= stationCount() (nothing is counted)
  void addRoute(const std::vector<common::StationIndex>& route);

  /// Takes back a route added before (e.g. a robot's own plan when it replans).
  /// @param route the same station sequence as given to addRoute()
  /// @throw std::out_of_range on a bad index; std::invalid_argument when a
  ///        count would go below zero (nothing is changed then)
  void removeRoute(const std::vector<common::StationIndex>& route);

  std::size_t stationCount() const { return counts_.size(); }
  /// Routes counted so far.
  std::size_t routeCount() const { return route_count_; }
  /// Σ_k K_Vk.
  std::uint64_t total() const { return total_; }

  /// K_Vi. @throw std::out_of_range on a bad index
  std::uint32_t count(common::StationIndex station) const;
  /// f(V_i) = K_Vi / Σ_k K_Vk, 0 when nothing is counted. @throw std::out_of_range on a bad index
  double occupancy(common::StationIndex station) const;
  /// f for every station, indexed by StationIndex.
  std::vector<double> occupancies() const;

 private:
  /// The distinct stations of a route, checked. @throw std::out_of_range
  std::vector<common::StationIndex> distinctStations(
      const char* method, const std::vector<common::StationIndex>& route) const;

  std::vector<std::uint32_t> counts_;
  std::uint64_t total_ = 0;
  std::size_t route_count_ = 0;
};

/**
 * Eq. (8) per edge (ERRATA 1): moving along a segment of length l_jk into
 * station k costs (1 + f(V_k)) · l_jk.
 * @param occupancy the node occupancy
 * @param to the station entered
 * @param length_m the segment's length
 * @return the weight
 * @throw std::out_of_range on a bad station index
 */
double occupancyEdgeWeight(const NodeOccupancy& occupancy, common::StationIndex to,
                           double length_m);

/**
 * The occupancy-weighted length of a route: Σ over its segments (j, k) of
 * (1 + f(V_k)) · l_jk. A one-station route has 0.
 * @param map the track
 * @param route consecutive stations, each joined to the next
 * @param occupancy node occupancy for this map
 * @return the weighted length
 * @throw std::invalid_argument when two consecutive stations are not joined or
 *        occupancy is for a different number of stations
 * @throw std::out_of_range on a bad station index
 */
double weightedLength(const track::TrackMap& map, const std::vector<common::StationIndex>& route,
                      const NodeOccupancy& occupancy);

/**
 * Eq. (8) as a weighting for ClassicDijkstra::shortestByWeights(): takes a
 * snapshot of f at construction, so later changes to the NodeOccupancy do
 * not affect it.
 */
class OccupancyWeighting {
 public:
  /// @param occupancy node occupancy for the map the search runs on
  explicit OccupancyWeighting(const NodeOccupancy& occupancy);

  /// @param arc the arc driven
  /// @return (1 + f(arc.to)) · arc.length_m
  /// @throw std::out_of_range when arc.to is outside the snapshot
  double operator()(const ArcView& arc) const;

 private:
  std::vector<double> occupancy_;
};

}  // namespace rail_planner::routing
