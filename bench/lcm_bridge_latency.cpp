// How long a robot's LATE state takes to come back as its new reservation
// through rail_planner_lcm_bridge, with the traffic of a fleet around it.
// A measured program (not Google Benchmark): lcm_bridge_latency.sh runs it
// inside test/netns_run.sh with a real roscore and the bridge.
//
// Two processes of this program:
//  * `planner`: a planner stand-in on ROS, in place of the node: on each LATE
//    or FAULT RobotStatus of robot r it raises r's plan_id and publishes
//    ReservedPaths with every robot's path (as the node republishes them),
//    without planning: this measures the transport, LCM → bridge → ROS →
//    ROS → bridge → LCM;
//  * `robots`: the fleet's traffic on LCM (its own thread): every robot's OK
//    state at 10 Hz and a TDOA cycle at 2 Hz; and
//  * the probe: ten times a second one robot (round robin) sends LATE and
//    waits for a reservation of that robot with a newer plan_id (2 s at most:
//    then it counts as lost).
//   lcm_bridge_latency planner CONFIG ROBOTS
//   lcm_bridge_latency robots URL CONFIG ROBOTS SAMPLES
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cmath>
#include <map>
#include <optional>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include <lcm/lcm-cpp.hpp>
#include <ros/ros.h>

#include "conversions.hpp"
#include "lcm_channels.hpp"
#include "lcm_conversions.hpp"
#include "node_constants.hpp"
#include "rail_planner/RobotStatus.h"
#include "rail_planner/sim/uwb_tag.hpp"
#include "rail_planner/track/workshop_loader.hpp"

namespace {

namespace rp = rail_planner;
using Clock = std::chrono::steady_clock;

double unixNow() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

/// The planner stand-in: one open-ended hold per robot, republished on each event.
class StandIn {
 public:
  StandIn(const rp::track::WorkshopConfig& workshop, int robots, ros::NodeHandle& node) : workshop_(workshop) {
    const double epoch = std::floor(unixNow());
    for (int r = 1; r <= robots; ++r) {
      rail_planner_adapters::ReservedPlan plan;
      plan.itinerary.robot = r;
      plan.itinerary.visits.push_back({stationOf(r), 0.0, rp::common::kInfiniteTime});
      plan.itinerary.arrival = 0.0;
      plan.plan_id = 1;
      plans_.push_back(plan);
    }
    msg_ = rail_planner_ros::toRos(plans_, workshop.track, epoch, ros::Time(epoch), "map").value();
    pub_ = node.advertise<rail_planner::ReservedPaths>(rail_planner_ros::kReservedPathsTopic, 1, true);
    sub_ = node.subscribe(rail_planner_ros::kRobotStatusTopic, 1000, &StandIn::onStatus, this,
                          ros::TransportHints().tcpNoDelay());
    pub_.publish(msg_);
  }

  rp::common::StationIndex stationOf(int robot) const {
    return static_cast<rp::common::StationIndex>((robot * 7) % workshop_.track.stationCount());
  }

  void onStatus(const rail_planner::RobotStatus::ConstPtr& status) {
    if (status->status != rail_planner::RobotStatus::LATE && status->status != rail_planner::RobotStatus::FAULT) return;
    const auto index = static_cast<std::size_t>(status->robot_id - 1);
    if (index >= msg_.paths.size()) return;
    ++msg_.paths[index].plan_id;
    const ros::Time now = ros::Time::now();
    msg_.header.stamp = now;
    msg_.paths[index].header.stamp = now;
    pub_.publish(msg_);
    if (++events_ % 50 == 0) std::fprintf(stderr, "planner: %d events\n", events_);
  }

 private:
  int events_ = 0;
  const rp::track::WorkshopConfig& workshop_;
  std::vector<rail_planner_adapters::ReservedPlan> plans_;
  rail_planner::ReservedPaths msg_;
  ros::Publisher pub_;
  ros::Subscriber sub_;
};

/// Watches every reservation; `arrived` is set by the first of `robot` newer than `baseline`.
struct Probe {
  void onReservation(const lcm::ReceiveBuffer*, const std::string&, const rail_planner_lcm::reservation_t* msg) {
    auto& newest = newest_plan[msg->robot_id];
    newest = std::max(newest, msg->plan_id);
    if (msg->robot_id == robot && msg->plan_id > baseline && !arrived) arrived = Clock::now();
  }
  std::map<std::int64_t, std::int64_t> newest_plan;
  std::int64_t robot = 0;
  std::int64_t baseline = 0;
  std::optional<Clock::time_point> arrived;
};

}  // namespace

