// Strict YAML reader of coordination scenarios (format: docs/scenarios.md).
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "rail_planner/common/config_error.hpp"
#include "rail_planner/coordination/scenario.hpp"

namespace rail_planner::coordination {

using common::ConfigError;
using common::ConfigProblem;

const char* toString(ScenarioEvent::Type type) {
  switch (type) {
    case ScenarioEvent::Type::Late: return "late";
    case ScenarioEvent::Type::Fault: return "fault";
    case ScenarioEvent::Type::Clear: return "clear";
    case ScenarioEvent::Type::Request: return "request";
    case ScenarioEvent::Type::Remove: return "remove";
  }
  return "late";
}

namespace {

int lineOf(const YAML::Node& node) { return node.Mark().is_null() ? 0 : node.Mark().line + 1; }
int columnOf(const YAML::Node& node) { return node.Mark().is_null() ? 0 : node.Mark().column + 1; }

/// Collects problems; reads typed values with their key paths.
class Reader {
 public:
  void problem(const std::string& path, const YAML::Node& where, std::string message) {
    problems_.push_back({path, lineOf(where), columnOf(where), std::move(message)});
  }
  void problem(const std::string& path, int line, std::string message) {
    problems_.push_back({path, line, 0, std::move(message)});
  }
  bool any() const { return !problems_.empty(); }
  const std::vector<ConfigProblem>& problems() const { return problems_; }

  /// A mapping with only the allowed keys and all required ones present.
  bool mapping(const YAML::Node& node, const std::string& path, const std::set<std::string>& required,
               const std::set<std::string>& optional) {
    if (!node.IsMap()) {
      problem(path, node, "expected a mapping");
      return false;
    }
    bool ok = true;
    for (const auto& entry : node) {
      const std::string key = entry.first.IsScalar() ? entry.first.Scalar() : "?";
      if (!required.count(key) && !optional.count(key)) {
        std::string allowed;
        for (const auto& k : required) allowed += (allowed.empty() ? "" : ", ") + k;
        for (const auto& k : optional) allowed += (allowed.empty() ? "" : ", ") + k;
        problem(join(path, key), entry.first, "unknown key (allowed: " + allowed + ")");
        ok = false;
      }
    }
    for (const auto& key : required) {
      if (!node[key]) {
        problem(join(path, key), node, "missing required key");
        ok = false;
      }
    }
    return ok;
  }

  std::optional<long long> integer(const YAML::Node& node, const std::string& path) {
    if (!node.IsScalar()) {
      problem(path, node, "expected an integer");
      return std::nullopt;
    }
    try {
      std::size_t used = 0;
      const long long value = std::stoll(node.Scalar(), &used);
      if (used != node.Scalar().size()) throw std::invalid_argument("trailing");
      return value;
    } catch (const std::exception&) {
      problem(path, node, "expected an integer, got '" + node.Scalar() + "'");
      return std::nullopt;
    }
  }

  std::optional<double> number(const YAML::Node& node, const std::string& path) {
    if (!node.IsScalar()) {
      problem(path, node, "expected a number");
      return std::nullopt;
    }
    try {
      std::size_t used = 0;
      const double value = std::stod(node.Scalar(), &used);
      if (used != node.Scalar().size() || !std::isfinite(value)) throw std::invalid_argument("bad");
      return value;
    } catch (const std::exception&) {
      problem(path, node, "expected a finite number, got '" + node.Scalar() + "'");
      return std::nullopt;
    }
  }

  std::optional<std::string> text(const YAML::Node& node, const std::string& path) {
    if (!node.IsScalar()) {
      problem(path, node, "expected a string");
      return std::nullopt;
    }
    return node.Scalar();
  }

  static std::string join(const std::string& path, const std::string& key) {
    return path.empty() ? key : path + "." + key;
  }

