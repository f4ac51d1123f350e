#pragma once

#include <array>
#include <cstddef>
#include <map>
#include <string>
#include <tuple>
#include <vector>

#include "rail_planner/common/types.hpp"
#include "rail_planner/track/kinematics.hpp"
#include "rail_planner/track/track_map.hpp"

namespace rail_planner::sim {

/// Where a robot's centre really is (MotionState's fields), whatever its plan says.
struct TruePosition {
  common::RobotId robot = 0;
  /// Its centre is within L_n / 2 of this station (else kNoStation).
  common::StationIndex station = common::kNoStation;
  /// Otherwise on this segment, heading from `from` to `to`, `offset_m` past `from`.
  common::SegmentIndex segment = common::kNoSegment;
  common::StationIndex from = common::kNoStation;
  common::StationIndex to = common::kNoStation;
  double offset_m = 0.0;
};

/// What physical rule two or more robots break.
enum class SafetyKind {
  Zone,     ///< two robots' bodies in one station zone
  HeadOn,   ///< two robots on one segment heading opposite ways
  Capacity  ///< more robots on a segment than it holds (min(max_robots_per_segment, floor(L / L_n)))
};

/// "zone", "head_on", "capacity".
const char* toString(SafetyKind kind);

/// One violation: from the first check that saw it to the last (one count per episode).
struct SafetyViolation {
  SafetyKind kind = SafetyKind::Zone;
  std::vector<common::RobotId> robots;  ///< ascending
  common::StationIndex station = common::kNoStation;  ///< Zone
  common::SegmentIndex segment = common::kNoSegment;  ///< HeadOn, Capacity
  common::Time first_seen = 0.0;
  common::Time last_seen = 0.0;
  /// "zone: robots 3 and 7 at station 12 from 10.000 s to 11.000 s"
  std::string describe(const track::TrackMap& map) const;
};

/**
 * Physical safety from the robots' true positions, independent of the
 * reservations and the planner: it knows only the track, the robot length
 * L_a and the zone length L_n. A robot's body spans L_a around its centre,
 * so it is in a station's zone while its centre is within (L_n + L_a) / 2 of
 * the station (the windows of Table 1 are defined so). At each check:
 *  - **zone**: two robots' bodies in one station zone;
 *  - **head-on**: two robots whose centres are on one segment (outside the
 *    zones) and whose headings are opposite;
 *  - **capacity**: more centres on one segment than it holds.
 * A violation that persists over consecutive checks counts once (an
 * episode); checks are as fine as the simulator samples.
 */
class SafetyChecker {
 public:
  /**
   * @param map the track (referenced; must outlive the checker)
   * @param kinematics L_n, L_a and the segment cap
   */
  SafetyChecker(const track::TrackMap& map, const track::Kinematics& kinematics);

  /**
   * Checks the fleet at one instant.
   * @param t the time (not before the last check)
   * @param positions every robot's true position
   * @return the violations that start at this check
   * @throw std::out_of_range on a station or segment outside the map
   */
  std::vector<SafetyViolation> check(common::Time t, const std::vector<TruePosition>& positions);

  /**
   * The station zones a body at `p` is in, by the rule check() applies: its
   * station, or an end of its segment within (L_n + L_a) / 2 of its centre.
   * @return up to two stations; unused places are kNoStation
   * @throw std::out_of_range on a station or segment outside the map
   */
  std::array<common::StationIndex, 2> zonesOf(const TruePosition& p) const;

  /// Every violation so far, in the order they started.
  const std::vector<SafetyViolation>& violations() const { return violations_; }
  std::size_t count() const { return violations_.size(); }
  std::size_t checks() const { return checks_; }

 private:
  using Key = std::tuple<int, std::size_t, std::vector<common::RobotId>>;
  void found(common::Time t, SafetyViolation v, std::map<Key, std::size_t>& now_active,
             std::vector<SafetyViolation>& fresh);

  const track::TrackMap* map_;
  track::Kinematics kinematics_;
  std::map<Key, std::size_t> active_;  ///< violations seen at the last check → index in violations_
  std::vector<SafetyViolation> violations_;
  std::size_t checks_ = 0;
};

}  // namespace rail_planner::sim
