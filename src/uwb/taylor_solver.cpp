#include "rail_planner/uwb/taylor_solver.hpp"

#include <cmath>
#include <stdexcept>

#include "internal/gauss_newton.hpp"
#include "internal/problem.hpp"

namespace rail_planner::uwb {
namespace {

using internal::failure;

template <int D>
void solveTaylor(const Eigen::MatrixXd& anchors, const TdoaMeasurement& measurement,
                 const Eigen::VectorXd* initial, const TaylorOptions& options, SolverResult& result) {
  internal::Problem<D> problem;
  const internal::BuildOutcome built = internal::buildProblem<D>(anchors, measurement, options.known_z_m, problem);
  if (built.status != SolverStatus::Success) {
    result = failure(built.status, built.detail);
    return;
  }
  Eigen::Matrix<double, D, 1> start = problem.centroid();
  if (initial) {
    const auto given = problem.fromOutput(*initial);
    if (!given) {
      result = failure(SolverStatus::InvalidInput, "initial position has a wrong size or is not finite");
      return;
    }
    start = *given;
  }
  const internal::GaussNewtonOutcome<D> outcome = internal::gaussNewton(
      problem, start, {options.max_iterations, options.step_tolerance_m, options.initial_damping});
  if (!outcome.converged) {
    result = failure(SolverStatus::NoConvergence, "iteration cap reached");
    result.position_m = problem.toOutput(outcome.position);
    result.residual = outcome.cost;
  } else {
    internal::finishResult(problem, outcome.position, result);
  }
  result.iterations = outcome.iterations;
  result.branch = result.position_m.size() > 0 ? SolverBranch::Taylor : SolverBranch::None;
}

void dispatch(const Eigen::MatrixXd& anchors, const TdoaMeasurement& measurement,
              const Eigen::VectorXd* initial, const TaylorOptions& options, SolverResult& result) {
  switch (internal::solveDimension(anchors, options.known_z_m)) {
    case 2: solveTaylor<2>(anchors, measurement, initial, options, result); break;
    case 3: solveTaylor<3>(anchors, measurement, initial, options, result); break;
    default:
      result = failure(SolverStatus::InvalidInput,
                       "anchors must be 2×N or 3×N (a known height needs 3-D anchors)");
  }
}

}  // namespace

TaylorSolver::TaylorSolver(TaylorOptions options) : options_(std::move(options)) {
  if (options_.max_iterations < 1 || !(options_.step_tolerance_m >= 0.0) ||
      !(options_.initial_damping >= 0.0)) {
    throw std::invalid_argument(
        "[TaylorSolver::TaylorSolver] need max_iterations ≥ 1 and non-negative tolerance and damping");
  }
}

TaylorSolver& TaylorSolver::compute(const Eigen::MatrixXd& anchors, const TdoaMeasurement& measurement,
                                    const Eigen::VectorXd& initial_m) {
  result_ = SolverResult{};
  dispatch(anchors, measurement, &initial_m, options_, result_);
  return *this;
}

TaylorSolver& TaylorSolver::compute(const Eigen::MatrixXd& anchors, const TdoaMeasurement& measurement) {
  result_ = SolverResult{};
  dispatch(anchors, measurement, nullptr, options_, result_);
  return *this;
}

}  // namespace rail_planner::uwb
