#include "coordination/internal/event_messages.hpp"

#include <cmath>
#include <cstdio>

namespace rail_planner::coordination::internal {

using common::Duration;
using common::kNoStation;
using common::RobotId;
using common::StationIndex;
using common::Time;

namespace {

std::string robotName(RobotId robot) { return "robot " + std::to_string(robot); }

}  // namespace

std::string formatTime(Time t) {
  if (std::isinf(t)) return t > 0 ? "inf" : "-inf";
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.1f", t);
  return buffer;
}

std::string EventMessages::station(StationIndex s) const { return std::to_string(map_->station(s).id); }

std::string EventMessages::place(const timing::Conflict& c) const {
  if (c.atStation()) return "station " + station(c.station);
  if (c.from != kNoStation) return "segment " + station(c.from) + "-" + station(c.to);
  return "the track";
}

std::string EventMessages::resource(const timing::Closure& c) const {
  if (c.resource == timing::Closure::Resource::Station) return "station " + station(c.index);
  const track::Segment& s = map_->segment(c.index);
  return "segment " + station(s.a) + "-" + station(s.b);
}

std::string EventMessages::conflict(RobotId robot, const timing::Conflict& c) const {
  std::string others;
  for (const RobotId other : c.robots) {
    if (other == robot) continue;
    if (!others.empty()) others += ", ";
    others += std::to_string(other);
  }
  std::string text = std::string(timing::toString(c.kind)) + " conflict";
  if (!others.empty()) text += " with robot " + others;
  text += " at " + place(c) + " at " + formatTime(c.t_begin) + " s";
  return text;
}

// -------------------------------------------------------------- titles ----

std::string EventMessages::lateEvent(RobotId robot, StationIndex where, Duration delay, Time t) const {
  return robotName(robot) + " late by " + formatTime(delay) + " s at station " + station(where) +
         " (known at " + formatTime(t) + " s)";
}

std::string EventMessages::faultEvent(RobotId robot, Time t) const {
  return "fault of " + robotName(robot) + " at " + formatTime(t) + " s";
}

std::string EventMessages::faultClearedEvent(RobotId robot, Time t) const {
  return "fault of " + robotName(robot) + " cleared at " + formatTime(t) + " s";
}

std::string EventMessages::requestEvent(RobotId robot, StationIndex start, StationIndex goal, Time t) const {
  return "new request: " + robotName(robot) + " from station " + station(start) + " to " + station(goal) +
         " at " + formatTime(t) + " s";
}

std::string EventMessages::removedEvent(RobotId robot, Time t) const {
  return robotName(robot) + " removed at " + formatTime(t) + " s";
}

std::string EventMessages::horizonEvent(bool windowed, Time window_end, Time t) const {
  return windowed ? "planning window moved on to " + formatTime(window_end) + " s (at " + formatTime(t) + " s)"
                  : "no planning horizon: the time (" + formatTime(t) + " s) is recorded";
}

// --------------------------------------------------- the event's robot ----

std::string EventMessages::lateChange(StationIndex where, Duration delay) const {
  return "it leaves station " + station(where) + " " + formatTime(delay) + " s later than planned";
}

std::string EventMessages::behindInOrder(common::RobotId late, StationIndex where) const {
  return "behind robot " + std::to_string(late) + " (late at station " + station(where) +
         ") in the pass order: the same route and order, waiting longer where it passes after it";
}

std::string EventMessages::lateHappened(StationIndex where) const {
  return "is late at station " + station(where);
}

std::string EventMessages::faultChange(const std::vector<timing::Closure>& closed) const {
  std::string list;
  for (const auto& c : closed) list += (list.empty() ? "" : ", ") + resource(c);
  return "broke down; priority 0, " + list + " closed";
}

std::string EventMessages::faultOfOtherCleared(RobotId robot) const {
  return robotName(robot) + "'s fault was cleared";
}

std::string EventMessages::newTaskChange(StationIndex start) const {
  return "a new task from its parking place at station " + station(start);
}

std::string EventMessages::appearsChange(StationIndex start, Time release) const {
  return "appears at station " + station(start) + " at " + formatTime(release) + " s";
}

// ------------------------------------------------------- other robots ----

std::string EventMessages::meetsEventRobot(RobotId other, const timing::Conflict& c, RobotId robot,
                                           const std::string& happened) const {
  return conflict(other, c) + " with " + robotName(robot) + ", which " + happened;
}

std::string EventMessages::yieldsToEventRobot(RobotId other, const timing::Conflict& c, RobotId robot,
                                              const std::string& happened) const {
  return meetsEventRobot(other, c, robot, happened) + " and has the higher priority";
}

std::string EventMessages::yieldsToHigher(RobotId other, const timing::Conflict& c, RobotId robot) const {
  return conflict(other, c) + " with " + robotName(robot) + ", which has the higher priority and no other way";
}

std::string EventMessages::crossesFault(const timing::Closure& closure, RobotId robot) const {
  return "its route crosses " + resource(closure) + ", closed by " + robotName(robot) + "'s fault";
}

std::string EventMessages::crossesStranded(const timing::Closure& closure, RobotId robot) const {
  return "its route crosses " + resource(closure) + ", where " + robotName(robot) + " is stranded";
}

std::string EventMessages::drivesThroughStopped(RobotId robot, const timing::Conflict& c) const {
  return "it would drive through " + robotName(robot) + ", stopped at " + place(c);
}

std::string EventMessages::makesWayFor(RobotId robot, StationIndex at) const {
  return "steps aside from station " + station(at) + " for " + robotName(robot) +
         ", stopped on the segment before it";
}

std::string EventMessages::plannedJointly(bool was_held, std::size_t others, bool in_knot) {
  std::string why = was_held ? "no plan fitted around the others" : "it stood in the way of a robot with no plan";
  if (in_knot) why += " (a knot: robots each waiting on the next)";
  return why + "; planned jointly with " + std::to_string(others) + " other robot" + (others == 1 ? "" : "s") +
         " by the config-space solver";
}

std::string EventMessages::standsInTheWay(RobotId robot, StationIndex at, bool on_route) const {
  return robotName(robot) + " has no feasible plan and stands at station " + station(at) +
         (on_route ? " on its route" : "");
}

std::string EventMessages::stoppedOnSegment(RobotId robot, StationIndex from, StationIndex to) const {
  return robotName(robot) + " has stopped on segment " + station(from) + "-" + station(to);
}

std::string EventMessages::withinWindow(RobotId robot, const timing::Conflict& c) const {
  return conflict(robot, c) + ", now within the planning window";
}

// --------------------------------------------------------- the cascade ----

std::string EventMessages::brakes(RobotId robot, const timing::Conflict& c) const {
  return "it brakes: " + conflict(robot, c) + " on the way it is committed to";
}

std::string EventMessages::plannedBeforeLower(const std::string& why) {
  return why + " (planned before the lower robots in its way)";
}

std::string EventMessages::held(const std::string& why, const std::string& delay_reason,
                                const std::string& replan_reason, bool evaded, StationIndex where) const {
  return why + "; no feasible plan (delay waiting: " + delay_reason + "; replanning: " + replan_reason +
         "), it " +
         (evaded ? "clears the way to station " + station(where) + " and waits there"
                 : "stands at station " + station(where));
}

std::string EventMessages::stuckOnSegment(const std::string& why, StationIndex next) const {
  return why + "; station " + station(next) + " ahead is held for good, it stays on the segment";
}

std::string EventMessages::strandedBy(RobotId cause) const {
  return "it was already driving onto the track closed by " + robotName(cause) + "'s fault and stops there";
}

std::string EventMessages::aheadFreeAgain(StationIndex next) const {
  return "station " + station(next) + " ahead is free again";
}

std::string EventMessages::carriesOn(const std::string& reason, bool own, StationIndex from) const {
  return reason + "; it carries on" + (own ? " from station " + station(from) : std::string());
}

// ---------------------------------------------------------- strategies ----

std::string EventMessages::goalCutOff(StationIndex goal) const {
  return "station " + station(goal) + " cannot be reached while the track stays closed";
}

std::string EventMessages::plannerFailed(const std::string& status, const std::string& message) {
  return "planner: " + status + (message.empty() ? "" : " (" + message + ")");
}

}  // namespace rail_planner::coordination::internal
