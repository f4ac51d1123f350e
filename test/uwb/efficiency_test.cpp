// Statistical efficiency against the CRLB on the paper's square (anchors at
// the corners of 200 m), 2,000 seeded trials per point.
#include <cmath>
#include <cstdio>
#include <string>
#include <random>

#include <gtest/gtest.h>

#include "rail_planner/uwb/chan_solver.hpp"
#include "rail_planner/uwb/crlb.hpp"
#include "rail_planner/uwb/monte_carlo.hpp"
#include "rail_planner/uwb/robust_solver.hpp"

namespace rail_planner::uwb {
namespace {

constexpr int kTrials = 2000;

struct Efficiency {
  double ratio = 0.0;  ///< RMSE / sqrt(trace CRLB)
  int failures = 0;
};

template <typename Solver>
Efficiency efficiency(Solver& solver, const Eigen::MatrixXd& anchors, const Eigen::VectorXd& x,
                      double sigma, std::uint64_t seed, std::optional<double> known_z = std::nullopt) {
  std::mt19937_64 rng(seed);
  Efficiency out;
  double squared = 0.0;
  int successes = 0;
  double bound = 0.0;
  for (int trial = 0; trial < kTrials; ++trial) {
    const TdoaMeasurement m = simulateTdoa(anchors, x, sigma, rng);
    if (trial == 0) bound = tdoaCrlb(anchors, m, x, known_z).value().trace();
    const SolverResult& result = solver.compute(anchors, m).result();
    if (!result) {
      ++out.failures;
      continue;
    }
    EXPECT_TRUE(result.position_m.allFinite());
    squared += (result.position_m - x).squaredNorm();
    ++successes;
  }
  out.ratio = successes > 0 ? std::sqrt(squared / successes / bound) : INFINITY;
  std::printf("  sigma %.2f at (%s): RMSE / sqrt(trace CRLB) = %.4f, %d failures\n", sigma,
              [&] {
                std::string text;
                for (Eigen::Index d = 0; d < x.size(); ++d) text += (d ? ", " : "") + std::to_string(x[d]).substr(0, 5);
                return text;
              }().c_str(),
              out.ratio, out.failures);
  return out;
}

const Eigen::MatrixXd& square() {
  static const Eigen::MatrixXd anchors = experimentAnchors(4, 200.0);
  return anchors;
}

// Generic interior points (away from the lines where Chan–Ho is singular).
const std::vector<Eigen::Vector2d> kInterior = {{50, 120}, {30, 40}, {150, 60}, {120, 170}};

TEST(EfficiencyTest, ChanIsEfficientAtInteriorPointsAtLowNoise) {
  ChanSolver chan;
  std::uint64_t seed = 100;
  for (const Eigen::Vector2d& x : kInterior) {
    const Efficiency e = efficiency(chan, square(), x, 0.01, ++seed);
    EXPECT_EQ(e.failures, 0);
    EXPECT_GE(e.ratio, 0.93) << "at " << x.transpose();
    EXPECT_LE(e.ratio, 1.07) << "at " << x.transpose();
  }
}

TEST(EfficiencyTest, RobustIsEfficientAtLowNoiseIncludingWhereChanBreaks) {
  RobustSolver robust;
  std::vector<Eigen::Vector2d> points = kInterior;
  points.push_back({100, 100});  // centre: all r ≈ 0, stage 1 singular
  points.push_back({0.5, 120});  // near x = 0, the line through the reference anchor
  points.push_back({100, 30});   // on a midline, where the square makes stage 1 rank-deficient
  std::uint64_t seed = 200;
  for (const Eigen::Vector2d& x : points) {
    const Efficiency e = efficiency(robust, square(), x, 0.01, ++seed);
    EXPECT_EQ(e.failures, 0);
    EXPECT_GE(e.ratio, 0.93) << "at " << x.transpose();
    EXPECT_LE(e.ratio, 1.07) << "at " << x.transpose();
  }
}

TEST(EfficiencyTest, RobustStaysNearTheBoundAtHighNoise) {
  RobustSolver robust;
  std::vector<Eigen::Vector2d> points = kInterior;
  points.push_back({100, 100});
  points.push_back({0.5, 120});
  points.push_back({100, 30});
  std::uint64_t seed = 300;
  for (const Eigen::Vector2d& x : points) {
    const Efficiency e = efficiency(robust, square(), x, 0.5, ++seed);
    EXPECT_EQ(e.failures, 0);
    EXPECT_LE(e.ratio, 1.10) << "at " << x.transpose();
    EXPECT_GE(e.ratio, 0.90) << "at " << x.transpose();
  }
}

// Why the robust solver exists: plain Chan–Ho blows up at the centre and on
// the line through the reference anchor (ERRATA 18).
TEST(EfficiencyTest, PlainChanBreaksDownAtTheCentreAndNearTheReferenceLine) {
  ChanSolver chan;
  const Efficiency centre = efficiency(chan, square(), Eigen::Vector2d(100, 100), 0.1, 400);
  EXPECT_GT(centre.ratio, 10.0);
  const Efficiency edge = efficiency(chan, square(), Eigen::Vector2d(0.5, 120), 0.1, 401);
  EXPECT_GT(edge.ratio, 2.0);
}

TEST(EfficiencyTest, RobustIsEfficientIn3DWithEightAnchors) {
  Eigen::MatrixXd anchors(3, 8);
  // The UTIL constellation (const1), metres.
  anchors << -2.42, -2.82, 3.48, 3.45, -3.28, 3.27, 3.83, -2.72,
             -4.02, 3.53, 3.31, -3.72, -3.87, -3.65, 3.65, 3.22,
              0.18, 2.59, 0.15, 2.67, 2.67, 0.18, 2.62, 0.16;
  RobustSolver robust;
  const Efficiency e = efficiency(robust, anchors, Eigen::Vector3d(0.3, 0.2, 1.4), 0.05, 500);
  EXPECT_EQ(e.failures, 0);
  EXPECT_GE(e.ratio, 0.93);
  EXPECT_LE(e.ratio, 1.07);
}

TEST(EfficiencyTest, KnownHeightIsEfficientAndBeatsTheFree3DBound) {
  Eigen::MatrixXd anchors(3, 4);
  anchors << 0, 0, 20, 20,
             0, 20, 0, 20,
             3, 3.5, 3.2, 2.8;  // ceiling anchors: z is poorly observed
  const Eigen::Vector3d x(7, 12, 0.5);
  RobustOptions options;
  options.known_z_m = 0.5;
  RobustSolver robust(options);
  const Efficiency e = efficiency(robust, anchors, x, 0.05, 600, 0.5);
  EXPECT_EQ(e.failures, 0);
  EXPECT_GE(e.ratio, 0.93);
  EXPECT_LE(e.ratio, 1.07);
  std::mt19937_64 rng(1);
  const TdoaMeasurement m = simulateTdoa(anchors, x, 0.05, rng);
  const Eigen::MatrixXd known = tdoaCrlb(anchors, m, x, 0.5).value();
  const Eigen::MatrixXd free3d = tdoaCrlb(anchors, m, x).value();
  const double known_xy = known.topLeftCorner<2, 2>().trace();
  const double free_xy = free3d.topLeftCorner<2, 2>().trace();
  EXPECT_LE(known_xy, free_xy);
  EXPECT_EQ(known(2, 2), 0.0);
}

}  // namespace
}  // namespace rail_planner::uwb
