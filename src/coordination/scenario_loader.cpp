// Strict YAML reader of coordination scenarios (format: docs/scenarios.md).
#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "common/problem_collector.hpp"
#include "common/text_file.hpp"
#include "common/yaml_reader.hpp"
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

using common::yaml::Fields;
using common::yaml::Reader;
using common::yaml::describe;
using common::yaml::indexed;
using common::yaml::lineOf;

/// Reads id (or robot), priority, start, target, release, name of a robot or request.
void readRobot(Reader& reader, const Fields& fields, ScenarioRobot& robot, bool with_robot_key) {
  const char* id_key = with_robot_key ? "robot" : "id";
  if (const auto v = reader.integer<common::RobotId>(fields, id_key)) robot.id = *v;
  if (const auto v = reader.integer<int>(fields, "priority")) {
    if (*v < 1) {
      reader.report(fields.pathOf("priority"), fields.markOf("priority"),
                    "must be >= 1 (smaller = higher; 0 is for faulted robots)");
    }
    robot.priority = *v;
  }
  if (const auto v = reader.integer<common::StationId>(fields, "start")) robot.start = *v;
  if (const auto v = reader.integer<common::StationId>(fields, "target")) robot.target = *v;
  if (const auto v = reader.number(fields, "release")) robot.release = *v;
  if (const auto v = reader.string(fields, "name")) robot.name = *v;
  if (robot.name.empty()) robot.name = "r" + std::to_string(robot.id);
  robot.line = lineOf(fields.mark());
}

void readRobots(Reader& reader, const Fields& top, Scenario& scenario) {
  const common::yaml::Entry* entry = top.find("robots");
  if (entry == nullptr) return;  // missing: reported with the top-level keys
  if (!entry->value.IsSequence() || entry->value.size() == 0) {
    reader.report("robots", entry->valueMark(),
                  "expected a non-empty list of robots, got " + describe(entry->value));
    return;
  }
  std::map<common::RobotId, int> robot_line;
  std::map<common::StationId, int> start_line;
  const std::vector<YAML::Node> robots = *reader.list(top, "robots");
  for (std::size_t i = 0; i < robots.size(); ++i) {
    const std::string path = indexed("robots", i);
    const std::size_t before = reader.problemCount();
    const std::optional<Fields> fields = reader.fields(
        robots[i], entry->valueMark(), path, {"id", "priority", "start", "target"}, {"release", "name"});
    if (!fields || reader.problemCount() != before) continue;
    ScenarioRobot robot;
    readRobot(reader, *fields, robot, false);  // kept with a bad value: later checks still see it
    const auto [it, fresh] = robot_line.emplace(robot.id, robot.line);
    if (!fresh) {
      reader.report(fields->pathOf("id"), fields->markOf("id"),
                    "duplicate robot id " + std::to_string(robot.id) + " (first on line " +
                        std::to_string(it->second) + ")");
    }
    const auto [s, fresh_start] = start_line.emplace(robot.start, robot.line);
    if (!fresh_start) {
      reader.report(fields->pathOf("start"), fields->markOf("start"),
                    "station " + std::to_string(robot.start) +
                        " is already the start of the robot on line " + std::to_string(s->second));
    }
    scenario.robots.push_back(robot);
  }
}

/// The keys an event of `type` must and may have; nullopt for an unknown type.
std::optional<Fields> eventFields(Reader& reader, const YAML::Node& node, const std::string& path,
                                  ScenarioEvent::Type type) {
  switch (type) {
    case ScenarioEvent::Type::Late:
      return reader.fields(node, YAML::Mark(), path, {"type", "robot", "station", "delay"}, {"at"});
    case ScenarioEvent::Type::Fault:
    case ScenarioEvent::Type::Clear:
    case ScenarioEvent::Type::Remove:
      return reader.fields(node, YAML::Mark(), path, {"type", "robot", "at"}, {});
    case ScenarioEvent::Type::Request:
      return reader.fields(node, YAML::Mark(), path,
                           {"type", "robot", "priority", "start", "target", "at"}, {"release", "name"});
  }
  return std::nullopt;
}

