#pragma once

#include <cstdint>
#include <optional>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "rail_planner/common/geometry.hpp"
#include "rail_planner/common/types.hpp"
#include "rail_planner/session/execution_monitor.hpp"
#include "rail_planner/timing/itinerary.hpp"
#include "rail_planner/track/kinematics.hpp"
#include "rail_planner/track/track_map.hpp"

namespace rail_planner::sim {

/// What a simulated robot is doing.
enum class MotionMode {
  Idle,     ///< no reservation yet: it stands at its start station
  Driving,  ///< moving along its reservation
  Waiting,  ///< stopped where its reservation has it wait (or parked at its goal)
  Delayed,  ///< stopped by an injected delay
  Faulted   ///< broken down: stopped until repaired
};

/// "idle", "driving", "waiting", "delayed", "faulted".
const char* toString(MotionMode mode);

/// The options of a MotionModel.
struct MotionOptions {
  /// Standard deviation of the relative speed error: each advance() drives at
  /// (1 + σ·N(0, 1)) times the planned speed, clamped to [0.5, 1.5]. 0: exact.
  double speed_noise = 0.0;
  /// Seed of the speed noise (the same seed gives the same run).
  std::uint64_t seed = 1;
  /// Behind its windows by more than this (s, > 0) is late (the execution monitor's rule).
  double late_tolerance_s = 2.0;
};

/// Where a robot is and how it does against its reservation, at one instant.
struct MotionState {
  common::Time time = 0.0;
  MotionMode mode = MotionMode::Idle;
  /// Its centre is in the zone of this station (within L_n / 2 of it); else kNoStation.
  common::StationIndex station = common::kNoStation;
  /// Otherwise on this segment, driving from `from` to `to`, its centre
  /// `offset_m` metres past `from` (kNoSegment while at a station).
  common::SegmentIndex segment = common::kNoSegment;
  common::StationIndex from = common::kNoStation;
  common::StationIndex to = common::kNoStation;
  double offset_m = 0.0;
  /// Where its centre is, along its reservation's route (0 without one).
  double arc_length_m = 0.0;
  /// The point in the plane (on the straight line between the stations).
  common::Point2 point_m = common::Point2::Zero();
  /// Speed over the last advance, m/s, >= 0.
  double speed_mps = 0.0;
  /// Its schedule delay against the reservation (session::ExecutionMonitor:
  /// > 0 behind, 0 within half a station zone of the plan); 0 without one.
  common::Duration delay_s = 0.0;
  /// Behind its windows by more than MotionOptions::late_tolerance_s.
  bool late = false;
  /// It is at the end of its reservation's route.
  bool arrived = false;
  /// False while it drives into the first station of a reservation that
  /// starts there (its segment is not on the reservation's route).
  bool on_route = true;

