#pragma once

#include <atomic>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "rail_planner/common/types.hpp"
#include "rail_planner/coordination/conflict_detector.hpp"
#include "rail_planner/coordination/coordinator_options.hpp"
#include "rail_planner/coordination/delay_waiting.hpp"
#include "rail_planner/coordination/types.hpp"
#include "rail_planner/planning/request.hpp"
#include "rail_planner/reservation/reservation_table.hpp"
#include "rail_planner/timing/closure.hpp"
#include "rail_planner/timing/conflict.hpp"
#include "rail_planner/timing/itinerary.hpp"
#include "rail_planner/track/kinematics.hpp"
#include "rail_planner/track/track_map.hpp"

namespace rail_planner::planning {
class TimeWindowPlanner;
}
namespace rail_planner::routing {
class ClassicDijkstra;
class NodeOccupancy;
}

namespace rail_planner::coordination {

/**
 * The paper's conflict coordination (Section 2.1.4, ERRATA 10-12) as a stateful
 * fleet coordinator with incremental events.
 *
 * coordinate(): every robot gets its classic Dijkstra route (fastest, Table 1
 * times), planned without regard to the others; the ConflictDetector lists the
 * conflicts ("before"). Then robots are taken in priority order (priority, then
 * id). Robot r keeps its route when it has no conflict with the robots before
 * it; otherwise it is the lower-priority party of every conflict it has with
 * them and computes (a) delay waiting: the same route with the least station
 * waits that make it conflict-free (scheduleFixedRoute), and (b) replanning:
 * planning::TimeWindowPlanner from where it is, both against a reservation
 * table holding the robots before it; it takes the earlier arrival (ties: the
 * shorter distance, then delay waiting, which keeps the route). The higher
 * robot never changes. Every robot stands at its start from the plan's start
 * (the earliest release of the fleet; a robot released later is there all
 * along and leaves no sooner than t_0 after its release; that standing is
 * no waiting), so its itinerary's first visit begins then and the table also
 * holds the start windows [plan start, release + t_0] of the robots not yet
 * planned: a higher robot cannot drive through a robot that is standing
 * there (such a higher robot resolves that conflict itself).
 *
 * Termination: the robots are processed in a fixed order and each plan is
 * conflict-free against all robots before it, which never change again; so
 * after robot k the first k robots are conflict-free among themselves, and the
 * fleet is conflict-free after n steps. The fallback can send a robot back
 * once: when a robot r has no feasible plan at all (e.g. a higher robot passes
 * its start before r can leave it), r stands where it is (an open-ended hold:
 * it is planned before the robots that block it) and every robot already
 * planned that conflicts with the hold is re-coordinated around it; a robot is
 * held at most once per call, so there are at most n holds, each re-queueing at
 * most n robots: at most n(n+1) re-coordinations, each a finite search. At the
 * end every held robot is tried once more against the whole fleet; if it still
 * has no plan it stays Held (reported, never a plan with conflicts).
 *
 * Events (robotLate, robotFault, faultCleared, addRequest, removeRobot) work
 * from "now": what each robot has done by then, and the station it is in (or
 * driving into, once its front has left the zone before), is fixed. The
 * event's robot gets a tentative plan; the robots whose plans conflict with
 * what is fixed (its stopped body, its closures, its delayed window) must
 * change whatever their priority; for the rest of its tentative plan the
 * priority rule decides: if it conflicts with a higher robot, the event's robot
 * re-coordinates, otherwise the lower robots in conflict with it do. The
 * affected robots re-coordinate in priority order, each against everything
 * else in the table (the unaffected robots' plans, the affected ones already
 * re-planned, the fixed parts of the others), so no new conflict arises and no
 * other robot is touched: unaffected itineraries stay bit for bit. When no plan
 * fits around everyone, the robot plans against the robots above it only (the
 * rule proper) and the lower robots in its way are queued after it; the queue
 * is processed in rank order, so each robot is taken once per wave.
 *
 * What cannot change is never planned through: a robot whose fixed part meets
 * a fault's closure stops there too (Stranded, resumes with the fault); one
 * whose fixed part meets another robot's (it is already driving into the
 * station a late robot now holds longer) brakes: with its rear still in a zone
 * it waits there, on open track it stops, the segment closed behind it, and
 * drives into the next station as soon as that is free (its itinerary is then
 * split in two pieces, see itineraries()). A robot that must stand but would
 * trap one of those goes to the nearest station where it can stand instead.
 * Termination as above: each affected robot once per wave, a new wave only
 * after a hold; at most three holds that queue others per robot per event (a
 * further hold is reserved as it is and reported in
 * EventResult::conflicts_after, never hidden).
 *
 * Rolling horizon (CoordinatorOptions::horizon_s finite): all of the above
 * holds for the plans cut at horizonEnd(), i.e. each plan's visits entered by
 * then, a held robot's stand lasting until then (it is tried again at the next
 * roll, so others may plan past it beyond the window). coordinate() resolves
 * the first window (the earliest release + horizon_s); advanceHorizon(now)
 * moves it on and resolves what comes into it by the same rule, in rank order:
 * a robot that can no longer change keeps its plan, then a held robot, then
 * the higher rank. Events do not move the window. Call advanceHorizon() more
 * often than every horizon_s minus the notice a robot needs (every
 * horizon_s / 2 is what the tests and the benchmark do): a roll that comes
 * after the window has run out cannot change what lies in between, and
 * reports it in EventResult::conflicts_after. One conflict the window cannot
 * rule out: a robot that loses its plan at a roll (a conflict further on came
 * into the window and nothing fits) stands where it is, while another robot
 * is already driving in behind it on the strength of the earlier window; on a
 * single lane neither can give way. Such a stand is reported in
 * conflicts_after, never hidden (on fab_small: 1 of 819 rolls and events).
 *
 * The config-space fallback (issue 15; CoordinatorOptions::joint_fallback,
 * on by default): after every call, the robots still held are planned
 * jointly by the config-space solver (LaCAM, then timed by the step plan's
 * pass order), together with the robots standing on their way (parked at
 * their goals, or held). What stands for good outside that set (faulted and
 * stranded robots, closed track, robots standing elsewhere) is a fixed
 * obstacle; every other robot keeps its reservations: the joint plan is
 * checked against the table, and whoever it meets joins the set, which is
 * solved again (at most joint_max_searches times; then everyone keeps what
 * they had). So a joint plan is taken only when it is conflict-free against
 * everyone, and the robots outside the set stay bit for bit. A standing
 * knot (held robots each waiting on the next, round a cycle) is untied this
 * way; EventResult::fallback and CoordinationReport::fallback count them.
 *
 * Copying a Coordinator snapshots its state (the planner is shared).
 */
class Coordinator {
 public:
  /**
   * @param map the track (referenced; must outlive the coordinator)
   * @param kinematics the Table 1 parameters
   * @param options planner limits
   * @throw std::invalid_argument on invalid kinematics, a segment shorter than L_a + L_n,
   *        or a horizon_s that is not > 0
   */
  Coordinator(const track::TrackMap& map, const track::Kinematics& kinematics,
              CoordinatorOptions options = {});
  ~Coordinator();
  Coordinator(const Coordinator&);
  Coordinator& operator=(const Coordinator&);
  Coordinator(Coordinator&&) noexcept;
  Coordinator& operator=(Coordinator&&) noexcept;

