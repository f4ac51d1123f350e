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
#include <set>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <lcm/lcm-cpp.hpp>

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

/// The station zones a reported body touches (centre ± L_a/2 against zones of L_n).
std::set<rp::common::StationIndex> zonesOf(const RobotReport& r, const rp::track::WorkshopConfig& w) {
  if (r.position.kind == RailPosition::Kind::AtStation) return {r.position.station};
  std::set<rp::common::StationIndex> zones;
  if (r.position.kind != RailPosition::Kind::OnSegment) return zones;  // not stated (driving into a plan's start)
  const double half_body = 0.5 * w.kinematics.robot_length_m;
  const double half_zone = 0.5 * w.kinematics.station_zone_m;
  const double length = w.track.segment(r.position.segment).length_m;
  if (r.position.offset_m - half_body < half_zone - 1e-6) zones.insert(r.position.from);
  if (r.position.offset_m + half_body > length - half_zone + 1e-6) zones.insert(r.position.to);
  return zones;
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

struct Interval {
  rp::common::RobotId robot;
  double begin, end;
};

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
      react(coordinator_.robotFault(report->robot, now), report->robot);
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
    // Zones held and segments driven, from consecutive reports that agree
    // (so at most one report period short of what the robots did).
    std::map<rp::common::StationIndex, std::vector<Interval>> zones;
    std::map<std::pair<rp::common::SegmentIndex, rp::common::StationIndex>, std::vector<Interval>> driving;
    for (const auto& [robot, reports] : reports_) {
      for (std::size_t i = 0; i + 1 < reports.size(); ++i) {
        const auto& a = reports[i];
        const auto& b = reports[i + 1];
        EXPECT_LE(a.time, b.time) << "robot " << robot << " reports out of order";
        const auto za = zonesOf(a, w);
        for (const auto z : zonesOf(b, w)) {
          if (za.count(z)) zones[z].push_back({robot, a.time, b.time});
        }
        if (a.position.kind == RailPosition::Kind::OnSegment && b.position.kind == RailPosition::Kind::OnSegment &&
            a.position.segment == b.position.segment && a.position.from == b.position.from) {
          driving[{a.position.segment, a.position.from}].push_back({robot, a.time, b.time});
        }
      }
    }
    int zone_checks = 0;
    for (const auto& [zone, intervals] : zones) {
      for (const auto& x : intervals) {
        for (const auto& y : intervals) {
          if (x.robot >= y.robot) continue;
          ++zone_checks;
          EXPECT_FALSE(x.begin < y.end - 1e-3 && y.begin < x.end - 1e-3)
              << "robots " << x.robot << " and " << y.robot << " both in the zone of station "
              << w.track.station(zone).id << " during [" << std::max(x.begin, y.begin) << ", "
              << std::min(x.end, y.end) << "] s";
        }
      }
    }
    EXPECT_GT(zone_checks, 0) << "no two robots ever used one zone: the scenario checks nothing";
    for (const auto& [key, intervals] : driving) {
      const auto& s = w.track.segment(key.first);
      const auto opposite = driving.find({key.first, key.second == s.a ? s.b : s.a});
      if (opposite == driving.end()) continue;
      for (const auto& x : intervals) {
        for (const auto& y : opposite->second) {
          EXPECT_FALSE(x.robot != y.robot && x.begin < y.end && y.begin < x.end)
              << "robots " << x.robot << " and " << y.robot << " head-on on segment " << w.track.station(s.a).id
              << "-" << w.track.station(s.b).id;
        }
      }
    }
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
  std::map<rp::common::RobotId, std::vector<RobotReport>> reports_;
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
