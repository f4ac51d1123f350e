// The coordination rule of the paper (Section 2.1.4, ERRATA 10-12) and the
// incremental events. See coordinator.hpp for the algorithm and its
// termination argument; the comments here say how each piece does its part.
#include "rail_planner/coordination/coordinator.hpp"

#include <algorithm>
#include <cmath>
#include <set>
#include <stdexcept>
#include <unordered_set>

#include "coordination/internal/coordination_rule.hpp"
#include "coordination/internal/event_messages.hpp"
#include "coordination/internal/horizon_policy.hpp"
#include "coordination/internal/itinerary_spans.hpp"
#include "rail_planner/planning/time_window_planner.hpp"
#include "rail_planner/routing/classic_dijkstra.hpp"
#include "rail_planner/routing/occupancy_weights.hpp"
#include "rail_planner/timing/route_timing.hpp"

namespace rail_planner::coordination {

using common::Duration;
using common::kInfiniteTime;
using common::kNoStation;
using common::RobotId;
using common::StationIndex;
using common::Time;

const char* toString(Strategy strategy) {
  switch (strategy) {
    case Strategy::Initial: return "initial";
    case Strategy::DelayWaiting: return "delay_waiting";
    case Strategy::Replanning: return "replanning";
    case Strategy::Forced: return "forced";
    case Strategy::Hold: return "hold";
  }
  return "initial";
}

const char* toString(RobotStatus status) {
  switch (status) {
    case RobotStatus::Planned: return "planned";
    case RobotStatus::Held: return "held";
    case RobotStatus::Faulted: return "faulted";
    case RobotStatus::Stranded: return "stranded";
    case RobotStatus::NoRoute: return "no_route";
  }
  return "planned";
}

const char* toString(RobotChange::What what) {
  switch (what) {
    case RobotChange::What::Added: return "added";
    case RobotChange::What::Removed: return "removed";
    case RobotChange::What::Delayed: return "delayed";
    case RobotChange::What::Faulted: return "faulted";
    case RobotChange::What::Stranded: return "stranded";
    case RobotChange::What::Resumed: return "resumed";
    case RobotChange::What::Replanned: return "replanned";
    case RobotChange::What::Held: return "held";
  }
  return "replanned";
}

std::vector<RobotId> EventResult::replanned() const {
  std::vector<RobotId> out;
  for (const RobotChange& change : changes) {
    if (change.decision) out.push_back(change.robot);
  }
  return out;
}

StrategyComparison compareStrategies(const Decision& d) {
  StrategyComparison c;
  if (!d.delay_waiting.feasible || !d.replanning.feasible) return c;
  const auto pct = [](double value, double reference) {
    return reference > 0.0 ? 100.0 * (value - reference) / reference : 0.0;
  };
  c.delay_time_pct = pct(d.delay_waiting.travel_time, d.initial.travel_time);
  c.replan_time_pct = pct(d.replanning.travel_time, d.initial.travel_time);
  c.delay_distance_pct = pct(d.delay_waiting.distance_m, d.initial.distance_m);
  c.replan_distance_pct = pct(d.replanning.distance_m, d.initial.distance_m);
  const bool replanned = d.chosen == Strategy::Replanning;
  const double chosen = replanned ? d.replanning.travel_time : d.delay_waiting.travel_time;
  const double other = replanned ? d.delay_waiting.travel_time : d.replanning.travel_time;
  c.saving_pct = other > 0.0 ? 100.0 * (other - chosen) / other : 0.0;
  return c;
}

namespace {

/// Slack of "has its front left the zone yet" (position()).
constexpr Duration kBoundarySlack = 1e-6;

std::string fmt(Time t) { return internal::formatTime(t); }

}  // namespace

// ---------------------------------------------------------------- state ----

/// How often one robot may be made to stand, sending others around it, in
/// one coordinate() or event call.
constexpr int kHoldsPerCall = 3;

struct RobotRecord {
  Request request;
  int priority = 1;  // effective: 0 while faulted
  RobotStatus status = RobotStatus::Planned;
  Strategy strategy = Strategy::Initial;
  timing::Itinerary itinerary;
  std::vector<timing::Itinerary> pieces;        // earlier pieces (a stop on a segment)
  std::vector<StationIndex> intended_route;     // the whole route it means to drive
  StationIndex late_station = kNoStation;       // robotLate(): it may not leave there before
  Time late_until = -kInfiniteTime;
  // A stop on open track (fault or stranded): where it drives on to, how long it still needs.
  bool stopped_on_segment = false;
  StationIndex stop_next = kNoStation;
  common::SegmentIndex stop_segment = common::kNoSegment;
  Duration stop_remaining = 0.0;
  Time stop_time = 0.0;
  Time stop_closure_from = 0.0;  // from when its segment is closed (robots ahead drive off first)
  RobotId stranded_by = -1;

  bool fixed() const {
    return status == RobotStatus::Faulted || status == RobotStatus::Stranded ||
           status == RobotStatus::NoRoute;
  }
};

struct Coordinator::State {
  State(const track::TrackMap& m, const track::Kinematics& k, CoordinatorOptions o)
      : map(&m),
        kinematics(k),
        options(o),
        model(k),
        detector(m, k),
        text(m),
        horizon(o.horizon_s),
        table(m, k),
        empty_table(m, k),
        dijkstra(std::make_shared<routing::ClassicDijkstra>(m, k)) {}

  const track::TrackMap* map;
  track::Kinematics kinematics;
  CoordinatorOptions options;
  timing::WindowModel model;
  ConflictDetector detector;
  internal::EventMessages text;
  internal::HorizonPolicy horizon;
  reservation::ReservationTable table;
  reservation::ReservationTable empty_table;  // unobstructed timings
  std::shared_ptr<routing::ClassicDijkstra> dijkstra;
  std::shared_ptr<planning::TimeWindowPlanner> planner;
  std::shared_ptr<routing::NodeOccupancy> occupancy;
  std::map<RobotId, RobotRecord> robots;
  Time now = -kInfiniteTime;

  // ---------------------------------------------------------- helpers ----

  using Rank = std::pair<int, RobotId>;
  Rank rank(const RobotRecord& r) const { return {r.priority, r.request.robot}; }
  Rank rank(RobotId id) const { return rank(robots.at(id)); }

  RobotRecord& record(RobotId id, const char* method) {
    const auto it = robots.find(id);
    if (it == robots.end()) {
      throw std::invalid_argument(std::string("[Coordinator::") + method + "] unknown robot " +
                                  std::to_string(id));
    }
    return it->second;
  }

  std::string sid(StationIndex s) const { return text.station(s); }

  void ensurePlanner(const std::vector<std::vector<StationIndex>>& routes) {
    occupancy = std::make_shared<routing::NodeOccupancy>(
        routing::NodeOccupancy::fromRoutes(map->stationCount(), routes));
    planning::PlannerWeights weights;
    weights.occupancy = occupancy->occupancies();
    planner = std::make_shared<planning::TimeWindowPlanner>(
        planning::TimeWindowPlanner::Configuration(*map, kinematics, std::move(weights)),
        options.goal_cache_capacity);
  }

  void ensurePlanner() {
    if (!planner) ensurePlanner({});
  }

  void fill(timing::Itinerary& itinerary, Time release) const {
    fillItineraryMetrics(*map, model, itinerary, release, occupancy.get());
  }

  // ----------------------------------------------------------- horizon ----
  // Every reservation and conflict check sees a plan through the horizon
  // policy: whole, or cut at the window's end.

  bool isHeld(RobotId id) const {
    const auto found = robots.find(id);
    return found != robots.end() && found->second.status == RobotStatus::Held;
  }
  auto heldRobot() const {
    return [this](RobotId id) { return isHeld(id); };
  }

  /// The part of an itinerary the table holds (HorizonPolicy::cut()).
  timing::Itinerary window(const timing::Itinerary& itinerary) const {
    return horizon.cut(itinerary, heldRobot());
  }

  void reserve(const timing::Itinerary& itinerary) {
    horizon.apply(itinerary, heldRobot(), [&](const timing::Itinerary& part) { table.reserve(part); });
  }

  std::vector<Conflict> conflictsWith(const timing::Itinerary& itinerary) const {
    return horizon.apply(itinerary, heldRobot(), [&](const timing::Itinerary& part) {
      return detector.conflictsWith(part, table);
    });
  }

  /// Whether two plans conflict, within the window.
  bool plansMeet(const timing::Itinerary& a, const timing::Itinerary& b) const {
    return !detector.detect({window(a), window(b)}).empty();
  }

  /// The ConflictDetector over a set of plans, within the window.
  std::vector<Conflict> detectAll(std::vector<timing::Itinerary> itineraries) const {
    horizon.cutAll(itineraries, heldRobot());
    return detector.detect(itineraries, table.closures());
  }

  /// The Table 1 timing of a route from a standing start, no regard to others.
  timing::Itinerary unobstructed(const RobotRecord& r, const Anchor& anchor,
                                 const std::vector<StationIndex>& route) const {
    const auto schedule = scheduleFixedRoute(*map, model, empty_table, anchor, route,
                                             r.request.robot, r.request.priority, occupancy.get());
    return schedule.itinerary;
  }

  Anchor startAnchor(const RobotRecord& r) const {
    Anchor anchor;
    anchor.station = r.request.start;
    anchor.t_in = r.request.release_time;
    anchor.earliest_departure = r.request.release_time;
    anchor.release = r.request.release_time;
    return anchor;
  }

  /// Where a robot stands at `now`: the index of the visit whose zone it is in
  /// with its front not yet out, or that it is driving into.
  struct Position {
    std::size_t index = 0;
    Anchor anchor;
    Time commit_until = 0.0;  // the least it holds the anchor zone
    bool at_goal = false;
  };

