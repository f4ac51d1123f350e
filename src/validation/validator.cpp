// The independent plan validator. It re-derives every station window and
// segment occupancy from the visits and the kinematics with its own code (it
// shares no code with timing::computeRouteTiming, the reservation table or the
// planner), then checks each station and segment in a time-sorted sweep over
// the records of that resource only.
#include "rail_planner/validation/validator.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <sstream>
#include <stdexcept>
#include <tuple>
#include <unordered_map>

#include "validation/internal/format.hpp"

namespace rail_planner::validation {
namespace {

using common::Duration;
using common::kInfiniteTime;
using common::kNoSegment;
using common::kNoStation;
using common::SegmentIndex;
using common::StationIndex;
using common::Time;

enum class Pass { Start, Straight, Turn, Goal, Only };

const char* passName(Pass pass) {
  switch (pass) {
    case Pass::Start: return "start exit t_0";
    case Pass::Straight: return "straight pass t_s";
    case Pass::Turn: return "turn pass t_g";
    case Pass::Goal: return "goal entry t_e";
    case Pass::Only: return "stay";
  }
  return "pass";
}

/// Table 1 terms (ERRATA 4-6), computed here from the kinematics directly.
struct Terms {
  Duration start_exit;     // t_0 = (L_a + L_n) / (2 v_s)
  Duration straight_pass;  // t_s = (L_a + L_n) / v_s
  Duration turn_pass;      // t_g = (L_a + (π/2) L_n) / v_g
  Duration goal_entry;     // t_e = (L_a + L_n) / (2 v_s)
  Duration lag_straight;   // L_a / v_s
  Duration lag_turn;       // L_a / v_g

  explicit Terms(const track::Kinematics& k) {
    const double la = k.robot_length_m;
    const double ln = k.station_zone_m;
    start_exit = (la + ln) / (2.0 * k.straight_speed_mps);
    straight_pass = (la + ln) / k.straight_speed_mps;
    turn_pass = (la + 0.5 * M_PI * ln) / k.turn_speed_mps;
    goal_entry = (la + ln) / (2.0 * k.straight_speed_mps);
    lag_straight = la / k.straight_speed_mps;
    lag_turn = la / k.turn_speed_mps;
  }

  Duration minimumWindow(Pass pass) const {
    switch (pass) {
      case Pass::Start: return start_exit;
      case Pass::Straight: return straight_pass;
      case Pass::Turn: return turn_pass;
      case Pass::Goal: return goal_entry;
      case Pass::Only: return 0.0;
    }
    return straight_pass;
  }
  Duration lag(Pass pass) const { return pass == Pass::Turn ? lag_turn : lag_straight; }
};

/// A station window as the sweep sees it.
struct WindowRecord {
  Time t_in;
  Time t_out;
  std::uint32_t itinerary;
  std::uint32_t visit;
  bool holding;  // parked (open-ended) or waiting (longer than its pass)
};

/// A segment occupancy as the sweep sees it.
struct OccupancyRecord {
  Time start;
  Time end;
  std::uint32_t itinerary;
  std::uint32_t visit;  // the visit the segment is driven from
  bool forward;         // driven from segment.a to segment.b
};

/// Sort key that keeps NaN out of comparisons (NaN spans sort first).
double sortKey(Time t) { return std::isnan(t) ? -kInfiniteTime : t; }

class Checker {
 public:
  Checker(const track::TrackMap& map, const track::Kinematics& kinematics,
          const std::vector<timing::Itinerary>& itineraries,
          const std::vector<timing::Closure>& closures, const ValidatorOptions& options)
      : map_(map),
        kinematics_(kinematics),
        terms_(kinematics),
        itineraries_(itineraries),
        closures_(closures),
        options_(options),
        station_windows_(map.stationCount()),
        segment_occupancies_(map.segmentCount()) {}

  ValidationReport run() {
    indexClosures();
    for (std::size_t k = 0; k < itineraries_.size(); ++k) checkItinerary(static_cast<std::uint32_t>(k));
    for (StationIndex s = 0; s < station_windows_.size(); ++s) sweepStation(s);
    for (SegmentIndex g = 0; g < segment_occupancies_.size(); ++g) sweepSegment(g);
    finish();
    return std::move(report_);
  }

