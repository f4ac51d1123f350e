#include "rail_planner/planning/time_window_planner.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>

#include "planning/internal/arc_bounds.hpp"
#include "planning/internal/goal_bounds.hpp"
#include "planning/internal/search_containers.hpp"
#include "planning/internal/search_graph.hpp"

namespace rail_planner::planning {

using common::Duration;
using common::kInfiniteTime;
using common::StationIndex;
using common::Time;

const char* toString(PlanStatus status) {
  switch (status) {
    case PlanStatus::Success: return "success";
    case PlanStatus::NoPath: return "no_path";
    case PlanStatus::GoalBlocked: return "goal_blocked";
    case PlanStatus::StartBlocked: return "start_blocked";
    case PlanStatus::WindowInfeasible: return "window_infeasible";
    case PlanStatus::Timeout: return "timeout";
    case PlanStatus::Interrupted: return "interrupted";
  }
  return "no_path";
}

namespace {

bool sameKinematics(const track::Kinematics& a, const track::Kinematics& b) {
  return a.straight_speed_mps == b.straight_speed_mps && a.turn_speed_mps == b.turn_speed_mps &&
         a.station_zone_m == b.station_zone_m && a.robot_length_m == b.robot_length_m &&
         a.max_robots_per_segment == b.max_robots_per_segment &&
         a.turn_angle_deg == b.turn_angle_deg;
}

constexpr std::uint32_t kNone = std::numeric_limits<std::uint32_t>::max();

// Pass classes of a label: how the robot will pass the station it arrived at.
constexpr std::uint8_t kStraight = 0;
constexpr std::uint8_t kTurn = 1;
constexpr std::uint8_t kGoal = 2;   // pulls in and parks: terminal
constexpr std::uint8_t kStart = 3;  // stands at the start (no arrival arc)

}  // namespace

// ------------------------------------------------------------ Configuration --

TimeWindowPlanner::Configuration::Configuration(const track::TrackMap& map,
                                                const track::Kinematics& kinematics,
                                                PlannerWeights weights, Heuristic heuristic)
    : map_(&map), model_(kinematics), weights_(std::move(weights)), heuristic_(heuristic) {
  const double minimum = kinematics.minimumSegmentLength();
  for (const track::Segment& segment : map.segments()) {
    if (segment.length_m < minimum) {
      std::ostringstream message;
      message << "[TimeWindowPlanner::Configuration] segment " << map.station(segment.a).id << "-"
              << map.station(segment.b).id << " is " << segment.length_m
              << " m, shorter than L_a + L_n = " << minimum << " m (ERRATA 5)";
      throw std::invalid_argument(message.str());
    }
  }
  if (!weights_.occupancy.empty()) {
    if (weights_.occupancy.size() != map.stationCount()) {
      throw std::invalid_argument(
          "[TimeWindowPlanner::Configuration] occupancy must have one entry per station");
    }
    for (const double f : weights_.occupancy) {
      if (!std::isfinite(f) || f < 0.0) {
        throw std::invalid_argument(
            "[TimeWindowPlanner::Configuration] occupancy entries must be finite and >= 0");
      }
    }
  }
  if (!std::isfinite(weights_.distance_weight) || weights_.distance_weight < 0.0 ||
      !std::isfinite(weights_.turn_weight) || weights_.turn_weight < 0.0) {
    throw std::invalid_argument(
        "[TimeWindowPlanner::Configuration] distance_weight and turn_weight must be finite and >= 0");
  }
  graph_ = std::make_shared<const internal::SearchGraph>(
      internal::buildSearchGraph(map, model_, weights_.occupancy));
}

// ----------------------------------------------------------------- the search --

struct TimeWindowPlanner::Impl {
  struct Label {
    Time t_in;
    double cost2;     // distance_weight · weighted distance + turn_weight · turns
    double weighted;  // eq. (8)
    double distance;
    std::uint32_t parent;
    std::uint32_t gap;   // safe interval index at the station
    std::uint32_t in_arc;
    StationIndex station;
    std::int32_t turns;
    std::uint8_t cls;
    bool closed;
  };
  struct HeapEntry {
    double f1;
    double f2;
    Time g;
    std::uint32_t label;
  };
  // The best entry first: lower f1, then lower f2, then later t_in (deeper
  // first), then the older label.
  struct Better {
    bool operator()(const HeapEntry& a, const HeapEntry& b) const {
      if (a.f1 != b.f1) return a.f1 < b.f1;
      if (a.f2 != b.f2) return a.f2 < b.f2;
      if (a.g != b.g) return a.g > b.g;
      return a.label < b.label;
    }
  };

