#pragma once

// The fleet as the coordinator holds it: one record per robot (its request,
// status, plan, the route it means to drive, a stop on open track), the
// reservation table of everyone's plans and the closures, and what follows
// from them at a time: where a robot is, what of its plan can no longer
// change, where it stops. No decisions here: those are the rule's
// (coordination_rule) and the cascade's (cascade).
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "coordination/internal/coordination_rule.hpp"
#include "coordination/internal/event_messages.hpp"
#include "coordination/internal/horizon_policy.hpp"
#include "rail_planner/coordination/conflict_detector.hpp"
#include "rail_planner/coordination/coordinator_options.hpp"
#include "rail_planner/coordination/delay_waiting.hpp"
#include "rail_planner/coordination/types.hpp"
#include "rail_planner/reservation/reservation_table.hpp"
#include "rail_planner/timing/closure.hpp"
#include "rail_planner/timing/itinerary.hpp"
#include "rail_planner/timing/window_model.hpp"
#include "rail_planner/track/kinematics.hpp"
#include "rail_planner/track/track_map.hpp"

namespace rail_planner::routing {
class ClassicDijkstra;
class NodeOccupancy;
}  // namespace rail_planner::routing
namespace rail_planner::planning {
class TimeWindowPlanner;
}

namespace rail_planner::coordination::internal {

/// One robot as the coordinator knows it.
struct RobotRecord {
  Request request;
  /// Since when it stands at its start (its first visit's t_in): it is
  /// there, holding the zone, before its release too. coordinate(): the
  /// plan's start (the earliest release), like FleetPlanner's epoch;
  /// addRequest(): when it appears; adopt(): its plan's first visit.
  common::Time standing_since = 0.0;
  int priority = 1;  ///< effective: 0 while faulted
  RobotStatus status = RobotStatus::Planned;
  Strategy strategy = Strategy::Initial;
  timing::Itinerary itinerary;
  std::vector<timing::Itinerary> pieces;             ///< earlier pieces (a stop on a segment)
  std::vector<common::StationIndex> intended_route;  ///< the whole route it means to drive
  common::StationIndex late_station = common::kNoStation;  ///< robotLate(): it may not leave there before
  common::Time late_until = -common::kInfiniteTime;
  /// The pass its plan had at late_station when late_until was reckoned.
  timing::PassKind late_pass = timing::PassKind::Straight;
  // A stop on open track (fault or stranded): where it drives on to, how long it still needs.
  bool stopped_on_segment = false;
  common::StationIndex stop_next = common::kNoStation;
  common::SegmentIndex stop_segment = common::kNoSegment;
  common::Duration stop_remaining = 0.0;
  common::Time stop_time = 0.0;
  common::Time stop_closure_from = 0.0;  ///< from when its segment is closed (robots ahead drive off first)
  /// Stopped (at a reported place) with its rear still in the zone it came
  /// from: that station, and how long it drives on before its rear is out.
  common::StationIndex stop_behind = common::kNoStation;
  common::Duration stop_behind_clear = 0.0;
  common::RobotId stranded_by = -1;

  /// It can no longer change its plan (faulted, stranded, without a route).
  bool fixed() const {
    return status == RobotStatus::Faulted || status == RobotStatus::Stranded || status == RobotStatus::NoRoute;
  }
};

/// The order robots are coordinated in: priority, then id (smaller first).
using Rank = std::pair<int, common::RobotId>;

/// Where a robot stands at a time: the index of the visit whose zone it is
/// in with its front not yet out, or that it is driving into.
struct Position {
  std::size_t index = 0;
  Anchor anchor;
  common::Time commit_until = 0.0;  ///< the least it holds the anchor zone
  bool at_goal = false;
};

/// A robot stopped where it is (FleetState::stopAt()): its plan up to there
/// and the track its body closes.
struct Stop {
  timing::Itinerary itinerary;
  std::vector<timing::Closure> closures;
};

struct FleetState {
  FleetState(const track::TrackMap& map, const track::Kinematics& kinematics, CoordinatorOptions options);

  const track::TrackMap* map;
  track::Kinematics kinematics;
  CoordinatorOptions options;
  timing::WindowModel model;
  ConflictDetector detector;
  EventMessages text;
  HorizonPolicy horizon;
  reservation::ReservationTable table;
  reservation::ReservationTable empty_table;  ///< for unobstructed timings
  std::shared_ptr<routing::ClassicDijkstra> dijkstra;
  std::shared_ptr<planning::TimeWindowPlanner> planner;
  std::shared_ptr<routing::NodeOccupancy> occupancy;
  std::map<common::RobotId, RobotRecord> robots;
  common::Time now = -common::kInfiniteTime;  ///< the last event's time
  FallbackFigures fallback_totals;            ///< the config-space fallback, summed over the calls
  LateFigures late_totals;                    ///< robotLate()'s choices, summed over the calls

  // ----------------------------------------------------------- records ----

