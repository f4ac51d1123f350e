#include "cli/map_source.hpp"

#include <filesystem>

#include "rail_planner/track/moving_ai_loader.hpp"
#include "rail_planner/track/raster_loader.hpp"
#include "rail_planner/track/workshop_loader.hpp"

namespace rail_planner::cli {

const char* toString(MapFormat format) {
  switch (format) {
    case MapFormat::WorkshopYaml: return "workshop YAML";
    case MapFormat::MovingAi: return "Moving AI map";
    case MapFormat::Raster: return "raster grid";
  }
  return "unknown";
}

LoadedMap loadAnyMap(const std::string& path, double cell_m) {
  const std::string extension = std::filesystem::path(path).extension().string();
  LoadedMap loaded;
  if (extension == ".yaml" || extension == ".yml") {
    loaded.config = track::loadWorkshopConfig(path);
    loaded.format = MapFormat::WorkshopYaml;
    return loaded;
  }
  loaded.config.source_file = path;
  loaded.config.name = std::filesystem::path(path).stem().string();
  if (extension == ".map") {
    loaded.config.track = track::loadMovingAiMap(path, cell_m).track;
    loaded.format = MapFormat::MovingAi;
  } else {
    loaded.config.track = track::loadRasterFile(path, cell_m);
    loaded.format = MapFormat::Raster;
  }
  return loaded;
}

}  // namespace rail_planner::cli