  Impl(Configuration configuration, std::size_t cache_capacity, std::size_t arc_cache_capacity)
      : config(std::move(configuration)),
        graph(config.graph_),
        cache(*graph, config.kinematics().straight_speed_mps,
              std::min(0.0, config.windowModel().turnPass() - config.windowModel().straightPass()),
              cache_capacity),
        arc_cache(*graph, config.windowModel().straightPass(), config.windowModel().turnPass(),
                  config.windowModel().goalEntry(), arc_cache_capacity),
        arc_mode(config.heuristic() == Heuristic::Arcs) {
    const auto& model = config.windowModel();
    pass[kStraight] = model.straightPass();
    pass[kTurn] = model.turnPass();
    pass[kGoal] = model.goalEntry();
    pass[kStart] = model.startExit();
    lag_straight = model.bodyLag(timing::PassKind::Straight);
    lag_turn = model.bodyLag(timing::PassKind::Turn);
    const double delta = std::min(0.0, pass[kTurn] - pass[kStraight]);
    // h(p, class) = h_routing(p) + t_e + (pass(class) − t_s − δ): the routing
    // table charges every move L/v_s + δ; a state knows its own pass.
    bonus[kStraight] = pass[kStraight] - pass[kStraight] - delta;
    bonus[kTurn] = pass[kTurn] - pass[kStraight] - delta;
    bonus[kGoal] = 0.0;
    bonus[kStart] = 0.0;
    min_pass = std::min(pass[kStraight], pass[kTurn]);
    // On a 4-connected lattice where every heading change is a turn, each
    // turn still needed costs at least t_g − t_s more than the table says.
    turn_extra = pass[kTurn] - pass[kStraight];
    use_turn_bound = graph->lattice && turn_extra > 0.0 &&
                     config.kinematics().turn_angle_deg < 90.0;
    // Without any turning pass (MAPF mode, turn_angle_deg = 180) every state
    // at a station behaves the same whichever arc it came by: key the labels
    // by station then, which cuts the states by the station degree.
    station_keyed = std::all_of(graph->arc_classes.begin(), graph->arc_classes.end(),
                                [](std::uint8_t c) { return (c & 2) == 0; });
  }

  Configuration config;
  std::shared_ptr<const internal::SearchGraph> graph;
  internal::GoalBoundCache cache;
  internal::ArcBoundCache arc_cache;
  bool arc_mode = false;
  double pass[4];
  double bonus[4];
  double lag_straight;
  double lag_turn;
  bool station_keyed = false;
  const std::vector<double> empty_bounds;
  double min_pass = 0.0;  // min(t_s, t_g)
  double turn_extra = 0.0;  // t_g − t_s
  bool use_turn_bound = false;

  // Reused between calls: no allocation per expansion once warm.
  std::vector<Label> labels;
  internal::QuaternaryHeap<HeapEntry, Better> heap;
  internal::LabelIndex index;  // (node, safe interval) -> label
  std::vector<std::uint32_t> chain;

  void beginQuery() {
    labels.clear();
    heap.clear();
    index.clear();
  }

  void push(std::uint32_t label, double f1, double f2) {
    heap.push(HeapEntry{f1, f2, labels[label].t_in, label});
  }

