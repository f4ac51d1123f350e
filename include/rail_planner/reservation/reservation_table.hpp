#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <unordered_map>
#include <vector>

#include "rail_planner/common/types.hpp"
#include "rail_planner/timing/closure.hpp"
#include "rail_planner/timing/itinerary.hpp"
#include "rail_planner/timing/window_model.hpp"
#include "rail_planner/track/kinematics.hpp"
#include "rail_planner/track/track_map.hpp"

namespace rail_planner::reservation {

/// Why a station zone is held.
enum class HoldKind : std::uint8_t {
  Visit,     ///< a window of a reserved itinerary (open-ended when parked at its goal)
  Standing,  ///< holdStation(): a robot standing there, not yet planned
  Closure    ///< closed track (ERRATA 10): admits no one
};

/// One hold of a station zone during [t_in, t_out] (t_out may be kInfiniteTime).
struct StationHold {
  common::RobotId robot = -1;  ///< the robot, or the closure's cause (-1 for none)
  common::Time t_in = 0.0;
  common::Time t_out = 0.0;
  HoldKind kind = HoldKind::Visit;
  /// Maintained by the table: the latest t_out among this hold and all holds
  /// sorted before it (lets gaps be found with one binary search even when
  /// holds overlap, e.g. a closure laid over existing windows).
  common::Time latest_out = 0.0;
};

/// One robot on the open part of a segment, in one direction, during [enter, exit].
struct SegmentPassage {
  common::RobotId robot = -1;
  common::Time enter = 0.0;  ///< front leaves the zone it comes from: t_out(from) − L_a/v
  common::Time exit = 0.0;   ///< rear enters the zone it goes to:    t_in(to) + L_a/v
  /// Maintained by the table: the latest exit among this passage and all sorted before it.
  common::Time latest_exit = 0.0;
};

/// A free stretch of a station zone: a robot may hold the zone during any
/// [t_in, t_out] with start <= t_in and t_out <= end (windows may touch).
struct SafeInterval {
  common::Time start = -common::kInfiniteTime;
  common::Time end = common::kInfiniteTime;
  friend bool operator==(const SafeInterval& a, const SafeInterval& b) {
    return a.start == b.start && a.end == b.end;
  }
};

/**
 * Who holds which piece of track when: the shared state that prioritized
 * planning plans against (DESIGN.md "Semantics that must be exact").
 *
 * Per station: holds sorted by t_in (one robot at a time; touching windows are
 * allowed, a positive overlap is a conflict). Per segment and direction:
 * passages sorted by entry. A segment admits a passage [enter, exit] in a
 * direction when (1) no passage of the opposite direction meets it (closed
 * intervals: even two zero-length passages at the same instant conflict, which
 * is the MAPF swap), (2) the same direction never has more than
 * Kinematics::segmentCapacity(L) passages at once (positive overlap counts),
 * (3) first in, first out: nobody who entered earlier leaves later, and (4) no
 * closure of the segment meets it.
 *
 * Every query is logarithmic in the reservations of the resource asked about
 * (binary searches over sorted vectors, plus O(capacity) neighbours); nothing
 * scans the fleet. A plain value type: copying it snapshots the state. It
 * refers to the TrackMap it was built for, which must outlive it.
 *
 * The table stores what it is given: reserve() does not check the itinerary
 * against the others (that is the planner's job, and validation::validate()
 * is the independent check). The capacity test assumes the passages already
 * stored obey FIFO, as conflict-free plans do.
 */
class ReservationTable {
 public:
  /// Clearance the queries keep where touching is forbidden (opposite
  /// directions, closures): far above the validator's 1e-9 s tolerance,
  /// far below any kinematic term.
  static constexpr common::Duration kClearance = 1e-6;

  /**
   * @param map the track; referenced, must outlive the table
   * @param kinematics window terms and segment capacities
   * @throw std::invalid_argument when kinematics.problems() is not empty
   */
  ReservationTable(const track::TrackMap& map, const track::Kinematics& kinematics);

  const track::TrackMap& map() const { return *map_; }
  const timing::WindowModel& windowModel() const { return model_; }

  // ---------------------------------------------------------------- updates --

