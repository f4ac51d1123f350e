// The config-space fallback of the coordinator (issue 15 item 3) and the
// standing knots it unties (issue 14 item 3): robots that prioritized
// coordination leaves held are planned jointly with the robots in their way.
// Every plan goes through the independent validator; robots an event does
// not report keep their itineraries bit for bit.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <map>
#include <random>
#include <string>
#include <vector>

#include "coordination/fixtures.hpp"
#include "coordination/internal/knots.hpp"
#include "fixtures/track_fixtures.hpp"
#include "rail_planner/coordination/coordinator.hpp"
#include "rail_planner/timing/route_timing.hpp"
#include "rail_planner/timing/window_model.hpp"
#include "rail_planner/validation/validator.hpp"

namespace rail_planner::coordination {
namespace {

using common::RobotId;
using common::StationIndex;
using common::Time;
using test::demoKinematics;
using test::expectUntouched;
using test::expectValidInWindow;
using test::snapshot;

// ------------------------------------------------------------ knots ----

TEST(KnotsTest, ACycleOfWaitingRobotsIsOneKnot) {
  const internal::WaitsOn waits{{1, {2}}, {2, {3}}, {3, {1}}, {4, {1}}};
  const auto knots = internal::findKnots(waits);
  ASSERT_EQ(knots.size(), 1u);
  EXPECT_EQ(knots[0], (std::vector<RobotId>{1, 2, 3}));
}

TEST(KnotsTest, AChainIsNoKnotAndTwoCyclesAreTwo) {
  EXPECT_TRUE(internal::findKnots({{1, {2}}, {2, {3}}, {3, {}}}).empty());
  EXPECT_TRUE(internal::findKnots({{1, {1}}}).empty());  // waiting on itself is no knot
  const auto knots = internal::findKnots({{5, {6}}, {6, {5}}, {1, {2}}, {2, {1, 5}}});
  ASSERT_EQ(knots.size(), 2u);
  EXPECT_EQ(knots[0], (std::vector<RobotId>{1, 2}));
  EXPECT_EQ(knots[1], (std::vector<RobotId>{5, 6}));
}

// ------------------------------------------------------------ tracks ----

/// A ring of `ring` junctions 5 m apart, a 5 m spur off every `spur_every`-th.
/// Ring station i has index i; the spurs follow.
track::TrackMap ringWithSpurs(int ring, int spur_every, bool one_way_ring = false) {
  track::TrackMap map;
  const double radius = ring * 5.0 / (2.0 * M_PI);
  for (int i = 0; i < ring; ++i) {
    const double a = 2.0 * M_PI * i / ring;
    map.addStation({i + 1, track::StationKind::Junction, {radius * std::cos(a), radius * std::sin(a)}, ""});
  }
  for (int i = 0; i < ring; ++i) {
    map.addSegment(static_cast<StationIndex>(i), static_cast<StationIndex>((i + 1) % ring), 5.0,
                   one_way_ring ? track::SegmentDirection::Forward : track::SegmentDirection::Both);
  }
  for (int i = 0; i < ring; i += spur_every) {
    const double a = 2.0 * M_PI * i / ring;
    const auto spur = map.addStation(
        {100 + i, track::StationKind::Workstation, {(radius + 5.0) * std::cos(a), (radius + 5.0) * std::sin(a)}, ""});
    map.addSegment(static_cast<StationIndex>(i), spur, 5.0);
  }
  return map;
}

/// A single lane of `lane` stations 5 m apart (indices 0 .. lane − 1) with a
/// one-station siding above every `siding_every`-th one (indices after).
track::TrackMap laneWithSidings(int lane, int siding_every) {
  track::TrackMap map;
  for (int i = 0; i < lane; ++i) map.addStation({i + 1, track::StationKind::Junction, {i * 5.0, 0.0}, ""});
  for (int i = 0; i + 1 < lane; ++i) map.addSegment(static_cast<StationIndex>(i), static_cast<StationIndex>(i + 1));
  for (int i = siding_every; i + 1 < lane; i += siding_every) {
    const auto siding = map.addStation({100 + i, track::StationKind::Workstation, {i * 5.0, 5.0}, ""});
    map.addSegment(static_cast<StationIndex>(i), siding);
  }
  return map;
}

/// The whole plans by the validator (closures included).
void expectValid(const Coordinator& c, const std::string& where) {
  const auto report = validation::validate(c.map(), c.kinematics(), c.itineraries(), c.closures());
  ASSERT_TRUE(report.ok()) << where << ": " << report.summary() << "\n" << report.violations[0].describe(c.map());
}

/// Every robot planned to its goal.
void expectEveryoneHome(const Coordinator& c, const std::string& where) {
  for (const RobotId id : c.robots()) {
    EXPECT_EQ(c.status(id), RobotStatus::Planned)
        << where << ": robot " << id << " " << toString(c.status(id)) << "; the fallback's last search: "
        << c.fallbackTotals().last_status;
    EXPECT_EQ(c.itinerary(id).goal(), c.request(id).goal) << where << ": robot " << id;
  }
}

std::size_t heldCount(const Coordinator& c) {
  std::size_t held = 0;
  for (const RobotId id : c.robots()) held += c.status(id) == RobotStatus::Held ? 1 : 0;
  return held;
}

/// k robots side by side on consecutive stations `at`, each heading for the
/// station of the robot k − 1 − i places on (the order reversed), priority
/// ascending with the id.
std::vector<Request> reversed(const std::vector<StationIndex>& at) {
  std::vector<Request> requests;
  for (std::size_t i = 0; i < at.size(); ++i) {
    requests.push_back(test::request(static_cast<RobotId>(i + 1), static_cast<int>(i + 1), at[i],
                                     at[at.size() - 1 - i]));
  }
  return requests;
}

CoordinatorOptions withFallback(bool on) {
  CoordinatorOptions options;
  options.joint_fallback = on;
  return options;
}

// ----------------------------------------------------- crafted knots ----

TEST(JointFallbackTest, ReversedRobotsInALaneWithSidingsAreUntied) {
  // Prioritized coordination cannot pass robots that stand in a single lane:
  // robots it leaves held wait on each other. The fallback plans them
  // jointly (through the sidings) and everyone gets home.
  const auto map = laneWithSidings(14, 2);
  std::size_t knots = 0;
  for (std::size_t k = 2; k <= 6; ++k) {
    std::vector<StationIndex> at;
    for (std::size_t i = 0; i < k; ++i) at.push_back(static_cast<StationIndex>(3 + i));
    const std::string where = std::to_string(k) + " robots";
    Coordinator without(map, demoKinematics(), withFallback(false));
    without.coordinate(reversed(at));
    EXPECT_GT(heldCount(without), 0u) << where << ": prioritized coordination passes them already";
    Coordinator c(map, demoKinematics(), withFallback(true));
    const CoordinationReport report = c.coordinate(reversed(at));
    expectValid(c, where);
    expectEveryoneHome(c, where);
    EXPECT_TRUE(report.conflicts_after.empty()) << where;
    EXPECT_EQ(report.fallback.knots_untied, report.fallback.knots_found) << where;
    EXPECT_GE(report.fallback.solved, 1u) << where;
    knots += report.fallback.knots_found;
  }
  EXPECT_GT(knots, 0u);
}

TEST(JointFallbackTest, ReversedRobotsOnARingAreUntied) {
  const auto map = ringWithSpurs(16, 4);
  std::size_t knots = 0;
  for (std::size_t k = 2; k <= 6; ++k) {
    std::vector<StationIndex> at;
    for (std::size_t i = 0; i < k; ++i) at.push_back(static_cast<StationIndex>(1 + i));
    const std::string where = std::to_string(k) + " robots";
    Coordinator c(map, demoKinematics(), withFallback(true));
    const CoordinationReport report = c.coordinate(reversed(at));
    expectValid(c, where);
    expectEveryoneHome(c, where);
    EXPECT_EQ(report.fallback.knots_untied, report.fallback.knots_found) << where;
    knots += report.fallback.knots_found;
  }
  EXPECT_GT(knots, 0u);
}

TEST(JointFallbackTest, ReversedRobotsOnAOneWayRingAreUntiedDrivingOnlyForward) {
  // The ring is one-way (spurs two-way): the joint plan may only drive it
  // forward; the validator reports any step against it (wrong_way). Without
  // the fallback, robots are left held here (3 to 5 robots).
  const auto map = ringWithSpurs(16, 4, true);
  for (std::size_t k = 2; k <= 5; ++k) {
    std::vector<StationIndex> at;
    for (std::size_t i = 0; i < k; ++i) at.push_back(static_cast<StationIndex>(1 + i));
    const std::string where = std::to_string(k) + " robots on a one-way ring";
    Coordinator c(map, demoKinematics(), withFallback(true));
    const CoordinationReport report = c.coordinate(reversed(at));
    expectValid(c, where);
    expectEveryoneHome(c, where);
    EXPECT_EQ(report.fallback.knots_untied, report.fallback.knots_found) << where;
  }
}

TEST(JointFallbackTest, AKnotAfterAFaultIsUntiedOnceItClears) {
  // Robots in a lane, a fault in the middle: those meeting it stand; when it
  // clears, the ones left held are planned jointly. Validator after every event.
  const auto map = laneWithSidings(16, 3);
  std::vector<StationIndex> at{2, 4, 5, 7, 9, 11};
  Coordinator c(map, demoKinematics(), withFallback(true));
  c.coordinate(reversed(at));
  expectValid(c, "coordinate");
  const auto before = snapshot(c);
  const EventResult fault = c.robotFault(3, 4.0);
  expectValid(c, "fault");
  expectUntouched(c, before, fault, "fault");
  const auto cleared_before = snapshot(c);
  const EventResult cleared = c.faultCleared(3, 30.0);
  expectValid(c, "cleared");
  expectUntouched(c, cleared_before, cleared, "cleared");
  EXPECT_TRUE(cleared.conflicts_after.empty());
  expectEveryoneHome(c, "after the fault cleared");
  EXPECT_EQ(c.fallbackTotals().knots_untied, c.fallbackTotals().knots_found);
}

// ------------------------------------------------- random fleets ----

/// A robot the fallback re-plans while it stands centred in a zone its old
/// plan passes (past the entry half of its pass there, not yet on its way
/// out) leaves that zone no sooner than it can from standing: the rest of
/// its new pass there (WindowModel::exitFromCentre: half a turn when it
/// turns or reverses there), as sim::MotionModel drives it. Counts the
/// robots checked.
void expectJointExitsFromStanding(const Coordinator& c, const std::map<RobotId, timing::Itinerary>& before,
                                  const EventResult& result, Time t, const std::string& where, std::size_t& checked) {
  const timing::WindowModel model(c.kinematics());
  for (const RobotChange& change : result.changes) {
    if (change.strategy != Strategy::Joint) continue;
    const auto old = before.find(change.robot);
    if (old == before.end()) continue;
    const auto& was = old->second.visits;
    const timing::Itinerary& now = c.itinerary(change.robot);
    const auto was_route = old->second.route();
    const auto now_route = now.route();
    for (std::size_t k = 1; k + 1 < was.size() && k + 1 < now.visits.size(); ++k) {
      const timing::PassKind was_pass = timing::passKindAt(c.map(), c.kinematics(), was_route, k);
      if (t < was[k].t_in + 0.5 * model.passDuration(was_pass) || t > was[k].t_out - model.exitFromCentre(was_pass)) {
        continue;
      }
      // Centred at visit k at t; the new plan keeps it there from the same entry.
      if (now.visits[k].station != was[k].station || now.visits[k].t_in != was[k].t_in) break;
      const timing::PassKind pass = timing::passKindAt(c.map(), c.kinematics(), now_route, k);
      ++checked;
      EXPECT_GE(now.visits[k].t_out + 1e-9, t + model.exitFromCentre(pass))
          << where << ": robot " << change.robot << " stands at station " << c.map().station(was[k].station).id
          << " at " << t << " and is planned to leave it as a " << timing::toString(pass) << " at "
          << now.visits[k].t_out;
      break;
    }
  }
}

/// Random faults and clears on a random track, whole plans or a rolling
/// horizon; the validator after every event; once every fault is cleared
/// (and, windowed, the window rolled on), every robot is planned home.
/// (`standing`: the robots expectJointExitsFromStanding() checked.)
void randomFaults(std::uint32_t seed, double horizon_s, std::size_t& standing) {
  std::mt19937 rng(seed);
  const auto map = rail_planner::test::randomLatticeTrack(seed, 5, 6, 0.15);
  const std::string where0 = "seed " + std::to_string(seed);
  CoordinatorOptions options = withFallback(true);
  options.horizon_s = horizon_s;
  Coordinator c(map, track::Kinematics{}, options);  // 2 m lattice: the defaults fit L_a + L_n
  const int robots = 6 + static_cast<int>(seed % 5);
  c.coordinate(test::randomRequests(rng, map, robots));
  const bool windowed = std::isfinite(horizon_s);
  const auto check = [&](const std::string& where) {
    if (windowed) {
      expectValidInWindow(c, where);
    } else {
      expectValid(c, where);
    }
  };
  check(where0 + " coordinate");
  Time t = 0.0;
  std::vector<RobotId> faulted;
  for (int event = 0; event < 8; ++event) {
    t += std::uniform_real_distribution<double>(2.0, 12.0)(rng);
    const std::string where = where0 + " event " + std::to_string(event) + " at " + std::to_string(t);
    const auto before = snapshot(c);
    EventResult result;
    if (!faulted.empty() && std::bernoulli_distribution(0.5)(rng)) {
      result = c.faultCleared(faulted.back(), t);
      faulted.pop_back();
    } else if (const auto robot = test::randomRobot(rng, c, {RobotStatus::Planned, RobotStatus::Held})) {
      result = c.robotFault(*robot, t);
      faulted.push_back(*robot);
    } else {
      continue;
    }
    ASSERT_NO_FATAL_FAILURE(check(where)) << test::explain(result, map);
    ASSERT_NO_FATAL_FAILURE(expectUntouched(c, before, result, where));
    expectJointExitsFromStanding(c, before, result, t, where, standing);
    if (windowed) {
      c.advanceHorizon(t);
      ASSERT_NO_FATAL_FAILURE(check(where + " roll"));
    }
  }
  while (!faulted.empty()) {
    t += 5.0;
    c.faultCleared(faulted.back(), t);
    faulted.pop_back();
    ASSERT_NO_FATAL_FAILURE(check(where0 + " final clear"));
  }
  if (windowed) {
    for (int roll = 0; roll < 200 && heldCount(c) > 0; ++roll) {
      t += horizon_s / 2;
      c.advanceHorizon(t);
      ASSERT_NO_FATAL_FAILURE(check(where0 + " roll " + std::to_string(roll)));
    }
  }
  expectEveryoneHome(c, where0);
}

TEST(JointFallbackTest, RandomFleetsWithFaultsGetEveryoneHome) {
  std::size_t standing = 0;
  for (std::uint32_t seed = 1; seed <= 12; ++seed) {
    SCOPED_TRACE(seed);
    randomFaults(seed, common::kInfiniteTime, standing);
  }
  EXPECT_GT(standing, 0u) << "no jointly re-planned robot stood in a zone";
}

TEST(JointFallbackTest, RandomFleetsWithFaultsGetEveryoneHomeWithARollingHorizon) {
  std::size_t standing = 0;
  for (std::uint32_t seed = 1; seed <= 12; ++seed) {
    SCOPED_TRACE(seed);
    randomFaults(seed, 60.0, standing);
  }
  EXPECT_GT(standing, 0u) << "no jointly re-planned robot stood in a zone";
}

/// Dense random fleets (14-23 robots on a 7 x 8 lattice) with faults, whole
/// plans: the joint plan is taken only when its timing is conflict-free, and
/// these seeds once gave plans that met themselves, so those robots stayed
/// held: a held robot's fixed drive to where it would stand passed the
/// station another member stood at from the joint plan's start (4, 5, 6, 13;
/// 3, 130, 168: the other stood in front of it at the station it was in),
/// or a member left standing at its goal kept its old plan, which drove on
/// and came back there (295).
TEST(JointFallbackTest, AHeldRobotsDriveToItsStandNeverPassesAnotherMembersStand) {
  for (const std::uint32_t seed : {3u, 4u, 5u, 6u, 13u, 130u, 168u, 295u}) {
    SCOPED_TRACE(seed);
    std::mt19937 rng(seed);
    const auto map = rail_planner::test::randomLatticeTrack(seed, 7, 8, 0.15);
    CoordinatorOptions options = withFallback(true);
    Coordinator c(map, track::Kinematics{}, options);
    const int robots = 14 + static_cast<int>(seed % 10);
    c.coordinate(test::randomRequests(rng, map, robots));
    ASSERT_NO_FATAL_FAILURE(expectValid(c, "coordinate"));
    Time t = 0.0;
    for (int event = 0; event < 4; ++event) {
      t += std::uniform_real_distribution<double>(1.0, 6.0)(rng);
      const auto robot = test::randomRobot(rng, c, {RobotStatus::Planned});
      if (!robot) break;
      const std::string where = "event " + std::to_string(event) + " at " + std::to_string(t);
      const EventResult result = c.robotFault(*robot, t);
      ASSERT_NO_FATAL_FAILURE(expectValid(c, where)) << test::explain(result, map);
      EXPECT_EQ(result.fallback.last_status.find("meets itself"), std::string::npos)
          << where << ": " << result.fallback.last_status;
    }
  }
}

/// What a run of the dense fleet of `seed` (whole plans, 4 faults) ends
/// with: every robot's status and visits, and the fallback's totals.
struct DenseRun {
  std::vector<std::string> robots;  // "id status: station t_in t_out ..." (%a: every bit)
  FallbackFigures totals;
};

DenseRun denseRun(std::uint32_t seed, const CoordinatorOptions& options) {
  std::mt19937 rng(seed);
  const auto map = rail_planner::test::randomLatticeTrack(seed, 7, 8, 0.15);
  Coordinator c(map, track::Kinematics{}, options);
  c.coordinate(test::randomRequests(rng, map, 14 + static_cast<int>(seed % 10)));
  Time t = 0.0;
  for (int event = 0; event < 4; ++event) {
    t += std::uniform_real_distribution<double>(1.0, 6.0)(rng);
    const auto robot = test::randomRobot(rng, c, {RobotStatus::Planned});
    if (!robot) break;
    c.robotFault(*robot, t);
    EXPECT_NO_FATAL_FAILURE(expectValid(c, "seed " + std::to_string(seed) + " event " + std::to_string(event)));
  }
  DenseRun run;
  run.totals = c.fallbackTotals();
  for (const RobotId id : c.robots()) {
    std::string line = std::to_string(id) + " " + toString(c.status(id)) + ":";
    char buffer[96];
    for (const auto& v : c.itinerary(id).visits) {
      std::snprintf(buffer, sizeof buffer, " %u %a %a", v.station, v.t_in, v.t_out);
      line += buffer;
    }
    run.robots.push_back(line);
  }
  return run;
}

void expectSameRun(const DenseRun& a, const DenseRun& b, const std::string& where) {
  EXPECT_EQ(a.robots, b.robots) << where;
  EXPECT_EQ(a.totals.searches, b.totals.searches) << where;
  EXPECT_EQ(a.totals.solved, b.totals.solved) << where;
  EXPECT_EQ(a.totals.work, b.totals.work) << where;
  EXPECT_EQ(a.totals.limited, b.totals.limited) << where;
  EXPECT_EQ(a.totals.last_status, b.totals.last_status) << where;
}

TEST(JointFallbackTest, TheWorkBudgetMakesRunsRepeatable) {
  // The fallback's searches end on their work budget, not the wall clock:
  // the same inputs give bit-identical results on every run, with the clock
  // as a safety net far above the budget or off. A budget small enough to
  // bind (the searches stop short, work_limit) repeats as well.
  std::size_t limited = 0;
  std::size_t searched = 0;
  for (const std::uint32_t seed : {3u, 4u, 5u, 6u, 13u}) {
    const std::string where = "seed " + std::to_string(seed);
    CoordinatorOptions options;  // the default budget and safety net
    const DenseRun first = denseRun(seed, options);
    expectSameRun(first, denseRun(seed, options), where + ", run twice");
    options.joint_time_limit_s = common::kInfiniteTime;
    expectSameRun(first, denseRun(seed, options), where + ", no wall clock");
    searched += first.totals.searches;
    CoordinatorOptions tight;
    tight.joint_max_work = 2000;
    const DenseRun cut = denseRun(seed, tight);
    tight.joint_time_limit_s = common::kInfiniteTime;
    expectSameRun(cut, denseRun(seed, tight), where + ", budget binding");
    limited += cut.totals.limited;
    EXPECT_LE(cut.totals.work, cut.totals.searches * tight.joint_max_work) << where;
  }
  EXPECT_GT(searched, 0u);
  EXPECT_GT(limited, 0u) << "no search reached the small budget";
}

TEST(JointFallbackTest, OffByOptionNothingChanges) {
  const auto map = laneWithSidings(14, 2);
  Coordinator c(map, demoKinematics(), withFallback(false));
  const CoordinationReport report = c.coordinate(reversed({3, 4, 5}));
  EXPECT_EQ(report.fallback.runs, 0u);
  EXPECT_EQ(c.fallbackTotals().searches, 0u);
}

}  // namespace
}  // namespace rail_planner::coordination
