#pragma once

#include <cstddef>
#include <map>
#include <string>
#include <vector>

#include "rail_planner/common/types.hpp"
#include "rail_planner/coordination/coordinator.hpp"
#include "rail_planner/coordination/scenario.hpp"
#include "rail_planner/session/fleet_session.hpp"
#include "rail_planner/session/session_result.hpp"
#include "rail_planner/timing/closure.hpp"
#include "rail_planner/timing/conflict.hpp"
#include "rail_planner/timing/itinerary.hpp"
#include "rail_planner/validation/validator.hpp"

namespace rail_planner::session {

/// One scenario event as a session played it.
struct PlayedEvent {
  coordination::ScenarioEvent event;
  std::size_t index = 0;  ///< in Scenario::events
  SessionResult result;   ///< its status and what it changed
  /// The picture of the moment: every robot's plan from before the event,
  /// except the event's robot as it now is (before re-coordination shows
  /// the conflicts the event made).
  std::vector<timing::Itinerary> hit;
  std::vector<timing::Closure> closures;  ///< in force after it
};

/// A scenario played through a session: the `plan` command's main job.
struct ScenarioRun {
  coordination::CoordinationReport report;        ///< coordinate(): before, after, decisions
  std::vector<timing::Itinerary> coordinated;     ///< the plans after coordination, before any event
  std::vector<PlayedEvent> played;                ///< in file order
  std::vector<timing::Itinerary> final_plans;     ///< after the last event (FleetSession::itineraries())
  std::vector<timing::Conflict> conflicts_after;  ///< ConflictDetector on the final plans
  validation::ValidationReport validation;        ///< the independent validator on the final plans
  std::size_t rolls = 0;                          ///< horizon rolls made (0 without a horizon)
  /// The request each robot taken out by a remove event served when it left:
  /// the plans from before still show it, the coordinator no longer knows it.
  std::map<common::RobotId, coordination::Request> removed;

  /// The first event the session refused; nullptr when all were applied.
  const PlayedEvent* refused() const;
  /// Every event applied, no conflict left, the validator clean.
  bool ok() const { return refused() == nullptr && conflicts_after.empty() && validation.ok(); }
  /**
   * The request a robot of the run serves: the coordinator's, or for a robot
   * removed since, the one it served when it left.
   * @param session the session the run was played on
   * @param robot the robot
   * @return its request
   * @throw std::invalid_argument on a robot the run never had
   */
  const coordination::Request& request(const FleetSession& session, common::RobotId robot) const;
};

/**
 * Plays one scenario event on a session: the event's station ids resolved
 * against its map, then robotLate / robotFault / faultCleared / addRequest /
 * removeRobot.
 * @return the session's result (Rejected for a station id the map does not have)
 */
SessionResult applyScenarioEvent(FleetSession& session, const coordination::Scenario& scenario,
                                 const coordination::ScenarioEvent& event);

/**
 * Plays a scenario on a session: coordinates its robots (FleetSession::start()),
 * plays the events in file order, detects conflicts on and validates the
 * final plans. With a horizon the window is rolled on (FleetSession::tick()
 * at every due time) up to each event, and after the last one until every
 * plan lies inside it (at most 1,000 rolls). An event the session refuses is
 * recorded (ScenarioRun::refused()) and the rest are played on.
 * @param session an empty or used session on the scenario's workshop
 * @param scenario the scenario (coordination::loadScenario())
 * @return the run
 * @throw common::ConfigError on a station id the map does not have
 *        (coordination::scenarioRequests()), or robots the session refuses
 *        to coordinate (naming the scenario file)
 */
ScenarioRun runScenario(FleetSession& session, const coordination::Scenario& scenario);

/// A robot's label in reports: its request's name, else "r<id>".
/// @throw std::invalid_argument on an unknown robot
std::string robotName(const FleetSession& session, common::RobotId robot);

/// A robot's label in a run's reports, removed robots included (ScenarioRun::request()).
/// @throw std::invalid_argument on a robot the run never had
std::string robotName(const FleetSession& session, const ScenarioRun& run, common::RobotId robot);

/**
 * Writes a run's files into `out_dir` (created if needed): plan.json
 * (FleetSession::writePlan()), routes_before.svg, routes_after.svg,
 * spacetime_before.svg, spacetime_after.svg and spacetime_event<N>.svg per event.
 * @param session the session the run was played on (its final state)
 * @param scenario the scenario (its name titles the pictures)
 * @param run the run
 * @param out_dir the directory
 * @return the paths written, in order
 * @throw std::runtime_error when a file cannot be written
 */
std::vector<std::string> writeScenarioFiles(const FleetSession& session, const coordination::Scenario& scenario,
                                            const ScenarioRun& run, const std::string& out_dir);

}  // namespace rail_planner::session
