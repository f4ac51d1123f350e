#pragma once

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "rail_planner/common/types.hpp"
#include "rail_planner/planning/priority_order.hpp"
#include "rail_planner/planning/request.hpp"
#include "rail_planner/planning/time_window_planner.hpp"
#include "rail_planner/reservation/reservation_table.hpp"
#include "rail_planner/timing/itinerary.hpp"

namespace rail_planner::planning {

/// How robots not yet planned count while others are planned.
enum class UnplannedStarts {
  /// They hold their starts open-ended until planned (issue 3 item 3): nobody
  /// plans through a robot that stands there.
  Held,
  /// Classic prioritized MAPF: they are invisible until planned, and each one
  /// must leave its start before an earlier robot comes through (or fails
  /// trying). A robot that fails stands at its start for ever, and every
  /// planned robot whose route crosses that start is planned again around it,
  /// so the result stays conflict-free. Succeeds far more often on dense
  /// grids; the priority order is kept less strictly.
  Lazy
};

/// Limits and the failure policy of FleetPlanner::plan().
struct FleetOptions {
  /// Wall clock for the whole call, restarts included; each robot's search
  /// gets what is left.
  double time_limit_s = 10.0;
  const std::atomic<bool>* interrupt_flag = nullptr;
  std::size_t max_expansions_per_robot = 0;  ///< 0: no limit
  /// Restarts after a plan with failures (see FleetPlanner); 0 keeps the
  /// strict priority order and reports the failures.
  std::size_t max_restarts = 0;
  /// When a robot finds no plan because robots not yet planned stand at its
  /// goal or on every way to it, plan those robots first.
  bool blockers_first = true;
  /// Plan the robots that failed in their turn once more after everyone else
  /// (they stand still meanwhile; robots that stood in their way have moved).
  bool retry_failed_last = true;
  /// Lazy starts with max_restarts > 0: a first attempt that stops at its
  /// first failure, then one that plans that robot first; when that one
  /// fails too, the usual first attempt and restarts follow (each of these
  /// counts as an attempt). Saves finishing a plan that would be dropped
  /// when one robot stands in the way of an order.
  bool fail_fast = false;
  std::uint64_t seed = 1;  ///< for the shuffles of repeated restarts
  UnplannedStarts unplanned_starts = UnplannedStarts::Held;
  /// The order within a priority (priorityOrder()); robot id by default.
  OrderRule order_rule = OrderRule::RobotId;
};

/// One robot's part of a fleet plan.
struct RobotPlan {
  common::RobotId robot = 0;
  int priority = 1;
  PlanStatus status = PlanStatus::NoPath;
  /// On Success: the planned itinerary. Otherwise the robot stays where it
  /// stands: one open-ended visit at its start (so that validators and
  /// simulators see it there; departure and arrival kInfiniteTime, travel
  /// time, distance and waiting 0), with status saying why it has no route.
  timing::Itinerary itinerary;
  std::string message;
  std::size_t expansions = 0;
  std::size_t rank = 0;  ///< position in the order the kept attempt planned in (0 first)
};

/// A whole fleet's plan and its figures.
struct FleetPlan {
  std::vector<RobotPlan> robots;  ///< in the order of the requests
  /// The reservations of the plan (the initial table's plus every robot's
  /// itinerary, failed robots standing), ready for replanning one robot.
  reservation::ReservationTable reservations;

  std::size_t succeeded = 0;
  std::size_t failures = 0;
  common::Time sum_of_arrivals = 0.0;      ///< Σ arrival over the robots that succeeded
  common::Duration sum_of_travel_times = 0.0;
  common::Time makespan = 0.0;             ///< latest arrival (0 when none succeeded)
  common::Duration total_waiting = 0.0;
  double total_distance_m = 0.0;
  double total_weighted_distance = 0.0;
  int total_turns = 0;
  std::size_t attempts = 0;                ///< 1 + restarts made
  std::size_t expansions = 0;              ///< over all attempts
  double runtime_s = 0.0;

