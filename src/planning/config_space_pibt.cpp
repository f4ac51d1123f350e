#include "planning/internal/config_space_pibt.hpp"

#include <algorithm>
#include <array>
#include <deque>

namespace rail_planner::planning::internal {

using common::StationIndex;

StepGraph::StepGraph(const track::TrackMap& map, const std::vector<std::uint8_t>& parked,
                     const std::vector<std::uint8_t>& closed)
    : blocked_(map.stationCount(), 0) {
  const auto open = [&](common::SegmentIndex e) { return e >= closed.size() || !closed[e]; };
  for (std::size_t v = 0; v < parked.size() && v < blocked_.size(); ++v) blocked_[v] = parked[v];
  offsets_.reserve(map.stationCount() + 1);
  offsets_.push_back(0);
  for (StationIndex v = 0; v < map.stationCount(); ++v) {
    if (!blocked_[v]) {
      for (const track::Adjacent& adjacent : map.neighbours(v)) {
        if (adjacent.drivable && !blocked_[adjacent.station] && open(adjacent.segment)) {
          neighbours_.push_back(adjacent.station);
        }
      }
    }
    offsets_.push_back(static_cast<std::uint32_t>(neighbours_.size()));
  }
  if (map.oneWayCount() == 0) return;
  // Counting sort of the steps by their target.
  in_offsets_.assign(map.stationCount() + 1, 0);
  for (const StationIndex u : neighbours_) ++in_offsets_[u + 1];
  for (std::size_t v = 0; v < map.stationCount(); ++v) in_offsets_[v + 1] += in_offsets_[v];
  in_neighbours_.resize(neighbours_.size());
  std::vector<std::uint32_t> fill(in_offsets_.begin(), in_offsets_.end() - 1);
  for (StationIndex v = 0; v < map.stationCount(); ++v) {
    for (const StationIndex* u = begin(v); u != end(v); ++u) in_neighbours_[fill[*u]++] = v;
  }
}

std::vector<std::uint32_t> StepGraph::distancesTo(StationIndex goal) const {
  std::vector<std::uint32_t> distance(size(), kUnreachable);
  if (blocked(goal)) return distance;
  std::vector<StationIndex> queue;
  queue.reserve(size());
  distance[goal] = 0;
  queue.push_back(goal);
  const bool two_way = in_offsets_.empty();
  for (std::size_t head = 0; head < queue.size(); ++head) {
    const StationIndex v = queue[head];
    const StationIndex* first = two_way ? begin(v) : &in_neighbours_[in_offsets_[v]];
    const StationIndex* last = two_way ? end(v) : &in_neighbours_[in_offsets_[v + 1]];
    for (const StationIndex* u = first; u != last; ++u) {
      if (distance[*u] != kUnreachable) continue;
      distance[*u] = distance[v] + 1;
      queue.push_back(*u);
    }
  }
  return distance;
}

PibtGenerator::PibtGenerator(const StepGraph& graph,
                             const std::vector<std::vector<std::uint32_t>>& distances,
                             const std::vector<StationIndex>& goals, bool swap)
    : graph_(graph),
      distances_(distances),
      goals_(&goals),
      swap_(swap),
      occupied_now_(graph.size(), kNoRobot),
      occupied_next_(graph.size(), kNoRobot) {}

std::uint64_t PibtGenerator::nextTie() {
  // splitmix64: cheap, and seeded from the search's generator per step.
  std::uint64_t z = (tie_state_ += 0x9e3779b97f4a7c15ull);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  return (z ^ (z >> 31)) & 0xffffu;
}

bool PibtGenerator::closesRing(std::uint32_t robot, StationIndex target) const {
  // Follow the robots that already move on from `target`; back at the robot's
  // own station means a ring of simultaneous moves.
  const std::vector<StationIndex>& from = *from_;
  const std::vector<StationIndex>& to = *to_;
  StationIndex x = target;
  for (std::size_t hops = 0; hops <= from.size(); ++hops) {
    const std::uint32_t k = occupied_now_[x];
    if (k == kNoRobot || k == robot || to[k] == common::kNoStation || to[k] == x) return false;
    x = to[k];
    if (x == from[robot]) return true;
  }
  return true;  // cannot happen (each robot has one move); be safe
}

bool PibtGenerator::deadEndForSwap(StationIndex u, StationIndex previous) const {
  if (u == previous) return true;
  const std::uint32_t a = occupied_now_[u];
  return graph_.degree(u) == 1 && a != kNoRobot && (*goals_)[a] == u;  // a robot parked in a spur
}

bool PibtGenerator::swapRequired(std::uint32_t pusher, std::uint32_t puller, StationIndex v_pusher,
                                 StationIndex v_puller) const {
  // Walk the lane from the puller away from the pusher while that is the
  // pusher's way; a branch on the way means they can pass without a swap.
  const std::vector<std::uint32_t>& d_pusher = distances_[pusher];
  const std::vector<std::uint32_t>& d_puller = distances_[puller];
  while (d_pusher[v_puller] < d_pusher[v_pusher]) {
    std::size_t open = graph_.degree(v_puller);
    StationIndex next = common::kNoStation;
    for (const StationIndex* u = graph_.begin(v_puller); u != graph_.end(v_puller); ++u) {
      if (deadEndForSwap(*u, v_pusher)) {
        --open;
      } else {
        next = *u;
      }
    }
    if (open >= 2) return false;
    if (open == 0) break;
    v_pusher = v_puller;
    v_puller = next;
  }
  return d_puller[v_pusher] < d_puller[v_puller] &&
         (d_pusher[v_pusher] == 0 || d_pusher[v_puller] < d_pusher[v_pusher]);
}

bool PibtGenerator::swapPossible(StationIndex v_pusher, StationIndex v_puller) const {
  // Backing out along the lane reaches a branch where the two can change order.
  const StationIndex origin = v_pusher;
  for (std::size_t hops = 0; hops < graph_.size() && v_puller != origin; ++hops) {
    std::size_t open = graph_.degree(v_puller);
    StationIndex next = common::kNoStation;
    for (const StationIndex* u = graph_.begin(v_puller); u != graph_.end(v_puller); ++u) {
      if (deadEndForSwap(*u, v_pusher)) {
        --open;
      } else {
        next = *u;
      }
    }
    if (open >= 2) return true;
    if (open == 0) return false;
    v_pusher = v_puller;
    v_puller = next;
  }
  return false;
}

std::uint32_t PibtGenerator::swapPartner(std::uint32_t robot, StationIndex best) const {
  const std::vector<StationIndex>& from = *from_;
  const std::vector<StationIndex>& to = *to_;
  const StationIndex here = from[robot];
  if (!swap_ || best == here) return kNoRobot;
  const std::uint32_t ahead = occupied_now_[best];
  if (ahead != kNoRobot && to[ahead] == common::kNoStation && swapRequired(robot, ahead, here, best) &&
      swapPossible(best, here)) {
    return ahead;
  }
  // A neighbour that must come through here: clear the way for it.
  for (const StationIndex* u = graph_.begin(here); u != graph_.end(here); ++u) {
    const std::uint32_t other = occupied_now_[*u];
    if (other != kNoRobot && *u != best && swapRequired(other, robot, *u, here) && swapPossible(here, *u)) {
      return other;
    }
  }
  return kNoRobot;
}

bool PibtGenerator::assign(std::uint32_t robot, StationIndex target) {
  // The rules for a fixed move (a constraint).
  const std::vector<StationIndex>& from = *from_;
  std::vector<StationIndex>& to = *to_;
  if (occupied_next_[target] != kNoRobot) return false;
  if (target != from[robot]) {
    const std::uint32_t k = occupied_now_[target];
    if (k != kNoRobot && to[k] == from[robot]) return false;  // swap
    if (closesRing(robot, target)) return false;
  }
  occupied_next_[target] = robot;
  touched_.push_back(target);
  to[robot] = target;
  return true;
}

bool PibtGenerator::place(std::uint32_t robot, std::uint32_t pusher) {
  if (failed_) return false;
  const std::vector<StationIndex>& from = *from_;
  std::vector<StationIndex>& to = *to_;
  const StationIndex here = from[robot];
  const std::vector<std::uint32_t>& distance = distances_[robot];

  // Candidates: the neighbours and staying, nearest the goal first; at equal
  // distance a free station before an occupied one, then at random.
  struct Candidate {
    StationIndex station;
    std::uint64_t key;
  };
  std::array<Candidate, 16> small;  // no zeroing: this is the innermost loop
  std::vector<Candidate> large;
  const std::size_t count = graph_.degree(here) + 1;
  Candidate* candidates = small.data();
  if (count > small.size()) {
    large.resize(count);
    candidates = large.data();
  }
  std::size_t n = 0;
  const auto add = [&](StationIndex v) {
    const std::uint64_t occupied = occupied_now_[v] != kNoRobot && occupied_now_[v] != robot ? 1 : 0;
    const std::uint64_t tie = nextTie();
    candidates[n++] = {v, (static_cast<std::uint64_t>(distance[v]) << 17) | (occupied << 16) | tie};
  };
  for (const StationIndex* v = graph_.begin(here); v != graph_.end(here); ++v) add(*v);
  add(here);
  std::sort(candidates, candidates + n,
            [](const Candidate& a, const Candidate& b) { return a.key < b.key; });
  // Two robots that must pass each other in a lane: this one backs out first
  // (its worst choice first) and pulls the other along, to the next branch.
  const std::uint32_t partner = swapPartner(robot, candidates[0].station);
  if (partner != kNoRobot) std::reverse(candidates, candidates + n);

  for (std::size_t c = 0; c < n; ++c) {
    const StationIndex u = candidates[c].station;
    if (occupied_next_[u] != kNoRobot) continue;
    if (pusher != kNoRobot && u == from[pusher]) continue;  // no swap with the pusher
    const std::uint32_t k = occupied_now_[u];
    if (u != here) {
      if (k != kNoRobot && to[k] == here) continue;  // no swap with a robot already placed
      if (closesRing(robot, u)) continue;
    }
    occupied_next_[u] = robot;
    to[robot] = u;
    touched_.push_back(u);
    if (k != kNoRobot && k != robot && to[k] == common::kNoStation) {
      const bool moved = place(k, robot);
      if (failed_) return false;
      if (!moved) continue;  // it could not make way: next choice
    }
    if (partner != kNoRobot && u != here && to[partner] == common::kNoStation &&
        occupied_next_[here] == kNoRobot && graph_.canStep(from[partner], here) &&
        !closesRing(partner, here)) {
      occupied_next_[here] = partner;
      touched_.push_back(here);
      to[partner] = here;
    }
    return true;
  }
  // No choice works: stay, unless someone who cannot yield comes here.
  if (occupied_next_[here] != kNoRobot && occupied_next_[here] != pusher) failed_ = true;
  occupied_next_[here] = robot;
  touched_.push_back(here);
  to[robot] = here;
  return false;
}

bool PibtGenerator::generate(const std::vector<StationIndex>& from,
                             const std::vector<std::uint32_t>& order,
                             const std::vector<StepConstraint>& constraints,
                             std::mt19937_64& random, std::vector<StationIndex>& to) {
  from_ = &from;
  to_ = &to;
  tie_state_ = random();
  failed_ = false;
  to.assign(from.size(), common::kNoStation);
  for (std::uint32_t i = 0; i < from.size(); ++i) occupied_now_[from[i]] = i;
  bool ok = true;
  for (const StepConstraint& constraint : constraints) {
    if (!assign(constraint.robot, constraint.station)) {
      ok = false;
      break;
    }
  }
  if (ok) {
    for (const std::uint32_t robot : order) {
      if (to[robot] != common::kNoStation) continue;
      place(robot, kNoRobot);
      if (failed_) {
        ok = false;
        break;
      }
    }
  }
  // Clean the per-station tables for the next call.
  for (const StationIndex v : from) occupied_now_[v] = kNoRobot;
  for (const StationIndex v : touched_) occupied_next_[v] = kNoRobot;
  touched_.clear();
  return ok;
}

}  // namespace rail_planner::planning::internal
