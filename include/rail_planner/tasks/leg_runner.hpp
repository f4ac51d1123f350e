#pragma once

#include <cstddef>
#include <vector>

#include "rail_planner/common/types.hpp"
#include "rail_planner/coordination/coordinator.hpp"
#include "rail_planner/tasks/assignment.hpp"

namespace rail_planner::tasks {

/// A delivery as the coordinated legs served it.
struct CoordinatedDelivery {
  std::size_t delivery = 0;
  common::RobotId robot = 0;
  common::Time planned_complete = 0.0;  ///< the dispatcher's estimate
  common::Time complete = common::kInfiniteTime;  ///< arrival at the workstation + unload
};

/// What driving an assignment's legs through a Coordinator gave.
struct LegRun {
  std::size_t legs = 0;         ///< legs in the assignment
  std::size_t legs_issued = 0;  ///< requests given to the coordinator
  std::vector<CoordinatedDelivery> deliveries;  ///< in the assignment's order
  /// Robots left with legs to drive and no plan (held for good: someone
  /// parked on their only way), by id.
  std::vector<common::RobotId> stuck;
  common::Time sum_of_completions = 0.0;  ///< over the deliveries served
  common::Time makespan = 0.0;
  /// Every leg driven.
  bool complete() const { return legs_issued == legs && stuck.empty(); }
};

/**
 * Drives an assignment's legs (legRequests()) through a coordinator, the way a
 * session does as robots arrive: every robot with legs stands at its start
 * from 0 (coordinate() on requests that stay there); then, repeatedly, the
 * robot that arrives first at the end of its leg (at first: every robot)
 * sets off on its next one (Coordinator::addRequest at its arrival, released
 * no earlier than the planned release and the arrival plus the dwell), until
 * no robot with legs left has a plan. A leg into a station where another
 * planned robot's itinerary ends waits its turn (when every leg waits, the
 * earliest goes). The coordinator keeps the timed, conflict-free itineraries
 * (validate them with validation::validate). Robots without deliveries are
 * not added (they stay where they are).
 * @param coordinator a coordinator for the assignment's map (its state is replaced)
 * @param assignment a dispatcher's assignment (as of time 0: started legs are driven too)
 * @return what was served and when
 * @throw std::invalid_argument as Coordinator::coordinate / addRequest (a leg
 *        starting at a station another robot's leg starts from at once)
 */
LegRun driveLegs(coordination::Coordinator& coordinator, const Assignment& assignment);

}  // namespace rail_planner::tasks