  /// The position in the session's form (a station, or a segment and an offset from its station a).
  /// @param map the track the state was made on
  /// @return the position
  session::RailPosition railPosition(const track::TrackMap& map) const;
};

/**
 * How a robot drives its reservation with the Table 1 kinematics: the one
 * motion model that a robot process and a simulator share (no ROS, no LCM).
 *
 * The reservation's motion, as arc length s of the robot's centre along its
 * route against time, follows its windows exactly (with h = (L_n + L_a) / 2,
 * the centre's distance from a station when the body touches its zone): at
 * visit i (station at s_i) the centre is at s_i − h at t_in (front enters),
 * at s_i from t_in + pass/2 to t_out − pass/2 (the pass without waiting: v_s
 * straight, v_g in a turn), at s_i + h at t_out (rear leaves), and drives
 * the gap between zones at v_s; at the start it stands at s_0 until
 * t_out − t_0, at the goal it is centred from t_in + t_e on. So its body is
 * in a station's zone exactly during its window there, and on the open
 * segment exactly during the segment occupancy the validator checks.
 *
 * The robot drives each piece at the planned speed times its speed noise, but
 * never gets ahead of the plan: s(t) = min(where it would be driving freely,
 * where the plan has it at t). So without noise, delays or faults it follows
 * the plan exactly, stopping where the plan waits; a robot that fell behind
 * catches up only by cutting the plan's waits short, never by driving faster.
 * An injected delay or a fault stops it where it is. Lateness is the
 * session's execution monitor's verdict on its arc length.
 *
 * A new reservation replaces the old one at the robot's current place: the
 * nearest point of the new route to where the new plan has it then (a route
 * may pass a segment twice); a robot at a station, or near one (its centre
 * within h of it) while the new route does not use its segment, or uses it
 * only far from where the plan has the robot (its history), is placed at
 * that station. A robot on a segment whose new route starts at the station it
 * is driving into (the coordinator plans a robot from there) drives up at v_s
 * so that its body touches that zone at the first visit's t_in (when the
 * window opens: the robot before it may hold the zone until then), is
 * centred t_e later and leaves as from a start, its rear out at t_out (a
 * window shorter than t_e + t_0 is driven through evenly). A reservation whose
 * route does not pass where the robot is gets refused, and the robot keeps
 * the one it drives.
 */
class MotionModel {
 public:
  /**
   * @param map the track (referenced; must outlive the model)
   * @param kinematics the robot's Table 1 kinematics
   * @param start the station it stands at
   * @param t0 the time it stands there from
   * @param options speed noise, seed, late tolerance
   * @throw std::invalid_argument on invalid kinematics, a non-finite t0, a
   *        speed noise that is not finite and in [0, 0.5], or a late tolerance
   *        that is not finite and > 0
   * @throw std::out_of_range on a start station outside the map
   */
  MotionModel(const track::TrackMap& map, const track::Kinematics& kinematics, common::StationIndex start,
              common::Time t0, const MotionOptions& options = {});

  /**
   * Drives the reservation from time t on (advances to t first).
   * @param itinerary the reservation (visits in driving order, t_out may be kInfiniteTime at the end)
   * @param t now
   * @return nullopt when taken, else why it was refused (the robot keeps its
   *         reservation): no visits, stations not joined, times that go back,
   *         or a route that does not pass where the robot is
   * @throw std::invalid_argument when t is before the model's time or not finite
   */
  std::optional<std::string> setReservation(const timing::Itinerary& itinerary, common::Time t);

  /**
   * Drives on until time t.
   * @param t now, >= the model's time
   * @throw std::invalid_argument when t is before the model's time or not finite
   */
  void advanceTo(common::Time t);

  /**
   * Stops it for `duration` seconds from t (advances to t first); a delay
   * injected while one runs extends it.
   * @param t now
   * @param duration > 0
   * @throw std::invalid_argument on a bad time (as advanceTo) or a duration that is not finite and > 0
   */
  void delay(common::Time t, common::Duration duration);

  /**
   * It breaks down at t (advances to t first): stopped until repair().
   * @param t now
   * @throw std::invalid_argument on a bad time (as advanceTo)
   */
  void fault(common::Time t);

  /**
   * It is repaired at t and drives on from where it stopped, behind its plan.
   * @param t now
   * @throw std::invalid_argument on a bad time (as advanceTo)
   */
  void repair(common::Time t);

  /**
   * The first visit of its reservation whose station zone its front has not
   * entered yet (its centre is at least h = (L_n + L_a) / 2 before the station).
   * @return the visit's index, or nullopt without a reservation or once it
   *         has entered every zone of its route
   */
  std::optional<std::size_t> nextEntry() const;

  /**
   * A stop line (the pass order: a robot enters a station only after its
   * predecessors there have left): from now on its front stops at the zone
   * of visit `visit` of its reservation (its centre h before the station)
   * until the stop line is moved or lifted. A line at a zone its front has
   * entered already stops nothing. A new reservation lifts it.
   * @param visit the visit's index, or nullopt: no stop line
   * @throw std::out_of_range on an index beyond the reservation's visits (or any without one)
   */
  void holdBefore(std::optional<std::size_t> visit);
  /// @return the visit of the stop line (nullopt: none)
  std::optional<std::size_t> heldBefore() const { return hold_; }
  /// @return whether its front is at the stop line (stopped there, or about to be)
  bool atStopLine() const;

