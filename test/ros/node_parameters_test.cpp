// The node's setup from its parameters, without a master: defaults, the
// workshop's session section, and every bad parameter named.
#include <gtest/gtest.h>

#include <limits>
#include <string>

#include "node_parameters.hpp"
#include "rail_planner/common/config_error.hpp"

namespace rail_planner_ros {
namespace {

NodeParameters demo() {
  NodeParameters p;
  p.config_file = std::string(TEST_DATA_DIR) + "/workshop_demo.yaml";
  return p;
}

TEST(NodeParametersTest, DefaultsAndWhatTheParametersSet) {
  auto setup = buildSession(demo(), 1700000000.75);
  EXPECT_EQ(setup.session.options().horizon_s, kDefaultHorizonS);
  EXPECT_EQ(setup.session.options().rollPeriod(), kDefaultHorizonS / 2.0);
  EXPECT_EQ(setup.session.epoch().originUnixSeconds(), 1700000000.0);  // the whole second
  EXPECT_EQ(setup.settings.frame_id, "map");
  EXPECT_FALSE(setup.settings.anchors);
  EXPECT_FALSE(setup.settings.solve.known_z_m);
  EXPECT_EQ(setup.session.config().fleet.size(), 6u);

  auto p = demo();
  p.horizon_s = 90.0;
  p.frame_id = "workshop";
  p.anchors_file = std::string(TEST_DATA_DIR) + "/anchors_demo.csv";
  p.tag_height_m = 0.5;
  p.markers_period_s = 2.0;
  setup = buildSession(p, 5.0);
  EXPECT_EQ(setup.session.options().horizon_s, 90.0);
  EXPECT_EQ(setup.settings.frame_id, "workshop");
  ASSERT_TRUE(setup.settings.anchors);
  EXPECT_EQ(setup.settings.anchors->ids.size(), 7u);
  EXPECT_EQ(setup.settings.solve.known_z_m, std::optional<double>(0.5));
  EXPECT_EQ(setup.settings.markers_period_s, 2.0);
}

TEST(NodeParametersTest, BadParametersAreNamed) {
  const auto fails = [](NodeParameters p, const std::string& what) {
    try {
      buildSession(p, 0.0);
      ADD_FAILURE() << "accepted: " << what;
    } catch (const std::exception& error) {
      EXPECT_NE(std::string(error.what()).find(what), std::string::npos) << error.what();
    }
  };
  auto p = demo();
  p.horizon_s = -5.0;
  fails(p, "~horizon_s must be > 0");
  p = demo();
  p.dispatch_period_s = 0.0;
  fails(p, "~dispatch_period_s");
  p = demo();
  p.markers_period_s = -1.0;
  fails(p, "~markers_period_s");
  p = demo();
  p.frame_id = "";
  fails(p, "~frame_id");
  p = demo();
  p.tag_height_m = std::numeric_limits<double>::quiet_NaN();
  fails(p, "~tag_height_m");
  p = demo();
  p.config_file = "no_such_workshop.yaml";
  fails(p, "no_such_workshop.yaml");
  p = demo();
  p.anchors_file = "no_such_anchors.csv";
  fails(p, "no_such_anchors.csv");
}

}  // namespace
}  // namespace rail_planner_ros
