// The cascade's last resort: the config-space fallback (issue 15) and the
// standing knots it unties (issue 14 item 3). See Cascade::jointFallback().
//
// Why joint replanning rather than timed obstacles: the config-space solver
// works in steps and knows no time, so another robot's timed reservations
// (it drives through a station between two instants) cannot be obstacles in
// its search; only what stands for good can (a faulted or stranded robot,
// closed track, a robot parked where it will stay). So the robots that
// stand for good outside the joint set are fixed obstacles (parked stations,
// closed segments), and every other robot keeps its reservations: the joint
// plan is checked against the table, and a robot whose plan it meets joins
// the set, which is solved again (up to joint_max_searches). What is taken
// never meets anyone outside the set, so those keep their plans bit for bit.
#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <stdexcept>

#include "coordination/internal/cascade.hpp"
#include "coordination/internal/knots.hpp"
#include "rail_planner/planning/config_space_solver.hpp"
#include "rail_planner/planning/config_space_timing.hpp"
#include "rail_planner/timing/route_timing.hpp"

namespace rail_planner::coordination::internal {

using common::kInfiniteTime;
using common::RobotId;
using common::SegmentIndex;
using common::StationIndex;
using common::Time;

namespace {

/// Searches after which the joint set takes in the whole fleet.
constexpr std::size_t kWholeFleetAfter = 3;

/// The stations of a shortest path (by hops) from `from` to `to` over the
/// stations not blocked and the segments not closed; empty when none.
std::vector<StationIndex> hopPath(const track::TrackMap& map, StationIndex from, StationIndex to,
                                  const std::vector<char>& blocked, const std::vector<char>& closed) {
  std::vector<StationIndex> parent(map.stationCount(), common::kNoStation);
  std::vector<StationIndex> queue{from};
  parent[from] = from;
  for (std::size_t head = 0; head < queue.size() && parent[to] == common::kNoStation; ++head) {
    for (const track::Adjacent& a : map.neighbours(queue[head])) {
      if (!a.drivable || closed[a.segment] || blocked[a.station] || parent[a.station] != common::kNoStation) {
        continue;
      }
      parent[a.station] = queue[head];
      queue.push_back(a.station);
    }
  }
  if (parent[to] == common::kNoStation) return {};
  std::vector<StationIndex> path{to};
  while (path.back() != from) path.push_back(parent[path.back()]);
  std::reverse(path.begin(), path.end());
  return path;
}

bool sameVisits(const std::vector<timing::Visit>& a, const std::vector<timing::Visit>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (a[i].station != b[i].station || a[i].t_in != b[i].t_in || a[i].t_out != b[i].t_out) return false;
  }
  return true;
}

}  // namespace

