// Random fleets on a grid, timed by timing::computeRouteTiming (a derivation
// of the windows independent of the validator's own): the validator must find
// no kinematic fault in them, nothing at all when the robots are far apart in
// time, and, on crowded fleets, exactly the conflicts an all-pairs brute force
// over computeRouteTiming's windows and occupancies finds.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <set>
#include <tuple>

#include "rail_planner/timing/route_timing.hpp"
#include "rail_planner/validation/validator.hpp"
#include "fixtures/track_fixtures.hpp"

namespace rail_planner::validation {
namespace {

using common::kInfiniteTime;
using common::StationIndex;

constexpr double kTol = common::kTimeEpsilon;

track::Kinematics kinematics() { return test::kinematics(1.0, 0.5, 1.0, 1.0, 2); }

struct Fleet {
  std::vector<timing::Itinerary> itineraries;
  std::vector<timing::RouteTiming> timings;
};

Fleet randomFleet(const track::TrackMap& map, int robots, double spread_s, double spacing_s,
                  bool may_park, std::mt19937& rng) {
  const timing::WindowModel model(kinematics());
  Fleet fleet;
  std::uniform_int_distribution<int> length(1, 8);
  std::uniform_real_distribution<double> depart(0.0, spread_s);
  std::uniform_real_distribution<double> wait(0.0, 5.0);
  for (int r = 0; r < robots; ++r) {
    std::vector<StationIndex> route{static_cast<StationIndex>(rng() % map.stationCount())};
    const int n = length(rng);
    for (int i = 0; i < n; ++i) {
      const auto& next = map.neighbours(route.back());
      route.push_back(next[rng() % next.size()].station);  // reversals allowed: 180° turns
    }
    std::vector<double> waits(route.size(), 0.0);
    for (double& w : waits) w = (rng() % 4 == 0) ? wait(rng) : 0.0;
    const bool park = may_park && rng() % 2 == 0;
    const auto timing =
        timing::computeRouteTiming(map, model, route, r * spacing_s + depart(rng), waits, park);
    timing::Itinerary it;
    it.robot = 100 + r;
    for (const auto& w : timing.stations) it.visits.push_back({w.station, w.t_in, w.t_out});
    fleet.itineraries.push_back(it);
    fleet.timings.push_back(timing);
  }
  return fleet;
}

using Pair = std::tuple<std::size_t, std::size_t, std::size_t, std::size_t, std::size_t>;  // place, r1, v1, r2, v2

Pair normalized(std::size_t place, std::size_t r1, std::size_t v1, std::size_t r2, std::size_t v2) {
  if (std::tie(r1, v1) > std::tie(r2, v2)) {
    std::swap(r1, r2);
    std::swap(v1, v2);
  }
  return {place, r1, v1, r2, v2};
}

struct Expected {
  std::set<Pair> node;
  std::set<Pair> occupying;
  std::set<Pair> opposite;
  std::set<std::pair<std::size_t, bool>> capacity;                    // segment, forward
  std::set<std::tuple<std::size_t, std::size_t, std::size_t>> fifo;   // segment, overtaker r, v
};

Expected bruteForce(const track::TrackMap& map, const Fleet& fleet) {
  const timing::WindowModel model(kinematics());
  Expected e;
  const auto& t = fleet.timings;
  const auto holding = [&](const timing::StationWindow& w) {
    return w.t_out == kInfiniteTime || w.t_out - w.t_in > model.passDuration(w.pass) + 1e-6;
  };
  for (std::size_t a = 0; a < t.size(); ++a) {
    for (std::size_t b = a + 1; b < t.size(); ++b) {
      for (std::size_t i = 0; i < t[a].stations.size(); ++i) {
        for (std::size_t j = 0; j < t[b].stations.size(); ++j) {
          const auto& x = t[a].stations[i];
          const auto& y = t[b].stations[j];
          if (x.station != y.station) continue;
          if (!(std::max(x.t_in, y.t_in) < std::min(x.t_out, y.t_out) - kTol)) continue;
          (holding(x) || holding(y) ? e.occupying : e.node).insert(normalized(x.station, a, i, b, j));
        }
      }
      for (std::size_t i = 0; i < t[a].segments.size(); ++i) {
        for (std::size_t j = 0; j < t[b].segments.size(); ++j) {
          const auto& x = t[a].segments[i];
          const auto& y = t[b].segments[j];
          if (x.segment != y.segment) continue;
          if (x.from != y.from) {
            if (std::max(x.t_enter, y.t_enter) <= std::min(x.t_exit, y.t_exit) + kTol) {
              e.opposite.insert(normalized(x.segment, a, i, b, j));
            }
          } else {
            if (x.t_enter < y.t_enter - kTol && x.t_exit > y.t_exit + kTol) e.fifo.insert({x.segment, b, j});
            if (y.t_enter < x.t_enter - kTol && y.t_exit > x.t_exit + kTol) e.fifo.insert({x.segment, a, i});
          }
        }
      }
    }
  }
  // Capacity: the most same-direction occupancies overlapping with positive
  // length is reached just after one of them starts.
  std::vector<std::vector<timing::SegmentOccupancy>> on_segment(map.segmentCount());
  for (const auto& timing : t) {
    for (const auto& o : timing.segments) on_segment[o.segment].push_back(o);
  }
  const auto k = kinematics();
  for (std::size_t s = 0; s < on_segment.size(); ++s) {
    const int capacity = k.segmentCapacity(map.segment(static_cast<common::SegmentIndex>(s)).length_m);
    for (const auto& o : on_segment[s]) {
      if (o.t_exit - o.t_enter <= kTol) continue;
      int count = 0;
      for (const auto& p : on_segment[s]) {
        if (p.from == o.from && p.t_exit - p.t_enter > kTol && p.t_enter <= o.t_enter &&
            o.t_enter < p.t_exit - kTol) {
          ++count;
        }
      }
      if (count > capacity) e.capacity.insert({s, o.from == map.segment(static_cast<common::SegmentIndex>(s)).a});
    }
  }
  return e;
}

Expected fromReport(const track::TrackMap& map, const ValidationReport& report) {
  Expected got;
  const auto r = [](common::RobotId id) { return static_cast<std::size_t>(id - 100); };
  for (const auto& v : report.violations) {
    switch (v.kind) {
      case ViolationKind::Node:
        got.node.insert(normalized(v.station, r(v.robots[0]), v.visits[0], r(v.robots[1]), v.visits[1]));
        break;
      case ViolationKind::Occupying:
        got.occupying.insert(normalized(v.station, r(v.robots[0]), v.visits[0], r(v.robots[1]), v.visits[1]));
        break;
      case ViolationKind::OppositeDirection:
        got.opposite.insert(normalized(v.segment, r(v.robots[0]), v.visits[0], r(v.robots[1]), v.visits[1]));
        break;
      case ViolationKind::Capacity:
        got.capacity.insert({v.segment, v.from == map.segment(v.segment).a});
        break;
      case ViolationKind::Fifo:
        got.fifo.insert({v.segment, r(v.robots[1]), v.visits[1]});
        break;
      default:
        break;
    }
  }
  return got;
}

TEST(ValidatorPropertyTest, RouteTimingOutputIsKinematicallyValid) {
  for (unsigned seed = 1; seed <= 20; ++seed) {
    std::mt19937 rng(seed);
    const auto map = test::randomLengthGrid(5, rng);
    // One robot every 1000 s, none parks: nobody meets anybody.
    const auto fleet = randomFleet(map, 25, 0.0, 1000.0, false, rng);
    const auto report = validate(map, kinematics(), fleet.itineraries);
    EXPECT_TRUE(report.ok()) << "seed " << seed << ": " << report.summary() << "\n"
                             << (report.ok() ? "" : report.violations[0].describe(map));
  }
}

TEST(ValidatorPropertyTest, SweepsAgreeWithAllPairsBruteForce) {
  std::size_t total = 0;
  for (unsigned seed = 1; seed <= 30; ++seed) {
    std::mt19937 rng(seed);
    const auto map = test::randomLengthGrid(4, rng);
    const auto fleet = randomFleet(map, 30, 80.0, 0.0, true, rng);
    const auto report = validate(map, kinematics(), fleet.itineraries);
    EXPECT_EQ(report.count(ViolationKind::Kinematic), 0u) << "seed " << seed;
    const Expected want = bruteForce(map, fleet);
    const Expected got = fromReport(map, report);
    EXPECT_EQ(got.node, want.node) << "seed " << seed;
    EXPECT_EQ(got.occupying, want.occupying) << "seed " << seed;
    EXPECT_EQ(got.opposite, want.opposite) << "seed " << seed;
    EXPECT_EQ(got.capacity, want.capacity) << "seed " << seed;
    EXPECT_EQ(got.fifo, want.fifo) << "seed " << seed;
    // The report holds each pair once.
    EXPECT_EQ(report.count(ViolationKind::Node), want.node.size()) << "seed " << seed;
    EXPECT_EQ(report.count(ViolationKind::Occupying), want.occupying.size()) << "seed " << seed;
    EXPECT_EQ(report.count(ViolationKind::OppositeDirection), want.opposite.size()) << "seed " << seed;
    total += want.node.size() + want.occupying.size() + want.opposite.size() + want.capacity.size();
  }
  EXPECT_GT(total, 100u);  // the fleets are crowded enough to mean something
}

TEST(ValidatorPropertyTest, ReportIsSortedByTime) {
  std::mt19937 rng(7);
  const auto map = test::randomLengthGrid(4, rng);
  const auto fleet = randomFleet(map, 40, 60.0, 0.0, true, rng);
  const auto report = validate(map, kinematics(), fleet.itineraries);
  ASSERT_FALSE(report.ok());
  for (std::size_t i = 1; i < report.violations.size(); ++i) {
    EXPECT_LE(report.violations[i - 1].t_begin, report.violations[i].t_begin);
  }
  std::size_t sum = 0;
  for (const std::size_t c : report.counts) sum += c;
  EXPECT_EQ(sum, report.violations.size());
}

}  // namespace
}  // namespace rail_planner::validation