 private:
  std::vector<ConfigProblem> problems_;
};

/// Reads id, priority, start, target, release, name of a robot or request.
void readRobot(Reader& reader, const YAML::Node& node, const std::string& path, ScenarioRobot& robot,
               bool with_robot_key) {
  const std::string id_key = with_robot_key ? "robot" : "id";
  if (const auto v = reader.integer(node[id_key], Reader::join(path, id_key))) robot.id = *v;
  if (const auto v = reader.integer(node["priority"], Reader::join(path, "priority"))) {
    if (*v < 1) reader.problem(Reader::join(path, "priority"), node["priority"],
                               "must be >= 1 (smaller = higher; 0 is for faulted robots)");
    robot.priority = static_cast<int>(*v);
  }
  if (const auto v = reader.integer(node["start"], Reader::join(path, "start"))) robot.start = *v;
  if (const auto v = reader.integer(node["target"], Reader::join(path, "target"))) robot.target = *v;
  if (node["release"]) {
    if (const auto v = reader.number(node["release"], Reader::join(path, "release"))) robot.release = *v;
  }
  if (node["name"]) {
    if (const auto v = reader.text(node["name"], Reader::join(path, "name"))) robot.name = *v;
  }
  if (robot.name.empty()) robot.name = "r" + std::to_string(robot.id);
  robot.line = lineOf(node);
}

}  // namespace

Scenario parseScenario(const std::string& yaml_text, const std::string& file_name) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& error) {
    throw ConfigError(file_name, "", error.mark.is_null() ? 0 : error.mark.line + 1,
                      error.mark.is_null() ? 0 : error.mark.column + 1, error.msg);
  }
  Reader reader;
  Scenario scenario;
  scenario.source_file = file_name;
  scenario.name = std::filesystem::path(file_name).stem().string();
  if (!reader.mapping(root, "", {"robots"}, {"name", "description", "events"})) {
    throw ConfigError(file_name, reader.problems());
  }
  if (root["name"]) {
    if (const auto v = reader.text(root["name"], "name")) scenario.name = *v;
  }
  if (root["description"]) {
    if (const auto v = reader.text(root["description"], "description")) scenario.description = *v;
  }

  std::map<common::RobotId, int> robot_line;
  std::map<common::StationId, int> start_line;
  const YAML::Node robots = root["robots"];
  if (!robots.IsSequence() || robots.size() == 0) {
    reader.problem("robots", robots, "expected a non-empty list of robots");
  } else {
    for (std::size_t i = 0; i < robots.size(); ++i) {
      const std::string path = "robots[" + std::to_string(i) + "]";
      if (!reader.mapping(robots[i], path, {"id", "priority", "start", "target"}, {"release", "name"})) continue;
      ScenarioRobot robot;
      readRobot(reader, robots[i], path, robot, false);
      const auto [it, fresh] = robot_line.emplace(robot.id, robot.line);
      if (!fresh) {
        reader.problem(path + ".id", robots[i]["id"],
                       "duplicate robot id " + std::to_string(robot.id) + " (first on line " +
                           std::to_string(it->second) + ")");
      }
      const auto [s, fresh_start] = start_line.emplace(robot.start, robot.line);
      if (!fresh_start) {
        reader.problem(path + ".start", robots[i]["start"],
                       "station " + std::to_string(robot.start) + " is already the start of the robot on line " +
                           std::to_string(s->second));
      }
      scenario.robots.push_back(robot);
    }
  }

  if (root["events"]) {
    const YAML::Node events = root["events"];
    if (!events.IsSequence()) {
      reader.problem("events", events, "expected a list of events");
    } else {
      std::set<common::RobotId> known;
      for (const auto& r : scenario.robots) known.insert(r.id);
      std::set<common::RobotId> faulted;
      double last_time = -common::kInfiniteTime;
      for (std::size_t i = 0; i < events.size(); ++i) {
        const std::string path = "events[" + std::to_string(i) + "]";
        const YAML::Node node = events[i];
        if (!node.IsMap() || !node["type"]) {
          reader.problem(path, node, "expected a mapping with a `type`");
          continue;
        }
        const auto type_text = reader.text(node["type"], path + ".type");
        if (!type_text) continue;
        ScenarioEvent event;
        event.line = lineOf(node);
        static const std::map<std::string, ScenarioEvent::Type> kTypes{
            {"late", ScenarioEvent::Type::Late},     {"fault", ScenarioEvent::Type::Fault},
            {"clear", ScenarioEvent::Type::Clear},   {"request", ScenarioEvent::Type::Request},
            {"remove", ScenarioEvent::Type::Remove}};
        const auto found = kTypes.find(*type_text);
        if (found == kTypes.end()) {
          reader.problem(path + ".type", node["type"],
                         "unknown event type '" + *type_text + "' (late, fault, clear, request, remove)");
          continue;
        }
        event.type = found->second;
        bool ok = false;
        switch (event.type) {
          case ScenarioEvent::Type::Late:
            ok = reader.mapping(node, path, {"type", "robot", "station", "delay"}, {"at"});
            break;
          case ScenarioEvent::Type::Fault:
          case ScenarioEvent::Type::Clear:
          case ScenarioEvent::Type::Remove:
            ok = reader.mapping(node, path, {"type", "robot", "at"}, {});
            break;
          case ScenarioEvent::Type::Request:
            ok = reader.mapping(node, path, {"type", "robot", "priority", "start", "target", "at"},
                                {"release", "name"});
            break;
        }
        if (!ok) continue;
        if (node["at"]) {
          if (const auto v = reader.number(node["at"], path + ".at")) {
            event.at = *v;
            if (*v < last_time) {
              reader.problem(path + ".at", node["at"], "events must not go back in time");
            }
            last_time = *v;
          }
        }
        if (event.type == ScenarioEvent::Type::Request) {
          readRobot(reader, node, path, event.request, true);
          event.robot = event.request.id;
          known.insert(event.robot);
        } else {
          if (const auto v = reader.integer(node["robot"], path + ".robot")) event.robot = *v;
          if (!known.count(event.robot)) {
            reader.problem(path + ".robot", node["robot"],
                           "robot " + std::to_string(event.robot) + " is not in the scenario at this point");
          }
        }
        if (event.type == ScenarioEvent::Type::Late) {
          if (const auto v = reader.integer(node["station"], path + ".station")) event.station = *v;
          if (const auto v = reader.number(node["delay"], path + ".delay")) {
            if (*v <= 0.0) reader.problem(path + ".delay", node["delay"], "must be > 0 s");
            event.delay = *v;
          }
        }
        if (event.type == ScenarioEvent::Type::Fault) faulted.insert(event.robot);
        if (event.type == ScenarioEvent::Type::Clear && !faulted.erase(event.robot)) {
          reader.problem(path + ".robot", node["robot"],
                         "robot " + std::to_string(event.robot) + " has no fault to clear");
        }
        if (event.type == ScenarioEvent::Type::Remove) known.erase(event.robot);
        scenario.events.push_back(event);
      }
    }
  }
  if (reader.any()) throw ConfigError(file_name, reader.problems());
  return scenario;
}

