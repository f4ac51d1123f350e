// DeliveryOrder: a task's stations and robot checked against the workshop,
// and the planning request of its loaded leg.
#include <cmath>

#include <gtest/gtest.h>

#include "adapter_fixtures.hpp"
#include "rail_planner_adapters/delivery_order.hpp"

namespace rail_planner_adapters {
namespace {

using test::smallWorkshop;

DeliveryOrderFields task() {
  DeliveryOrderFields fields;
  fields.task_id = 17;
  fields.from_station = 10;
  fields.to_station = 40;
  return fields;
}

TEST(DeliveryOrderTest, ATaskForAGivenRobotBecomesItsRequest) {
  const auto workshop = smallWorkshop();
  DeliveryOrderFields fields = task();
  fields.has_robot = true;
  fields.robot_id = 7;
  fields.release_time = 30.0;
  const auto order = toDeliveryOrder(fields, workshop, 5.0);
  ASSERT_TRUE(order) << order.error();
  EXPECT_EQ(order->pickup, 0u);
  EXPECT_EQ(order->dropoff, 3u);
  EXPECT_EQ(order->robot, 7);
  EXPECT_FALSE(order->priority);
  EXPECT_DOUBLE_EQ(order->release_time, 30.0);

  const auto request = toRequest(*order, workshop.fleet[0]);
  EXPECT_EQ(request.robot, 7);
  EXPECT_EQ(request.priority, 2);  // the robot's configured priority
  EXPECT_EQ(request.start, 0u);
  EXPECT_EQ(request.goal, 3u);
  EXPECT_DOUBLE_EQ(request.release_time, 30.0);
  EXPECT_EQ(request.name, "task 17");
  EXPECT_THROW(toRequest(*order, workshop.fleet[1]), std::invalid_argument);

  const auto back = toFields(*order, workshop.track);
  ASSERT_TRUE(back) << back.error();
  EXPECT_EQ(back->from_station, 10);
  EXPECT_EQ(back->to_station, 40);
  EXPECT_TRUE(back->has_robot);
  EXPECT_EQ(back->priority, 0);
  EXPECT_EQ(toDeliveryOrder(*back, workshop, 0.0).value(), order.value());
}

TEST(DeliveryOrderTest, NoRobotAndNoReleaseMeanAnyRobotAsSoonAsPossible) {
  const auto workshop = smallWorkshop();
  DeliveryOrderFields fields = task();
  fields.priority = 3;
  const auto order = toDeliveryOrder(fields, workshop, 12.0);
  ASSERT_TRUE(order) << order.error();
  EXPECT_FALSE(order->robot);
  EXPECT_EQ(order->priority, 3);
  EXPECT_DOUBLE_EQ(order->release_time, 12.0);
  const auto request = toRequest(*order, workshop.fleet[1]);  // assigned to robot 8
  EXPECT_EQ(request.robot, 8);
  EXPECT_EQ(request.priority, 3);  // the task's, not robot 8's
}

TEST(DeliveryOrderTest, RejectsBadTasks) {
  const auto workshop = smallWorkshop();
  const auto with = [](auto change) {
    DeliveryOrderFields fields = task();
    change(fields);
    return fields;
  };
  const std::vector<std::pair<DeliveryOrderFields, std::string>> cases = {
      {with([](auto& f) { f.from_station = 99; }), "from_station 99 is not a station of the track"},
      {with([](auto& f) { f.to_station = -4; }), "to_station -4 is not a station"},
      {with([](auto& f) { f.to_station = 10; }), "from_station and to_station are both 10"},
      {with([](auto& f) { f.has_robot = true; f.robot_id = 3; }), "robot 3 is not in the fleet"},
      {with([](auto& f) { f.robot_id = 7; }), "robot_id 7 is set but has_robot is false"},
      {with([](auto& f) { f.priority = -2; }), "priority -2 is not >= 0"},
      {with([](auto& f) { f.release_time = -4.0; }), "release_time is 4 s before the plan epoch"},
      {with([](auto& f) { f.release_time = std::nan(""); }), "release_time is not finite"},
  };
  for (const auto& [fields, expected] : cases) {
    const auto order = toDeliveryOrder(fields, workshop, 0.0);
    ASSERT_FALSE(order) << expected;
    EXPECT_EQ(order.error().rfind("task 17: ", 0), 0u) << order.error();
    EXPECT_NE(order.error().find(expected), std::string::npos) << order.error();
  }
  DeliveryOrder outside;
  outside.task_id = 17;
  outside.pickup = 0;
  outside.dropoff = 8;
  EXPECT_NE(toFields(outside, workshop.track).error().find("dropoff: station index 8 is outside"), std::string::npos);
}

TEST(ExpectedTest, ValueOfAnErrorThrowsWithTheReason) {
  const Expected<int> error = conversionError("no ", 3);
  EXPECT_FALSE(error);
  EXPECT_EQ(error.error(), "no 3");
  try {
    (void)error.value();
    FAIL() << "value() of an error must throw";
  } catch (const std::logic_error& e) {
    EXPECT_NE(std::string(e.what()).find("[Expected::value] no value: no 3"), std::string::npos);
  }
  const Expected<int> value = 4;
  EXPECT_TRUE(value);
  EXPECT_EQ(*value, 4);
  EXPECT_TRUE(value.error().empty());
}

}  // namespace
}  // namespace rail_planner_adapters
