#pragma once

// The coordinator's vocabulary: how a plan came about (Strategy), what a
// robot is doing (RobotStatus), the coordination rule's record (Decision),
// and what coordinate() and each event report (CoordinationReport,
// EventResult). Included by coordinator.hpp.
#include <cstddef>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "rail_planner/common/types.hpp"
#include "rail_planner/coordination/conflict_detector.hpp"
#include "rail_planner/planning/request.hpp"
#include "rail_planner/timing/conflict.hpp"
#include "rail_planner/timing/itinerary.hpp"

namespace rail_planner::coordination {

/// The coordinator plans planning::Request (the one request type; `name` labels
/// a robot in reports).
using planning::Request;

/// How a robot's plan came about.
enum class Strategy {
  Initial,       ///< its classic route as planned: it had no conflict to resolve
  DelayWaiting,  ///< the same route with waits at stations (ERRATA 12a)
  Replanning,    ///< a new time-windowed route from where it is (ERRATA 12b)
  Forced,        ///< set by an event and kept: a delay taken as reported, a faulted robot
  Hold,          ///< fallback: no feasible plan, it stands where it is
  Joint,         ///< planned jointly with others by the config-space solver (the fallback of a hold)
  FollowOrder    ///< behind a late robot in the pass order: the same route and order, later windows (issue 15)
};

/// "initial", "delay_waiting", "replanning", "forced", "hold", "joint", "follow_order".
const char* toString(Strategy strategy);

/// What a robot is doing in the plan.
enum class RobotStatus {
  Planned,   ///< has an itinerary to its goal
  Held,      ///< no feasible plan: stands where it is (open-ended hold), retried on later events
  Faulted,   ///< broke down: priority 0, its track closed until faultCleared()
  Stranded,  ///< stopped on a segment closed by another robot's fault, resumes with it
  NoRoute    ///< the track joins no route from its start to its goal: stands at its start
};

/// "planned", "held", "faulted", "stranded", "no_route".
const char* toString(RobotStatus status);

/// One strategy's outcome for a robot (a row of the paper's Table 7).
struct StrategyFigures {
  bool feasible = false;
  std::vector<common::StationIndex> route;  ///< the whole route, fixed past included
  common::Time arrival = common::kInfiniteTime;
  common::Duration travel_time = common::kInfiniteTime;  ///< arrival − the request's release
  double distance_m = 0.0;
  common::Duration waiting = 0.0;
  std::string reason;  ///< why infeasible
};

/**
 * One application of the coordination rule to a lower-priority robot in
 * conflict (ERRATA 12): both strategies' figures, and which was taken. The
 * paper's Table 7 is one such record.
 */
struct Decision {
  common::RobotId robot = 0;
  int priority = 0;
  Conflict trigger;          ///< the first conflict it had to resolve (with whom, where, when)
  std::string why;           ///< trigger in words
  StrategyFigures initial;   ///< the plan that had the conflict
  StrategyFigures delay_waiting;
  StrategyFigures replanning;
  Strategy chosen = Strategy::Initial;  ///< DelayWaiting, Replanning or Hold
};

/// The time percentages of a Decision, as the report prints them.
struct StrategyComparison {
  double delay_time_pct = 0.0;      ///< (delay − initial) / initial travel time, in %
  double replan_time_pct = 0.0;     ///< (replan − initial) / initial travel time, in %
  double delay_distance_pct = 0.0;  ///< (delay − initial) / initial distance, in %
  double replan_distance_pct = 0.0; ///< (replan − initial) / initial distance, in %
  /// Time saved by the chosen strategy against the other, relative to the other, in %
  /// (the paper: replanning saves (231.4 − 197.1) / 231.4 = 14.8 %, ERRATA 13).
  double saving_pct = 0.0;
};

/// @return the percentages of a decision with both strategies feasible (0 otherwise)
StrategyComparison compareStrategies(const Decision& decision);

/**
 * What the config-space fallback did (issue 15 item 3, issue 14 item 3): when
 * prioritized coordination leaves robots held, the config-space solver plans
 * them jointly with the robots standing in their way. A standing *knot* is a
 * cycle of held robots each waiting on the next (the next stands on its way
 * to its goal); it is untied when every robot of it has a plan afterwards.
 */
struct FallbackFigures {
  std::size_t runs = 0;              ///< calls of the fallback that found robots to plan
  std::size_t searches = 0;          ///< config-space searches run (the joint set may grow, see Coordinator)
  std::size_t solved = 0;            ///< calls whose joint plan was taken
  std::size_t held_before = 0;       ///< held robots the calls were made for
  std::size_t planned = 0;           ///< of those, planned to their goals by the fallback
  std::size_t robots_moved = 0;      ///< robots whose plan the joint plans changed (held or in the way)
  std::size_t knots_found = 0;       ///< standing knots seen
  std::size_t knots_untied = 0;      ///< of those, every robot planned
  std::uint64_t work = 0;            ///< the searches' work (planning::ConfigSpaceResult::work), summed
  std::size_t limited = 0;           ///< searches stopped by the work budget or the wall clock
  std::string last_status;           ///< the last search's status, or why the fallback gave up ("" if none)

