#include "lcm_conversions.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>

namespace rail_planner_lcm {

namespace {

namespace wire = rail_planner_adapters::wire;
using rail_planner::common::kInfiniteTime;
using rail_planner::common::Time;
using rail_planner_adapters::conversionError;
using rail_planner_adapters::ConversionError;

// The type constants are the shared wire codes (one mapping to the core's enums).
static_assert(robot_state_t::OK == wire::kConditionOk && robot_state_t::FAULT == wire::kConditionFault &&
              robot_state_t::CLEARED == wire::kConditionCleared && robot_state_t::LATE == wire::kConditionLate);
static_assert(robot_state_t::LOCATION_UNKNOWN == wire::kLocationUnknown &&
              robot_state_t::AT_STATION == wire::kLocationAtStation &&
              robot_state_t::ON_SEGMENT == wire::kLocationOnSegment);
static_assert(reservation_t::PLANNED == wire::kStatusPlanned && reservation_t::HELD == wire::kStatusHeld &&
              reservation_t::FAULTED == wire::kStatusFaulted && reservation_t::STRANDED == wire::kStatusStranded &&
              reservation_t::NO_ROUTE == wire::kStatusNoRoute);
static_assert(reservation_t::INITIAL == wire::kStrategyInitial &&
              reservation_t::DELAY_WAITING == wire::kStrategyDelayWaiting &&
              reservation_t::REPLANNING == wire::kStrategyReplanning && reservation_t::FORCED == wire::kStrategyForced &&
              reservation_t::HOLD == wire::kStrategyHold && reservation_t::JOINT == wire::kStrategyJoint &&
              reservation_t::FOLLOW_ORDER == wire::kStrategyFollowOrder);
static_assert(reservation_t::NONE == station_visit_t::OPEN_ENDED);

constexpr std::int64_t kMinUtime = std::numeric_limits<std::int64_t>::min();

std::int64_t epochMicros(double epoch_unix_s, const char* caller) {
  // 2^62 µs is about 146,000 years: any real epoch, with room for plan times.
  if (!std::isfinite(epoch_unix_s) || epoch_unix_s < 0.0 || epoch_unix_s * 1e6 >= 4.6e18) {
    throw std::invalid_argument(std::string("[") + caller + "] plan epoch " + std::to_string(epoch_unix_s) +
                                " s is not a finite time >= 0");
  }
  return std::llround(epoch_unix_s * 1e6);
}

/// "<what>: <reason>".
ConversionError about(const std::string& what, const std::string& reason) {
  return conversionError(what, ": ", reason);
}

}  // namespace

Time toPlanTime(std::int64_t utime, double epoch_unix_s) {
  const std::int64_t epoch_us = epochMicros(epoch_unix_s, "toPlanTime");
  if (utime == kNeverUtime) return kInfiniteTime;
  if (utime < kMinUtime + epoch_us) return -kInfiniteTime;  // would overflow; no real stamp
  return static_cast<double>(utime - epoch_us) * 1e-6;
}

Expected<std::int64_t> toUtime(Time t, double epoch_unix_s) {
  const std::int64_t epoch_us = epochMicros(epoch_unix_s, "toUtime");
  if (t == kInfiniteTime) return kNeverUtime;
  if (!std::isfinite(t) || std::abs(t) * 1e6 >= 4.6e18) {
    return conversionError("plan time ", t, " has no LCM utime");
  }
  return epoch_us + std::llround(t * 1e6);
}

// ------------------------------------------------------------ robot_state_t --

Expected<RobotReport> fromLcm(const robot_state_t& msg, const rail_planner::track::TrackMap& map,
                              double epoch_unix_s) {
  rail_planner_adapters::RobotReportFields fields;
  fields.robot = msg.robot_id;
  fields.condition = msg.status;
  fields.position.location = msg.location;
  fields.position.station = msg.station;
  fields.position.segment_from = msg.segment_from;
  fields.position.segment_to = msg.segment_to;
  fields.position.offset_m = msg.offset_m;
  fields.speed_mps = msg.speed_mps;
  fields.delay_s = msg.delay_s;
  fields.time = toPlanTime(msg.utime, epoch_unix_s);
  return rail_planner_adapters::toRobotReport(fields, map);
}

Expected<robot_state_t> toLcm(const RobotReport& report, const rail_planner::track::TrackMap& map,
                              double epoch_unix_s) {
  auto fields = rail_planner_adapters::toFields(report, map);
  if (!fields) return ConversionError{fields.error()};
  auto utime = toUtime(report.time, epoch_unix_s);
  if (!utime) return about("robot " + std::to_string(report.robot) + ": utime", utime.error());
  robot_state_t msg;
  msg.utime = *utime;
  msg.robot_id = fields->robot;
  msg.status = static_cast<std::int8_t>(fields->condition);
  msg.location = static_cast<std::int8_t>(fields->position.location);
  msg.station = fields->position.station;
  msg.segment_from = fields->position.segment_from;
  msg.segment_to = fields->position.segment_to;
  msg.offset_m = fields->position.offset_m;
  msg.speed_mps = fields->speed_mps;
  msg.delay_s = fields->delay_s;
  return msg;
}

// ------------------------------------------------------------ reservation_t --

Expected<ReservedPlan> fromLcm(const reservation_t& msg, const rail_planner::track::TrackMap& map,
                               double epoch_unix_s) {
  const std::string name = "reservation of robot " + std::to_string(msg.robot_id);
  if (msg.num_visits < 0 || static_cast<std::size_t>(msg.num_visits) != msg.visits.size()) {
    return about(name, "num_visits " + std::to_string(msg.num_visits) + " but " + std::to_string(msg.visits.size()) +
                           " visits");
  }
  if (msg.plan_id < 0) return about(name, "plan_id " + std::to_string(msg.plan_id) + " < 0");
  rail_planner_adapters::ReservedPlanFields fields;
  fields.robot = msg.robot_id;
  fields.priority = msg.priority;
  fields.plan_id = static_cast<std::uint64_t>(msg.plan_id);
  fields.status = msg.status;
  fields.strategy = msg.strategy;
  fields.distance_m = msg.distance_m;
  fields.arrival = toPlanTime(msg.arrival_utime, epoch_unix_s);
  fields.valid_until = toPlanTime(msg.valid_until_utime, epoch_unix_s);
  for (std::size_t k = 0; k < msg.visits.size(); ++k) {
    const station_visit_t& visit = msg.visits[k];
    if (visit.num_after < 0 || static_cast<std::size_t>(visit.num_after) != visit.after_robots.size()) {
      return about(name, "visit " + std::to_string(k) + ": num_after " + std::to_string(visit.num_after) + " but " +
                             std::to_string(visit.after_robots.size()) + " robots");
    }
    fields.visits.push_back({visit.station, toPlanTime(visit.t_in_utime, epoch_unix_s),
                             toPlanTime(visit.t_out_utime, epoch_unix_s), visit.after_robots});
  }
  return rail_planner_adapters::toReservedPlan(fields, map);
}

Expected<reservation_t> toLcm(const ReservedPlan& plan, const rail_planner::track::TrackMap& map,
                              double epoch_unix_s, std::int64_t issued_utime) {
  auto fields = rail_planner_adapters::toFields(plan, map);
  if (!fields) return ConversionError{fields.error()};
  const std::string name = "reservation of robot " + std::to_string(fields->robot);
  if (fields->plan_id > static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max())) {
    return about(name, "plan_id " + std::to_string(fields->plan_id) + " does not fit an int64");
  }
  reservation_t msg;
  msg.utime = issued_utime;
  msg.robot_id = fields->robot;
  msg.priority = fields->priority;
  msg.plan_id = static_cast<std::int64_t>(fields->plan_id);
  msg.status = static_cast<std::int8_t>(fields->status);
  msg.strategy = static_cast<std::int8_t>(fields->strategy);
  msg.distance_m = fields->distance_m;
  for (std::size_t k = 0; k < fields->visits.size(); ++k) {
    auto& visit = fields->visits[k];
    auto t_in = toUtime(visit.t_in, epoch_unix_s);
    auto t_out = toUtime(visit.t_out, epoch_unix_s);
    if (!t_in || !t_out) return about(name + ", visit " + std::to_string(k), t_in ? t_out.error() : t_in.error());
    station_visit_t out;
    out.station = visit.station;
    out.t_in_utime = *t_in;
    out.t_out_utime = *t_out;
    out.num_after = static_cast<std::int32_t>(visit.after_robots.size());
    out.after_robots = std::move(visit.after_robots);
    msg.visits.push_back(std::move(out));
  }
  msg.num_visits = static_cast<std::int32_t>(msg.visits.size());
  auto arrival = toUtime(fields->arrival, epoch_unix_s);
  if (!arrival) return about(name + ": arrival", arrival.error());
  auto valid_until = toUtime(fields->valid_until, epoch_unix_s);
  if (!valid_until) return about(name + ": valid_until", valid_until.error());
  msg.arrival_utime = *arrival;
  msg.valid_until_utime = *valid_until;
  return msg;
}

