#pragma once

// Damped Gauss–Newton (Levenberg–Marquardt with Marquardt's diagonal scaling)
// on the whitened TDOA residual; the Taylor solver and the robust solver's
// refinement share it.

#include <cmath>
#include <limits>

#include <Eigen/Cholesky>
#include <Eigen/Core>

#include "problem.hpp"

namespace rail_planner::uwb::internal {

struct GaussNewtonSettings {
  int max_iterations = 20;
  double step_tolerance_m = 1e-6;
  double initial_damping = 1e-3;
};

template <int D>
struct GaussNewtonOutcome {
  Eigen::Matrix<double, D, 1> position;
  int iterations = 0;
  bool converged = false;
  double last_step_m = std::numeric_limits<double>::infinity();
  double cost = 0.0;
};

template <int D>
GaussNewtonOutcome<D> gaussNewton(const Problem<D>& problem,
                                  const Eigen::Matrix<double, D, 1>& start,
                                  const GaussNewtonSettings& settings) {
  using Vec = Eigen::Matrix<double, D, 1>;
  using Mat = Eigen::Matrix<double, D, D>;
  GaussNewtonOutcome<D> out;
  out.position = start;
  Eigen::VectorXd residual = problem.whitenedResidual(start);
  out.cost = residual.squaredNorm();
  double damping = settings.initial_damping;
  constexpr int kMaxRetries = 16;
  for (int iteration = 1; iteration <= settings.max_iterations; ++iteration) {
    out.iterations = iteration;
    const auto jacobian = problem.whitenedJacobian(out.position);
    const Mat hessian = jacobian.transpose() * jacobian;
    const Vec gradient = jacobian.transpose() * residual;
    const double ridge = 1e-14 * hessian.trace() + 1e-300;
    bool accepted = false;
    Vec step = Vec::Zero();
    for (int retry = 0; retry < kMaxRetries; ++retry) {
      Mat damped = hessian;
      damped.diagonal().array() += damping * hessian.diagonal().array() + ridge;
      step = damped.ldlt().solve(gradient);
      if (!step.allFinite()) break;
      const Vec candidate = out.position + step;
      Eigen::VectorXd candidate_residual = problem.whitenedResidual(candidate);
      const double candidate_cost = candidate_residual.squaredNorm();
      if (std::isfinite(candidate_cost) && candidate_cost <= out.cost) {
        out.position = candidate;
        residual.swap(candidate_residual);
        out.cost = candidate_cost;
        damping *= 0.1;
        accepted = true;
        break;
      }
      damping = std::max(damping * 10.0, 1e-6);
    }
    if (!accepted) {
      // No damping lowers the cost: a stationary point to working precision.
      out.converged = true;
      out.last_step_m = 0.0;
      break;
    }
    out.last_step_m = step.norm();
    if (out.last_step_m < settings.step_tolerance_m) {
      out.converged = true;
      break;
    }
  }
  return out;
}

}  // namespace rail_planner::uwb::internal
