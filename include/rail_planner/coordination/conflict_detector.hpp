#pragma once

#include <vector>

#include "rail_planner/common/types.hpp"
#include "rail_planner/reservation/reservation_table.hpp"
#include "rail_planner/timing/closure.hpp"
#include "rail_planner/timing/conflict.hpp"
#include "rail_planner/timing/itinerary.hpp"
#include "rail_planner/timing/window_model.hpp"
#include "rail_planner/track/kinematics.hpp"
#include "rail_planner/track/track_map.hpp"

namespace rail_planner::coordination {

// The conflict vocabulary lives in timing/ (below io/ and validation/); the
// coordinator speaks it as its own.
using timing::Conflict;
using timing::ConflictKind;
using timing::kNoVisit;

/**
 * Finds and classifies the conflicts between timed routes.
 *
 * Its own implementation (coordination/ sits above validation/ in DESIGN.md's
 * module order, and the validator is meant to stay the independent second pair
 * of eyes), with the validator's definitions so that "no conflict here" and
 * "validation::validate() is ok" agree on every plan whose single itineraries
 * are drivable:
 *  - station windows overlap when max(t_in) < min(t_out) − tolerance (windows
 *    may touch; a zero-length window overlaps nothing); the conflict is
 *    Occupying when one of the two windows holds the zone (parked: open-ended;
 *    waiting: longer than its pass by more than 1e-6 s), Node otherwise;
 *  - opposite occupancies of a segment conflict when they meet, closed
 *    intervals: max(enter) <= min(exit) + tolerance;
 *  - same direction: FIFO (no one entering later by more than the tolerance
 *    leaves earlier by more than it) and capacity
 *    min(max_robots_per_segment, floor(L/L_n)) with positive overlap;
 *  - closures: a window or occupancy whose interior meets [from, until) of a
 *    closed station or segment; the closure's cause is exempt.
 * Segment occupancies follow ERRATA 6: [t_out(from) − L_a/v, t_in(to) + L_a/v].
 *
 * Unlike the validator it reports every conflicting pair (not one per entering
 * robot), so a conflict list is the input a coordinator resolves pair by pair.
 */
class ConflictDetector {
 public:
  /// @param map the track (referenced; must outlive the detector)
  /// @param kinematics the kinematics the itineraries were timed with
  /// @param tolerance the overlap tolerance (the validator's default)
  /// @throw std::invalid_argument when kinematics.problems() is not empty or tolerance < 0
  ConflictDetector(const track::TrackMap& map, const track::Kinematics& kinematics,
                   common::Duration tolerance = common::kTimeEpsilon);

  /**
   * Every conflict among itineraries planned without regard to each other
   * (and with the closures), sorted by t_begin, then kind, then robots.
   * Two itineraries are different robots even when they carry the same id; the
   * visits of one itinerary never conflict with each other. Empty itineraries
   * are skipped. Cost: O(N log N + K) in the visits N and conflicts K.
   * @param itineraries one per robot
   * @param closures closed track in force
   * @return all conflicts; empty when the set is conflict-free
   * @throw std::out_of_range on a station or closure index outside the map
   * @throw std::invalid_argument when two consecutive visits are not joined
   */
  std::vector<Conflict> detect(const std::vector<timing::Itinerary>& itineraries,
                               const std::vector<timing::Closure>& closures = {}) const;

  /**
   * The conflicts of one itinerary with what a reservation table holds: its
   * visits, standing holds, passages and closures (holds of the itinerary's own
   * robot are ignored). Logarithmic per resource of the itinerary in that
   * resource's reservations, plus the conflicts found; the fleet is not scanned.
   * robots[0] is always the itinerary's robot (visits[0] its visit index; for
   * a segment, from → to is its direction), then the other parties; the kind
   * is classified as by detect(), the robot order of detect() is not kept.
   * Whether a reserved visit holds its zone is judged from the reservation alone
   * (open-ended, standing, or longer than any pass), since the table does not
   * keep pass kinds.
   * @param itinerary the timed route to check
   * @param table the reservations (for the same map)
   * @return the conflicts, sorted by t_begin
   * @throw std::out_of_range on a station index outside the map
   */
  std::vector<Conflict> conflictsWith(const timing::Itinerary& itinerary,
                                      const reservation::ReservationTable& table) const;

  const timing::WindowModel& windowModel() const { return model_; }

 private:
  const track::TrackMap* map_;
  timing::WindowModel model_;
  common::Duration tolerance_;
};

}  // namespace rail_planner::coordination
