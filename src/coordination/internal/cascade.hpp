#pragma once

// The cascade after an event (and the first coordination): the robots that
// must change are queued and re-coordinated in rank order by the rule; one
// that cannot keep to its plan brakes, is stranded on closed track, or
// stands (a hold), and the robots that meet it are queued in turn. See
// coordinator.hpp for the algorithm and its termination argument, and
// docs/coordination_internals.md for how an event flows through the parts.
#include <map>
#include <optional>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "coordination/internal/fleet_state.hpp"
#include "rail_planner/coordination/coordinator_options.hpp"
#include "rail_planner/coordination/types.hpp"

namespace rail_planner::coordination::internal {

/// Why a queued robot is re-coordinated.
struct Work {
  std::string why;
  Conflict trigger;
  bool has_trigger = false;

  /// A reason without a conflict (e.g. closed track).
  static Work because(std::string why);
  /// A reason and the conflict that triggered it (Decision::trigger).
  static Work triggeredBy(std::string why, const Conflict& trigger);
};

/// One coordinate() or event call as it goes through the cascade: its time,
/// the queue, the holds of the current wave, and what it records. An event
/// records the robots' changes (result); the first coordination records the
/// decisions and strategies (for CoordinationReport) and no changes.
class EventContext {
 public:
  /// An event at `t`.
  static EventContext event(common::Time t) { return EventContext(t, false); }
  /// coordinate(): every robot from its start, nothing fixed yet.
  static EventContext initial() { return EventContext(-common::kInfiniteTime, true); }

  common::Time time() const { return t_; }
  bool isInitial() const { return initial_; }

  /// The robots to re-coordinate, in rank order.
  std::map<Rank, Work> queue;
  /// This wave (one processQueue()): how often each robot was made to stand,
  /// and who braked.
  std::map<common::RobotId, int> holds;
  std::set<common::RobotId> braked;

  bool queued(const Rank& rank) const { return queue.count(rank) != 0; }
  /// Queues a robot unless it already is (the first reason stays).
  void enqueue(const Rank& rank, Work work) { queue.emplace(rank, std::move(work)); }

  /// A robot's change (events only): one entry per robot, the event's own
  /// reason (delayed, added, resumed) kept in front.
  void record(const RobotChange& change);
  /// A decision taken (coordinate() only).
  void recordDecision(const Decision& decision);
  /// How a robot's plan came about (coordinate() only).
  void recordStrategy(common::RobotId robot, Strategy strategy);

  EventResult result;                               ///< an event's outcome
  std::vector<Decision> decisions;                  ///< coordinate(): in the order taken
  std::map<common::RobotId, Strategy> strategies;   ///< coordinate(): who got a new plan how

 private:
  EventContext(common::Time t, bool initial) : t_(t), initial_(initial) {}
  common::Time t_;
  bool initial_;
};

/// The cascade on a fleet (referenced; it changes the fleet's records and table).
class Cascade {
 public:
  explicit Cascade(FleetState& fleet) : f_(fleet) {}

  /// coordinate(): every robot's classic route ("before"), then the robots
  /// in rank order by the rule from their starts, then the held ones once
  /// more. The fleet's records are new (FleetState::robots), the table empty.
  void coordinateFleet(CoordinationReport& report);

  /// A robot breaks down where it is: stopped, its track closed, everyone
  /// meeting it re-coordinated (robotFault()).
  /// A fault where the plan has it at cx.time(), or at `where` (its own report).
  void fault(RobotRecord& x, EventContext& cx, const std::optional<StopPlace>& where = std::nullopt);

  /// Re-coordinates the queued robots in rank order against the table (see
  /// coordinator.hpp). The queued robots' full plans must not be in the
  /// table (their fixed parts are: FleetState::park()).
  void processQueue(EventContext& cx);

  /// Closes track and queues the robots that meet it: the closure enters the
  /// table; every robot whose reservations meet it (but the fixed ones and
  /// those queued already) is parked to what it can no longer change and
  /// queued with `why`.
  /// @return the robots queued
  std::vector<common::RobotId> closeTrackAndQueue(const timing::Closure& closure, const std::string& why,
                                                  EventContext& cx);

  /// The tentative plan of an event's robot meets the fleet: decides who
  /// yields and re-coordinates them (robotLate, addRequest).
  void applyTentative(RobotRecord& x, const timing::Itinerary& tentative, EventContext& cx,
                      const std::string& what_happened);

