#include "rail_planner_adapters/delivery_order.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

#include "internal/checks.hpp"

namespace rail_planner_adapters {

namespace {

/// "task 17: <the parts>".
template <typename... Parts>
ConversionError aboutTask(std::uint64_t task_id, const Parts&... parts) {
  return conversionError("task ", task_id, ": ", parts...);
}

}  // namespace

bool DeliveryOrder::operator==(const DeliveryOrder& other) const {
  return task_id == other.task_id && pickup == other.pickup && dropoff == other.dropoff && robot == other.robot &&
         priority == other.priority && release_time == other.release_time;
}

Expected<DeliveryOrder> toDeliveryOrder(const DeliveryOrderFields& fields,
                                        const rail_planner::track::WorkshopConfig& workshop,
                                        rail_planner::common::Time now) {
  const auto pickup = internal::stationIndex(workshop.track, fields.from_station, "from_station");
  if (!pickup) return aboutTask(fields.task_id, pickup.error());
  const auto dropoff = internal::stationIndex(workshop.track, fields.to_station, "to_station");
  if (!dropoff) return aboutTask(fields.task_id, dropoff.error());
  if (*pickup == *dropoff) {
    return aboutTask(fields.task_id, "from_station and to_station are both " + std::to_string(fields.from_station));
  }
  DeliveryOrder order;
  order.task_id = fields.task_id;
  order.pickup = *pickup;
  order.dropoff = *dropoff;
  if (fields.has_robot) {
    const auto& fleet = workshop.fleet;
    const bool known = std::any_of(fleet.begin(), fleet.end(),
                                   [&](const rail_planner::track::RobotSpec& spec) { return spec.id == fields.robot_id; });
    if (!known) return aboutTask(fields.task_id, "robot " + std::to_string(fields.robot_id) + " is not in the fleet");
    order.robot = fields.robot_id;
  } else if (fields.robot_id != 0) {
    return aboutTask(fields.task_id, "robot_id " + std::to_string(fields.robot_id) +
                                         " is set but has_robot is false (set has_robot, or leave robot_id 0 to let "
                                         "the planner pick)");
  }
  if (fields.priority < 0) {
    return aboutTask(fields.task_id, "priority " + std::to_string(fields.priority) + " is not >= 0");
  }
  if (fields.priority > 0) order.priority = fields.priority;
  const double release = fields.release_time.value_or(now);
  if (auto error = internal::checkPlanTime("release_time", release)) return aboutTask(fields.task_id, error->message);
  order.release_time = release;
  return order;
}

Expected<DeliveryOrderFields> toFields(const DeliveryOrder& order, const rail_planner::track::TrackMap& map) {
  const auto from = internal::stationId(map, order.pickup, "pickup");
  if (!from) return aboutTask(order.task_id, from.error());
  const auto to = internal::stationId(map, order.dropoff, "dropoff");
  if (!to) return aboutTask(order.task_id, to.error());
  DeliveryOrderFields fields;
  fields.task_id = order.task_id;
  fields.from_station = *from;
  fields.to_station = *to;
  fields.has_robot = order.robot.has_value();
  fields.robot_id = order.robot.value_or(0);
  fields.priority = order.priority.value_or(0);
  fields.release_time = order.release_time;
  return fields;
}

rail_planner::planning::Request toRequest(const DeliveryOrder& order, const rail_planner::track::RobotSpec& robot) {
  if (order.robot && *order.robot != robot.id) {
    throw std::invalid_argument("[toRequest] task " + std::to_string(order.task_id) + " is for robot " +
                                std::to_string(*order.robot) + ", not robot " + std::to_string(robot.id));
  }
  rail_planner::planning::Request request;
  request.robot = robot.id;
  request.priority = order.priority.value_or(robot.priority);
  request.start = order.pickup;
  request.goal = order.dropoff;
  request.release_time = order.release_time;
  request.name = "task " + std::to_string(order.task_id);
  return request;
}

}  // namespace rail_planner_adapters
