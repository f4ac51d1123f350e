#include "rail_planner/tasks/dispatcher.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <map>
#include <set>

#include "tasks/dispatch_fixtures.hpp"

namespace rail_planner::tasks {
namespace {

using test::at;
using test::demoWorkshop;

DispatchOptions exactOptions(Objective objective) {
  DispatchOptions options;
  options.objective = objective;
  options.time_budget_s = 60.0;  // never binds here: rounds and convergence end the search
  options.max_rounds = 200;
  return options;
}

std::vector<test::Job> jobsOf(const Dispatcher& d, const Assignment& a, bool pending_only) {
  std::vector<test::Job> jobs;
  for (const RobotSchedule& r : a.robots) {
    for (const PlannedDelivery& p : r.deliveries) {
      if (pending_only && p.started) continue;
      jobs.push_back({p.workstation, p.material, p.load_kg, p.release});
    }
  }
  (void)d;
  return jobs;
}

/// Checks what every assignment must satisfy: each delivery once, the depot
/// stocks the material, the payload holds the load, times follow the model.
void expectSound(const Dispatcher& d, const Assignment& a, const std::string& where) {
  const DeliverySetup& setup = d.setup();
  std::set<std::size_t> seen;
  for (const RobotSchedule& r : a.robots) {
    const DeliveryRobot* spec = nullptr;
    for (const DeliveryRobot& s : setup.robots) {
      if (s.id == r.robot) spec = &s;
    }
    ASSERT_NE(spec, nullptr) << where;
    common::Time t = 0.0;
    for (std::size_t k = 0; k < r.deliveries.size(); ++k) {
      const PlannedDelivery& p = r.deliveries[k];
      EXPECT_TRUE(seen.insert(p.delivery).second) << where << ": delivery " << p.delivery << " twice";
      EXPECT_LE(p.load_kg, spec->payload_kg + 1e-9) << where << ": robot " << r.robot << " over capacity";
      bool stocked = false;
      for (const Depot& depot : setup.depots) {
        if (depot.station != p.depot) continue;
        stocked = std::find(depot.stocks.begin(), depot.stocks.end(), p.material) != depot.stocks.end();
      }
      EXPECT_TRUE(stocked) << where << ": robot " << r.robot << " sent to depot without " << p.material;
      EXPECT_GE(p.depart + 1e-9, p.release) << where;
      EXPECT_GE(p.depart + 1e-9, t) << where;
      EXPECT_NEAR(p.load_end - p.load_start, setup.dwell.load_s, 1e-9) << where;
      EXPECT_NEAR(p.complete - p.arrive, setup.dwell.unload_s, 1e-9) << where;
      EXPECT_LE(p.load_start, p.arrive) << where;
      if (k > 0) {
        EXPECT_EQ(p.from, r.deliveries[k - 1].workstation) << where;
      }
      t = p.complete;
    }
  }
  for (const UnassignedDelivery& u : a.unassigned) seen.insert(u.delivery.delivery);
  EXPECT_EQ(seen.size(), *seen.rbegin() + 1) << where << ": a delivery went missing";
}

double objectiveOf(const Assignment& a) { return a.objectiveValue(); }

// ------------------------------------------------------------ brute force --

class BruteForceTest : public ::testing::TestWithParam<Objective> {};

TEST_P(BruteForceTest, SmallInstancesReachTheOptimum) {
  const Objective objective = GetParam();
  int optimal = 0, trials = 0;
  double worst_ratio = 1.0;
  for (std::uint64_t seed = 1; seed <= 12; ++seed) {
    for (const int n : {5, 7}) {
      Dispatcher d(demoWorkshop().track, demoWorkshop().kinematics, test::twoRobotSetup(),
                   exactOptions(objective));
      const Assignment& a = d.addNotifications(test::randomNotifications(seed, n, 300.0), 0.0);
      const std::string where = "seed " + std::to_string(seed) + ", " + std::to_string(n) + " deliveries";
      expectSound(d, a, where);
      ASSERT_TRUE(a.unassigned.empty()) << where;
      std::vector<test::RobotState> robots;
      for (const DeliveryRobot& r : d.setup().robots) robots.push_back({r.start, 0.0, r.payload_kg});
      const test::Cost opt = test::bruteForce(d.setup(), d.travelTimes(), robots,
                                              jobsOf(d, a, false), 0.0, objective);
      const double got = objectiveOf(a);
      const double best = objective == Objective::Makespan ? opt.makespan : opt.sum;
      EXPECT_GE(got, best - 1e-6) << where << ": better than the optimum?";
      // Optimal on every instance (measured: also on 120 of 120 with seeds 1..60).
      EXPECT_LE(got, best + 1e-6) << where;
      worst_ratio = std::max(worst_ratio, got / best);
      optimal += got <= best + 1e-6 ? 1 : 0;
      ++trials;
    }
  }
  std::cout << "[ dispatch ] " << toString(objective) << ": optimal on " << optimal << "/" << trials
            << ", worst ratio " << worst_ratio << "\n";
}

INSTANTIATE_TEST_SUITE_P(Objectives, BruteForceTest,
                         ::testing::Values(Objective::SumOfCompletions, Objective::Makespan),
                         [](const auto& info) { return std::string(toString(info.param)); });

TEST(DispatcherTest, TheReportedTimesAreTheModelsAndLegsChain) {
  Dispatcher d(demoWorkshop().track, demoWorkshop().kinematics, test::twoRobotSetup(),
               exactOptions(Objective::SumOfCompletions));
  const Assignment& a = d.addNotifications(test::randomNotifications(3, 6, 200.0), 0.0);
  expectSound(d, a, "seed 3");
  double sum = 0.0;
  for (std::size_t v = 0; v < a.robots.size(); ++v) {
    const RobotSchedule& r = a.robots[v];
    const DeliveryRobot& spec = d.setup().robots[v];
    std::vector<test::Job> jobs;
    std::vector<int> order;
    for (const PlannedDelivery& p : r.deliveries) {
      order.push_back(static_cast<int>(jobs.size()));
      jobs.push_back({p.workstation, p.material, p.load_kg, p.release});
    }
    const test::Cost c = test::evaluate(d.setup(), d.travelTimes(), {spec.start, 0.0, spec.payload_kg},
                                        jobs, order, 0.0);
    sum += c.sum;
    if (!r.deliveries.empty()) {
      EXPECT_NEAR(c.makespan, r.completion, 1e-6);
      // Legs: from the start, through depot and workstation, then home.
      ASSERT_FALSE(r.legs.empty());
      EXPECT_EQ(r.legs.front().from, spec.start);
      EXPECT_EQ(r.legs.back().to, spec.home);
      EXPECT_EQ(r.legs.back().purpose, Leg::Purpose::Home);
      for (std::size_t k = 1; k < r.legs.size(); ++k) {
        EXPECT_EQ(r.legs[k].from, r.legs[k - 1].to);
        EXPECT_GE(r.legs[k].release, r.legs[k - 1].release);
      }
    }
  }
  EXPECT_NEAR(sum, a.sum_of_completions, 1e-6);
}

TEST(DispatcherTest, SplitsANotificationHeavierThanAnyPayload) {
  DeliverySetup setup = test::twoRobotSetup();
  Dispatcher d(demoWorkshop().track, demoWorkshop().kinematics, setup);
  Notification n{1, at(57), "b", 7, 0.0, std::nullopt};  // 70 kg, the largest payload is 30 kg
  const Assignment& a = d.addNotifications({n}, 0.0);
  expectSound(d, a, "split");
  std::map<int, int> units;
  for (const RobotSchedule& r : a.robots) {
    for (const PlannedDelivery& p : r.deliveries) {
      EXPECT_EQ(p.parts, 3);
      units[p.part] = p.units;
    }
  }
  EXPECT_EQ(units, (std::map<int, int>{{1, 3}, {2, 3}, {3, 1}}));
}

TEST(DispatcherTest, NeverOverCapacityAndOnlyToStockingDepots) {
  // Many heavy b deliveries: only robot 1 carries 30 kg; robot 2 takes the light ones.
  std::vector<Notification> notes;
  const auto ws = test::demoWorkstations();
  for (int i = 0; i < 12; ++i) {
    notes.push_back({i + 1, ws[static_cast<std::size_t>(i * 3) % ws.size()], i % 3 == 0 ? "a" : "b",
                     i % 2 == 0 ? 3 : 1, 10.0 * i, std::nullopt});
  }
  for (const Algorithm algorithm : {Algorithm::RegretLocalSearch, Algorithm::Greedy}) {
    DispatchOptions options;
    options.algorithm = algorithm;
    Dispatcher d(demoWorkshop().track, demoWorkshop().kinematics, test::twoRobotSetup(), options);
    const Assignment& a = d.addNotifications(notes, 0.0);
    expectSound(d, a, algorithm == Algorithm::Greedy ? "greedy" : "regret");
    EXPECT_TRUE(a.unassigned.empty());
    EXPECT_EQ(a.deliveries, 12u);
    for (const PlannedDelivery& p : a.robots[1].deliveries) EXPECT_LE(p.load_kg, 20.0);
  }
}

TEST(DispatcherTest, BeatsOrMatchesTheGreedyBaseline) {
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    const auto notes = test::randomNotifications(seed, 16, 400.0);
    DispatchOptions greedy_options;
    greedy_options.algorithm = Algorithm::Greedy;
    Dispatcher greedy(demoWorkshop().track, demoWorkshop().kinematics, test::twoRobotSetup(), greedy_options);
    Dispatcher best(demoWorkshop().track, demoWorkshop().kinematics, test::twoRobotSetup(),
                    exactOptions(Objective::SumOfCompletions));
    const double g = greedy.addNotifications(notes, 0.0).sum_of_completions;
    const double b = best.addNotifications(notes, 0.0).sum_of_completions;
    EXPECT_LE(b, g + 1e-6) << "seed " << seed;
  }
}

TEST(DispatcherTest, GreedySendsTheNearestIdleRobot) {
  DispatchOptions options;
  options.algorithm = Algorithm::Greedy;
  Dispatcher d(demoWorkshop().track, demoWorkshop().kinematics, test::twoRobotSetup(), options);
  // Workstation 1145 is at the bottom right, near M3 (robot 2); 57 at the top left, near M1.
  const Assignment& a = d.addNotifications(
      {{1, at(1145), "b", 1, 0.0, std::nullopt}, {2, at(57), "a", 1, 0.0, std::nullopt}}, 0.0);
  ASSERT_EQ(a.robots[1].deliveries.size(), 1u);
  EXPECT_EQ(a.robots[1].deliveries[0].notification, 1);
  ASSERT_EQ(a.robots[0].deliveries.size(), 1u);
  EXPECT_EQ(a.robots[0].deliveries[0].notification, 2);
}

// ------------------------------------------------------------------ online --

/// The robots' states after the started deliveries, as the brute force takes them.
std::vector<test::RobotState> statesAfterStarted(const Dispatcher& d, const Assignment& a) {
  std::vector<test::RobotState> out;
  for (std::size_t v = 0; v < a.robots.size(); ++v) {
    const DeliveryRobot& spec = d.setup().robots[v];
    test::RobotState s{spec.start, 0.0, spec.payload_kg, a.robots[v].active};
    for (const PlannedDelivery& p : a.robots[v].deliveries) {
      if (!p.started) continue;
      s.position = p.workstation;
      s.ready = p.complete;
    }
    out.push_back(s);
  }
  return out;
}

TEST(DispatcherTest, NewNotificationsKeepStartedDeliveriesAndReoptimiseTheRest) {
  int reassigned = 0;
  for (std::uint64_t seed = 1; seed <= 8; ++seed) {
    Dispatcher d(demoWorkshop().track, demoWorkshop().kinematics, test::twoRobotSetup(),
                 exactOptions(Objective::SumOfCompletions));
    const Assignment first = d.addNotifications(test::randomNotifications(seed, 5, 150.0), 0.0);
    const common::Time now = 100.0;
    const Assignment& second =
        d.addNotifications(test::randomNotifications(seed + 100, 3, 100.0, 100), now);
    const std::string where = "seed " + std::to_string(seed);
    expectSound(d, second, where);
    // What had started by now stays with its robot, with its times.
    std::map<std::size_t, std::pair<common::RobotId, double>> before, after;
    for (const RobotSchedule& r : first.robots) {
      for (const PlannedDelivery& p : r.deliveries) before[p.delivery] = {r.robot, p.complete};
    }
    for (const RobotSchedule& r : second.robots) {
      for (const PlannedDelivery& p : r.deliveries) {
        after[p.delivery] = {r.robot, p.complete};
        const bool was_started = p.delivery < first.deliveries && [&] {
          for (const RobotSchedule& f : first.robots) {
            for (const PlannedDelivery& q : f.deliveries) {
              if (q.delivery == p.delivery) return q.depart < now;
            }
          }
          return false;
        }();
        EXPECT_EQ(p.started, was_started) << where << " delivery " << p.delivery;
        if (p.started) {
          EXPECT_EQ(before.at(p.delivery).first, r.robot) << where;
          EXPECT_DOUBLE_EQ(before.at(p.delivery).second, p.complete) << where;
        } else {
          EXPECT_GE(p.depart + 1e-9, now) << where << ": a delivery not started sets off before now";
        }
      }
    }
    EXPECT_EQ(after.size(), before.size() + 3) << where;
    for (const auto& [delivery, owner] : before) {
      if (after.count(delivery) != 0 && after.at(delivery).first != owner.first) ++reassigned;
    }
    // The rest is optimal for the robots as the started deliveries leave them.
    const test::Cost opt = test::bruteForce(d.setup(), d.travelTimes(), statesAfterStarted(d, second),
                                            jobsOf(d, second, true), now, Objective::SumOfCompletions);
    double pending_sum = 0.0;
    for (const RobotSchedule& r : second.robots) {
      for (const PlannedDelivery& p : r.deliveries) pending_sum += p.started ? 0.0 : p.complete;
    }
    EXPECT_LE(pending_sum, opt.sum + 1e-6) << where;
    EXPECT_GE(pending_sum, opt.sum - 1e-6) << where;
    EXPECT_EQ(second.stats.reassigned, static_cast<std::size_t>(0) + [&] {
      std::size_t n = 0;
      for (const auto& [delivery, owner] : before) {
        if (after.at(delivery).first != owner.first) ++n;
      }
      return n;
    }()) << where;
  }
  EXPECT_GT(reassigned, 0) << "no instance moved a delivery to another robot";
}

TEST(DispatcherTest, AFaultedRobotsDeliveriesGoToTheOthers) {
  DeliverySetup setup = test::twoRobotSetup();
  setup.robots.push_back({3, 3, at(579), at(579), 30.0, "r3"});
  Dispatcher d(demoWorkshop().track, demoWorkshop().kinematics, setup);
  const Assignment first = d.addNotifications(test::randomNotifications(7, 10, 200.0), 0.0);
  ASSERT_FALSE(first.robots[0].deliveries.empty());
  const common::Time now = 60.0;
  const Assignment& after = d.robotFaulted(1, now);
  expectSound(d, after, "after the fault");
  EXPECT_FALSE(after.robots[0].active);
  for (const PlannedDelivery& p : after.robots[0].deliveries) {
    EXPECT_LE(p.complete, now) << "only what robot 1 completed before the fault stays with it";
  }
  EXPECT_TRUE(after.robots[0].legs.empty() ||
              after.robots[0].legs.back().purpose != Leg::Purpose::Home);
  EXPECT_TRUE(after.unassigned.empty());
  EXPECT_EQ(after.deliveries, first.deliveries);
  std::size_t moved = 0;
  for (const PlannedDelivery& p : first.robots[0].deliveries) moved += p.complete > now ? 1 : 0;
  EXPECT_EQ(after.stats.reassigned >= moved, true);
  // Robot 1 back at M2: it may take work again; nothing is lost.
  const Assignment& repaired = d.robotRepaired(1, at(579), 120.0);
  expectSound(d, repaired, "after the repair");
  EXPECT_TRUE(repaired.robots[0].active);
  EXPECT_EQ(repaired.deliveries, first.deliveries);
}

TEST(DispatcherTest, ADeliveryOnlyTheFaultedRobotCarriesIsReportedUnassigned) {
  DeliverySetup setup = test::twoRobotSetup();
  Dispatcher d(demoWorkshop().track, demoWorkshop().kinematics, setup);
  d.addNotifications({{1, at(57), "b", 3, 500.0, std::nullopt}}, 0.0);  // 30 kg: robot 1 only
  const Assignment& a = d.robotFaulted(1, 10.0);
  ASSERT_EQ(a.unassigned.size(), 1u);
  EXPECT_NE(a.unassigned[0].reason.find("no active robot carries 30 kg"), std::string::npos)
      << a.unassigned[0].reason;
  const Assignment& back = d.robotRepaired(1, at(339), 20.0);
  EXPECT_TRUE(back.unassigned.empty());
  EXPECT_EQ(back.deliveries, 1u);
}

TEST(DispatcherTest, UnreachableWorkstationsAndNoRobotsAreReportedNotPlanned) {
  // 1 (depot) - 2 - 3 (workstation); 4 (workstation) joined to nothing.
  track::TrackMap map;
  map.addStation({1, track::StationKind::MaterialStation, {0.0, 0.0}, ""});
  map.addStation({2, track::StationKind::Junction, {5.0, 0.0}, ""});
  map.addStation({3, track::StationKind::Workstation, {10.0, 0.0}, ""});
  map.addStation({4, track::StationKind::Workstation, {50.0, 50.0}, ""});
  map.addSegment(0, 1);
  map.addSegment(1, 2);
  const track::Kinematics kinematics;
  DeliverySetup setup;
  setup.materials = {{"a", 1.0}};
  setup.depots = {{0, {"a"}}};
  setup.robots = {{7, 1, 1, 1, 10.0, ""}};
  for (const Algorithm algorithm : {Algorithm::RegretLocalSearch, Algorithm::Greedy}) {
    DispatchOptions options;
    options.algorithm = algorithm;
    Dispatcher d(map, kinematics, setup, options);
    const Assignment& a = d.addNotifications(
        {{1, 2, "a", 1, 0.0, std::nullopt}, {2, 3, "a", 1, 0.0, std::nullopt}}, 0.0);
    ASSERT_EQ(a.deliveries, 1u);
    EXPECT_EQ(a.robots[0].deliveries[0].notification, 1);
    ASSERT_EQ(a.unassigned.size(), 1u);
    EXPECT_EQ(a.unassigned[0].delivery.notification, 2);
    EXPECT_NE(a.unassigned[0].reason.find("no robot reaches workstation 4"), std::string::npos)
        << a.unassigned[0].reason;
  }
  setup.robots.clear();
  Dispatcher none(map, kinematics, setup);
  const Assignment& a = none.addNotifications({{1, 2, "a", 1, 0.0, std::nullopt}}, 0.0);
  EXPECT_EQ(a.deliveries, 0u);
  ASSERT_EQ(a.unassigned.size(), 1u);
  EXPECT_NE(a.unassigned[0].reason.find("no active robot carries"), std::string::npos);
}

TEST(DispatcherTest, SameSeedSameResult) {
  for (const std::uint64_t seed : {1u, 2u}) {
    DispatchOptions options;
    options.seed = seed;
    options.max_rounds = 30;
    options.time_budget_s = 60.0;
    const auto notes = test::randomNotifications(11, 20, 300.0);
    Dispatcher a(demoWorkshop().track, demoWorkshop().kinematics, test::twoRobotSetup(), options);
    Dispatcher b(demoWorkshop().track, demoWorkshop().kinematics, test::twoRobotSetup(), options);
    const Assignment x = a.addNotifications(notes, 0.0);
    const Assignment y = b.addNotifications(notes, 0.0);
    ASSERT_EQ(x.robots.size(), y.robots.size());
    for (std::size_t v = 0; v < x.robots.size(); ++v) {
      ASSERT_EQ(x.robots[v].deliveries.size(), y.robots[v].deliveries.size());
      for (std::size_t k = 0; k < x.robots[v].deliveries.size(); ++k) {
        EXPECT_EQ(x.robots[v].deliveries[k].delivery, y.robots[v].deliveries[k].delivery);
        EXPECT_EQ(x.robots[v].deliveries[k].complete, y.robots[v].deliveries[k].complete);
      }
    }
    EXPECT_EQ(x.sum_of_completions, y.sum_of_completions);
    EXPECT_EQ(x.stats.evaluations, y.stats.evaluations);
    EXPECT_EQ(x.stats.stop, StopReason::RoundLimit);
  }
}

TEST(DispatcherTest, TheBudgetTheDeadlineAndTheInterruptStopTheImprovement) {
  const auto notes = test::randomNotifications(5, 30, 300.0);
  DispatchOptions options;
  options.max_evaluations = 500;
  Dispatcher limited(demoWorkshop().track, demoWorkshop().kinematics, test::twoRobotSetup(), options);
  const Assignment& a = limited.addNotifications(notes, 0.0);
  EXPECT_EQ(a.stats.stop, StopReason::EvaluationLimit);
  EXPECT_LE(a.stats.evaluations, 502u);
  expectSound(limited, a, "evaluation limit");

  std::atomic<bool> flag{true};
  options = {};
  options.interrupt_flag = &flag;
  Dispatcher interrupted(demoWorkshop().track, demoWorkshop().kinematics, test::twoRobotSetup(), options);
  const Assignment& b = interrupted.addNotifications(notes, 0.0);
  EXPECT_EQ(b.stats.stop, StopReason::Interrupted);
  EXPECT_EQ(b.deliveries, 30u);  // the construction always finishes

  options = {};
  options.deadline = std::chrono::steady_clock::now();
  Dispatcher late(demoWorkshop().track, demoWorkshop().kinematics, test::twoRobotSetup(), options);
  EXPECT_EQ(late.addNotifications(notes, 0.0).stats.stop, StopReason::Deadline);

  options = {};
  options.time_budget_s = 0.0;
  Dispatcher none(demoWorkshop().track, demoWorkshop().kinematics, test::twoRobotSetup(), options);
  EXPECT_EQ(none.addNotifications(notes, 0.0).stats.stop, StopReason::TimeBudget);
}

TEST(DispatcherTest, BadInputThrowsAndChangesNothing) {
  Dispatcher d(demoWorkshop().track, demoWorkshop().kinematics, test::twoRobotSetup());
  const Assignment before = d.addNotifications(test::randomNotifications(1, 4, 100.0), 50.0);
  const auto same = [&] {
    EXPECT_EQ(d.assignment().deliveries, before.deliveries);
    EXPECT_EQ(d.assignment().sum_of_completions, before.sum_of_completions);
  };
  EXPECT_THROW(d.addNotifications({{1, at(57), "a", 1, 0.0, std::nullopt}}, 60.0), std::invalid_argument);  // id reused
  EXPECT_THROW(d.addNotifications({{9, at(57), "gold", 1, 0.0, std::nullopt}}, 60.0), std::invalid_argument);
  EXPECT_THROW(d.addNotifications({{9, at(57), "a", 0, 0.0, std::nullopt}}, 60.0), std::invalid_argument);
  EXPECT_THROW(d.addNotifications({{9, 100000, "a", 1, 0.0, std::nullopt}}, 60.0), std::invalid_argument);
  EXPECT_THROW(d.addNotifications({{9, at(57), "a", 1, 10.0, 5.0}}, 60.0), std::invalid_argument);
  EXPECT_THROW(d.addNotifications({{9, at(57), "a", 1, 0.0, std::nullopt}, {9, at(57), "a", 1, 0.0, std::nullopt}}, 60.0),
               std::invalid_argument);
  EXPECT_THROW(d.addNotifications({}, 10.0), std::invalid_argument);  // time going back
  EXPECT_THROW(d.robotFaulted(42, 60.0), std::invalid_argument);
  EXPECT_THROW(d.robotRepaired(1, at(339), 60.0), std::invalid_argument);  // not faulted
  same();
  DeliverySetup bad = test::twoRobotSetup();
  bad.robots[1].payload_kg = 0.0;
  EXPECT_THROW(Dispatcher(demoWorkshop().track, demoWorkshop().kinematics, bad), std::invalid_argument);
  bad = test::twoRobotSetup();
  bad.depots[0].stocks = {"gold"};
  EXPECT_THROW(Dispatcher(demoWorkshop().track, demoWorkshop().kinematics, bad), std::invalid_argument);
  bad = test::twoRobotSetup();
  bad.depots.clear();
  EXPECT_THROW(Dispatcher(demoWorkshop().track, demoWorkshop().kinematics, bad), std::invalid_argument);
  DispatchOptions options;
  options.regret_k = 1;
  EXPECT_THROW(Dispatcher(demoWorkshop().track, demoWorkshop().kinematics, test::twoRobotSetup(), options),
               std::invalid_argument);
}

}  // namespace
}  // namespace rail_planner::tasks