int main(int argc, char** argv) {
  ros::init(argc, argv, "lcm_bridge_latency", ros::init_options::AnonymousName);
  const std::string mode = argc > 1 ? argv[1] : "";
  if (mode == "planner" && argc == 4) {
    const auto workshop = rp::track::loadWorkshopConfig(argv[2]);
    ros::NodeHandle node;
    StandIn stand_in(workshop, std::stoi(argv[3]), node);
    ros::spin();
    return 0;
  }
  if (mode != "robots" || argc != 6) {
    std::fprintf(stderr, "usage: lcm_bridge_latency planner CONFIG ROBOTS | robots URL CONFIG ROBOTS SAMPLES\n");
    return 2;
  }
  const std::string url = argv[2];
  const auto workshop = rp::track::loadWorkshopConfig(argv[3]);
  const int robots = std::stoi(argv[4]);
  const int samples = std::stoi(argv[5]);
  const auto& map = workshop.track;
  const auto stationOf = [&](int robot) {
    return static_cast<rp::common::StationIndex>((robot * 7) % map.stationCount());
  };

  // The fleet's traffic, from its own LCM instance and thread.
  std::atomic<bool> stop{false};
  std::atomic<long> traffic{0};
  std::thread fleet([&] {
    lcm::LCM lcm(url);
    const auto anchors = rp::sim::anchorsAroundTrack(map);
    rp::sim::UwbTag tag(anchors, 0.1, 0.3, 1);
    const double epoch = std::floor(unixNow());
    for (int tick = 0; !stop; ++tick) {
      const auto next = Clock::now() + std::chrono::milliseconds(100);
      for (int r = 1; r <= robots; ++r) {
        rail_planner_adapters::RobotReport report;
        report.robot = r;
        report.position.kind = rail_planner_adapters::RailPosition::Kind::AtStation;
        report.position.station = stationOf(r);
        report.time = unixNow() - epoch;
        const auto state = rail_planner_lcm::toLcm(report, map, epoch).value();
        lcm.publish(rail_planner_lcm::kRobotStateChannel, &state);
        ++traffic;
        if (tick % 5 == r % 5) {
          rail_planner_adapters::RobotTdoaCycle cycle;
          cycle.robot = r;
          cycle.time = report.time;
          cycle.measurement = tag.measure(map.station(report.position.station).position_m);
          const auto tdoa = rail_planner_lcm::toLcm(cycle, anchors, epoch).value();
          lcm.publish(rail_planner_lcm::kTdoaChannel, &tdoa);
          ++traffic;
        }
      }
      std::this_thread::sleep_until(next);
    }
  });

  lcm::LCM lcm(url);
  Probe probe;
  lcm.subscribe(rail_planner_lcm::kReservationChannelPattern, &Probe::onReservation, &probe);
  // Warm-up, until the bridge and the stand-in are connected: the first reservations arrive.
  const auto warm_up_end = Clock::now() + std::chrono::seconds(20);
  probe.robot = 1;
  probe.baseline = 0;
  while (!probe.arrived && Clock::now() < warm_up_end) lcm.handleTimeout(50);
  if (!probe.arrived) {
    std::fprintf(stderr, "lcm_bridge_latency: no reservation came through the bridge\n");
    stop = true;
    fleet.join();
    return 1;
  }
  std::this_thread::sleep_for(std::chrono::seconds(1));  // the traffic settles
  // And until the way back is connected too: robot 1's LATE raises its plan.
  const auto lateOf = [&](int r, double epoch) {
    rail_planner_adapters::RobotReport late;
    late.robot = r;
    late.condition = rail_planner_adapters::RobotCondition::Late;
    late.position.kind = rail_planner_adapters::RailPosition::Kind::AtStation;
    late.position.station = stationOf(r);
    late.delay_s = 3.0;
    late.time = unixNow() - epoch;
    return rail_planner_lcm::toLcm(late, map, epoch).value();
  };
  while (probe.newest_plan[1] < 2 && Clock::now() < warm_up_end + std::chrono::seconds(10)) {
    const auto msg = lateOf(1, std::floor(unixNow()));
    lcm.publish(rail_planner_lcm::kRobotStateChannel, &msg);
    const auto next = Clock::now() + std::chrono::milliseconds(200);
    while (Clock::now() < next) lcm.handleTimeout(10);
  }
  if (probe.newest_plan[1] < 2) {
    std::fprintf(stderr, "lcm_bridge_latency: no LATE came back as a reservation\n");
    stop = true;
    fleet.join();
    return 1;
  }

  std::vector<double> latency_ms;
  int lost = 0;
  const double epoch = std::floor(unixNow());
  const long traffic_before = traffic;
  const auto start = Clock::now();
  for (int k = 0; k < samples; ++k) {
    const auto next = Clock::now() + std::chrono::milliseconds(100);
    const int r = 1 + k % robots;
    while (lcm.handleTimeout(0) > 0) {  // what is queued first: the newest plan of each robot
    }
    probe.robot = r;
    probe.baseline = probe.newest_plan[r];
    probe.arrived.reset();
    const auto msg = lateOf(r, epoch);
    const auto sent = Clock::now();
    lcm.publish(rail_planner_lcm::kRobotStateChannel, &msg);
    const auto give_up = sent + std::chrono::seconds(2);
    while (!probe.arrived && Clock::now() < give_up) lcm.handleTimeout(5);
    if (probe.arrived) {
      latency_ms.push_back(std::chrono::duration<double, std::milli>(*probe.arrived - sent).count());
    } else {
      ++lost;
    }
    std::this_thread::sleep_until(std::max(next, Clock::now()));
  }
  const double seconds = std::chrono::duration<double>(Clock::now() - start).count();
  stop = true;
  fleet.join();

  std::sort(latency_ms.begin(), latency_ms.end());
  const auto at = [&](double q) {
    return latency_ms.empty() ? 0.0 : latency_ms[std::min(latency_ms.size() - 1, static_cast<std::size_t>(q * latency_ms.size()))];
  };
  std::printf("robots %d, background traffic %.0f msg/s (states 10 Hz, TDOA 2 Hz per robot), %zu samples, %d lost\n",
              robots, static_cast<double>(traffic - traffic_before) / seconds, latency_ms.size(), lost);
  std::printf("LATE robot_state_t -> reservation_t through the bridge (no planning): median %.2f ms, p90 %.2f ms, "
              "p99 %.2f ms, max %.2f ms\n",
              at(0.5), at(0.9), at(0.99), latency_ms.empty() ? 0.0 : latency_ms.back());
  return 0;
}
