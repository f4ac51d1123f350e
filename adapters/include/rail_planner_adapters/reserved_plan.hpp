#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include "rail_planner/common/types.hpp"
#include "rail_planner/coordination/coordinator.hpp"
#include "rail_planner/timing/itinerary.hpp"
#include "rail_planner/track/track_map.hpp"
#include "rail_planner_adapters/expected.hpp"
#include "rail_planner_adapters/wire_codes.hpp"

namespace rail_planner_adapters {

/**
 * One robot's reservation as the planner hands it to the robot (ReservedPath
 * on ROS, reservation_t on LCM): its itinerary and what the coordinator says
 * about it.
 */
struct ReservedPlan {
  /// robot, priority, visits (station indices, plan times; t_out = kInfiniteTime
  /// while it holds the station open-ended), departure, arrival, distance_m.
  /// The messages carry no other figure: from a message, the rest stays 0.
  rail_planner::timing::Itinerary itinerary;
  rail_planner::coordination::RobotStatus status = rail_planner::coordination::RobotStatus::Planned;
  rail_planner::coordination::Strategy strategy = rail_planner::coordination::Strategy::Initial;
  std::uint64_t plan_id = 0;
  /// The horizon end: conflict-free up to here (kInfiniteTime without a horizon).
  rail_planner::common::Time valid_until = rail_planner::common::kInfiniteTime;
  /// The pass order (issue 15): empty, or per visit the robots that must have
  /// left its station before this robot enters it.
  std::vector<std::vector<rail_planner::common::RobotId>> pass_after;
};

/// A visit as the messages carry it (times in plan seconds, +inf = open-ended).
struct VisitFields {
  rail_planner::common::StationId station = 0;
  rail_planner::common::Time t_in = 0.0;
  rail_planner::common::Time t_out = 0.0;
  std::vector<rail_planner::common::RobotId> after_robots;
};

/// A reservation as the messages carry it: codes, station ids, plan times.
struct ReservedPlanFields {
  rail_planner::common::RobotId robot = 0;
  int priority = 1;
  std::uint64_t plan_id = 0;
  int status = wire::kStatusPlanned;
  int strategy = wire::kStrategyInitial;
  std::vector<VisitFields> visits;
  double distance_m = 0.0;
  rail_planner::common::Time arrival = rail_planner::common::kInfiniteTime;
  rail_planner::common::Time valid_until = rail_planner::common::kInfiniteTime;
};

/**
 * The pass order of a fleet plan as the messages carry it
 * (timing::stationPassOrder): per itinerary, per visit, the robot whose
 * visit holds that station last before this one; none where nobody held it
 * before or the robot itself did (its own earlier pass, which it has made
 * by then anyway).
 * @param itineraries the fleet's itineraries (every robot the plan holds)
 * @return per itinerary, per visit, the robots to wait for (0 or 1 of them)
 */
std::vector<std::vector<std::vector<rail_planner::common::RobotId>>> passAfter(
    const std::vector<rail_planner::timing::Itinerary>& itineraries);

/// Sets every plan's pass_after from the fleet's itineraries (passAfter());
/// empty for a plan whose visits name nobody (as a message without any reads back).
/// @param plans the whole fleet's plans
void setPassOrder(std::vector<ReservedPlan>& plans);

/// The wire code of a status / strategy (wire_codes.hpp).
int statusCode(rail_planner::coordination::RobotStatus status);
int strategyCode(rail_planner::coordination::Strategy strategy);
/// The status / strategy of a wire code; nullopt for an unknown code.
std::optional<rail_planner::coordination::RobotStatus> statusFromCode(int code);
std::optional<rail_planner::coordination::Strategy> strategyFromCode(int code);

/**
 * Checks a message's reservation and resolves its stations.
 * @param fields the message's content
 * @param map the track
 * @return the plan, or why not: unknown codes, a priority < 0, no visits, an
 *         unknown station, consecutive stations not joined by a segment, a
 *         t_in that is not finite or before the plan epoch, t_out < t_in, times
 *         going back from one visit to the next, an open-ended t_out before
 *         the last visit, a NaN arrival or valid_until, a distance that is
 *         negative or not finite
 */
Expected<ReservedPlan> toReservedPlan(const ReservedPlanFields& fields, const rail_planner::track::TrackMap& map);

/**
 * The message form of a plan: station ids, the same times.
 * @param plan the plan
 * @param map the track
 * @return the fields, or why not: a station index outside the map, pass_after
 *         neither empty nor one list per visit, and the content checks of
 *         toReservedPlan
 */
Expected<ReservedPlanFields> toFields(const ReservedPlan& plan, const rail_planner::track::TrackMap& map);

}  // namespace rail_planner_adapters
