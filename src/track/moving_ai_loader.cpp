#include "rail_planner/track/moving_ai_loader.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <limits>
#include <map>
#include <sstream>
#include <stdexcept>
#include <system_error>
#include <tuple>
#include <utility>

#include "common/problem_collector.hpp"
#include "common/text_file.hpp"
#include "track/internal/grid_builder.hpp"

namespace rail_planner::track {

namespace {

// Sizes beyond this are not Moving AI maps; the limit keeps ids and
// positions exact and the products below in range.
constexpr long long kMaxGridSide = 1'000'000;

std::vector<std::string> splitWhitespace(const std::string& line) {
  std::vector<std::string> tokens;
  std::istringstream in(line);
  std::string token;
  while (in >> token) tokens.push_back(token);
  return tokens;
}

std::vector<std::string> splitTabs(const std::string& line) {
  std::vector<std::string> fields;
  std::size_t start = 0;
  while (true) {
    const std::size_t tab = line.find('\t', start);
    fields.emplace_back(line, start, tab == std::string::npos ? std::string::npos : tab - start);
    if (tab == std::string::npos) break;
    start = tab + 1;
  }
  return fields;
}

bool isBlank(const std::string& line) {
  return line.find_first_not_of(" \t") == std::string::npos;
}

template <typename Int>
std::optional<Int> parseInteger(const std::string& text) {
  Int value{};
  const char* begin = text.data();
  const char* end = begin + text.size();
  const auto [ptr, ec] = std::from_chars(begin, end, value);
  if (ec != std::errc() || ptr != end || text.empty()) return std::nullopt;
  return value;
}

std::optional<double> parseReal(const std::string& text) {
  double value = 0.0;
  const char* begin = text.data();
  const char* end = begin + text.size();
  const auto [ptr, ec] = std::from_chars(begin, end, value);
  if (ec != std::errc() || ptr != end || text.empty() || !std::isfinite(value)) return std::nullopt;
  return value;
}

void requireCellSize(double cell_m, const char* where) {
  if (!std::isfinite(cell_m) || cell_m <= 0.0) {
    std::ostringstream message;
    message << "[" << where << "] cell_m must be finite and > 0, got " << cell_m;
    throw std::invalid_argument(message.str());
  }
}

int lineNumber(std::size_t index) { return static_cast<int>(index + 1); }

std::string quoted(const std::string& text) {
  constexpr std::size_t kShown = 40;
  std::string shown;
  for (char c : text.substr(0, kShown)) {
    const auto byte = static_cast<unsigned char>(c);
    shown += (byte >= 0x20 && byte < 0x7f) ? c : '?';
  }
  return "\"" + shown + (text.size() > kShown ? "...\"" : "\"");
}

// The header of a .map: type, height, width in any order, then "map".
struct MapHeader {
  std::optional<long long> height;
  std::optional<long long> width;
  bool has_type = false;
  std::optional<std::size_t> map_line;  // index of the "map" line
};

MapHeader parseHeader(const std::vector<std::string>& lines, common::ProblemCollector& problems) {
  MapHeader header;
  for (std::size_t i = 0; i < lines.size(); ++i) {
    const std::vector<std::string> tokens = splitWhitespace(lines[i]);
    const int line = lineNumber(i);
    if (tokens.empty()) continue;
    const std::string& key = tokens[0];
    if (key == "map" && tokens.size() == 1) {
      header.map_line = i;
      break;
    }
    if (key != "type" && key != "height" && key != "width") {
      problems.add("", line, 1,
                   "expected a header line 'type octile', 'height H', 'width W' or 'map', got " +
                       quoted(lines[i]));
      continue;
    }
    if (tokens.size() != 2) {
      problems.add(key, line, 1, "expected '" + key + " <value>', got " + quoted(lines[i]));
      continue;
    }
    if (key == "type") {
      if (header.has_type) problems.add(key, line, 1, "duplicate header line");
      header.has_type = true;
      if (tokens[1] != "octile") {
        problems.add(key, line, 1, "unsupported map type " + quoted(tokens[1]) +
                                       " (only 'octile' is defined)");
      }
      continue;
    }
    std::optional<long long>& target = key == "height" ? header.height : header.width;
    if (target) problems.add(key, line, 1, "duplicate header line");
    const std::optional<long long> value = parseInteger<long long>(tokens[1]);
    if (!value || *value < 1 || *value > kMaxGridSide) {
      problems.add(key, line, 1,
                   "expected an integer in [1, " + std::to_string(kMaxGridSide) + "], got " +
                       quoted(tokens[1]));
      target = -1;  // present but unusable
    } else if (!target) {
      target = value;
    }
  }
  const int end_line = lineNumber(lines.empty() ? 0 : lines.size() - 1);
  if (!header.has_type) problems.add("type", end_line, 0, "missing header line 'type octile'");
  if (!header.height) problems.add("height", end_line, 0, "missing header line 'height H'");
  if (!header.width) problems.add("width", end_line, 0, "missing header line 'width W'");
  if (!header.map_line) problems.add("map", end_line, 0, "missing line 'map' before the grid");
  return header;
}

}  // namespace

GridCell MovingAiMap::cellOf(common::StationIndex station) const {
  if (station >= cell_of_station.size()) {
    throw std::out_of_range("[MovingAiMap::cellOf] station index " + std::to_string(station) +
                            " out of range");
  }
  return cell_of_station[station];
}

std::optional<common::StationIndex> MovingAiMap::stationAt(int x, int y) const {
  if (x < 0 || y < 0 || x >= width || y >= height) return std::nullopt;
  const common::StationIndex station =
      station_of_cell[static_cast<std::size_t>(y) * static_cast<std::size_t>(width) +
                      static_cast<std::size_t>(x)];
  if (station == common::kNoStation) return std::nullopt;
  return station;
}

MovingAiMap parseMovingAiMap(const std::string& text, const std::string& file_name,
                             double cell_m) {
  requireCellSize(cell_m, "parseMovingAiMap");
  common::ProblemCollector problems(file_name);
  const std::vector<std::string> lines = common::splitLines(text);
  const MapHeader header = parseHeader(lines, problems);
  if (!problems.empty()) problems.throwIfAny();

  const auto height = static_cast<std::size_t>(*header.height);
  const auto width = static_cast<std::size_t>(*header.width);
  const std::size_t first_row = *header.map_line + 1;
  const std::size_t rows_present = lines.size() > first_row ? lines.size() - first_row : 0;
  if (rows_present < height) {
    problems.add("map", lineNumber(lines.size() - 1), 0,
                 "the header says height " + std::to_string(height) + " but only " +
                     std::to_string(rows_present) + " grid rows follow");
  }
  const std::size_t rows = std::min(rows_present, height);
  for (std::size_t r = 0; r < rows; ++r) {
    const std::string& row = lines[first_row + r];
    if (row.size() != width) {
      problems.add("map", lineNumber(first_row + r), 1,
                   "grid row " + std::to_string(r) + " has " + std::to_string(row.size()) +
                       " cells, the header says width " + std::to_string(width));
    }
    for (std::size_t c = 0; c < row.size(); ++c) {
      const char ch = row[c];
      const bool known = ch == '.' || ch == 'G' || ch == 'S' || ch == '@' || ch == 'O' ||
                         ch == 'T' || ch == 'W';
      if (!known) {
        const auto byte = static_cast<unsigned char>(ch);
        problems.add("map", lineNumber(first_row + r), static_cast<int>(c + 1),
                     "unknown map character " +
                         ((byte >= 0x21 && byte < 0x7f) ? std::string("'") + ch + "'"
                                                        : "byte " + std::to_string(byte)) +
                         " (passable: . G S; blocked: @ O T W)");
      }
    }
  }
  for (std::size_t i = first_row + rows; i < lines.size(); ++i) {
    if (!isBlank(lines[i])) {
      problems.add("map", lineNumber(i), 1,
                   "unexpected text after the " + std::to_string(height) + " grid rows");
      break;
    }
  }
  problems.throwIfAny();

  // Every row is now known to hold `width` characters: the grid is bounded by the text.
  std::vector<std::optional<StationKind>> cells(width * height);
  for (std::size_t r = 0; r < height; ++r) {
    const std::string& row = lines[first_row + r];
    for (std::size_t c = 0; c < width; ++c) {
      const char ch = row[c];
      if (ch == '.' || ch == 'G' || ch == 'S') cells[r * width + c] = StationKind::Junction;
    }
  }
  internal::GridTrack grid = internal::buildGridTrack(width, height, cells, cell_m);
  MovingAiMap map;
  map.width = static_cast<int>(width);
  map.height = static_cast<int>(height);
  map.cell_m = cell_m;
  map.track = std::move(grid.track);
  map.station_of_cell = std::move(grid.station_of_cell);
  map.cell_of_station = std::move(grid.cell_of_station);
  return map;
}

MovingAiMap loadMovingAiMap(const std::string& path, double cell_m) {
  requireCellSize(cell_m, "loadMovingAiMap");
  return parseMovingAiMap(common::readTextFile(path), path, cell_m);
}

std::vector<ScenarioAgent> parseMovingAiScenario(const std::string& text,
                                                 const std::string& file_name,
                                                 std::size_t max_agents) {
  common::ProblemCollector problems(file_name);
  const std::vector<std::string> lines = common::splitLines(text);
  std::vector<ScenarioAgent> agents;
  std::size_t i = 0;
  while (i < lines.size() && isBlank(lines[i])) ++i;
  if (i == lines.size()) {
    throw common::ConfigError(file_name, "version", 1, 0,
                              "empty scenario file: expected a line 'version 1'");
  }
  {
    const std::vector<std::string> tokens = splitWhitespace(lines[i]);
    if (tokens.size() != 2 || tokens[0] != "version" || !parseReal(tokens[1])) {
      problems.add("version", lineNumber(i), 1,
                   "expected the first line 'version 1', got " + quoted(lines[i]));
    }
    ++i;
  }
  static const char* const kFieldNames[] = {"bucket",  "map",     "map_width",
                                            "map_height", "start_x", "start_y",
                                            "goal_x",  "goal_y",  "optimal_length"};
  for (; i < lines.size() && agents.size() < max_agents; ++i) {
    if (isBlank(lines[i])) continue;
    const int line = lineNumber(i);
    std::vector<std::string> fields = splitTabs(lines[i]);
    if (fields.size() == 1) fields = splitWhitespace(lines[i]);
    if (fields.size() != 9) {
      problems.add("", line, 1,
                   "expected 9 tab-separated fields (bucket, map, map width, map height, "
                   "start x, start y, goal x, goal y, optimal length), found " +
                       std::to_string(fields.size()));
      continue;
    }
    ScenarioAgent agent;
    agent.line = line;
    agent.map_name = fields[1];
    bool ok = true;
    int values[9] = {};
    for (int f : {0, 2, 3, 4, 5, 6, 7}) {
      const std::optional<int> value = parseInteger<int>(fields[f]);
      if (!value || *value < 0) {
        problems.add(kFieldNames[f], line, 0,
                     std::string("expected a non-negative integer, got ") + quoted(fields[f]));
        ok = false;
      } else {
        values[f] = *value;
      }
    }
    const std::optional<double> optimal = parseReal(fields[8]);
    if (!optimal || *optimal < 0.0) {
      problems.add(kFieldNames[8], line, 0,
                   "expected a finite number >= 0, got " + quoted(fields[8]));
      ok = false;
    }
    if (agent.map_name.empty()) {
      problems.add(kFieldNames[1], line, 0, "empty map name");
      ok = false;
    }
    if (!ok) continue;
    agent.bucket = values[0];
    agent.map_width = values[2];
    agent.map_height = values[3];
    agent.start = {values[4], values[5]};
    agent.goal = {values[6], values[7]};
    agent.optimal_length = *optimal;
    for (const auto& [cell, what] : {std::pair{agent.start, "start"}, std::pair{agent.goal, "goal"}}) {
      if (cell.x >= agent.map_width || cell.y >= agent.map_height) {
        problems.add(what, line, 0,
                     std::string(what) + " (" + std::to_string(cell.x) + ", " +
                         std::to_string(cell.y) + ") lies outside the " +
                         std::to_string(agent.map_width) + " x " +
                         std::to_string(agent.map_height) + " map");
        ok = false;
      }
    }
    if (ok) agents.push_back(std::move(agent));
  }
  problems.throwIfAny();
  return agents;
}

std::vector<ScenarioAgent> loadMovingAiScenario(const std::string& path, std::size_t max_agents) {
  return parseMovingAiScenario(common::readTextFile(path), path, max_agents);
}

void checkScenarioAgainstMap(const std::vector<ScenarioAgent>& agents, const MovingAiMap& map,
                             const std::string& scenario_file) {
  common::ProblemCollector problems(scenario_file);
  std::map<std::pair<int, int>, int> start_line;
  std::map<std::pair<int, int>, int> goal_line;
  for (const ScenarioAgent& agent : agents) {
    if (agent.map_width != map.width || agent.map_height != map.height) {
      problems.add("map_width", agent.line, 0,
                   "the line is for a " + std::to_string(agent.map_width) + " x " +
                       std::to_string(agent.map_height) + " map, the map is " +
                       std::to_string(map.width) + " x " + std::to_string(map.height));
    }
    for (const auto& [cell, what, seen] :
         {std::tuple{agent.start, "start", &start_line}, std::tuple{agent.goal, "goal", &goal_line}}) {
      const std::string where =
          "(" + std::to_string(cell.x) + ", " + std::to_string(cell.y) + ")";
      if (!map.stationAt(cell.x, cell.y)) {
        problems.add(what, agent.line, 0,
                     std::string(what) + " " + where + " is not a passable cell of the map");
        continue;
      }
      const auto [it, inserted] = seen->emplace(std::pair{cell.x, cell.y}, agent.line);
      if (!inserted) {
        problems.add(what, agent.line, 0,
                     std::string(what) + " " + where + " is also the " + what +
                         " of the agent on line " + std::to_string(it->second));
      }
    }
  }
  problems.throwIfAny();
}

}  // namespace rail_planner::track
