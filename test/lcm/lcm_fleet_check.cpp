// The planner's side of lcm_fleet_run and lcm_pass_order_run (fleet_run.sh,
// inside test/netns_run.sh; each runs one of the tests below):
// robot agents run as separate processes on udpm://; this program stands in
// for the planner (a Coordinator: reservations out, a fault and its repair
// re-coordinated, every plan validated) and checks what the robots reported:
// each reached its goal, none ever shared a station zone with another or met
// one head-on on a segment, and the robots that did not break down stayed on
// their reservations. Every reservation goes out with the fleet's pass order.
//   lcm_fleet_check URL CONFIG REQUESTS [gtest flags]
#include <chrono>
#include <cmath>
#include <iostream>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <lcm/lcm-cpp.hpp>

#include "fleet_checks.hpp"
#include "lcm_channels.hpp"
#include "lcm_conversions.hpp"
#include "rail_planner/coordination/coordinator.hpp"
#include "rail_planner/planning/request_loader.hpp"
#include "rail_planner/session/execution_monitor.hpp"
#include "rail_planner/track/workshop_loader.hpp"
#include "rail_planner/validation/validator.hpp"

namespace rail_planner_lcm {
namespace {

namespace rp = rail_planner;
using rail_planner_adapters::RailPosition;
using rail_planner_adapters::RobotCondition;
using rail_planner_adapters::RobotReport;

std::string g_url, g_config, g_requests;

double unixNow() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

bool sameVisits(const rp::timing::Itinerary& a, const rp::timing::Itinerary& b) {
  if (a.visits.size() != b.visits.size()) return false;
  for (std::size_t i = 0; i < a.visits.size(); ++i) {
    const auto& x = a.visits[i];
    const auto& y = b.visits[i];
    if (x.station != y.station || x.t_in != y.t_in || x.t_out != y.t_out) return false;
  }
  return true;
}

/// The planner stand-in and the recorder.
class Planner {
 public:
  Planner(const rp::track::WorkshopConfig& workshop, lcm::LCM& lcm, double epoch)
      : workshop_(workshop), lcm_(lcm), epoch_(epoch), coordinator_(workshop.track, workshop.kinematics) {}

  void start(const std::vector<rp::planning::Request>& requests) {
    coordinator_.coordinate(requests);
    validate("the initial plan");
    for (const auto robot : coordinator_.robots()) {
      plan_ids_[robot] = 1;
      history_[robot].push_back({-rp::common::kInfiniteTime, coordinator_.itinerary(robot)});
    }
    for (const auto& plan : plans()) sent_[plan.itinerary.robot] = plan.pass_after;
    publishAll();
  }

  /// Every robot's plan as it goes out, with the fleet's pass order.
  std::vector<rail_planner_adapters::ReservedPlan> plans() const {
    std::vector<rail_planner_adapters::ReservedPlan> all;
    for (const auto robot : coordinator_.robots()) {
      rail_planner_adapters::ReservedPlan plan;
      plan.itinerary = coordinator_.itinerary(robot);
      plan.itinerary.priority = coordinator_.priority(robot);
      plan.status = coordinator_.status(robot);
      plan.strategy = coordinator_.strategy(robot);
      plan.plan_id = static_cast<std::uint64_t>(plan_ids_.at(robot));
      all.push_back(plan);
    }
    rail_planner_adapters::setPassOrder(all);
    return all;
  }

  /// Publishes every robot's plan (toLcm of the fleet: the pass order in the visits).
  void publishAll() {
    const auto all = plans();
    const auto msgs = toLcm(all, workshop_.track, epoch_, static_cast<std::int64_t>(unixNow() * 1e6));
    for (std::size_t i = 0; i < all.size(); ++i) {
      ASSERT_TRUE(msgs[i]) << msgs[i].error();
      lcm_.publish(reservationChannel(all[i].itinerary.robot), &*msgs[i]);
      for (const auto& visit : msgs[i]->visits) named_ += visit.num_after;
    }
  }