  Position position(const RobotRecord& r, Time t) const {
    Position p;
    const auto& visits = r.itinerary.visits;
    const auto route = r.itinerary.route();
    const auto kinds = internal::passKinds(*map, model, route);
    std::size_t k = 0;
    for (; k + 1 < visits.size(); ++k) {
      // Its front has not left the zone yet (1 us of slack: plans that follow
      // each other closely put such instants exactly on the boundary).
      if (t <= visits[k].t_out - model.bodyLag(kinds[k]) + kBoundarySlack) break;
    }
    p.index = k;
    p.at_goal = k + 1 == visits.size();
    p.anchor.prefix.assign(visits.begin(), visits.begin() + static_cast<std::ptrdiff_t>(k));
    p.anchor.station = visits[k].station;
    p.anchor.t_in = visits[k].t_in;
    p.anchor.earliest_departure = std::max(t, r.request.release_time);
    if (r.late_station == visits[k].station) {
      p.anchor.earliest_departure = std::max(p.anchor.earliest_departure, r.late_until);
    }
    p.anchor.release = r.request.release_time;
    if (p.at_goal) {
      p.commit_until = kInfiniteTime;
    } else {
      const Duration least = k == 0 ? model.startExit()
                                    : std::min(model.straightPass(), model.turnPass());
      p.commit_until = std::max({t, visits[k].t_in + least, r.request.release_time,
                                 r.late_station == visits[k].station ? r.late_until : -kInfiniteTime});
      p.commit_until = std::min(p.commit_until, visits[k].t_out);
      p.commit_until = std::max(p.commit_until, visits[k].t_in);
    }
    return p;
  }

  /// What of a robot's itinerary can no longer change at `t`.
  timing::Itinerary committed(const RobotRecord& r, Time t) const {
    // (A held robot on its way to where it waits commits like any other; one
    // standing there commits its open-ended hold: its last visit.)
    if (r.fixed() || r.itinerary.empty()) return r.itinerary;
    const Position p = position(r, t);
    if (p.at_goal) return r.itinerary;
    timing::Itinerary c = r.itinerary;
    c.visits.resize(p.index + 1);
    c.visits.back().t_out = p.commit_until;
    // Waiting in a dead end it can only leave the way anyone else would come
    // in: until its planned departure nobody may plan to drive in (it would
    // trap both).
    if (p.index > 0 && map->neighbours(c.visits.back().station).size() == 1) {
      c.visits.back().t_out = std::max(p.commit_until, r.itinerary.visits[p.index].t_out);
    }
    return c;
  }

  /// The route it means to drive from its position on.
  std::vector<StationIndex> routeFrom(const RobotRecord& r, const Position& p) const {
    const std::vector<StationIndex>& full =
        r.intended_route.empty() ? r.itinerary.route() : r.intended_route;
    // The intended route shares the itinerary's stations up to the anchor.
    if (full.size() > p.index && full[p.index] == p.anchor.station) {
      return std::vector<StationIndex>(full.begin() + static_cast<std::ptrdiff_t>(p.index), full.end());
    }
    const auto route = r.itinerary.route();
    return std::vector<StationIndex>(route.begin() + static_cast<std::ptrdiff_t>(p.index), route.end());
  }

  // ------------------------------------------------------------ decide ----

  /// The coordination rule for one robot against everything in the table
  /// (which must not hold the robot), or against `against`
  /// (internal::decide()).
  std::pair<Decision, timing::Itinerary> decide(const RobotRecord& r, const Anchor& anchor,
                                                const std::vector<StationIndex>& route,
                                                const timing::Itinerary& initial,
                                                const Conflict& trigger, std::string why,
                                                bool may_replan = true,
                                                const reservation::ReservationTable* against = nullptr) {
    ensurePlanner();
    internal::RuleQuery query;
    query.robot = r.request.robot;
    query.priority = r.priority;
    query.request_priority = r.request.priority;
    query.goal = r.request.goal;
    query.anchor = anchor;
    query.route = route;
    query.initial = initial;
    query.trigger = trigger;
    query.why = std::move(why);
    query.may_replan = may_replan;
    const internal::RuleContext context{*map, model, *planner, occupancy.get(), options, text};
    auto outcome = internal::decide(context, against != nullptr ? *against : table, query);
    return {std::move(outcome.decision), std::move(outcome.plan)};
  }

  /// An open-ended hold at the robot's position: it stays where it is.
  timing::Itinerary holdAt(const RobotRecord& r, const Anchor& anchor) const {
    timing::Itinerary hold;
    hold.robot = r.request.robot;
    hold.priority = r.request.priority;
    hold.visits = anchor.prefix;
    hold.visits.push_back({anchor.station, anchor.t_in, kInfiniteTime});
    timing::Itinerary filled = hold;
    fillItineraryMetrics(*map, model, filled, r.request.release_time, occupancy.get());
    return filled;
  }

  // ------------------------------------------------------------- queue ----

  /// Re-coordinates the queued robots in rank order against the table (see
  /// the header). The queued robots' full plans must not be in the table (their
  /// fixed parts are). Records decisions into `decisions` and changes into
  /// `result` (when given).
  struct Work {
    std::string why;
    Conflict trigger;
    bool has_trigger = false;
  };

  void processQueue(std::map<Rank, Work>& queue, Time t, std::vector<Decision>* decisions,
                    EventResult* result, std::map<RobotId, Strategy>* strategies, bool initial) {
    std::map<RobotId, int> held_now;  // holds per robot in this call
    std::set<RobotId> braked;
    while (!queue.empty()) {
      const auto it = queue.begin();
      const RobotId id = it->first.second;
      Work work = it->second;
      queue.erase(it);
      RobotRecord& r = robots.at(id);
      table.release(id);
      if (r.fixed() || r.itinerary.empty()) {
        reserve(r.itinerary);
        continue;
      }
      const Position p = initial ? Position{0, startAnchor(r), r.request.release_time, false} : position(r, t);
      // Its fixed part meets something: on closed track (a fault) it stops
      // there too; otherwise (e.g. the station it drives into is held longer by
      // a late robot) it brakes and drives on as soon as it can.
      if (!initial) {
        const auto hits = conflictsWith(committed(r, t));
        if (!hits.empty()) {
          RobotId fault_cause = -2;
          for (const Conflict& c : hits) {
            if (c.kind != ConflictKind::Closure) continue;
            const RobotId cause = c.robots.size() > 1 ? c.robots[1] : -1;
            const auto found = robots.find(cause);
            if (cause < 0 || found == robots.end() || found->second.status == RobotStatus::Faulted ||
                found->second.status == RobotStatus::Stranded) {
              fault_cause = cause;
              break;
            }
          }
          if (fault_cause != -2) {
            strand(r, t, fault_cause, queue, result);
            continue;
          }
          if (braked.insert(id).second) {
            brake(r, t, queue, result, held_now, text.brakes(id, hits.front()));
            continue;
          }
        }
      }
      const auto conflicts = conflictsWith(r.itinerary);
      if (conflicts.empty() && r.status != RobotStatus::Held) {
        reserve(r.itinerary);
        continue;
      }
      const Conflict trigger = conflicts.empty() ? Conflict{} : conflicts.front();
      std::string why = work.why;
      if (why.empty() && !conflicts.empty()) why = describeConflict(id, trigger);
      const Time arrival_before = r.itinerary.arrival;
      const bool was_held = r.status == RobotStatus::Held;
      const auto route = p.at_goal ? std::vector<StationIndex>{p.anchor.station} : routeFrom(r, p);
      auto [decision, chosen] = decide(r, p.anchor, route, r.itinerary,
                                       work.has_trigger ? work.trigger : trigger, why);
      if (decision.chosen != Strategy::Hold) {
        if (strategies) (*strategies)[id] = decision.chosen;
        adopt(r, decision, chosen, was_held, arrival_before, why, decisions, result);
        continue;
      }
      // No plan fits around everyone: the priority rule proper, the robot plans
      // against the robots above it (and what nobody can change any more), and
      // the lower robots in its way re-coordinate after it.
      if (!initial) {
        if (auto higher = decideAgainstHigher(r, p.anchor, route, work, why, t, queue)) {
          adopt(r, higher->first, higher->second, was_held, arrival_before,
                internal::EventMessages::plannedBeforeLower(why), decisions, result);
          continue;
        }
      }
      // Fallback: no feasible plan. It stands where it is (planned before the
      // robots that block it), and those are re-coordinated around it.
      if (decisions) decisions->push_back(decision);
      if (strategies) (*strategies)[id] = Strategy::Hold;
      holdRobot(r, p.anchor, t, initial, queue, why, decision, result, held_now, arrival_before);
    }
  }

  /// The robot takes the plan a decision chose: into its record and the
  /// table, the decision and the change recorded (when asked for).
  void adopt(RobotRecord& r, const Decision& decision, const timing::Itinerary& chosen,
             bool was_held, Time arrival_before, const std::string& why,
             std::vector<Decision>* decisions, EventResult* result) {
    r.itinerary = chosen;
    r.status = RobotStatus::Planned;
    r.strategy = decision.chosen;
    r.intended_route = chosen.route();
    reserve(r.itinerary);
    if (decisions) decisions->push_back(decision);
    recordChange(result, r, was_held ? RobotChange::What::Resumed : RobotChange::What::Replanned, why,
                 decision, arrival_before);
  }

  /// Records (when asked for) that a decision gave the robot its current itinerary.
  static void recordChange(EventResult* result, const RobotRecord& r, RobotChange::What what,
                           const std::string& why, const Decision& decision, Time arrival_before) {
    if (!result) return;
    RobotChange change;
    change.robot = r.request.robot;
    change.what = what;
    change.why = why;
    change.strategy = decision.chosen;
    change.arrival_before = arrival_before;
    change.arrival_after = r.itinerary.arrival;
    change.decision = decision;
    upsertChange(*result, change);
  }

