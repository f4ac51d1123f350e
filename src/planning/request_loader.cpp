#include "rail_planner/planning/request_loader.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <fstream>
#include <initializer_list>
#include <optional>
#include <sstream>
#include <type_traits>
#include <unordered_map>

#include "rail_planner/common/config_error.hpp"
#include "track/internal/problem_collector.hpp"

namespace rail_planner::planning {
namespace {

using track::internal::ProblemCollector;

int lineOf(const YAML::Mark& mark) { return mark.is_null() ? 0 : mark.line + 1; }
int columnOf(const YAML::Mark& mark) { return mark.is_null() ? 0 : mark.column + 1; }

std::string describe(const YAML::Node& node) {
  switch (node.Type()) {
    case YAML::NodeType::Null: return "nothing";
    case YAML::NodeType::Sequence: return "a list";
    case YAML::NodeType::Map: return "a mapping";
    case YAML::NodeType::Scalar: {
      std::string text = node.Scalar();
      if (text.size() > 40) text = text.substr(0, 37) + "...";
      return "\"" + text + "\"";
    }
    case YAML::NodeType::Undefined: break;
  }
  return "nothing";
}

/// The fields of one YAML mapping, checked for unknown, duplicate and missing keys.
class Fields {
 public:
  Fields(ProblemCollector& problems, const YAML::Node& node, std::string path,
         std::initializer_list<const char*> required, std::initializer_list<const char*> optional)
      : problems_(problems), path_(std::move(path)), mark_(node.Mark()) {
    if (!node.IsMap()) {
      report(path_, mark_, "expected a mapping, got " + describe(node));
      valid_ = false;
      return;
    }
    for (auto it = node.begin(); it != node.end(); ++it) {
      const YAML::Node key = it->first;
      const YAML::Node value = it->second;
      if (!key.IsScalar()) {
        report(path_, key.Mark(), "a key must be a plain string, got " + describe(key));
        continue;
      }
      const std::string name = key.Scalar();
      bool known = false;
      for (const char* k : required) known = known || name == k;
      for (const char* k : optional) known = known || name == k;
      if (!known) {
        std::string expected;
        for (const char* k : required) expected += (expected.empty() ? "" : ", ") + std::string(k);
        for (const char* k : optional) expected += (expected.empty() ? "optional " : ", optional ") + std::string(k);
        report(pathOf(name), key.Mark(), "unknown key (expected " + expected + ")");
        continue;
      }
      if (values_.count(name) != 0) {
        report(pathOf(name), key.Mark(),
               "duplicate key (first on line " + std::to_string(lineOf(marks_[name])) + ")");
        continue;
      }
      values_.emplace(name, value);
      marks_.emplace(name, key.Mark());
    }
    for (const char* k : required) {
      if (values_.count(k) == 0) report(pathOf(k), mark_, "missing required key");
    }
  }

  bool valid() const { return valid_; }
  bool has(const std::string& key) const { return values_.count(key) != 0; }
  std::string pathOf(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }
  YAML::Mark markOf(const std::string& key) const {
    const auto it = values_.find(key);
    return it == values_.end() || it->second.Mark().is_null() ? mark_ : it->second.Mark();
  }
  const YAML::Mark& mark() const { return mark_; }
  const YAML::Node* node(const std::string& key) const {
    const auto it = values_.find(key);
    return it == values_.end() ? nullptr : &it->second;
  }

  template <typename T>
  std::optional<T> scalar(const std::string& key, const char* what) {
    const YAML::Node* value = node(key);
    if (value == nullptr) return std::nullopt;
    T decoded{};
    if (!value->IsScalar() || value->Tag() == "!" || !YAML::convert<T>::decode(*value, decoded)) {
      report(pathOf(key), markOf(key), std::string("expected ") + what + ", got " + describe(*value));
      return std::nullopt;
    }
    if constexpr (std::is_floating_point_v<T>) {
      if (!std::isfinite(decoded)) {
        report(pathOf(key), markOf(key), "expected a finite number, got " + describe(*value));
        return std::nullopt;
      }
    }
    return decoded;
  }

  void report(const std::string& path, const YAML::Mark& mark, const std::string& message) {
    problems_.add(path, lineOf(mark), columnOf(mark), message);
  }