  FallbackFigures& operator+=(const FallbackFigures& other);
};

/**
 * Coordinator::robotLate()'s choice (issue 15 item 4) between following the
 * pass order (the late robot's delay carried along the order its plan's
 * windows imply: the robots behind it wait longer where they pass after it,
 * nobody replans) and the coordination rule (the robots in conflict with the
 * delayed plan wait or replan, the cascade). The rule: the smaller sum of
 * arrivals over the robots either candidate changes (of those planned before
 * the event; a robot left without a plan counts as never arriving); a tie
 * follows the order, which changes no route.
 */
struct LateChoice {
  bool compared = false;          ///< the order was tried (CoordinatorOptions::follow_pass_order_on_late)
  bool order_feasible = false;    ///< it could be followed conflict-free
  std::string order_reason;       ///< why not (when not feasible)
  bool followed_order = false;    ///< the choice (else: the rule's cascade)
  std::size_t robots = 0;         ///< the robots either candidate changes
  common::Time order_arrivals = common::kInfiniteTime;  ///< Σ arrival over them, following the order
  common::Time rule_arrivals = common::kInfiniteTime;   ///< Σ arrival over them, by the rule
  std::size_t order_changed = 0;  ///< robots the order changes (the late one included)
  std::size_t rule_changed = 0;   ///< robots the rule changes (the late one included)
};

/// LateChoice summed over events (Coordinator::lateTotals()).
struct LateFigures {
  std::size_t events = 0;          ///< late events
  std::size_t compared = 0;        ///< of those, with the order tried
  std::size_t order_feasible = 0;  ///< ... and feasible
  std::size_t followed_order = 0;  ///< the order taken
  std::size_t rule = 0;            ///< the rule taken (the order infeasible, later, or not tried)

  LateFigures& operator+=(const LateChoice& choice);
};

/// The outcome of Coordinator::coordinate(): the paper's "before" and "after".
struct CoordinationReport {
  std::vector<timing::Itinerary> before;   ///< each robot on its classic route, no regard to others
  std::vector<Conflict> conflicts_before;  ///< ConflictDetector on `before`
  std::vector<timing::Itinerary> after;    ///< the coordinated plan (Coordinator::itineraries())
  std::vector<Conflict> conflicts_after;   ///< ConflictDetector on `after` (empty unless a fallback failed)
  std::vector<Decision> decisions;         ///< in the order they were taken
  std::map<common::RobotId, Strategy> strategy;  ///< how each robot's plan came about
  std::size_t replans = 0;                 ///< robots re-coordinated (a robot may count twice, see Coordinator)
  FallbackFigures fallback;                ///< the config-space fallback for the robots left held
};

/// What one event did to one robot.
struct RobotChange {
  enum class What { Added, Removed, Delayed, Faulted, Stranded, Resumed, Replanned, Held };
  common::RobotId robot = 0;
  What what = What::Replanned;
  std::string why;                        ///< e.g. "its route crosses segment 1076-1077, closed by robot 3's fault"
  Strategy strategy = Strategy::Forced;   ///< how its new plan came about
  common::Time arrival_before = common::kInfiniteTime;
  common::Time arrival_after = common::kInfiniteTime;
  std::optional<Decision> decision;       ///< when the coordination rule was applied
};

/// "added", "removed", "delayed", "faulted", "stranded", "resumed", "replanned", "held".
const char* toString(RobotChange::What what);

/// What an event changed and why. Robots not listed keep their itineraries bit for bit.
struct EventResult {
  std::string event;                     ///< e.g. "fault of robot 3 at 40.000 s"
  common::Time time = 0.0;               ///< the event's "now"
  std::vector<Conflict> conflicts_before;  ///< the event's conflicts before re-coordination
  std::vector<Conflict> conflicts_after;   ///< what is left (empty unless physically unavoidable)
  std::vector<RobotChange> changes;
  FallbackFigures fallback;              ///< the config-space fallback for the robots left held
  LateChoice late;                       ///< robotLate(): follow the order or the rule
  /// The robots whose plan was re-coordinated (subset of changes).
  std::vector<common::RobotId> replanned() const;
};

/**
 * Where a robot says it stands when it breaks down (Coordinator::robotFault()):
 * in a station zone, or on a segment with its centre `offset_m` metres past
 * the end it comes from, driving toward `toward`. Its body (L_a long) closes
 * the segment and every station zone it reaches into (L_n long, centred on
 * the station).
 */
struct StopPlace {
  common::StationIndex station = common::kNoStation;  ///< in this zone (on a segment: kNoStation)
  common::SegmentIndex segment = common::kNoSegment;  ///< or on this segment
  common::StationIndex toward = common::kNoStation;   ///< the end of `segment` it drives toward
  double offset_m = 0.0;                               ///< its centre, metres past the other end

  static StopPlace atStation(common::StationIndex station) {
    StopPlace p;
    p.station = station;
    return p;
  }
  static StopPlace onSegment(common::SegmentIndex segment, common::StationIndex toward, double offset_m) {
    StopPlace p;
    p.segment = segment;
    p.toward = toward;
    p.offset_m = offset_m;
    return p;
  }
};

/// A robot's plan as Coordinator::adopt() takes it.
struct AdoptedRobot {
  /// The robot's task: start = the first visit's station, goal, priority (>= 1),
  /// release (the earliest it may move), name.
  Request request;
  /// Its plan, kept bit for bit (metrics included).
  timing::Itinerary itinerary;
  /// Planned (the itinerary ends parked at request.goal), Held (it stands
  /// open-ended where the itinerary ends, retried at the next event) or
  /// NoRoute (it stands open-ended at its start for good).
  RobotStatus status = RobotStatus::Planned;
};

}  // namespace rail_planner::coordination