 private:
  // ------------------------------------------------------------- records ---

  common::RobotId robotOf(std::uint32_t itinerary) const { return itineraries_[itinerary].robot; }

  Violation& add(ViolationKind kind, Time t_begin, Time t_end) {
    Violation violation;
    violation.kind = kind;
    violation.t_begin = t_begin;
    violation.t_end = t_end;
    report_.violations.push_back(std::move(violation));
    return report_.violations.back();
  }

  void atStation(Violation& v, StationIndex station) const {
    v.station = station;
    v.station_id = map_.station(station).id;
  }

  void onSegment(Violation& v, SegmentIndex segment, StationIndex from, StationIndex to) const {
    v.segment = segment;
    v.from = from;
    v.to = to;
    v.from_id = map_.station(from).id;
    v.to_id = map_.station(to).id;
  }

  void onSegment(Violation& v, SegmentIndex segment, bool forward) const {
    const track::Segment& seg = map_.segment(segment);
    onSegment(v, segment, forward ? seg.a : seg.b, forward ? seg.b : seg.a);
  }

  void involve(Violation& v, std::uint32_t itinerary, std::size_t visit) const {
    v.robots.push_back(robotOf(itinerary));
    v.visits.push_back(visit);
  }

  // ------------------------------------------------------------ closures ---

  void indexClosures() {
    for (std::size_t c = 0; c < closures_.size(); ++c) {
      const timing::Closure& closure = closures_[c];
      const bool station = closure.resource == timing::Closure::Resource::Station;
      const std::size_t limit = station ? map_.stationCount() : map_.segmentCount();
      if (closure.index >= limit) {
        throw std::out_of_range("[validation::validate] closure " + std::to_string(c) + ": " +
                                (station ? "station" : "segment") + " index " +
                                std::to_string(closure.index) + " is outside the map");
      }
      if (std::isnan(closure.from) || std::isnan(closure.until) || closure.until < closure.from) {
        throw std::invalid_argument("[validation::validate] closure " + std::to_string(c) +
                                    ": needs from <= until, both numbers");
      }
      (station ? station_closures_ : segment_closures_)[closure.index].push_back(c);
    }
  }

  /// A positive-length interval meets [from, until) when their interiors
  /// intersect; a zero-length one (MAPF occupancies) when it lies inside.
  bool meets(Time start, Time end, const timing::Closure& closure) const {
    const Duration tol = options_.overlap_tolerance;
    if (end - start > tol) return start < closure.until - tol && end > closure.from + tol;
    return start >= closure.from - tol && start < closure.until - tol;
  }

  void checkClosures(const std::vector<std::size_t>* closure_list, std::uint32_t itinerary,
                     std::size_t visit, Time start, Time end, StationIndex station,
                     SegmentIndex segment, StationIndex from, StationIndex to) {
    if (closure_list == nullptr) return;
    for (const std::size_t c : *closure_list) {
      const timing::Closure& closure = closures_[c];
      if (closure.cause >= 0 && closure.cause == robotOf(itinerary)) continue;
      if (!meets(start, end, closure)) continue;
      Violation& v = add(ViolationKind::Closure, std::max(start, closure.from),
                         std::min(end, closure.until));
      involve(v, itinerary, visit);
      if (closure.cause >= 0) {
        v.robots.push_back(closure.cause);
        v.visits.push_back(0);
      }
      if (station != kNoStation) {
        atStation(v, station);
      } else {
        onSegment(v, segment, from, to);
      }
      std::ostringstream detail;
      detail << (station != kNoStation ? "window " : "occupancy ") << internal::span(start, end)
             << " meets the closure " << internal::span(closure.from, closure.until, true);
      if (closure.cause >= 0) detail << " of robot " << closure.cause;
      v.detail = detail.str();
    }
  }

  const std::vector<std::size_t>* closuresOf(
      const std::unordered_map<std::uint32_t, std::vector<std::size_t>>& index,
      std::uint32_t resource) const {
    if (index.empty()) return nullptr;
    const auto found = index.find(resource);
    return found == index.end() ? nullptr : &found->second;
  }

  // ---------------------------------------------------- one itinerary ---

