#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "rail_planner/common/types.hpp"
#include "rail_planner/track/track_map.hpp"

namespace rail_planner::track {

/// A cell of a Moving AI grid: x = column, y = row, (0, 0) the upper-left corner.
struct GridCell {
  int x = 0;
  int y = 0;
  friend bool operator==(const GridCell& a, const GridCell& b) { return a.x == b.x && a.y == b.y; }
  friend bool operator!=(const GridCell& a, const GridCell& b) { return !(a == b); }
};

/**
 * A Moving AI `.map` grid turned into a track: one junction station per
 * passable cell (id = y * width + x + 1, position (x * cell_m, y * cell_m)),
 * 4-neighbour segments of length cell_m.
 */
struct MovingAiMap {
  int width = 0;
  int height = 0;
  double cell_m = 1.0;
  TrackMap track;
  std::vector<common::StationIndex> station_of_cell;  ///< y * width + x -> station or kNoStation
  std::vector<GridCell> cell_of_station;              ///< station index -> its cell

  /// The cell of a station. @throw std::out_of_range on a bad index
  GridCell cellOf(common::StationIndex station) const;
  /// The station on cell (x, y); nullopt when the cell is blocked or off the grid.
  std::optional<common::StationIndex> stationAt(int x, int y) const;
};

/// One agent (line) of a Moving AI `.scen` file.
struct ScenarioAgent {
  int bucket = 0;
  std::string map_name;        ///< the map file name the line gives
  int map_width = 0;
  int map_height = 0;
  GridCell start;
  GridCell goal;
  double optimal_length = 0.0; ///< single-agent octile distance, as in the file
  int line = 0;                ///< 1-based line in the scenario file, for messages
};

/**
 * Parses a Moving AI `.map` (format: ../shared/data/mapf/README.md): the
 * header lines `type octile`, `height H`, `width W` (either order), `map`, then
 * H rows of W characters; `.` `G` `S` passable, `@` `O` `T` `W` blocked.
 *
 * @param text the file contents
 * @param file_name the name ConfigError messages give as the file
 * @param cell_m the side of a cell in metres, finite and > 0
 * @return the grid and its track
 * @throw common::ConfigError listing every problem (bad header, wrong row
 *        count or width, unknown characters) with its line
 * @throw std::invalid_argument when cell_m is not finite and > 0
 */
MovingAiMap parseMovingAiMap(const std::string& text, const std::string& file_name,
                             double cell_m = 1.0);

/**
 * parseMovingAiMap() on a file.
 * @param path the `.map` file
 * @param cell_m the side of a cell in metres, finite and > 0
 * @return the grid and its track
 * @throw common::ConfigError when the file cannot be read or has any problem
 * @throw std::invalid_argument when cell_m is not finite and > 0
 */
MovingAiMap loadMovingAiMap(const std::string& path, double cell_m = 1.0);

/**
 * Parses the first `max_agents` agents of a Moving AI `.scen` file: the line
 * `version 1`, then one agent a line with 9 tab-separated fields (bucket, map
 * name, map width, map height, start x, start y, goal x, goal y, optimal
 * length). Lines after the first `max_agents` agents are not read. Empty lines
 * are skipped.
 *
 * @param text the file contents
 * @param file_name the name ConfigError messages give as the file
 * @param max_agents how many agents to read at most
 * @return min(max_agents, agents in the file) agents, in file order
 * @throw common::ConfigError listing every problem of the lines read (bad
 *        version line, wrong field count, non-numbers, cells outside the
 *        declared map size) with its line
 */
std::vector<ScenarioAgent> parseMovingAiScenario(const std::string& text,
                                                 const std::string& file_name,
                                                 std::size_t max_agents);

/**
 * parseMovingAiScenario() on a file.
 * @param path the `.scen` file
 * @param max_agents how many agents to read at most
 * @return min(max_agents, agents in the file) agents, in file order
 * @throw common::ConfigError when the file cannot be read or has any problem
 */
std::vector<ScenarioAgent> loadMovingAiScenario(const std::string& path, std::size_t max_agents);

/**
 * Checks scenario agents against the map they are for: the declared size
 * matches, starts and goals lie on passable cells, no two agents share a start
 * or a goal.
 *
 * @param agents agents from parseMovingAiScenario()
 * @param map the map
 * @param scenario_file the scenario's name for messages
 * @throw common::ConfigError listing every problem with the agent's line
 */
void checkScenarioAgainstMap(const std::vector<ScenarioAgent>& agents, const MovingAiMap& map,
                             const std::string& scenario_file);

}  // namespace rail_planner::track
