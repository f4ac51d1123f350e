#pragma once

#include <string>

#include "rail_planner/track/workshop_config.hpp"

namespace rail_planner::track {

/**
 * Loads a workshop YAML file: name, kinematics, track (explicit stations and
 * segments, or the raster form) and fleet. The format is documented at the top
 * of config/workshop_demo.yaml.
 *
 * The loader is strict: unknown keys, missing required keys, wrong types,
 * duplicate ids, dangling references, non-positive lengths, segments shorter
 * than L_a + L_n and out-of-range kinematics are all reported, every problem
 * of the file at once, with its key path and 1-based line and column.
 *
 * @param path the YAML file
 * @return the parsed configuration; `source_file` is `path`
 * @throw common::ConfigError when the file cannot be read or has any problem
 */
WorkshopConfig loadWorkshopConfig(const std::string& path);

/**
 * Same as loadWorkshopConfig() on text already in memory.
 *
 * @param yaml_text the YAML document
 * @param file_name_for_messages the name ConfigError messages give as the file
 *        (also the config's `source_file`, and its `name` when the text has none)
 * @return the parsed configuration
 * @throw common::ConfigError on a YAML syntax error or any problem of the content
 */
WorkshopConfig parseWorkshopConfig(const std::string& yaml_text,
                                   const std::string& file_name_for_messages);

}  // namespace rail_planner::track