  Pass passAt(const timing::Itinerary& it, std::size_t i) const {
    const std::size_t n = it.visits.size();
    if (n == 1) return Pass::Only;
    if (i == 0) return Pass::Start;
    if (i + 1 == n) return Pass::Goal;
    if (options_.turns_as_straight) return Pass::Straight;
    const double change = map_.headingChangeDeg(it.visits[i - 1].station, it.visits[i].station,
                                                it.visits[i + 1].station);
    return change > kinematics_.turn_angle_deg ? Pass::Turn : Pass::Straight;
  }

  void kinematic(std::uint32_t itinerary, std::size_t visit, Time t_begin, Time t_end,
                 StationIndex station, std::string detail) {
    Violation& v = add(ViolationKind::Kinematic, t_begin, t_end);
    involve(v, itinerary, visit);
    atStation(v, station);
    v.detail = std::move(detail);
  }

  void checkItinerary(std::uint32_t k) {
    const timing::Itinerary& it = itineraries_[k];
    if (it.visits.empty()) return;
    ++report_.robots_checked;
    const std::size_t n = it.visits.size();
    report_.visits_checked += n;
    for (std::size_t i = 0; i < n; ++i) {
      if (it.visits[i].station >= map_.stationCount()) {
        throw std::out_of_range("[validation::validate] robot " + std::to_string(it.robot) +
                                " visit " + std::to_string(i) + ": station index " +
                                std::to_string(it.visits[i].station) + " is outside the map");
      }
    }

    const Duration tol = options_.kinematic_tolerance;
    std::vector<Pass> passes(n);
    std::vector<char> usable(n, 0);  // times fit for the sweeps
    for (std::size_t i = 0; i < n; ++i) {
      const timing::Visit& visit = it.visits[i];
      passes[i] = passAt(it, i);
      const bool last = i + 1 == n;
      if (!std::isfinite(visit.t_in) || std::isnan(visit.t_out) || visit.t_out == -kInfiniteTime) {
        kinematic(k, i, visit.t_in, visit.t_out, visit.station,
                  "times must be numbers: t_in " + internal::time(visit.t_in) + ", t_out " +
                      internal::time(visit.t_out));
        continue;
      }
      if (visit.t_out == kInfiniteTime && !last) {
        kinematic(k, i, visit.t_in, visit.t_out, visit.station,
                  "open-ended window before the last visit (only a parked robot's is)");
        continue;
      }
      usable[i] = 1;
      const Duration length = visit.t_out - visit.t_in;
      const Duration needed = terms_.minimumWindow(passes[i]);
      if (length < -tol) {
        kinematic(k, i, visit.t_out, visit.t_in, visit.station,
                  "t_out " + internal::time(visit.t_out) + " is before t_in " +
                      internal::time(visit.t_in));
      } else if (length < needed - tol) {
        kinematic(k, i, visit.t_in, visit.t_out, visit.station,
                  "window " + internal::time(length) + " s is shorter than its " +
                      passName(passes[i]) + " " + internal::time(needed) + " s");
      }
      const bool holding = visit.t_out == kInfiniteTime || length > needed + tol;
      station_windows_[visit.station].push_back({visit.t_in, visit.t_out, k,
                                                 static_cast<std::uint32_t>(i), holding});
      checkClosures(closuresOf(station_closures_, visit.station), k, i, visit.t_in, visit.t_out,
                    visit.station, kNoSegment, kNoStation, kNoStation);
    }

    for (std::size_t i = 0; i + 1 < n; ++i) {
      const timing::Visit& a = it.visits[i];
      const timing::Visit& b = it.visits[i + 1];
      const auto segment = map_.findSegment(a.station, b.station);
      if (!segment) {
        Violation& v = add(ViolationKind::Kinematic, a.t_out, b.t_in);
        involve(v, k, i);
        onSegment(v, kNoSegment, a.station, b.station);
        v.detail = a.station == b.station ? "the same station twice in a row (wait by a longer window)"
                                          : "consecutive stations are not joined by a segment";
        continue;
      }
      // One-way: read from the segment itself, not through the map's adjacency flags.
      const track::Segment& driven = map_.segment(*segment);
      if (driven.direction == track::SegmentDirection::Forward && driven.a != a.station) {
        Violation& v = add(ViolationKind::WrongWay, a.t_out, b.t_in);
        involve(v, k, i);
        onSegment(v, *segment, a.station, b.station);
        v.detail = "the segment is one-way from station " + std::to_string(map_.station(driven.a).id) +
                   " to " + std::to_string(map_.station(driven.b).id);
      }
      if (!usable[i] || !usable[i + 1]) continue;
      const double length_m = map_.segment(*segment).length_m;
      const Duration expected =
          (length_m - kinematics_.robot_length_m - kinematics_.station_zone_m) /
          kinematics_.straight_speed_mps;
      const Duration actual = b.t_in - a.t_out;
      if (expected < -tol) {
        Violation& v = add(ViolationKind::Kinematic, a.t_out, b.t_in);
        involve(v, k, i);
        onSegment(v, *segment, a.station, b.station);
        v.detail = "segment of " + internal::time(length_m) +
                   " m is shorter than L_a + L_n and cannot be driven";
      } else if (std::abs(actual - expected) > tol) {
        Violation& v = add(ViolationKind::Kinematic, a.t_out, b.t_in);
        involve(v, k, i);
        onSegment(v, *segment, a.station, b.station);
        v.detail = std::string(actual > expected ? "stops on open track: " : "drives too fast: ") +
                   internal::time(actual) + " s between the zones, constant speed takes " +
                   internal::time(expected) + " s";
      }
      const Time start = a.t_out - terms_.lag(passes[i]);
      const Time end = b.t_in + terms_.lag(passes[i + 1]);
      const bool forward = map_.segment(*segment).a == a.station;
      segment_occupancies_[*segment].push_back(
          {start, end, k, static_cast<std::uint32_t>(i), forward});
      ++report_.occupancies_checked;
      checkClosures(closuresOf(segment_closures_, *segment), k, i, start, end, kNoStation,
                    *segment, a.station, b.station);
    }
  }