  Result plan(const Request& request, const reservation::ReservationTable& table,
              const Options& options);
  timing::Itinerary reconstruct(const Request& request, Time since, std::uint32_t terminal);
};

TimeWindowPlanner::Result TimeWindowPlanner::Impl::plan(const Request& request,
                                                        const reservation::ReservationTable& table,
                                                        const Options& options) {
  const track::TrackMap& map = *config.map_;
  if (request.start >= map.stationCount() || request.goal >= map.stationCount()) {
    throw std::out_of_range("[TimeWindowPlanner::plan] start or goal index out of range");
  }
  if (!std::isfinite(request.release_time)) {
    throw std::invalid_argument("[TimeWindowPlanner::plan] release_time must be finite");
  }
  const Time since = request.standing_since.value_or(request.release_time);
  if (!std::isfinite(since) || since > request.release_time) {
    throw std::invalid_argument(
        "[TimeWindowPlanner::plan] standing_since must be finite and not after release_time");
  }
  if (std::isnan(request.deadline)) {
    throw std::invalid_argument("[TimeWindowPlanner::plan] deadline is NaN");
  }
  if (&table.map() != &map || !sameKinematics(table.windowModel().kinematics(), config.kinematics())) {
    throw std::invalid_argument(
        "[TimeWindowPlanner::plan] the reservation table is for another map or other kinematics");
  }

  Result result;
  const auto fail = [&result](PlanStatus status, std::string message) {
    result.status = status;
    result.message = std::move(message);
    return result;
  };

  // Station mode: h = the station table; arc mode: R = the per-arc table
  // (only one of them is built).
  const StationIndex start = request.start;
  const StationIndex goal = request.goal;
  // The station table is cheap (breadth-first on uniform tracks) and gives
  // the tie-break's distance bound, so arc mode builds it too.
  const internal::GoalBoundCache::Bounds h = cache.get(goal);
  const std::vector<double>& R = arc_mode ? arc_cache.get(goal) : empty_bounds;
  const bool reachable = h[start] != kInfiniteTime;
  if (!reachable) {
    return fail(PlanStatus::NoPath, "the track joins no route from the start to the goal");
  }
  if (const auto hold = table.permanentHold(goal)) {
    return fail(PlanStatus::GoalBlocked, "the goal is held for ever by robot " +
                                             std::to_string(hold->robot));
  }
  const auto start_gap = table.gapContaining(start, since);
  if (!start_gap) {
    return fail(PlanStatus::StartBlocked, "the start is held by another robot at the start time");
  }
  const reservation::SafeInterval start_interval = table.gap(start, *start_gap);
  if (start == goal && start_interval.end == kInfiniteTime) {
    result.status = PlanStatus::Success;
    timing::Itinerary& itinerary = result.itinerary;
    itinerary.robot = request.robot;
    itinerary.priority = request.priority;
    itinerary.visits.push_back(timing::Visit{start, since, kInfiniteTime});
    itinerary.departure = request.release_time;
    itinerary.arrival = request.release_time;
    return result;
  }
  const Time leave_min = request.release_time + pass[kStart];
  if (start_interval.end < leave_min) {
    return fail(PlanStatus::StartBlocked,
                "another robot comes into the start before this one can leave it");
  }

  beginQuery();
  const internal::SearchGraph& g = *graph;
  const double distance_weight = config.weights().distance_weight;
  const double turn_weight = config.weights().turn_weight;
  const double v_s = config.kinematics().straight_speed_mps;
  const double t_e = pass[kGoal];
  // The tie-break cost's bound: v_s · (the station table) is a distance lower bound.
  const auto h2 = [&](StationIndex s) { return distance_weight * v_s * h[s]; };

  labels.push_back(Label{since, 0.0, 0.0, 0.0, kNone, static_cast<std::uint32_t>(*start_gap), kNone,
                         start, 0, kStart, false});
  // The robot parks in the goal's last safe interval, so it arrives no
  // earlier than that interval's start + t_e, however close it is: a second
  // lower bound on every state's arrival. max() of it and t_in + h is still
  // monotone along every path, so A* stays exact; when another robot passes
  // the goal late, the states before then tie at this bound and the search
  // runs straight to the goal to wait there instead of trying everything
  // that could arrive earlier.
  const Time goal_free = table.gap(goal, table.gapCount(goal) - 1).start + t_e;
  push(0, std::max(since + h[start] + t_e, goal_free), h2(start));
  std::uint32_t best_goal = kNone;
  std::size_t pruned_by_deadline = 0;
  // With a finite deadline relax() counts the arrivals it prunes by it (the
  // failure message says so) before it looks at the label, so the skip below
  // would change that count: it is used without a deadline only.
  const bool skip_settled = request.deadline == kInfiniteTime;

  using Clock = std::chrono::steady_clock;
  const bool timed = std::isfinite(options.time_limit_s);
  const auto clock_deadline =
      timed ? Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                 std::chrono::duration<double>(std::max(0.0, options.time_limit_s)))
            : Clock::time_point::max();

