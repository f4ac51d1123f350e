// plan.json reader and writer (schema: docs/plan_schema.md, README "plan.json").
#include "rail_planner/io/plan_json.hpp"

#include <cmath>
#include <cstdint>
#include <algorithm>
#include <fstream>
#include <utility>
#include <limits>
#include <optional>
#include <ostream>
#include <sstream>
#include <stdexcept>
#include <unordered_set>

#include <nlohmann/json.hpp>

#include "rail_planner/common/config_error.hpp"
#include "rail_planner/timing/pass_order.hpp"

namespace rail_planner::io {
namespace {

using nlohmann::json;
using nlohmann::ordered_json;
using common::ConfigProblem;

// ------------------------------------------------------------------ writer ---

ordered_json finiteNumber(double value, const std::string& what) {
  if (!std::isfinite(value)) {
    throw std::invalid_argument("[writePlanJson] " + what + " must be finite");
  }
  return value;
}

/// +inf becomes null (open-ended); NaN and -inf are errors.
ordered_json timeOrNull(double value, const std::string& what) {
  if (value == common::kInfiniteTime) return nullptr;
  return finiteNumber(value, what);
}

common::StationId stationId(const track::TrackMap& map, common::StationIndex index,
                            const std::string& what) {
  if (index >= map.stationCount()) {
    throw std::invalid_argument("[writePlanJson] " + what + ": station index " +
                                std::to_string(index) + " is outside the map");
  }
  return map.station(index).id;
}

// ------------------------------------------------------------------ reader ---

/// Collects every problem of a document, then throws them together.
class Reader {
 public:
  Reader(std::string file, const track::TrackMap& map) : file_(std::move(file)), map_(map) {}

  PlanDocument read(const json& root) {
    PlanDocument plan;
    if (!root.is_object()) {
      problem("", "expected an object at the top level, got " + typeName(root));
      throwIfAny();
    }
    if (const auto config = string(root, "config", "")) plan.config = *config;
    if (const json* kinematics = object(root, "kinematics", "")) {
      plan.kinematics = readKinematics(*kinematics);
    }
    if (const json* robots = array(root, "robots", "", true)) {
      std::unordered_set<common::RobotId> seen;
      for (std::size_t r = 0; r < robots->size(); ++r) {
        const std::string path = "robots[" + std::to_string(r) + "]";
        PlannedRobot robot = readRobot((*robots)[r], path, plan.kinematics);
        if (!seen.insert(robot.itinerary.robot).second) {
          problem(path + ".id", "duplicate robot id " + std::to_string(robot.itinerary.robot));
        }
        plan.robots.push_back(std::move(robot));
      }
    }
    if (const json* closures = array(root, "closures", "", false)) {
      for (std::size_t c = 0; c < closures->size(); ++c) {
        const std::string path = "closures[" + std::to_string(c) + "]";
        if (auto closure = readClosure((*closures)[c], path)) plan.closures.push_back(*closure);
      }
    }
    throwIfAny();
    return plan;
  }

 private:
  static std::string typeName(const json& value) {
    if (value.is_number_integer()) return "an integer";
    if (value.is_number()) return "a number";
    const std::string name = value.type_name();
    return (name == "object" || name == "array") ? "an " + name : "a " + name;
  }

  static std::string join(const std::string& path, const std::string& key) {
    return path.empty() ? key : path + "." + key;
  }

  void problem(const std::string& path, const std::string& message) {
    problems_.push_back(ConfigProblem{path, 0, 0, message});
  }

  void throwIfAny() const {
    if (!problems_.empty()) throw common::ConfigError(file_, problems_);
  }

  /// The member `key` of `object`; a problem (and nullptr) when it is missing
  /// and required, or when `object` is not an object.
  const json* member(const json& object, const char* key, const std::string& path,
                     bool required = true) {
    const auto found = object.find(key);
    if (found == object.end()) {
      if (required) problem(join(path, key), "missing required key");
      return nullptr;
    }
    return &*found;
  }

  const json* typed(const json& object, const char* key, const std::string& path,
                    bool (json::*check)() const noexcept, const char* expected,
                    bool required = true) {
    const json* value = member(object, key, path, required);
    if (value == nullptr) return nullptr;
    if (!((*value).*check)()) {
      problem(join(path, key), std::string("expected ") + expected + ", got " + typeName(*value));
      return nullptr;
    }
    return value;
  }

  const json* object(const json& parent, const char* key, const std::string& path) {
    return typed(parent, key, path, &json::is_object, "an object");
  }

