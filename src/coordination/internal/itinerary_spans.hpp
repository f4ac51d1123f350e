#pragma once

// The station windows and segment occupancies an itinerary implies (ERRATA 6),
// with the pass kind of every visit: what the detector, the scheduler and the
// space-time drawing read.
#include <cstddef>
#include <vector>

#include "rail_planner/common/types.hpp"
#include "rail_planner/timing/itinerary.hpp"
#include "rail_planner/timing/window_model.hpp"
#include "rail_planner/track/track_map.hpp"

namespace rail_planner::coordination::internal {

/// The margin by which a window must exceed its pass to count as waiting
/// (the validator's kinematic tolerance).
inline constexpr common::Duration kHoldingMargin = 1e-6;

struct WindowSpan {
  common::StationIndex station = common::kNoStation;
  common::Time t_in = 0.0;
  common::Time t_out = 0.0;
  std::size_t visit = 0;
  timing::PassKind pass = timing::PassKind::Straight;
  bool holding = false;  ///< parked (open-ended) or waiting (longer than its pass)
};

struct PassageSpan {
  common::SegmentIndex segment = common::kNoSegment;
  common::StationIndex from = common::kNoStation;
  common::StationIndex to = common::kNoStation;
  common::Time enter = 0.0;  ///< t_out(from) − L_a / v(pass at from)
  common::Time exit = 0.0;   ///< t_in(to) + L_a / v(pass at to)
  std::size_t visit = 0;     ///< the visit it is driven from
};

struct ItinerarySpans {
  std::vector<WindowSpan> windows;
  std::vector<PassageSpan> passages;
};

/// The pass kinds of an itinerary's visits (Start, Goal, Only, Straight/Turn by heading).
std::vector<timing::PassKind> passKinds(const track::TrackMap& map,
                                        const timing::WindowModel& model,
                                        const std::vector<common::StationIndex>& route);

/// @throw std::out_of_range on a station outside the map
/// @throw std::invalid_argument when consecutive visits are not joined
ItinerarySpans deriveSpans(const track::TrackMap& map, const timing::WindowModel& model,
                           const timing::Itinerary& itinerary);

}  // namespace rail_planner::coordination::internal