  /// The coordination rule against the robots ranked above `r` only: a copy of
  /// the table without the lower robots' plans (their fixed parts stay). When
  /// it finds a plan, the lower robots that conflict with it are queued (their
  /// plans leave the table: only their fixed parts stay). Rare and dearer than
  /// decide(): it touches every lower robot's reservations.
  std::optional<std::pair<Decision, timing::Itinerary>> decideAgainstHigher(
      const RobotRecord& r, const Anchor& anchor, const std::vector<StationIndex>& route,
      const Work& work, const std::string& why, Time t, std::map<Rank, Work>& queue) {
    reservation::ReservationTable higher = table;
    const Rank mine = rank(r);
    for (const auto& [id, o] : robots) {
      if (id == r.request.robot || o.fixed() || o.status == RobotStatus::Held) continue;
      if (rank(o) < mine || queue.count(rank(o))) continue;
      higher.release(id);
      higher.reserve(window(committed(o, t)));
    }
    auto [decision, chosen] = decide(r, anchor, route, r.itinerary,
                                     work.has_trigger ? work.trigger : Conflict{}, why, true, &higher);
    if (decision.chosen == Strategy::Hold) return std::nullopt;
    for (const Conflict& c : conflictsWith(chosen)) {
      for (std::size_t i = 1; i < c.robots.size(); ++i) {
        const auto found = robots.find(c.robots[i]);
        if (found == robots.end() || found->second.fixed() || found->first == r.request.robot) continue;
        if (found->second.status == RobotStatus::Held || queue.count(rank(found->second))) continue;
        table.release(found->first);
        reserve(committed(found->second, t));
        Work w;
        w.why = text.yieldsToHigher(found->first, c, r.request.robot);
        w.trigger = c;
        w.has_trigger = true;
        queue.emplace(rank(found->second), w);
      }
    }
    return std::make_pair(decision, chosen);
  }

  /// The fallback of processQueue(): the robot stands at its anchor for good;
  /// the robots whose plans meet it are queued to plan around it (once per
  /// robot and call: what bounds the number of re-coordinations).
  void holdRobot(RobotRecord& r, const Anchor& anchor, Time t, bool initial,
                 std::map<Rank, Work>& queue, const std::string& why, const Decision& decision,
                 EventResult* result, std::map<RobotId, int>& held_now, Time arrival_before) {
    const RobotId id = r.request.robot;
    // A robot made to stand again in the same call (its first hold met by a
    // later one) still sends the robots in its way around it, up to a few
    // times: what bounds the number of re-coordinations. Past that its stand
    // is reported in conflicts_after, never hidden.
    const bool first_hold = ++held_now[id] <= kHoldsPerCall;
    r.status = RobotStatus::Held;
    r.strategy = Strategy::Hold;
    if (r.intended_route.empty()) r.intended_route = r.itinerary.route();
    r.itinerary = holdAt(r, anchor);
    // In the middle of the track a robot standing for good blocks the lane:
    // after an event it first clears the way to the nearest free spur (a dead
    // end, where it blocks no one) and waits there. Standing where it is must
    // not trap a robot that can no longer change (already driving in, faulted,
    // held) either: then it goes to the nearest station where it can stand.
    bool evaded = false;
    if (!initial && map->neighbours(anchor.station).size() > 1) {
      if (auto away = evade(r, anchor, true)) {
        r.itinerary = *away;
        evaded = true;
      }
    }
    for (const Conflict& c : evaded ? std::vector<Conflict>{} : conflictsWith(r.itinerary)) {
      bool unavoidable = c.kind == ConflictKind::Closure;
      for (std::size_t i = 1; i < c.robots.size() && !unavoidable; ++i) {
        const auto found = robots.find(c.robots[i]);
        if (found == robots.end()) continue;
        const RobotRecord& o = found->second;
        unavoidable = o.fixed() || (!initial && plansMeet(r.itinerary, committed(o, t)));
      }
      if (!unavoidable) continue;
      if (auto away = evade(r, anchor, false)) {
        r.itinerary = *away;
        evaded = true;
      }
      break;
    }
    if (result) {
      RobotChange change;
      change.robot = id;
      change.what = RobotChange::What::Held;
      change.why = text.held(why, decision.delay_waiting.reason, decision.replanning.reason, evaded,
                             evaded ? r.itinerary.goal() : anchor.station);
      change.strategy = Strategy::Hold;
      change.arrival_before = arrival_before;
      change.arrival_after = kInfiniteTime;
      change.decision = decision;
      upsertChange(*result, change);
    }
    if (!first_hold) {
      reserve(r.itinerary);
      return;
    }
    const auto blocked = conflictsWith(r.itinerary);
    reserve(r.itinerary);
    for (const Conflict& c : blocked) {
      for (std::size_t i = 1; i < c.robots.size(); ++i) {
        const RobotId other = c.robots[i];
        const auto found = robots.find(other);
        if (found == robots.end() || found->second.fixed() || other == id) continue;
        if (queue.count(rank(found->second))) continue;
        table.release(other);
        reserve(initial ? startWindow(found->second) : committed(found->second, t));
        Work w;
        w.why = text.standsInTheWay(id, anchor.station, /*on_route=*/true);
        w.trigger = c;
        w.has_trigger = true;
        queue.emplace(rank(found->second), w);
      }
    }
  }

  /// The nearest stations (by hops) where the robot can go from its anchor and
  /// stand for good, without conflict: the way out for a robot that has no
  /// plan to its goal but may not stay where it is.
  std::optional<timing::Itinerary> evade(const RobotRecord& r, const Anchor& anchor, bool spurs_only) {
    ensurePlanner();
    // Candidates by hops over track not shut for good; spurs_only: dead ends
    // (one neighbour) nobody holds for good, the first few found.
    const std::size_t wanted = spurs_only ? 4 : 12;
    const std::size_t scan_limit = spurs_only ? 4000 : wanted + 1;
    std::vector<StationIndex> order{anchor.station};
    std::vector<StationIndex> candidates;
    std::vector<char> seen(map->stationCount(), 0);
    seen[anchor.station] = 1;
    // Another robot's goal is no place to wait for good: taking it cuts that
    // robot off, which would then have to stand too (a cascade of holds).
    std::vector<char> claimed(map->stationCount(), 0);
    for (const auto& [id, o] : robots) {
      if (id != r.request.robot && !o.fixed()) claimed[o.request.goal] = 1;
    }
    for (std::size_t head = 0; head < order.size() && order.size() < scan_limit &&
                               candidates.size() < wanted; ++head) {
      for (const auto& next : map->neighbours(order[head])) {
        if (seen[next.station]) continue;
        seen[next.station] = 1;
        if (table.permanentHold(next.station)) continue;
        order.push_back(next.station);
        if (claimed[next.station]) continue;
        if (!spurs_only || map->neighbours(next.station).size() == 1) candidates.push_back(next.station);
      }
    }
    const auto limits = internal::plannerLimits(options);
    for (std::size_t i = 0; i < candidates.size(); ++i) {
      const auto request = internal::plannerRequest(model, r.request.robot, r.request.priority, anchor, candidates[i]);
      const auto planned = planner->plan(request, table, limits);
      if (!planned) continue;
      const auto timed = scheduleFixedRoute(*map, model, table, anchor, planned.itinerary.route(),
                                            r.request.robot, r.request.priority, occupancy.get());
      if (timed) return timed.itinerary;
    }
    return std::nullopt;
  }

  /// The earliest time >= `earliest` at which a robot may come into `station`
  /// and stay at least a start pass (for good when `park`: it is its goal);
  /// nullopt when the station is held for good.
  std::optional<Time> firstFreeArrival(StationIndex station, Time earliest, bool park,
                                       bool held_for_good = false) const {
    // held_for_good: a held robot standing there counts as standing for good
    // (the window shows its stand only up to its end, see HorizonPolicy::cut()).
    if (held_for_good && horizon.cutsHeldStands()) {
      for (const auto& hold : table.stationHolds(station)) {
        const auto found = robots.find(hold.robot);
        if (found == robots.end() || found->second.status != RobotStatus::Held) continue;
        const auto& visits = found->second.itinerary.visits;
        if (!visits.empty() && visits.back().station == station && visits.back().t_out == kInfiniteTime) {
          return std::nullopt;
        }
      }
    }
    for (std::size_t g = table.firstGapEndingAfter(station, earliest + model.startExit());
         g < table.gapCount(station); ++g) {
      const auto gap = table.gap(station, g);
      if (gap.start > gap.end || gap.start == kInfiniteTime) continue;
      if (park && gap.end != kInfiniteTime) continue;
      const Time candidate = std::max(earliest, gap.start);
      if (candidate + model.startExit() <= gap.end) return candidate;
    }
    return std::nullopt;
  }

  /// From when a segment may be closed behind a robot that stops on it at `t`:
  /// robots ahead of it in its direction (they entered first) drive off first.
  Time closureStart(common::SegmentIndex segment, StationIndex from, Time my_enter, Time t,
                    RobotId robot) const {
    // A robot ahead whose next pass is not fixed yet may still turn there,
    // which keeps its rear on this segment L_a/v_g (not L_a/v_s) after t_in.
    const Duration extra = std::max(0.0, model.bodyLag(timing::PassKind::Turn) -
                                             model.bodyLag(timing::PassKind::Straight));
    Time start = t;
    for (const auto& passage : table.passages(segment, from)) {
      if (passage.robot == robot || passage.enter >= my_enter) continue;
      if (passage.exit + extra >= t) {
        start = std::max(start, passage.exit + extra + reservation::ReservationTable::kClearance);
      }
    }
    return start;
  }