  Rank rank(const RobotRecord& r) const { return {r.priority, r.request.robot}; }
  Rank rank(common::RobotId id) const { return rank(robots.at(id)); }
  /// @throw std::invalid_argument "[Coordinator::<method>] unknown robot N"
  RobotRecord& record(common::RobotId id, const char* method);
  std::string sid(common::StationIndex s) const { return text.station(s); }
  /// Every robot's itinerary by id, earlier pieces first.
  std::vector<timing::Itinerary> itineraries() const;
  /// Whether the event time may move to t (finite, never back), changing nothing.
  /// @throw std::invalid_argument
  void checkTime(common::Time t, const char* method) const;
  /// The event time moves to t (finite, never back). @throw std::invalid_argument
  void advance(common::Time t, const char* method);

  // ---------------------------------------------------------- planning ----

  /// A new planner whose occupancy weights come from `routes`.
  void ensurePlanner(const std::vector<std::vector<common::StationIndex>>& routes);
  /// A planner without occupancy weights when there is none yet.
  void ensurePlanner();
  /// What the coordination rule works with (the planner must exist).
  RuleContext ruleContext() const;
  /// An itinerary's metrics (weighted by the planner's occupancy).
  void fill(timing::Itinerary& itinerary, common::Time release) const;

  // ---------------------------------- the table, through the horizon ----

  bool isHeld(common::RobotId id) const;
  auto heldRobot() const {
    return [this](common::RobotId id) { return isHeld(id); };
  }
  /// The part of an itinerary the table holds (HorizonPolicy::cut()).
  timing::Itinerary window(const timing::Itinerary& itinerary) const;
  void reserve(const timing::Itinerary& itinerary);
  /// The conflicts of a plan against the table, within the window.
  std::vector<Conflict> conflictsWith(const timing::Itinerary& itinerary) const;
  /// Whether two plans conflict, within the window.
  bool plansMeet(const timing::Itinerary& a, const timing::Itinerary& b) const;
  /// The ConflictDetector over a set of plans and the closures, within the window.
  std::vector<Conflict> detectAll(std::vector<timing::Itinerary> itineraries) const;
  /// Its plan leaves the table but for what it can no longer change (at its
  /// start window when `initial`): it is about to be re-coordinated.
  void park(const RobotRecord& r, common::Time t, bool initial);

  // --------------------------------------------------------- positions ----

  /// The Table 1 timing of a route from a standing start, no regard to others.
  timing::Itinerary unobstructed(const RobotRecord& r, const Anchor& anchor,
                                 const std::vector<common::StationIndex>& route) const;
  /// Standing at its start since standing_since, free to leave from its release.
  Anchor startAnchor(const RobotRecord& r) const;
  Position position(const RobotRecord& r, common::Time t) const;
  /// What of a robot's itinerary can no longer change at `t`.
  timing::Itinerary committed(const RobotRecord& r, common::Time t) const;
  /// The route it means to drive from its position on.
  std::vector<common::StationIndex> routeFrom(const RobotRecord& r, const Position& p) const;
  /// An open-ended hold at the anchor: it stays where it is.
  timing::Itinerary holdAt(const RobotRecord& r, const Anchor& anchor) const;
  /// Standing at its start from standing_since until a start pass after its release.
  timing::Itinerary startWindow(const RobotRecord& r) const;

  // ------------------------------------------------------------- stops ----

  /// The earliest time >= `earliest` at which a robot may come into `station`
  /// and stay at least a start pass (for good when `park`: it is its goal);
  /// nullopt when the station is held for good (held_for_good: a held robot
  /// standing there counts as standing for good).
  std::optional<common::Time> firstFreeArrival(common::StationIndex station, common::Time earliest, bool park,
                                               bool held_for_good = false) const;
  /// From when a segment may be closed behind a robot that stops on it at `t`:
  /// robots ahead of it in its direction (they entered first) drive off first.
  common::Time closureStart(common::SegmentIndex segment, common::StationIndex from, common::Time my_enter,
                            common::Time t, common::RobotId robot) const;
  /// Stops a robot where it is at `t`: the itinerary ends there (open-ended in
  /// a zone; at the last station left when on open track) and everything its
  /// body covers is closed from `t` on, with the robot as the cause. Records
  /// the stop on the robot; the table is not changed.
  Stop stopAt(RobotRecord& r, common::Time t) const;
  /// Moves a stop (stopAt() at the same `t`) to where the robot reports it
  /// stands (Coordinator::robotFault()): the closures become what its body
  /// covers there, the stop on open track is recorded from there, and its
  /// itinerary is no longer open-ended where it is not.
  void placeStop(RobotRecord& r, common::Time t, const StopPlace& where, Stop& stop) const;
  /// The robots (other than the cause) whose reservations meet a closure.
  std::vector<common::RobotId> robotsMeeting(const timing::Closure& closure) const;
};

}  // namespace rail_planner::coordination::internal
