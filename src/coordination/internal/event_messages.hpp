#pragma once

// The English texts of the coordinator: event titles (EventResult::event),
// the reasons of robot changes (RobotChange::why) and of infeasible
// strategies (StrategyFigures::reason). One place, so that the wording can
// change without touching the logic, and the logic reads without the prose.
// Stations are named by their map ids, times in seconds with one decimal.
#include <string>
#include <vector>

#include "rail_planner/common/types.hpp"
#include "rail_planner/timing/closure.hpp"
#include "rail_planner/timing/conflict.hpp"
#include "rail_planner/track/track_map.hpp"

namespace rail_planner::coordination::internal {

/// A time as the texts print it: one decimal, "inf" / "-inf".
std::string formatTime(common::Time t);

/// Builds the texts for one map (referenced; must outlive the object).
class EventMessages {
 public:
  explicit EventMessages(const track::TrackMap& map) : map_(&map) {}

  // ------------------------------------------------------------ places ----

  /// The station's map id.
  std::string station(common::StationIndex s) const;
  /// "station 12", "segment 12-13" or "the track".
  std::string place(const timing::Conflict& c) const;
  /// "station 12" or "segment 12-13".
  std::string resource(const timing::Closure& c) const;
  /// "node conflict with robot 2 at station 12 at 3.5 s" (the others than `robot`).
  std::string conflict(common::RobotId robot, const timing::Conflict& c) const;

  // ------------------------------------------------------ event titles ----

  std::string lateEvent(common::RobotId robot, common::StationIndex where, common::Duration delay,
                        common::Time t) const;
  std::string faultEvent(common::RobotId robot, common::Time t) const;
  std::string faultClearedEvent(common::RobotId robot, common::Time t) const;
  std::string requestEvent(common::RobotId robot, common::StationIndex start, common::StationIndex goal,
                           common::Time t) const;
  std::string removedEvent(common::RobotId robot, common::Time t) const;
  /// windowed: the window moved on to `window_end`; else only the time is recorded.
  std::string horizonEvent(bool windowed, common::Time window_end, common::Time t) const;

  // ---------------------------------------- why the event's robot changed ----

  std::string lateChange(common::StationIndex where, common::Duration delay) const;
  /// A robot behind a late one in the pass order (it keeps route and order).
  std::string behindInOrder(common::RobotId late, common::StationIndex where) const;
  /// What the late robot did, as the robots that yield to it read it.
  std::string lateHappened(common::StationIndex where) const;
  std::string faultChange(const std::vector<timing::Closure>& closed) const;
  std::string faultCause() const { return "its fault was cleared"; }
  std::string faultOfOtherCleared(common::RobotId robot) const;
  std::string newTaskChange(common::StationIndex start) const;
  std::string newTaskHappened() const { return "set off on a new task"; }
  std::string appearsChange(common::StationIndex start, common::Time release) const;
  std::string addedHappened() const { return "was just added"; }
  std::string removedChange() const { return "taken off the track; its reservations are released"; }

  // ------------------------------------------ why another robot changes ----

  /// It meets the event robot's plan: "<conflict> with robot N, which <happened>".
  std::string meetsEventRobot(common::RobotId other, const timing::Conflict& c, common::RobotId robot,
                              const std::string& happened) const;
  /// ... "and has the higher priority".
  std::string yieldsToEventRobot(common::RobotId other, const timing::Conflict& c, common::RobotId robot,
                                 const std::string& happened) const;
  /// It meets a robot that found a plan only against the robots above it.
  std::string yieldsToHigher(common::RobotId other, const timing::Conflict& c, common::RobotId robot) const;
  std::string crossesFault(const timing::Closure& closure, common::RobotId robot) const;
  std::string crossesStranded(const timing::Closure& closure, common::RobotId robot) const;
  std::string drivesThroughStopped(common::RobotId robot, const timing::Conflict& c) const;
  /// on_route: the hold of the cascade ("... on its route"); else a resumed robot's.
  std::string standsInTheWay(common::RobotId robot, common::StationIndex at, bool on_route) const;
  std::string stoppedOnSegment(common::RobotId robot, common::StationIndex from, common::StationIndex to) const;
  std::string withinWindow(common::RobotId robot, const timing::Conflict& c) const;

  // ------------------------------------------------ what the cascade did ----

  std::string brakes(common::RobotId robot, const timing::Conflict& c) const;
  static std::string plannedBeforeLower(const std::string& why);
  /// The hold after `why`: both strategies' reasons, and where it waits.
  std::string held(const std::string& why, const std::string& delay_reason, const std::string& replan_reason,
                   bool evaded, common::StationIndex where) const;
  std::string stuckOnSegment(const std::string& why, common::StationIndex next) const;
  std::string strandedBy(common::RobotId cause) const;
  std::string aheadFreeAgain(common::StationIndex next) const;
  std::string carriesOn(const std::string& reason, bool own, common::StationIndex from) const;
  static std::string retriedHeld() { return "retried: it had no feasible plan"; }
  static std::string retriedAfterBlocked() { return "retried after the robots it blocked"; }
  /// The config-space fallback gave it its plan, jointly with `others` robots.
  /// It steps aside from station `at` for a robot stopped on the segment before it.
  std::string makesWayFor(common::RobotId robot, common::StationIndex at) const;
  static std::string plannedJointly(bool was_held, std::size_t others, bool in_knot);

  // ------------------------------------------ why a strategy is infeasible ----

  std::string goalCutOff(common::StationIndex goal) const;
  static std::string onlyWait() { return "its front is already on the next segment: it can only wait"; }
  static std::string replanNotNeeded() {
    return "not run: delay waiting arrives at the earliest time any route could";
  }
  static std::string replanBoundedOut() {
    return "not run to the end: no route arrives earlier than delay waiting";
  }
  static std::string plannerRouteFailed(const std::string& reason) { return "the planner's route " + reason; }
  static std::string plannerFailed(const std::string& status, const std::string& message);

 private:
  const track::TrackMap* map_;
};

}  // namespace rail_planner::coordination::internal