  /// A robot stopped on open track whose way ahead is held for good stays
  /// there (Stranded, the segment closed behind and before it) until a later
  /// event frees the way.
  void stuckOnSegment(RobotRecord& r, const timing::Itinerary& piece, common::SegmentIndex segment,
                      StationIndex next, Time stop_time, Time closed_from, Duration remaining,
                      EventResult* result, const std::string& why) {
    const RobotId id = r.request.robot;
    const Time arrival_before = r.itinerary.arrival;
    timing::Closure closure;
    closure.resource = timing::Closure::Resource::Segment;
    closure.index = segment;
    closure.from = closed_from;
    closure.cause = id;
    table.removeClosures(id);
    table.addClosure(closure);
    r.itinerary = piece;
    r.status = RobotStatus::Stranded;
    r.strategy = Strategy::Forced;
    r.stranded_by = -1;
    r.stopped_on_segment = true;
    r.stop_next = next;
    r.stop_segment = segment;
    r.stop_remaining = remaining;
    r.stop_time = stop_time;
    r.stop_closure_from = closed_from;
    reserve(r.itinerary);
    if (result) {
      RobotChange change;
      change.robot = id;
      change.what = RobotChange::What::Stranded;
      change.why = text.stuckOnSegment(why, next);
      change.strategy = Strategy::Forced;
      change.arrival_before = arrival_before;
      change.arrival_after = kInfiniteTime;
      upsertChange(*result, change);
    }
  }

  /// A robot whose fixed part meets another robot's (a late robot holding the
  /// station it drives into, a new robot appearing there) stops where it is:
  /// with its rear still in a zone it waits there on the same route; on open
  /// track it stops (the segment is closed behind it until it is through) and
  /// drives into the next station once that is free, then plans from there.
  void brake(RobotRecord& r, Time t, std::map<Rank, Work>& queue, EventResult* result,
             std::map<RobotId, int>& held_now, const std::string& why) {
    const RobotId id = r.request.robot;
    const Time arrival_before = r.itinerary.arrival;
    const auto& visits = r.itinerary.visits;
    const auto full = r.itinerary.route();
    std::size_t k = 0;
    for (std::size_t i = 0; i < visits.size(); ++i) {
      if (visits[i].t_in <= t) k = i;
    }
    // Windows are half open: at t_out it has left (the next robot may come
    // in at that instant), so a stop then is on the segment beyond.
    const bool in_zone = t < visits[k].t_out || k + 1 == visits.size();
    Anchor anchor;
    anchor.release = r.request.release_time;
    std::vector<StationIndex> route;
    bool may_replan = true;
    if (in_zone) {
      anchor.prefix.assign(visits.begin(), visits.begin() + static_cast<std::ptrdiff_t>(k));
      anchor.station = visits[k].station;
      anchor.t_in = visits[k].t_in;
      anchor.earliest_departure = std::max(t, r.request.release_time);
      route.assign(full.begin() + static_cast<std::ptrdiff_t>(k), full.end());
      may_replan = false;
    } else {
      const StationIndex next = visits[k + 1].station;
      const auto segment = *map->findSegment(visits[k].station, next);
      timing::Itinerary piece = r.itinerary;
      piece.visits.resize(k + 1);
      fill(piece, r.request.release_time);
      const auto kinds = internal::passKinds(*map, model, full);
      const Time my_enter = visits[k].t_out - model.bodyLag(kinds[k]);
      const Time closed_from = closureStart(segment, visits[k].station, my_enter, t, id);
      const auto free_at = firstFreeArrival(next, visits[k + 1].t_in, next == r.request.goal);
      if (!free_at) {
        stuckOnSegment(r, piece, segment, next, t, closed_from, visits[k + 1].t_in - t, result, why);
        return;
      }
      const Time arrive = *free_at;
      timing::Closure closure;
      closure.resource = timing::Closure::Resource::Segment;
      closure.index = segment;
      closure.from = closed_from;
      closure.until = arrive + model.bodyLag(timing::PassKind::Straight);
      closure.cause = id;
      table.addClosure(closure);
      for (const RobotId other : robotsMeeting(closure)) {
        const auto found = robots.find(other);
        if (found == robots.end() || found->second.fixed() || queue.count(rank(found->second))) continue;
        table.release(other);
        reserve(committed(found->second, t));
        Work w;
        w.why = text.stoppedOnSegment(id, visits[k].station, next);
        queue.emplace(rank(found->second), w);
      }
      r.pieces.push_back(piece);
      anchor.station = next;
      anchor.t_in = arrive;
      anchor.earliest_departure = arrive;
      route.assign(full.begin() + static_cast<std::ptrdiff_t>(k + 1), full.end());
      r.intended_route = route;
    }
    auto [decision, chosen] = decide(r, anchor, route, r.itinerary, Conflict{}, why, may_replan);
    if (decision.chosen == Strategy::Hold) {
      holdRobot(r, anchor, t, false, queue, why, decision, result, held_now, arrival_before);
      return;
    }
    r.itinerary = chosen;
    // A held robot braking keeps standing where its hold was: still no plan to its goal.
    r.status = chosen.goal() == r.request.goal ? RobotStatus::Planned : RobotStatus::Held;
    r.strategy = r.status == RobotStatus::Held ? Strategy::Hold : decision.chosen;
    if (r.status == RobotStatus::Planned) r.intended_route = chosen.route();
    reserve(r.itinerary);
    recordChange(result, r, r.status == RobotStatus::Held ? RobotChange::What::Held : RobotChange::What::Replanned,
                 why, decision, arrival_before);
  }

  std::string describeConflict(RobotId id, const Conflict& c) const { return text.conflict(id, c); }

  static void upsertChange(EventResult& result, const RobotChange& change) {
    for (RobotChange& existing : result.changes) {
      if (existing.robot == change.robot) {
        const Time before = existing.arrival_before;
        const auto what = existing.what;
        existing = change;
        existing.arrival_before = before;
        // Keep the event's own reason (delayed, added, resumed) in front.
        if (what == RobotChange::What::Delayed || what == RobotChange::What::Added ||
            what == RobotChange::What::Resumed) {
          existing.what = change.what == RobotChange::What::Held ? RobotChange::What::Held : what;
        }
        return;
      }
    }
    result.changes.push_back(change);
  }

  timing::Itinerary startWindow(const RobotRecord& r) const {
    timing::Itinerary w;
    w.robot = r.request.robot;
    w.priority = r.request.priority;
    w.visits = {{r.request.start, r.request.release_time, r.request.release_time + model.startExit()}};
    return w;
  }

  // -------------------------------------------------------------- stops ----

  struct Stop {
    timing::Itinerary itinerary;
    std::vector<timing::Closure> closures;
  };

  /// Stops a robot where it is at `t`: the itinerary ends there (open-ended in
  /// a zone; at the last station left when on open track) and everything its
  /// body covers is closed from `t` on, with the robot as the cause.
  Stop stopAt(RobotRecord& r, Time t) const {
    Stop stop;
    const auto& visits = r.itinerary.visits;
    const auto waiting_on = t < visits.front().t_in && !r.pieces.empty()
                                ? map->findSegment(r.pieces.back().visits.back().station, visits.front().station)
                                : std::nullopt;
    if (waiting_on) {
      // Still on the segment into its first station (it stopped there before
      // and drives in at visits[0].t_in, see resume()): it stays there, the
      // segment closed from when it first was.
      Time closed_from = t;
      for (const auto& c : table.closures()) {
        if (c.cause == r.request.robot && c.resource == timing::Closure::Resource::Segment &&
            c.index == *waiting_on) {
          closed_from = std::min(closed_from, c.from);
        }
      }
      timing::Closure c;
      c.resource = timing::Closure::Resource::Segment;
      c.index = *waiting_on;
      c.from = closed_from;
      c.cause = r.request.robot;
      stop.closures.push_back(c);
      stop.itinerary = r.pieces.back();
      r.pieces.pop_back();
      r.stopped_on_segment = true;
      r.stop_next = visits.front().station;
      r.stop_segment = *waiting_on;
      r.stop_remaining = visits.front().t_in - t;
      r.stop_time = t;
      r.stop_closure_from = closed_from;
      r.intended_route = r.itinerary.route();
      return stop;
    }
    const auto spans = internal::deriveSpans(*map, model, r.itinerary);
    std::size_t k = 0;
    for (std::size_t i = 0; i < visits.size(); ++i) {
      if (visits[i].t_in <= t) k = i;
    }
    // Windows are half open: at t_out it has left (the next robot may come
    // in at that instant), so a stop then is on the segment beyond.
    const bool in_zone = t < visits[k].t_out || k + 1 == visits.size();
    const auto closeStation = [&](StationIndex s) {
      timing::Closure c;
      c.resource = timing::Closure::Resource::Station;
      c.index = s;
      // Before its release it is not there yet: closed from when it appears.
      c.from = std::max(t, visits[k].t_in);
      c.cause = r.request.robot;
      stop.closures.push_back(c);
    };
    const auto closeSegment = [&](const internal::PassageSpan& passage) {
      timing::Closure c;
      c.resource = timing::Closure::Resource::Segment;
      c.index = passage.segment;
      c.from = closureStart(passage.segment, passage.from, passage.enter, t, r.request.robot);
      c.cause = r.request.robot;
      stop.closures.push_back(c);
      return c.from;
    };
    stop.itinerary = r.itinerary;
    stop.itinerary.visits.resize(k + 1);
    const auto full_route = r.intended_route.empty() ? r.itinerary.route() : r.intended_route;
    if (in_zone) {
      stop.itinerary.visits.back().t_out = kInfiniteTime;
      closeStation(visits[k].station);
      // Its body may still reach onto the segment it came by or leaves by.
      for (const auto& passage : spans.passages) {
        if (passage.enter <= t && t <= passage.exit) closeSegment(passage);
      }
      r.stopped_on_segment = false;
      if (full_route.size() > k) {
        r.intended_route.assign(full_route.begin(), full_route.end());
      }
    } else {
      const auto& passage = spans.passages[k];
      r.stop_closure_from = closeSegment(passage);
      r.stopped_on_segment = true;
      r.stop_next = visits[k + 1].station;
      r.stop_segment = passage.segment;
      r.stop_remaining = visits[k + 1].t_in - t;
      r.stop_time = t;
      // It will restart from the station it was driving into.
      const auto route = r.itinerary.route();
      r.intended_route.assign(route.begin() + static_cast<std::ptrdiff_t>(k + 1), route.end());
    }
    fillItineraryMetrics(*map, model, stop.itinerary, r.request.release_time, occupancy.get());
    return stop;
  }