  /**
   * Plans a fleet from scratch (see the class comment). Replaces any state;
   * checks every request before, so a rejected call keeps the previous one.
   * @param requests one per robot; robot ids unique, starts distinct
   * @return before/after itineraries, conflicts and the decisions
   * @throw std::invalid_argument on duplicate ids or starts, a priority < 1,
   *        a non-finite release
   * @throw std::out_of_range on a station index outside the map
   */
  CoordinationReport coordinate(const std::vector<Request>& requests);

  /**
   * Takes a fleet's plan as it is (e.g. a session seeded from a plan file)
   * instead of coordinating one: every itinerary becomes its robot's plan
   * bit for bit and is reserved (with a horizon: the window now + horizon_s),
   * the plans' routes weight the planner's occupancy as coordinate()'s
   * classic routes do, and the fleet is taken as of `now` (events may not be
   * earlier). Replaces any state, like coordinate(). Checks everything
   * before changing anything.
   * @param robots one per robot; ids unique
   * @param now the time the plan is taken at (finite)
   * @throw std::invalid_argument on duplicate ids, a priority < 1, a
   *        non-finite now or release, an empty itinerary, one that does not
   *        start at request.start, a status other than Planned / Held /
   *        NoRoute, a plan that does not end open-ended (for Planned: at
   *        request.goal), or plans that conflict with each other
   * @throw std::out_of_range on a station index outside the map
   */
  void adopt(const std::vector<AdoptedRobot>& robots, common::Time now);

  /**
   * A robot reports that it will leave a station later than planned.
   *
   * Two candidates (issue 15 item 4; CoordinatorOptions::follow_pass_order_on_late):
   * the rule (its plan shifted by the delay; the robots it then meets wait
   * or replan, as in the class comment) and following the pass order (the
   * delay carried along the order the plans' windows imply,
   * timing::retimeAlongPassOrder(): the robots behind it wait longer, same
   * routes, nobody replans; with a horizon only the window is ordered and
   * reserved). The smaller sum of arrivals over the robots either changes
   * is taken, a tie follows the order; EventResult::late says which and why,
   * lateTotals() counts them.
   * @param robot the late robot
   * @param where a station of its remaining route: it keeps its plan up to
   *        there and leaves it `delay` later
   * @param delay how much later, > 0
   * @param now when it is known; default: when the robot comes into `where`
   * @return the changes
   * @throw std::invalid_argument when the robot is unknown or not Planned,
   *        `where` is not on its remaining route, delay <= 0, or now is
   *        earlier than a previous event
   */
  EventResult robotLate(common::RobotId robot, common::StationIndex where, common::Duration delay,
                        std::optional<common::Time> now = std::nullopt);

