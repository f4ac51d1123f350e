// libFuzzer target: parseMovingAiScenario returns agents or throws
// ConfigError; the agents are then checked against a small fixed map.
#include <cstddef>
#include <cstdint>
#include <string>

#include "rail_planner/common/config_error.hpp"
#include "rail_planner/track/moving_ai_loader.hpp"

namespace {

const rail_planner::track::MovingAiMap& fixedMap() {
  static const rail_planner::track::MovingAiMap map = rail_planner::track::parseMovingAiMap(
      "type octile\nheight 3\nwidth 4\nmap\n.@..\nG.T.\n@S..\n", "fixed.map");
  return map;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const auto agents = rail_planner::track::parseMovingAiScenario(text, "fuzz.scen", 64);
    rail_planner::track::checkScenarioAgainstMap(agents, fixedMap(), "fuzz.scen");
  } catch (const rail_planner::common::ConfigError&) {
  }
  return 0;
}
