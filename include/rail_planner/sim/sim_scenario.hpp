#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "rail_planner/common/types.hpp"
#include "rail_planner/tasks/task_config.hpp"
#include "rail_planner/track/workshop_config.hpp"

namespace rail_planner::sim {

/// What a simulation runs: the workshop, its delivery service and where the work comes from.
struct SimScenario {
  /// Track, kinematics and the session: section (its fleet list is not used: `delivery.robots` is the fleet).
  track::WorkshopConfig workshop;
  /// Materials, depots, the robots (the fleet) and dwell times.
  tasks::DeliverySetup delivery;
  /// Notifications given in advance (a tasks file's), released at their release_s.
  std::vector<tasks::Notification> notifications;
  /// Plus a Poisson stream of notifications at this rate (per hour, 0: none):
  /// a uniform workstation of `workstations`, a uniform material, 1 to 3 units.
  double rate_per_hour = 0.0;
  /// Where the stream's notifications go; empty: every workstation of the map.
  std::vector<common::StationIndex> workstations;
};

/**
 * A delivery service on a workshop without a tasks file: every material
 * station is a depot of one material "part" (1 kg a unit), dwell 20 s to
 * load and 15 s to unload, no robots yet (withFleet()).
 * @param workshop the workshop
 * @return the setup
 * @throw std::invalid_argument when the map has no material station
 */
tasks::DeliverySetup workshopDeliverySetup(const track::WorkshopConfig& workshop);

/**
 * A fleet of `robots` for a setup: its own robots first (up to `robots`), then
 * new ones, numbered on from the largest id, each starting at (and going home
 * to) a junction of two segments that is no neighbour of a depot, spread
 * evenly over the map's junctions (when those run out, the other junctions
 * too); payload: the largest of the setup's
 * robots (or of the workshop's fleet; else 40 kg); priorities 1..10 in turn.
 * @param workshop the workshop
 * @param setup the setup (its robots are kept in order)
 * @param robots how many, >= 1
 * @return the setup with that fleet
 * @throw std::invalid_argument when robots is 0 or the map has not enough free junctions
 */
tasks::DeliverySetup withFleet(const track::WorkshopConfig& workshop, tasks::DeliverySetup setup,
                               std::size_t robots);

}  // namespace rail_planner::sim
