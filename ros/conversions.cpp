#include "conversions.hpp"

#include <cmath>
#include <utility>

#include "time_conversions.hpp"

namespace rail_planner_ros {

namespace {

namespace wire = rail_planner_adapters::wire;
using rail_planner::common::Time;
using rail_planner_adapters::conversionError;
using rail_planner_adapters::ConversionError;

// The message constants are the shared wire codes (one mapping to the core's enums).
static_assert(rail_planner::RobotStatus::OK == wire::kConditionOk && rail_planner::RobotStatus::FAULT == wire::kConditionFault &&
              rail_planner::RobotStatus::CLEARED == wire::kConditionCleared &&
              rail_planner::RobotStatus::LATE == wire::kConditionLate);
static_assert(rail_planner::RobotStatus::LOCATION_UNKNOWN == wire::kLocationUnknown &&
              rail_planner::RobotStatus::AT_STATION == wire::kLocationAtStation &&
              rail_planner::RobotStatus::ON_SEGMENT == wire::kLocationOnSegment);
static_assert(rail_planner::ReservedPath::PLANNED == wire::kStatusPlanned &&
              rail_planner::ReservedPath::HELD == wire::kStatusHeld &&
              rail_planner::ReservedPath::FAULTED == wire::kStatusFaulted &&
              rail_planner::ReservedPath::STRANDED == wire::kStatusStranded &&
              rail_planner::ReservedPath::NO_ROUTE == wire::kStatusNoRoute);
static_assert(rail_planner::ReservedPath::INITIAL == wire::kStrategyInitial &&
              rail_planner::ReservedPath::DELAY_WAITING == wire::kStrategyDelayWaiting &&
              rail_planner::ReservedPath::REPLANNING == wire::kStrategyReplanning &&
              rail_planner::ReservedPath::FORCED == wire::kStrategyForced &&
              rail_planner::ReservedPath::HOLD == wire::kStrategyHold &&
              rail_planner::ReservedPath::JOINT == wire::kStrategyJoint &&
              rail_planner::ReservedPath::FOLLOW_ORDER == wire::kStrategyFollowOrder);
static_assert(rail_planner::DeliveryTask::PRIORITY_OF_ROBOT == 0);

/// "<what>: <reason>", for errors of a time field.
ConversionError about(const std::string& what, const std::string& reason) {
  return conversionError(what, ": ", reason);
}

}  // namespace

// ------------------------------------------------------------ DeliveryTask --

Expected<DeliveryOrder> fromRos(const rail_planner::DeliveryTask& msg,
                                const rail_planner::track::WorkshopConfig& workshop, double epoch_unix_s, Time now) {
  rail_planner_adapters::DeliveryOrderFields fields;
  fields.task_id = msg.task_id;
  fields.from_station = msg.from_station;
  fields.to_station = msg.to_station;
  fields.has_robot = msg.has_robot;
  fields.robot_id = msg.robot_id;
  fields.priority = msg.priority;
  if (!msg.release_time.isZero()) fields.release_time = toPlanTime(msg.release_time, epoch_unix_s);
  return rail_planner_adapters::toDeliveryOrder(fields, workshop, now);
}

Expected<rail_planner::DeliveryTask> toRos(const DeliveryOrder& order, const rail_planner::track::TrackMap& map,
                                           double epoch_unix_s) {
  auto fields = rail_planner_adapters::toFields(order, map);
  if (!fields) return ConversionError{fields.error()};
  auto release = toRosTime(order.release_time, epoch_unix_s);
  if (!release) return about("task " + std::to_string(order.task_id) + ": release_time", release.error());
  rail_planner::DeliveryTask msg;
  msg.task_id = fields->task_id;
  msg.from_station = fields->from_station;
  msg.to_station = fields->to_station;
  msg.has_robot = fields->has_robot;
  msg.robot_id = fields->robot_id;
  msg.priority = fields->priority;
  msg.release_time = *release;
  return msg;
}

// --------------------------------------------------------------- TdoaCycle --

Expected<RobotTdoaCycle> fromRos(const rail_planner::TdoaCycle& msg, const rail_planner::uwb::AnchorTable& anchors,
                                 double epoch_unix_s) {
  rail_planner_adapters::TdoaCycleFields fields;
  fields.robot = msg.robot_id;
  fields.time = toPlanTime(msg.header.stamp, epoch_unix_s);
  fields.anchor_a.assign(msg.anchor_a.begin(), msg.anchor_a.end());
  fields.anchor_b.assign(msg.anchor_b.begin(), msg.anchor_b.end());
  fields.range_diff_m = msg.range_diff_m;
  fields.covariance_m2 = msg.covariance_m2;
  return rail_planner_adapters::toTdoaCycle(fields, anchors);
}

Expected<rail_planner::TdoaCycle> toRos(const RobotTdoaCycle& cycle, const rail_planner::uwb::AnchorTable& anchors,
                                        double epoch_unix_s, const std::string& frame_id) {
  auto fields = rail_planner_adapters::toFields(cycle, anchors);
  if (!fields) return ConversionError{fields.error()};
  auto stamp = toRosTime(cycle.time, epoch_unix_s);
  if (!stamp) return about("TDOA cycle of robot " + std::to_string(cycle.robot) + ": stamp", stamp.error());
  rail_planner::TdoaCycle msg;
  msg.header.stamp = *stamp;
  msg.header.frame_id = frame_id;
  msg.robot_id = fields->robot;
  msg.anchor_a.assign(fields->anchor_a.begin(), fields->anchor_a.end());
  msg.anchor_b.assign(fields->anchor_b.begin(), fields->anchor_b.end());
  msg.range_diff_m = std::move(fields->range_diff_m);
  msg.covariance_m2 = std::move(fields->covariance_m2);
  return msg;
}

// ------------------------------------------------------------- RobotStatus --

Expected<RobotReport> fromRos(const rail_planner::RobotStatus& msg, const rail_planner::track::TrackMap& map,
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
  fields.time = toPlanTime(msg.stamp, epoch_unix_s);
  return rail_planner_adapters::toRobotReport(fields, map);
}

Expected<rail_planner::RobotStatus> toRos(const RobotReport& report, const rail_planner::track::TrackMap& map,
                                          double epoch_unix_s) {
  auto fields = rail_planner_adapters::toFields(report, map);
  if (!fields) return ConversionError{fields.error()};
  auto stamp = toRosTime(report.time, epoch_unix_s);
  if (!stamp) return about("robot " + std::to_string(report.robot) + ": stamp", stamp.error());
  rail_planner::RobotStatus msg;
  msg.robot_id = fields->robot;
  msg.status = static_cast<std::uint8_t>(fields->condition);
  msg.location = static_cast<std::uint8_t>(fields->position.location);
  msg.station = fields->position.station;
  msg.segment_from = fields->position.segment_from;
  msg.segment_to = fields->position.segment_to;
  msg.offset_m = fields->position.offset_m;
  msg.speed_mps = fields->speed_mps;
  msg.delay_s = fields->delay_s;
  msg.stamp = *stamp;
  return msg;
}

// --------------------------------------------------------- ReservedPath(s) --

Expected<rail_planner::ReservedPath> toRos(const ReservedPlan& plan, const rail_planner::track::TrackMap& map,
                                           double epoch_unix_s, const ros::Time& issued, const std::string& frame_id) {
  auto fields = rail_planner_adapters::toFields(plan, map);
  if (!fields) return ConversionError{fields.error()};
  const std::string name = "reservation of robot " + std::to_string(fields->robot);
  rail_planner::ReservedPath msg;
  msg.header.stamp = issued;
  msg.header.frame_id = frame_id;
  msg.robot_id = fields->robot;
  msg.priority = fields->priority;
  msg.plan_id = fields->plan_id;
  msg.status = static_cast<std::uint8_t>(fields->status);
  msg.strategy = static_cast<std::uint8_t>(fields->strategy);
  msg.distance_m = fields->distance_m;
  for (std::size_t k = 0; k < fields->visits.size(); ++k) {
    auto& visit = fields->visits[k];
    auto t_in = toRosTime(visit.t_in, epoch_unix_s);
    auto t_out = toRosTime(visit.t_out, epoch_unix_s);
    if (!t_in || !t_out) return about(name + ", visit " + std::to_string(k), t_in ? t_out.error() : t_in.error());
    rail_planner::StationVisit out;
    out.station = visit.station;
    out.t_in = *t_in;
    out.t_out = *t_out;
    out.open_ended = *t_out == ros::TIME_MAX;
    out.after_robots = std::move(visit.after_robots);
    msg.visits.push_back(std::move(out));
  }
  auto arrival = toRosTime(fields->arrival, epoch_unix_s);
  if (!arrival) return about(name + ": arrival", arrival.error());
  auto valid_until = toRosTime(fields->valid_until, epoch_unix_s);
  if (!valid_until) return about(name + ": valid_until", valid_until.error());
  msg.arrival = *arrival;
  msg.valid_until = *valid_until;
  return msg;
}

Expected<ReservedPlan> fromRos(const rail_planner::ReservedPath& msg, const rail_planner::track::TrackMap& map,
                               double epoch_unix_s) {
  rail_planner_adapters::ReservedPlanFields fields;
  fields.robot = msg.robot_id;
  fields.priority = msg.priority;
  fields.plan_id = msg.plan_id;
  fields.status = msg.status;
  fields.strategy = msg.strategy;
  fields.distance_m = msg.distance_m;
  fields.arrival = toPlanTime(msg.arrival, epoch_unix_s);
  fields.valid_until = toPlanTime(msg.valid_until, epoch_unix_s);
  for (std::size_t k = 0; k < msg.visits.size(); ++k) {
    const auto& visit = msg.visits[k];
    if (visit.open_ended != (visit.t_out == ros::TIME_MAX)) {
      return conversionError("reservation of robot ", msg.robot_id, ", visit ", k, ": open_ended is ",
                             visit.open_ended ? "true" : "false", " but t_out is ",
                             visit.open_ended ? "not " : "", "the largest ROS time");
    }
    fields.visits.push_back({visit.station, toPlanTime(visit.t_in, epoch_unix_s),
                             toPlanTime(visit.t_out, epoch_unix_s), visit.after_robots});
  }
  return rail_planner_adapters::toReservedPlan(fields, map);
}

Expected<rail_planner::ReservedPaths> toRos(const std::vector<ReservedPlan>& plans,
                                            const rail_planner::track::TrackMap& map, double epoch_unix_s,
                                            const ros::Time& issued, const std::string& frame_id) {
  rail_planner::ReservedPaths msg;
  msg.header.stamp = issued;
  msg.header.frame_id = frame_id;
  msg.paths.reserve(plans.size());
  for (const ReservedPlan& plan : plans) {
    auto path = toRos(plan, map, epoch_unix_s, issued, frame_id);
    if (!path) return ConversionError{path.error()};
    msg.paths.push_back(std::move(path).value());
  }
  return msg;
}

Expected<std::vector<ReservedPlan>> fromRos(const rail_planner::ReservedPaths& msg,
                                            const rail_planner::track::TrackMap& map, double epoch_unix_s) {
  std::vector<ReservedPlan> plans;
  plans.reserve(msg.paths.size());
  for (const auto& path : msg.paths) {
    auto plan = fromRos(path, map, epoch_unix_s);
    if (!plan) return ConversionError{plan.error()};
    plans.push_back(std::move(plan).value());
  }
  return plans;
}

// -------------------------------------------------------------------- pose --

Expected<geometry_msgs::PoseWithCovarianceStamped> toRos(const rail_planner::uwb::SolverResult& fix,
                                                         const rail_planner::localization::RailEstimate& on_rail,
                                                         double epoch_unix_s, const std::string& frame_id) {
  if (!fix) return conversionError("pose: the fix failed (", rail_planner::uwb::toString(fix.status), ")");
  const auto d = fix.position_m.size();
  if ((d != 2 && d != 3) || fix.covariance.rows() != d || fix.covariance.cols() != d) {
    return conversionError("pose: a fix of dimension ", d, " with a ", fix.covariance.rows(), "x",
                           fix.covariance.cols(), " covariance");
  }
  if (!fix.position_m.allFinite() || !fix.covariance.allFinite()) return conversionError("pose: the fix is not finite");
  if (!on_rail.position_m.allFinite()) return conversionError("pose: the rail estimate is not finite");
  if (frame_id.empty()) return conversionError("pose: empty frame id");
  auto stamp = toRosTime(on_rail.time, epoch_unix_s);
  if (!stamp) return about("pose: stamp", stamp.error());

  geometry_msgs::PoseWithCovarianceStamped msg;
  msg.header.stamp = *stamp;
  msg.header.frame_id = frame_id;
  msg.pose.pose.position.x = on_rail.position_m.x();
  msg.pose.pose.position.y = on_rail.position_m.y();
  msg.pose.pose.position.z = d == 3 ? fix.position_m(2) : 0.0;
  msg.pose.pose.orientation.w = 1.0;
  // Row-major 6×6 over (x, y, z, roll, pitch, yaw).
  auto& covariance = msg.pose.covariance;
  covariance.fill(0.0);
  for (Eigen::Index i = 0; i < d; ++i) {
    for (Eigen::Index j = 0; j < d; ++j) covariance[static_cast<std::size_t>(i * 6 + j)] = fix.covariance(i, j);
  }
  if (d == 2) covariance[2 * 6 + 2] = kNotEstimatedVariance;  // z is not measured either
  for (std::size_t k = 3; k < 6; ++k) covariance[k * 6 + k] = kNotEstimatedVariance;
  return msg;
}

}  // namespace rail_planner_ros