  /// The robots (other than the cause) whose reservations meet a closure.
  std::vector<RobotId> robotsMeeting(const timing::Closure& closure) const {
    std::vector<RobotId> out;
    const Duration tol = common::kTimeEpsilon;
    const auto meets = [&](Time start, Time end) {
      if (end - start > tol) return start < closure.until - tol && end > closure.from + tol;
      return start >= closure.from - tol && start < closure.until - tol;
    };
    if (closure.resource == timing::Closure::Resource::Station) {
      for (const auto& hold : table.stationHolds(closure.index)) {
        if (hold.kind == reservation::HoldKind::Closure || hold.robot == closure.cause) continue;
        if (meets(hold.t_in, hold.t_out)) out.push_back(hold.robot);
      }
    } else {
      const track::Segment& segment = map->segment(closure.index);
      for (const StationIndex from : {segment.a, segment.b}) {
        for (const auto& passage : table.passages(closure.index, from)) {
          if (passage.robot == closure.cause) continue;
          if (meets(passage.enter, passage.exit)) out.push_back(passage.robot);
        }
      }
    }
    std::sort(out.begin(), out.end());
    out.erase(std::unique(out.begin(), out.end()), out.end());
    return out;
  }

  /// A robot whose fixed part meets closed track stops where it is, like a
  /// fault of its own (it resumes when the cause is cleared).
  void strand(RobotRecord& r, Time t, RobotId cause, std::map<Rank, Work>& queue,
              EventResult* result) {
    const Time arrival_before = r.itinerary.arrival;
    Stop stop = stopAt(r, t);
    table.removeClosures(r.request.robot);  // a stop on a segment before: its closure is redone
    r.itinerary = stop.itinerary;
    r.status = RobotStatus::Stranded;
    r.strategy = Strategy::Forced;
    r.stranded_by = cause;
    reserve(r.itinerary);
    for (const auto& closure : stop.closures) {
      table.addClosure(closure);
      for (const RobotId other : robotsMeeting(closure)) {
        const auto found = robots.find(other);
        if (found == robots.end() || found->second.fixed() || queue.count(rank(found->second))) continue;
        table.release(other);
        reserve(committed(found->second, t));
        Work w;
        w.why = text.crossesStranded(closure, r.request.robot);
        queue.emplace(rank(found->second), w);
      }
    }
    if (result) {
      RobotChange change;
      change.robot = r.request.robot;
      change.what = RobotChange::What::Stranded;
      change.why = text.strandedBy(cause);
      change.strategy = Strategy::Forced;
      change.arrival_before = arrival_before;
      change.arrival_after = kInfiniteTime;
      upsertChange(*result, change);
    }
  }

  // ------------------------------------------------------------ events ----

  void advance(Time t, const char* method) {
    if (!std::isfinite(t)) {
      throw std::invalid_argument(std::string("[Coordinator::") + method + "] time must be finite");
    }
    if (t < now) {
      throw std::invalid_argument(std::string("[Coordinator::") + method + "] time " + fmt(t) +
                                  " s is before the last event's " + fmt(now) + " s");
    }
    now = t;
  }

  /// Retries every held robot once, against the whole fleet (it is planned
  /// after everyone); one that is still infeasible stays held.
  void retryHeld(Time t, EventResult* result) {
    std::vector<RobotId> held;
    for (const auto& [id, r] : robots) {
      if (r.status == RobotStatus::Held) held.push_back(id);
    }
    std::sort(held.begin(), held.end(),
              [&](RobotId a, RobotId b) { return rank(a) < rank(b); });
    for (const RobotId id : held) retry(robots.at(id), t, result);
    // Then the robots stopped on a segment before a station that was held for
    // good: once it is free (its holder moved on), they carry on.
    if (result == nullptr) return;
    std::vector<RobotId> stuck;
    for (const auto& [id, r] : robots) {
      if (r.status != RobotStatus::Stranded || r.stranded_by != -1 || !r.stopped_on_segment) continue;
      if (firstFreeArrival(r.stop_next, t + r.stop_remaining, r.stop_next == r.request.goal, true)) {
        stuck.push_back(id);
      }
    }
    for (const RobotId id : stuck) {
      RobotRecord& r = robots.at(id);
      table.removeClosures(id);
      resume(r, t, *result, text.aheadFreeAgain(r.stop_next), true);
    }
  }

  void retry(RobotRecord& r, Time t, EventResult* result) {
    table.release(r.request.robot);
    const Position p = position(r, t);
    const auto& route = r.intended_route;
    std::vector<StationIndex> from_anchor{p.anchor.station};
    if (route.size() > p.index && route[p.index] == p.anchor.station) {
      from_anchor.assign(route.begin() + static_cast<std::ptrdiff_t>(p.index), route.end());
    }
    if (from_anchor.back() != r.request.goal) {
      const auto classic = dijkstra->fastest(p.anchor.station, r.request.goal);
      if (classic) from_anchor = classic.stations;
    }
    auto [decision, chosen] = decide(r, p.anchor, from_anchor, r.itinerary, Conflict{},
                                     internal::EventMessages::retriedHeld());
    if (decision.chosen == Strategy::Hold) {
      reserve(r.itinerary);
      return;
    }
    adopt(r, decision, chosen, /*was_held=*/true, r.itinerary.arrival, decision.why, nullptr, result);
  }

  /// conflicts_after: the changed robots against the table (cheap), or the
  /// whole fleet when asked.
  void finish(EventResult& result) {
    if (options.verify_whole_fleet) {
      std::vector<timing::Itinerary> all;
      for (const auto& [id, r] : robots) {
        all.insert(all.end(), r.pieces.begin(), r.pieces.end());
        all.push_back(r.itinerary);
      }
      result.conflicts_after = detectAll(std::move(all));
      return;
    }
    for (const RobotChange& change : result.changes) {
      const auto found = robots.find(change.robot);
      if (found == robots.end()) continue;
      for (const Conflict& c : conflictsWith(found->second.itinerary)) {
        result.conflicts_after.push_back(c);
      }
    }
  }

  /// Moves the window to t + horizon_s (never back): each plan's part that
  /// comes into it enters the table, and every conflict found there is
  /// resolved by the rule: the robot that yields (to a fixed or held robot,
  /// to closed track, else the lower rank) re-coordinates, in rank order,
  /// against everything else in the window. Held robots are tried again.
  void rollWindow(Time t, EventResult& result) {
    if (!horizon.rollTo(t)) return;
    for (const auto& [id, r] : robots) {
      table.release(id);
      for (const auto& piece : r.pieces) reserve(piece);
      reserve(r.itinerary);
    }
    // Who keeps its plan in a conflict of o and r: a robot that can no longer
    // change (fixed, or the conflict is with what it is committed to: it is
    // parked there, driving in), then a held robot, then the higher rank.
    const auto wins = [&](const RobotRecord& o, const RobotRecord& r) {
      if (o.fixed()) return true;
      if (plansMeet(r.itinerary, committed(o, t))) return true;
      if (plansMeet(o.itinerary, committed(r, t))) return false;
      const bool o_held = o.status == RobotStatus::Held;
      const bool r_held = r.status == RobotStatus::Held;
      if (o_held != r_held) return o_held;
      return rank(o) < rank(r);
    };
    std::map<Rank, Work> queue;
    for (const auto& [id, r] : robots) {
      if (r.fixed()) continue;
      for (const Conflict& c : conflictsWith(r.itinerary)) {
        bool yields = c.kind == ConflictKind::Closure;
        for (std::size_t i = 1; i < c.robots.size() && !yields; ++i) {
          const auto found = robots.find(c.robots[i]);
          yields = found != robots.end() && wins(found->second, r);
        }
        if (!yields) continue;
        Work w;
        w.why = text.withinWindow(id, c);
        w.trigger = c;
        w.has_trigger = true;
        queue.emplace(rank(r), w);
        break;
      }
    }
    for (const auto& [key, work] : queue) {
      table.release(key.second);
      reserve(committed(robots.at(key.second), t));
    }
    processQueue(queue, t, nullptr, &result, nullptr, false);
    retryHeld(t, &result);
  }