std::vector<Expected<reservation_t>> toLcm(std::vector<ReservedPlan> fleet, const rail_planner::track::TrackMap& map,
                                          double epoch_unix_s, std::int64_t issued_utime) {
  rail_planner_adapters::setPassOrder(fleet);
  std::vector<Expected<reservation_t>> out;
  out.reserve(fleet.size());
  for (const ReservedPlan& plan : fleet) out.push_back(toLcm(plan, map, epoch_unix_s, issued_utime));
  return out;
}

// ------------------------------------------------------------- tdoa_cycle_t --

Expected<RobotTdoaCycle> fromLcm(const tdoa_cycle_t& msg, const rail_planner::uwb::AnchorTable& anchors,
                                 double epoch_unix_s) {
  const auto pairs = static_cast<std::size_t>(std::max(msg.num_pairs, 0));
  if (msg.num_pairs < 0 || msg.anchor_a.size() != pairs || msg.anchor_b.size() != pairs ||
      msg.range_diff_m.size() != pairs || msg.num_covariance < 0 ||
      static_cast<std::size_t>(msg.num_covariance) != msg.covariance_m2.size()) {
    return conversionError("TDOA cycle of robot ", msg.robot_id, ": num_pairs ", msg.num_pairs, " / num_covariance ",
                           msg.num_covariance, " disagree with the arrays");
  }
  rail_planner_adapters::TdoaCycleFields fields;
  fields.robot = msg.robot_id;
  fields.time = toPlanTime(msg.utime, epoch_unix_s);
  fields.anchor_a = msg.anchor_a;
  fields.anchor_b = msg.anchor_b;
  fields.range_diff_m = msg.range_diff_m;
  fields.covariance_m2 = msg.covariance_m2;
  return rail_planner_adapters::toTdoaCycle(fields, anchors);
}

Expected<tdoa_cycle_t> toLcm(const RobotTdoaCycle& cycle, const rail_planner::uwb::AnchorTable& anchors,
                             double epoch_unix_s) {
  auto fields = rail_planner_adapters::toFields(cycle, anchors);
  if (!fields) return ConversionError{fields.error()};
  auto utime = toUtime(cycle.time, epoch_unix_s);
  if (!utime) return about("TDOA cycle of robot " + std::to_string(cycle.robot) + ": utime", utime.error());
  tdoa_cycle_t msg;
  msg.utime = *utime;
  msg.robot_id = fields->robot;
  msg.num_pairs = static_cast<std::int32_t>(fields->range_diff_m.size());
  msg.anchor_a = std::move(fields->anchor_a);
  msg.anchor_b = std::move(fields->anchor_b);
  msg.range_diff_m = std::move(fields->range_diff_m);
  msg.num_covariance = static_cast<std::int32_t>(fields->covariance_m2.size());
  msg.covariance_m2 = std::move(fields->covariance_m2);
  return msg;
}

}  // namespace rail_planner_lcm