  /**
   * A robot breaks down where it is at `now`: priority 0, the station zone or
   * segment it is on closed (timing::Closure with cause = robot) until
   * faultCleared(); every robot whose plan crosses it is re-coordinated.
   *
   * With `where` (the robot's own report) it is stopped there, whatever its
   * plan says. In a station zone: that zone is closed too. On a segment: the
   * segment is closed (from when the robots ahead of it in its direction
   * have driven off it), and so is the zone of either end station its body
   * still reaches into; its plan ends with the last visit it has begun
   * (never open-ended); after faultCleared() it drives on into `toward` once
   * that zone is free (the segment closed until its rear is in that zone,
   * the zone behind it until its rear has left it) and is planned from
   * there.
   * @throw std::invalid_argument on an unknown or already faulted robot, a
   *        time going back, a place that is both or neither a station and a
   *        segment, a `toward` that is not an end of the segment, an offset
   *        that is not finite or outside [0, length]
   * @throw std::out_of_range on a station or segment outside the map
   */
  EventResult robotFault(common::RobotId robot, common::Time now,
                         const std::optional<StopPlace>& where = std::nullopt);

  /**
   * The fault is cleared: its closures are lifted, it gets its priority back
   * and is re-coordinated from where it stopped (robots stranded behind it too).
   * @throw std::invalid_argument when the robot is not faulted, or a time going back
   */
  EventResult faultCleared(common::RobotId robot, common::Time now);

  /**
   * A new request: a new robot appears at its start at max(now, release), or a
   * robot parked at its goal sets off again (its itinerary is continued).
   * Checks everything before changing anything: a rejected request leaves the
   * coordinator as it was (its clock too).
   * @throw std::invalid_argument when the robot is underway or the start is not
   *        where it stands, or the start is taken, or no track joins start and
   *        goal, a priority < 1, a non-finite release or now, or a time going back
   * @throw std::out_of_range on a start or goal outside the map
   */
  EventResult addRequest(const Request& request, common::Time now);

  /**
   * Moves the planning window on to now + horizon_s (CoordinatorOptions) and
   * resolves the conflicts that come into it: the yielding robot of each (the
   * lower rank; anyone yields to a faulted, stranded or held robot and to
   * closed track) re-coordinates as after an event; the others keep their
   * itineraries bit for bit. Held robots are tried again. Events do not move
   * the window. Without a horizon it only records the time.
   * @throw std::invalid_argument when now is not finite or before a previous event
   */
  EventResult advanceHorizon(common::Time now);

  /**
   * A robot leaves the fleet (taken off the track): its reservations go; no
   * other robot has to change. Held robots are tried again.
   * @throw std::invalid_argument on an unknown robot, or a time going back
   */
  EventResult removeRobot(common::RobotId robot, common::Time now);

  // ------------------------------------------------------------------ state --

  /// Every robot's itinerary, by robot id; a robot resumed after a fault on a
  /// segment contributes its earlier pieces too (a validator treats each piece
  /// as its own itinerary).
  std::vector<timing::Itinerary> itineraries() const;
  /// The current itinerary of a robot. @throw std::invalid_argument when unknown
  const timing::Itinerary& itinerary(common::RobotId robot) const;
  /// The closures in force (faults).
  const std::vector<timing::Closure>& closures() const;
  /// @throw std::invalid_argument when unknown
  RobotStatus status(common::RobotId robot) const;
  /// The robot's priority now (0 while faulted). @throw std::invalid_argument when unknown
  int priority(common::RobotId robot) const;
  /// How the robot's current plan came about. @throw std::invalid_argument when unknown
  Strategy strategy(common::RobotId robot) const;
  /// The request a robot is serving. @throw std::invalid_argument when unknown
  const Request& request(common::RobotId robot) const;
  /// The robot ids, ascending.
  std::vector<common::RobotId> robots() const;
  /// The reservations (all robots' plans and the closures).
  const reservation::ReservationTable& table() const;
  /// The time of the last event (−inf before any).
  common::Time now() const;
  /// Up to when the plans are conflict-free: +inf without a horizon, else the
  /// last advanceHorizon() time (coordinate(): the earliest release) + horizon_s.
  common::Time horizonEnd() const;
  /// The config-space fallback's figures (joint searches, robots planned,
  /// knots found and untied), summed over every call since construction.
  const FallbackFigures& fallbackTotals() const;
  /// robotLate()'s choices (follow the pass order or the rule), summed over
  /// every late event since construction.
  const LateFigures& lateTotals() const;

  const track::TrackMap& map() const;
  const track::Kinematics& kinematics() const;

 private:
  struct State;
  std::unique_ptr<State> state_;
};

}  // namespace rail_planner::coordination