  // ------------------------------------------------------- station sweep ---

  void sweepStation(StationIndex station) {
    std::vector<WindowRecord>& windows = station_windows_[station];
    if (windows.size() < 2) return;
    std::sort(windows.begin(), windows.end(), [](const WindowRecord& x, const WindowRecord& y) {
      return std::tie(x.t_in, x.t_out, x.itinerary, x.visit) <
             std::tie(y.t_in, y.t_out, y.itinerary, y.visit);
    });
    const Duration tol = options_.overlap_tolerance;
    std::vector<const WindowRecord*> active;
    for (const WindowRecord& c : windows) {
      // A window ends for the sweep when nothing starting at c.t_in or later can
      // overlap it: the exact complement of the overlap test below.
      active.erase(std::remove_if(active.begin(), active.end(),
                                  [&](const WindowRecord* w) { return w->t_out - tol <= c.t_in; }),
                   active.end());
      if (c.t_out - tol <= c.t_in) continue;  // no positive length: overlaps nothing
      for (const WindowRecord* w : active) {
        if (w->itinerary == c.itinerary) continue;
        // Sorted by t_in: max(t_in) = c.t_in < min(t_out) − tol holds for both.
        const bool occupying = w->holding || c.holding;
        Violation& v = add(occupying ? ViolationKind::Occupying : ViolationKind::Node, c.t_in,
                           std::min(w->t_out, c.t_out));
        const WindowRecord* mover = (occupying && w->holding) ? &c : w;
        const WindowRecord* other = mover == w ? &c : w;
        involve(v, mover->itinerary, mover->visit);
        involve(v, other->itinerary, other->visit);
        atStation(v, station);
        std::ostringstream detail;
        detail << "windows " << internal::span(mover->t_in, mover->t_out) << " and "
               << internal::span(other->t_in, other->t_out);
        if (occupying) {
          detail << "; robot " << robotOf(other->itinerary)
                 << (other->t_out == kInfiniteTime ? " is parked there" : " waits there");
        }
        v.detail = detail.str();
      }
      active.push_back(&c);
    }
  }

  // ------------------------------------------------------- segment sweep ---

