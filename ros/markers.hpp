#pragma once

#include <string>
#include <vector>

#include <ros/time.h>
#include <visualization_msgs/MarkerArray.h>

#include "rail_planner/common/geometry.hpp"
#include "rail_planner/common/types.hpp"
#include "rail_planner/timing/closure.hpp"
#include "rail_planner/timing/itinerary.hpp"
#include "rail_planner/track/track_map.hpp"
#include "rail_planner_adapters/expected.hpp"

namespace rail_planner_ros {

/// Marker namespaces (RViz lists them; one can be switched off by name).
inline constexpr const char* kTrackNamespace = "track";        ///< segments, one LINE_LIST
inline constexpr const char* kStationsNamespace = "stations";  ///< SPHERE_LISTs: 0 material, 1 work, 2 junction
inline constexpr const char* kClosedNamespace = "closed";      ///< red: 0 segments (LINE_LIST), 1 stations
inline constexpr const char* kPathNamespacePrefix = "reserved_path/";  ///< + robot id: its LINE_STRIP
inline constexpr const char* kRobotNamespacePrefix = "robot/";         ///< + robot id: 0 sphere, 1 label

/// A robot drawn at a point (from its pose, or its report's rail position).
struct RobotMarker {
  rail_planner::common::RobotId robot = 0;
  rail_planner::common::Point2 position_m{0.0, 0.0};
};

/// Sizes of the picture, metres.
struct MarkerStyle {
  double track_width_m = 0.3;
  double path_width_m = 0.6;
  double station_size_m = 1.0;
  double robot_size_m = 2.0;
};

/**
 * The whole picture for RViz in one MarkerArray: a DELETEALL first (so robots
 * that left disappear; each array is complete, as a latched topic needs), the
 * track as a grey LINE_LIST, the stations by kind, the closed track in red,
 * and per robot its reserved path (a LINE_STRIP through its stations, in the
 * robot's colour) and its position (a sphere with its id).
 * @param map the track
 * @param paths the itineraries to draw (one per robot)
 * @param robots the positions to draw (one per robot)
 * @param closures the closed stations and segments (those in force)
 * @param frame_id the frame of the track's coordinates
 * @param stamp the markers' stamp
 * @param style sizes
 * @return the markers, or why not: an empty frame id, a station, segment or
 *         closure index outside the map, a position that is not finite, a
 *         robot drawn twice, sizes that are not > 0
 */
rail_planner_adapters::Expected<visualization_msgs::MarkerArray> buildMarkers(
    const rail_planner::track::TrackMap& map, const std::vector<rail_planner::timing::Itinerary>& paths,
    const std::vector<RobotMarker>& robots, const std::vector<rail_planner::timing::Closure>& closures,
    const std::string& frame_id, const ros::Time& stamp, const MarkerStyle& style = {});

}  // namespace rail_planner_ros
