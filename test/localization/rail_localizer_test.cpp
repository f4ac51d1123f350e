// RailLocalizer on a small grid track: a simulated robot with noisy TDOA
// fixes, injected outliers and a late departure from a station.
#include <cmath>
#include <memory>
#include <random>

#include <gtest/gtest.h>

#include "rail_planner/localization/planned_route.hpp"
#include "rail_planner/localization/rail_localizer.hpp"
#include "rail_planner/localization/track_snapper.hpp"
#include "rail_planner/uwb/monte_carlo.hpp"
#include "rail_planner/uwb/robust_solver.hpp"
#include "fixtures/track_fixtures.hpp"

namespace rail_planner::localization {
namespace {

using common::StationIndex;

/// Stations on a grid `columns` × `rows`, 10 m apart, joined to their
/// horizontal and vertical neighbours. Station (c, r) has index r * columns + c.
track::TrackMap gridTrack(int columns, int rows) { return test::gridMap(columns, rows, 10.0, 100); }

StationIndex at(int c, int r) { return static_cast<StationIndex>(r * 4 + c); }

/// (0,0) → (20,0), wait 5 s, → (20,10) → (30,10) → (30,20) at 1 m/s.
PlannedRoute plan(const track::TrackMap& map) {
  return PlannedRoute(map, {{0, at(0, 0)}, {10, at(1, 0)}, {20, at(2, 0)}, {25, at(2, 0)},
                            {35, at(2, 1)}, {45, at(3, 1)}, {55, at(3, 2)}});
}

TEST(PlannedRouteTest, ArcLengthSpeedAndWaits) {
  const track::TrackMap map = gridTrack(4, 3);
  const PlannedRoute route = plan(map);
  EXPECT_DOUBLE_EQ(route.length_m(), 50.0);
  EXPECT_EQ(route.legs().size(), 5u);
  EXPECT_DOUBLE_EQ(route.expectedArcLength(-3), 0.0);
  EXPECT_DOUBLE_EQ(route.expectedArcLength(12.5), 12.5);
  EXPECT_DOUBLE_EQ(route.expectedArcLength(23), 20.0);
  EXPECT_DOUBLE_EQ(route.expectedArcLength(30), 25.0);
  EXPECT_DOUBLE_EQ(route.expectedArcLength(99), 50.0);
  EXPECT_DOUBLE_EQ(route.expectedSpeed(5), 1.0);
  EXPECT_DOUBLE_EQ(route.expectedSpeed(22), 0.0);
  const auto [first, last] = route.plannedTimesAt(20.0);
  EXPECT_DOUBLE_EQ(first, 20.0);
  EXPECT_DOUBLE_EQ(last, 25.0);
  EXPECT_DOUBLE_EQ(route.delay(23, 20.0), 0.0);   // waiting as planned
  EXPECT_DOUBLE_EQ(route.delay(28, 20.0), 3.0);   // should have left at 25
  EXPECT_DOUBLE_EQ(route.delay(30, 27.0), -2.0);  // 2 s early
  EXPECT_DOUBLE_EQ(route.delay(90, 50.0), 0.0);   // parked at the goal
  EXPECT_DOUBLE_EQ(route.delay(-5, 0.0), 0.0);    // waiting at the start
  const common::Point2 p = route.pointAt(32.0);
  EXPECT_NEAR(p.x(), 22.0, 1e-12);
  EXPECT_NEAR(p.y(), 10.0, 1e-12);
  // The leg (20,0)→(20,10) runs b→a or a→b of its segment: arc length follows the leg.
  const auto segment = map.findSegment(at(2, 0), at(2, 1)).value();
  const double fraction_from_a = map.segment(segment).a == at(2, 0) ? 0.3 : 0.7;
  EXPECT_NEAR(route.arcLengthOn(segment, fraction_from_a, 20.0).value(), 23.0, 1e-12);
  EXPECT_FALSE(route.arcLengthOn(map.findSegment(at(0, 0), at(0, 1)).value(), 0.5, 0.0).has_value());
}

TEST(PlannedRouteTest, RejectsBadWaypoints) {
  const track::TrackMap map = gridTrack(4, 3);
  EXPECT_THROW(PlannedRoute(map, {}), std::invalid_argument);
  EXPECT_THROW(PlannedRoute(map, {{0, at(0, 0)}, {10, at(2, 0)}}), std::invalid_argument);  // not joined
  EXPECT_THROW(PlannedRoute(map, {{10, at(0, 0)}, {5, at(1, 0)}}), std::invalid_argument);  // backwards
  EXPECT_THROW(PlannedRoute(map, {{0, at(0, 0)}, {0, at(1, 0)}}), std::invalid_argument);   // no time
  EXPECT_THROW(PlannedRoute(map, {{0, 999}}), std::out_of_range);
  EXPECT_THROW(PlannedRoute::fromStations(map, {at(0, 0)}, {0, 1}), std::invalid_argument);
  EXPECT_NO_THROW(PlannedRoute::fromStations(map, {at(0, 0), at(1, 0)}, {0, 10}));
}

TEST(TrackSnapperTest, PrefersThePlannedSegmentNearAJunction) {
  const track::TrackMap map = gridTrack(4, 3);
  const TrackSnapper snapper(map);
  const auto horizontal = map.findSegment(at(1, 0), at(2, 0)).value();
  const auto vertical = map.findSegment(at(1, 0), at(1, 1)).value();
  const common::Point2 p(10.3, 0.2);
  EXPECT_EQ(snapper.snap(p)->segment, horizontal);
  EXPECT_EQ(snapper.snap(p, {vertical})->segment, vertical);
  EXPECT_NEAR(snapper.snap(p, {vertical})->distance_m, 0.3, 1e-12);
  // A preferred segment far away does not win.
  EXPECT_EQ(snapper.snap(p, {map.findSegment(at(3, 1), at(3, 2)).value()})->segment, horizontal);
  EXPECT_FALSE(snapper.snap(common::Point2(NAN, 0)).has_value());
}

TEST(TrackSnapperTest, GridSearchMatchesBruteForce) {
  const track::TrackMap map = gridTrack(12, 9);
  const TrackSnapper snapper(map, 7.0);
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> coordinate(-40.0, 160.0);
  for (int i = 0; i < 2000; ++i) {
    const common::Point2 p(coordinate(rng), coordinate(rng));
    double nearest = INFINITY;
    for (common::SegmentIndex s = 0; s < map.segmentCount(); ++s) nearest = std::min(nearest, snapper.project(p, s).distance_m);
    ASSERT_NEAR(snapper.snap(p)->distance_m, nearest, 1e-12) << p.transpose();
  }
}

TEST(TrackSnapperTest, GridSearchMatchesBruteForceOnAMapWiderThanTheRingLimit) {
  // 150 x 2 stations 10 m apart with 10 m cells: far more cells than the
  // 64 rings beyond which a point outside the grid scans every segment.
  const track::TrackMap map = gridTrack(150, 2);
  const TrackSnapper snapper(map, 10.0);
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> x(-1000.0, 2500.0);
  std::uniform_real_distribution<double> y(-800.0, 800.0);
  for (int i = 0; i < 3000; ++i) {
    const common::Point2 p(x(rng), i % 2 == 0 ? y(rng) : 0.1 * y(rng));
    double nearest = INFINITY;
    for (common::SegmentIndex s = 0; s < map.segmentCount(); ++s) nearest = std::min(nearest, snapper.project(p, s).distance_m);
    ASSERT_NEAR(snapper.snap(p)->distance_m, nearest, 1e-12) << p.transpose();
  }
}

/// The robot's true arc length: it leaves (20,0) at 28 s instead of 25 s.
double trueArcLength(double t) {
  if (t <= 20.0) return std::max(t, 0.0);
  if (t <= 28.0) return 20.0;
  return std::min(20.0 + (t - 28.0), 50.0);
}

TEST(RailLocalizerTest, TracksALateRobotFromNoisyTdoaAndRejectsOutliers) {
  const track::TrackMap map = gridTrack(4, 3);
  const PlannedRoute route = plan(map);
  RailLocalizer localizer(map, route);
  // Ceiling anchors; the tag's height on the robot is known.
  Eigen::MatrixXd anchors(3, 5);
  anchors << -5, 35, -5, 35, 15,
             -5, -5, 25, 25, 30,
             3.0, 3.4, 2.8, 3.2, 3.1;
  constexpr double kTagZ = 0.4;
  uwb::RobustOptions solver_options;
  solver_options.known_z_m = kTagZ;
  uwb::RobustSolver solver(solver_options);
  std::mt19937_64 rng(2024);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);

