#pragma once

#include <string>

#include "rail_planner/track/workshop_config.hpp"

namespace rail_planner::track {

/**
 * The workshop YAML text of `config`, in the explicit form (stations and
 * segments, `direction: forward` on the one-way ones, every length given),
 * with its kinematics and fleet; loadWorkshopConfig() reads it back to the same
 * stations, segments, kinematics and fleet. The session section is not written.
 *
 * @param config what to write
 * @param comment text put at the top as `#` comment lines (may be empty)
 */
std::string workshopYaml(const WorkshopConfig& config, const std::string& comment = "");

}  // namespace rail_planner::track