  // Creates or improves the label of (node, gap) at station p; returns nothing.
  const auto relax = [&](std::uint32_t node, std::uint32_t gap_index, StationIndex p,
                         std::uint32_t in_arc, std::uint8_t cls, Time t_in, std::uint32_t parent,
                         double weighted, double distance, std::int32_t turns) {
    const double cost2 = distance_weight * weighted + turn_weight * turns;
    double bound;
    if (arc_mode) {
      bound = t_in + (cls == kGoal ? t_e : arc_cache.classBound(R, in_arc, cls == kTurn));
    } else {
      bound = t_in + h[p] + t_e + bonus[cls];
    }
    if (use_turn_bound && !arc_mode) {
      // The pass at p is straight (class S) or one of the turns (class T).
      const int turns_after = g.turnsStillNeeded(p, g.arc_heading[in_arc], goal);
      bound += turn_extra * (cls == kTurn ? std::max(0, turns_after - 1) : turns_after);
    }
    const double f1 = std::max(bound, goal_free);
    if (f1 > request.deadline) {
      ++pruned_by_deadline;
      return;
    }
    std::uint32_t& slot = index.findOrAdd((static_cast<std::uint64_t>(node) << 32) | gap_index);
    if (slot != internal::LabelIndex::kAbsent) {
      Label& label = labels[slot];
      if (label.closed) return;
      if (t_in < label.t_in || (t_in == label.t_in && cost2 < label.cost2)) {
        label.t_in = t_in;
        label.cost2 = cost2;
        label.weighted = weighted;
        label.distance = distance;
        label.turns = turns;
        label.parent = parent;
        push(slot, f1, cost2 + h2(p));
        ++result.generated;
      }
      return;
    }
    const auto fresh = static_cast<std::uint32_t>(labels.size());
    slot = fresh;
    labels.push_back(Label{t_in, cost2, weighted, distance, parent, gap_index, in_arc, p, turns,
                           cls, false});
    push(fresh, f1, cost2 + h2(p));
    ++result.generated;
  };

