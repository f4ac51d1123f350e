#pragma once

#include <string>
#include <vector>

#include "rail_planner/planning/fleet_planner.hpp"
#include "rail_planner/track/workshop_config.hpp"

namespace rail_planner::planning {

/**
 * Loads a requests YAML file for `rail_planner fleet` (format:
 * docs/fleet_requests.md; example config/requests/demo_requests.yaml):
 *
 *   requests:
 *     - {robot: 1, priority: 1, start: 12, goal: 76, release_s: 0.0}
 *
 * Per request: `robot` (integer, required, unique), `priority` (integer >= 1,
 * smaller = higher; optional for a robot of the config's fleet, whose priority
 * it then takes), `start` (station id; optional for a fleet robot: its home),
 * `goal` (station id, required), `release_s` (seconds >= 0, optional, default
 * 0), `deadline_s` (seconds > release_s, optional). When the config lists a
 * fleet, every robot must be in it. Starts must be distinct.
 *
 * Strict: unknown keys, duplicate keys, missing required keys, wrong types,
 * out-of-range values, unknown station ids, duplicate robots and shared
 * starts are all reported at once, each with its key path and line.
 *
 * @param path the YAML file
 * @param config the workshop the requests are for (station ids, fleet)
 * @return the requests in file order (station ids resolved to indices)
 * @throw common::ConfigError when the file cannot be read or has any problem
 */
std::vector<Request> loadFleetRequests(const std::string& path,
                                            const track::WorkshopConfig& config);

/**
 * loadFleetRequests() on text in memory.
 * @param yaml_text the YAML document
 * @param file_name the name ConfigError messages give as the file
 * @param config the workshop the requests are for
 * @return the requests in file order
 * @throw common::ConfigError on a YAML syntax error or any problem of the content
 */
std::vector<Request> parseFleetRequests(const std::string& yaml_text,
                                             const std::string& file_name,
                                             const track::WorkshopConfig& config);

}  // namespace rail_planner::planning
