#pragma once

#include <string>
#include <vector>

#include "rail_planner/common/types.hpp"
#include "rail_planner/timing/conflict.hpp"
#include "rail_planner/timing/itinerary.hpp"
#include "rail_planner/track/kinematics.hpp"
#include "rail_planner/track/track_map.hpp"

namespace rail_planner::io {

/// A labelled moment on one robot's curve (a fault, a cleared fault, a delay).
struct SpaceTimeMarker {
  std::size_t itinerary = 0;  ///< index into the itineraries drawn
  common::Time time = 0.0;
  std::string label;
};

/// What to draw and how.
struct SpaceTimeOptions {
  double width_px = 960.0;
  double height_px = 560.0;
  std::string title;
  /// Legend text per itinerary (empty: "robot <id>").
  std::vector<std::string> labels;
  /// Colour per itinerary (empty or "": seriesColour of its index).
  std::vector<std::string> colours;
  /// The right end of the time axis; <= 0 picks it from the arrivals.
  common::Time t_max = 0.0;
  std::vector<SpaceTimeMarker> markers;
};

/**
 * The paper's Figure 9c/d: for every robot the position of its centre along
 * its own route (cumulative distance, m) against time (s). A robot is centred
 * at a station half way through its pass; waiting shows as a flat part, a
 * parked robot as a flat line to the right edge. Conflicts are red boxes at
 * their time span and place on each robot's curve involved (a station: its
 * position; a segment: the stretch between its two stations), with the kind.
 *
 * @param map the track
 * @param kinematics window terms (pass lengths)
 * @param itineraries the robots to draw
 * @param conflicts conflicts among them, with Conflict::itineraries indexing
 *        into `itineraries` (as ConflictDetector::detect() gives them)
 * @param options size, title, labels, colours, markers
 * @return the SVG text
 * @throw std::invalid_argument when consecutive visits are not joined
 */
std::string renderSpaceTimeSvg(const track::TrackMap& map, const track::Kinematics& kinematics,
                               const std::vector<timing::Itinerary>& itineraries,
                               const std::vector<timing::Conflict>& conflicts,
                               const SpaceTimeOptions& options);

}  // namespace rail_planner::io