  while (!heap.empty()) {
    const HeapEntry entry = heap.pop();
    Label& current = labels[entry.label];
    if (current.closed || entry.g != current.t_in) continue;  // stale
    if (current.cls == kGoal) {
      result.status = PlanStatus::Success;
      result.itinerary = reconstruct(request, since, entry.label);
      return result;
    }
    current.closed = true;
    ++result.expansions;
    if ((result.expansions & 127) == 0) {
      if (options.interrupt_flag != nullptr && options.interrupt_flag->load(std::memory_order_relaxed)) {
        return fail(PlanStatus::Interrupted, "interrupted");
      }
      if (timed && Clock::now() > clock_deadline) {
        return fail(PlanStatus::Timeout, "time limit reached");
      }
    }
    if (options.max_expansions != 0 && result.expansions >= options.max_expansions) {
      return fail(PlanStatus::Timeout, "expansion limit reached");
    }

    const std::uint32_t label_index = entry.label;
    const StationIndex q = current.station;
    const Time t_in_q = current.t_in;
    const std::uint8_t cls_q = current.cls;
    const std::uint32_t in_arc = current.in_arc;
    const double weighted_q = current.weighted;
    const double distance_q = current.distance;
    const std::int32_t turns_q = current.turns;
    const Time gap_end_q = table.gap(q, current.gap).end;
    const std::uint32_t first = g.arc_begin[q];
    const std::uint32_t last = g.arc_begin[q + 1];
    const std::uint8_t* turn_row =
        cls_q == kStart ? nullptr : g.turn_flag.data() + g.turn_offset[in_arc];

    for (std::uint32_t b = first; b < last; ++b) {
      if (g.arc_allowed[b] == 0) continue;  // never against a one-way segment
      double lag_q;
      Time t_out_min;
      bool turn_here = false;
      if (cls_q == kStart) {
        lag_q = lag_straight;
        t_out_min = leave_min;
      } else {
        turn_here = turn_row[b - first] != 0;
        if (turn_here != (cls_q == kTurn)) continue;
        lag_q = turn_here ? lag_turn : lag_straight;
        t_out_min = t_in_q + pass[cls_q];
      }
      if (t_out_min > gap_end_q) continue;
      const StationIndex p = g.arc_target[b];
      if (h[p] == kInfiniteTime) continue;
      const double gap_time = g.arc_gap[b];
      const common::SegmentIndex segment = g.arc_segment[b];
      const Time tin_lo = t_out_min + gap_time;
      const Time tin_hi = gap_end_q + gap_time;
      const std::uint8_t classes = g.arc_classes[b] | (p == goal ? 4 : 0);
      const double weighted_p = weighted_q + g.arc_weighted[b];
      const double distance_p = distance_q + g.arc_length[b];
      const std::int32_t turns_p = turns_q + (turn_here ? 1 : 0);
      const std::size_t gap_count = table.gapCount(p);
      // One binary search per arc: the first interval that can hold the
      // shorter of the two passes (each class skips what it cannot use).
      const std::size_t first_gap =
          gap_count == 1 ? 0 : table.firstGapEndingAfter(p, tin_lo + min_pass);

      for (std::uint8_t cls_p = 0; cls_p < 3; ++cls_p) {
        if ((classes & (1u << cls_p)) == 0) continue;
        const double lag_p = cls_p == kTurn ? lag_turn : lag_straight;
        const double pass_min = pass[cls_p];
        const Duration occupancy = lag_q + gap_time + lag_p;
        std::size_t i = cls_p == kGoal ? gap_count - 1 : first_gap;
        for (; i < gap_count; ++i) {
          const reservation::SafeInterval interval = table.gap(p, i);
          if (interval.start > tin_hi || interval.start == kInfiniteTime) break;
          const Time lo = std::max(tin_lo, interval.start);
          const Time hi = std::min(tin_hi, interval.end - pass_min);
          if (lo > hi) continue;
          const Time enter_lo = lo - gap_time - lag_q;
          if (cls_p != kGoal && skip_settled) {
            // The segment query is the costly part; ask it only when its
            // answer could change the label of (p, interval i). relax() does
            // nothing for a closed label, nor for one that arrived strictly
            // before the earliest t_in the query could give (enter >=
            // enter_lo, and the rounded sums are monotone, so t_in_p >=
            // t_in_min). On saturated tracks this skips about 40 % of the
            // queries; the labels, and so the search, are the same.
            const std::uint32_t known = index.find(
                (static_cast<std::uint64_t>(station_keyed ? p : 2 * b + cls_p) << 32) | i);
            if (known != internal::LabelIndex::kAbsent) {
              const Label& label = labels[known];
              const Time t_in_min = enter_lo + lag_q + gap_time;
              if (label.closed || label.t_in < t_in_min) continue;
            }
          }
          const auto enter = table.earliestSegmentEntry(segment, q, enter_lo,
                                                        hi - gap_time - lag_q, occupancy);
          if (!enter) continue;
          const Time t_in_p = *enter + lag_q + gap_time;
          if (cls_p == kGoal) {
            const double cost2 = distance_weight * weighted_p + turn_weight * turns_p;
            const Time arrival = t_in_p + t_e;
            if (arrival > request.deadline) {
              ++pruned_by_deadline;
              continue;
            }
            if (best_goal != kNone) {
              const Label& best = labels[best_goal];
              if (best.t_in < t_in_p || (best.t_in == t_in_p && best.cost2 <= cost2)) continue;
            }
            best_goal = static_cast<std::uint32_t>(labels.size());
            labels.push_back(Label{t_in_p, cost2, weighted_p, distance_p, label_index,
                                   static_cast<std::uint32_t>(i), b, p, turns_p, kGoal, false});
            push(best_goal, arrival, cost2);
            ++result.generated;
          } else {
            relax(station_keyed ? p : 2 * b + cls_p, static_cast<std::uint32_t>(i), p, b, cls_p,
                  t_in_p, label_index,
                  weighted_p, distance_p, turns_p);
          }
        }
      }
    }
  }
  if (pruned_by_deadline > 0) {
    return fail(PlanStatus::WindowInfeasible, "no conflict-free arrival before the deadline");
  }
  return fail(PlanStatus::WindowInfeasible,
              "routes exist, but the reservations leave no conflict-free time windows");
}

