#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "rail_planner/common/types.hpp"

namespace rail_planner::tasks {

/// A material the depots hand out, by name ("wafer_lot").
struct Material {
  std::string name;
  double unit_kg = 0.0;  ///< mass of one unit, > 0: a delivery weighs quantity · unit_kg
};

/// A material station and what it stocks (an unlimited supply of each).
struct Depot {
  common::StationIndex station = common::kNoStation;
  std::vector<std::string> stocks;  ///< material names, at least one
};

/// A robot as the dispatcher sees it.
struct DeliveryRobot {
  common::RobotId id = 0;
  int priority = 1;                                 ///< >= 1, smaller = higher (ERRATA 10)
  common::StationIndex start = common::kNoStation;  ///< where it stands when dispatching begins
  /// Its home depot: where it goes back to (and parks) after its last delivery.
  common::StationIndex home = common::kNoStation;
  double payload_kg = 0.0;  ///< the most it carries on one trip
  std::string name;         ///< optional label ("r1")
};

/// Load and unload dwell: how long a robot stands at the depot, resp. the workstation.
struct Dwell {
  common::Duration load_s = 0.0;
  common::Duration unload_s = 0.0;
};

/// A workstation's shortage notification: bring `quantity` units of `material`.
struct Notification {
  std::int64_t id = 0;  ///< unique among the notifications of a dispatcher
  common::StationIndex workstation = common::kNoStation;
  std::string material;
  int quantity = 1;                ///< units, >= 1
  common::Time release_s = 0.0;    ///< notified then: a robot sets off for it no earlier
  std::optional<common::Time> due_s;  ///< wanted by then (lateness is reported, and weighted when asked)
};

/// What a workshop's delivery service is: materials, depots, robots, dwell.
struct DeliverySetup {
  std::vector<Material> materials;
  std::vector<Depot> depots;
  std::vector<DeliveryRobot> robots;
  Dwell dwell;
};

/// Everything one tasks file holds (format: docs/dispatcher.md, config/tasks/).
struct TaskConfig {
  std::string source_file;  ///< where it was loaded from, for messages
  DeliverySetup setup;
  std::vector<Notification> notifications;  ///< in file order
};

}  // namespace rail_planner::tasks
