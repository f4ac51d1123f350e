#pragma once

#include <optional>
#include <string>
#include <unordered_map>
#include <vector>

#include "rail_planner/common/types.hpp"
#include "rail_planner/track/kinematics.hpp"
#include "rail_planner/track/station.hpp"

namespace rail_planner::track {

/// A neighbour of a station: the segment to it and the station at its far end.
struct Adjacent {
  common::SegmentIndex segment = common::kNoSegment;
  common::StationIndex station = common::kNoStation;
  /// False when the segment is one-way towards this station's side: a robot
  /// may not drive from this station to `station` (it may still come the other way).
  bool drivable = true;
};

/// A finding of TrackMap::check(): errors make the map unusable, warnings do not.
struct TrackIssue {
  enum class Severity { Warning, Error };
  Severity severity = Severity::Error;
  std::string message;
};

/**
 * The rail network: stations joined by single-lane segments, two-way unless
 * a segment is one-way (SegmentDirection::Forward).
 *
 * Stations and segments are addressed by dense indices (StationIndex,
 * SegmentIndex) for speed; Station::id is the user's number. The map is a
 * plain value type with adjacency lists; routing/ builds its Boost.Graph view
 * from it. (STYLE.md suggests a pimpl here; we keep the adjacency inline
 * because the planners read it in their innermost loop.)
 */
class TrackMap {
 public:
  /// Adds a station.
  /// @param station the station; its id must be new
  /// @return its index
  /// @throw std::invalid_argument on a duplicate id or a non-finite position
  common::StationIndex addStation(const Station& station);

  /// Adds a segment between two existing stations.
  /// @param a, b station indices, a != b, not yet joined
  /// @param length_m the length; nullopt takes the distance between the positions
  /// @param direction Forward: one-way, only from a to b
  /// @return its index
  /// @throw std::out_of_range on a bad index; std::invalid_argument on a self
  ///        loop, a duplicate segment or a non-positive / non-finite length
  common::SegmentIndex addSegment(common::StationIndex a, common::StationIndex b,
                                  std::optional<double> length_m = std::nullopt,
                                  SegmentDirection direction = SegmentDirection::Both);

  std::size_t stationCount() const { return stations_.size(); }
  std::size_t segmentCount() const { return segments_.size(); }

  /// @throw std::out_of_range on a bad index
  const Station& station(common::StationIndex index) const;
  /// @throw std::out_of_range on a bad index
  const Segment& segment(common::SegmentIndex index) const;
  const std::vector<Station>& stations() const { return stations_; }
  const std::vector<Segment>& segments() const { return segments_; }

  /// The neighbours of a station, both ways of every segment at it (unchecked
  /// index: hot path); Adjacent::drivable says whether it may be driven to.
  const std::vector<Adjacent>& neighbours(common::StationIndex index) const {
    return adjacency_[index];
  }

  /// The index of the station numbered `id`, if any.
  std::optional<common::StationIndex> findStation(common::StationId id) const;
  /// @throw std::out_of_range when no station has this id
  common::StationIndex indexOf(common::StationId id) const;

  /// The segment joining a and b, if any.
  std::optional<common::SegmentIndex> findSegment(common::StationIndex a,
                                                  common::StationIndex b) const;

  /// True when a robot may drive from → to: joined by a segment that allows that way.
  bool canDrive(common::StationIndex from, common::StationIndex to) const;

  /// Number of one-way segments (0: the whole map is two-way).
  std::size_t oneWayCount() const { return one_way_count_; }

  /// Heading change in degrees [0, 180] for the pass prev → via → next.
  double headingChangeDeg(common::StationIndex prev, common::StationIndex via,
                          common::StationIndex next) const;
  /// True when the pass prev → via → next changes heading by more than turn_angle_deg.
  bool isTurn(common::StationIndex prev, common::StationIndex via, common::StationIndex next,
              double turn_angle_deg) const {
    return headingChangeDeg(prev, via, next) > turn_angle_deg;
  }

  /// Number of turns along a route of adjacent stations.
  int countTurns(const std::vector<common::StationIndex>& route, double turn_angle_deg) const;

  /// Sum of segment lengths along a route. @throw std::invalid_argument if two
  /// consecutive stations are not joined.
  double routeLength(const std::vector<common::StationIndex>& route) const;

  /// Checks the map against the kinematics: segments shorter than L_a + L_n
  /// are errors (ERRATA 5); isolated stations and a disconnected network are
  /// warnings. Empty when all is well.
  std::vector<TrackIssue> check(const Kinematics& kinematics) const;

  /// Number of connected components (0 for an empty map).
  std::size_t componentCount() const;

 private:
  std::vector<Station> stations_;
  std::vector<Segment> segments_;
  std::vector<std::vector<Adjacent>> adjacency_;
  std::unordered_map<common::StationId, common::StationIndex> index_of_id_;
  std::size_t one_way_count_ = 0;
};

}  // namespace rail_planner::track
