#pragma once

#include <string>

#include "rail_planner/tasks/task_config.hpp"
#include "rail_planner/track/workshop_config.hpp"

namespace rail_planner::tasks {

/**
 * Parses a tasks file (materials, depots, robots, dwell, notifications; format
 * in docs/dispatcher.md) for a workshop. Strict like the workshop loader:
 * unknown, missing and duplicate keys, wrong types, out-of-range values and
 * dangling references (a station the workshop does not have, a depot that is
 * no material station, a material no depot stocks, a robot the workshop's
 * fleet does not have) are all reported at once, with the key path and line.
 *
 * A robot's start is its workshop home; its `home` depot defaults to the
 * same station; its payload_kg defaults to the workshop's (an error when
 * neither gives one). Workshop robots not listed do not deliver.
 *
 * @param yaml_text the file's contents
 * @param file_name_for_messages the name ConfigError reports
 * @param workshop the workshop the tasks are for (stations, fleet)
 * @return the tasks, with station ids turned into the workshop's indices
 * @throw common::ConfigError listing every problem
 */
TaskConfig parseTaskConfig(const std::string& yaml_text, const std::string& file_name_for_messages,
                           const track::WorkshopConfig& workshop);

/**
 * Reads and parses a tasks file.
 * @param path the file
 * @param workshop the workshop the tasks are for
 * @return the tasks
 * @throw common::ConfigError when the file cannot be read or has problems
 */
TaskConfig loadTaskConfig(const std::string& path, const track::WorkshopConfig& workshop);

}  // namespace rail_planner::tasks