  void sweepSegment(SegmentIndex segment) {
    std::vector<OccupancyRecord>& occupancies = segment_occupancies_[segment];
    if (occupancies.size() < 2) return;
    std::sort(occupancies.begin(), occupancies.end(),
              [](const OccupancyRecord& x, const OccupancyRecord& y) {
                return std::tie(x.start, x.end, x.itinerary, x.visit) <
                       std::tie(y.start, y.end, y.itinerary, y.visit);
              });
    sweepOpposite(segment, occupancies);
    std::vector<const OccupancyRecord*> direction[2];
    for (const OccupancyRecord& o : occupancies) direction[o.forward ? 1 : 0].push_back(&o);
    const int capacity = kinematics_.segmentCapacity(map_.segment(segment).length_m);
    for (int d = 0; d < 2; ++d) {
      if (direction[d].size() < 2) continue;
      sweepCapacity(segment, d == 1, direction[d], capacity);
      sweepFifo(segment, d == 1, direction[d]);
    }
  }

  /// Opposite occupancies must not meet, not even at an instant (closed
  /// intervals), so that a MAPF swap with zero-length occupancies is caught.
  void sweepOpposite(SegmentIndex segment, const std::vector<OccupancyRecord>& sorted) {
    const Duration tol = options_.overlap_tolerance;
    std::vector<const OccupancyRecord*> active[2];
    for (const OccupancyRecord& c : sorted) {
      for (auto& list : active) {
        list.erase(std::remove_if(list.begin(), list.end(),
                                  [&](const OccupancyRecord* o) { return o->end + tol < c.start; }),
                   list.end());
      }
      for (const OccupancyRecord* o : active[c.forward ? 0 : 1]) {
        if (o->itinerary == c.itinerary) continue;
        if (c.start > c.end + tol) continue;  // inverted interval (reported as kinematic)
        Violation& v = add(ViolationKind::OppositeDirection, c.start, std::min(o->end, c.end));
        involve(v, o->itinerary, o->visit);
        involve(v, c.itinerary, c.visit);
        onSegment(v, segment, o->forward);
        v.detail = "occupancies " + internal::span(o->start, o->end) + " and " +
                   internal::span(c.start, c.end) + " in opposite directions";
      }
      active[c.forward ? 1 : 0].push_back(&c);
    }
  }

  /// More than `capacity` same-direction occupancies overlapping with positive
  /// length. One violation per episode of excess, naming everyone on the segment.
  void sweepCapacity(SegmentIndex segment, bool forward,
                     const std::vector<const OccupancyRecord*>& records, int capacity) {
    if (static_cast<int>(records.size()) <= capacity) return;
    const Duration tol = options_.overlap_tolerance;
    struct Event {
      Time time;
      int delta;  // -1 leaves (sorted first at equal times), +1 enters
      std::uint32_t record;
    };
    std::vector<Event> events;
    events.reserve(2 * records.size());
    for (std::uint32_t r = 0; r < records.size(); ++r) {
      const OccupancyRecord& o = *records[r];
      if (o.end - o.start <= tol) continue;  // zero length: no positive overlap
      events.push_back({o.start, +1, r});
      // Shifting the end by −tol makes "touching within tol" not overlapping.
      events.push_back({o.end - tol, -1, r});
    }
    std::sort(events.begin(), events.end(), [](const Event& x, const Event& y) {
      return std::tie(x.time, x.delta, x.record) < std::tie(y.time, y.delta, y.record);
    });
    int on_segment = 0;
    int peak = 0;
    Violation* episode = nullptr;
    std::vector<std::uint32_t> present;
    std::vector<std::uint32_t> involved;
    for (const Event& e : events) {
      if (e.delta > 0) {
        ++on_segment;
        present.push_back(e.record);
        if (episode == nullptr && on_segment > capacity) {
          episode = &add(ViolationKind::Capacity, e.time, e.time);
          onSegment(*episode, segment, forward);
          involved = present;
          peak = on_segment;
        } else if (episode != nullptr) {
          involved.push_back(e.record);
          peak = std::max(peak, on_segment);
        }
      } else {
        --on_segment;
        present.erase(std::find(present.begin(), present.end(), e.record));
        if (episode != nullptr && on_segment <= capacity) {
          episode->t_end = e.time + tol;
          std::vector<std::uint32_t> itins;
          for (const std::uint32_t r : involved) itins.push_back(records[r]->itinerary);
          std::sort(itins.begin(), itins.end());
          itins.erase(std::unique(itins.begin(), itins.end()), itins.end());
          for (const std::uint32_t itinerary : itins) episode->robots.push_back(robotOf(itinerary));
          episode->detail = std::to_string(peak) + " robots at once, capacity " +
                            std::to_string(capacity) + " (min(max_robots_per_segment, floor(L/L_n)))";
          episode = nullptr;
        }
      }
    }
  }

