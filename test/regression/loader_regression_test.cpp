// Replays inputs that once crashed or hung a loader (found by scripts/fuzz.sh)
// and the fuzz seeds: each must end in a value or a ConfigError, never in a
// crash, a hang or another exception.
//
// test/regression/inputs/<fuzz target>/<file> holds the bad inputs; the
// target's name says which parser reads them (as in test/fuzz/<target>.cpp).
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "rail_planner/common/config_error.hpp"
#include "rail_planner/track/moving_ai_loader.hpp"
#include "rail_planner/track/raster_loader.hpp"
#include "rail_planner/track/workshop_loader.hpp"

namespace rail_planner::track {
namespace {

namespace fs = std::filesystem;

using Parser = std::function<void(const std::string& text)>;

const std::map<std::string, Parser>& parsers() {
  static const std::map<std::string, Parser> by_target = {
      {"fuzz_workshop_config",
       [](const std::string& text) {
         const WorkshopConfig config = parseWorkshopConfig(text, "input.yaml");
         (void)config.track.check(config.kinematics);
       }},
      {"fuzz_raster", [](const std::string& text) { (void)parseRaster(text, 5.0, "input.txt"); }},
      {"fuzz_moving_ai_map",
       [](const std::string& text) { (void)parseMovingAiMap(text, "input.map"); }},
      {"fuzz_moving_ai_scenario",
       [](const std::string& text) {
         static const MovingAiMap map = parseMovingAiMap(
             "type octile\nheight 3\nwidth 4\nmap\n.@..\nG.T.\n@S..\n", "fixed.map");
         checkScenarioAgainstMap(parseMovingAiScenario(text, "input.scen", 64), map, "input.scen");
       }},
  };
  return by_target;
}

std::string readAll(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

/// (target, file) for every file under `root`/<target>/.
std::vector<std::pair<std::string, fs::path>> inputsUnder(const fs::path& root) {
  std::vector<std::pair<std::string, fs::path>> inputs;
  if (!fs::is_directory(root)) return inputs;
  for (const auto& target_dir : fs::directory_iterator(root)) {
    if (!target_dir.is_directory()) continue;
    for (const auto& file : fs::directory_iterator(target_dir.path())) {
      if (file.is_regular_file()) {
        inputs.emplace_back(target_dir.path().filename().string(), file.path());
      }
    }
  }
  std::sort(inputs.begin(), inputs.end());
  return inputs;
}

TEST(LoaderRegressionTest, FormerCrashesEndInAConfigError) {
  const auto inputs = inputsUnder(fs::path(TEST_SOURCE_DIR) / "regression" / "inputs");
  ASSERT_FALSE(inputs.empty());
  for (const auto& [target, file] : inputs) {
    SCOPED_TRACE(file.string());
    const auto parser = parsers().find(target);
    ASSERT_NE(parser, parsers().end()) << "no parser for the folder " << target;
    EXPECT_THROW(parser->second(readAll(file)), common::ConfigError);
  }
}

TEST(LoaderRegressionTest, FuzzSeedsLoadOrFailCleanly) {
  const auto seeds = inputsUnder(fs::path(TEST_SOURCE_DIR) / "fuzz" / "corpus");
  ASSERT_FALSE(seeds.empty());
  std::size_t loaded = 0;
  for (const auto& [target, file] : seeds) {
    SCOPED_TRACE(file.string());
    const auto parser = parsers().find(target);
    ASSERT_NE(parser, parsers().end()) << "no parser for the folder " << target;
    try {
      parser->second(readAll(file));
      ++loaded;
    } catch (const common::ConfigError&) {
    }
  }
  EXPECT_GT(loaded, 0u);  // the valid seeds really are valid
}

}  // namespace
}  // namespace rail_planner::track
