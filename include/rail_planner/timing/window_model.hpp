#pragma once

#include "rail_planner/common/types.hpp"
#include "rail_planner/track/kinematics.hpp"

namespace rail_planner::timing {

/// How a robot passes a station on its route (Table 1, Figure 2).
enum class PassKind {
  Start,     ///< drives out of its initial station, Fig. 2a
  Straight,  ///< goes straight through, Fig. 2b
  Turn,      ///< turns through it, Fig. 2c
  Goal,      ///< pulls into its target station, Fig. 2d
  Only       ///< the route is this one station: start and goal at once
};

const char* toString(PassKind kind);

/**
 * The Table 1 time-window terms, as read in ERRATA 4-6.
 *
 * Geometry: a station zone is L_n long, centred on the station; a robot is
 * L_a long; a window runs from the robot's front entering the zone to its
 * rear leaving it. Between zones the robot drives at v_s.
 */
class WindowModel {
 public:
  /// @param kinematics must have no problems()
  /// @throw std::invalid_argument when kinematics.problems() is not empty
  explicit WindowModel(const track::Kinematics& kinematics);

  const track::Kinematics& kinematics() const { return kinematics_; }

  /// t_0 = (L_a + L_n) / (2 v_s): centred at the start until the rear leaves the zone.
  common::Duration startExit() const { return start_exit_; }
  /// t_s = (L_a + L_n) / v_s: a straight pass.
  common::Duration straightPass() const { return straight_pass_; }
  /// t_g = (L_a + (π/2) L_n) / v_g: a pass with a turn.
  common::Duration turnPass() const { return turn_pass_; }
  /// t_e = (L_a + L_n) / (2 v_s): front entering the goal zone until centred (ERRATA 4).
  common::Duration goalEntry() const { return goal_entry_; }
  /// t_jk = (L − L_a − L_n) / v_s: in neither zone on a segment of length L.
  common::Duration segmentGap(double length_m) const;

  /// The window length of a pass without waiting (Goal: t_e up to the arrival; Only: 0).
  common::Duration passDuration(PassKind kind) const;

  /// From standing centred in the zone until the rear is out: t_0 from a start,
  /// half the pass through it (a pass is symmetric about the station), 0 otherwise.
  common::Duration exitFromCentre(PassKind kind) const;

  /// L_a / v with the speed of the pass: the time between the front and the rear
  /// crossing a zone boundary (turn speed for a Turn pass, v_s otherwise).
  common::Duration bodyLag(PassKind kind) const;

 private:
  track::Kinematics kinematics_;
  common::Duration start_exit_;
  common::Duration straight_pass_;
  common::Duration turn_pass_;
  common::Duration goal_entry_;
};

}  // namespace rail_planner::timing
