#include "rail_planner/planning/request_loader.hpp"

#include <yaml-cpp/yaml.h>

#include <optional>
#include <string>
#include <unordered_map>
#include <vector>

#include "common/problem_collector.hpp"
#include "common/text_file.hpp"
#include "common/yaml_reader.hpp"

namespace rail_planner::planning {
namespace {

using common::yaml::Fields;
using common::yaml::Reader;
using common::yaml::lineOf;

}  // namespace

std::vector<Request> parseFleetRequests(const std::string& yaml_text,
                                             const std::string& file_name,
                                             const track::WorkshopConfig& config) {
  common::ProblemCollector problems(file_name);
  Reader reader(problems);
  std::vector<Request> requests;
  std::optional<std::vector<YAML::Node>> list;
  if (const std::optional<YAML::Node> root = common::yaml::parseDocument(yaml_text, problems)) {
    if (const std::optional<Fields> top = reader.fields(*root, YAML::Mark(), "", {"requests"}, {})) {
      list = reader.list(*top, "requests");
    }
  }
  std::unordered_map<common::RobotId, const track::RobotSpec*> fleet;
  for (const track::RobotSpec& robot : config.fleet) fleet.emplace(robot.id, &robot);
  std::unordered_map<common::RobotId, int> line_of_robot;
  std::unordered_map<common::StationIndex, common::RobotId> robot_at_start;

  for (std::size_t i = 0; list && i < list->size(); ++i) {
    const YAML::Node& item = (*list)[i];
    const std::string path = common::yaml::indexed("requests", i);
    const std::optional<Fields> parsed =
        reader.fields(item, YAML::Mark(), path, {"robot", "goal"},
                      {"priority", "start", "release_s", "deadline_s"});
    if (!parsed) continue;
    const Fields& fields = *parsed;
    Request request;
    bool ok = true;
    const auto robot = reader.integer<common::RobotId>(fields, "robot");
    ok = ok && robot.has_value();
    const track::RobotSpec* spec = nullptr;
    if (robot) {
      request.robot = *robot;
      const auto known = fleet.find(*robot);
      if (known != fleet.end()) spec = known->second;
      if (!fleet.empty() && spec == nullptr) {
        reader.report(fields.pathOf("robot"), fields.markOf("robot"),
                      "robot " + std::to_string(*robot) + " is not in the fleet of " +
                          config.source_file);
        ok = false;
      }
      const auto [first, inserted] = line_of_robot.emplace(*robot, lineOf(fields.markOf("robot")));
      if (!inserted) {
        reader.report(fields.pathOf("robot"), fields.markOf("robot"),
                      "duplicate robot " + std::to_string(*robot) + " (first on line " +
                          std::to_string(first->second) + ")");
        ok = false;
      }
    }
    if (fields.has("priority")) {
      const auto priority = reader.integer<int>(fields, "priority");
      if (priority && *priority < 1) {
        reader.report(fields.pathOf("priority"), fields.markOf("priority"),
                      "priority must be >= 1 (0 is reserved for faulted robots), got " +
                          std::to_string(*priority));
        ok = false;
      } else if (priority) {
        request.priority = *priority;
      } else {
        ok = false;
      }
    } else if (spec != nullptr) {
      request.priority = spec->priority;
    } else if (robot && fleet.empty()) {
      reader.report(fields.pathOf("priority"), fields.mark(),
                    "missing required key (robot " + std::to_string(*robot) +
                        " is not in the config's fleet, so it has no priority to take)");
      ok = false;
    } else {
      ok = false;  // a robot outside the fleet (reported above) or no robot at all
    }
    const auto station = [&](const char* key) -> std::optional<common::StationIndex> {
      const auto id = reader.integer<common::StationId>(fields, key, "a station id (integer)");
      if (!id) return std::nullopt;
      const auto index = config.track.findStation(*id);
      if (!index) {
        reader.report(fields.pathOf(key), fields.markOf(key),
                      "no station " + std::to_string(*id) + " in " + config.source_file);
      }
      return index;
    };
    if (fields.has("start")) {
      const auto start = station("start");
      ok = ok && start.has_value();
      if (start) request.start = *start;
    } else if (spec != nullptr) {
      request.start = config.track.indexOf(spec->home);
    } else if (robot && fleet.empty()) {
      reader.report(fields.pathOf("start"), fields.mark(),
                    "missing required key (robot " + std::to_string(*robot) +
                        " is not in the config's fleet, so it has no home to start from)");
      ok = false;
    } else {
      ok = false;
    }
    if (fields.has("goal")) {
      const auto goal = station("goal");
      ok = ok && goal.has_value();
      if (goal) request.goal = *goal;
    } else {
      ok = false;
    }
    if (fields.has("release_s")) {
      const auto release = reader.number(fields, "release_s");
      if (release && *release < 0.0) {
        reader.report(fields.pathOf("release_s"), fields.markOf("release_s"),
                      "release_s must be >= 0");
        ok = false;
      } else if (release) {
        request.release_time = *release;
      } else {
        ok = false;
      }
    }
    if (fields.has("deadline_s")) {
      const auto deadline = reader.number(fields, "deadline_s");
      if (deadline && *deadline <= request.release_time) {
        reader.report(fields.pathOf("deadline_s"), fields.markOf("deadline_s"),
                      "deadline_s must be after release_s");
        ok = false;
      } else if (deadline) {
        request.deadline = *deadline;
      } else {
        ok = false;
      }
    }
    if (ok) {
      const auto [other, inserted] = robot_at_start.emplace(request.start, request.robot);
      if (!inserted) {
        reader.report(fields.has("start") ? fields.pathOf("start") : path,
                      fields.has("start") ? fields.markOf("start") : fields.mark(),
                      "robots " + std::to_string(other->second) + " and " +
                          std::to_string(request.robot) + " both start at station " +
                          std::to_string(config.track.station(request.start).id));
        ok = false;
      }
    }
    if (ok) requests.push_back(request);
  }
  problems.throwIfAny();
  return requests;
}

std::vector<Request> loadFleetRequests(const std::string& path,
                                            const track::WorkshopConfig& config) {
  return parseFleetRequests(common::readTextFile(path), path, config);
}

}  // namespace rail_planner::planning