  int outliers = 0, outliers_rejected = 0, genuine = 0, genuine_rejected = 0;
  double squared_error = 0.0, max_error = 0.0;
  int tracked = 0;
  for (int k = 0; k <= 600; ++k) {
    const double t = 0.1 * k;
    const double s_true = trueArcLength(t);
    const common::Point2 truth = route.pointAt(s_true);
    uwb::TdoaMeasurement m = uwb::simulateTdoa(anchors, Eigen::Vector3d(truth.x(), truth.y(), kTagZ), 0.1, rng);
    const bool outlier = k > 20 && k % 13 == 0;
    if (outlier) {
      // Multipath on one difference (2.5–5 m), or a fix thrown along the rail.
      m.range_diff_m[k % 4] += (uniform(rng) < 0.5 ? -1 : 1) * (2.5 + 2.5 * uniform(rng));
    }
    const uwb::SolverResult& fix = solver.compute(anchors, m).result();
    ASSERT_TRUE(fix) << fix.detail;
    common::Point2 xy = fix.position_m.head<2>();
    const Eigen::Matrix2d covariance = fix.covariance.topLeftCorner<2, 2>();
    if (outlier && k % 2 == 0) xy = route.pointAt(std::min(s_true + 4.0, 50.0));
    const FixUpdate update = localizer.update(t, xy, covariance);
    if (k == 0) {
      EXPECT_EQ(update.outcome, FixOutcome::Initialised);
    }
    const bool accepted = update.outcome == FixOutcome::Accepted || update.outcome == FixOutcome::Initialised;
    EXPECT_NE(update.outcome, FixOutcome::Reinitialised) << "t = " << t;
    if (outlier) {
      // Only outliers that moved the fix by more than the filter's own slack count.
      if ((xy - truth).norm() > 1.0) {
        ++outliers;
        outliers_rejected += accepted ? 0 : 1;
        EXPECT_FALSE(accepted) << "outlier accepted at t = " << t << ", fix off by " << (xy - truth).norm();
      }
    } else {
      ++genuine;
      genuine_rejected += accepted ? 0 : 1;
    }
    if (t >= 1.0) {
      const double error = update.estimate.arc_length_m - s_true;
      squared_error += error * error;
      max_error = std::max(max_error, std::abs(error));
      ++tracked;
    }
    // Schedule: on time until 25 s, then 3 s late.
    if (t >= 5 && t <= 19) {
      EXPECT_NEAR(update.estimate.delay_s, 0.0, 0.5) << "t = " << t;
    }
    if (t >= 36 && t <= 48) {
      EXPECT_NEAR(update.estimate.delay_s, 3.0, 0.5) << "t = " << t;
      EXPECT_NEAR(update.estimate.ahead_m, -3.0, 0.5) << "t = " << t;
    }
  }
  const double rms = std::sqrt(squared_error / tracked);
  std::printf("RailLocalizer: along-track RMS %.3f m, max %.3f m; outliers %d/%d rejected; genuine %d/%d rejected\n",
              rms, max_error, outliers_rejected, outliers, genuine_rejected, genuine);
  EXPECT_GE(outliers, 30);
  EXPECT_EQ(outliers_rejected, outliers);
  EXPECT_LE(genuine_rejected, genuine / 50);
  EXPECT_LT(rms, 0.10);
  EXPECT_LT(max_error, 0.40);
  EXPECT_EQ(localizer.acceptedCount() + localizer.rejectedCount(), 601);
}

TEST(RailLocalizerTest, FixesNearAnotherRailAreOffTrack) {
  const track::TrackMap map = gridTrack(4, 3);
  RailLocalizer localizer(map, plan(map));
  const Eigen::Matrix2d covariance = Eigen::Matrix2d::Identity() * 0.01;
  ASSERT_EQ(localizer.update(0.0, {0.0, 0.05}, covariance).outcome, FixOutcome::Initialised);
  // On the parallel rail y = 10, far from the planned one.
  const FixUpdate far = localizer.update(0.5, {1.0, 9.9}, covariance);
  EXPECT_EQ(far.outcome, FixOutcome::RejectedOffTrack);
  // Beside the planned rail but 1.5 m away: off track too.
  const FixUpdate beside = localizer.update(1.0, {1.0, 1.5}, covariance);
  EXPECT_EQ(beside.outcome, FixOutcome::RejectedOffTrack);
  EXPECT_NEAR(beside.lateral_m, 1.5, 1e-9);
  EXPECT_EQ(localizer.update(1.5, {1.5, 0.02}, covariance).outcome, FixOutcome::Accepted);
}

TEST(RailLocalizerTest, RestartsAfterRepeatedRejections) {
  const track::TrackMap map = gridTrack(4, 3);
  RailLocalizer localizer(map, plan(map));
  const Eigen::Matrix2d covariance = Eigen::Matrix2d::Identity() * 0.0025;
  double t = 0.0;
  for (; t < 5.0; t += 0.1) localizer.update(t, {t, 0.0}, covariance);
  // The robot was moved by hand to s = 15 m, (15, 0): the fixes are right, the filter wrong.
  std::vector<FixOutcome> outcomes;
  for (int i = 0; i < 6; ++i, t += 0.1) outcomes.push_back(localizer.update(t, {15.0, 0.0}, covariance).outcome);
  EXPECT_EQ(outcomes[0], FixOutcome::RejectedOutlier);
  EXPECT_EQ(outcomes[3], FixOutcome::RejectedOutlier);
  EXPECT_EQ(outcomes[4], FixOutcome::Reinitialised);
  EXPECT_EQ(outcomes[5], FixOutcome::Accepted);
  EXPECT_NEAR(localizer.estimate(t)->arc_length_m, 15.0, 0.3);
  EXPECT_THROW(localizer.update(t - 5.0, {15.0, 0.0}, covariance), std::invalid_argument);
  EXPECT_THROW(localizer.update(t, {15.0, 0.0}, -covariance), std::invalid_argument);
}

TEST(RailLocalizerTest, LocalizersSharingASnapperAgreeWithOwnOnes) {
  const track::TrackMap map = gridTrack(4, 3);
  const auto shared = std::make_shared<const TrackSnapper>(map);
  RailLocalizer own(map, plan(map));
  RailLocalizer first(shared, plan(map));
  RailLocalizer second(shared, plan(map));
  const Eigen::Matrix2d covariance = Eigen::Matrix2d::Identity() * 0.0025;
  std::mt19937 rng(5);
  std::normal_distribution<double> noise(0.0, 0.05);
  for (double t = 0.0; t < 20.0; t += 0.25) {
    const common::Point2 fix = plan(map).pointAt(plan(map).expectedArcLength(t)) +
                               common::Point2(noise(rng), noise(rng));
    const FixUpdate a = own.update(t, fix, covariance);
    const FixUpdate b = first.update(t, fix, covariance);
    const FixUpdate c = second.update(t, fix, covariance);
    ASSERT_EQ(a.outcome, b.outcome);
    ASSERT_EQ(b.outcome, c.outcome);
    EXPECT_EQ(a.estimate.arc_length_m, b.estimate.arc_length_m);
    EXPECT_EQ(b.estimate.arc_length_m, c.estimate.arc_length_m);
  }
  EXPECT_THROW(RailLocalizer(std::shared_ptr<const TrackSnapper>(), plan(map)), std::invalid_argument);
}

}  // namespace
}  // namespace rail_planner::localization
