#pragma once

#include <cstddef>
#include <optional>
#include <vector>

#include "rail_planner/timing/itinerary.hpp"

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

}  // namespace rail_planner::timing
