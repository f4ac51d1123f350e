#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "rail_planner/common/types.hpp"
#include "rail_planner/timing/itinerary.hpp"
#include "rail_planner/timing/window_model.hpp"
#include "rail_planner/track/track_map.hpp"

namespace rail_planner::timing {

/// A late robot for retimeAlongPassOrder(): it leaves one of its visits later.
struct LateVisit {
  std::size_t itinerary = 0;      ///< index in the plans
  std::size_t visit = 0;          ///< index in its visits (not its last: a parked robot is never late)
  common::Duration delay = 0.0;   ///< > 0: its rear leaves that zone this much later
};

/// What retimeAlongPassOrder() may not change and how far the order reaches.
struct RetimingLimits {
  /// Now: a departure whose front has left its zone by then is past (with
  /// 1 us of slack, as the coordinator's positions); pushing one makes the
  /// retiming infeasible (the robot would have to stop on open track). The
  /// late visit itself is exempt (the late robot reports it).
  common::Time now = -common::kInfiniteTime;
  /// The orders are those of the visits entered by then (a rolling horizon's
  /// end: what lies beyond is not promised, so it orders nothing; a visit
  /// beyond it only moves with its own robot). +inf: whole plans.
  common::Time order_until = common::kInfiniteTime;
  /// Per plan (empty: none): whether it may not change at all (a faulted or
  /// stranded robot). A plan whose windows are not the Table 1 windows of its
  /// route (a piece after a stop on a segment) is fixed as well.
  std::vector<bool> fixed;
};

/// The outcome of retimeAlongPassOrder().
struct OrderRetiming {
  bool feasible = false;
  std::string reason;                 ///< why not (when infeasible)
  std::vector<std::size_t> changed;   ///< the plans whose windows moved (the late one first), ascending after it
  std::vector<Itinerary> itineraries; ///< one per entry of `changed`: its retimed plan (metrics: see below)
  explicit operator bool() const { return feasible; }
};

/**
 * Delay-proof execution (issue 15 item 4) from any conflict-free timed plan:
 * the pass order the windows imply is kept and a late robot's delay is
 * carried along it, so that nobody replans.
 *
 * The order graph's nodes are the robots' departures (t_out of each visit but
 * the last); t_in of the next visit is that departure plus the segment's gap
 * (robots stop only in zones), the windows are those of
 * timing::computeRouteTiming() with the waits found. Its edges:
 *  - own route: each window at least its pass (t_s, t_g; the start's t_0);
 *  - stations (stationPassOrder()): a robot's front enters a zone no earlier
 *    than the rear of the visit before it there (by t_in) has left it;
 *  - segments (segmentPassOrder()): in the same direction entries and exits
 *    keep their order (FIFO) and the robot `capacity` places behind enters
 *    only once that one is off; against the direction, the next traversal
 *    enters only once the one before is off (strictly).
 * Every departure starts at its planned time (nobody becomes earlier); the
 * late one is `delay` later, and the pushes are carried along the edges
 * (an earliest-start, longest-path pass from the late departure only). So a
 * robot not behind the late one in some order keeps its plan bit for bit,
 * and one that planned to wait absorbs the delay in that wait as far as it
 * goes. A push reaching a past departure (RetimingLimits::now), a fixed
 * plan, or a robot standing at its first station since before (it cannot
 * come later) makes the retiming infeasible.
 *
 * The graph holds only the departures from the first visit not over by now
 * to the last visit in the order's window (and the late robot's up to the
 * late one): visits over by now head every order and can never move, so an
 * order that would need one of them to move is not seen here. The caller
 * checks the result against its reservations (as Coordinator::robotLate()
 * does). Beyond the window a changed plan keeps its planned waits and only
 * shifts.
 *
 * @param map the track
 * @param model the window terms
 * @param plans conflict-free itineraries (e.g. Coordinator's or a
 *        step plan's timing), consecutive visits joined
 * @param late the late visit and its delay
 * @param limits the past, the horizon, the fixed plans
 * @return the changed plans (visits before their first moved departure
 *         kept bit for bit; departure, arrival, distance and turns
 *         recomputed, travel_time and waiting moved by the arrival's
 *         change), or infeasible with why (also when what a changed plan
 *         keeps is not its route's Table 1 windows)
 * @throw std::invalid_argument when `late` names no visit with a departure,
 *        the delay is not finite and > 0, or limits.fixed has a wrong size
 */
OrderRetiming retimeAlongPassOrder(const track::TrackMap& map, const WindowModel& model,
                                   const std::vector<Itinerary>& plans, const LateVisit& late,
                                   const RetimingLimits& limits = {});

}  // namespace rail_planner::timing