  /**
   * Reserves every station window of an itinerary and the segment occupancies
   * that follow from it (ERRATA 6; the pass kinds come from the route).
   * @param itinerary consecutive adjacent stations with t_in <= t_out; an
   *        empty itinerary reserves nothing
   * @throw std::out_of_range on a station index outside the map
   * @throw std::invalid_argument when two consecutive visits are not joined,
   *        or a time is NaN or a window ends before it starts
   */
  void reserve(const timing::Itinerary& itinerary);

  /**
   * Holds a station open-ended for a robot that stands there (not yet
   * planned, or faulted): nobody may pass it from `from` on until release().
   * @param robot the standing robot
   * @param station where it stands
   * @param from since when it stands there
   * @throw std::out_of_range on a bad station index; std::invalid_argument on a NaN time
   */
  void holdStation(common::RobotId robot, common::StationIndex station, common::Time from);

  /**
   * Closes a station or a segment during [from, until) for everyone (the
   * closure's cause included: a faulted robot does not move).
   * @throw std::out_of_range on a bad index; std::invalid_argument when from is
   *        NaN or until < from
   */
  void addClosure(const timing::Closure& closure);

  /**
   * Removes the closures caused by one robot (a cleared fault).
   * @return how many closures were removed
   */
  std::size_t removeClosures(common::RobotId cause);

  /**
   * Removes every window, passage and standing hold of a robot (not its closures).
   * @return true when the robot had any
   */
  bool release(common::RobotId robot);

  /// True when the robot has any window, passage or standing hold.
  bool hasReservations(common::RobotId robot) const { return robots_.count(robot) != 0; }

  // ---------------------------------------------------------------- queries --

  /// All holds of a station sorted by t_in (unchecked index: hot path).
  const std::vector<StationHold>& stationHolds(common::StationIndex station) const {
    return stations_[station];
  }

  /**
   * The safe (free) intervals of a station that overlap [from, until], in time order.
   * @throw std::out_of_range on a bad station index
   */
  std::vector<SafeInterval> safeIntervals(common::StationIndex station,
                                          common::Time from = -common::kInfiniteTime,
                                          common::Time until = common::kInfiniteTime) const;

  /// Number of gaps of a station (holds + 1); gap i lies before hold i. Some
  /// gaps are empty (start > end) where holds overlap. Unchecked index.
  std::size_t gapCount(common::StationIndex station) const {
    return gap_keys_[station].size() + 1;
  }
  /// Gap i of a station: [latest t_out of holds 0..i-1, t_in of hold i]. Unchecked.
  SafeInterval gap(common::StationIndex station, std::size_t i) const {
    const auto& keys = gap_keys_[station];
    return SafeInterval{i == 0 ? -common::kInfiniteTime : keys[i - 1].latest_out,
                        i == keys.size() ? common::kInfiniteTime : keys[i].t_in};
  }
  /// The first gap of a station whose end is at or after t (O(log holds)). Unchecked.
  std::size_t firstGapEndingAfter(common::StationIndex station, common::Time t) const;
  /// The gap that contains time t (start <= t <= end), if t is free. Unchecked.
  std::optional<std::size_t> gapContaining(common::StationIndex station, common::Time t) const;

  /// Whether [t_in, t_out] is free at a station (touching allowed).
  /// @throw std::out_of_range on a bad station index
  bool isStationFree(common::StationIndex station, common::Time t_in, common::Time t_out) const;

  /**
   * Who holds a station for ever (an open-ended window, a standing robot or a
   * closure without end), if anyone: such a station can never be a goal.
   * @return the robot (or closure cause) whose hold never ends, the first if several
   * @throw std::out_of_range on a bad station index
   */
  std::optional<StationHold> permanentHold(common::StationIndex station) const;

  /// The passages of a segment in the direction leaving `from`, sorted by
  /// entry. @throw std::out_of_range / std::invalid_argument on a bad segment / end
  const std::vector<SegmentPassage>& passages(common::SegmentIndex segment,
                                              common::StationIndex from) const;

