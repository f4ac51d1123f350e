#include "rail_planner/uwb/robust_solver.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "internal/chan_core.hpp"
#include "internal/gauss_newton.hpp"
#include "internal/problem.hpp"

namespace rail_planner::uwb {
namespace {

using internal::failure;

// Weighted residuals this close are a tie (noise-free data gives ~1e-20 for all).
constexpr double kResidualTie = 1e-9;

template <int D>
void solveRobust(const Eigen::MatrixXd& anchors, const TdoaMeasurement& measurement,
                 const RobustOptions& options, SolverResult& result,
                 std::vector<ChanCandidate>& candidates) {
  using Vec = Eigen::Matrix<double, D, 1>;
  internal::Problem<D> original;
  const internal::BuildOutcome built = internal::buildProblem<D>(anchors, measurement, options.known_z_m, original);
  if (built.status != SolverStatus::Success) {
    result = failure(built.status, built.detail);
    return;
  }
  // Chan's candidates come from the reference form.
  const internal::Problem<D>* reference = &original;
  internal::Problem<D> converted_problem;
  if (!referenceAnchorOf(measurement.pairs)) {
    reference = nullptr;
    const auto converted = toReferenceForm(measurement, static_cast<int>(anchors.cols()));
    if (converted && internal::buildProblem<D>(anchors, *converted, options.known_z_m, converted_problem)
                             .status == SolverStatus::Success) {
      reference = &converted_problem;
    }
  }
  std::vector<Vec> positions;
  std::vector<SolverBranch> branches;
  if (reference) {
    if (reference->size() > D) {
      const internal::Stage1<D> stage1 = internal::chanStage1(*reference, options.stage1_reweights);
      if (stage1.valid) {
        if (const auto stage2 = internal::chanStage2(*reference, stage1)) {
          positions.push_back(*stage2);
          branches.push_back(SolverBranch::ChanHo);
        }
        positions.push_back(reference->anchors.col(reference->pairs.front().a) + stage1.offset);
        branches.push_back(SolverBranch::ChanStage1);
      }
    }
    if (const auto subset = internal::chooseMinimalSubset(*reference)) {
      const internal::MinimalRoots<D> roots =
          internal::chanMinimal(*reference, *subset, options.validity_sigmas);
      for (const Vec& p : roots.valid) {
        positions.push_back(p);
        branches.push_back(SolverBranch::ChanMinimal);
      }
      if (roots.valid.empty() && !roots.invalid.empty()) {
        const auto least = std::min_element(roots.invalid.begin(), roots.invalid.end(),
                                            [](const auto& a, const auto& b) { return a.second < b.second; });
        positions.push_back(least->first);
        branches.push_back(SolverBranch::ChanMinimal);
      }
    }
  }
  if (positions.empty()) {
    // No closed form applies (e.g. pairs that do not connect): plain Taylor.
    positions.push_back(original.centroid());
    branches.push_back(SolverBranch::Taylor);
  }
  double best_cost = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < positions.size(); ++i) {
    const double cost = original.cost(positions[i]);
    candidates.push_back({original.toOutput(positions[i]), branches[i], cost});
    if (cost < best_cost) best_cost = cost;
  }
  // Without redundancy every root fits exactly: the prior decides. Otherwise
  // the lowest residual, the prior breaking ties.
  std::vector<std::size_t> tied;
  const bool redundant = original.size() > D;
  for (std::size_t i = 0; i < candidates.size(); ++i) {
    if (!redundant || candidates[i].residual <= best_cost + kResidualTie * (1.0 + best_cost)) {
      tied.push_back(i);
    }
  }
  std::size_t chosen = tied.front();
  if (tied.size() > 1) {
    std::vector<Eigen::VectorXd> outputs;
    for (std::size_t i : tied) outputs.push_back(candidates[i].position_m);
    chosen = tied[choosePreferred(outputs, options.prior,
                                  options.known_z_m ? Eigen::MatrixXd(anchors.topRows(2)) : anchors)];
  }
  const internal::GaussNewtonOutcome<D> refined = internal::gaussNewton(
      original, positions[chosen],
      {std::max(options.refine_iterations, 0), options.step_tolerance_m, 1e-6});
  Vec final_position = positions[chosen];
  int iterations = 0;
  if (options.refine_iterations > 0) {
    final_position = refined.position;
    iterations = refined.iterations;
  }
  const bool converged =
      options.refine_iterations == 0 || refined.converged || refined.last_step_m < options.accept_step_m;
  if (converged) {
    internal::finishResult(original, final_position, result);
  } else {
    result = failure(SolverStatus::NoConvergence, "refinement still moving after refine_iterations");
    result.position_m = original.toOutput(final_position);
    result.residual = refined.cost;
  }
  result.iterations = iterations;
  result.branch = branches[chosen];
}

}  // namespace

RobustSolver::RobustSolver(RobustOptions options) : options_(std::move(options)) {
  if (options_.stage1_reweights < 0 || options_.refine_iterations < 0 ||
      !(options_.validity_sigmas >= 0.0) || !(options_.step_tolerance_m >= 0.0) ||
      !(options_.accept_step_m >= 0.0)) {
    throw std::invalid_argument("[RobustSolver::RobustSolver] options must be non-negative");
  }
}

RobustSolver& RobustSolver::compute(const Eigen::MatrixXd& anchors, const TdoaMeasurement& measurement) {
  candidates_.clear();
  result_ = SolverResult{};
  switch (internal::solveDimension(anchors, options_.known_z_m)) {
    case 2: solveRobust<2>(anchors, measurement, options_, result_, candidates_); break;
    case 3: solveRobust<3>(anchors, measurement, options_, result_, candidates_); break;
    default:
      result_ = failure(SolverStatus::InvalidInput,
                        "anchors must be 2×N or 3×N (a known height needs 3-D anchors)");
  }
  return *this;
}

}  // namespace rail_planner::uwb
