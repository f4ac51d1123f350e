// libFuzzer target: parseMovingAiMap returns a grid or throws ConfigError,
// and a grid that loads has consistent cell <-> station mappings.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "rail_planner/common/config_error.hpp"
#include "rail_planner/track/moving_ai_loader.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const rail_planner::track::MovingAiMap map =
        rail_planner::track::parseMovingAiMap(text, "fuzz.map");
    for (rail_planner::common::StationIndex i = 0; i < map.track.stationCount(); ++i) {
      const rail_planner::track::GridCell cell = map.cellOf(i);
      if (map.stationAt(cell.x, cell.y) != i) std::abort();
    }
  } catch (const rail_planner::common::ConfigError&) {
  }
  return 0;
}
