// The judge of ros_node_fleet_run (node_fleet_run.sh, inside
// test/netns_run.sh): the real node, the LCM bridge and robot agents run as
// separate processes; this program only listens on LCM, to the agents'
// robot_state_t and to the reservations the bridge sends them, and checks:
//  * every delivery is done (each tasked robot ends parked at its to_station),
//  * no two robots were ever in one station zone, nor head-on on a segment
//    (from the agents' reported positions and the workshop's zone geometry),
//  * the robot that broke down did so on a segment, and was routed around:
//    every other robot's reservation from the fault on until it was cleared
//    keeps off that segment and the zones its body reached into, at least
//    one of them had to change for it, and nobody else's reported body was
//    on that segment meanwhile.
//   lcm_node_fleet_check URL CONFIG FAULTED_ROBOT ROBOT:FROM:TO... [gtest flags]
#include <chrono>
#include <cmath>
#include <iostream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <lcm/lcm-cpp.hpp>

#include "fleet_checks.hpp"
#include "lcm_channels.hpp"
#include "lcm_conversions.hpp"
#include "rail_planner/track/workshop_loader.hpp"

namespace rail_planner_lcm {
namespace {

namespace rp = rail_planner;
using rail_planner_adapters::RailPosition;
using rail_planner_adapters::RobotCondition;
using rail_planner_adapters::RobotReport;
using rp::common::RobotId;
using rp::common::StationIndex;

struct Task {
  RobotId robot;
  rp::common::StationId from, to;
};

std::string g_url, g_config;
RobotId g_faulted = 0;
std::vector<Task> g_tasks;
constexpr double kGiveUpS = 210.0;  // 131 s seen at a load of 11 with the six agents

double unixNow() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

struct Received {
  double at;  // plan time it was received
  rail_planner_adapters::ReservedPlan plan;
};

class Recorder {
 public:
  Recorder(const rp::track::WorkshopConfig& w, double epoch) : w_(w), epoch_(epoch) {}

  void onState(const lcm::ReceiveBuffer*, const std::string&, const robot_state_t* msg) {
    const auto report = fromLcm(*msg, w_.track, epoch_);
    ASSERT_TRUE(report) << report.error();
    reports_[report->robot].push_back(*report);
    if (report->condition == RobotCondition::Fault) faults_.push_back(*report);
    if (report->condition == RobotCondition::Cleared) clears_.push_back(*report);
  }

  void onReservation(const lcm::ReceiveBuffer*, const std::string&, const reservation_t* msg) {
    const auto plan = fromLcm(*msg, w_.track, epoch_);
    ASSERT_TRUE(plan) << plan.error();
    auto& list = plans_[plan->itinerary.robot];
    if (!list.empty() && list.back().plan.plan_id == plan->plan_id) return;  // republished
    list.push_back({unixNow() - epoch_, *plan});
  }

  StationIndex station(rp::common::StationId id) const { return *w_.track.findStation(id); }

  /// Every task's robot parked at its to_station (for 2 s of reports), the fault cleared.
  bool done() const {
    if (clears_.empty()) return false;
    for (const Task& t : g_tasks) {
      const auto found = reports_.find(t.robot);
      if (found == reports_.end() || found->second.empty()) return false;
      const auto& list = found->second;
      const auto at_goal = [&](const RobotReport& r) {
        return r.position.kind == RailPosition::Kind::AtStation && r.position.station == station(t.to);
      };
      if (!at_goal(list.back())) return false;
      std::size_t k = list.size();
      while (k > 0 && at_goal(list[k - 1])) --k;
      if (list.back().time - list[k].time < 2.0) return false;
      const auto plans = plans_.find(t.robot);
      if (plans == plans_.end() || plans->second.back().plan.itinerary.visits.back().station != station(t.to)) {
        return false;
      }
    }
    return true;
  }

