#pragma once

#include <optional>
#include <string>
#include <vector>

#include "rail_planner/common/types.hpp"
#include "rail_planner/coordination/coordinator.hpp"
#include "rail_planner/track/track_map.hpp"

namespace rail_planner::coordination {

/// One robot of a scenario: a delivery from `start` to `target` (user station ids).
struct ScenarioRobot {
  common::RobotId id = 0;
  int priority = 1;
  common::StationId start = 0;
  common::StationId target = 0;
  common::Time release = 0.0;
  std::string name;  ///< optional label; default "r<id>"
  int line = 0;      ///< 1-based line in the file, for messages
};

/// What happens during a scenario, after the initial coordination.
struct ScenarioEvent {
  enum class Type { Late, Fault, Clear, Request, Remove };
  Type type = Type::Late;
  /// When it happens; optional only for `late` (default: when the robot comes
  /// into `station`).
  std::optional<common::Time> at;
  common::RobotId robot = 0;
  common::StationId station = 0;   ///< late: where the robot is held longer
  common::Duration delay = 0.0;    ///< late: by how much
  ScenarioRobot request;           ///< request: the new robot or task
  int line = 0;
};

/// "late", "fault", "clear", "request", "remove" (the YAML spelling).
const char* toString(ScenarioEvent::Type type);

/**
 * A coordination scenario (config/scenarios/NAME.yaml; the format is in
 * docs/scenarios.md and the README): robots with priorities, starts
 * and targets on a workshop map, and optional events.
 */
struct Scenario {
  std::string name;          ///< `name:`, or the file's stem
  std::string description;   ///< optional free text
  std::string source_file;
  std::vector<ScenarioRobot> robots;
  std::vector<ScenarioEvent> events;  ///< in file order (times must not decrease)
};

/**
 * Loads a scenario file strictly: unknown keys, missing required keys, wrong
 * types, duplicate robot ids or starts, priorities < 1, non-positive delays,
 * events going back in time, events naming robots that do not exist at that
 * point are all reported at once with key path and line.
 * @param path the YAML file
 * @return the scenario
 * @throw common::ConfigError on any problem, or when the file cannot be read
 */
Scenario loadScenario(const std::string& path);

/// loadScenario() on text in memory. @throw common::ConfigError on any problem
Scenario parseScenario(const std::string& yaml_text, const std::string& file_name);

/**
 * The coordinator's requests for a scenario on a map: station ids resolved.
 * @param scenario the scenario
 * @param map the track it is played on
 * @return one request per robot, in file order
 * @throw common::ConfigError naming every station id the map does not have
 *        (file and line of the scenario)
 */
std::vector<Request> scenarioRequests(const Scenario& scenario, const track::TrackMap& map);

/// The request of a `request` event, resolved like scenarioRequests().
/// @throw common::ConfigError on an unknown station
Request eventRequest(const Scenario& scenario, const ScenarioEvent& event,
                     const track::TrackMap& map);

/**
 * Plays one event on a coordinator (station ids resolved against its map).
 * @return what the event changed
 * @throw common::ConfigError on an unknown station id
 * @throw std::invalid_argument when the coordinator rejects the event
 */
EventResult applyScenarioEvent(Coordinator& coordinator, const Scenario& scenario,
                               const ScenarioEvent& event);

}  // namespace rail_planner::coordination
