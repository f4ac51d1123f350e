#pragma once

#include <vector>

#include "rail_planner/common/types.hpp"
#include "rail_planner/planning/config_space_solver.hpp"
#include "rail_planner/planning/request.hpp"
#include "rail_planner/timing/itinerary.hpp"
#include "rail_planner/timing/window_model.hpp"
#include "rail_planner/track/track_map.hpp"

namespace rail_planner::planning {

/**
 * From steps to the Table 1 windows: timed itineraries for a step plan.
 *
 * The step plan fixes, for every station and every segment, the order in
 * which robots pass it (an action dependency graph). Each robot's windows are
 * then the earliest the kinematics allow subject to that order, found by one
 * longest-path pass over the graph, whose nodes are the robots' departures
 * from their stations (t_out; t_in of the next station is t_out + the
 * segment's gap, as robots stop only in zones):
 *  - own route: each window at least its pass (t_0, t_s, t_g; a robot leaves
 *    its start no earlier than its release time + t_0);
 *  - station order: the next robot's front enters a zone no earlier than the
 *    previous robot's rear leaves it (windows may touch: following);
 *  - segment order: a robot entering a segment against the direction of the
 *    previous one waits until it is off (strictly); in the same direction the
 *    exits keep the entry order (FIFO), and the k-th robot after one enters only
 *    once that one is off, with k the segment's capacity.
 * The windows come from timing::computeRouteTiming() with the waits so found,
 * so the itineraries are like the planner's (first visit from `epoch`, the
 * last open-ended: parked at the goal).
 *
 * @param map the track the plan is on
 * @param model the time-window terms (kinematics)
 * @param plan a step plan keeping the step rules (ConfigSpaceSolver)
 * @param requests one per robot of the plan, in its order: robot id, priority,
 *        release time (start and goal must match the plan's first and last
 *        configurations; the deadline is not looked at)
 * @param epoch since when every robot stands at its start (<= every release time)
 * @return one itinerary per robot, in the plan's order
 * @throw std::invalid_argument on an empty plan, a robot count or a start or
 *        goal that does not match, a step that is not a move along a segment,
 *        an epoch after a release time, or an order with a cycle (a ring of
 *        simultaneous moves)
 */
std::vector<timing::Itinerary> timeStepPlan(const track::TrackMap& map, const timing::WindowModel& model,
                                            const StepPlan& plan, const std::vector<Request>& requests,
                                            common::Time epoch = 0.0);

}  // namespace rail_planner::planning
