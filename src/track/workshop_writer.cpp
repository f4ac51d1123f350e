#include "rail_planner/track/workshop_writer.hpp"

#include <sstream>
#include <string>

namespace rail_planner::track {

namespace {

/// A double as YAML reads it back exactly.
std::string number(double value) {
  std::ostringstream out;
  out.precision(17);
  out << value;
  return out.str();
}

/// A name as a double-quoted YAML scalar.
std::string quoted(const std::string& text) {
  std::string out = "\"";
  for (const char c : text) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + '"';
}

}  // namespace

std::string workshopYaml(const WorkshopConfig& config, const std::string& comment) {
  std::ostringstream out;
  if (!comment.empty()) {
    std::istringstream lines(comment);
    for (std::string line; std::getline(lines, line);) out << (line.empty() ? "#" : "# " + line) << '\n';
  }
  const Kinematics& k = config.kinematics;
  out << "name: " << quoted(config.name) << '\n';
  out << "kinematics: {v_s: " << number(k.straight_speed_mps) << ", v_g: " << number(k.turn_speed_mps)
      << ", L_n: " << number(k.station_zone_m) << ", L_a: " << number(k.robot_length_m)
      << ", max_robots_per_segment: " << k.max_robots_per_segment
      << ", turn_angle_deg: " << number(k.turn_angle_deg) << "}\n";
  out << "track:\n  stations:\n";
  for (const Station& s : config.track.stations()) {
    out << "    - {id: " << s.id << ", kind: " << toString(s.kind) << ", x: " << number(s.position_m.x())
        << ", y: " << number(s.position_m.y());
    if (!s.name.empty()) out << ", name: " << quoted(s.name);
    out << "}\n";
  }
  out << "  segments:\n";
  for (const Segment& s : config.track.segments()) {
    out << "    - {from: " << config.track.station(s.a).id << ", to: " << config.track.station(s.b).id
        << ", length_m: " << number(s.length_m);
    if (s.direction == SegmentDirection::Forward) out << ", direction: forward";
    out << "}\n";
  }
  if (!config.fleet.empty()) {
    out << "fleet:\n";
    for (const RobotSpec& r : config.fleet) {
      out << "  - {id: " << r.id << ", home: " << r.home << ", priority: " << r.priority;
      if (r.payload_kg != 0.0) out << ", payload_kg: " << number(r.payload_kg);
      if (!r.name.empty()) out << ", name: " << quoted(r.name);
      out << "}\n";
    }
  }
  return out.str();
}

}  // namespace rail_planner::track
