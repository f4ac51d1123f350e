#include "markers.hpp"

#include <array>
#include <set>

namespace rail_planner_ros {

namespace {

using rail_planner::common::RobotId;
using rail_planner::track::StationKind;
using rail_planner::track::TrackMap;
using rail_planner_adapters::conversionError;
using visualization_msgs::Marker;

std_msgs::ColorRGBA color(float r, float g, float b, float a = 1.0F) {
  std_msgs::ColorRGBA c;
  c.r = r;
  c.g = g;
  c.b = b;
  c.a = a;
  return c;
}

/// A colour per robot, stable across calls (a palette indexed by its id).
std_msgs::ColorRGBA robotColor(RobotId robot) {
  static constexpr std::array<std::array<float, 3>, 8> kPalette{{{0.12F, 0.47F, 0.71F},
                                                                 {1.00F, 0.50F, 0.05F},
                                                                 {0.17F, 0.63F, 0.17F},
                                                                 {0.58F, 0.40F, 0.74F},
                                                                 {0.55F, 0.34F, 0.29F},
                                                                 {0.89F, 0.47F, 0.76F},
                                                                 {0.09F, 0.75F, 0.81F},
                                                                 {0.74F, 0.74F, 0.13F}}};
  const auto index = static_cast<std::size_t>(((robot % 8) + 8) % 8);
  return color(kPalette[index][0], kPalette[index][1], kPalette[index][2]);
}

geometry_msgs::Point point(const rail_planner::common::Point2& p, double z) {
  geometry_msgs::Point out;
  out.x = p.x();
  out.y = p.y();
  out.z = z;
  return out;
}

Marker makeMarker(const std::string& frame_id, const ros::Time& stamp, const std::string& ns, int id, int type,
                  const std_msgs::ColorRGBA& c, double size_m) {
  Marker marker;
  marker.header.frame_id = frame_id;
  marker.header.stamp = stamp;
  marker.ns = ns;
  marker.id = id;
  marker.type = type;
  marker.action = Marker::ADD;
  marker.pose.orientation.w = 1.0;
  marker.scale.x = size_m;
  marker.scale.y = size_m;
  marker.scale.z = size_m;
  marker.color = c;
  return marker;
}

/// Appends the marker when it has points (RViz rejects empty lists).
void addIfAny(visualization_msgs::MarkerArray& array, Marker marker) {
  if (!marker.points.empty()) array.markers.push_back(std::move(marker));
}

}  // namespace

rail_planner_adapters::Expected<visualization_msgs::MarkerArray> buildMarkers(
    const TrackMap& map, const std::vector<rail_planner::timing::Itinerary>& paths,
    const std::vector<RobotMarker>& robots, const std::vector<rail_planner::timing::Closure>& closures,
    const std::string& frame_id, const ros::Time& stamp, const MarkerStyle& style) {
  if (frame_id.empty()) return conversionError("markers: empty frame id");
  if (!(style.track_width_m > 0.0 && style.path_width_m > 0.0 && style.station_size_m > 0.0 &&
        style.robot_size_m > 0.0)) {
    return conversionError("markers: sizes must be > 0");
  }
  visualization_msgs::MarkerArray array;
  Marker clear;
  clear.header.frame_id = frame_id;
  clear.header.stamp = stamp;
  clear.action = Marker::DELETEALL;
  array.markers.push_back(clear);

  Marker track = makeMarker(frame_id, stamp, kTrackNamespace, 0, Marker::LINE_LIST, color(0.6F, 0.6F, 0.6F),
                            style.track_width_m);
  for (const auto& segment : map.segments()) {
    track.points.push_back(point(map.station(segment.a).position_m, 0.0));
    track.points.push_back(point(map.station(segment.b).position_m, 0.0));
  }
  addIfAny(array, std::move(track));

  std::array<Marker, 3> stations{
      makeMarker(frame_id, stamp, kStationsNamespace, 0, Marker::SPHERE_LIST, color(0.1F, 0.3F, 0.9F),
                 style.station_size_m * 1.5),
      makeMarker(frame_id, stamp, kStationsNamespace, 1, Marker::SPHERE_LIST, color(0.1F, 0.7F, 0.2F),
                 style.station_size_m * 1.5),
      makeMarker(frame_id, stamp, kStationsNamespace, 2, Marker::SPHERE_LIST, color(0.4F, 0.4F, 0.4F),
                 style.station_size_m * 0.5)};
  for (const auto& station : map.stations()) {
    const std::size_t k = station.kind == StationKind::MaterialStation ? 0 : station.kind == StationKind::Workstation ? 1 : 2;
    stations[k].points.push_back(point(station.position_m, 0.0));
  }
  for (auto& marker : stations) addIfAny(array, std::move(marker));

  Marker closed_segments = makeMarker(frame_id, stamp, kClosedNamespace, 0, Marker::LINE_LIST,
                                      color(0.9F, 0.0F, 0.0F), style.track_width_m * 3.0);
  Marker closed_stations = makeMarker(frame_id, stamp, kClosedNamespace, 1, Marker::SPHERE_LIST,
                                      color(0.9F, 0.0F, 0.0F), style.station_size_m * 2.0);
  for (const auto& closure : closures) {
    if (closure.resource == rail_planner::timing::Closure::Resource::Segment) {
      if (closure.index >= map.segmentCount()) {
        return conversionError("markers: closed segment index ", closure.index, " is outside the track");
      }
      const auto& segment = map.segment(closure.index);
      closed_segments.points.push_back(point(map.station(segment.a).position_m, 0.05));
      closed_segments.points.push_back(point(map.station(segment.b).position_m, 0.05));
    } else {
      if (closure.index >= map.stationCount()) {
        return conversionError("markers: closed station index ", closure.index, " is outside the track");
      }
      closed_stations.points.push_back(point(map.station(closure.index).position_m, 0.05));
    }
  }
  addIfAny(array, std::move(closed_segments));
  addIfAny(array, std::move(closed_stations));

  std::set<RobotId> drawn_paths;
  for (const auto& itinerary : paths) {
    if (!drawn_paths.insert(itinerary.robot).second) {
      return conversionError("markers: two paths of robot ", itinerary.robot);
    }
    Marker path = makeMarker(frame_id, stamp, kPathNamespacePrefix + std::to_string(itinerary.robot), 0,
                             Marker::LINE_STRIP, robotColor(itinerary.robot), style.path_width_m);
    path.color.a = 0.8F;
    auto last = rail_planner::common::kNoStation;
    for (const auto& visit : itinerary.visits) {
      if (visit.station >= map.stationCount()) {
        return conversionError("markers: robot ", itinerary.robot, "'s path has station index ", visit.station,
                               ", outside the track");
      }
      if (visit.station == last) continue;  // a wait, not a move
      last = visit.station;
      path.points.push_back(point(map.station(visit.station).position_m, 0.1));
    }
    if (path.points.size() >= 2) array.markers.push_back(std::move(path));
  }

  std::set<RobotId> drawn_robots;
  for (const auto& robot : robots) {
    if (!drawn_robots.insert(robot.robot).second) return conversionError("markers: robot ", robot.robot, " twice");
    if (!robot.position_m.allFinite()) {
      return conversionError("markers: robot ", robot.robot, "'s position is not finite");
    }
    const std::string ns = kRobotNamespacePrefix + std::to_string(robot.robot);
    Marker body = makeMarker(frame_id, stamp, ns, 0, Marker::SPHERE, robotColor(robot.robot), style.robot_size_m);
    body.pose.position = point(robot.position_m, 0.2);
    array.markers.push_back(body);
    Marker label = makeMarker(frame_id, stamp, ns, 1, Marker::TEXT_VIEW_FACING, color(1.0F, 1.0F, 1.0F),
                              style.robot_size_m);
    label.pose.position = point(robot.position_m, 0.2 + style.robot_size_m);
    label.text = std::to_string(robot.robot);
    array.markers.push_back(label);
  }
  return array;
}

}  // namespace rail_planner_ros