  /// A stopped robot (its fault cleared, or stranded behind one) carries on:
  /// on open track it drives into the station ahead once that is free (still
  /// stranded if it is held for good), then it is re-coordinated from there;
  /// with no plan it stands and those it blocks go around it.
  void resume(RobotRecord& r, Time now, EventResult& result, const std::string& reason, bool own) {
    const RobotId id = r.request.robot;
    r.priority = r.request.priority;
    r.status = RobotStatus::Planned;
    r.stranded_by = -1;
    table.release(id);
    const Time arrival_before = kInfiniteTime;  // stopped: no arrival while faulted
    Anchor anchor;
    std::vector<StationIndex> route = r.intended_route;
    if (!r.stopped_on_segment) {
      const Position p = position(r, now);
      anchor = p.anchor;
      anchor.earliest_departure = std::max(now, anchor.earliest_departure);
      const std::size_t k = anchor.prefix.size();
      if (route.size() > k && route[k] == anchor.station) {
        route.erase(route.begin(), route.begin() + static_cast<std::ptrdiff_t>(k));
      } else {
        route = {anchor.station};
      }
    } else {
      // It drives on into the station it was heading for, once that is free;
      // until its rear is in that zone the segment stays closed for others.
      // A robot that has stood on the segment through a fault cannot wait
      // there for a held robot ahead to be retried at the next roll.
      const auto free_at = firstFreeArrival(r.stop_next, now + r.stop_remaining,
                                            r.stop_next == r.request.goal, /*held_for_good=*/true);
      if (!free_at) {
        const timing::Itinerary piece = r.itinerary;
        stuckOnSegment(r, piece, r.stop_segment, r.stop_next, r.stop_time, r.stop_closure_from,
                         r.stop_remaining, &result, reason);
        return;
      }
      const Time arrive = *free_at;
      timing::Closure rest;
      rest.resource = timing::Closure::Resource::Segment;
      rest.index = r.stop_segment;
      rest.from = r.stop_closure_from;
      rest.until = arrive + model.bodyLag(timing::PassKind::Straight);
      rest.cause = id;
      table.addClosure(rest);
      r.pieces.push_back(r.itinerary);
      anchor.station = r.stop_next;
      anchor.t_in = arrive;
      anchor.earliest_departure = arrive;
      anchor.release = r.request.release_time;
      r.itinerary = holdAt(r, anchor);
      r.stopped_on_segment = false;
    }
    if (route.empty() || route.front() != anchor.station) route = {anchor.station};
    if (route.size() < 2 && anchor.station != r.request.goal) {
      const auto classic = dijkstra->fastest(anchor.station, r.request.goal);
      if (classic) route = classic.stations;
    }
    const timing::Itinerary initial = unobstructed(r, anchor, route);
    RobotChange change;
    change.robot = id;
    change.what = RobotChange::What::Resumed;
    change.why = text.carriesOn(reason, own, anchor.station);
    change.arrival_before = arrival_before;
    if (anchor.station == r.request.goal) {
      // Stopped at its goal: it simply stays parked there.
      r.itinerary = holdAt(r, anchor);
      r.strategy = Strategy::Forced;
      change.strategy = Strategy::Forced;
      reserve(r.itinerary);
      change.arrival_after = r.itinerary.arrival;
      result.changes.push_back(change);
      return;
    }
    auto [decision, chosen] = decide(r, anchor, route, initial, Conflict{}, change.why);
    if (decision.chosen == Strategy::Hold) {
      r.status = RobotStatus::Held;
      r.strategy = Strategy::Hold;
      r.intended_route = route;
      r.itinerary = holdAt(r, anchor);
      change.what = RobotChange::What::Held;
    } else {
      r.itinerary = chosen;
      r.strategy = decision.chosen;
      r.intended_route = chosen.route();
    }
    change.strategy = r.strategy;
    change.arrival_after = r.itinerary.arrival;
    change.decision = decision;
    result.changes.push_back(change);
    if (r.status == RobotStatus::Held) {
      // Its hold may block others: re-coordinate them around it.
      std::map<Rank, Work> queue;
      for (const Conflict& c : conflictsWith(r.itinerary)) {
        for (std::size_t i = 1; i < c.robots.size(); ++i) {
          const auto found = robots.find(c.robots[i]);
          if (found == robots.end() || found->second.fixed()) continue;
          Work w;
          w.why = text.standsInTheWay(id, anchor.station, /*on_route=*/false);
          queue.emplace(rank(found->second), w);
        }
      }
      reserve(r.itinerary);
      for (const auto& [key, work] : queue) {
        table.release(key.second);
        reserve(committed(robots.at(key.second), now));
      }
      processQueue(queue, now, nullptr, &result, nullptr, false);
    } else {
      reserve(r.itinerary);
    }
  }