void Cascade::jointFallback(EventContext& cx) {
  if (!f_.options.joint_fallback) return;
  const Time t = cx.time();
  const bool initial = cx.isInitial();
  const track::TrackMap& map = *f_.map;
  std::vector<RobotId> held;
  for (const auto& [id, r] : f_.robots) {
    if (r.status == RobotStatus::Held && !r.itinerary.empty()) held.push_back(id);
  }
  if (held.empty()) return;
  FallbackFigures fig;
  fig.runs = 1;
  fig.held_before = held.size();
  // Where everyone is, and what stands for good.
  std::map<RobotId, Position> where;
  for (const auto& [id, r] : f_.robots) {
    if (r.fixed() || r.itinerary.empty()) continue;
    where[id] = initial ? Position{0, f_.startAnchor(r), r.request.release_time, r.itinerary.visits.size() == 1}
                        : f_.position(r, t);
  }
  // A held robot still on its way to where it stands (it clears the way to
  // a spur) is taken from there: what it drives until then is fixed
  // (conflict-free already), and a robot following it into the station it
  // is in now does not share its start. Not when another robot is taken at
  // a station of that drive: that one stands there from the joint plan's
  // start on, and the fixed drive would pass it. That is another robot at
  // its stand, at a station it passes on the way, or in front of it at the
  // station it is in now (one it follows in); the stations of such drives
  // are kept from the robots moved on below for the same reason.
  std::vector<int> anchored(map.stationCount(), 0);
  std::vector<char> driven_to_stand(map.stationCount(), 0);
  for (const auto& [id, p] : where) ++anchored[p.anchor.station];
  const auto followsIn = [&](RobotId id, const Position& p) {
    if (anchored[p.anchor.station] < 2) return false;
    for (const auto& [other, q] : where) {
      if (other != id && q.anchor.station == p.anchor.station && q.anchor.t_in < p.anchor.t_in) return true;
    }
    return false;
  };
  for (auto& [id, p] : where) {
    const RobotRecord& r = f_.robots.at(id);
    const auto& visits = r.itinerary.visits;
    if (initial || r.status != RobotStatus::Held || p.at_goal || visits.back().t_out != kInfiniteTime ||
        anchored[visits.back().station] > 0 || followsIn(id, p)) {
      continue;
    }
    bool passes_another = false;
    for (std::size_t k = p.index + 1; k + 1 < visits.size() && !passes_another; ++k) {
      passes_another = anchored[visits[k].station] > 0;
    }
    if (passes_another) continue;
    for (std::size_t k = p.index + 1; k < visits.size(); ++k) driven_to_stand[visits[k].station] = 1;
    --anchored[p.anchor.station];
    p.index = visits.size() - 1;
    p.at_goal = true;
    p.anchor.prefix.assign(visits.begin(), visits.end() - 1);
    p.anchor.station = visits.back().station;
    p.anchor.t_in = visits.back().t_in;
    p.anchor.earliest_departure = std::max(p.anchor.earliest_departure, visits.back().t_in);
    p.commit_until = kInfiniteTime;
    ++anchored[p.anchor.station];
  }
  // Two robots at one station: the one in front (its front still in the
  // zone) and one driving in behind it. The one in front is taken at its
  // next station instead, as it drives there now (once, when that is free).
  {
    std::map<StationIndex, std::vector<RobotId>> at;
    for (const auto& [id, p] : where) at[p.anchor.station].push_back(id);
    for (const auto& [station, ids] : at) {
      if (ids.size() < 2) continue;
      RobotId front = ids.front();
      for (const RobotId id : ids) {
        if (where.at(id).anchor.t_in < where.at(front).anchor.t_in) front = id;
      }
      Position& p = where.at(front);
      const auto& visits = f_.robots.at(front).itinerary.visits;
      const std::size_t next = p.anchor.prefix.size() + 1;
      if (p.at_goal || next >= visits.size() || at.count(visits[next].station) ||
          driven_to_stand[visits[next].station]) {
        continue;
      }
      p.index = next;
      p.at_goal = next + 1 == visits.size();
      p.anchor.prefix.assign(visits.begin(), visits.begin() + static_cast<std::ptrdiff_t>(next));
      p.anchor.station = visits[next].station;
      p.anchor.t_in = visits[next].t_in;
      p.anchor.earliest_departure = std::max(p.anchor.earliest_departure, visits[next].t_in);
    }
  }
  std::vector<char> fixed_station(map.stationCount(), 0);
  std::vector<char> closed(map.segmentCount(), 0);
  for (const auto& [id, r] : f_.robots) {
    if (!r.fixed() || r.itinerary.empty()) continue;
    if (r.itinerary.visits.back().t_out == kInfiniteTime) fixed_station[r.itinerary.visits.back().station] = 1;
  }
  // Closures that end (a robot driving on into the station it stopped
  // before) are not obstacles: the joint plan starts after them.
  Time closures_end = -kInfiniteTime;
  for (const timing::Closure& c : f_.table.closures()) {
    if (!(c.until > t)) continue;
    if (c.until != kInfiniteTime) {
      closures_end = std::max(closures_end, c.until);
      continue;
    }
    if (c.resource == timing::Closure::Resource::Station) {
      fixed_station[c.index] = 1;
    } else {
      closed[c.index] = 1;
    }
  }
  // A robot standing (at the last visit of its plan, open-ended) at a station.
  std::map<StationIndex, RobotId> standing;
  for (const auto& [id, p] : where) {
    const auto& r = f_.robots.at(id);
    if (p.at_goal && r.itinerary.visits.back().t_out == kInfiniteTime) standing[p.anchor.station] = id;
  }

  // Who waits on whom: a held robot on each robot standing on its way.
  WaitsOn waits_on;
  std::set<RobotId> joint;
  for (const RobotId u : held) {
    const RobotRecord& r = f_.robots.at(u);
    const StationIndex from = where.at(u).anchor.station;
    if (fixed_station[r.request.goal]) continue;  // its goal is shut while a fault lasts
    const auto path = hopPath(map, from, r.request.goal, fixed_station, closed);
    if (path.empty()) continue;
    joint.insert(u);
    auto& targets = waits_on[u];
    for (std::size_t k = 1; k < path.size(); ++k) {
      const auto found = standing.find(path[k]);
      if (found == standing.end() || found->second == u) continue;
      targets.push_back(found->second);
      joint.insert(found->second);
    }
  }
  const auto knots = findKnots(waits_on);
  fig.knots_found = knots.size();
  if (joint.empty()) {
    fig.last_status = "no held robot can reach its goal while track is closed";
    cx.result.fallback += fig;
    f_.fallback_totals += fig;
    return;
  }

  // Solve, check against the table, grow the set by whoever the plan meets.
  std::map<RobotId, timing::Itinerary> taken;
  int widened = 0;
  for (std::size_t search = 0; search < std::max<std::size_t>(1, f_.options.joint_max_searches); ++search) {
    // Distinct goals: of two robots with one goal, the higher rank keeps it.
    std::vector<RobotId> ids(joint.begin(), joint.end());
    std::sort(ids.begin(), ids.end(), [&](RobotId a, RobotId b) { return f_.rank(a) < f_.rank(b); });
    std::vector<RobotId> members;
    std::set<StationIndex> goals_taken;
    std::set<StationIndex> starts_taken;
    for (const RobotId id : ids) {
      const RobotRecord& r = f_.robots.at(id);
      const StationIndex start = where.at(id).anchor.station;
      const StationIndex goal = r.request.goal;
      if (fixed_station[goal] || fixed_station[start] || !goals_taken.insert(goal).second ||
          !starts_taken.insert(start).second) {
        continue;
      }
      members.push_back(id);
    }
    // Robots standing outside the set hold their stations; those on a
    // member's goal join it (once: a robot dropped above stays in place,
    // and a member whose goal it holds waits for a later call).
    std::set<RobotId> member_set(members.begin(), members.end());
    std::vector<StationIndex> parked;
    std::vector<char> is_parked(map.stationCount(), 0);
    bool grew = false;
    for (StationIndex s = 0; s < map.stationCount(); ++s) {
      if (fixed_station[s]) is_parked[s] = 1;
    }
    for (const auto& [s, id] : standing) {
      if (member_set.count(id)) continue;
      if (goals_taken.count(s) && !joint.count(id)) {
        joint.insert(id);
        grew = true;
        continue;
      }
      is_parked[s] = 1;
    }
    if (grew) continue;
    for (StationIndex s = 0; s < map.stationCount(); ++s) {
      if (is_parked[s]) parked.push_back(s);
    }
    std::vector<StationIndex> starts;
    std::vector<StationIndex> goals;
    std::vector<RobotId> kept;
    for (const RobotId id : members) {
      const RobotRecord& r = f_.robots.at(id);
      const StationIndex start = where.at(id).anchor.station;
      const StationIndex goal = r.request.goal;
      if (is_parked[start] || is_parked[goal]) continue;
      kept.push_back(id);
      starts.push_back(start);
      goals.push_back(goal);
    }
    members = kept;
    if (members.empty()) break;
    std::sort(parked.begin(), parked.end());
    parked.erase(std::unique(parked.begin(), parked.end()), parked.end());
    planning::ConfigSpaceSolver solver(map, parked);
    std::vector<SegmentIndex> closed_list;
    for (SegmentIndex e = 0; e < map.segmentCount(); ++e) {
      if (closed[e]) closed_list.push_back(e);
    }
    solver.closeSegments(closed_list);
    planning::ConfigSpaceOptions options;
    options.algorithm = planning::ConfigSpaceAlgorithm::Lacam;
    options.time_limit_s = f_.options.joint_time_limit_s;
    options.max_work = f_.options.joint_max_work;
    options.interrupt_flag = f_.options.interrupt_flag;
    ++fig.searches;
    planning::ConfigSpaceResult found;
    try {
      found = solver.solve(starts, goals, options);
    } catch (const std::invalid_argument& e) {
      fig.last_status = e.what();
      break;
    }
    fig.work += found.work;
    if (found.status == planning::ConfigSpaceStatus::WorkLimit ||
        found.status == planning::ConfigSpaceStatus::Timeout) {
      ++fig.limited;
    }
    fig.last_status = planning::toString(found.status);
    if (!found) {
      if (found.status != planning::ConfigSpaceStatus::NoSolution || widened >= 2) break;
      // Boxed in by robots standing outside the set: take in those next to
      // the members' way, then every robot standing anywhere.
      const std::size_t size_before = joint.size();
      ++widened;
      for (const RobotId id : members) {
        const RobotRecord& r = f_.robots.at(id);
        const auto path = hopPath(map, where.at(id).anchor.station, r.request.goal, fixed_station, closed);
        for (const StationIndex s : path) {
          for (const track::Adjacent& a : map.neighbours(s)) {
            const auto it = standing.find(a.station);
            if (it != standing.end()) joint.insert(it->second);
          }
        }
      }
      if (joint.size() == size_before || widened == 2) {
        widened = 2;
        for (const auto& [s, id] : standing) joint.insert(id);
      }
      if (joint.size() == size_before) break;
      continue;
    }

    // Timing: everyone stands at its anchor from the epoch (its rear in the
    // zone, no longer on the segment it came by), and leaves no earlier than
    // it may (release, delay) nor before a full pass of the anchor.
    // (A closure's end: its cause's rear is off the segment; the members'
    // fronts may enter one body lag before they leave their zones.)
    Time epoch = closures_end + std::max({f_.model.bodyLag(timing::PassKind::Turn),
                                          f_.model.bodyLag(timing::PassKind::Straight),
                                          f_.model.bodyLag(timing::PassKind::Start)}) +
                 reservation::ReservationTable::kClearance;
    for (const RobotId id : members) {
      const Anchor& a = where.at(id).anchor;
      epoch = std::max(epoch, std::isfinite(t) ? t : a.t_in);
      if (!a.prefix.empty()) epoch = std::max({epoch, a.t_in, a.prefix.back().t_out});
    }
    std::vector<planning::Request> requests;
    const common::Duration longest = std::max(f_.model.straightPass(), f_.model.turnPass());
    for (std::size_t i = 0; i < members.size(); ++i) {
      const RobotRecord& r = f_.robots.at(members[i]);
      const Anchor& a = where.at(members[i]).anchor;
      planning::Request q;
      q.robot = members[i];
      q.priority = r.request.priority;
      q.start = starts[i];
      q.goal = goals[i];
      q.release_time = std::max({epoch, a.earliest_departure, a.t_in + longest - f_.model.startExit()});
      requests.push_back(q);
    }
    // The timing takes every member as starting from standing; one driving
    // through its anchor (a prefix) passes it straight or turning, its body
    // reaching onto the next segment earlier: it leaves that much later.
    // Standing centred there, its rear is out only the rest of that pass
    // later (a turn's half pass, not a start's t_0): no sooner either.
    const common::Duration drive_through =
        std::max({0.0, f_.model.bodyLag(timing::PassKind::Straight) - f_.model.bodyLag(timing::PassKind::Start),
                  f_.model.bodyLag(timing::PassKind::Turn) - f_.model.bodyLag(timing::PassKind::Start)});
    std::vector<planning::VisitDelay> anchorDelays;
    for (std::size_t i = 0; i < members.size(); ++i) {
      const Anchor& a = where.at(members[i]).anchor;
      if (a.prefix.empty()) continue;
      common::Duration later = drive_through;
      const std::vector<StationIndex> path = found.plan.path(i);
      const auto next = std::find_if(path.begin(), path.end(), [&](StationIndex s) { return s != starts[i]; });
      if (next != path.end()) {
        const timing::PassKind pass =
            timing::passKindAt(map, f_.model.kinematics(), {a.prefix.back().station, a.station, *next}, 1);
        const Time leaves = std::max(epoch, requests[i].release_time) + f_.model.startExit();
        later = std::max(later, a.centred_at + f_.model.exitFromCentre(pass) - leaves);
      }
      if (later > 0.0) anchorDelays.push_back({i, 0, later + reservation::ReservationTable::kClearance});
    }
    std::vector<timing::Itinerary> timed;
    try {
      timed = planning::timeStepPlan(map, f_.model, found.plan, requests, epoch, anchorDelays);
    } catch (const std::invalid_argument& e) {
      fig.last_status = e.what();
      break;
    }
    std::map<RobotId, timing::Itinerary> plans;
    for (std::size_t i = 0; i < members.size(); ++i) {
      const RobotRecord& r = f_.robots.at(members[i]);
      const Anchor& a = where.at(members[i]).anchor;
      // It stays where it stands: its plan as it is, when that ends there
      // too (not one that drives on and comes back to its goal later).
      if (timed[i].visits.size() == 1 && r.status != RobotStatus::Held && where.at(members[i]).at_goal) {
        plans[members[i]] = r.itinerary;
        continue;
      }
      timing::Itinerary it;
      it.robot = members[i];
      it.priority = r.request.priority;
      it.visits = a.prefix;
      it.visits.push_back({a.station, a.t_in, timed[i].visits.front().t_out});
      it.visits.insert(it.visits.end(), timed[i].visits.begin() + 1, timed[i].visits.end());
      f_.fill(it, r.request.release_time);
      plans[members[i]] = it;
    }
    // Against everyone else: the members' reservations out of the table.
    for (const RobotId id : members) f_.table.release(id);
    const auto restore = [&]() {
      for (const RobotId id : members) {
        const RobotRecord& r = f_.robots.at(id);
        for (const auto& piece : r.pieces) f_.reserve(piece);
        f_.reserve(r.itinerary);
      }
    };
    std::set<RobotId> met;
    bool unavoidable = false;
    for (const auto& [id, plan] : plans) {
      for (const Conflict& c : f_.conflictsWith(plan)) {
        bool fixed = c.kind == ConflictKind::Closure;
        for (std::size_t k = 1; k < c.robots.size() && !fixed; ++k) {
          const auto other = f_.robots.find(c.robots[k]);
          if (other == f_.robots.end() || other->first == id) continue;
          if (other->second.fixed() || !where.count(other->first) || joint.count(other->first)) {
            fixed = true;
          } else {
            met.insert(other->first);
          }
        }
        if (fixed && !unavoidable) {
          unavoidable = true;
          fig.last_status = "the joint plan meets what cannot change: " + c.describe(map);
        }
      }
    }
    std::vector<timing::Itinerary> all;
    for (const auto& [id, plan] : plans) all.push_back(plan);
    if (!unavoidable && met.empty()) {
      f_.horizon.cutAll(all, [](RobotId) { return false; });
      const auto among = f_.detector.detect(all);
      if (!among.empty()) {
        unavoidable = true;
        fig.last_status = "the joint plan's timing meets itself: " + among.front().describe(map);
      }
    }
    if (unavoidable || !met.empty()) {
      restore();
      if (unavoidable) {
        break;
      }
      joint.insert(met.begin(), met.end());
      // Still growing after a few rounds (a crowded fleet): take in every
      // robot that can still change, so the next search leaves nobody
      // outside to meet (the whole fleet from where it is).
      if (search + 2 >= kWholeFleetAfter) {
        for (const auto& [id, p] : where) joint.insert(id);
      }
      continue;
    }
    taken = std::move(plans);
    break;
  }

  if (!taken.empty()) {
    ++fig.solved;
    std::set<RobotId> knot_members;
    for (const auto& knot : knots) knot_members.insert(knot.begin(), knot.end());
    for (auto& [id, plan] : taken) {
      RobotRecord& r = f_.robots.at(id);
      const bool was_held = r.status == RobotStatus::Held;
      const bool unchanged = !was_held && sameVisits(plan.visits, r.itinerary.visits);
      const Time arrival_before = r.itinerary.arrival;
      if (!unchanged) {
        r.itinerary = plan;
        r.status = RobotStatus::Planned;
        r.strategy = Strategy::Joint;
        r.intended_route = plan.route();
        ++fig.robots_moved;
        if (was_held) ++fig.planned;
      }
      for (const auto& piece : r.pieces) f_.reserve(piece);
      f_.reserve(r.itinerary);
      if (unchanged) continue;
      cx.recordStrategy(id, Strategy::Joint);
      RobotChange change;
      change.robot = id;
      change.what = was_held ? RobotChange::What::Resumed : RobotChange::What::Replanned;
      change.why = EventMessages::plannedJointly(was_held, taken.size() - 1, knot_members.count(id) != 0);
      change.strategy = Strategy::Joint;
      change.arrival_before = was_held ? kInfiniteTime : arrival_before;
      change.arrival_after = r.itinerary.arrival;
      cx.record(change);
    }
  }
  for (const auto& knot : knots) {
    const bool untied = std::all_of(knot.begin(), knot.end(), [&](RobotId id) {
      return f_.robots.at(id).status == RobotStatus::Planned;
    });
    if (untied) ++fig.knots_untied;
  }
  cx.result.fallback += fig;
  f_.fallback_totals += fig;
}

}  // namespace rail_planner::coordination::internal
