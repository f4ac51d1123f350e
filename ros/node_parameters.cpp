#include "node_parameters.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "rail_planner/session/session_options.hpp"
#include "rail_planner/track/workshop_loader.hpp"

namespace rail_planner_ros {

NodeParameters readParameters(const ros::NodeHandle& private_node) {
  NodeParameters p;
  private_node.param<std::string>("config_file", p.config_file, "");
  double value = 0.0;
  if (private_node.getParam("horizon_s", value)) p.horizon_s = value;
  private_node.param<std::string>("frame_id", p.frame_id, p.frame_id);
  private_node.param<std::string>("anchors_file", p.anchors_file, "");
  if (private_node.getParam("tag_height_m", value)) p.tag_height_m = value;
  private_node.param("dispatch_period_s", p.dispatch_period_s, p.dispatch_period_s);
  private_node.param("markers_period_s", p.markers_period_s, p.markers_period_s);
  return p;
}

NodeSetup buildSession(const NodeParameters& parameters, double ros_now_s) {
  namespace rp = rail_planner;
  rp::track::WorkshopConfig config = rp::track::loadWorkshopConfig(parameters.config_file);
  rp::session::SessionOptions options = rp::session::sessionOptions(config);
  if (parameters.horizon_s) {
    if (!(*parameters.horizon_s > 0.0) || !std::isfinite(*parameters.horizon_s)) {
      throw std::invalid_argument("~horizon_s must be > 0 and finite, got " + std::to_string(*parameters.horizon_s));
    }
    options.horizon_s = *parameters.horizon_s;
    options.roll_period_s = 0.0;  // horizon_s / 2
  } else if (!std::isfinite(options.horizon_s)) {
    options.horizon_s = kDefaultHorizonS;
  }
  if (!(parameters.dispatch_period_s > 0.0) || !std::isfinite(parameters.dispatch_period_s)) {
    throw std::invalid_argument("~dispatch_period_s must be > 0, got " + std::to_string(parameters.dispatch_period_s));
  }
  if (!(parameters.markers_period_s > 0.0) || !std::isfinite(parameters.markers_period_s)) {
    throw std::invalid_argument("~markers_period_s must be > 0, got " + std::to_string(parameters.markers_period_s));
  }
  if (parameters.frame_id.empty()) throw std::invalid_argument("~frame_id must not be empty");
  AdapterSettings settings;
  settings.frame_id = parameters.frame_id;
  settings.dispatch_period_s = parameters.dispatch_period_s;
  settings.markers_period_s = parameters.markers_period_s;
  if (!parameters.anchors_file.empty()) settings.anchors = rp::uwb::loadAnchorsCsv(parameters.anchors_file);
  if (parameters.tag_height_m) {
    if (!std::isfinite(*parameters.tag_height_m)) throw std::invalid_argument("~tag_height_m must be finite");
    settings.solve.known_z_m = *parameters.tag_height_m;
  }
  const auto epoch = rp::session::PlanEpoch::atUnixSeconds(std::floor(ros_now_s));
  return NodeSetup{rp::session::FleetSession(std::move(config), options, epoch), std::move(settings)};
}

}  // namespace rail_planner_ros
