// Conflict detection with the validator's definitions (see the header), in an
// implementation of its own: per resource, a sweep in time order that reports
// every conflicting pair.
#include "rail_planner/coordination/conflict_detector.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>
#include <tuple>
#include <unordered_map>

#include "coordination/internal/itinerary_spans.hpp"

namespace rail_planner::coordination {

using common::Duration;
using common::kInfiniteTime;
using common::kNoStation;
using common::RobotId;
using common::SegmentIndex;
using common::StationIndex;
using common::Time;
using internal::ItinerarySpans;

namespace {

struct WindowRecord {
  Time t_in;
  Time t_out;
  std::size_t itinerary;
  std::size_t visit;
  bool holding;
};

struct PassageRecord {
  Time enter;
  Time exit;
  std::size_t itinerary;
  std::size_t visit;
  StationIndex from;
  StationIndex to;
};

/// The validator's closure test: a positive-length interval meets [from, until)
/// when the interiors intersect; a zero-length one when it lies inside.
bool meetsClosure(Time start, Time end, const timing::Closure& closure, Duration tol) {
  if (end - start > tol) return start < closure.until - tol && end > closure.from + tol;
  return start >= closure.from - tol && start < closure.until - tol;
}

void sortConflicts(std::vector<Conflict>& conflicts) {
  std::sort(conflicts.begin(), conflicts.end(), [](const Conflict& x, const Conflict& y) {
    return std::tie(x.t_begin, x.kind, x.robots, x.station, x.segment, x.visits) <
           std::tie(y.t_begin, y.kind, y.robots, y.station, y.segment, y.visits);
  });
}

}  // namespace

ConflictDetector::ConflictDetector(const track::TrackMap& map, const track::Kinematics& kinematics,
                                   Duration tolerance)
    : map_(&map), model_(kinematics), tolerance_(tolerance) {
  if (!(tolerance >= 0.0)) {
    throw std::invalid_argument("[ConflictDetector] tolerance must be >= 0");
  }
}

std::vector<Conflict> ConflictDetector::detect(const std::vector<timing::Itinerary>& itineraries,
                                               const std::vector<timing::Closure>& closures) const {
  const Duration tol = tolerance_;
  const track::TrackMap& map = *map_;
  std::vector<Conflict> conflicts;

  // Closures by resource.
  std::unordered_map<std::uint32_t, std::vector<std::size_t>> station_closures;
  std::unordered_map<std::uint32_t, std::vector<std::size_t>> segment_closures;
  for (std::size_t c = 0; c < closures.size(); ++c) {
    const bool at_station = closures[c].resource == timing::Closure::Resource::Station;
    const std::size_t limit = at_station ? map.stationCount() : map.segmentCount();
    if (closures[c].index >= limit) {
      throw std::out_of_range("[ConflictDetector::detect] closure " + std::to_string(c) +
                              " names a resource outside the map");
    }
    (at_station ? station_closures : segment_closures)[closures[c].index].push_back(c);
  }

  std::unordered_map<StationIndex, std::vector<WindowRecord>> windows;
  std::unordered_map<SegmentIndex, std::vector<PassageRecord>> passages;

  const auto closureConflict = [&](std::size_t itinerary, std::size_t visit, Time start, Time end,
                                   const timing::Closure& closure) {
    Conflict conflict;
    conflict.kind = ConflictKind::Closure;
    conflict.robots.push_back(itineraries[itinerary].robot);
    conflict.visits.push_back(visit);
    conflict.itineraries.push_back(itinerary);
    if (closure.cause >= 0) {
      conflict.robots.push_back(closure.cause);
      conflict.visits.push_back(kNoVisit);
      conflict.itineraries.push_back(kNoVisit);
    }
    conflict.t_begin = std::max(start, closure.from);
    conflict.t_end = std::min(end, closure.until);
    return conflict;
  };

  for (std::size_t k = 0; k < itineraries.size(); ++k) {
    const timing::Itinerary& itinerary = itineraries[k];
    if (itinerary.empty()) continue;
    const ItinerarySpans spans = internal::deriveSpans(map, model_, itinerary);
    for (const internal::WindowSpan& w : spans.windows) {
      windows[w.station].push_back({w.t_in, w.t_out, k, w.visit, w.holding});
      const auto found = station_closures.find(w.station);
      if (found == station_closures.end()) continue;
      for (const std::size_t c : found->second) {
        const timing::Closure& closure = closures[c];
        if (closure.cause >= 0 && closure.cause == itinerary.robot) continue;
        if (!meetsClosure(w.t_in, w.t_out, closure, tol)) continue;
        Conflict conflict = closureConflict(k, w.visit, w.t_in, w.t_out, closure);
        conflict.station = w.station;
        conflicts.push_back(std::move(conflict));
      }
    }
    for (const internal::PassageSpan& p : spans.passages) {
      passages[p.segment].push_back({p.enter, p.exit, k, p.visit, p.from, p.to});
      const auto found = segment_closures.find(p.segment);
      if (found == segment_closures.end()) continue;
      for (const std::size_t c : found->second) {
        const timing::Closure& closure = closures[c];
        if (closure.cause >= 0 && closure.cause == itinerary.robot) continue;
        if (!meetsClosure(p.enter, p.exit, closure, tol)) continue;
        Conflict conflict = closureConflict(k, p.visit, p.enter, p.exit, closure);
        conflict.segment = p.segment;
        conflict.from = p.from;
        conflict.to = p.to;
        conflicts.push_back(std::move(conflict));
      }
    }
  }

  const auto party = [&](Conflict& conflict, std::size_t itinerary, std::size_t visit) {
    conflict.robots.push_back(itineraries[itinerary].robot);
    conflict.visits.push_back(visit);
    conflict.itineraries.push_back(itinerary);
  };

  // Stations: every pair of positively overlapping windows of two itineraries.
  for (auto& [station, list] : windows) {
    if (list.size() < 2) continue;
    std::sort(list.begin(), list.end(), [](const WindowRecord& x, const WindowRecord& y) {
      return std::tie(x.t_in, x.t_out, x.itinerary, x.visit) <
             std::tie(y.t_in, y.t_out, y.itinerary, y.visit);
    });
    std::vector<const WindowRecord*> active;
    for (const WindowRecord& c : list) {
      active.erase(std::remove_if(active.begin(), active.end(),
                                  [&](const WindowRecord* w) { return w->t_out - tol <= c.t_in; }),
                   active.end());
      if (c.t_out - tol <= c.t_in) continue;
      for (const WindowRecord* w : active) {
        if (w->itinerary == c.itinerary) continue;
        Conflict conflict;
        const bool occupying = w->holding || c.holding;
        conflict.kind = occupying ? ConflictKind::Occupying : ConflictKind::Node;
        // Occupying: the one that comes in first, then the holder.
        const WindowRecord* first = (occupying && w->holding) ? &c : w;
        const WindowRecord* second = first == w ? &c : w;
        party(conflict, first->itinerary, first->visit);
        party(conflict, second->itinerary, second->visit);
        conflict.station = station;
        conflict.t_begin = c.t_in;
        conflict.t_end = std::min(w->t_out, c.t_out);
        conflicts.push_back(std::move(conflict));
      }
      active.push_back(&c);
    }
  }

  // Segments.
  for (auto& [segment, list] : passages) {
    if (list.size() < 2) continue;
    std::sort(list.begin(), list.end(), [](const PassageRecord& x, const PassageRecord& y) {
      return std::tie(x.enter, x.exit, x.itinerary, x.visit) <
             std::tie(y.enter, y.exit, y.itinerary, y.visit);
    });
    const StationIndex end_a = map.segment(segment).a;
    // Opposite directions: closed intervals must not meet.
    {
      std::vector<const PassageRecord*> active;
      for (const PassageRecord& c : list) {
        active.erase(std::remove_if(active.begin(), active.end(),
                                    [&](const PassageRecord* o) { return o->exit + tol < c.enter; }),
                     active.end());
        if (c.enter <= c.exit + tol) {
          for (const PassageRecord* o : active) {
            if (o->itinerary == c.itinerary || o->from == c.from) continue;
            Conflict conflict;
            conflict.kind = ConflictKind::OppositeDirection;
            party(conflict, o->itinerary, o->visit);
            party(conflict, c.itinerary, c.visit);
            conflict.segment = segment;
            conflict.from = o->from;
            conflict.to = o->to;
            conflict.t_begin = c.enter;
            conflict.t_end = std::min(o->exit, c.exit);
            conflicts.push_back(std::move(conflict));
          }
        }
        active.push_back(&c);
      }
    }
    const int capacity = model_.kinematics().segmentCapacity(map.segment(segment).length_m);
    for (const bool forward : {true, false}) {
      std::vector<const PassageRecord*> lane;
      for (const PassageRecord& p : list) {
        if ((p.from == end_a) == forward) lane.push_back(&p);
      }
      if (lane.size() < 2) continue;
      // FIFO: every pair where the later entrant leaves first.
      std::vector<const PassageRecord*> earlier;
      std::size_t next = 0;
      for (const PassageRecord* c : lane) {
        for (; next < lane.size() && lane[next]->enter < c->enter - tol; ++next) {
          earlier.push_back(lane[next]);
        }
        earlier.erase(std::remove_if(earlier.begin(), earlier.end(),
                                     [&](const PassageRecord* o) { return o->exit < c->enter; }),
                      earlier.end());
        for (const PassageRecord* o : earlier) {
          if (o->itinerary == c->itinerary || !(c->exit < o->exit - tol)) continue;
          Conflict conflict;
          conflict.kind = ConflictKind::Fifo;
          party(conflict, o->itinerary, o->visit);
          party(conflict, c->itinerary, c->visit);
          conflict.segment = segment;
          conflict.from = c->from;
          conflict.to = c->to;
          conflict.t_begin = c->enter;
          conflict.t_end = c->exit;
          conflicts.push_back(std::move(conflict));
        }
      }
      // Capacity: episodes with more robots at once than the segment holds.
      if (static_cast<int>(lane.size()) <= capacity) continue;
      struct Event {
        Time time;
        int delta;
        std::size_t record;
      };
      std::vector<Event> events;
      for (std::size_t r = 0; r < lane.size(); ++r) {
        if (lane[r]->exit - lane[r]->enter <= tol) continue;
        events.push_back({lane[r]->enter, +1, r});
        events.push_back({lane[r]->exit - tol, -1, r});
      }
      std::sort(events.begin(), events.end(), [](const Event& x, const Event& y) {
        return std::tie(x.time, x.delta, x.record) < std::tie(y.time, y.delta, y.record);
      });
      int count = 0;
      bool in_episode = false;
      std::vector<std::size_t> present;
      std::vector<std::size_t> involved;
      Conflict episode;
      for (const Event& e : events) {
        if (e.delta > 0) {
          ++count;
          present.push_back(e.record);
          if (!in_episode && count > capacity) {
            in_episode = true;
            episode = Conflict{};
            episode.kind = ConflictKind::Capacity;
            episode.segment = segment;
            episode.from = lane[e.record]->from;
            episode.to = lane[e.record]->to;
            episode.t_begin = e.time;
            involved = present;
          } else if (in_episode) {
            involved.push_back(e.record);
          }
        } else {
          --count;
          present.erase(std::find(present.begin(), present.end(), e.record));
          if (in_episode && count <= capacity) {
            in_episode = false;
            episode.t_end = e.time + tol;
            std::vector<std::size_t> itins;
            for (const std::size_t r : involved) itins.push_back(lane[r]->itinerary);
            std::sort(itins.begin(), itins.end());
            itins.erase(std::unique(itins.begin(), itins.end()), itins.end());
            for (const std::size_t itinerary : itins) {
              episode.robots.push_back(itineraries[itinerary].robot);
              episode.visits.push_back(kNoVisit);
              episode.itineraries.push_back(itinerary);
            }
            conflicts.push_back(std::move(episode));
          }
        }
      }
    }
  }

  sortConflicts(conflicts);
  return conflicts;
}

std::vector<Conflict> ConflictDetector::conflictsWith(
    const timing::Itinerary& itinerary, const reservation::ReservationTable& table) const {
  const Duration tol = tolerance_;
  const track::TrackMap& map = *map_;
  std::vector<Conflict> conflicts;
  if (itinerary.empty()) return conflicts;
  const RobotId me = itinerary.robot;
  const ItinerarySpans spans = internal::deriveSpans(map, model_, itinerary);
  // A reserved visit holds its zone when it is longer than any pass could be.
  const Duration longest_pass =
      std::max({model_.straightPass(), model_.turnPass(), model_.startExit(), model_.goalEntry()});

  const auto start = [&](ConflictKind kind, std::size_t my_visit) {
    Conflict conflict;
    conflict.kind = kind;
    conflict.robots.push_back(me);
    conflict.visits.push_back(my_visit);
    return conflict;
  };

  for (const internal::WindowSpan& w : spans.windows) {
    if (w.t_out - tol <= w.t_in) continue;
    const auto& holds = table.stationHolds(w.station);
    // Holds that start before our window ends, newest first, while one of them
    // (or one sorted before) may still reach into our window.
    auto upper = std::upper_bound(holds.begin(), holds.end(), w.t_out - tol,
                                  [](Time t, const reservation::StationHold& h) { return t < h.t_in; });
    for (auto it = upper; it != holds.begin();) {
      --it;
      if (it->latest_out <= w.t_in + tol) break;
      const reservation::StationHold& h = *it;
      if (h.kind == reservation::HoldKind::Closure) {
        if (h.robot >= 0 && h.robot == me) continue;
        timing::Closure closure;
        closure.from = h.t_in;
        closure.until = h.t_out;
        if (!meetsClosure(w.t_in, w.t_out, closure, tol)) continue;
        Conflict conflict = start(ConflictKind::Closure, w.visit);
        if (h.robot >= 0) {
          conflict.robots.push_back(h.robot);
          conflict.visits.push_back(kNoVisit);
        }
        conflict.station = w.station;
        conflict.t_begin = std::max(w.t_in, h.t_in);
        conflict.t_end = std::min(w.t_out, h.t_out);
        conflicts.push_back(std::move(conflict));
        continue;
      }
      if (h.robot == me) continue;
      if (!(std::max(w.t_in, h.t_in) < std::min(w.t_out, h.t_out) - tol)) continue;
      const bool other_holding = h.kind == reservation::HoldKind::Standing ||
                                 h.t_out == kInfiniteTime ||
                                 h.t_out - h.t_in > longest_pass + internal::kHoldingMargin;
      const bool occupying = other_holding || w.holding;
      Conflict conflict = start(occupying ? ConflictKind::Occupying : ConflictKind::Node, w.visit);
      conflict.robots.push_back(h.robot);
      conflict.visits.push_back(kNoVisit);
      conflict.station = w.station;
      conflict.t_begin = std::max(w.t_in, h.t_in);
      conflict.t_end = std::min(w.t_out, h.t_out);
      conflicts.push_back(std::move(conflict));
    }
  }

  const auto& closures = table.closures();
  for (const internal::PassageSpan& p : spans.passages) {
    // Closures of this segment.
    for (const timing::Closure& closure : closures) {
      if (closure.resource != timing::Closure::Resource::Segment || closure.index != p.segment) continue;
      if (closure.cause >= 0 && closure.cause == me) continue;
      if (!meetsClosure(p.enter, p.exit, closure, tol)) continue;
      Conflict conflict = start(ConflictKind::Closure, p.visit);
      if (closure.cause >= 0) {
        conflict.robots.push_back(closure.cause);
        conflict.visits.push_back(kNoVisit);
      }
      conflict.segment = p.segment;
      conflict.from = p.from;
      conflict.to = p.to;
      conflict.t_begin = std::max(p.enter, closure.from);
      conflict.t_end = std::min(p.exit, closure.until);
      conflicts.push_back(std::move(conflict));
    }
    const auto onSegment = [&](Conflict& conflict, StationIndex from, StationIndex to) {
      conflict.segment = p.segment;
      conflict.from = from;
      conflict.to = to;
    };
    // Opposite direction: closed intervals.
    if (p.enter <= p.exit + tol) {
      const auto& opposite = table.passages(p.segment, p.to);
      auto upper = std::upper_bound(opposite.begin(), opposite.end(), p.exit + tol,
                                    [](Time t, const reservation::SegmentPassage& q) { return t < q.enter; });
      for (auto it = upper; it != opposite.begin();) {
        --it;
        if (it->latest_exit < p.enter - tol) break;
        if (it->robot == me || it->exit < p.enter - tol) continue;
        Conflict conflict = start(ConflictKind::OppositeDirection, p.visit);
        conflict.robots.push_back(it->robot);
        conflict.visits.push_back(kNoVisit);
        onSegment(conflict, p.from, p.to);
        conflict.t_begin = std::max(p.enter, it->enter);
        conflict.t_end = std::min(p.exit, it->exit);
        conflicts.push_back(std::move(conflict));
      }
    }
    // Same direction: FIFO pairs, and capacity over our own occupancy.
    const auto& same = table.passages(p.segment, p.from);
    auto upper = std::upper_bound(same.begin(), same.end(), p.exit,
                                  [](Time t, const reservation::SegmentPassage& q) { return t < q.enter; });
    std::vector<const reservation::SegmentPassage*> overlapping;
    for (auto it = upper; it != same.begin();) {
      --it;
      if (it->latest_exit < p.enter) break;
      if (it->robot == me) continue;
      const bool they_first_leave_last = it->enter < p.enter - tol && p.exit < it->exit - tol;
      const bool we_first_leave_last = p.enter < it->enter - tol && it->exit < p.exit - tol;
      if (they_first_leave_last || we_first_leave_last) {
        Conflict conflict = start(ConflictKind::Fifo, p.visit);
        conflict.robots.push_back(it->robot);
        conflict.visits.push_back(kNoVisit);
        onSegment(conflict, p.from, p.to);
        conflict.t_begin = std::max(p.enter, it->enter);
        conflict.t_end = std::min(p.exit, it->exit);
        conflicts.push_back(std::move(conflict));
      }
      if (std::max(p.enter, it->enter) < std::min(p.exit, it->exit) - tol &&
          it->exit - it->enter > tol) {
        overlapping.push_back(&*it);
      }
    }
    const int capacity = table.segmentCapacity(p.segment);
    if (static_cast<int>(overlapping.size()) + 1 > capacity && p.exit - p.enter > tol) {
      struct Event {
        Time time;
        int delta;
        std::size_t record;
      };
      std::vector<Event> events;
      for (std::size_t r = 0; r < overlapping.size(); ++r) {
        events.push_back({std::max(overlapping[r]->enter, p.enter), +1, r});
        events.push_back({std::min(overlapping[r]->exit, p.exit) - tol, -1, r});
      }
      std::sort(events.begin(), events.end(), [](const Event& x, const Event& y) {
        return std::tie(x.time, x.delta, x.record) < std::tie(y.time, y.delta, y.record);
      });
      int count = 1;  // ourselves, present throughout
      Time begin = kInfiniteTime;
      Time end = -kInfiniteTime;
      std::vector<std::size_t> present;
      std::vector<std::size_t> involved;
      for (const Event& e : events) {
        if (e.delta > 0) {
          ++count;
          present.push_back(e.record);
          if (count > capacity) {
            begin = std::min(begin, e.time);
            involved.insert(involved.end(), present.begin(), present.end());
          }
        } else {
          if (count > capacity) end = std::max(end, e.time + tol);
          --count;
          present.erase(std::find(present.begin(), present.end(), e.record));
        }
      }
      if (!involved.empty()) {
        Conflict conflict = start(ConflictKind::Capacity, kNoVisit);
        std::sort(involved.begin(), involved.end());
        involved.erase(std::unique(involved.begin(), involved.end()), involved.end());
        for (const std::size_t r : involved) {
          conflict.robots.push_back(overlapping[r]->robot);
          conflict.visits.push_back(kNoVisit);
        }
        onSegment(conflict, p.from, p.to);
        conflict.t_begin = begin;
        conflict.t_end = end;
        conflicts.push_back(std::move(conflict));
      }
    }
  }
  std::sort(conflicts.begin(), conflicts.end(), [](const Conflict& x, const Conflict& y) {
    return std::tie(x.t_begin, x.kind, x.robots) < std::tie(y.t_begin, y.kind, y.robots);
  });
  return conflicts;
}

}  // namespace rail_planner::coordination
