#pragma once

#include <optional>
#include <string>

#include <ros/node_handle.h>

#include "rail_planner/session/fleet_session.hpp"
#include "ros_adapter.hpp"

/// The node's private parameters (~name); docs/ros_lcm.md has the table.
namespace rail_planner_ros {

struct NodeParameters {
  /// The workshop file; empty: the package's config/workshop_demo.yaml.
  std::string config_file;
  /// Rolling-horizon window, s (> 0); unset: the workshop's session.horizon_s, else kDefaultHorizonS.
  std::optional<double> horizon_s;
  /// The frame of the track's and the anchors' coordinates.
  std::string frame_id = "map";
  /// Anchor CSV (id,x,y[,z]) for uwb/tdoa; empty: cycles are refused.
  std::string anchors_file;
  /// The tags' fixed height, m; unset: a 3-D solve (needs 3-D anchors).
  std::optional<double> tag_height_m;
  /// How often a robot parked at its pickup is sent on with its load, s (> 0).
  double dispatch_period_s = 0.5;
  /// At most one markers array per this period, s (> 0).
  double markers_period_s = 0.5;
};

/// The horizon when neither the parameter nor the workshop sets one, s.
inline constexpr double kDefaultHorizonS = 60.0;

/// Reads the parameters (a missing one keeps its default).
/// @param private_node the node's private handle ("~")
NodeParameters readParameters(const ros::NodeHandle& private_node);

/// What the node is built from.
struct NodeSetup {
  rail_planner::session::FleetSession session;
  AdapterSettings settings;
};

/**
 * Loads the workshop and the anchors and builds the session: rolling
 * horizon (the parameter, else the workshop's, else kDefaultHorizonS), plan
 * time 0 at the whole second of `ros_now_s`.
 * @param parameters the parameters (config_file set)
 * @param ros_now_s ROS time now, seconds
 * @return the session and the adapter's settings
 * @throw common::ConfigError from the loaders (naming file and key), std::invalid_argument on a
 *        parameter out of range (naming it)
 */
NodeSetup buildSession(const NodeParameters& parameters, double ros_now_s);

}  // namespace rail_planner_ros