  const json* array(const json& parent, const char* key, const std::string& path, bool required) {
    return typed(parent, key, path, &json::is_array, "an array", required);
  }

  std::optional<std::string> string(const json& parent, const char* key, const std::string& path) {
    const json* value = typed(parent, key, path, &json::is_string, "a string");
    if (value == nullptr) return std::nullopt;
    return value->get<std::string>();
  }

  std::optional<std::int64_t> integer(const json& parent, const char* key, const std::string& path) {
    const json* value = typed(parent, key, path, &json::is_number_integer, "an integer");
    if (value == nullptr) return std::nullopt;
    if (value->is_number_unsigned() &&
        value->get<std::uint64_t>() >
            static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max())) {
      problem(join(path, key), "integer out of range");
      return std::nullopt;
    }
    return value->get<std::int64_t>();
  }

  std::optional<int> smallInteger(const json& parent, const char* key, const std::string& path) {
    const auto value = integer(parent, key, path);
    if (!value) return std::nullopt;
    if (*value < std::numeric_limits<int>::min() || *value > std::numeric_limits<int>::max()) {
      problem(join(path, key), "integer out of range");
      return std::nullopt;
    }
    return static_cast<int>(*value);
  }

  std::optional<double> number(const json& parent, const char* key, const std::string& path) {
    const json* value = typed(parent, key, path, &json::is_number, "a number");
    if (value == nullptr) return std::nullopt;
    const double number = value->get<double>();
    if (!std::isfinite(number)) {
      problem(join(path, key), "expected a finite number");
      return std::nullopt;
    }
    return number;
  }

  /// A finite number, or null for +infinity (open-ended).
  std::optional<double> timeOrNull(const json& parent, const char* key, const std::string& path) {
    const json* value = member(parent, key, path);
    if (value == nullptr) return std::nullopt;
    if (value->is_null()) return common::kInfiniteTime;
    if (!value->is_number()) {
      problem(join(path, key), "expected a number or null, got " + typeName(*value));
      return std::nullopt;
    }
    return number(parent, key, path);
  }

  std::optional<common::StationIndex> station(const json& parent, const char* key,
                                              const std::string& path) {
    const auto id = integer(parent, key, path);
    if (!id) return std::nullopt;
    const auto index = map_.findStation(*id);
    if (!index) {
      problem(join(path, key), "unknown station id " + std::to_string(*id));
      return std::nullopt;
    }
    return index;
  }

  track::Kinematics readKinematics(const json& node) {
    const std::string path = "kinematics";
    track::Kinematics k;
    bool complete = true;
    const auto take = [&](const char* key, double& field) {
      if (const auto value = number(node, key, path)) field = *value; else complete = false;
    };
    take("v_s", k.straight_speed_mps);
    take("v_g", k.turn_speed_mps);
    take("L_n", k.station_zone_m);
    take("L_a", k.robot_length_m);
    if (const auto value = smallInteger(node, "max_robots_per_segment", path)) {
      k.max_robots_per_segment = *value;
    } else {
      complete = false;
    }
    take("turn_angle_deg", k.turn_angle_deg);
    if (complete) {
      for (const std::string& message : k.problems()) problem(path, message);
    }
    return k;
  }