  /// The tentative plan of an event's robot meets the fleet: decide who yields
  /// and re-coordinate them (robotLate, addRequest).
  void applyTentative(RobotRecord& x, const timing::Itinerary& tentative, Time t,
                      EventResult& result, const std::string& what_happened) {
    const RobotId id = x.request.robot;
    table.release(id);
    x.itinerary = tentative;
    x.intended_route = tentative.route();
    const timing::Itinerary fixed_part = committed(x, t);
    std::map<Rank, Work> queue;
    std::vector<timing::Itinerary> involved{tentative};
    std::set<RobotId> involved_ids{id};
    const auto involve = [&](RobotId other) {
      const auto found = robots.find(other);
      if (found != robots.end() && involved_ids.insert(other).second) {
        involved.push_back(found->second.itinerary);
      }
    };
    // 1. Whoever meets its fixed part must change, whatever the priority.
    for (const Conflict& c : conflictsWith(fixed_part)) {
      for (std::size_t i = 1; i < c.robots.size(); ++i) {
        const auto found = robots.find(c.robots[i]);
        if (found == robots.end() || found->second.fixed()) continue;
        involve(c.robots[i]);
        if (queue.count(rank(found->second))) continue;
        Work w;
        w.why = text.meetsEventRobot(found->first, c, id, what_happened);
        w.trigger = c;
        w.has_trigger = true;
        queue.emplace(rank(found->second), w);
      }
    }
    // 2. The rest of its plan: the priority rule.
    bool yields = false;
    Conflict yield_trigger;
    std::vector<std::pair<RobotId, Conflict>> lower;
    for (const Conflict& c : conflictsWith(tentative)) {
      bool other_wins = c.kind == ConflictKind::Closure;
      for (std::size_t i = 1; i < c.robots.size(); ++i) {
        const auto found = robots.find(c.robots[i]);
        if (found == robots.end()) continue;
        const RobotRecord& o = found->second;
        involve(o.request.robot);
        if (queue.count(rank(o))) continue;  // it changes anyway
        if (o.fixed() || o.status == RobotStatus::Held || rank(o) < rank(x) ||
            plansMeet(tentative, committed(o, t))) {
          other_wins = true;
        } else {
          lower.emplace_back(o.request.robot, c);
        }
      }
      if (other_wins && !yields) {
        yields = true;
        yield_trigger = c;
      }
    }
    if (yields) {
      Work w;
      w.why = describeConflict(id, yield_trigger);
      w.trigger = yield_trigger;
      w.has_trigger = true;
      queue.emplace(rank(x), w);
    } else {
      for (const auto& [other, c] : lower) {
        const RobotRecord& o = robots.at(other);
        if (queue.count(rank(o))) continue;
        Work w;
        w.why = text.yieldsToEventRobot(other, c, id, what_happened);
        w.trigger = c;
        w.has_trigger = true;
        queue.emplace(rank(o), w);
      }
    }
    result.conflicts_before = detectAll(involved);
    for (const auto& [key, work] : queue) {
      if (key.second == id) continue;
      table.release(key.second);
      reserve(committed(robots.at(key.second), t));
    }
    reserve(yields ? fixed_part : tentative);
    processQueue(queue, t, nullptr, &result, nullptr, false);
    retryHeld(t, &result);
    finish(result);
  }
};

// ---------------------------------------------------------- Coordinator ----

Coordinator::Coordinator(const track::TrackMap& map, const track::Kinematics& kinematics,
                         CoordinatorOptions options)
    : state_(std::make_unique<State>(map, kinematics, options)) {
  if (!(options.horizon_s > 0.0)) {
    throw std::invalid_argument("[Coordinator] horizon_s must be > 0 (+inf for whole plans), got " +
                                std::to_string(options.horizon_s));
  }
}
Coordinator::~Coordinator() = default;
Coordinator::Coordinator(const Coordinator& other)
    : state_(std::make_unique<State>(*other.state_)) {}
Coordinator& Coordinator::operator=(const Coordinator& other) {
  if (this != &other) state_ = std::make_unique<State>(*other.state_);
  return *this;
}
Coordinator::Coordinator(Coordinator&&) noexcept = default;
Coordinator& Coordinator::operator=(Coordinator&&) noexcept = default;

CoordinationReport Coordinator::coordinate(const std::vector<Request>& requests) {
  State& s = *state_;
  s.robots.clear();
  s.table = reservation::ReservationTable(*s.map, s.kinematics);
  s.now = -kInfiniteTime;
  std::unordered_set<StationIndex> starts;
  for (const Request& q : requests) {
    if (q.start >= s.map->stationCount() || q.goal >= s.map->stationCount()) {
      throw std::out_of_range("[Coordinator::coordinate] robot " + std::to_string(q.robot) +
                              ": start or goal outside the map");
    }
    if (q.priority < 1) {
      throw std::invalid_argument("[Coordinator::coordinate] robot " + std::to_string(q.robot) +
                                  ": priority must be >= 1 (0 is for faults)");
    }
    if (!std::isfinite(q.release_time)) {
      throw std::invalid_argument("[Coordinator::coordinate] robot " + std::to_string(q.robot) +
                                  ": release must be finite");
    }
    if (s.robots.count(q.robot)) {
      throw std::invalid_argument("[Coordinator::coordinate] duplicate robot id " + std::to_string(q.robot));
    }
    if (!starts.insert(q.start).second) {
      throw std::invalid_argument("[Coordinator::coordinate] two robots start at station " + s.sid(q.start));
    }
    RobotRecord r;
    r.request = q;
    r.priority = q.priority;
    s.robots.emplace(q.robot, std::move(r));
  }

  // With a horizon the first window starts at the earliest release.
  Time first = kInfiniteTime;
  for (const Request& q : requests) first = std::min(first, q.release_time);
  s.horizon.restartAt(first);

  // Before: each robot on its classic route, no regard to the others.
  CoordinationReport report;
  std::vector<std::vector<StationIndex>> routes;
  for (auto& [id, r] : s.robots) {
    const auto classic = s.dijkstra->fastest(r.request.start, r.request.goal);
    if (!classic) {
      r.status = RobotStatus::NoRoute;
      r.strategy = Strategy::Hold;
      r.itinerary.robot = id;
      r.itinerary.priority = r.request.priority;
      r.itinerary.visits = {{r.request.start, r.request.release_time, kInfiniteTime}};
      continue;
    }
    r.intended_route = classic.stations;
    routes.push_back(classic.stations);
  }
  s.ensurePlanner(routes);
  for (auto& [id, r] : s.robots) {
    if (r.status != RobotStatus::NoRoute) {
      r.itinerary = s.unobstructed(r, s.startAnchor(r), r.intended_route);
    } else {
      s.fill(r.itinerary, r.request.release_time);
    }
    report.before.push_back(r.itinerary);
    report.strategy[id] = r.status == RobotStatus::NoRoute ? Strategy::Hold : Strategy::Initial;
  }
  report.conflicts_before = s.detector.detect(report.before);

  // Every robot stands at its start from its release: those windows are fixed.
  std::map<State::Rank, State::Work> queue;
  for (auto& [id, r] : s.robots) {
    if (r.status == RobotStatus::NoRoute) {
      s.reserve(r.itinerary);
      continue;
    }
    s.reserve(s.startWindow(r));
    queue.emplace(s.rank(r), State::Work{});
  }
  s.processQueue(queue, -kInfiniteTime, &report.decisions, nullptr, &report.strategy, true);
  // Held robots get one more try, planned after everyone.
  for (auto& [id, r] : s.robots) {
    if (r.status != RobotStatus::Held) continue;
    s.table.release(id);
    auto [decision, chosen] = s.decide(r, s.startAnchor(r), r.intended_route, r.itinerary,
                                       Conflict{}, internal::EventMessages::retriedAfterBlocked());
    if (decision.chosen != Strategy::Hold) {
      r.itinerary = chosen;
      r.status = RobotStatus::Planned;
      r.strategy = decision.chosen;
      r.intended_route = chosen.route();
      report.strategy[id] = decision.chosen;
      report.decisions.push_back(decision);
    }
    s.reserve(r.itinerary);
  }
  report.replans = report.decisions.size();
  report.after = itineraries();
  report.conflicts_after = s.detectAll(report.after);
  return report;
}

void Coordinator::adopt(const std::vector<AdoptedRobot>& robots, Time now) {
  State& s = *state_;
  const auto fail = [](RobotId id, const std::string& what) {
    throw std::invalid_argument("[Coordinator::adopt] robot " + std::to_string(id) + ": " + what);
  };
  if (!std::isfinite(now)) throw std::invalid_argument("[Coordinator::adopt] now must be finite");
  std::map<RobotId, RobotRecord> records;
  std::vector<std::vector<StationIndex>> routes;
  std::vector<timing::Itinerary> plans;
  for (const AdoptedRobot& a : robots) {
    const Request& q = a.request;
    const timing::Itinerary& it = a.itinerary;
    if (q.start >= s.map->stationCount() || q.goal >= s.map->stationCount()) {
      throw std::out_of_range("[Coordinator::adopt] robot " + std::to_string(q.robot) +
                              ": start or goal outside the map");
    }
    for (const timing::Visit& v : it.visits) {
      if (v.station >= s.map->stationCount()) {
        throw std::out_of_range("[Coordinator::adopt] robot " + std::to_string(q.robot) +
                                ": a visit outside the map");
      }
    }
    if (q.priority < 1) fail(q.robot, "priority must be >= 1 (0 is for faults)");
    if (!std::isfinite(q.release_time)) fail(q.robot, "release must be finite");
    if (records.count(q.robot)) fail(q.robot, "duplicate robot id");
    if (it.empty()) fail(q.robot, "empty itinerary");
    if (it.start() != q.start) fail(q.robot, "the itinerary does not start at its start");
    if (it.visits.back().t_out != kInfiniteTime) fail(q.robot, "the itinerary does not end open-ended");
    if (a.status == RobotStatus::Planned) {
      if (it.goal() != q.goal) fail(q.robot, "a planned itinerary must end at its goal");
    } else if (a.status != RobotStatus::Held && a.status != RobotStatus::NoRoute) {
      fail(q.robot, std::string("cannot adopt a robot that is ") + toString(a.status));
    }
    RobotRecord r;
    r.request = q;
    r.priority = q.priority;
    r.status = a.status;
    r.strategy = a.status == RobotStatus::Planned ? Strategy::Initial : Strategy::Hold;
    r.itinerary = it;
    if (a.status == RobotStatus::Planned) r.intended_route = it.route();
    routes.push_back(it.route());
    plans.push_back(it);
    records.emplace(q.robot, std::move(r));
  }
  // Conflicts are looked for in the new state (its window, its held robots);
  // the old one comes back when there are any.
  reservation::ReservationTable table(*s.map, s.kinematics);
  internal::HorizonPolicy horizon = s.horizon;
  horizon.restartAt(now);
  std::swap(s.robots, records);
  std::swap(s.table, table);
  std::swap(s.horizon, horizon);
  const auto conflicts = s.detectAll(plans);
  if (!conflicts.empty()) {
    std::swap(s.robots, records);
    std::swap(s.table, table);
    std::swap(s.horizon, horizon);
    throw std::invalid_argument("[Coordinator::adopt] the plans conflict: " +
                                conflicts.front().describe(*s.map) +
                                (conflicts.size() > 1 ? " (and " + std::to_string(conflicts.size() - 1) +
                                                            " more)"
                                                      : ""));
  }
  s.now = now;
  s.ensurePlanner(routes);
  for (const auto& [id, r] : s.robots) s.reserve(r.itinerary);
}

EventResult Coordinator::robotLate(RobotId robot, StationIndex where, Duration delay,
                                   std::optional<Time> now) {
  State& s = *state_;
  RobotRecord& x = s.record(robot, "robotLate");
  if (x.status != RobotStatus::Planned) {
    throw std::invalid_argument("[Coordinator::robotLate] robot " + std::to_string(robot) + " is " +
                                toString(x.status) + ", not underway");
  }
  if (!(delay > 0.0) || !std::isfinite(delay)) {
    throw std::invalid_argument("[Coordinator::robotLate] delay must be finite and > 0");
  }
  const auto& visits = x.itinerary.visits;
  std::size_t w = visits.size();
  for (std::size_t i = 0; i + 1 < visits.size(); ++i) {
    // The first visit of `where` still ahead (a route may pass a station twice).
    if (visits[i].station == where && (now ? visits[i].t_out >= *now : visits[i].t_in >= s.now)) {
      w = i;
      break;
    }
  }
  if (w == visits.size()) {
    throw std::invalid_argument("[Coordinator::robotLate] station " +
                                (where < s.map->stationCount() ? s.sid(where) : std::to_string(where)) +
                                " is not on robot " + std::to_string(robot) +
                                "'s remaining route (before its goal)");
  }
  const Time t = now.value_or(visits[w].t_in);
  if (s.position(x, t).index != w) {
    throw std::invalid_argument("[Coordinator::robotLate] at " + fmt(t) + " s robot " +
                                std::to_string(robot) + " is not at, nor driving into, station " +
                                s.sid(where));
  }
  s.advance(t, "robotLate");
  EventResult result;
  result.event = s.text.lateEvent(robot, where, delay, t);
  result.time = t;
  // Tentative: the same plan, leaving `where` `delay` later.
  timing::Itinerary tentative = x.itinerary;
  tentative.visits[w].t_out += delay;
  for (std::size_t i = w + 1; i < tentative.visits.size(); ++i) {
    tentative.visits[i].t_in += delay;
    if (tentative.visits[i].t_out != kInfiniteTime) tentative.visits[i].t_out += delay;
  }
  s.fill(tentative, x.request.release_time);
  x.late_station = where;
  x.late_until = x.itinerary.visits[w].t_out + delay;
  RobotChange change;
  change.robot = robot;
  change.what = RobotChange::What::Delayed;
  change.why = s.text.lateChange(where, delay);
  change.strategy = Strategy::Forced;
  change.arrival_before = x.itinerary.arrival;
  change.arrival_after = tentative.arrival;
  result.changes.push_back(change);
  x.strategy = Strategy::Forced;
  s.applyTentative(x, tentative, t, result, s.text.lateHappened(where));
  for (RobotChange& c : result.changes) {
    if (c.robot == robot) c.arrival_after = s.robots.at(robot).itinerary.arrival;
  }
  return result;
}

EventResult Coordinator::robotFault(RobotId robot, Time now) {
  State& s = *state_;
  RobotRecord& x = s.record(robot, "robotFault");
  if (x.status == RobotStatus::Faulted) {
    throw std::invalid_argument("[Coordinator::robotFault] robot " + std::to_string(robot) +
                                " is already faulted");
  }
  s.advance(now, "robotFault");
  EventResult result;
  result.event = s.text.faultEvent(robot, now);
  result.time = now;
  const Time arrival_before = x.itinerary.arrival;
  if (x.status == RobotStatus::Stranded) {
    // Already stopped: it is now a fault of its own (its closures stay).
    x.status = RobotStatus::Faulted;
    x.priority = 0;
    x.stranded_by = -1;
    return result;
  }
  State::Stop stop = s.stopAt(x, now);
  s.table.removeClosures(robot);  // a stop on a segment before: its closure is redone
  x.itinerary = stop.itinerary;
  x.status = RobotStatus::Faulted;
  x.priority = 0;
  x.strategy = Strategy::Forced;
  x.late_station = kNoStation;
  s.table.release(robot);
  s.reserve(x.itinerary);
  std::map<State::Rank, State::Work> queue;
  std::vector<timing::Itinerary> involved{x.itinerary};
  for (const auto& closure : stop.closures) {
    s.table.addClosure(closure);
    for (const RobotId other : s.robotsMeeting(closure)) {
      const auto found = s.robots.find(other);
      if (found == s.robots.end() || found->second.fixed()) continue;
      if (queue.count(s.rank(found->second))) continue;
      State::Work w;
      w.why = s.text.crossesFault(closure, robot);
      queue.emplace(s.rank(found->second), w);
      involved.push_back(found->second.itinerary);
    }
  }
  // Anyone else meeting the stopped robot itself (its open-ended hold).
  for (const Conflict& c : s.conflictsWith(x.itinerary)) {
    for (std::size_t i = 1; i < c.robots.size(); ++i) {
      const auto found = s.robots.find(c.robots[i]);
      if (found == s.robots.end() || found->second.fixed()) continue;
      if (queue.count(s.rank(found->second))) continue;
      State::Work w;
      w.why = s.text.drivesThroughStopped(robot, c);
      queue.emplace(s.rank(found->second), w);
      involved.push_back(found->second.itinerary);
    }
  }
  result.conflicts_before = s.detectAll(involved);
  RobotChange change;
  change.robot = robot;
  change.what = RobotChange::What::Faulted;
  change.why = s.text.faultChange(stop.closures);
  change.strategy = Strategy::Forced;
  change.arrival_before = arrival_before;
  change.arrival_after = kInfiniteTime;
  result.changes.push_back(change);
  for (const auto& [key, work] : queue) {
    s.table.release(key.second);
    s.reserve(s.committed(s.robots.at(key.second), now));
  }
  s.processQueue(queue, now, nullptr, &result, nullptr, false);
  s.retryHeld(now, &result);
  s.finish(result);
  return result;
}

EventResult Coordinator::faultCleared(RobotId robot, Time now) {
  State& s = *state_;
  RobotRecord& x = s.record(robot, "faultCleared");
  if (x.status != RobotStatus::Faulted) {
    throw std::invalid_argument("[Coordinator::faultCleared] robot " + std::to_string(robot) +
                                " is not faulted");
  }
  s.advance(now, "faultCleared");
  EventResult result;
  result.event = s.text.faultClearedEvent(robot, now);
  result.time = now;
  s.table.removeClosures(robot);
  // The robot, then those stranded behind it, in the order they stand.
  std::vector<RobotId> resume{robot};
  for (auto& [id, r] : s.robots) {
    if (r.status == RobotStatus::Stranded && r.stranded_by == robot) resume.push_back(id);
  }
  std::sort(resume.begin() + 1, resume.end(), [&](RobotId a, RobotId b) {
    return s.robots.at(a).stop_remaining < s.robots.at(b).stop_remaining;
  });
  for (const RobotId id : resume) {
    if (id != robot) s.table.removeClosures(id);
    s.resume(s.robots.at(id), now, result,
             id == robot ? s.text.faultCause() : s.text.faultOfOtherCleared(robot),
             id == robot);
  }
  s.retryHeld(now, &result);
  s.finish(result);
  return result;
}

EventResult Coordinator::advanceHorizon(Time now) {
  State& s = *state_;
  s.advance(now, "advanceHorizon");
  EventResult result;
  result.time = now;
  s.rollWindow(now, result);
  result.event = s.text.horizonEvent(s.horizon.windowed(), s.horizon.end(), now);
  s.finish(result);
  return result;
}

EventResult Coordinator::addRequest(const Request& request, Time now) {
  State& s = *state_;
  if (request.start >= s.map->stationCount() || request.goal >= s.map->stationCount()) {
    throw std::out_of_range("[Coordinator::addRequest] start or goal outside the map");
  }
  if (request.priority < 1 || !std::isfinite(request.release_time)) {
    throw std::invalid_argument("[Coordinator::addRequest] priority must be >= 1, release finite");
  }
  s.advance(now, "addRequest");
  s.ensurePlanner();
  EventResult result;
  result.event = s.text.requestEvent(request.robot, request.start, request.goal, now);
  result.time = now;
  const Time release = std::max(now, request.release_time);
  const auto existing = s.robots.find(request.robot);
  timing::Itinerary tentative;
  RobotChange change;
  change.robot = request.robot;
  change.what = RobotChange::What::Added;
  change.strategy = Strategy::Initial;
  if (existing != s.robots.end()) {
    RobotRecord& r = existing->second;
    const auto& visits = r.itinerary.visits;
    if (r.status != RobotStatus::Planned || visits.empty() ||
        visits.back().t_out != kInfiniteTime || visits.back().station != request.start) {
      throw std::invalid_argument("[Coordinator::addRequest] robot " + std::to_string(request.robot) +
                                  " is not parked at station " + s.sid(request.start));
    }
    if (r.itinerary.arrival > release) {
      throw std::invalid_argument("[Coordinator::addRequest] robot " + std::to_string(request.robot) +
                                  " is still underway at " + fmt(release) + " s");
    }
    change.arrival_before = r.itinerary.arrival;
    change.why = s.text.newTaskChange(request.start);
    // It sets off again: the parked window becomes a pass, the itinerary goes on.
    Request continued = request;
    continued.release_time = release;
    r.request = continued;
    r.priority = continued.priority;
    r.late_station = kNoStation;
    Anchor anchor;
    anchor.prefix.assign(visits.begin(), visits.end() - 1);
    anchor.station = request.start;
    anchor.t_in = visits.back().t_in;
    anchor.earliest_departure = release;
    anchor.release = release;
    const auto classic = s.dijkstra->fastest(request.start, request.goal);
    if (!classic) {
      throw std::invalid_argument("[Coordinator::addRequest] no route from station " +
                                  s.sid(request.start) + " to " + s.sid(request.goal));
    }
    tentative = s.unobstructed(r, anchor, classic.stations);
    // The plan runs from its anchor; the earlier past stays in the prefix.
    r.strategy = Strategy::Initial;
    s.applyTentative(r, tentative, now, result, s.text.newTaskHappened());
  } else {
    const auto classic = s.dijkstra->fastest(request.start, request.goal);
    if (!classic) {
      throw std::invalid_argument("[Coordinator::addRequest] no route from station " +
                                  s.sid(request.start) + " to " + s.sid(request.goal));
    }
    const auto permanent = s.table.permanentHold(request.start);
    if (permanent && permanent->t_in <= release) {
      throw std::invalid_argument("[Coordinator::addRequest] station " + s.sid(request.start) +
                                  " is taken by robot " + std::to_string(permanent->robot));
    }
    RobotRecord r;
    r.request = request;
    r.request.release_time = release;
    r.priority = request.priority;
    r.intended_route = classic.stations;
    auto& inserted = s.robots.emplace(request.robot, std::move(r)).first->second;
    tentative = s.unobstructed(inserted, s.startAnchor(inserted), classic.stations);
    change.why = s.text.appearsChange(request.start, release);
    change.arrival_before = kInfiniteTime;
    result.changes.push_back(change);
    s.applyTentative(inserted, tentative, now, result, s.text.addedHappened());
    for (RobotChange& c : result.changes) {
      if (c.robot == request.robot) c.arrival_after = inserted.itinerary.arrival;
    }
    return result;
  }
  change.arrival_after = s.robots.at(request.robot).itinerary.arrival;
  result.changes.insert(result.changes.begin(), change);
  return result;
}

EventResult Coordinator::removeRobot(RobotId robot, Time now) {
  State& s = *state_;
  RobotRecord& x = s.record(robot, "removeRobot");
  s.advance(now, "removeRobot");
  EventResult result;
  result.event = s.text.removedEvent(robot, now);
  result.time = now;
  RobotChange change;
  change.robot = robot;
  change.what = RobotChange::What::Removed;
  change.why = s.text.removedChange();
  change.arrival_before = x.itinerary.arrival;
  s.table.release(robot);
  s.table.removeClosures(robot);
  s.robots.erase(robot);
  result.changes.push_back(change);
  s.retryHeld(now, &result);
  s.finish(result);
  return result;
}

std::vector<timing::Itinerary> Coordinator::itineraries() const {
  std::vector<timing::Itinerary> out;
  for (const auto& [id, r] : state_->robots) {
    out.insert(out.end(), r.pieces.begin(), r.pieces.end());
    out.push_back(r.itinerary);
  }
  return out;
}

const timing::Itinerary& Coordinator::itinerary(RobotId robot) const {
  return state_->record(robot, "itinerary").itinerary;
}
const std::vector<timing::Closure>& Coordinator::closures() const { return state_->table.closures(); }
RobotStatus Coordinator::status(RobotId robot) const { return state_->record(robot, "status").status; }
int Coordinator::priority(RobotId robot) const { return state_->record(robot, "priority").priority; }
Strategy Coordinator::strategy(RobotId robot) const { return state_->record(robot, "strategy").strategy; }
const Request& Coordinator::request(RobotId robot) const {
  return state_->record(robot, "request").request;
}
std::vector<RobotId> Coordinator::robots() const {
  std::vector<RobotId> ids;
  for (const auto& [id, r] : state_->robots) ids.push_back(id);
  return ids;
}
const reservation::ReservationTable& Coordinator::table() const { return state_->table; }
common::Time Coordinator::now() const { return state_->now; }
common::Time Coordinator::horizonEnd() const { return state_->horizon.end(); }
const track::TrackMap& Coordinator::map() const { return *state_->map; }
const track::Kinematics& Coordinator::kinematics() const { return state_->kinematics; }

}  // namespace rail_planner::coordination
