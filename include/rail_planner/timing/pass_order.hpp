#pragma once

#include <cstddef>
#include <optional>
#include <vector>

#include "rail_planner/common/types.hpp"
#include "rail_planner/timing/itinerary.hpp"
#include "rail_planner/timing/window_model.hpp"
#include "rail_planner/track/track_map.hpp"

namespace rail_planner::timing {

/// Who held a station last before a visit, as indices into the itineraries
/// the order was computed from.
struct StationPredecessor {
  std::size_t itinerary = 0;  ///< index in the list of itineraries
  std::size_t visit = 0;      ///< index in that itinerary's visits
};

/**
 * The station pass order a timed fleet plan implies: for each visit, the
 * visit that holds the same station last before it (by t_in; ties by t_out,
 * then list order, then visit index, so the order is total and repeatable).
 *
 * This is the execution contract of issue 15 item 4: a robot enters a
 * station only once its predecessor there has left, so a late robot delays
 * only the robots behind it and never meets them. It is derived from the
 * windows alone, so it holds for any conflict-free plan, whichever solver
 * made it; on a plan with conflicts it is still defined (the earlier t_in
 * comes first) but then promises nothing.
 *
 * @param itineraries the fleet's itineraries (empty ones are allowed)
 * @return per itinerary, per visit, its predecessor (nullopt: nobody before)
 */
std::vector<std::vector<std::optional<StationPredecessor>>> stationPassOrder(
    const std::vector<Itinerary>& itineraries);

/// One traversal of a segment: itinerary `itinerary` drives from its visit
/// `visit` to the next.
struct SegmentTraversal {
  std::size_t itinerary = 0;
  std::size_t visit = 0;
};

/// The traversals of one segment, in entry order (the front leaving the zone
/// it comes from: t_out − L_a / v of that pass), both directions together.
struct SegmentPasses {
  common::SegmentIndex segment = common::kNoSegment;
  std::vector<SegmentTraversal> traversals;
};

/**
 * The segment pass order of timed itineraries: per segment driven, who
 * drives it in which order (the other half of the execution contract with
 * stationPassOrder(): in the same direction a robot enters after, and leaves
 * after, the one before it; against the direction only once it is off).
 * @param map the track
 * @param model the window terms (the body lags of the passes)
 * @param itineraries consecutive visits joined by segments
 * @param until only traversals into a visit entered by then (a horizon's end)
 * @param from only traversals from a visit whose rear leaves it from then on
 *        (the past left out)
 * @return the segments driven (ascending), each with its traversals
 * @throw std::invalid_argument when consecutive visits are not joined
 */
std::vector<SegmentPasses> segmentPassOrder(const track::TrackMap& map, const WindowModel& model,
                                            const std::vector<Itinerary>& itineraries,
                                            common::Time until = common::kInfiniteTime,
                                            common::Time from = -common::kInfiniteTime);

}  // namespace rail_planner::timing