void readEvents(Reader& reader, const Fields& top, Scenario& scenario) {
  const std::optional<std::vector<YAML::Node>> events = reader.list(top, "events");
  if (!events) return;
  std::set<common::RobotId> known;
  for (const auto& r : scenario.robots) known.insert(r.id);
  std::set<common::RobotId> faulted;
  double last_time = -common::kInfiniteTime;
  for (std::size_t i = 0; i < events->size(); ++i) {
    const std::string path = indexed("events", i);
    const YAML::Node& node = (*events)[i];
    if (!node.IsMap() || !node["type"]) {
      reader.report(path, node.Mark().is_null() ? top.markOf("events") : node.Mark(),
                    "expected a mapping with a `type`, got " + describe(node));
      continue;
    }
    const YAML::Node type_node = node["type"];
    if (!type_node.IsScalar()) {
      reader.report(path + ".type", type_node.Mark(), "expected a string, got " + describe(type_node));
      continue;
    }
    static const std::map<std::string, ScenarioEvent::Type> kTypes{
        {"late", ScenarioEvent::Type::Late},     {"fault", ScenarioEvent::Type::Fault},
        {"clear", ScenarioEvent::Type::Clear},   {"request", ScenarioEvent::Type::Request},
        {"remove", ScenarioEvent::Type::Remove}};
    const auto found = kTypes.find(type_node.Scalar());
    if (found == kTypes.end()) {
      reader.report(path + ".type", type_node.Mark(),
                    "unknown event type '" + common::yaml::shortened(type_node.Scalar()) +
                        "' (late, fault, clear, request, remove)");
      continue;
    }
    ScenarioEvent event;
    event.type = found->second;
    event.line = lineOf(node.Mark());
    const std::size_t before = reader.problemCount();
    const std::optional<Fields> fields = eventFields(reader, node, path, event.type);
    if (!fields || reader.problemCount() != before) continue;
    if (const auto v = reader.number(*fields, "at")) {
      event.at = *v;
      if (*v < last_time) {
        reader.report(fields->pathOf("at"), fields->markOf("at"), "events must not go back in time");
      }
      last_time = *v;
    }
    if (event.type == ScenarioEvent::Type::Request) {
      readRobot(reader, *fields, event.request, true);
      event.robot = event.request.id;
      known.insert(event.robot);
    } else {
      if (const auto v = reader.integer<common::RobotId>(*fields, "robot")) event.robot = *v;
      if (!known.count(event.robot)) {
        reader.report(fields->pathOf("robot"), fields->markOf("robot"),
                      "robot " + std::to_string(event.robot) + " is not in the scenario at this point");
      }
    }
    if (event.type == ScenarioEvent::Type::Late) {
      if (const auto v = reader.integer<common::StationId>(*fields, "station")) event.station = *v;
      if (const auto v = reader.number(*fields, "delay")) {
        if (*v <= 0.0) reader.report(fields->pathOf("delay"), fields->markOf("delay"), "must be > 0 s");
        event.delay = *v;
      }
    }
    if (event.type == ScenarioEvent::Type::Fault) faulted.insert(event.robot);
    if (event.type == ScenarioEvent::Type::Clear && !faulted.erase(event.robot)) {
      reader.report(fields->pathOf("robot"), fields->markOf("robot"),
                    "robot " + std::to_string(event.robot) + " has no fault to clear");
    }
    if (event.type == ScenarioEvent::Type::Remove) known.erase(event.robot);
    scenario.events.push_back(event);
  }
}

}  // namespace

Scenario parseScenario(const std::string& yaml_text, const std::string& file_name) {
  common::ProblemCollector problems(file_name);
  Reader reader(problems);
  Scenario scenario;
  scenario.source_file = file_name;
  scenario.name = std::filesystem::path(file_name).stem().string();
  std::optional<Fields> top;
  if (const std::optional<YAML::Node> root = common::yaml::parseDocument(yaml_text, problems)) {
    top = reader.fields(*root, YAML::Mark(), "", {"robots"}, {"name", "description", "events"});
  }
  if (top) {
    if (const auto v = reader.string(*top, "name")) scenario.name = *v;
    if (const auto v = reader.string(*top, "description")) scenario.description = *v;
    readRobots(reader, *top, scenario);
    readEvents(reader, *top, scenario);
  }
  problems.throwIfAny();
  return scenario;
}

Scenario loadScenario(const std::string& path) {
  return parseScenario(common::readTextFile(path), path);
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
