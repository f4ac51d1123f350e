#include "rail_planner/track/workshop_loader.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <filesystem>
#include <initializer_list>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "common/problem_collector.hpp"
#include "common/text_file.hpp"
#include "common/yaml_reader.hpp"
#include "track/internal/raster_grid.hpp"

namespace rail_planner::track {

namespace {

using common::ProblemCollector;
using common::yaml::Entry;
using common::yaml::Fields;
using common::yaml::Reader;
using common::yaml::columnOf;
using common::yaml::describe;
using common::yaml::indexed;
using common::yaml::lineOf;
using common::yaml::shortened;

/// Reads `kinematics:`; nullopt when any key is missing or bad.
std::optional<Kinematics> readKinematics(Reader& reader, const Fields& top) {
  const Entry* entry = top.find("kinematics");
  if (entry == nullptr) return std::nullopt;
  const std::size_t before = reader.problemCount();
  const std::optional<Fields> fields =
      reader.fields(entry->value, entry->key_mark, "kinematics",
                    {"v_s", "v_g", "L_n", "L_a", "max_robots_per_segment", "turn_angle_deg"}, {});
  if (!fields) return std::nullopt;
  Kinematics kinematics;
  const auto v_s = reader.number(*fields, "v_s");
  const auto v_g = reader.number(*fields, "v_g");
  const auto l_n = reader.number(*fields, "L_n");
  const auto l_a = reader.number(*fields, "L_a");
  const auto max_robots = reader.integer<int>(*fields, "max_robots_per_segment");
  const auto turn = reader.number(*fields, "turn_angle_deg");
  if (reader.problemCount() != before) return std::nullopt;
  kinematics.straight_speed_mps = *v_s;
  kinematics.turn_speed_mps = *v_g;
  kinematics.station_zone_m = *l_n;
  kinematics.robot_length_m = *l_a;
  kinematics.max_robots_per_segment = *max_robots;
  kinematics.turn_angle_deg = *turn;
  // Kinematics::problems() starts each message with the key it is about.
  for (const std::string& message : kinematics.problems()) {
    const std::string key = message.substr(0, message.find(' '));
    const Entry* bad = fields->find(key);
    reader.report(bad != nullptr ? fields->pathOf(key) : std::string("kinematics"),
                  bad != nullptr ? bad->valueMark() : fields->mark(), message);
  }
  if (reader.problemCount() != before) return std::nullopt;
  return kinematics;
}

std::string describeLength(double length_m) {
  std::ostringstream out;
  out << length_m;
  return out.str();
}

/// Reads the optional `session:` section: each key a finite number > 0, and a
/// roll period below the horizon when the file gives both.
SessionSettings readSession(Reader& reader, const Fields& top) {
  SessionSettings settings;
  const Entry* entry = top.find("session");
  if (entry == nullptr) return settings;
  const std::optional<Fields> fields =
      reader.fields(entry->value, entry->key_mark, "session", {},
                    {"horizon_s", "roll_period_s", "late_tolerance_s", "ahead_tolerance_s",
                     "call_deadline_s", "planner_time_limit_s", "initial_improve_s"});
  if (!fields) return settings;
  const auto positive = [&](const char* key, std::optional<double>& out) {
    const std::optional<double> value = reader.number(*fields, key);
    if (!value) return;
    if (*value <= 0.0) {
      reader.report(fields->pathOf(key), fields->markOf(key),
                    "must be > 0, got " + describeLength(*value));
      return;
    }
    out = *value;
    settings.line_of[key] = lineOf(fields->markOf(key));
  };
  positive("horizon_s", settings.horizon_s);
  positive("roll_period_s", settings.roll_period_s);
  positive("late_tolerance_s", settings.late_tolerance_s);
  positive("ahead_tolerance_s", settings.ahead_tolerance_s);
  positive("call_deadline_s", settings.call_deadline_s);
  positive("planner_time_limit_s", settings.planner_time_limit_s);
  // An improvement budget may be 0 (none): >= 0, unlike the others.
  if (const std::optional<double> value = reader.number(*fields, "initial_improve_s")) {
    if (*value < 0.0) {
      reader.report(fields->pathOf("initial_improve_s"), fields->markOf("initial_improve_s"),
                    "must be >= 0, got " + describeLength(*value));
    } else {
      settings.initial_improve_s = *value;
      settings.line_of["initial_improve_s"] = lineOf(fields->markOf("initial_improve_s"));
    }
  }
  if (settings.horizon_s && settings.roll_period_s && *settings.roll_period_s >= *settings.horizon_s) {
    reader.report(fields->pathOf("roll_period_s"), fields->markOf("roll_period_s"),
                  "must be below horizon_s (" + describeLength(*settings.horizon_s) +
                      "), or the window runs out between rolls; got " +
                      describeLength(*settings.roll_period_s));
  }
  return settings;
}

/// What the track reading leaves for the fleet checks.
struct TrackResult {
  bool usable = false;                  ///< the track had no problem: check fleet homes
  std::set<common::StationId> ids;      ///< every station id that parsed
};

void readExplicitTrack(Reader& reader, const Fields& track, const std::optional<Kinematics>& kin,
                       TrackMap& map, TrackResult& result) {
  const std::size_t before = reader.problemCount();
  std::map<common::StationId, int> line_of_id;
  if (auto stations = reader.list(track, "stations")) {
    if (stations->empty()) {
      reader.report(track.pathOf("stations"), track.find("stations")->valueMark(),
                    "the station list is empty");
    }
    for (std::size_t i = 0; i < stations->size(); ++i) {
      const YAML::Node& item = (*stations)[i];
      const std::string path = indexed(track.pathOf("stations"), i);
      const std::optional<Fields> fields =
          reader.fields(item, track.find("stations")->valueMark(), path,
                        {"id", "kind", "x", "y"}, {"name"});
      if (!fields) continue;
      const std::size_t item_before = reader.problemCount();
      const auto id = reader.integer<common::StationId>(*fields, "id");
      const auto kind_text = reader.string(*fields, "kind");
      const auto x = reader.number(*fields, "x");
      const auto y = reader.number(*fields, "y");
      const auto name = reader.string(*fields, "name");
      std::optional<StationKind> kind;
      if (kind_text) {
        kind = stationKindFromString(*kind_text);
        if (!kind) {
          reader.report(fields->pathOf("kind"), fields->find("kind")->valueMark(),
                        "unknown station kind \"" + shortened(*kind_text) +
                            "\" (expected material_station, workstation or junction)");
        }
      }
      if (id) {
        const int line = lineOf(fields->find("id")->valueMark());
        const auto [it, inserted] = line_of_id.emplace(*id, line);
        if (!inserted) {
          reader.report(fields->pathOf("id"), fields->find("id")->valueMark(),
                        "duplicate station id " + std::to_string(*id) + " (first on line " +
                            std::to_string(it->second) + ")");
          continue;
        }
        result.ids.insert(*id);
      }
      if (reader.problemCount() != item_before) continue;
      try {
        map.addStation(Station{*id, *kind, {*x, *y}, name.value_or("")});
      } catch (const std::invalid_argument& error) {
        reader.report(path, fields->mark(), error.what());
      }
    }
  }
  if (auto segments = reader.list(track, "segments")) {
    std::map<std::pair<common::StationId, common::StationId>, int> line_of_segment;
    for (std::size_t i = 0; i < segments->size(); ++i) {
      const YAML::Node& item = (*segments)[i];
      const std::string path = indexed(track.pathOf("segments"), i);
      const std::optional<Fields> fields = reader.fields(
          item, track.find("segments")->valueMark(), path, {"from", "to"}, {"length_m", "direction"});
      if (!fields) continue;
      const std::size_t item_before = reader.problemCount();
      const auto from = reader.integer<common::StationId>(*fields, "from");
      const auto to = reader.integer<common::StationId>(*fields, "to");
      // given_length stays 0 when length_m is absent or bad (plain double: see cell_m).
      const bool has_length = fields->has("length_m");
      const std::size_t length_before = reader.problemCount();
      const double given_length = reader.number(*fields, "length_m").value_or(0.0);
      if (has_length && given_length <= 0.0 && reader.problemCount() == length_before) {
        reader.report(fields->pathOf("length_m"), fields->find("length_m")->valueMark(),
                      "length_m must be > 0, got " + describeLength(given_length));
      }
      // direction: both (default) or forward = one-way from `from` to `to`.
      SegmentDirection direction = SegmentDirection::Both;
      if (fields->has("direction")) {
        const std::size_t direction_before = reader.problemCount();
        const auto text = reader.string(*fields, "direction");
        const auto parsed = text ? segmentDirectionFromString(*text) : std::nullopt;
        if (parsed) {
          direction = *parsed;
        } else if (reader.problemCount() == direction_before) {
          reader.report(fields->pathOf("direction"), fields->find("direction")->valueMark(),
                        "direction must be both or forward, got '" + *text + "'");
        }
      }
      for (const auto& [end, key] : {std::pair{from, "from"}, std::pair{to, "to"}}) {
        if (end && result.ids.count(*end) == 0) {
          reader.report(fields->pathOf(key), fields->find(key)->valueMark(),
                        "no station with id " + std::to_string(*end));
        }
      }
      if (reader.problemCount() != item_before) continue;
      if (*from == *to) {
        reader.report(path, fields->mark(),
                      "segment from station " + std::to_string(*from) + " to itself");
        continue;
      }
      const auto key = std::minmax(*from, *to);
      const auto [it, inserted] = line_of_segment.emplace(key, lineOf(fields->mark()));
      if (!inserted) {
        reader.report(path, fields->mark(),
                      "duplicate segment " + std::to_string(*from) + "-" + std::to_string(*to) +
                          " (first on line " + std::to_string(it->second) + ")");
        continue;
      }
      const auto a = map.findStation(*from);
      const auto b = map.findStation(*to);
      if (!a || !b) continue;  // the station itself had a problem, already reported
      const double actual =
          has_length ? given_length
                 : (map.station(*a).position_m - map.station(*b).position_m).norm();
      const std::string length_path = has_length ? fields->pathOf("length_m") : path;
      const YAML::Mark length_mark = has_length ? fields->find("length_m")->valueMark() : fields->mark();
      if (!std::isfinite(actual) || actual <= 0.0) {
        reader.report(length_path, length_mark,
                      "segment " + std::to_string(*from) + "-" + std::to_string(*to) +
                          " has length " + describeLength(actual) +
                          " from the station positions: give a length_m > 0");
        continue;
      }
      if (kin && actual < kin->minimumSegmentLength()) {
        reader.report(length_path, length_mark,
                      "segment " + std::to_string(*from) + "-" + std::to_string(*to) + " is " +
                          describeLength(actual) + " m long, shorter than L_a + L_n = " +
                          describeLength(kin->minimumSegmentLength()) +
                          " m: it cannot be driven under the time-window model");
        continue;
      }
      try {
        map.addSegment(*a, *b, actual, direction);
      } catch (const std::exception& error) {
        reader.report(path, fields->mark(), error.what());
      }
    }
  }
  result.usable = reader.problemCount() == before;
}

/// Where each raster cell is in the YAML text, for the two spellings of `rows`.
internal::RasterLocator rasterLocator(const Entry& rows, const std::vector<YAML::Node>& items,
                                      const std::string& yaml_text) {
  const YAML::Mark mark = rows.valueMark();
  if (rows.value.IsScalar()) {
    const bool literal = !mark.is_null() && mark.pos >= 0 &&
                         static_cast<std::size_t>(mark.pos) < yaml_text.size() &&
                         (yaml_text[static_cast<std::size_t>(mark.pos)] == '|');
    if (!literal) {
      return [mark](std::size_t, std::size_t) {
        return internal::TextLocation{lineOf(mark), columnOf(mark)};
      };
    }
    // A literal block: row r is on the (r + 1)-th line after the `|`, indented
    // like its first non-empty line.
    const std::vector<std::string> lines = common::splitLines(yaml_text);
    int indent = 0;
    for (std::size_t l = static_cast<std::size_t>(mark.line) + 1; l < lines.size(); ++l) {
      const std::size_t first = lines[l].find_first_not_of(' ');
      if (first != std::string::npos) {
        indent = static_cast<int>(first);
        break;
      }
    }
    const int first_line = mark.line + 2;
    return [first_line, indent](std::size_t row, std::size_t column) {
      return internal::TextLocation{first_line + static_cast<int>(row),
                                    indent + static_cast<int>(column) + 1};
    };
  }
  // A list of strings: row r is item r; a quoted item starts one column later.
  std::vector<internal::TextLocation> starts;
  for (const YAML::Node& item : items) {
    const YAML::Mark m = item.Mark();
    const bool quoted = item.Tag() == "!";
    starts.push_back({lineOf(m), columnOf(m) + (quoted ? 1 : 0)});
  }
  return [starts, mark](std::size_t row, std::size_t column) {
    if (row >= starts.size()) return internal::TextLocation{lineOf(mark), columnOf(mark)};
    return internal::TextLocation{starts[row].line, starts[row].column + static_cast<int>(column)};
  };
}

void readRasterTrack(Reader& reader, const Fields& track, const std::optional<Kinematics>& kin,
                     const std::string& yaml_text, ProblemCollector& problems, TrackMap& map,
                     TrackResult& result) {
  const std::size_t before = reader.problemCount();
  const Entry* raster_entry = track.find("raster");
  const std::optional<Fields> raster = reader.fields(raster_entry->value, raster_entry->key_mark,
                                                     track.pathOf("raster"), {"cell_m", "rows"}, {});
  if (!raster) return;
  // 0 while unknown or unusable (plain double: GCC 12 misreads optional<double> here).
  const std::size_t cell_before = reader.problemCount();
  const double cell_m = reader.number(*raster, "cell_m").value_or(0.0);
  if (raster->has("cell_m") && cell_m <= 0.0 && reader.problemCount() == cell_before) {
    reader.report(raster->pathOf("cell_m"), raster->find("cell_m")->valueMark(),
                  "cell_m must be > 0, got " + describeLength(cell_m));
  } else if (cell_m > 0.0 && kin && cell_m < kin->minimumSegmentLength()) {
    reader.report(raster->pathOf("cell_m"), raster->find("cell_m")->valueMark(),
                  "cell_m " + describeLength(cell_m) + " is shorter than L_a + L_n = " +
                      describeLength(kin->minimumSegmentLength()) +
                      ": no segment could be driven under the time-window model");
  }
  const Entry* rows_entry = raster->find("rows");
  if (rows_entry == nullptr) return;
  std::vector<std::string> rows;
  std::vector<YAML::Node> items;
  if (rows_entry->value.IsScalar()) {
    rows = common::splitLines(rows_entry->value.Scalar());
  } else if (rows_entry->value.IsSequence()) {
    for (auto it = rows_entry->value.begin(); it != rows_entry->value.end(); ++it) {
      const YAML::Node row = *it;
      items.push_back(row);
      const std::string path = indexed(raster->pathOf("rows"), items.size() - 1);
      if (!row.IsScalar()) {
        reader.report(path, row.Mark(), "expected a string row, got " + describe(row));
        rows.emplace_back();
      } else {
        rows.push_back(row.Scalar());
      }
    }
  } else {
    reader.report(raster->pathOf("rows"), rows_entry->valueMark(),
                  "expected a block string `rows: |` (or a list of quoted rows), got " +
                      describe(rows_entry->value));
    return;
  }
  if (reader.problemCount() != before || cell_m <= 0.0) return;
  const internal::RasterLocator locate = rasterLocator(*rows_entry, items, yaml_text);
  std::optional<internal::GridTrack> grid =
      internal::parseRasterRows(rows, cell_m, raster->pathOf("rows"), locate, problems);
  if (!grid) return;
  map = std::move(grid->track);
  for (const Station& station : map.stations()) result.ids.insert(station.id);
  result.usable = reader.problemCount() == before;
}

TrackResult readTrack(Reader& reader, const Fields& top, const std::optional<Kinematics>& kin,
                      const std::string& yaml_text, ProblemCollector& problems, TrackMap& map) {
  TrackResult result;
  const Entry* entry = top.find("track");
  if (entry == nullptr) return result;
  const std::optional<Fields> track =
      reader.fields(entry->value, entry->key_mark, "track", {}, {"stations", "segments", "raster"});
  if (!track) return result;
  const bool explicit_form = track->has("stations") || track->has("segments");
  if (explicit_form && track->has("raster")) {
    reader.report("track", track->mark(),
                  "give either stations + segments or raster, not both");
    return result;
  }
  if (track->has("raster")) {
    readRasterTrack(reader, *track, kin, yaml_text, problems, map, result);
    return result;
  }
  if (!explicit_form) {
    reader.report("track", track->mark(),
                  "the track needs either stations + segments or raster");
    return result;
  }
  if (!track->has("stations")) reader.report("track.stations", track->mark(), "missing required key");
  if (!track->has("segments")) reader.report("track.segments", track->mark(), "missing required key");
  readExplicitTrack(reader, *track, kin, map, result);
  return result;
}

std::vector<RobotSpec> readFleet(Reader& reader, const Fields& top, const TrackResult& track,
                                 const TrackMap& map) {
  std::vector<RobotSpec> fleet;
  const auto items = reader.list(top, "fleet");
  if (!items) return fleet;
  std::map<common::RobotId, int> line_of_robot;
  std::map<common::StationId, common::RobotId> robot_at_home;
  for (std::size_t i = 0; i < items->size(); ++i) {
    const std::string path = indexed("fleet", i);
    const std::optional<Fields> fields =
        reader.fields((*items)[i], top.find("fleet")->valueMark(), path, {"id", "home", "priority"},
                      {"payload_kg", "name"});
    if (!fields) continue;
    const std::size_t before = reader.problemCount();
    const auto id = reader.integer<common::RobotId>(*fields, "id");
    const auto home = reader.integer<common::StationId>(*fields, "home");
    const auto priority = reader.integer<int>(*fields, "priority");
    const auto payload = reader.number(*fields, "payload_kg");
    const auto name = reader.string(*fields, "name");
    if (id) {
      const auto [it, inserted] =
          line_of_robot.emplace(*id, lineOf(fields->find("id")->valueMark()));
      if (!inserted) {
        reader.report(fields->pathOf("id"), fields->find("id")->valueMark(),
                      "duplicate robot id " + std::to_string(*id) + " (first on line " +
                          std::to_string(it->second) + ")");
      }
    }
    if (priority && *priority < 1) {
      reader.report(fields->pathOf("priority"), fields->find("priority")->valueMark(),
                    "priority must be >= 1 (smaller = higher; 0 is reserved for faults), got " +
                        std::to_string(*priority));
    }
    if (payload && *payload < 0.0) {
      reader.report(fields->pathOf("payload_kg"), fields->find("payload_kg")->valueMark(),
                    "payload_kg must be >= 0, got " + describeLength(*payload));
    }
    if (home && track.usable) {
      if (!map.findStation(*home)) {
        reader.report(fields->pathOf("home"), fields->find("home")->valueMark(),
                      "no station with id " + std::to_string(*home));
      } else if (id) {
        const auto [it, inserted] = robot_at_home.emplace(*home, *id);
        if (!inserted) {
          reader.report(fields->pathOf("home"), fields->find("home")->valueMark(),
                        "station " + std::to_string(*home) + " is already the home of robot " +
                            std::to_string(it->second));
        }
      }
    }
    if (reader.problemCount() != before) continue;
    fleet.push_back(RobotSpec{*id, *home, *priority, payload.value_or(0.0), name.value_or("")});
  }
  return fleet;
}

void readDocument(const YAML::Node& root, const std::string& yaml_text, ProblemCollector& problems,
                  WorkshopConfig& config) {
  Reader reader(problems);
  const std::optional<Fields> top =
      reader.fields(root, YAML::Mark(), "", {"kinematics", "track"}, {"name", "fleet", "session"});
  if (!top) return;
  if (const auto name = reader.string(*top, "name")) {
    if (name->empty()) {
      reader.report("name", top->find("name")->valueMark(), "name must not be empty");
    } else {
      config.name = *name;
    }
  }
  const std::optional<Kinematics> kinematics = readKinematics(reader, *top);
  if (kinematics) config.kinematics = *kinematics;
  const TrackResult track = readTrack(reader, *top, kinematics, yaml_text, problems, config.track);
  config.fleet = readFleet(reader, *top, track, config.track);
  config.session = readSession(reader, *top);
  // A safety net: the checks above already cover what TrackMap::check calls an error.
  if (problems.empty() && kinematics) {
    for (const TrackIssue& issue : config.track.check(*kinematics)) {
      if (issue.severity == TrackIssue::Severity::Error) {
        reader.report("track", top->find("track")->valueMark(), issue.message);
      }
    }
  }
}

}  // namespace

WorkshopConfig parseWorkshopConfig(const std::string& yaml_text,
                                   const std::string& file_name_for_messages) {
  ProblemCollector problems(file_name_for_messages);
  WorkshopConfig config;
  config.source_file = file_name_for_messages;
  config.name = std::filesystem::path(file_name_for_messages).stem().string();
  if (const std::optional<YAML::Node> root = common::yaml::parseDocument(yaml_text, problems)) {
    if (root->IsNull()) {
      problems.add("", 0, 0, "the file is empty: expected kinematics, track and fleet");
    } else {
      readDocument(*root, yaml_text, problems, config);
    }
  }
  problems.throwIfAny();
  return config;
}

WorkshopConfig loadWorkshopConfig(const std::string& path) {
  return parseWorkshopConfig(common::readTextFile(path), path);
}

}  // namespace rail_planner::track
