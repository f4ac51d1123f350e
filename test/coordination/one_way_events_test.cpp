// One-way segments in coordination: the coordinator's initial routes, its
// replans and delay waiting never drive against the direction, through random
// event sequences on random one-way grids (the validator after every event, and
// a direct check of every step); delay waiting refuses a wrong-way route.
#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <stdexcept>
#include <random>

#include "coordination/fixtures.hpp"
#include "fixtures/one_way_fixtures.hpp"
#include "rail_planner/coordination/coordinator.hpp"
#include "rail_planner/coordination/delay_waiting.hpp"
#include "rail_planner/reservation/reservation_table.hpp"
#include "rail_planner/validation/validator.hpp"

namespace rail_planner::coordination {
namespace {

using common::RobotId;
using common::StationIndex;
using test::demoKinematics;

void expectValidAndWithTheDirection(const Coordinator& c, const std::string& where) {
  const auto plans = c.itineraries();
  const auto report = validation::validate(c.map(), c.kinematics(), plans, c.closures());
  ASSERT_TRUE(report.ok()) << where << ": " << report.summary() << "\n"
                           << report.violations[0].describe(c.map());
  for (const auto& itinerary : plans) {
    const auto route = itinerary.route();
    ASSERT_EQ(rail_planner::test::firstWrongWayStep(c.map(), route), route.size())
        << where << ": robot " << itinerary.robot << " drives against a one-way segment";
  }
}

TEST(OneWayCoordinationTest, DelayWaitingRefusesARouteAgainstTheDirection) {
  track::TrackMap map;
  for (int i = 0; i < 3; ++i) map.addStation({i + 1, track::StationKind::Junction, {i * 5.0, 0.0}, ""});
  map.addSegment(0, 1);
  map.addSegment(2, 1, std::nullopt, track::SegmentDirection::Forward);  // only 3 -> 2
  const auto k = demoKinematics();
  const timing::WindowModel model(k);
  const reservation::ReservationTable table(map, k);
  Anchor anchor;
  anchor.station = 0;
  const auto against = scheduleFixedRoute(map, model, table, anchor, {0, 1, 2}, 1, 1);
  EXPECT_FALSE(against);
  EXPECT_EQ(against.reason, "segment 2 -> 3 is one-way the other way");
  anchor.station = 2;
  const auto with = scheduleFixedRoute(map, model, table, anchor, {2, 1, 0}, 1, 1);
  ASSERT_TRUE(with) << with.reason;
  EXPECT_TRUE(validation::validate(map, k, {with.itinerary}).ok());
}

TEST(OneWayCoordinationTest, RandomEventSequencesOnOneWayGridsNeverDriveAgainstTheDirection) {
  std::mt19937 rng(23);
  const auto k = demoKinematics();
  std::map<std::string, int> played;
  int fleets = 0;
  for (int trial = 0; trial < 60; ++trial) {
    const auto base = test::randomGrid(rng, 10, 7, 0.1);
    const auto map = rail_planner::test::withRandomOneWays(base, rng, trial % 2 == 0 ? 0.25 : 0.5);
    // The coordinator takes only requests the track joins (addRequest throws
    // otherwise, as on two-way maps): redraw until every robot has a way.
    auto requests = test::randomRequests(rng, map, 8);
    const auto joined = [&map](const std::vector<Request>& rs) {
      return std::all_of(rs.begin(), rs.end(), [&map](const Request& r) {
        return rail_planner::test::reachableOneWay(map, r.start, r.goal);
      });
    };
    for (int draw = 0; draw < 200 && !joined(requests); ++draw) requests = test::randomRequests(rng, map, 8);
    if (!joined(requests)) continue;
    ++fleets;
    Coordinator c(map, k);
    c.coordinate(requests);
    expectValidAndWithTheDirection(c, "trial " + std::to_string(trial) + " initial");
    RobotId next_id = 100;
    for (int step = 0; step < 12; ++step) {
      const double base_t = std::max(0.0, c.now());
      std::optional<EventResult> result;
      std::string what;
      switch (std::uniform_int_distribution<int>(0, 3)(rng)) {
        case 0: {  // late at a station still ahead
          std::vector<std::pair<RobotId, std::size_t>> options;
          for (const RobotId id : c.robots()) {
            if (c.status(id) != RobotStatus::Planned) continue;
            const auto& visits = c.itinerary(id).visits;
            for (std::size_t i = 1; i + 1 < visits.size(); ++i) {
              if (visits[i].t_in >= base_t) options.emplace_back(id, i);
            }
          }
          if (options.empty()) break;
          const auto [id, i] = options[std::uniform_int_distribution<std::size_t>(0, options.size() - 1)(rng)];
          what = "late";
          result = c.robotLate(id, c.itinerary(id).visits[i].station,
                               std::uniform_real_distribution<double>(2.0, 30.0)(rng));
          break;
        }
        case 1: {
          const auto id = test::randomRobot(rng, c, {RobotStatus::Planned, RobotStatus::Held});
          if (!id) break;
          what = "fault";
          result = c.robotFault(*id, base_t + std::uniform_real_distribution<double>(0.0, 25.0)(rng));
          break;
        }
        case 2: {
          const auto id = test::randomRobot(rng, c, {RobotStatus::Faulted});
          if (!id) break;
          what = "clear";
          result = c.faultCleared(*id, base_t + std::uniform_real_distribution<double>(5.0, 40.0)(rng));
          break;
        }
        case 3: {
          const double now = base_t + std::uniform_real_distribution<double>(0.0, 10.0)(rng);
          const auto r = test::newRequestAt(rng, c, now, next_id);
          if (!r) break;
          ++next_id;
          if (!rail_planner::test::reachableOneWay(map, r->start, r->goal)) {
            EXPECT_THROW(c.addRequest(*r, now), std::invalid_argument);  // and nothing changes
            ++played["cut off"];
            break;
          }
          what = "request";
          result = c.addRequest(*r, now);
          break;
        }
      }
      if (!result) continue;
      ++played[what];
      const std::string where = "trial " + std::to_string(trial) + " step " + std::to_string(step) + " (" + what + ")";
      expectValidAndWithTheDirection(c, where);
      EXPECT_TRUE(result->conflicts_after.empty()) << where;
      if (::testing::Test::HasFatalFailure()) return;
    }
  }
  EXPECT_GT(fleets, 30);
  for (const char* kind : {"late", "fault", "clear", "request"}) EXPECT_GT(played[kind], 5) << kind;
}

}  // namespace
}  // namespace rail_planner::coordination