  /// A stopped robot (its fault cleared, or stranded behind one) carries on
  /// (see the .cpp).
  void resume(RobotRecord& r, EventContext& cx, const std::string& reason, bool own);

  /// Retries every held robot once, against the whole fleet; then the robots
  /// stopped on a segment before a station held for good, once it is free.
  void retryHeld(EventContext& cx);
  /// The robots stopped on a segment before a station held for good carry
  /// on once it is free. @return how many did
  std::size_t resumeStuck(EventContext& cx);
  /// A robot stopped on a segment before a station where another robot
  /// stands for good (parked at its goal): that one steps aside to the
  /// nearest station where it can stand (Held, planned back by the
  /// config-space fallback). @return how many stepped aside
  std::size_t clearWayForStuck(EventContext& cx);

  /// The config-space fallback (issue 15; knots, issue 14): the robots still
  /// held are planned jointly with the robots standing in their way by the
  /// config-space solver, the set grown by whoever the joint plan meets; the
  /// rest keep their plans bit for bit. Called at the end of retryHeld() and
  /// of coordinateFleet(); its figures go to cx.result.fallback.
  void jointFallback(EventContext& cx);

  /// Moves the window on and resolves what comes into it (advanceHorizon()).
  void rollWindow(EventContext& cx);

  /// conflicts_after: the changed robots against the table (cheap), or the
  /// whole fleet when CoordinatorOptions::verify_whole_fleet.
  void finish(EventContext& cx);

  /// The coordination rule for one robot against everything in the table
  /// (which must not hold the robot), or against `against`.
  RuleOutcome decide(const RobotRecord& r, const Anchor& anchor, const std::vector<common::StationIndex>& route,
                     const timing::Itinerary& initial, const Conflict& trigger, std::string why,
                     bool may_replan = true, const reservation::ReservationTable* against = nullptr);

 private:
  /// The robot whose fixed part meets closed track: the closure's cause
  /// (-1: none) when that is a fault (a faulted or stranded robot, or no
  /// robot); nullopt when no closure of a fault is met.
  std::optional<common::RobotId> faultClosureMet(const std::vector<Conflict>& hits) const;
  /// Parks a robot (FleetState::park()) and queues it.
  void queueParked(const RobotRecord& o, Work work, EventContext& cx);
  /// Parks every queued robot but `except`.
  void parkQueued(EventContext& cx, std::optional<common::RobotId> except = std::nullopt);
  void adopt(RobotRecord& r, const RuleOutcome& outcome, bool was_held, common::Time arrival_before,
             const std::string& why, EventContext& cx);
  void recordChange(EventContext& cx, const RobotRecord& r, RobotChange::What what, const std::string& why,
                    const Decision& decision, common::Time arrival_before) const;
  std::optional<RuleOutcome> decideAgainstHigher(const RobotRecord& r, const Anchor& anchor,
                                                 const std::vector<common::StationIndex>& route,
                                                 const Work& work, const std::string& why, EventContext& cx);
  void holdRobot(RobotRecord& r, const Anchor& anchor, const std::string& why, const Decision& decision,
                 common::Time arrival_before, EventContext& cx);
  std::optional<timing::Itinerary> evade(const RobotRecord& r, const Anchor& anchor, bool spurs_only);
  void stuckOnSegment(RobotRecord& r, const timing::Itinerary& piece, common::SegmentIndex segment,
                      common::StationIndex next, common::Time stop_time, common::Time closed_from,
                      common::Duration remaining, const std::string& why, EventContext& cx);
  void brake(RobotRecord& r, const std::string& why, EventContext& cx);
  void strand(RobotRecord& r, common::RobotId cause, EventContext& cx);
  void retry(RobotRecord& r, EventContext& cx);
  /// A change without a decision (faulted, stranded, stuck): no arrival now.
  static RobotChange stopChange(common::RobotId robot, RobotChange::What what, std::string why,
                                common::Time arrival_before);
  /// Where a stopped robot carries on from, `route` cut to start there: its
  /// position (in a zone), or the station ahead once that is free (on open
  /// track: the rest of the segment stays closed until it is in). nullopt:
  /// the station ahead is held for good, it stays stuck on the segment.
  std::optional<Anchor> resumeFrom(RobotRecord& r, std::vector<common::StationIndex>& route,
                                   const std::string& reason, EventContext& cx);

  FleetState& f_;
};

}  // namespace rail_planner::coordination::internal
