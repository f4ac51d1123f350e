// libFuzzer target: parseWorkshopConfig must either return or throw
// ConfigError on any input; anything else (a crash, a sanitizer report,
// another exception) is a bug.
#include <cstddef>
#include <cstdint>
#include <string>

#include "rail_planner/common/config_error.hpp"
#include "rail_planner/track/workshop_loader.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const rail_planner::track::WorkshopConfig config =
        rail_planner::track::parseWorkshopConfig(text, "fuzz.yaml");
    // A config that loads is usable: its track checks without throwing.
    (void)config.track.check(config.kinematics);
  } catch (const rail_planner::common::ConfigError&) {
  }
  return 0;
}
