// The planner's side of lcm_fleet_run (fleet_run.sh, inside test/netns_run.sh):
// robot agents run as separate processes on udpm://; this program stands in
// for the planner (a Coordinator: reservations out, a fault and its repair
// re-coordinated, every plan validated) and checks what the robots reported:
// each reached its goal, none ever shared a station zone with another or met
// one head-on on a segment, and the robots that did not break down stayed on
// their reservations.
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
    publishAll();
  }

  void publishAll() {
    for (const auto robot : coordinator_.robots()) publish(robot);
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
  const std::set<rp::common::RobotId>& cleared() const { return cleared_; }
  int replans() const { return replans_; }

 private:
  void validate(const std::string& when) {
    const auto report = rp::validation::validate(workshop_.track, workshop_.kinematics, coordinator_.itineraries(),
                                                 coordinator_.closures());
    EXPECT_TRUE(report.ok()) << when << ": " << report.summary();
  }

  void react(const rp::coordination::EventResult& result, rp::common::RobotId robot) {
    std::cerr << "planner: " << result.event << "\n";
    validate(result.event);
    for (const auto r : coordinator_.robots()) {
      const auto& now_plan = coordinator_.itinerary(r);
      if (r != robot && sameVisits(now_plan, history_[r].back().second)) continue;
      ++plan_ids_[r];
      ++replans_;
      history_[r].push_back({result.time, now_plan});
      std::cerr << "planner: robot " << r << " plan " << plan_ids_[r] << ":";
      for (const auto& v : now_plan.visits) {
        std::cerr << " " << workshop_.track.station(v.station).id << " [" << v.t_in << ", " << v.t_out << "]";
      }
      std::cerr << "\n";
      publish(r);
    }
  }

  void publish(rp::common::RobotId robot) {
    rail_planner_adapters::ReservedPlan plan;
    plan.itinerary = coordinator_.itinerary(robot);
    plan.itinerary.priority = coordinator_.priority(robot);
    plan.status = coordinator_.status(robot);
    plan.strategy = coordinator_.strategy(robot);
    plan.plan_id = plan_ids_[robot];
    const auto msg = toLcm(plan, workshop_.track, epoch_, static_cast<std::int64_t>(unixNow() * 1e6));
    ASSERT_TRUE(msg) << msg.error();
    lcm_.publish(reservationChannel(robot), &*msg);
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