  /// Same direction, first in first out: no one who entered later leaves earlier.
  void sweepFifo(SegmentIndex segment, bool forward,
                 const std::vector<const OccupancyRecord*>& sorted) {
    const Duration tol = options_.overlap_tolerance;
    // The latest-leaving record among those that entered strictly earlier, and
    // the latest-leaving one of another robot, so one robot never hides another.
    const OccupancyRecord* best = nullptr;
    const OccupancyRecord* second = nullptr;
    std::size_t j = 0;
    for (std::size_t i = 0; i < sorted.size(); ++i) {
      const OccupancyRecord& c = *sorted[i];
      for (; j < i && sorted[j]->start < c.start - tol; ++j) {
        const OccupancyRecord* o = sorted[j];
        if (best == nullptr || o->end > best->end) {
          if (best != nullptr && best->itinerary != o->itinerary) second = best;
          best = o;
        } else if (o->itinerary != best->itinerary && (second == nullptr || o->end > second->end)) {
          second = o;
        }
      }
      const OccupancyRecord* earlier = (best != nullptr && best->itinerary != c.itinerary) ? best : second;
      if (earlier == nullptr || earlier->itinerary == c.itinerary) continue;
      if (!(c.end < earlier->end - tol)) continue;
      Violation& v = add(ViolationKind::Fifo, c.start, c.end);
      involve(v, earlier->itinerary, earlier->visit);
      involve(v, c.itinerary, c.visit);
      onSegment(v, segment, forward);
      v.detail = "robot " + std::to_string(robotOf(earlier->itinerary)) + " occupies " +
                 internal::span(earlier->start, earlier->end) + ", robot " +
                 std::to_string(robotOf(c.itinerary)) + " enters later and leaves earlier " +
                 internal::span(c.start, c.end);
    }
  }

  // -------------------------------------------------------------- finish ---

  void finish() {
    auto& violations = report_.violations;
    std::sort(violations.begin(), violations.end(), [](const Violation& x, const Violation& y) {
      const double xb = sortKey(x.t_begin);
      const double yb = sortKey(y.t_begin);
      if (xb != yb) return xb < yb;
      if (x.kind != y.kind) return x.kind < y.kind;
      if (x.robots != y.robots) return x.robots < y.robots;
      if (x.station != y.station) return x.station < y.station;
      if (x.segment != y.segment) return x.segment < y.segment;
      return x.visits < y.visits;
    });
    for (const Violation& v : violations) ++report_.counts[static_cast<std::size_t>(v.kind)];
  }

  const track::TrackMap& map_;
  const track::Kinematics& kinematics_;
  const Terms terms_;
  const std::vector<timing::Itinerary>& itineraries_;
  const std::vector<timing::Closure>& closures_;
  const ValidatorOptions options_;
  std::vector<std::vector<WindowRecord>> station_windows_;
  std::vector<std::vector<OccupancyRecord>> segment_occupancies_;
  std::unordered_map<std::uint32_t, std::vector<std::size_t>> station_closures_;
  std::unordered_map<std::uint32_t, std::vector<std::size_t>> segment_closures_;
  ValidationReport report_;
};

}  // namespace

ValidationReport validate(const track::TrackMap& map, const track::Kinematics& kinematics,
                          const std::vector<timing::Itinerary>& itineraries,
                          const std::vector<timing::Closure>& closures,
                          const ValidatorOptions& options) {
  const auto problems = kinematics.problems();
  if (!problems.empty()) {
    throw std::invalid_argument("[validation::validate] invalid kinematics: " + problems.front());
  }
  if (!(options.overlap_tolerance >= 0.0) || !(options.kinematic_tolerance >= 0.0)) {
    throw std::invalid_argument("[validation::validate] tolerances must be >= 0");
  }
  return Checker(map, kinematics, itineraries, closures, options).run();
}

}  // namespace rail_planner::validation
