#pragma once

#include <cstddef>
#include <memory>
#include <vector>

#include "rail_planner/common/types.hpp"
#include "rail_planner/track/kinematics.hpp"
#include "rail_planner/track/track_map.hpp"

namespace rail_planner::routing {
class ClassicDijkstra;
}

namespace rail_planner::tasks {

/// Where the dispatcher's travel times come from.
enum class TravelTimeModel {
  /// routing::GoalDistanceTable from every depot: one Dijkstra per depot over
  /// the whole track, then O(1) lookups. Σ L / v_s (+ min(0, t_g − t_s) per
  /// move): a lower bound that leaves out the turn surcharges. The default; it
  /// scales to the fab.
  LowerBound,
  /// routing::ClassicDijkstra::fastest per (depot, station) pair, cached: the
  /// exact Table 1 time with turns (one search per pair; for small workshops).
  Fastest
};

/**
 * Travel times between the depots and every station, without waiting for
 * other robots (the coordinator adds that). A delivery's trip is
 * station → depot → workstation; both legs touch a depot, so tables from the
 * depots are all the dispatcher needs (the track is undirected: the time
 * from a depot to a station is the time back). Unreachable: kInfiniteTime.
 * Not thread-safe (Fastest fills its cache on demand). The map must outlive it.
 */
class TravelTimes {
 public:
  /**
   * @param map the track
   * @param kinematics the Table 1 parameters
   * @param depots the depot stations; slot i of time() is depots[i]
   * @param model where the times come from
   * @throw std::invalid_argument on invalid kinematics
   * @throw std::out_of_range when a depot is not a station of the map
   */
  TravelTimes(const track::TrackMap& map, const track::Kinematics& kinematics,
              std::vector<common::StationIndex> depots,
              TravelTimeModel model = TravelTimeModel::LowerBound);

  /**
   * Travel time between depot slot `depot` and `station`, either way.
   * @param depot a slot, < depotCount()
   * @param station a station index of the map
   * @return seconds, kInfiniteTime when no route joins them
   */
  common::Duration time(std::size_t depot, common::StationIndex station) const;

  std::size_t depotCount() const { return depots_.size(); }
  common::StationIndex depot(std::size_t slot) const { return depots_[slot]; }
  TravelTimeModel model() const { return model_; }

 private:
  TravelTimeModel model_;
  std::vector<common::StationIndex> depots_;
  std::size_t stations_ = 0;
  /// Per slot, per station; LowerBound: filled at construction, Fastest: NaN until asked.
  mutable std::vector<std::vector<common::Duration>> times_;
  std::shared_ptr<const routing::ClassicDijkstra> fastest_;
};

}  // namespace rail_planner::tasks
