#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "rail_planner/common/types.hpp"

namespace rail_planner::tasks {

/// What the dispatcher minimises.
enum class Objective {
  SumOfCompletions,  ///< Σ completion times (then the makespan)
  Makespan           ///< the latest completion (then Σ completion times)
};

/// @param objective an objective
/// @return "sum" or "makespan"
const char* toString(Objective objective);

/// One delivery as planned: a notification, or one trip's part of it.
struct PlannedDelivery {
  std::size_t delivery = 0;       ///< the dispatcher's delivery number (0, 1, ...)
  std::int64_t notification = 0;  ///< the notification it serves
  int part = 1;                   ///< 1-based trip of the notification
  int parts = 1;                  ///< trips the notification was split into
  std::string material;
  int units = 0;
  double load_kg = 0.0;
  common::StationIndex from = common::kNoStation;  ///< where the robot sets off for it
  common::StationIndex depot = common::kNoStation; ///< a material station that stocks the material
  common::StationIndex workstation = common::kNoStation;
  common::Time release = 0.0;     ///< the notification's release
  common::Time depart = 0.0;      ///< sets off from `from` (>= release)
  common::Time load_start = 0.0;  ///< at the depot (travel-time estimate)
  common::Time load_end = 0.0;    ///< leaves the depot
  common::Time arrive = 0.0;      ///< at the workstation
  common::Time complete = 0.0;    ///< unloaded: the completion time
  std::optional<common::Time> due;
  common::Duration lateness = 0.0;  ///< max(0, complete − due)
  /// The robot had set off for it before the last event: fixed, not reassigned.
  bool started = false;
};

/// A stretch of driving: the coordinator plans each leg as one planning::Request.
struct Leg {
  enum class Purpose { ToDepot, ToWorkstation, Home };
  common::StationIndex from = common::kNoStation;
  common::StationIndex to = common::kNoStation;
  common::Time release = 0.0;     ///< planned departure from `from`
  /// The dwell at `from` after arriving there before this leg may set off
  /// (load at a depot, unload at a workstation; 0 for a robot's first leg).
  common::Duration dwell_s = 0.0;
  Purpose purpose = Purpose::ToDepot;
  std::size_t delivery = 0;       ///< the delivery the leg serves (Home: the last one)
};

/// One robot's part of an assignment.
struct RobotSchedule {
  common::RobotId robot = 0;
  int priority = 1;
  std::string name;
  bool active = true;  ///< false while faulted: it takes no deliveries
  common::StationIndex home = common::kNoStation;
  /// In order: the started ones first, then the planned ones.
  std::vector<PlannedDelivery> deliveries;
  /// The station sequence with release times: per delivery from → depot
  /// (left out when the robot is already there) and depot → workstation,
  /// then back home after the last one (for an active robot).
  std::vector<Leg> legs;
  common::Time completion = 0.0;  ///< its last delivery's completion (0: none)
};

/// A delivery no robot can serve (reported, retried at every later event).
struct UnassignedDelivery {
  PlannedDelivery delivery;  ///< times unset
  std::string reason;        ///< "no robot carries 48 kg", "workstation 57 is unreachable"
};

/// Why the improvement stopped.
enum class StopReason { Converged, RoundLimit, EvaluationLimit, TimeBudget, Deadline, Interrupted };

/// @param reason a stop reason
/// @return "converged", "round_limit", "evaluation_limit", "time_budget", "deadline" or "interrupted"
const char* toString(StopReason reason);

/// What one dispatcher call did.
struct DispatchStats {
  double construction_s = 0.0;  ///< the regret insertion (or greedy) of the call
  double runtime_s = 0.0;       ///< the whole call
  std::size_t evaluations = 0;  ///< route evaluations by the improvement
  std::size_t improvements = 0; ///< local-search moves applied
  std::size_t rounds = 0;       ///< ruin-and-recreate rounds run
  StopReason stop = StopReason::Converged;
  /// Deliveries not started before the call that now go to another robot.
  std::size_t reassigned = 0;
  common::Time construction_objective = 0.0;  ///< the objective after construction
};

/// A dispatcher's plan: who serves which delivery in which order, and when.
struct Assignment {
  Objective objective = Objective::SumOfCompletions;
  common::Time now = 0.0;                  ///< as of this time
  std::vector<RobotSchedule> robots;       ///< by robot id
  std::vector<UnassignedDelivery> unassigned;
  std::size_t deliveries = 0;              ///< planned (started included)
  common::Time sum_of_completions = 0.0;   ///< Σ complete over the planned deliveries
  common::Time makespan = 0.0;             ///< the latest completion
  common::Duration mean_flow_time = 0.0;   ///< mean of complete − release
  std::size_t late = 0;                    ///< deliveries with lateness > 0
  common::Duration total_lateness = 0.0;
  DispatchStats stats;

  /// @return the figure minimised: sum_of_completions or makespan
  common::Time objectiveValue() const;
  /// @return one line, e.g. "15 deliveries, sum of completions 6900.0 s, makespan
  ///         925.0 s, mean flow 361.7 s, 2 late (115.0 s), 0 unassigned"
  std::string summary() const;
};

}  // namespace rail_planner::tasks