  /**
   * The earliest time in [earliest, latest] at which a robot may enter a
   * segment from `from` and occupy it for `duration` (opposite-free, within
   * capacity, FIFO, no closure). Jumps from conflict to conflict, so the cost
   * is logarithmic in the segment's passages per conflict passed.
   * @param segment the segment (unchecked: hot path)
   * @param from the end it is entered from; must be an end of the segment
   * @param earliest first admissible entry time
   * @param latest last admissible entry time (may be kInfiniteTime)
   * @param duration exit − enter, >= 0
   * @return the entry time, or nullopt when there is none in the range
   */
  std::optional<common::Time> earliestSegmentEntry(common::SegmentIndex segment,
                                                   common::StationIndex from,
                                                   common::Time earliest, common::Time latest,
                                                   common::Duration duration) const;

  /// Whether a passage [enter, exit] of a segment leaving `from` is admissible now.
  /// @throw std::out_of_range / std::invalid_argument on a bad segment / end
  bool canEnterSegment(common::SegmentIndex segment, common::StationIndex from,
                       common::Time enter, common::Time exit) const;

  /// Same-direction capacity of a segment: min(max_robots_per_segment, floor(L/L_n)).
  int segmentCapacity(common::SegmentIndex segment) const { return segments_[segment].capacity; }

  /// The closures added and not removed, in the order added.
  const std::vector<timing::Closure>& closures() const { return closures_; }

  /// Number of robots with reservations or standing holds.
  std::size_t robotCount() const { return robots_.size(); }
  /// Number of station holds (closures included).
  std::size_t holdCount() const { return hold_count_; }
  /// Number of segment passages.
  std::size_t passageCount() const { return passage_count_; }

 private:
  struct PassageKey {
    common::SegmentIndex segment;
    std::uint8_t direction;
    common::Time enter;
  };
  struct StationKey {
    common::StationIndex station;
    common::Time t_in;
  };
  struct RobotRecord {
    std::vector<StationKey> holds;
    std::vector<PassageKey> passages;
  };
  struct SegmentClosure {
    common::Time from;
    common::Time until;
  };
  /// What the gap queries read of a hold, 16 bytes (a StationHold is 40):
  /// the planner's binary searches then touch fewer cache lines.
  struct GapKey {
    common::Time t_in;
    common::Time latest_out;
  };

  /// One direction of a segment: the passages sorted by entry and, parallel
  /// to them, their entry times (8 bytes an entry, not the 32 of a
  /// SegmentPassage: the binary searches touch fewer cache lines). Both in
  /// one struct and the two directions of a segment side by side, so a
  /// segment query reads its four vector headers from two cache lines.
  struct Lane {
    std::vector<SegmentPassage> passages;
    std::vector<common::Time> enters;
  };
  /// What a segment query needs of the segment, in 8 bytes.
  struct SegmentInfo {
    common::StationIndex a;
    int capacity;
  };

  std::uint8_t directionOf(common::SegmentIndex segment, common::StationIndex from) const {
    return from == segments_[segment].a ? 0 : 1;
  }
  void insertHold(common::StationIndex station, const StationHold& hold);
  /// Erases hold `index` of a station (and its gap key), keeping latest_out.
  void eraseHoldAt(common::StationIndex station, std::size_t index);
  /// Recomputes latest_out of a station's holds and gap keys from `from` on.
  void refreshLatestOut(common::StationIndex station, std::size_t from);
  void eraseHold(common::StationIndex station, common::Time t_in, common::RobotId robot,
                 HoldKind kind);
  void insertPassage(common::SegmentIndex segment, std::uint8_t direction,
                     const SegmentPassage& passage);
  void erasePassage(const PassageKey& key, common::RobotId robot);
  void rebuildSegmentClosures();

  const track::TrackMap* map_;
  timing::WindowModel model_;
  std::vector<std::vector<StationHold>> stations_;
  std::vector<std::vector<GapKey>> gap_keys_;       // per station, parallel to stations_
  std::vector<Lane> lanes_;  // 2 per segment: [2s] a→b, [2s+1] b→a
  std::vector<SegmentInfo> segments_;
  std::vector<timing::Closure> closures_;
  std::unordered_map<common::SegmentIndex, std::vector<SegmentClosure>> segment_closures_;
  std::unordered_map<common::RobotId, RobotRecord> robots_;
  std::size_t hold_count_ = 0;
  std::size_t passage_count_ = 0;
};

}  // namespace rail_planner::reservation
