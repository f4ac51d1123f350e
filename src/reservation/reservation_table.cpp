#include "rail_planner/reservation/reservation_table.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <string>

#include "rail_planner/timing/route_timing.hpp"

namespace rail_planner::reservation {

using common::Duration;
using common::kInfiniteTime;
using common::kTimeEpsilon;
using common::RobotId;
using common::SegmentIndex;
using common::StationIndex;
using common::Time;

namespace {

/// std::nextafter(x, +infinity), inline: the segment query takes this step
/// once per conflict passed, and the libm call was a visible share of it.
Time nextUp(Time x) {
  if (std::isnan(x) || x == kInfiniteTime) return x;
  if (x == 0.0) return std::numeric_limits<Time>::denorm_min();
  std::uint64_t bits;
  std::memcpy(&bits, &x, sizeof bits);
  bits = x > 0.0 ? bits + 1 : bits - 1;
  std::memcpy(&x, &bits, sizeof x);
  return x;
}

void recomputeLatestExit(std::vector<SegmentPassage>& lane, std::size_t from) {
  Time latest = from == 0 ? -kInfiniteTime : lane[from - 1].latest_exit;
  for (std::size_t i = from; i < lane.size(); ++i) {
    latest = std::max(latest, lane[i].exit);
    lane[i].latest_exit = latest;
  }
}

}  // namespace

ReservationTable::ReservationTable(const track::TrackMap& map, const track::Kinematics& kinematics)
    : map_(&map), model_(kinematics) {
  stations_.resize(map.stationCount());
  gap_keys_.resize(map.stationCount());
  lanes_.resize(2 * map.segmentCount());
  segments_.reserve(map.segmentCount());
  for (const track::Segment& segment : map.segments()) {
    segments_.push_back(SegmentInfo{segment.a, kinematics.segmentCapacity(segment.length_m)});
  }
}

// ------------------------------------------------------------------ updates --

void ReservationTable::refreshLatestOut(StationIndex station, std::size_t from) {
  auto& holds = stations_[station];
  auto& keys = gap_keys_[station];
  Time latest = from == 0 ? -kInfiniteTime : holds[from - 1].latest_out;
  for (std::size_t i = from; i < holds.size(); ++i) {
    latest = std::max(latest, holds[i].t_out);
    holds[i].latest_out = latest;
    keys[i].latest_out = latest;
  }
}

void ReservationTable::insertHold(StationIndex station, const StationHold& hold) {
  auto& holds = stations_[station];
  auto& keys = gap_keys_[station];
  const auto it = std::upper_bound(keys.begin(), keys.end(), hold.t_in,
                                   [](Time t, const GapKey& k) { return t < k.t_in; });
  const auto index = static_cast<std::size_t>(it - keys.begin());
  holds.insert(holds.begin() + static_cast<std::ptrdiff_t>(index), hold);
  keys.insert(it, GapKey{hold.t_in, 0.0});
  refreshLatestOut(station, index);
  ++hold_count_;
}

void ReservationTable::eraseHoldAt(StationIndex station, std::size_t index) {
  auto& holds = stations_[station];
  auto& keys = gap_keys_[station];
  holds.erase(holds.begin() + static_cast<std::ptrdiff_t>(index));
  keys.erase(keys.begin() + static_cast<std::ptrdiff_t>(index));
  refreshLatestOut(station, index);
  --hold_count_;
}

void ReservationTable::eraseHold(StationIndex station, Time t_in, RobotId robot, HoldKind kind) {
  auto& holds = stations_[station];
  auto it = std::lower_bound(holds.begin(), holds.end(), t_in,
                             [](const StationHold& h, Time t) { return h.t_in < t; });
  for (; it != holds.end() && it->t_in == t_in; ++it) {
    if (it->robot == robot && it->kind == kind) {
      eraseHoldAt(station, static_cast<std::size_t>(it - holds.begin()));
      return;
    }
  }
}

void ReservationTable::insertPassage(SegmentIndex segment, std::uint8_t direction,
                                     const SegmentPassage& passage) {
  auto& lane = lanes_[2 * segment + direction].passages;
  const auto it = std::upper_bound(lane.begin(), lane.end(), passage.enter,
                                   [](Time t, const SegmentPassage& p) { return t < p.enter; });
  const auto index = static_cast<std::size_t>(it - lane.begin());
  lane.insert(it, passage);
  auto& enters = lanes_[2 * segment + direction].enters;
  enters.insert(enters.begin() + static_cast<std::ptrdiff_t>(index), passage.enter);
  recomputeLatestExit(lane, index);
  ++passage_count_;
}

void ReservationTable::erasePassage(const PassageKey& key, RobotId robot) {
  auto& lane = lanes_[2 * key.segment + key.direction].passages;
  auto it = std::lower_bound(lane.begin(), lane.end(), key.enter,
                             [](const SegmentPassage& p, Time t) { return p.enter < t; });
  for (; it != lane.end() && it->enter == key.enter; ++it) {
    if (it->robot == robot) {
      const auto index = static_cast<std::size_t>(it - lane.begin());
      lane.erase(it);
      auto& enters = lanes_[2 * key.segment + key.direction].enters;
      enters.erase(enters.begin() + static_cast<std::ptrdiff_t>(index));
      recomputeLatestExit(lane, index);
      --passage_count_;
      return;
    }
  }
}

void ReservationTable::reserve(const timing::Itinerary& itinerary) {
  if (itinerary.visits.empty()) return;
  const auto& visits = itinerary.visits;
  const auto route = itinerary.route();
  for (std::size_t i = 0; i < visits.size(); ++i) {
    const auto& visit = visits[i];
    if (visit.station >= stations_.size()) {
      throw std::out_of_range("[ReservationTable::reserve] station index " +
                              std::to_string(visit.station) + " out of range");
    }
    if (std::isnan(visit.t_in) || std::isnan(visit.t_out) || visit.t_out < visit.t_in) {
      throw std::invalid_argument("[ReservationTable::reserve] robot " +
                                  std::to_string(itinerary.robot) + " visit " +
                                  std::to_string(i) + " has a bad window");
    }
  }
  // Check adjacency before changing anything, so a bad itinerary leaves no trace.
  std::vector<SegmentIndex> segments;
  segments.reserve(visits.size());
  for (std::size_t i = 0; i + 1 < visits.size(); ++i) {
    const auto segment = map_->findSegment(visits[i].station, visits[i + 1].station);
    if (!segment) {
      throw std::invalid_argument("[ReservationTable::reserve] robot " +
                                  std::to_string(itinerary.robot) + ": visits " +
                                  std::to_string(i) + " and " + std::to_string(i + 1) +
                                  " are not joined by a segment");
    }
    segments.push_back(*segment);
  }
  RobotRecord& record = robots_[itinerary.robot];
  const auto& kinematics = model_.kinematics();
  for (std::size_t i = 0; i < visits.size(); ++i) {
    StationHold hold;
    hold.robot = itinerary.robot;
    hold.t_in = visits[i].t_in;
    hold.t_out = visits[i].t_out;
    hold.kind = HoldKind::Visit;
    insertHold(visits[i].station, hold);
    record.holds.push_back(StationKey{visits[i].station, hold.t_in});
  }
  for (std::size_t i = 0; i + 1 < visits.size(); ++i) {
    const auto pass_from = timing::passKindAt(*map_, kinematics, route, i);
    const auto pass_to = timing::passKindAt(*map_, kinematics, route, i + 1);
    SegmentPassage passage;
    passage.robot = itinerary.robot;
    passage.enter = visits[i].t_out - model_.bodyLag(pass_from);
    passage.exit = visits[i + 1].t_in + model_.bodyLag(pass_to);
    const auto direction = directionOf(segments[i], visits[i].station);
    insertPassage(segments[i], direction, passage);
    record.passages.push_back(PassageKey{segments[i], direction, passage.enter});
  }
}

void ReservationTable::holdStation(RobotId robot, StationIndex station, Time from) {
  if (station >= stations_.size()) {
    throw std::out_of_range("[ReservationTable::holdStation] station index " +
                            std::to_string(station) + " out of range");
  }
  if (std::isnan(from)) throw std::invalid_argument("[ReservationTable::holdStation] NaN time");
  StationHold hold;
  hold.robot = robot;
  hold.t_in = from;
  hold.t_out = kInfiniteTime;
  hold.kind = HoldKind::Standing;
  insertHold(station, hold);
  robots_[robot].holds.push_back(StationKey{station, from});
}

void ReservationTable::addClosure(const timing::Closure& closure) {
  if (std::isnan(closure.from) || std::isnan(closure.until) || closure.until < closure.from) {
    throw std::invalid_argument("[ReservationTable::addClosure] bad closure interval");
  }
  if (closure.resource == timing::Closure::Resource::Station) {
    if (closure.index >= stations_.size()) {
      throw std::out_of_range("[ReservationTable::addClosure] station index " +
                              std::to_string(closure.index) + " out of range");
    }
    StationHold hold;
    hold.robot = closure.cause;
    hold.t_in = closure.from;
    hold.t_out = closure.until;
    hold.kind = HoldKind::Closure;
    insertHold(closure.index, hold);
  } else {
    if (closure.index >= segments_.size()) {
      throw std::out_of_range("[ReservationTable::addClosure] segment index " +
                              std::to_string(closure.index) + " out of range");
    }
  }
  closures_.push_back(closure);
  rebuildSegmentClosures();
}

std::size_t ReservationTable::removeClosures(RobotId cause) {
  std::size_t removed = 0;
  std::vector<timing::Closure> kept;
  for (const timing::Closure& closure : closures_) {
    if (closure.cause != cause) {
      kept.push_back(closure);
      continue;
    }
    ++removed;
    if (closure.resource == timing::Closure::Resource::Station) {
      eraseHold(closure.index, closure.from, cause, HoldKind::Closure);
    }
  }
  closures_ = std::move(kept);
  rebuildSegmentClosures();
  return removed;
}

void ReservationTable::rebuildSegmentClosures() {
  segment_closures_.clear();
  for (const timing::Closure& closure : closures_) {
    if (closure.resource != timing::Closure::Resource::Segment) continue;
    segment_closures_[closure.index].push_back(SegmentClosure{closure.from, closure.until});
  }
  for (auto& entry : segment_closures_) {
    std::sort(entry.second.begin(), entry.second.end(),
              [](const SegmentClosure& a, const SegmentClosure& b) { return a.from < b.from; });
  }
}

bool ReservationTable::release(RobotId robot) {
  const auto it = robots_.find(robot);
  if (it == robots_.end()) return false;
  for (const StationKey& key : it->second.holds) {
    // A robot's keys are unique per (station, t_in) except for a standing hold
    // and a visit starting at the same instant; erase the visit first, then
    // whatever is left of this robot at that key.
    auto& holds = stations_[key.station];
    auto h = std::lower_bound(holds.begin(), holds.end(), key.t_in,
                              [](const StationHold& x, Time t) { return x.t_in < t; });
    for (; h != holds.end() && h->t_in == key.t_in; ++h) {
      if (h->robot == robot && h->kind != HoldKind::Closure) {
        eraseHoldAt(key.station, static_cast<std::size_t>(h - holds.begin()));
        break;
      }
    }
  }
  for (const PassageKey& key : it->second.passages) erasePassage(key, robot);
  robots_.erase(it);
  return true;
}

// ------------------------------------------------------------------ queries --

std::size_t ReservationTable::firstGapEndingAfter(StationIndex station, Time t) const {
  const auto& keys = gap_keys_[station];
  const auto it = std::lower_bound(keys.begin(), keys.end(), t,
                                   [](const GapKey& k, Time x) { return k.t_in < x; });
  return static_cast<std::size_t>(it - keys.begin());
}

std::optional<std::size_t> ReservationTable::gapContaining(StationIndex station, Time t) const {
  const auto& keys = gap_keys_[station];
  const auto it = std::upper_bound(keys.begin(), keys.end(), t,
                                   [](Time x, const GapKey& k) { return x < k.t_in; });
  auto index = static_cast<std::size_t>(it - keys.begin());
  // A hold starting exactly at t leaves the gap before it (of end t) containing t.
  if (index > 0 && keys[index - 1].t_in == t) {
    std::size_t first = index - 1;
    while (first > 0 && keys[first - 1].t_in == t) --first;
    index = first;
  }
  const SafeInterval candidate = gap(station, index);
  if (candidate.start <= t && t <= candidate.end) return index;
  return std::nullopt;
}

bool ReservationTable::isStationFree(StationIndex station, Time t_in, Time t_out) const {
  if (station >= stations_.size()) {
    throw std::out_of_range("[ReservationTable::isStationFree] station index out of range");
  }
  const auto index = gapContaining(station, t_in);
  if (!index) return false;
  return t_out <= gap(station, *index).end;
}

std::vector<SafeInterval> ReservationTable::safeIntervals(StationIndex station, Time from,
                                                          Time until) const {
  if (station >= stations_.size()) {
    throw std::out_of_range("[ReservationTable::safeIntervals] station index " +
                            std::to_string(station) + " out of range");
  }
  std::vector<SafeInterval> out;
  const std::size_t count = gapCount(station);
  for (std::size_t i = firstGapEndingAfter(station, from); i < count; ++i) {
    const SafeInterval candidate = gap(station, i);
    if (candidate.start > until || candidate.start == kInfiniteTime) break;
    if (candidate.start <= candidate.end) out.push_back(candidate);
  }
  return out;
}

std::optional<StationHold> ReservationTable::permanentHold(StationIndex station) const {
  if (station >= stations_.size()) {
    throw std::out_of_range("[ReservationTable::permanentHold] station index out of range");
  }
  const auto& holds = stations_[station];
  if (holds.empty() || holds.back().latest_out != kInfiniteTime) return std::nullopt;
  for (const StationHold& hold : holds) {
    if (hold.t_out == kInfiniteTime) return hold;
  }
  return std::nullopt;
}

const std::vector<SegmentPassage>& ReservationTable::passages(SegmentIndex segment,
                                                              StationIndex from) const {
  if (segment >= segments_.size()) {
    throw std::out_of_range("[ReservationTable::passages] segment index out of range");
  }
  const track::Segment& s = map_->segment(segment);
  if (from != s.a && from != s.b) {
    throw std::invalid_argument("[ReservationTable::passages] station is not an end of the segment");
  }
  return lanes_[2 * segment + directionOf(segment, from)].passages;
}

std::optional<Time> ReservationTable::earliestSegmentEntry(SegmentIndex segment, StationIndex from,
                                                           Time earliest, Time latest,
                                                           Duration duration) const {
  const std::uint8_t direction = directionOf(segment, from);
  const Lane& same_lane = lanes_[2 * segment + direction];
  const Lane& opposite_lane = lanes_[2 * segment + (direction ^ 1)];
  const auto& same = same_lane.passages;
  const auto& opposite = opposite_lane.passages;
  // The binary searches run over the dense entry times.
  const auto& same_enters = same_lane.enters;
  const auto& opposite_enters = opposite_lane.enters;
  const auto capacity = static_cast<std::size_t>(segments_[segment].capacity);
  const std::vector<SegmentClosure>* closures = nullptr;
  if (!segment_closures_.empty()) {
    const auto found = segment_closures_.find(segment);
    if (found != segment_closures_.end()) closures = &found->second;
  }

  // Every conflict moves e strictly forward (to where that conflict ends), so
  // the loop ends; conflicts are detected with the validator's tolerance and
  // cleared by kClearance, so the answer is conflict-free for it too.
  Time e = earliest;
  const auto advance = [&e](Time to) { e = std::max(to, nextUp(e)); };
  while (e <= latest && e < kInfiniteTime) {
    const Time x = e + duration;
    // Closures: [from, until) must not meet [e, x].
    if (closures != nullptr) {
      bool moved = false;
      for (const SegmentClosure& closure : *closures) {
        if (closure.from > x + kTimeEpsilon) break;
        if (e < closure.until + kTimeEpsilon && x > closure.from - kTimeEpsilon) {
          if (closure.until == kInfiniteTime) return std::nullopt;
          advance(closure.until + kClearance);
          moved = true;
          break;
        }
      }
      if (moved) continue;
    }
    // Opposite direction: no passage may meet [e, x], not even at one instant.
    if (!opposite.empty()) {
      const auto it = std::upper_bound(opposite_enters.begin(), opposite_enters.end(), x + kTimeEpsilon);
      if (it != opposite_enters.begin()) {
        const Time latest_exit = opposite[static_cast<std::size_t>(it - opposite_enters.begin()) - 1].latest_exit;
        if (latest_exit >= e - kTimeEpsilon) {
          advance(latest_exit + kClearance);
          continue;
        }
      }
    }
    if (same.empty()) return e;
    // Same direction: we would sit at index k of the entry order.
    const auto k = static_cast<std::size_t>(std::upper_bound(same_enters.begin(), same_enters.end(), e) -
                                            same_enters.begin());
    const std::size_t n = same.size();
    // FIFO: whoever entered before must not leave after us ...
    if (k > 0 && same[k - 1].exit > x + kTimeEpsilon) {
      advance(same[k - 1].exit - duration);
      continue;
    }
    // ... and whoever enters after us must not leave before us.
    if (k < n && same[k].exit < x - kTimeEpsilon) {
      advance(same[k].enter + kClearance);
      continue;
    }
    // Capacity: no window of capacity+1 consecutive passages (in entry order,
    // ours included) may share an instant. With FIFO the window's first exit
    // and last entry decide.
    if (n >= capacity) {
      const auto enterAt = [&](std::size_t m) { return m < k ? same[m].enter : m == k ? e : same[m - 1].enter; };
      const auto exitAt = [&](std::size_t m) { return m < k ? same[m].exit : m == k ? x : same[m - 1].exit; };
      const std::size_t s_begin = k >= capacity ? k - capacity : 0;
      const std::size_t s_end = std::min(k, n - capacity);
      bool moved = false;
      for (std::size_t s = s_begin; s <= s_end; ++s) {
        if (exitAt(s) - enterAt(s + capacity) > kTimeEpsilon) {
          if (s + capacity == k) {
            advance(exitAt(s));  // enter as the first of the window leaves
          } else {
            advance(same[k].enter + kClearance);  // full while we would be on it: go behind the next
          }
          moved = true;
          break;
        }
      }
      if (moved) continue;
    }
    return e;
  }
  return std::nullopt;
}

bool ReservationTable::canEnterSegment(SegmentIndex segment, StationIndex from, Time enter,
                                       Time exit) const {
  if (segment >= segments_.size()) {
    throw std::out_of_range("[ReservationTable::canEnterSegment] segment index out of range");
  }
  const track::Segment& s = map_->segment(segment);
  if (from != s.a && from != s.b) {
    throw std::invalid_argument(
        "[ReservationTable::canEnterSegment] station is not an end of the segment");
  }
  if (!(exit >= enter)) {
    throw std::invalid_argument("[ReservationTable::canEnterSegment] exit before enter");
  }
  const auto found = earliestSegmentEntry(segment, from, enter, enter, exit - enter);
  return found.has_value();
}

}  // namespace rail_planner::reservation
