// The simulator's small parts: event order, random streams, trace lines, quantiles.
#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

#include "rail_planner/sim/event_queue.hpp"
#include "rail_planner/sim/fault_model.hpp"
#include "rail_planner/sim/sim_metrics.hpp"
#include "rail_planner/sim/sim_random.hpp"
#include "rail_planner/sim/trace_writer.hpp"

namespace rail_planner::sim {
namespace {

TEST(EventQueueTest, TimeOrderThenSchedulingOrder) {
  EventQueue q;
  q.schedule({5.0, EventKind::Fault, 1, 0});
  q.schedule({1.0, EventKind::Sample, 0, 0});
  q.schedule({5.0, EventKind::Repair, 2, 0});
  q.schedule({1.0, EventKind::Delay, 3, 0});
  EXPECT_EQ(q.pop().kind, EventKind::Sample);
  EXPECT_EQ(q.pop().kind, EventKind::Delay);
  EXPECT_EQ(q.pop().kind, EventKind::Fault);
  EXPECT_EQ(q.nextTime(), 5.0);
  EXPECT_EQ(q.pop().kind, EventKind::Repair);
  EXPECT_TRUE(q.empty());
  EXPECT_THROW(q.schedule({4.0, EventKind::Sample, 0, 0}), std::invalid_argument);  // before the last popped
  EXPECT_THROW(q.pop(), std::logic_error);
}

TEST(SimRandomTest, SameSeedSameDrawsAndPlausibleMeans) {
  SimRandom a(7), b(7), c(8);
  double sum = 0.0;
  bool differs = false;
  for (int i = 0; i < 20000; ++i) {
    const double x = a.exponential(10.0);
    EXPECT_EQ(x, b.exponential(10.0));
    differs = differs || x != c.exponential(10.0);
    sum += x;
  }
  EXPECT_TRUE(differs);
  EXPECT_NEAR(sum / 20000.0, 10.0, 0.3);
  EXPECT_TRUE(std::isinf(a.exponential(common::kInfiniteTime)));
}

TEST(FaultModelTest, EachRobotHasItsOwnStream) {
  FaultOptions o;
  o.mtbf_s = 1000.0;
  o.mttr_s = 100.0;
  FaultModel one(o, 3), two(o, 3);
  // Robot 2's draws do not depend on whether robot 1 drew first.
  const double first = one.nextFault(1, 0.0);
  (void)first;
  EXPECT_EQ(one.nextFault(2, 0.0), two.nextFault(2, 0.0));
  EXPECT_GE(one.repairDuration(2), 1.0);
  EXPECT_TRUE(std::isinf(one.nextDelay(1, 0.0)));  // no delays asked for
  o.mttr_s = 0.0;
  EXPECT_THROW(FaultModel(o, 1), std::invalid_argument);
}

TEST(FaultModelTest, RandomFaultsAndDelaysStopAtTheCutOffWithTheSameDrawsBefore) {
  FaultOptions o;
  o.mtbf_s = 100.0;
  o.delays_per_hour = 60.0;
  FaultModel all(o, 5);
  o.random_until_s = 250.0;
  FaultModel cut(o, 5);
  // The same draws up to the cut-off, none beyond it.
  common::Time t = 0.0;
  int before = 0;
  for (int i = 0; i < 50; ++i) {
    const common::Time a = all.nextFault(1, t);
    const common::Time c = cut.nextFault(1, t);
    if (a < 250.0) {
      EXPECT_EQ(c, a);
      ++before;
    } else {
      EXPECT_TRUE(std::isinf(c)) << a;
    }
    EXPECT_TRUE(std::isinf(cut.nextDelay(1, 300.0)));
    EXPECT_TRUE(std::isfinite(all.nextDelay(1, 300.0)));
    t = a;
  }
  EXPECT_GT(before, 0);
  o.random_until_s = -1.0;
  EXPECT_THROW(FaultModel(o, 1), std::invalid_argument);
}

TEST(TraceLineTest, FixedDecimalsEscapedStringsNullForInfinity) {
  TraceLine line(12.3456, "leg");
  line.add("robot", static_cast<std::int64_t>(3)).add("why", "a \"quoted\"\nline").add("until", common::kInfiniteTime)
      .add("robots", std::vector<std::int64_t>{1, 2});
  EXPECT_EQ(line.str(), "{\"t\":12.346,\"type\":\"leg\",\"robot\":3,\"why\":\"a \\\"quoted\\\"\\u000aline\","
                        "\"until\":null,\"robots\":[1,2]}");
  std::ostringstream out;
  TraceWriter writer(&out);
  writer.write(line);
  writer.write(TraceLine(0.0, "end"));
  EXPECT_EQ(writer.lines(), 2u);
  EXPECT_EQ(out.str().back(), '\n');
}

TEST(QuantileTest, NearestRank) {
  EXPECT_EQ(quantile({}, 0.5), 0.0);
  EXPECT_EQ(quantile({3.0, 1.0, 2.0}, 0.5), 2.0);
  std::vector<double> hundred;
  for (int i = 1; i <= 100; ++i) hundred.push_back(i);
  EXPECT_EQ(quantile(hundred, 0.95), 95.0);
  EXPECT_EQ(quantile(hundred, 0.99), 99.0);
  EXPECT_EQ(quantile(hundred, 1.0), 100.0);
}

}  // namespace
}  // namespace rail_planner::sim