  bool complete() const { return failures == 0; }
  /// Every robot's itinerary (standing ones included), for validation::validate().
  std::vector<timing::Itinerary> itineraries() const;
  /// "12/12 planned, sum of arrivals 812.4 s, makespan 98.1 s, waiting 31.0 s, 2 attempts, 0.013 s".
  std::string summary() const;
};

/// Recomputes a plan's figures (succeeded, failures, Σ arrival, makespan,
/// waiting, distances, turns) from its robots.
void recountFigures(FleetPlan& plan);

/**
 * Prioritized planning of a fleet with the TimeWindowPlanner.
 *
 * Order: ascending priority, ties by FleetOptions::order_rule (robot id by
 * default; see priorityOrder()). Before anyone is planned every
 * robot holds its start open-ended from the plan's epoch (the earliest
 * release time, or 0 if later), so a higher-priority robot never plans
 * through a robot that still stands there (UnplannedStarts::Held, the
 * default; see UnplannedStarts::Lazy for the MAPF variant). Robot by robot:
 * release its hold, plan it against everything reserved so far, reserve the
 * itinerary. Every robot's first visit starts at the epoch.
 *
 * Failure policy, in this order:
 *  1. Blockers first (blockers_first, Held only): when a robot finds no
 *     plan (goal blocked, or no conflict-free windows), it is planned once
 *     more with the standing holds of the robots not yet planned lifted; if
 *     that succeeds, the standing robots on that route (its goal among them)
 *     are planned first, recursively, and the robot tries again. A cycle (two
 *     robots each standing on the other's only way) stays a failure.
 *  2. A robot that still fails (no route, goal blocked, no conflict-free
 *     windows, time up) stays standing at its start: its hold stays in the
 *     table for ever and its RobotPlan carries the status and the standing
 *     itinerary. The others go on being planned around it. With Lazy starts,
 *     every robot already planned whose route meets that start is planned
 *     again around the standing robot (and may fail in turn), so the plan
 *     stays conflict-free.
 *  3. Retry last (retry_failed_last): once everyone has had a turn, the
 *     failed robots are planned again in their order (robots that were
 *     standing in their way have left by then), as long as a round succeeds
 *     for at least one of them. A robot that succeeds so plans after robots of
 *     lower priority.
 *  4. Restarts (max_restarts > 0): with fail_fast (Lazy only), first a
 *     probe that ends at its first failure and an attempt with that robot
 *     first (kept when complete, else the usual first attempt); then, while time is left, plan again from the
 *     initial table with the failed robots moved to the front (in their old
 *     relative order); an order tried before is shuffled instead (failed
 *     first). The attempt with the fewest failures, then the least sum of
 *     arrivals, is kept. Rules 1, 3 and 4 give up the strict priority order
 *     where it fails; with all three off the order is exactly the priority
 *     order and failures are reported as they are.
 */
class FleetPlanner {
 public:
  /// @param configuration map, kinematics, weights
  explicit FleetPlanner(TimeWindowPlanner::Configuration configuration);

  /**
   * Plans a fleet on an empty table.
   * @param requests one per robot; robot ids unique, starts distinct
   * @param options limits and failure policy
   * @return the plan
   * @throw std::invalid_argument on duplicate robot ids or starts, a start or
   *        goal outside the map, or a non-finite release time
   */
  FleetPlan plan(const std::vector<Request>& requests, const FleetOptions& options = {});

  /**
   * Plans a fleet against existing reservations and closures (for example
   * robots already under way); `initial` is copied, not changed.
   * @throw std::invalid_argument as plan(requests, options), or when `initial`
   *        is for another map or already holds a requested robot
   */
  FleetPlan plan(const std::vector<Request>& requests,
                 const reservation::ReservationTable& initial, const FleetOptions& options = {});

  TimeWindowPlanner& planner() { return planner_; }

 private:
  TimeWindowPlanner planner_;
};

}  // namespace rail_planner::planning
