#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "rail_planner/common/types.hpp"

namespace rail_planner::sim {

/// @param values any values (copied and sorted)
/// @param q the quantile in [0, 1]
/// @return the nearest-rank quantile (0 for no values)
double quantile(std::vector<double> values, double q);

/// What a simulation measured. Times are simulated seconds unless the name says wall.
struct SimMetrics {
  double hours = 0.0;       ///< simulated
  std::size_t robots = 0;
  std::size_t notifications = 0;        ///< released
  std::size_t deliveries_released = 0;  ///< trips of the released notifications
  std::size_t deliveries_done = 0;      ///< unloaded at their workstation
  std::size_t deliveries_pending = 0;   ///< released, not done at the end (assigned, unassigned or under way)
  std::size_t deliveries_lost = 0;      ///< released, not done, and known to no one (must be 0)
  std::size_t deliveries_reissued = 0;  ///< dropped by a robot that broke down, given to the dispatcher again
  double throughput_per_hour = 0.0;     ///< deliveries_done / hours
  double delivery_time_mean_s = 0.0;    ///< release to unloaded
  double delivery_time_p95_s = 0.0;
  double waiting_s = 0.0;               ///< robot-seconds stopped on a leg short of its goal
  double distance_m = 0.0;              ///< driven by all robots
  std::size_t legs = 0;                 ///< requests given to the session
  std::size_t replans = 0;              ///< robots re-planned by the session's events and rolls
  std::size_t coordinated_calls = 0;    ///< session calls that ran the coordinator
  std::size_t late_events = 0;          ///< late reports that became events
  std::size_t lag_events = 0;           ///< a robot's exact lag behind its plan (> 0.5 s) announced as a late event
  std::size_t pass_order_holds = 0;     ///< a robot stopped at a zone's edge until the robot before it in the pass order left
  double pass_order_hold_s = 0.0;       ///< robot-seconds at those stop lines (sampled)
  std::size_t faults = 0;
  std::size_t faults_on_segments = 0;   ///< of those, breakdowns between stations (on a segment)
  std::size_t repairs = 0;
  std::size_t delays = 0;               ///< random delays applied
  std::size_t rolls = 0;                ///< horizon rolls
  std::size_t refused_plans = 0;        ///< plans a robot could not take where it was
  std::size_t rejected_calls = 0;       ///< session calls it refused (reported in the trace)
  std::size_t unresolved_conflicts = 0; ///< conflicts the coordinator reported as physically unavoidable
  double planning_median_ms = 0.0;      ///< wall clock per coordinating session call
  double planning_p99_ms = 0.0;
  std::size_t dispatcher_calls = 0;
  std::size_t reassigned = 0;           ///< deliveries moved to another robot by the dispatcher
  double dispatcher_median_ms = 0.0;    ///< wall clock per dispatcher call
  double dispatcher_p99_ms = 0.0;
  double dispatcher_mean_ms = 0.0;
  std::size_t safety_violations = 0;    ///< the safety checker's episodes (must be 0)
  std::size_t safety_checks = 0;
  std::size_t plans_validated = 0;      ///< session plans put through the validator (SimulatorOptions::validate_plans)
  std::size_t invalid_plans = 0;        ///< of those, plans the validator rejected (must be 0)
  double wall_s = 0.0;                  ///< the run's wall clock
  double sim_hours_per_wall_s = 0.0;
};

/// @return the metrics as an aligned two-column table, one figure a line
std::string metricsTable(const SimMetrics& metrics);

}  // namespace rail_planner::sim
