#include "rail_planner/timing/window_model.hpp"
#include "fixtures/track_fixtures.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace rail_planner::timing {
namespace {

// L_a = 1 m, L_n = 2 m, v_s = 1 m/s, v_g = 0.5 m/s: each Table 1 row by hand.
track::Kinematics demoKinematics() { return test::kinematics(1.0, 0.5, 2.0, 1.0); }

TEST(WindowModelTest, DriveOutOfTheInitialSite) {
  EXPECT_DOUBLE_EQ(WindowModel(demoKinematics()).startExit(), 1.5);  // (1 + 2) / 2
}

TEST(WindowModelTest, GoStraightThroughAStation) {
  EXPECT_DOUBLE_EQ(WindowModel(demoKinematics()).straightPass(), 3.0);  // (1 + 2) / 1
}

TEST(WindowModelTest, TurnToPassAStation) {
  EXPECT_NEAR(WindowModel(demoKinematics()).turnPass(), (1.0 + M_PI) / 0.5, 1e-12);
}

TEST(WindowModelTest, PullIntoTheTargetStationUsesTheErrataSign) {
  // Printed (L_a − L_n)/(2 v_s) = −0.5 s would be negative; ERRATA 4 reads +.
  EXPECT_DOUBLE_EQ(WindowModel(demoKinematics()).goalEntry(), 1.5);
}

TEST(WindowModelTest, DriveStraightFromJToK) {
  EXPECT_DOUBLE_EQ(WindowModel(demoKinematics()).segmentGap(5.0), 2.0);  // (5 − 1 − 2) / 1
}

TEST(WindowModelTest, BodyLagUsesThePassSpeed) {
  const WindowModel model(demoKinematics());
  EXPECT_DOUBLE_EQ(model.bodyLag(PassKind::Straight), 1.0);
  EXPECT_DOUBLE_EQ(model.bodyLag(PassKind::Turn), 2.0);
}

TEST(WindowModelTest, RejectsInvalidKinematics) {
  auto k = demoKinematics();
  k.turn_speed_mps = 0.0;
  EXPECT_THROW(WindowModel{k}, std::invalid_argument);
}

}  // namespace
}  // namespace rail_planner::timing
