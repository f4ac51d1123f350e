#include "rail_planner/timing/order_retiming.hpp"

#include <algorithm>
#include <cmath>
#include <deque>
#include <stdexcept>

#include "rail_planner/timing/pass_order.hpp"
#include "rail_planner/timing/route_timing.hpp"

namespace rail_planner::timing {

using common::Duration;
using common::kInfiniteTime;
using common::StationIndex;
using common::Time;

namespace {

// Opposite occupancies of a segment must not touch (the validator's rule).
constexpr Duration kOppositeMargin = 1e-6;
// A push smaller than this is rounding in a plan that already keeps the order.
constexpr Duration kPushEpsilon = 1e-7;
// How far a plan's windows may be from its route's Table 1 windows.
constexpr Duration kTimingTolerance = 1e-6;
// The coordinator's boundary slack for "its front has left the zone".
constexpr Duration kBoundarySlack = 1e-6;

struct Edge {
  std::size_t to;
  Duration weight;  // D(to) >= D(from) + weight
};

// One plan as the graph sees it: its departures lo .. hi - 1 (from the
// first visit not over by now to the last one in the order's window).
struct PlanNodes {
  std::vector<PassKind> pass;  // visits lo .. hi (hi: while there is one)
  std::vector<Duration> gap;   // segments lo .. hi - 1
  std::size_t lo = 0;
  std::size_t hi = 0;
  std::size_t first = 0;       // node of departure lo
  bool fixed = false;
};

}  // namespace

OrderRetiming retimeAlongPassOrder(const track::TrackMap& map, const WindowModel& model,
                                   const std::vector<Itinerary>& plans, const LateVisit& late,
                                   const RetimingLimits& limits) {
  const std::string where = "[retimeAlongPassOrder] ";
  if (late.itinerary >= plans.size() || late.visit + 1 >= plans[late.itinerary].visits.size() ||
      plans[late.itinerary].visits[late.visit].t_out == kInfiniteTime) {
    throw std::invalid_argument(where + "the late visit is not a visit with a departure");
  }
  if (!(late.delay > 0.0) || !std::isfinite(late.delay)) {
    throw std::invalid_argument(where + "the delay must be finite and > 0");
  }
  if (!limits.fixed.empty() && limits.fixed.size() != plans.size()) {
    throw std::invalid_argument(where + "one fixed flag per plan, or none");
  }
  const track::Kinematics& kinematics = model.kinematics();
  OrderRetiming result;

  // Nodes: the departures, at their planned times. Those over by now can
  // never move (nor can a push through them: it would be caught as past),
  // and beyond the window nothing is ordered, so neither is a node.
  std::vector<PlanNodes> info(plans.size());
  std::vector<std::size_t> cut(plans.size(), 0);  // visits in the order's window
  std::size_t nodes = 0;
  for (std::size_t i = 0; i < plans.size(); ++i) {
    const auto& visits = plans[i].visits;
    PlanNodes& p = info[i];
    p.first = nodes;
    p.fixed = !limits.fixed.empty() && limits.fixed[i];
    if (visits.empty()) continue;
    if (visits.back().t_out != kInfiniteTime) p.fixed = true;
    while (p.lo + 1 < visits.size() && visits[p.lo].t_out < limits.now) ++p.lo;
    while (cut[i] < visits.size() && visits[cut[i]].t_in <= limits.order_until) ++cut[i];
    p.hi = std::max(p.lo, std::min(visits.size() - 1, cut[i]));
    // The late robot's own departures up to the late one (beyond the window they only shift).
    if (i == late.itinerary) p.hi = std::max(p.hi, std::min(visits.size() - 1, late.visit + 1));
    if (p.hi == p.lo) continue;
    const auto route = plans[i].route();
    p.pass.resize(visits.size());
    p.gap.resize(visits.size() - 1);
    for (std::size_t k = p.lo; k <= p.hi && k < visits.size(); ++k) p.pass[k] = passKindAt(map, kinematics, route, k);
    for (std::size_t k = p.lo; k < p.hi; ++k) {
      const auto segment = map.findSegment(route[k], route[k + 1]);
      if (!segment) throw std::invalid_argument(where + "a plan has stations that are not joined");
      p.gap[k] = model.segmentGap(map.segment(*segment).length_m);
      // The Table 1 windows of its route (else it is fixed: e.g. a piece after a stop).
      const Duration held = visits[k].t_out - visits[k].t_in;
      if (!(held >= model.passDuration(p.pass[k]) - kTimingTolerance) ||
          std::abs(visits[k + 1].t_in - (visits[k].t_out + p.gap[k])) > kTimingTolerance) {
        p.fixed = true;
      }
    }
    nodes += p.hi - p.lo;
  }
  const PlanNodes& late_plan = info[late.itinerary];
  if (late_plan.fixed) {
    result.reason = "the late robot's plan cannot be retimed";
    return result;
  }
  if (late.visit < late_plan.lo || late.visit >= late_plan.hi) {
    result.reason = "the late visit is over or beyond the order's window";
    return result;
  }
  std::vector<Time> planned(nodes);
  std::vector<std::size_t> owner(nodes);
  for (std::size_t i = 0; i < plans.size(); ++i) {
    for (std::size_t k = info[i].lo; k < info[i].hi; ++k) {
      planned[info[i].first + k - info[i].lo] = plans[i].visits[k].t_out;
      owner[info[i].first + k - info[i].lo] = i;
    }
  }
  const auto node = [&](std::size_t i, std::size_t k) { return info[i].first + k - info[i].lo; };
  const auto lag = [&](std::size_t i, std::size_t k) { return model.bodyLag(info[i].pass[k]); };

  std::vector<std::vector<Edge>> out(nodes);
  // A departure that must stay before a fixed time: the visit after it there
  // began at a time that cannot move (a robot standing at its first station
  // since then, or driving into the station already).
  std::vector<Time> latest(nodes, kInfiniteTime);
  // Own route: the next departure at least the gap and the next pass later.
  for (std::size_t i = 0; i < plans.size(); ++i) {
    for (std::size_t k = info[i].lo + 1; k < info[i].hi; ++k) {
      out[node(i, k - 1)].push_back({node(i, k), info[i].gap[k - 1] + model.passDuration(info[i].pass[k])});
    }
  }
  // Stations: the visit before (by t_in, among the visits in the order).
  // Visits over by now head each station's order and are left out of it.
  {
    std::vector<Itinerary> in_order(plans.size());
    for (std::size_t i = 0; i < plans.size(); ++i) {
      in_order[i].robot = plans[i].robot;
      if (info[i].lo < cut[i]) {
        in_order[i].visits.assign(plans[i].visits.begin() + static_cast<std::ptrdiff_t>(info[i].lo),
                                  plans[i].visits.begin() + static_cast<std::ptrdiff_t>(cut[i]));
      }
    }
    const auto before = stationPassOrder(in_order);
    for (std::size_t i = 0; i < before.size(); ++i) {
      for (std::size_t n = 0; n < before[i].size(); ++n) {
        if (!before[i][n]) continue;
        const std::size_t k = n + info[i].lo;
        const std::size_t j = before[i][n]->itinerary;
        const std::size_t kj = before[i][n]->visit + info[j].lo;
        if (kj + 1 >= plans[j].visits.size()) continue;  // it never leaves: the plan has nobody after it
        if (k == info[i].lo) {
          latest[node(j, kj)] = std::min(latest[node(j, kj)], plans[i].visits[k].t_in);
          continue;
        }
        // i's front enters no earlier than j's rear leaves: D_i(k-1) + gap >= D_j(kj).
        out[node(j, kj)].push_back({node(i, k - 1), -info[i].gap[k - 1]});
      }
    }
  }
  // Segments: the traversals in entry order.
  for (const SegmentPasses& passes : segmentPassOrder(map, model, plans, limits.order_until, limits.now)) {
    const int capacity = kinematics.segmentCapacity(map.segment(passes.segment).length_m);
    const auto& seq = passes.traversals;
    for (std::size_t n = 1; n < seq.size(); ++n) {
      const auto [x, kx] = std::pair{seq[n - 1].itinerary, seq[n - 1].visit};
      const auto [y, ky] = std::pair{seq[n].itinerary, seq[n].visit};
      const bool same = plans[x].visits[kx].station == plans[y].visits[ky].station;
      const Duration weight = same ? std::max(lag(x, kx + 1) - lag(y, ky + 1), lag(y, ky) - lag(x, kx))
                                   : info[x].gap[kx] + lag(x, kx + 1) + lag(y, ky) + kOppositeMargin;
      out[node(x, kx)].push_back({node(y, ky), weight});
      if (same && n >= static_cast<std::size_t>(capacity)) {
        const auto& c = seq[n - static_cast<std::size_t>(capacity)];
        if (plans[c.itinerary].visits[c.visit].station == plans[y].visits[ky].station) {
          out[node(c.itinerary, c.visit)].push_back(
              {node(y, ky), info[c.itinerary].gap[c.visit] + lag(c.itinerary, c.visit + 1) + lag(y, ky)});
        }
      }
    }
  }

  // Earliest start from the late departure only: pushes along the edges.
  std::vector<Time> time = planned;
  const std::size_t start = node(late.itinerary, late.visit);
  time[start] = planned[start] + late.delay;
  std::deque<std::size_t> work{start};
  std::vector<char> queued(nodes, 0);
  queued[start] = 1;
  std::size_t steps = 0;
  const std::size_t step_limit = 64 * (nodes + 1) + 1024;
  while (!work.empty()) {
    const std::size_t u = work.front();
    work.pop_front();
    queued[u] = 0;
    if (++steps > step_limit) {
      result.reason = "the pass order does not settle (a cycle in the order)";
      return result;
    }
    for (const Edge& e : out[u]) {
      const Time t = time[u] + e.weight;
      if (!(t > time[e.to] + kPushEpsilon)) continue;
      const std::size_t i = owner[e.to];
      const std::size_t k = e.to - info[i].first + info[i].lo;
      if (info[i].fixed) {
        result.reason = "robot " + std::to_string(plans[i].robot) + " cannot change its plan";
        return result;
      }
      if (planned[e.to] - lag(i, k) <= limits.now + kBoundarySlack) {
        result.reason = "robot " + std::to_string(plans[i].robot) + " has already left station " +
                        std::to_string(map.station(plans[i].visits[k].station).id);
        return result;
      }
      time[e.to] = t;
      if (!queued[e.to]) {
        queued[e.to] = 1;
        work.push_back(e.to);
      }
    }
  }
  for (std::size_t v = 0; v < nodes; ++v) {
    if (time[v] != planned[v] && time[v] > latest[v] + kPushEpsilon) {
      result.reason = "robot " + std::to_string(plans[owner[v]].robot) + " would still be in a zone another robot stands in";
      return result;
    }
  }

  // The changed plans through computeRouteTiming with the waits found
  // (outside the nodes, the planned waits: the past, and beyond the window).
  std::vector<std::size_t> changed;
  for (std::size_t v = 0; v < nodes; ++v) {
    if (time[v] != planned[v] && (changed.empty() || changed.back() != owner[v])) changed.push_back(owner[v]);
  }
  std::stable_partition(changed.begin(), changed.end(), [&](std::size_t i) { return i == late.itinerary; });
  for (const std::size_t i : changed) {
    const Itinerary& old = plans[i];
    const PlanNodes& p = info[i];
    const auto route = old.route();
    std::vector<Duration> waits(route.size(), 0.0);
    Time t_in = old.visits[0].t_in;
    std::size_t first_moved = route.size();
    for (std::size_t k = 0; k + 1 < route.size(); ++k) {
      const bool is_node = k >= p.lo && k < p.hi;
      const PassKind kind = is_node ? p.pass[k] : passKindAt(map, kinematics, route, k);
      if (is_node) {
        if (first_moved == route.size() && time[node(i, k)] != planned[node(i, k)]) first_moved = k;
        waits[k] = std::max(0.0, time[node(i, k)] - t_in - model.passDuration(kind));
      } else {
        waits[k] = std::max(0.0, old.visits[k].t_out - old.visits[k].t_in - model.passDuration(kind));
      }
      const auto segment = map.findSegment(route[k], route[k + 1]);
      t_in += waits[k] + model.passDuration(kind) + model.segmentGap(map.segment(*segment).length_m);
    }
    const RouteTiming timed = computeRouteTiming(map, model, route, old.visits[0].t_in, waits, true);
    // What it keeps must be what it planned (else its windows are not its route's Table 1 windows).
    for (std::size_t k = 0; k <= first_moved && k < route.size(); ++k) {
      if (std::abs(timed.stations[k].t_in - old.visits[k].t_in) > kTimingTolerance ||
          (k < first_moved && std::abs(timed.stations[k].t_out - old.visits[k].t_out) > kTimingTolerance)) {
        result.reason = "robot " + std::to_string(old.robot) + "'s plan cannot be retimed";
        result.changed.clear();
        result.itineraries.clear();
        return result;
      }
    }
    Itinerary it = old;
    for (std::size_t k = first_moved; k < route.size(); ++k) {
      it.visits[k].t_in = k == first_moved ? old.visits[k].t_in : timed.stations[k].t_in;
      it.visits[k].t_out = timed.stations[k].t_out;
    }
    it.departure = it.visits.front().t_out;
    it.arrival = timed.arrival;
    it.travel_time = old.travel_time + (timed.arrival - old.arrival);
    it.waiting = old.waiting + (timed.arrival - old.arrival);
    it.distance_m = timed.distance_m;
    it.turns = timed.turns;
    result.itineraries.push_back(std::move(it));
  }
  result.changed = std::move(changed);
  result.feasible = true;
  return result;
}

}  // namespace rail_planner::timing
