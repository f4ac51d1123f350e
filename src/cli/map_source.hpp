#pragma once

#include <string>

#include "rail_planner/track/workshop_config.hpp"

namespace rail_planner::cli {

/// What kind of file a map came from.
enum class MapFormat { WorkshopYaml, MovingAi, Raster };

/// A map of any supported format, as a WorkshopConfig (kinematics default to
/// the library's for formats that carry none; the fleet is then empty).
struct LoadedMap {
  track::WorkshopConfig config;
  MapFormat format = MapFormat::WorkshopYaml;
};

/// Loads by extension: .yaml/.yml workshop file, .map Moving AI grid, else the
/// paper's raster form. @throw common::ConfigError from the loaders
LoadedMap loadAnyMap(const std::string& path, double cell_m);

const char* toString(MapFormat format);

}  // namespace rail_planner::cli
