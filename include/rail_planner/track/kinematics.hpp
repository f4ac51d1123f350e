#pragma once

#include <string>
#include <vector>

namespace rail_planner::track {

/**
 * Robot and track kinematics of the time-window model (paper Section 2.1.3,
 * ERRATA 4-7). Field comments give the paper's symbol; YAML and JSON keys use
 * the symbols too (v_s, v_g, L_n, L_a, max_robots_per_segment, turn_angle_deg).
 */
struct Kinematics {
  double straight_speed_mps = 1.0;   ///< v_s: speed on straight track and straight passes
  double turn_speed_mps = 0.5;       ///< v_g: speed while turning through a station
  double station_zone_m = 0.5;       ///< L_n: length of a station zone, centred on the station
  double robot_length_m = 0.4;       ///< L_a: length of a robot
  int max_robots_per_segment = 4;    ///< Table 2 / rule 2: cap on robots on one segment
  double turn_angle_deg = 30.0;      ///< a pass is a turn when the heading changes by more (180: never)

  /// Robots that fit on a segment at once: min(max_robots_per_segment, floor(L / L_n)).
  /// @param length_m segment length
  /// @return at least 1 for any drivable segment (L >= L_a + L_n > L_n)
  int segmentCapacity(double length_m) const;

  /// Shortest drivable segment under the model: L_a + L_n (ERRATA 5).
  double minimumSegmentLength() const { return robot_length_m + station_zone_m; }

  /// Range problems, one message each ("v_s must be > 0, got -1"); empty when valid.
  std::vector<std::string> problems() const;
};

}  // namespace rail_planner::track
