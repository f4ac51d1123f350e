#include "rail_planner/track/kinematics.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace rail_planner::track {
namespace {

void requirePositive(std::vector<std::string>& out, const char* key, double value) {
  if (!std::isfinite(value) || value <= 0.0) {
    std::ostringstream message;
    message << key << " must be a finite number > 0, got " << value;
    out.push_back(message.str());
  }
}

}  // namespace

int Kinematics::segmentCapacity(double length_m) const {
  const double fit = std::floor(length_m / station_zone_m);
  const int by_length = fit >= 1.0 ? static_cast<int>(std::min(fit, 1e6)) : 1;
  return std::max(1, std::min(max_robots_per_segment, by_length));
}

std::vector<std::string> Kinematics::problems() const {
  std::vector<std::string> out;
  requirePositive(out, "v_s", straight_speed_mps);
  requirePositive(out, "v_g", turn_speed_mps);
  requirePositive(out, "L_n", station_zone_m);
  if (!std::isfinite(robot_length_m) || robot_length_m < 0.0) {
    std::ostringstream message;
    message << "L_a must be a finite number >= 0, got " << robot_length_m;
    out.push_back(message.str());
  }
  if (max_robots_per_segment < 1) {
    out.push_back("max_robots_per_segment must be >= 1, got " +
                  std::to_string(max_robots_per_segment));
  }
  if (!std::isfinite(turn_angle_deg) || turn_angle_deg < 0.0 || turn_angle_deg > 180.0) {
    std::ostringstream message;
    message << "turn_angle_deg must be in [0, 180] (180: no pass is a turn), got " << turn_angle_deg;
    out.push_back(message.str());
  }
  return out;
}

}  // namespace rail_planner::track
