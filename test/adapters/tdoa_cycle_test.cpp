// RobotTdoaCycle: anchor ids to the table's columns, the covariance in either
// form, and a converted cycle that the solver turns into the true position.
#include <cmath>

#include <gtest/gtest.h>

#include "adapter_fixtures.hpp"
#include "rail_planner/uwb/tdoa_solver.hpp"
#include "rail_planner_adapters/tdoa_cycle.hpp"

namespace rail_planner_adapters {
namespace {

using test::squareAnchors;

/// Noise-free pairs (101,102), (101,103), (104,102) of a tag at `tag`, variances 0.01.
TdoaCycleFields cycleAt(const Eigen::Vector3d& tag) {
  const auto anchors = squareAnchors();
  TdoaCycleFields fields;
  fields.robot = 5;
  fields.time = 12.5;
  fields.anchor_a = {101, 101, 104};
  fields.anchor_b = {102, 103, 102};
  const auto d = [&](int column) { return (anchors.positions_m.col(column) - tag).norm(); };
  fields.range_diff_m = {d(1) - d(0), d(2) - d(0), d(1) - d(3)};
  fields.covariance_m2 = {0.01, 0.01, 0.01};
  return fields;
}

TEST(TdoaCycleTest, MapsIdsToColumnsAndSolvesToTheTag) {
  const auto anchors = squareAnchors();
  const Eigen::Vector3d tag(6.0, 13.0, 1.0);
  const auto cycle = toTdoaCycle(cycleAt(tag), anchors);
  ASSERT_TRUE(cycle) << cycle.error();
  EXPECT_EQ(cycle->robot, 5);
  EXPECT_DOUBLE_EQ(cycle->time, 12.5);
  ASSERT_EQ(cycle->measurement.pairs.size(), 3u);
  EXPECT_EQ(cycle->measurement.pairs[2].a, 3);
  EXPECT_EQ(cycle->measurement.pairs[2].b, 1);
  rail_planner::test::expectNear(cycle->measurement.covariance, Eigen::MatrixXd(0.01 * Eigen::MatrixXd::Identity(3, 3)),
                                 0.0);
  // The core's prediction agrees with the message's d_B − d_A convention.
  rail_planner::test::expectNear(
      rail_planner::uwb::predictRangeDifferences(anchors.positions_m, cycle->measurement.pairs, tag),
      cycle->measurement.range_diff_m, 1e-12);
  rail_planner::uwb::SolveOptions options;
  options.known_z_m = 1.0;
  const auto fix = rail_planner::uwb::solveTdoa(anchors.positions_m, cycle->measurement, options);
  ASSERT_TRUE(fix) << fix.detail;
  EXPECT_NEAR((fix.position_m - tag).norm(), 0.0, 1e-6);
}

TEST(TdoaCycleTest, CovarianceTravelsAsVariancesOrAsTheFullMatrix) {
  const auto anchors = squareAnchors();
  const auto diagonal = toTdoaCycle(cycleAt({5.0, 5.0, 1.0}), anchors).value();
  const auto diagonal_fields = toFields(diagonal, anchors);
  ASSERT_TRUE(diagonal_fields) << diagonal_fields.error();
  EXPECT_EQ(diagonal_fields->covariance_m2, (std::vector<double>{0.01, 0.01, 0.01}));
  EXPECT_EQ(diagonal_fields->anchor_a, (std::vector<int>{101, 101, 104}));
  EXPECT_EQ(diagonal_fields->anchor_b, (std::vector<int>{102, 103, 102}));

  // Chained differences are correlated: Cov(r_k, r_l) = σ² min(k, l).
  RobotTdoaCycle chained = diagonal;
  chained.measurement.covariance << 0.01, 0.01, 0.01, 0.01, 0.02, 0.02, 0.01, 0.02, 0.03;
  const auto full = toFields(chained, anchors);
  ASSERT_TRUE(full) << full.error();
  ASSERT_EQ(full->covariance_m2.size(), 9u);
  EXPECT_DOUBLE_EQ(full->covariance_m2[5], 0.02);  // row 1, column 2
  const auto back = toTdoaCycle(*full, anchors);
  ASSERT_TRUE(back) << back.error();
  rail_planner::test::expectNear(back->measurement.covariance, chained.measurement.covariance, 0.0);
  rail_planner::test::expectNear(back->measurement.range_diff_m, chained.measurement.range_diff_m, 0.0);
}

TEST(TdoaCycleTest, RejectsMalformedCycles) {
  const auto anchors = squareAnchors();
  const auto with = [](auto change) {
    TdoaCycleFields fields = cycleAt({5.0, 5.0, 1.0});
    change(fields);
    return fields;
  };
  const std::vector<std::pair<TdoaCycleFields, std::string>> cases = {
      {with([](auto& f) { f.anchor_a.clear(); f.anchor_b.clear(); f.range_diff_m.clear(); f.covariance_m2.clear(); }),
       "no pairs"},
      {with([](auto& f) { f.anchor_b.pop_back(); }), "have 3, 2 and 3 entries"},
      {with([](auto& f) { f.anchor_b[1] = 999; }), "pair 1 names anchor 999, which is not in the anchor table"},
      {with([](auto& f) { f.anchor_a[0] = 555; }), "pair 0 names anchor 555"},
      {with([](auto& f) { f.anchor_b[2] = 104; }), "pair 2 pairs anchor 104 with itself"},
      {with([](auto& f) { f.range_diff_m[0] = std::nan(""); }), "range_diff_m[0] is not finite"},
      {with([](auto& f) { f.covariance_m2 = {0.01, 0.01}; }), "covariance_m2 has 2 values; 3 pairs need 3 variances or 9"},
      {with([](auto& f) { f.covariance_m2[1] = 0.0; }), "variance covariance_m2[1] = 0 is not > 0"},
      {with([](auto& f) { f.covariance_m2[2] = INFINITY; }), "covariance_m2[2] is not finite"},
      {with([](auto& f) { f.covariance_m2 = {1, 0.5, 0, 0.4, 1, 0, 0, 0, 1}; }), "is not symmetric: entry (0,1)"},
      {with([](auto& f) { f.covariance_m2 = {1, 2, 0, 2, 1, 0, 0, 0, 1}; }), "is not positive definite"},
      {with([](auto& f) { f.time = -0.5; }), "stamp is 0.5 s before the plan epoch"},
  };
  for (const auto& [fields, expected] : cases) {
    const auto cycle = toTdoaCycle(fields, anchors);
    ASSERT_FALSE(cycle) << expected;
    EXPECT_EQ(cycle.error().rfind("TDOA cycle of robot 5: ", 0), 0u) << cycle.error();
    EXPECT_NE(cycle.error().find(expected), std::string::npos) << cycle.error();
  }
  RobotTdoaCycle bad = toTdoaCycle(cycleAt({5.0, 5.0, 1.0}), anchors).value();
  bad.measurement.pairs[0].b = 4;  // one past the last column
  EXPECT_NE(toFields(bad, anchors).error().find("pair 0 names an anchor column outside the table"), std::string::npos);
  bad.measurement.pairs.clear();
  EXPECT_NE(toFields(bad, anchors).error().find("differ in size"), std::string::npos);
}

}  // namespace
}  // namespace rail_planner_adapters