timing::Itinerary TimeWindowPlanner::Impl::reconstruct(const Request& request, Time since,
                                                       std::uint32_t terminal) {
  const internal::SearchGraph& g = *graph;
  chain.clear();
  for (std::uint32_t l = terminal; l != kNone; l = labels[l].parent) chain.push_back(l);
  std::reverse(chain.begin(), chain.end());

  timing::Itinerary itinerary;
  itinerary.robot = request.robot;
  itinerary.priority = request.priority;
  itinerary.visits.reserve(chain.size());
  Duration waiting = 0.0;
  for (std::size_t i = 0; i < chain.size(); ++i) {
    const Label& label = labels[chain[i]];
    timing::Visit visit;
    visit.station = label.station;
    visit.t_in = i == 0 ? since : label.t_in;
    if (i + 1 < chain.size()) {
      const Label& next = labels[chain[i + 1]];
      visit.t_out = next.t_in - g.arc_gap[next.in_arc];
      waiting += std::max(0.0, visit.t_out - visit.t_in - pass[label.cls]);
    } else {
      visit.t_out = kInfiniteTime;
    }
    itinerary.visits.push_back(visit);
  }
  const Label& goal_label = labels[terminal];
  itinerary.departure = itinerary.visits.front().t_out;
  itinerary.arrival = goal_label.t_in + pass[kGoal];
  itinerary.travel_time = itinerary.arrival - request.release_time;
  itinerary.waiting = std::max(0.0, waiting - (request.release_time - since));
  itinerary.distance_m = goal_label.distance;
  itinerary.weighted_distance = goal_label.weighted;
  itinerary.turns = goal_label.turns;
  return itinerary;
}

// ------------------------------------------------------------------- facade --

namespace {
std::size_t defaultCacheCapacity(std::size_t entries) {
  // At most 8 bytes an entry (station or arc; 4 for stations on uniform tracks).
  const std::size_t bytes_per_table = std::max<std::size_t>(1, entries) * sizeof(double);
  const std::size_t budget = std::size_t{256} << 20;
  return std::clamp<std::size_t>(budget / bytes_per_table, 8, 4096);
}
}  // namespace

TimeWindowPlanner::TimeWindowPlanner(Configuration configuration, std::size_t goal_cache_capacity) {
  const std::size_t capacity =
      goal_cache_capacity == 0 ? defaultCacheCapacity(configuration.map().stationCount()) : goal_cache_capacity;
  const std::size_t arc_capacity =
      goal_cache_capacity == 0 ? defaultCacheCapacity(2 * configuration.map().segmentCount()) : goal_cache_capacity;
  impl_ = std::make_unique<Impl>(std::move(configuration), capacity, arc_capacity);
}

TimeWindowPlanner::~TimeWindowPlanner() = default;
TimeWindowPlanner::TimeWindowPlanner(TimeWindowPlanner&&) noexcept = default;
TimeWindowPlanner& TimeWindowPlanner::operator=(TimeWindowPlanner&&) noexcept = default;

const TimeWindowPlanner::Configuration& TimeWindowPlanner::configuration() const {
  return impl_->config;
}

TimeWindowPlanner::Result TimeWindowPlanner::plan(const Request& request,
                                                  const reservation::ReservationTable& reservations,
                                                  const Options& options) {
  return impl_->plan(request, reservations, options);
}

TimeWindowPlanner::Result TimeWindowPlanner::plan(const Request& request,
                                                  const reservation::ReservationTable& reservations) {
  return impl_->plan(request, reservations, Options{});
}

Duration TimeWindowPlanner::lowerBound(StationIndex station, StationIndex goal) {
  if (station >= impl_->config.map().stationCount()) {
    throw std::out_of_range("[TimeWindowPlanner::lowerBound] station index out of range");
  }
  if (impl_->arc_mode) {
    const auto& bound = impl_->arc_cache.get(goal);
    return impl_->arc_cache.stationBound(bound, station, goal);
  }
  const Duration h = impl_->cache.get(goal)[station];
  return h == kInfiniteTime ? kInfiniteTime : h + impl_->pass[kGoal];
}

void TimeWindowPlanner::clearGoalCache() {
  impl_->cache.clear();
  impl_->arc_cache.clear();
}

}  // namespace rail_planner::planning
