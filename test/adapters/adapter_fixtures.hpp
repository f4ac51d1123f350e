#pragma once

// Inputs for the adapters' tests (shared by test/adapters, test/ros, test/lcm):
// a small hand-built track, a UWB anchor table, and a real coordinated plan of
// the demo workshop (checked by the validator) with one robot broken down.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include <Eigen/Core>

#include "rail_planner/coordination/coordinator.hpp"
#include "rail_planner/planning/request_loader.hpp"
#include "rail_planner/track/workshop_config.hpp"
#include "rail_planner/track/workshop_loader.hpp"
#include "rail_planner/uwb/tdoa_csv.hpp"
#include "rail_planner/validation/validator.hpp"
#include "rail_planner_adapters/reserved_plan.hpp"
#include "test_helpers.hpp"

namespace rail_planner_adapters::test {

namespace rp = rail_planner;

/**
 * Stations 10 — 20 — 30 in a line along x (10 m apart), 40 branching off 20
 * along y; 10 is a material station, 30 and 40 workstations. The segment
 * 20-40 is 12 m long (longer than the straight distance). Indices are 0..3 in
 * that order.
 */
inline rp::track::WorkshopConfig smallWorkshop() {
  rp::track::WorkshopConfig workshop;
  workshop.name = "small";
  auto& map = workshop.track;
  map.addStation({10, rp::track::StationKind::MaterialStation, {0.0, 0.0}, "M1"});
  map.addStation({20, rp::track::StationKind::Junction, {10.0, 0.0}, ""});
  map.addStation({30, rp::track::StationKind::Workstation, {20.0, 0.0}, "W1"});
  map.addStation({40, rp::track::StationKind::Workstation, {10.0, 10.0}, "W2"});
  map.addSegment(0, 1);
  map.addSegment(1, 2);
  map.addSegment(1, 3, 12.0);
  workshop.fleet = {{7, 10, 2, 0.0, "r7"}, {8, 30, 1, 0.0, "r8"}};
  return workshop;
}

/// Four anchors at the corners of a 20 m square, 3 m high, ids 101..104.
inline rp::uwb::AnchorTable squareAnchors() {
  rp::uwb::AnchorTable anchors;
  anchors.ids = {101, 102, 103, 104};
  anchors.positions_m.resize(3, 4);
  anchors.positions_m << 0.0, 20.0, 20.0, 0.0,  //
      0.0, 0.0, 20.0, 20.0,                     //
      3.0, 3.0, 3.0, 3.0;
  return anchors;
}

/// The demo workshop (config/workshop_demo.yaml).
inline const rp::track::WorkshopConfig& demoWorkshop() {
  static const rp::track::WorkshopConfig workshop =
      rp::track::loadWorkshopConfig(rp::test::configFile("workshop_demo.yaml"));
  return workshop;
}

/// A coordinated fleet with the reservations the adapters publish.
struct DemoFleet {
  std::vector<ReservedPlan> plans;               ///< one per robot, by robot id
  std::vector<rp::timing::Closure> closures;     ///< robot 3's fault
};

/**
 * The demo requests (config/requests/demo_requests.yaml) coordinated on the
 * demo workshop, then robot 3 breaks down at 40 s: faulted, planned,
 * replanned and open-ended robots, every status the messages carry for a
 * working fleet. The plan is checked by the validator; plan ids are 100 +
 * robot id, the horizon ends at 500 s.
 */
inline DemoFleet demoFleet() {
  const auto& workshop = demoWorkshop();
  rp::coordination::Coordinator coordinator(workshop.track, workshop.kinematics);
  coordinator.coordinate(
      rp::planning::loadFleetRequests(rp::test::configFile("requests/demo_requests.yaml"), workshop));
  coordinator.robotFault(3, 40.0);
  const auto report = rp::validation::validate(workshop.track, workshop.kinematics, coordinator.itineraries(),
                                               coordinator.closures());
  EXPECT_TRUE(report.ok()) << report.summary();
  DemoFleet fleet;
  fleet.closures = coordinator.closures();
  for (const auto robot : coordinator.robots()) {
    ReservedPlan plan;
    plan.itinerary = coordinator.itinerary(robot);
    plan.status = coordinator.status(robot);
    plan.strategy = coordinator.strategy(robot);
    plan.itinerary.priority = coordinator.priority(robot);
    plan.plan_id = 100 + static_cast<std::uint64_t>(robot);
    plan.valid_until = 500.0;
    fleet.plans.push_back(plan);
  }
  return fleet;
}

/// The itineraries of plans (for the validator).
inline std::vector<rp::timing::Itinerary> itinerariesOf(const std::vector<ReservedPlan>& plans) {
  std::vector<rp::timing::Itinerary> itineraries;
  for (const auto& plan : plans) itineraries.push_back(plan.itinerary);
  return itineraries;
}

/// EXPECT two plans to agree on everything the messages carry; times within tolerance_s.
inline void expectSamePlan(const ReservedPlan& a, const ReservedPlan& b, double tolerance_s) {
  EXPECT_EQ(a.itinerary.robot, b.itinerary.robot);
  EXPECT_EQ(a.itinerary.priority, b.itinerary.priority);
  EXPECT_EQ(a.status, b.status);
  EXPECT_EQ(a.strategy, b.strategy);
  EXPECT_EQ(a.plan_id, b.plan_id);
  EXPECT_EQ(a.pass_after, b.pass_after);
  EXPECT_DOUBLE_EQ(a.itinerary.distance_m, b.itinerary.distance_m);
  const auto near = [&](double x, double y, const char* what) {
    if (std::isinf(x) || std::isinf(y)) {
      EXPECT_EQ(x, y) << what;
    } else {
      EXPECT_NEAR(x, y, tolerance_s) << what;
    }
  };
  near(a.valid_until, b.valid_until, "valid_until");
  near(a.itinerary.arrival, b.itinerary.arrival, "arrival");
  near(a.itinerary.departure, b.itinerary.departure, "departure");
  ASSERT_EQ(a.itinerary.visits.size(), b.itinerary.visits.size());
  for (std::size_t k = 0; k < a.itinerary.visits.size(); ++k) {
    EXPECT_EQ(a.itinerary.visits[k].station, b.itinerary.visits[k].station) << "visit " << k;
    near(a.itinerary.visits[k].t_in, b.itinerary.visits[k].t_in, "t_in");
    near(a.itinerary.visits[k].t_out, b.itinerary.visits[k].t_out, "t_out");
  }
}

}  // namespace rail_planner_adapters::test