  void check() const {
    // Every delivery: it stood at the pickup, and ends parked at the drop.
    for (const Task& t : g_tasks) {
      const auto& list = reports_.at(t.robot);
      bool picked = false;
      for (const auto& r : list) {
        picked = picked || (r.position.kind == RailPosition::Kind::AtStation && r.position.station == station(t.from));
      }
      EXPECT_TRUE(picked) << "robot " << t.robot << " never reported being at its pickup " << t.from;
      EXPECT_EQ(list.back().position.station, station(t.to)) << "robot " << t.robot;
    }
    EXPECT_GT(test::expectNoSharedZoneNorHeadOn(reports_, w_), 0)
        << "no two robots ever used one zone: the scenario checks nothing";

    // The fault: once, on a segment, cleared once.
    ASSERT_EQ(faults_.size(), 1u);
    ASSERT_EQ(clears_.size(), 1u);
    const RobotReport& fault = faults_.front();
    EXPECT_EQ(fault.robot, g_faulted);
    ASSERT_EQ(fault.position.kind, RailPosition::Kind::OnSegment)
        << "robot " << g_faulted << " did not break down between two stations";
    const double t_fault = fault.time;
    const double t_clear = clears_.front().time;
    const auto segment = fault.position.segment;
    const auto zones = test::zonesOf(fault, w_);
    const auto& seg = w_.track.segment(segment);
    std::cerr << "checker: robot " << g_faulted << " broke down at " << t_fault << " s on "
              << w_.track.station(fault.position.from).id << " -> " << w_.track.station(fault.position.to).id << ", "
              << fault.position.offset_m << " m past " << w_.track.station(fault.position.from).id
              << ", zones reached into: " << zones.size() << "; cleared at " << t_clear << " s\n";
    const double lag = w_.kinematics.robot_length_m / w_.kinematics.turn_speed_mps;
    // Whether a plan uses the closed track during [from, until).
    const auto uses = [&](const rp::timing::Itinerary& it, double from, double until) {
      for (std::size_t i = 0; i < it.visits.size(); ++i) {
        const auto& v = it.visits[i];
        if (zones.count(v.station) && v.t_in < until && v.t_out > from) return true;
        if (i + 1 == it.visits.size()) continue;
        const auto& n = it.visits[i + 1];
        const bool on = (v.station == seg.a && n.station == seg.b) || (v.station == seg.b && n.station == seg.a);
        if (on && v.t_out - lag < until && n.t_in + lag > from) return true;
      }
      return false;
    };
    // When the node's reaction reached the robots: the faulted robot's first FAULTED reservation.
    double reacted = -1.0;
    for (const auto& r : plans_.at(g_faulted)) {
      if (r.at >= t_fault - 1.0 && r.plan.status == rp::coordination::RobotStatus::Faulted) {
        reacted = r.at;
        break;
      }
    }
    ASSERT_GE(reacted, 0.0) << "no FAULTED reservation of robot " << g_faulted << " came";
    int had_to_change = 0;
    for (const auto& [robot, list] : plans_) {
      if (robot == g_faulted) continue;
      const Received* in_force = nullptr;  // when it broke down
      for (const auto& r : list) {
        if (r.at <= t_fault) in_force = &r;
      }
      // (The node does not know when the repair comes: its route passing there at all after the fault.)
      if (in_force && uses(in_force->plan.itinerary, t_fault, rp::common::kInfiniteTime)) ++had_to_change;
      for (const auto& r : list) {
        if (r.at < reacted || r.at > t_clear) continue;
        EXPECT_FALSE(uses(r.plan.itinerary, t_fault, t_clear))
            << "robot " << robot << "'s plan " << r.plan.plan_id << " (received at " << r.at
            << " s) enters the track robot " << g_faulted << " stands on before it is cleared";
      }
    }
    EXPECT_GT(had_to_change, 0) << "no other robot's plan crossed the place robot " << g_faulted
                                << " broke down: the scenario checks nothing";
    // Nobody else's body on that segment meanwhile.
    for (const auto& [robot, list] : reports_) {
      if (robot == g_faulted) continue;
      for (const auto& r : list) {
        EXPECT_FALSE(r.time > t_fault && r.time < t_clear && r.position.kind == RailPosition::Kind::OnSegment &&
                     r.position.segment == segment)
            << "robot " << robot << " on the segment robot " << g_faulted << " broke down on, at " << r.time;
      }
    }
    std::cerr << "checker: " << had_to_change << " robot(s) routed around robot " << g_faulted << "\n";
  }

 private:
  const rp::track::WorkshopConfig& w_;
  double epoch_;
  test::Reports reports_;
  std::map<RobotId, std::vector<Received>> plans_;
  std::vector<RobotReport> faults_, clears_;
};

TEST(NodeFleetRun, EveryDeliveryDoneNoConflictTheBrokenDownRobotRoutedAround) {
  const auto workshop = rp::track::loadWorkshopConfig(g_config);
  for (const Task& t : g_tasks) {
    ASSERT_TRUE(workshop.track.findStation(t.from) && workshop.track.findStation(t.to)) << "task of robot " << t.robot;
  }
  lcm::LCM lcm(g_url);
  ASSERT_TRUE(lcm.good());
  const double epoch = std::floor(unixNow()) - 3600.0;  // every stamp the agents send is after it
  Recorder recorder(workshop, epoch);
  lcm.subscribe(kRobotStateChannel, &Recorder::onState, &recorder);
  lcm.subscribe(kReservationChannelPattern, &Recorder::onReservation, &recorder);
  std::cerr << "checker: listening" << std::endl;
  const double give_up = unixNow() + kGiveUpS;
  while (!recorder.done() && unixNow() < give_up) lcm.handleTimeout(50);
  ASSERT_TRUE(recorder.done()) << "not every delivery was done within " << kGiveUpS << " s";
  recorder.check();
}

}  // namespace
}  // namespace rail_planner_lcm

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  if (argc < 5) {
    std::cerr << "usage: lcm_node_fleet_check URL CONFIG FAULTED_ROBOT ROBOT:FROM:TO... [gtest flags]\n";
    return 2;
  }
  rail_planner_lcm::g_url = argv[1];
  rail_planner_lcm::g_config = argv[2];
  rail_planner_lcm::g_faulted = std::stoll(argv[3]);
  for (int i = 4; i < argc; ++i) {
    std::istringstream in(argv[i]);
    rail_planner_lcm::Task t{};
    char c1 = 0, c2 = 0;
    if (!(in >> t.robot >> c1 >> t.from >> c2 >> t.to) || c1 != ':' || c2 != ':') {
      std::cerr << "lcm_node_fleet_check: a task is ROBOT:FROM:TO, not '" << argv[i] << "'\n";
      return 2;
    }
    rail_planner_lcm::g_tasks.push_back(t);
  }
  return RUN_ALL_TESTS();
}