  PlannedRobot readRobot(const json& node, const std::string& path,
                         const track::Kinematics& kinematics) {
    PlannedRobot robot;
    if (!node.is_object()) {
      problem(path, "expected an object, got " + typeName(node));
      return robot;
    }
    timing::Itinerary& it = robot.itinerary;
    if (const auto id = integer(node, "id", path)) it.robot = *id;
    if (const auto priority = smallInteger(node, "priority", path)) it.priority = *priority;
    if (const auto status = string(node, "status", path)) {
      if (const auto outcome = parsePlanStatus(*status)) {
        robot.status = outcome->status;
        robot.reason = outcome->reason;
      } else {
        problem(join(path, "status"), "unknown status \"" + *status +
                                          "\" (expected success, held, no_route, faulted or stranded)");
      }
    }
    if (const json* reason = member(node, "reason", path, false); reason != nullptr) {
      if (const auto text = string(node, "reason", path)) robot.reason = *text;
    }
    if (member(node, "goal", path, false) != nullptr) {
      if (const auto goal = station(node, "goal", path)) robot.goal = *goal;
    }
    if (const json* visits = array(node, "visits", path, true)) {
      for (std::size_t v = 0; v < visits->size(); ++v) {
        const std::string visit_path = path + ".visits[" + std::to_string(v) + "]";
        const json& visit = (*visits)[v];
        if (!visit.is_object()) {
          problem(visit_path, "expected an object, got " + typeName(visit));
          continue;
        }
        timing::Visit out;
        const auto index = station(visit, "station", visit_path);
        const auto t_in = number(visit, "t_in", visit_path);
        const auto t_out = timeOrNull(visit, "t_out", visit_path);
        if (index && t_in && t_out) {
          out.station = *index;
          out.t_in = *t_in;
          out.t_out = *t_out;
          it.visits.push_back(out);
        }
      }
    }
    if (const auto value = number(node, "distance", path)) it.distance_m = *value;
    if (const auto value = number(node, "weighted_distance", path)) it.weighted_distance = *value;
    if (const auto value = number(node, "time", path)) it.travel_time = *value;
    if (const auto value = number(node, "waiting", path)) it.waiting = *value;
    if (const auto value = smallInteger(node, "turns", path)) it.turns = *value;
    if (!it.visits.empty()) {
      // Not stored in the file: derived as the Itinerary defines them.
      const bool moves = it.visits.size() > 1;
      it.departure = moves ? it.visits.front().t_out : it.visits.front().t_in;
      const double goal_entry = (kinematics.robot_length_m + kinematics.station_zone_m) /
                                (2.0 * kinematics.straight_speed_mps);
      it.arrival = it.visits.back().t_in + (moves ? goal_entry : 0.0);
    }
    return robot;
  }

  std::optional<timing::Closure> readClosure(const json& node, const std::string& path) {
    if (!node.is_object()) {
      problem(path, "expected an object, got " + typeName(node));
      return std::nullopt;
    }
    timing::Closure closure;
    bool complete = true;
    const auto kind = string(node, "kind", path);
    if (!kind) {
      complete = false;
    } else if (*kind == "station") {
      closure.resource = timing::Closure::Resource::Station;
      if (const auto index = station(node, "station", path)) closure.index = *index; else complete = false;
    } else if (*kind == "segment") {
      closure.resource = timing::Closure::Resource::Segment;
      const auto from = station(node, "from", path);
      const auto to = station(node, "to", path);
      if (from && to) {
        const auto segment = map_.findSegment(*from, *to);
        if (segment) {
          closure.index = *segment;
        } else {
          problem(path, "stations " + std::to_string(map_.station(*from).id) + " and " +
                            std::to_string(map_.station(*to).id) + " are not joined by a segment");
          complete = false;
        }
      } else {
        complete = false;
      }
    } else {
      problem(join(path, "kind"), "expected \"station\" or \"segment\", got \"" + *kind + "\"");
      complete = false;
    }
    const auto from_t = number(node, "from_t", path);
    const auto until_t = timeOrNull(node, "until_t", path);
    if (from_t && until_t) {
      closure.from = *from_t;
      closure.until = *until_t;
      if (closure.until < closure.from) {
        problem(join(path, "until_t"), "until_t is before from_t");
        complete = false;
      }
    } else {
      complete = false;
    }
    if (const json* cause = member(node, "cause", path, false); cause != nullptr && !cause->is_null()) {
      if (const auto id = integer(node, "cause", path)) closure.cause = *id; else complete = false;
    }
    if (!complete) return std::nullopt;
    return closure;
  }

  std::string file_;
  const track::TrackMap& map_;
  std::vector<ConfigProblem> problems_;
};

/// 1-based line and column of a byte offset.
std::pair<int, int> lineAndColumn(const std::string& text, std::size_t byte) {
  int line = 1;
  int column = 1;
  for (std::size_t i = 0; i + 1 < byte && i < text.size(); ++i) {
    if (text[i] == '\n') {
      ++line;
      column = 1;
    } else {
      ++column;
    }
  }
  return {line, column};
}

}  // namespace

