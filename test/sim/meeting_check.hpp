#pragma once

// The meeting check of delay-proof execution (issue 15 item 4): robots
// driven by sim::MotionModel along their plans, sampled every 50 ms; two
// robots meet when they are in one station zone or their bodies overlap on
// one segment. Shared by the step-plan and the retimed-plan tests.
#include <cmath>
#include <string>
#include <vector>

#include "rail_planner/sim/motion_model.hpp"
#include "rail_planner/track/kinematics.hpp"
#include "rail_planner/track/track_map.hpp"

namespace rail_planner::sim::test {

/// The first time two of the robots meet (one station zone, or bodies
/// overlapping on one segment), sampled every 50 ms up to `end`; "" if never.
inline std::string firstMeeting(const track::TrackMap& map, const track::Kinematics& kinematics,
                         std::vector<MotionModel>& models, common::Time end) {
  for (common::Time t = 0.0; t <= end; t += 0.05) {
    std::vector<MotionState> states;
    for (auto& m : models) {
      m.advanceTo(t);
      states.push_back(m.state());
    }
    for (std::size_t a = 0; a < states.size(); ++a) {
      for (std::size_t b = a + 1; b < states.size(); ++b) {
        const MotionState& x = states[a];
        const MotionState& y = states[b];
        const std::string who = "robots " + std::to_string(a + 1) + " and " + std::to_string(b + 1);
        if (x.station != common::kNoStation && x.station == y.station) {
          return who + " in one zone at " + std::to_string(t) + " s";
        }
        if (x.segment != common::kNoSegment && x.segment == y.segment) {
          const track::Segment& s = map.segment(x.segment);
          const double px = x.from == s.a ? x.offset_m : s.length_m - x.offset_m;
          const double py = y.from == s.a ? y.offset_m : s.length_m - y.offset_m;
          if (std::abs(px - py) < kinematics.robot_length_m - 1e-6) {
            return who + " overlap on a segment at " + std::to_string(t) + " s";
          }
        }
      }
    }
  }
  return "";
}

}  // namespace rail_planner::sim::test
