#pragma once

// Standing knots (issue 14 item 3): robots each waiting on the next, round a
// cycle, so that no one of them can move first on its own. Given who waits
// on whom, the knots are the strongly connected parts of that graph with two
// robots or more (a cycle passes through all of them). A pure function of
// the graph: who waits on whom is the cascade's to say.
#include <map>
#include <vector>

#include "rail_planner/common/types.hpp"

namespace rail_planner::coordination::internal {

/// Robot → the robots it waits on (each stands on its way to its goal).
using WaitsOn = std::map<common::RobotId, std::vector<common::RobotId>>;

/**
 * @param waits_on who waits on whom (robots named only as a target count too)
 * @return the knots, each its robots ascending, ordered by their smallest robot
 */
std::vector<std::vector<common::RobotId>> findKnots(const WaitsOn& waits_on);

}  // namespace rail_planner::coordination::internal
