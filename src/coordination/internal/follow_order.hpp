#pragma once

// The third candidate of a late event (issue 15 item 4): follow the pass
// order. The late robot's delay is carried along the order the fleet's
// windows imply (timing::retimeAlongPassOrder()); the robots behind it wait
// longer, nobody replans. Coordinator::robotLate() compares it with the
// rule's cascade (LateChoice).
#include <string>
#include <vector>

#include "coordination/internal/cascade.hpp"
#include "coordination/internal/fleet_state.hpp"
#include "rail_planner/timing/itinerary.hpp"

namespace rail_planner::coordination::internal {

/// The fleet's plans retimed along the pass order: the robots that change
/// (the late one first) and their new itineraries, or why there are none.
struct OrderCandidate {
  bool feasible = false;
  std::string reason;
  std::vector<common::RobotId> robots;
  std::vector<timing::Itinerary> plans;  ///< metrics filled (FleetState::fill())
};

/// The candidate for robot `robot` leaving its visit `visit` `delay` later,
/// known at `now`: every robot that has a plan (planned, held) is ordered by
/// its windows (up to the horizon's end); faulted, stranded, routeless
/// robots and plans that are not their route's Table 1 windows cannot move.
/// Changes nothing.
OrderCandidate followOrder(const FleetState& f, common::RobotId robot, std::size_t visit,
                           common::Duration delay, common::Time now);

/// Puts a candidate into the fleet: the changed robots' plans leave the
/// table and come back retimed, each checked against the table first (whole
/// plans, or the window). Records the changes (the late robot Delayed and
/// Forced, the others Delayed and FollowOrder) in cx.result.
/// @return false when a retimed plan meets the table: the fleet is then
///         part-way changed and must be dropped by the caller
bool installOrder(FleetState& f, const OrderCandidate& order, common::RobotId robot, common::StationIndex where,
                  std::size_t visit, common::Duration delay, EventContext& cx);

}  // namespace rail_planner::coordination::internal