  /// @return where it is now and how it does against its reservation
  MotionState state() const;

  /**
   * How much later than its reservation it makes the next instant the plan
   * has it move on, if it stands `stand_s` seconds where it is and then
   * drives on at the planned speeds without stopping: its rear leaving the
   * station zone its body is in (the visit's t_out), or, between zones, its
   * front entering the next one (t_in), or, in the goal's zone, its centre
   * arriving. 0 without a reservation, when it can make that instant, or at
   * the end. So a robot held short of a station centre where its plan
   * dwells is late only by what the dwell cannot absorb, not by the dwell
   * (how long ago the plan had it where it is, which is never less). It
   * counts neither the rest of a running delay, nor a fault, nor a stop
   * line beyond `stand_s`. Unlike MotionState::delay_s (the execution
   * monitor's verdict, which allows half a station zone in space) this
   * allows nothing.
   * @param stand_s how long it stands first (a delay it is about to take), >= 0
   * @return the lag, s, >= 0
   * @throw std::invalid_argument on a stand_s that is not finite and >= 0
   */
  common::Duration lag(common::Duration stand_s = 0.0) const;

  bool faulted() const { return faulted_; }
  bool hasReservation() const { return itinerary_.has_value(); }
  /// @return the reservation it drives (nullopt before the first)
  const std::optional<timing::Itinerary>& reservation() const { return itinerary_; }
  common::Time time() const { return time_; }

 private:
  /// h = (L_n + L_a) / 2: how far from a station its centre is when its body touches the zone.
  double zoneReach() const { return 0.5 * (kinematics_.station_zone_m + kinematics_.robot_length_m); }
  void checkTime(common::Time t, const char* where) const;
  /// The station its centre is at, when it is exactly at one (or has no legs to be on).
  std::optional<common::StationIndex> exactStation() const;

  const track::TrackMap* map_;
  track::Kinematics kinematics_;
  MotionOptions options_;
  session::ExecutionMonitor monitor_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> noise_{0.0, 1.0};

  common::StationIndex start_;
  common::Time time_;
  /// One driven segment of the route, as arc lengths of the centre.
  struct Leg {
    common::SegmentIndex segment = common::kNoSegment;
    common::StationIndex from = common::kNoStation;
    common::StationIndex to = common::kNoStation;
    double s_begin_m = 0.0;
    double s_end_m = 0.0;
  };
  /// The plan's motion: (time, arc length) knots, both non-decreasing.
  struct Trajectory {
    std::vector<std::pair<common::Time, double>> knots;
    std::vector<Leg> legs;
    std::vector<double> visit_s_m;  ///< arc length of each visit's station
    double length_m = 0.0;
    /// Arc length the plan has at t.
    double at(common::Time t) const;
    /// The last time the plan has the centre at or before s (+inf: up to the end).
    common::Time lastAtOrBefore(double s_m) const;
    /// The first time the plan has the centre at or beyond s (+inf: never).
    common::Time firstAtOrBeyond(double s_m) const;
    /// The plan's time from s = from to s = to without its waits (driving at the planned speeds).
    common::Duration drivingTime(double from_m, double to_m) const;
    /// The planned speed where the centre is at s (skipping waits), 0 at the end.
    double speedAt(double s_m) const;
  };
  /// @return the trajectory of an itinerary, or why it is not drivable
  std::optional<Trajectory> trajectoryOf(const timing::Itinerary& itinerary, std::string& why) const;
  const Leg& legAt(double s_m) const;

  std::optional<timing::Itinerary> itinerary_;
  std::optional<Trajectory> route_;
  double s_ = 0.0;
  double speed_ = 0.0;
  bool faulted_ = false;
  common::Time delayed_until_ = -common::kInfiniteTime;
  std::optional<std::size_t> hold_;  ///< the visit whose zone its front stops before
};

}  // namespace rail_planner::sim
