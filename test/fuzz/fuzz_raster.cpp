// libFuzzer target: parseRaster returns a track or throws ConfigError.
#include <cstddef>
#include <cstdint>
#include <string>

#include "rail_planner/common/config_error.hpp"
#include "rail_planner/track/raster_loader.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const rail_planner::track::TrackMap map = rail_planner::track::parseRaster(text, 5.0, "fuzz.txt");
    (void)map.componentCount();
  } catch (const rail_planner::common::ConfigError&) {
  }
  return 0;
}
