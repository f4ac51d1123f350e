#pragma once

#include <optional>
#include <vector>

#include "rail_planner/common/types.hpp"
#include "rail_planner/planning/config_space_solver.hpp"
#include "rail_planner/planning/request.hpp"
#include "rail_planner/timing/itinerary.hpp"
#include "rail_planner/timing/window_model.hpp"
#include "rail_planner/track/track_map.hpp"

namespace rail_planner::planning {

/// A late robot: it stays `delay_s` longer in the zone of one of its visits.
struct VisitDelay {
  std::size_t robot = 0;   ///< index in the step plan
  std::size_t visit = 0;   ///< index in its itinerary (a delay at the goal changes nothing)
  common::Duration delay_s = 0.0;
};

/// Who held a station last before a visit: that robot's visit must be over
/// (its rear out of the zone) before this one begins.
struct PassPredecessor {
  std::size_t robot = 0;  ///< index in the step plan
  std::size_t visit = 0;  ///< index in that robot's itinerary
};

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
 * @param delays late robots: extra time in zones (delay-proof execution: the
 *        same pass order, windows shifted for those behind the late robot
 *        in it, conflict-free without replanning); empty: none
 * @return one itinerary per robot, in the plan's order
 * @throw std::invalid_argument on an empty plan, a robot count or a start or
 *        goal that does not match, a step that is not a move along a segment,
 *        an epoch after a release time, or an order with a cycle (a ring of
 *        simultaneous moves), or a delay that names no visit or is negative
 */
std::vector<timing::Itinerary> timeStepPlan(const track::TrackMap& map, const timing::WindowModel& model,
                                            const StepPlan& plan, const std::vector<Request>& requests,
                                            common::Time epoch = 0.0,
                                            const std::vector<VisitDelay>& delays = {});

/**
 * The station pass order of a step plan, per robot: for each visit of its
 * itinerary (as timeStepPlan() makes it), the visit of the robot that held
 * the station last before, if any: a robot enters a station only after that
 * visit is over (its part of the execution contract of issue 15 item 4;
 * timeStepPlan() with delays keeps these orders and the segments' orders).
 *
 * @param plan the step plan
 * @return per robot, per visit, the predecessor (nullopt: nobody before)
 * @throw std::invalid_argument when the configurations differ in size
 */
std::vector<std::vector<std::optional<PassPredecessor>>> stationPassOrder(const StepPlan& plan);

}  // namespace rail_planner::planning
