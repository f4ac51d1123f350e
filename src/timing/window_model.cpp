#include "rail_planner/timing/window_model.hpp"

#include <cmath>
#include <stdexcept>

namespace rail_planner::timing {

const char* toString(PassKind kind) {
  switch (kind) {
    case PassKind::Start: return "start";
    case PassKind::Straight: return "straight";
    case PassKind::Turn: return "turn";
    case PassKind::Goal: return "goal";
    case PassKind::Only: return "only";
  }
  return "straight";
}

WindowModel::WindowModel(const track::Kinematics& kinematics) : kinematics_(kinematics) {
  const auto problems = kinematics.problems();
  if (!problems.empty()) {
    throw std::invalid_argument("[WindowModel] invalid kinematics: " + problems.front());
  }
  const double la = kinematics.robot_length_m;
  const double ln = kinematics.station_zone_m;
  const double vs = kinematics.straight_speed_mps;
  const double vg = kinematics.turn_speed_mps;
  start_exit_ = (la + ln) / (2.0 * vs);
  straight_pass_ = (la + ln) / vs;
  turn_pass_ = (la + 0.5 * M_PI * ln) / vg;
  goal_entry_ = (la + ln) / (2.0 * vs);
}

common::Duration WindowModel::segmentGap(double length_m) const {
  return (length_m - kinematics_.robot_length_m - kinematics_.station_zone_m) /
         kinematics_.straight_speed_mps;
}

common::Duration WindowModel::passDuration(PassKind kind) const {
  switch (kind) {
    case PassKind::Start: return start_exit_;
    case PassKind::Straight: return straight_pass_;
    case PassKind::Turn: return turn_pass_;
    case PassKind::Goal: return goal_entry_;
    case PassKind::Only: return 0.0;
  }
  return straight_pass_;
}

common::Duration WindowModel::exitFromCentre(PassKind kind) const {
  switch (kind) {
    case PassKind::Start: return start_exit_;
    case PassKind::Straight:
    case PassKind::Turn: return 0.5 * passDuration(kind);
    case PassKind::Goal:
    case PassKind::Only: return 0.0;
  }
  return 0.0;
}

common::Duration WindowModel::bodyLag(PassKind kind) const {
  const double speed =
      kind == PassKind::Turn ? kinematics_.turn_speed_mps : kinematics_.straight_speed_mps;
  return kinematics_.robot_length_m / speed;
}

}  // namespace rail_planner::timing