  void onState(const lcm::ReceiveBuffer*, const std::string&, const robot_state_t* msg) {
    if (msg->utime < static_cast<std::int64_t>(epoch_ * 1e6)) return;  // standing at home before plan time 0
    const auto report = fromLcm(*msg, workshop_.track, epoch_);
    ASSERT_TRUE(report) << report.error();
    reports_[report->robot].push_back(*report);
    const double now = std::max(report->time, coordinator_.now());
    if (report->condition == RobotCondition::Fault) {
      // Where it says it stands, as the node takes it.
      std::optional<rp::coordination::StopPlace> where;
      if (report->position.kind == RailPosition::Kind::AtStation) {
        where = rp::coordination::StopPlace::atStation(report->position.station);
      } else if (report->position.kind == RailPosition::Kind::OnSegment) {
        where = rp::coordination::StopPlace::onSegment(report->position.segment, report->position.to,
                                                       report->position.offset_m);
      }
      react(coordinator_.robotFault(report->robot, now, where), report->robot);
      faults_.insert(report->robot);
    } else if (report->condition == RobotCondition::Cleared) {
      react(coordinator_.faultCleared(report->robot, now), report->robot);
      cleared_.insert(report->robot);
    }
  }

  bool allArrived(double plan_now) const {
    for (const auto robot : coordinator_.robots()) {
      const auto& it = coordinator_.itinerary(robot);
      if (plan_now < it.arrival + 1.0) return false;
      const auto found = reports_.find(robot);
      if (found == reports_.end()) return false;
      const auto& last = found->second.back();
      if (last.position.kind != RailPosition::Kind::AtStation || last.position.station != it.goal()) return false;
    }
    return true;
  }

  void checkWhatTheRobotsReported() const {
    const auto& w = workshop_;
    for (const auto robot : coordinator_.robots()) {
      const auto found = reports_.find(robot);
      ASSERT_NE(found, reports_.end()) << "robot " << robot << " reported nothing";
      EXPECT_GT(found->second.size(), 100u) << "robot " << robot;
      const auto& last = found->second.back();
      EXPECT_EQ(last.position.kind, RailPosition::Kind::AtStation) << robot;
      EXPECT_EQ(last.position.station, coordinator_.itinerary(robot).goal()) << "robot " << robot << " is not at its goal";
    }
    EXPECT_GT(test::expectNoSharedZoneNorHeadOn(reports_, w), 0)
        << "no two robots ever used one zone: the scenario checks nothing";
    // The robots that never broke down followed their reservations.
    const rp::session::ExecutionMonitor monitor(w.track, w.kinematics, 1.0, 1.0);
    for (const auto& [robot, reports] : reports_) {
      if (faults_.count(robot)) continue;
      for (const auto& r : reports) {
        ASSERT_NE(r.position.kind, RailPosition::Kind::Unknown) << "robot " << robot << " at " << r.time;
        const auto& plan = planAt(robot, r.time);
        const auto position = r.position.kind == RailPosition::Kind::AtStation
                                  ? rp::session::RailPosition::atStation(r.position.station)
                                  : rp::session::RailPosition::onSegmentFrom(w.track, r.position.segment,
                                                                            r.position.from, r.position.offset_m);
        const auto check = monitor.check(plan, position, r.time);
        ASSERT_TRUE(check) << "robot " << robot << " off its route at " << r.time;
        EXPECT_EQ(check->progress, rp::session::Progress::OnPlan)
            << "robot " << robot << " at " << r.time << " s: delay " << check->delay_s << " s";
      }
    }
  }

  const std::set<rp::common::RobotId>& faults() const { return faults_; }
  const test::Reports& reports() const { return reports_; }
  const rp::track::WorkshopConfig& workshop() const { return workshop_; }
  const std::set<rp::common::RobotId>& cleared() const { return cleared_; }
  int replans() const { return replans_; }
  /// How many robots the visits of the published reservations named in all (the pass order).
  long namedInPassOrders() const { return named_; }

 private:
  void validate(const std::string& when) {
    const auto report = rp::validation::validate(workshop_.track, workshop_.kinematics, coordinator_.itineraries(),
                                                 coordinator_.closures());
    EXPECT_TRUE(report.ok()) << when << ": " << report.summary();
  }

