#include "session_conversions.hpp"

#include <stdexcept>

#include "conversions.hpp"

namespace rail_planner_ros {

namespace rp = rail_planner;
using rail_planner_adapters::conversionError;

rp::session::Delivery toDelivery(const DeliveryOrder& order) {
  rp::session::Delivery delivery;
  delivery.task = order.task_id;
  delivery.robot = order.robot;
  delivery.pickup = order.pickup;
  delivery.dropoff = order.dropoff;
  delivery.priority = order.priority;
  delivery.release = order.release_time;
  return delivery;
}

Expected<rp::session::RailPosition> toSessionPosition(const rail_planner_adapters::RailPosition& position,
                                                      const rp::track::TrackMap& map) {
  using Kind = rail_planner_adapters::RailPosition::Kind;
  switch (position.kind) {
    case Kind::AtStation:
      if (position.station >= map.stationCount()) return conversionError("position: station index outside the map");
      return rp::session::RailPosition::atStation(position.station);
    case Kind::OnSegment:
      if (position.segment >= map.segmentCount()) return conversionError("position: segment index outside the map");
      try {
        return rp::session::RailPosition::onSegmentFrom(map, position.segment, position.from, position.offset_m);
      } catch (const std::exception& error) {
        return conversionError("position: ", error.what());
      }
    case Kind::Unknown:
      break;
  }
  return conversionError("position: not stated");
}

Expected<std::vector<rp::planning::Request>> parkedAtHome(const rp::track::WorkshopConfig& workshop,
                                                         rp::common::Time t) {
  std::vector<rp::planning::Request> requests;
  for (const rp::track::RobotSpec& robot : workshop.fleet) {
    const auto home = workshop.track.findStation(robot.home);
    if (!home) return conversionError("robot ", robot.id, ": home ", robot.home, " is not a station of the track");
    rp::planning::Request request;
    request.robot = robot.id;
    request.priority = robot.priority;
    request.start = *home;
    request.goal = *home;
    request.release_time = t;
    request.name = robot.name;
    requests.push_back(request);
  }
  return requests;
}

ReservedPlan reservedPlan(const rp::session::FleetSession& session, rp::common::RobotId robot,
                          std::uint64_t plan_id) {
  const auto& coordinator = session.coordinator();
  ReservedPlan plan;
  plan.itinerary = coordinator.itinerary(robot);
  plan.itinerary.priority = coordinator.priority(robot);
  plan.status = coordinator.status(robot);
  plan.strategy = coordinator.strategy(robot);
  plan.plan_id = plan_id;
  plan.valid_until = session.horizonEnd();
  return plan;
}

bool samePlan(const ReservedPlan& a, const ReservedPlan& b) {
  if (a.itinerary.robot != b.itinerary.robot || a.itinerary.priority != b.itinerary.priority ||
      a.status != b.status || a.strategy != b.strategy || a.itinerary.visits.size() != b.itinerary.visits.size() ||
      a.itinerary.arrival != b.itinerary.arrival) {
    return false;
  }
  for (std::size_t i = 0; i < a.itinerary.visits.size(); ++i) {
    const auto& x = a.itinerary.visits[i];
    const auto& y = b.itinerary.visits[i];
    if (x.station != y.station || x.t_in != y.t_in || x.t_out != y.t_out) return false;
  }
  return a.pass_after == b.pass_after;
}

Expected<geometry_msgs::PoseWithCovarianceStamped> poseOfFix(const rp::uwb::SolverResult& fix, rp::common::Time t,
                                                              double epoch_unix_s, const std::string& frame_id) {
  rp::localization::RailEstimate where;
  where.time = t;
  if (fix.position_m.size() >= 2) where.position_m = fix.position_m.head<2>();
  return toRos(fix, where, epoch_unix_s, frame_id);
}

}  // namespace rail_planner_ros
