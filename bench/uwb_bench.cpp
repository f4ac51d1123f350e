// Time per TDOA fix: Chan, Taylor and the robust solver, 4 and 8 anchors,
// 2-D (the paper's 200 m square) and 3-D (the UTIL constellation).
// Goal (issue 5): a robust 4-anchor fix in a few microseconds.
#include <random>
#include <vector>

#include <benchmark/benchmark.h>

#include "rail_planner/uwb/chan_solver.hpp"
#include "rail_planner/uwb/monte_carlo.hpp"
#include "rail_planner/uwb/robust_solver.hpp"
#include "rail_planner/uwb/taylor_solver.hpp"

namespace {

using namespace rail_planner::uwb;

Eigen::MatrixXd anchors2d(int count) {
  Eigen::MatrixXd all(2, 8);
  all << 0, 0, 200, 200, 100, 100, 0, 200,
         0, 200, 0, 200, 0, 200, 100, 100;
  return all.leftCols(count);
}

Eigen::MatrixXd anchors3d(int count) {
  Eigen::MatrixXd all(3, 8);
  all << -2.42, -2.82, 3.48, 3.45, -3.28, 3.27, 3.83, -2.72,
         -4.02, 3.53, 3.31, -3.72, -3.87, -3.65, 3.65, 3.22,
          0.18, 2.59, 0.15, 2.67, 2.67, 0.18, 2.62, 0.16;
  return all.leftCols(count);
}

/// 256 noisy cycles at random positions inside the anchors' box.
std::vector<TdoaMeasurement> cycles(const Eigen::MatrixXd& anchors, double sigma) {
  std::mt19937_64 rng(42);
  const Eigen::VectorXd low = anchors.rowwise().minCoeff();
  const Eigen::VectorXd high = anchors.rowwise().maxCoeff();
  std::uniform_real_distribution<double> unit(0.1, 0.9);
  std::vector<TdoaMeasurement> out;
  for (int i = 0; i < 256; ++i) {
    Eigen::VectorXd x(anchors.rows());
    for (Eigen::Index d = 0; d < x.size(); ++d) x[d] = low[d] + unit(rng) * (high[d] - low[d]);
    out.push_back(simulateTdoa(anchors, x, sigma, rng));
  }
  return out;
}

template <typename Solve>
void run(benchmark::State& state, const Eigen::MatrixXd& anchors, double sigma, Solve solve) {
  const std::vector<TdoaMeasurement> data = cycles(anchors, sigma);
  std::size_t i = 0;
  std::int64_t failures = 0;
  for (auto _ : state) {
    const SolverResult& result = solve(anchors, data[i++ & 255]);
    failures += result ? 0 : 1;
    benchmark::DoNotOptimize(result.position_m.data());
  }
  state.counters["failures"] = benchmark::Counter(static_cast<double>(failures), benchmark::Counter::kAvgIterations);
}

Eigen::MatrixXd anchorsFor(const benchmark::State& state) {
  const int count = static_cast<int>(state.range(0));
  return state.range(1) == 2 ? anchors2d(count) : anchors3d(count);
}

double sigmaFor(const benchmark::State& state) { return state.range(1) == 2 ? 0.1 : 0.05; }

void BM_Chan(benchmark::State& state) {
  ChanSolver solver;
  run(state, anchorsFor(state), sigmaFor(state),
      [&](const Eigen::MatrixXd& a, const TdoaMeasurement& m) -> const SolverResult& {
        return solver.compute(a, m).result();
      });
}

void BM_Taylor(benchmark::State& state) {
  TaylorSolver solver;
  run(state, anchorsFor(state), sigmaFor(state),
      [&](const Eigen::MatrixXd& a, const TdoaMeasurement& m) -> const SolverResult& {
        return solver.compute(a, m).result();
      });
}

void BM_Robust(benchmark::State& state) {
  RobustSolver solver;
  run(state, anchorsFor(state), sigmaFor(state),
      [&](const Eigen::MatrixXd& a, const TdoaMeasurement& m) -> const SolverResult& {
        return solver.compute(a, m).result();
      });
}

// Args: {anchors, dimension}
#define RAIL_PLANNER_UWB_ARGS ArgsProduct({{4, 8}, {2, 3}})->ArgNames({"anchors", "dim"})
BENCHMARK(BM_Chan)->RAIL_PLANNER_UWB_ARGS;
BENCHMARK(BM_Taylor)->RAIL_PLANNER_UWB_ARGS;
BENCHMARK(BM_Robust)->RAIL_PLANNER_UWB_ARGS;

}  // namespace

BENCHMARK_MAIN();