Scenario loadScenario(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ConfigError(path, "", 0, 0, "cannot read the file");
  std::ostringstream text;
  text << in.rdbuf();
  return parseScenario(text.str(), path);
}

namespace {

common::StationIndex resolve(const Scenario& scenario, const track::TrackMap& map,
                             common::StationId id, const std::string& key, int line,
                             std::vector<ConfigProblem>& problems) {
  const auto index = map.findStation(id);
  if (!index) {
    problems.push_back({key, line, 0, "station " + std::to_string(id) + " is not on the map"});
    return common::kNoStation;
  }
  (void)scenario;
  return *index;
}

Request toRequest(const Scenario& scenario, const track::TrackMap& map, const ScenarioRobot& robot,
                  const std::string& path, std::vector<ConfigProblem>& problems) {
  Request request;
  request.robot = robot.id;
  request.priority = robot.priority;
  request.release_time = robot.release;
  request.name = robot.name;
  request.start = resolve(scenario, map, robot.start, path + ".start", robot.line, problems);
  request.goal = resolve(scenario, map, robot.target, path + ".target", robot.line, problems);
  return request;
}

}  // namespace

std::vector<Request> scenarioRequests(const Scenario& scenario, const track::TrackMap& map) {
  std::vector<ConfigProblem> problems;
  std::vector<Request> requests;
  for (std::size_t i = 0; i < scenario.robots.size(); ++i) {
    requests.push_back(toRequest(scenario, map, scenario.robots[i],
                                 "robots[" + std::to_string(i) + "]", problems));
  }
  for (std::size_t i = 0; i < scenario.events.size(); ++i) {
    const ScenarioEvent& event = scenario.events[i];
    const std::string path = "events[" + std::to_string(i) + "]";
    if (event.type == ScenarioEvent::Type::Request) {
      toRequest(scenario, map, event.request, path, problems);
    } else if (event.type == ScenarioEvent::Type::Late) {
      resolve(scenario, map, event.station, path + ".station", event.line, problems);
    }
  }
  if (!problems.empty()) throw ConfigError(scenario.source_file, problems);
  return requests;
}

Request eventRequest(const Scenario& scenario, const ScenarioEvent& event, const track::TrackMap& map) {
  std::vector<ConfigProblem> problems;
  Request request = toRequest(scenario, map, event.request, "request", problems);
  if (!problems.empty()) throw ConfigError(scenario.source_file, problems);
  return request;
}

EventResult applyScenarioEvent(Coordinator& coordinator, const Scenario& scenario,
                               const ScenarioEvent& event) {
  const track::TrackMap& map = coordinator.map();
  switch (event.type) {
    case ScenarioEvent::Type::Late: {
      const auto station = map.findStation(event.station);
      if (!station) {
        throw ConfigError(scenario.source_file, "station", event.line, 0,
                          "station " + std::to_string(event.station) + " is not on the map");
      }
      return coordinator.robotLate(event.robot, *station, event.delay, event.at);
    }
    case ScenarioEvent::Type::Fault: return coordinator.robotFault(event.robot, *event.at);
    case ScenarioEvent::Type::Clear: return coordinator.faultCleared(event.robot, *event.at);
    case ScenarioEvent::Type::Request:
      return coordinator.addRequest(eventRequest(scenario, event, map), *event.at);
    case ScenarioEvent::Type::Remove: return coordinator.removeRobot(event.robot, *event.at);
  }
  throw std::invalid_argument("[applyScenarioEvent] unknown event type");
}

}  // namespace rail_planner::coordination
