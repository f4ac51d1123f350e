#pragma once

// The coordination rule of the paper (Section 2.1.4, ERRATA 12) for one
// robot, as a function: given a reservation table (everyone else), where the
// robot is (an anchor) and the route it means to drive, compute (a) delay
// waiting: that route with the least station waits that make it
// conflict-free, and (b) replanning: a time-windowed route from the anchor;
// take the earlier arrival (ties: the shorter distance, then delay waiting,
// which keeps the route). It reads the table and changes nothing but the
// planner's caches: who is queued, held or re-reserved is the cascade's job.
#include <string>
#include <vector>

#include "rail_planner/common/types.hpp"
#include "rail_planner/coordination/coordinator_options.hpp"
#include "rail_planner/coordination/types.hpp"
#include "rail_planner/coordination/delay_waiting.hpp"
#include "rail_planner/planning/request.hpp"
#include "rail_planner/planning/time_window_planner.hpp"
#include "rail_planner/reservation/reservation_table.hpp"
#include "rail_planner/timing/itinerary.hpp"
#include "rail_planner/timing/window_model.hpp"
#include "rail_planner/track/track_map.hpp"

namespace rail_planner::routing {
class NodeOccupancy;
}

namespace rail_planner::coordination::internal {

class EventMessages;

/// What the rule works with (all referenced, nothing owned).
struct RuleContext {
  const track::TrackMap& map;
  const timing::WindowModel& model;
  planning::TimeWindowPlanner& planner;      ///< replanning (its caches change)
  const routing::NodeOccupancy* occupancy;   ///< the planner's occupancy weights, for the metrics
  const CoordinatorOptions& options;         ///< planner limits, bound_replanning_by_delay_waiting
  const EventMessages& text;
};

/// One robot to decide for.
struct RuleQuery {
  common::RobotId robot = 0;
  int priority = 1;          ///< its priority now (reported in the Decision)
  int request_priority = 1;  ///< its request's priority (the plans carry it)
  common::StationIndex goal = common::kNoStation;
  Anchor anchor;                                   ///< where it is, what is fixed
  std::vector<common::StationIndex> route;         ///< the route it means to drive, from the anchor
  timing::Itinerary initial;                       ///< the plan in question (Decision::initial)
  Conflict trigger;                                ///< the conflict that asked for the decision
  std::string why;                                 ///< trigger in words
  bool may_replan = true;  ///< false: only waiting on the route (its front is already on the next segment)
};

/// The rule's outcome: the decision and the chosen plan (empty for Hold).
struct RuleOutcome {
  Decision decision;
  timing::Itinerary plan;
};

/// Applies the rule against `table` (which must not hold the robot itself).
RuleOutcome decide(const RuleContext& context, const reservation::ReservationTable& table,
                   const RuleQuery& query);

/// The choice between two feasible strategies: the earlier arrival, within
/// 1 us a tie, which the shorter distance breaks, else delay waiting.
/// @return Strategy::DelayWaiting or Strategy::Replanning
Strategy choose(const StrategyFigures& delay_waiting, const StrategyFigures& replanning);

/// A plan's figures (feasible when it is not empty).
StrategyFigures figures(const timing::Itinerary& itinerary);

/// Whether `goal` can be reached from `from` over track that is not shut for
/// good: closures without end, and stations held for good by parked or
/// standing robots (the goal may not be one of those). O(stations) when
/// something is shut for good, O(1) otherwise.
bool reachableForGood(const track::TrackMap& map, const reservation::ReservationTable& table,
                      common::StationIndex from, common::StationIndex goal);

/// The planner's request for a robot at an anchor heading for `goal`. The
/// planner starts a robot standing at `start` (a start pass, t_0); a robot in
/// the middle of its route passes the anchor straight or turning, which is
/// longer: the request starts it after the longest pass (its times are then
/// no earlier than the real ones; scheduleFixedRoute() re-times the route).
planning::Request plannerRequest(const timing::WindowModel& model, common::RobotId robot, int priority,
                                 const Anchor& anchor, common::StationIndex goal);

/// The search limits of CoordinatorOptions.
planning::TimeWindowPlanner::Options plannerLimits(const CoordinatorOptions& options);

}  // namespace rail_planner::coordination::internal