 private:
  ProblemCollector& problems_;
  std::string path_;
  YAML::Mark mark_;
  bool valid_ = true;
  std::unordered_map<std::string, YAML::Node> values_;
  std::unordered_map<std::string, YAML::Mark> marks_;
};

std::string readFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw common::ConfigError(path, "", 0, 0, "cannot read the file");
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

}  // namespace

std::vector<Request> parseFleetRequests(const std::string& yaml_text,
                                             const std::string& file_name,
                                             const track::WorkshopConfig& config) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::ParserException& error) {
    throw common::ConfigError(file_name, "", lineOf(error.mark), columnOf(error.mark), error.msg);
  }
  ProblemCollector problems(file_name);
  std::vector<Request> requests;
  Fields top(problems, root, "", {"requests"}, {});
  const YAML::Node* list = top.valid() ? top.node("requests") : nullptr;
  if (list != nullptr && !list->IsSequence()) {
    top.report("requests", top.markOf("requests"), "expected a list, got " + describe(*list));
    list = nullptr;
  }
  std::unordered_map<common::RobotId, const track::RobotSpec*> fleet;
  for (const track::RobotSpec& robot : config.fleet) fleet.emplace(robot.id, &robot);
  std::unordered_map<common::RobotId, int> line_of_robot;
  std::unordered_map<common::StationIndex, common::RobotId> robot_at_start;

  for (std::size_t i = 0; list != nullptr && i < list->size(); ++i) {
    const YAML::Node item = (*list)[i];
    const std::string path = "requests[" + std::to_string(i) + "]";
    Fields fields(problems, item, path, {"robot", "goal"},
                  {"priority", "start", "release_s", "deadline_s"});
    if (!fields.valid()) continue;
    Request request;
    bool ok = true;
    const auto robot = fields.scalar<common::RobotId>("robot", "an integer");
    ok = ok && robot.has_value();
    const track::RobotSpec* spec = nullptr;
    if (robot) {
      request.robot = *robot;
      const auto known = fleet.find(*robot);
      if (known != fleet.end()) spec = known->second;
      if (!fleet.empty() && spec == nullptr) {
        fields.report(fields.pathOf("robot"), fields.markOf("robot"),
                      "robot " + std::to_string(*robot) + " is not in the fleet of " +
                          config.source_file);
        ok = false;
      }
      const auto [first, inserted] = line_of_robot.emplace(*robot, lineOf(fields.markOf("robot")));
      if (!inserted) {
        fields.report(fields.pathOf("robot"), fields.markOf("robot"),
                      "duplicate robot " + std::to_string(*robot) + " (first on line " +
                          std::to_string(first->second) + ")");
        ok = false;
      }
    }
    if (fields.has("priority")) {
      const auto priority = fields.scalar<int>("priority", "an integer");
      if (priority && *priority < 1) {
        fields.report(fields.pathOf("priority"), fields.markOf("priority"),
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
      fields.report(fields.pathOf("priority"), fields.mark(),
                    "missing required key (robot " + std::to_string(*robot) +
                        " is not in the config's fleet, so it has no priority to take)");
      ok = false;
    } else {
      ok = false;  // a robot outside the fleet (reported above) or no robot at all
    }
    const auto station = [&](const char* key) -> std::optional<common::StationIndex> {
      const auto id = fields.scalar<common::StationId>(key, "a station id (integer)");
      if (!id) return std::nullopt;
      const auto index = config.track.findStation(*id);
      if (!index) {
        fields.report(fields.pathOf(key), fields.markOf(key),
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
      fields.report(fields.pathOf("start"), fields.mark(),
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
      const auto release = fields.scalar<double>("release_s", "a number");
      if (release && *release < 0.0) {
        fields.report(fields.pathOf("release_s"), fields.markOf("release_s"),
                      "release_s must be >= 0");
        ok = false;
      } else if (release) {
        request.release_time = *release;
      } else {
        ok = false;
      }
    }
    if (fields.has("deadline_s")) {
      const auto deadline = fields.scalar<double>("deadline_s", "a number");
      if (deadline && *deadline <= request.release_time) {
        fields.report(fields.pathOf("deadline_s"), fields.markOf("deadline_s"),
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
        fields.report(fields.has("start") ? fields.pathOf("start") : path,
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
  return parseFleetRequests(readFile(path), path, config);
}

}  // namespace rail_planner::planning