  void react(const rp::coordination::EventResult& result, rp::common::RobotId robot) {
    std::cerr << "planner: " << result.event << "\n";
    validate(result.event);
    bool any = false;
    for (const auto& plan : plans()) {
      const auto r = plan.itinerary.robot;
      const auto& now_plan = plan.itinerary;
      // A new plan id for a changed plan: its visits, or its pass order.
      if (r != robot && sameVisits(now_plan, history_[r].back().second) && plan.pass_after == sent_[r]) continue;
      ++plan_ids_[r];
      ++replans_;
      any = true;
      history_[r].push_back({result.time, now_plan});
      sent_[r] = plan.pass_after;
      std::cerr << "planner: robot " << r << " plan " << plan_ids_[r] << ":";
      for (const auto& v : now_plan.visits) {
        std::cerr << " " << workshop_.track.station(v.station).id << " [" << v.t_in << ", " << v.t_out << "]";
      }
      std::cerr << "\n";
    }
    if (any) publishAll();
  }

  const rp::timing::Itinerary& planAt(rp::common::RobotId robot, double t) const {
    const auto& plans = history_.at(robot);
    std::size_t k = 0;
    while (k + 1 < plans.size() && plans[k + 1].first <= t) ++k;
    return plans[k].second;
  }

  const rp::track::WorkshopConfig& workshop_;
  lcm::LCM& lcm_;
  double epoch_;
  rp::coordination::Coordinator coordinator_;
  std::map<rp::common::RobotId, std::int64_t> plan_ids_;
  std::map<rp::common::RobotId, std::vector<std::pair<double, rp::timing::Itinerary>>> history_;
  std::map<rp::common::RobotId, std::vector<std::vector<rp::common::RobotId>>> sent_;  ///< pass order last sent
  long named_ = 0;
  test::Reports reports_;
  std::set<rp::common::RobotId> faults_, cleared_;
  int replans_ = 0;
};

TEST(LcmFleetRun, RobotsFollowTheirReservationsWithoutConflict) {
  const auto workshop = rp::track::loadWorkshopConfig(g_config);
  const auto requests = rp::planning::loadFleetRequests(g_requests, workshop);
  lcm::LCM lcm(g_url);
  ASSERT_TRUE(lcm.good());
  const double epoch = std::floor(unixNow()) + 3.0;  // plan time 0, when the robots set off
  Planner planner(workshop, lcm, epoch);
  lcm.subscribe(kRobotStateChannel, &Planner::onState, &planner);
  planner.start(requests);

  const double give_up = unixNow() + 70.0;
  double next_republish = unixNow() + 1.0;
  while (!planner.allArrived(unixNow() - epoch) && unixNow() < give_up) {
    lcm.handleTimeout(20);
    if (unixNow() >= next_republish) {  // robots that started late, or lost one
      planner.publishAll();
      next_republish = unixNow() + 1.0;
    }
  }
  ASSERT_TRUE(planner.allArrived(unixNow() - epoch)) << "not every robot reached its goal in time";
  planner.checkWhatTheRobotsReported();
  EXPECT_EQ(planner.faults(), (std::set<rp::common::RobotId>{2}));
  EXPECT_EQ(planner.cleared(), (std::set<rp::common::RobotId>{2}));
  EXPECT_GE(planner.replans(), 2);
  std::cerr << "planner: every robot at its goal after " << (unixNow() - epoch) << " s, " << planner.replans()
            << " plans re-sent after events\n";
}

// lcm_pass_order_run: robot 2 is made late (stopped 0.5 s after it sets off,
// for 25 s, still in the zone of M2 = 579, which robot 3 is to enter after it
// at 23.5 s) and nobody re-plans (the stand-in reacts to faults only, and
// none comes): the robots behind it in the pass order wait for it where they
// are, and everyone still gets to its goal without two robots in one zone.
TEST(LcmFleetRun, ALateRobotsFollowersWaitForItByThePassOrder) {
  const auto workshop = rp::track::loadWorkshopConfig(g_config);
  const auto requests = rp::planning::loadFleetRequests(g_requests, workshop);
  lcm::LCM lcm(g_url);
  ASSERT_TRUE(lcm.good());
  const double epoch = std::floor(unixNow()) + 3.0;
  Planner planner(workshop, lcm, epoch);
  lcm.subscribe(kRobotStateChannel, &Planner::onState, &planner);
  planner.start(requests);
  const auto initial = planner.plans();
  for (const auto& plan : initial) {
    std::cerr << "planner: robot " << plan.itinerary.robot << " plan 1:";
    for (std::size_t k = 0; k < plan.itinerary.visits.size(); ++k) {
      const auto& v = plan.itinerary.visits[k];
      std::cerr << " " << workshop.track.station(v.station).id << " [" << v.t_in << ", " << v.t_out << "]";
      if (!plan.pass_after.empty() && !plan.pass_after[k].empty()) std::cerr << " after " << plan.pass_after[k][0];
    }
    std::cerr << "\n";
  }

  const double give_up = unixNow() + 70.0;
  double next_republish = unixNow() + 1.0;
  while (!planner.allArrived(unixNow() - epoch) && unixNow() < give_up) {
    lcm.handleTimeout(20);
    if (unixNow() >= next_republish) {
      planner.publishAll();
      next_republish = unixNow() + 1.0;
    }
  }
  ASSERT_TRUE(planner.allArrived(unixNow() - epoch)) << "not every robot reached its goal in time";
  EXPECT_GT(test::expectNoSharedZoneNorHeadOn(planner.reports(), workshop), 0);
  EXPECT_TRUE(planner.faults().empty());
  EXPECT_EQ(planner.replans(), 0) << "no event re-planned anyone: the order alone kept them apart";
  EXPECT_GT(planner.namedInPassOrders(), 0);

  // Robot 2 was late.
  const auto& reports = planner.reports();
  bool late = false;
  for (const auto& r : reports.at(2)) late = late || r.condition == RobotCondition::Late;
  EXPECT_TRUE(late) << "robot 2 never reported LATE";
  // Each robot the order put right behind robot 2 at a station entered that
  // zone only after robot 2 had left it; at least one of them had to wait there.
  const auto inZone = [&](const RobotReport& r, rp::common::StationIndex station) {
    return test::zonesOf(r, workshop).count(station) > 0;
  };
  int followers = 0;
  double longest_wait = 0.0;
  for (const auto& plan : initial) {
    for (std::size_t k = 0; k < plan.pass_after.size(); ++k) {
      if (plan.pass_after[k] != std::vector<rp::common::RobotId>{2}) continue;
      const auto robot = plan.itinerary.robot;
      const auto station = plan.itinerary.visits[k].station;
      double leader_out = -rp::common::kInfiniteTime;
      for (const auto& r : reports.at(2)) {
        if (inZone(r, station)) leader_out = std::max(leader_out, r.time);
      }
      std::optional<double> entered;
      for (const auto& r : reports.at(robot)) {
        if (!entered && inZone(r, station)) entered = r.time;
      }
      ASSERT_TRUE(entered) << "robot " << robot << " never reached station " << workshop.track.station(station).id;
      ++followers;
      EXPECT_GE(*entered, leader_out - test::kHandOverJitterS)
          << "robot " << robot << " entered station " << workshop.track.station(station).id << " at " << *entered
          << " s, robot 2 was there until " << leader_out << " s";
      longest_wait = std::max(longest_wait, *entered - plan.itinerary.visits[k].t_in);
      std::cerr << "planner: robot " << robot << " entered station " << workshop.track.station(station).id
                << " at " << *entered << " s (planned " << plan.itinerary.visits[k].t_in << " s), robot 2 left it at "
                << leader_out << " s\n";
    }
  }
  EXPECT_GT(followers, 0) << "nobody follows robot 2 anywhere: the scenario checks nothing";
  EXPECT_GT(longest_wait, 2.0) << "no follower had to wait for robot 2";
}

}  // namespace
}  // namespace rail_planner_lcm

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  if (argc < 4) {
    std::cerr << "usage: lcm_fleet_check URL CONFIG REQUESTS [gtest flags]\n";
    return 2;
  }
  rail_planner_lcm::g_url = argv[1];
  rail_planner_lcm::g_config = argv[2];
  rail_planner_lcm::g_requests = argv[3];
  return RUN_ALL_TESTS();
}
