#pragma once

#include <iosfwd>
#include <string>
#include <vector>

#include "rail_planner/common/types.hpp"
#include "rail_planner/io/plan_status.hpp"
#include "rail_planner/timing/closure.hpp"
#include "rail_planner/timing/itinerary.hpp"
#include "rail_planner/track/kinematics.hpp"
#include "rail_planner/track/track_map.hpp"

namespace rail_planner::io {

/// One robot of a plan file: its itinerary (station indices of the map the file
/// was read against), its status (the one set, PlanRobotStatus), and the
/// optional reason and goal.
struct PlannedRobot {
  timing::Itinerary itinerary;
  PlanRobotStatus status = PlanRobotStatus::Success;
  /// Why it has no plan, when a planner said (`reason`, e.g. "goal_blocked");
  /// empty: not written.
  std::string reason;
  /// Where it is bound (`goal`), kept when its visits do not end there (a
  /// held, faulted or stranded robot); kNoStation or the last visit's
  /// station: not written, the visits end at the goal.
  common::StationIndex goal = common::kNoStation;
};

/**
 * The contents of a `plan.json` (issue 3 item 6; schema in the README,
 * "plan.json"): the config it was planned on, the kinematics, one entry per
 * robot, and the closures in force.
 */
struct PlanDocument {
  std::string config;               ///< the workshop config's path or name
  track::Kinematics kinematics;
  std::vector<PlannedRobot> robots;
  std::vector<timing::Closure> closures;
};

/**
 * Writes a plan as JSON. Stations are written as the user's ids; a parked
 * robot's open-ended t_out and an open-ended closure's until_t as null. Numbers
 * are written with round-trip precision.
 *
 * @param out the stream to write to
 * @param plan the plan
 * @param map the track the itineraries index into (for the station ids)
 * @throw std::invalid_argument on a time that is NaN or infinite where the
 *        schema has no null, or on a station or segment index outside `map`
 */
void writePlanJson(std::ostream& out, const PlanDocument& plan, const track::TrackMap& map);

/**
 * Reads a plan file strictly: every key of the schema is required (except
 * "closures", a closure's "cause", a robot's "reason" and "goal"), types are
 * checked, a status must be one of the set (parsePlanStatus()), station ids must
 * exist in `map`, segment closures must name joined stations, robot ids must be
 * unique and the kinematics in range. Keys outside the schema are ignored, so
 * writers may add fields. Itinerary metrics the file does not hold are derived:
 * departure = visits[0].t_out, arrival = t_in(goal) + t_e, travel_time = "time".
 *
 * @param path the JSON file
 * @param map the track of the file's config, to resolve station ids
 * @return the plan
 * @throw common::ConfigError listing every problem with its key path, e.g.
 *        "robots[2].visits[5].t_in: expected a number, got a string"
 */
PlanDocument readPlanJson(const std::string& path, const track::TrackMap& map);

/**
 * readPlanJson() on text in memory.
 *
 * @param text the JSON document
 * @param file_name the name ConfigError messages give as the file
 * @param map the track to resolve station ids against
 * @return the plan
 * @throw common::ConfigError on a syntax error (with line and column) or any
 *        problem of the content
 */
PlanDocument parsePlanJson(const std::string& text, const std::string& file_name,
                           const track::TrackMap& map);

}  // namespace rail_planner::io