void writePlanJson(std::ostream& out, const PlanDocument& plan, const track::TrackMap& map) {
  ordered_json root;
  root["config"] = plan.config;
  const track::Kinematics& k = plan.kinematics;
  root["kinematics"] = ordered_json{{"v_s", k.straight_speed_mps},
                                    {"v_g", k.turn_speed_mps},
                                    {"L_n", k.station_zone_m},
                                    {"L_a", k.robot_length_m},
                                    {"max_robots_per_segment", k.max_robots_per_segment},
                                    {"turn_angle_deg", k.turn_angle_deg}};
  // The pass order (issue 15 item 4): for each visit, the visit that holds
  // its station last before it (the execution contract: a robot enters only
  // once that one has left).
  std::vector<timing::Itinerary> itineraries;
  itineraries.reserve(plan.robots.size());
  for (const PlannedRobot& robot : plan.robots) itineraries.push_back(robot.itinerary);
  const auto after = timing::stationPassOrder(itineraries);
  ordered_json robots = ordered_json::array();
  for (std::size_t r = 0; r < plan.robots.size(); ++r) {
    const PlannedRobot& robot = plan.robots[r];
    const timing::Itinerary& it = robot.itinerary;
    const std::string who = "robot " + std::to_string(it.robot);
    ordered_json visits = ordered_json::array();
    for (std::size_t v = 0; v < it.visits.size(); ++v) {
      const timing::Visit& visit = it.visits[v];
      const std::string where = who + " visit " + std::to_string(v);
      ordered_json entry{{"station", stationId(map, visit.station, where)},
                         {"t_in", finiteNumber(visit.t_in, where + " t_in")},
                         {"t_out", timeOrNull(visit.t_out, where + " t_out")}};
      if (const auto& before = after[r][v]) {
        entry["after"] = ordered_json{{"robot", plan.robots[before->itinerary].itinerary.robot},
                                      {"visit", before->visit}};
      }
      visits.push_back(std::move(entry));
    }
    ordered_json entry{{"id", it.robot}, {"priority", it.priority}, {"status", toString(robot.status)}};
    if (!robot.reason.empty()) entry["reason"] = robot.reason;
    if (robot.goal != common::kNoStation && (it.empty() || robot.goal != it.goal())) {
      entry["goal"] = stationId(map, robot.goal, who + " goal");
    }
    entry["visits"] = std::move(visits);
    entry["distance"] = finiteNumber(it.distance_m, who + " distance");
    entry["weighted_distance"] = finiteNumber(it.weighted_distance, who + " weighted_distance");
    entry["time"] = finiteNumber(it.travel_time, who + " time");
    entry["waiting"] = finiteNumber(it.waiting, who + " waiting");
    entry["turns"] = it.turns;
    robots.push_back(std::move(entry));
  }
  root["robots"] = std::move(robots);
  if (!plan.closures.empty()) {
    ordered_json closures = ordered_json::array();
    for (std::size_t c = 0; c < plan.closures.size(); ++c) {
      const timing::Closure& closure = plan.closures[c];
      const std::string what = "closure " + std::to_string(c);
      ordered_json entry;
      if (closure.resource == timing::Closure::Resource::Station) {
        entry["kind"] = "station";
        entry["station"] = stationId(map, closure.index, what);
      } else {
        if (closure.index >= map.segmentCount()) {
          throw std::invalid_argument("[writePlanJson] " + what + ": segment index " +
                                      std::to_string(closure.index) + " is outside the map");
        }
        const track::Segment& segment = map.segment(closure.index);
        entry["kind"] = "segment";
        entry["from"] = map.station(segment.a).id;
        entry["to"] = map.station(segment.b).id;
      }
      entry["from_t"] = finiteNumber(closure.from, what + " from_t");
      entry["until_t"] = timeOrNull(closure.until, what + " until_t");
      entry["cause"] = closure.cause >= 0 ? ordered_json(closure.cause) : ordered_json(nullptr);
      closures.push_back(std::move(entry));
    }
    root["closures"] = std::move(closures);
  }
  out << root.dump(2) << '\n';
}

PlanDocument parsePlanJson(const std::string& text, const std::string& file_name,
                           const track::TrackMap& map) {
  json root;
  try {
    root = json::parse(text);
  } catch (const json::parse_error& error) {
    const auto [line, column] = lineAndColumn(text, error.byte);
    std::string message = error.what();
    const auto bracket = message.find("] ");
    if (message.rfind("[json.exception", 0) == 0 && bracket != std::string::npos) {
      message = message.substr(bracket + 2);
    }
    throw common::ConfigError(file_name, "", line, column, "invalid JSON: " + message);
  }
  return Reader(file_name, map).read(root);
}

PlanDocument readPlanJson(const std::string& path, const track::TrackMap& map) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw common::ConfigError(path, "", 0, 0, "cannot open the file");
  std::ostringstream text;
  text << in.rdbuf();
  return parsePlanJson(text.str(), path, map);
}

}  // namespace rail_planner::io
