#include "rail_planner/uwb/chan_solver.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "internal/chan_core.hpp"
#include "internal/problem.hpp"

namespace rail_planner::uwb {
namespace {

using internal::failure;

template <int D>
void solveChan(const Eigen::MatrixXd& anchors, const TdoaMeasurement& measurement,
               const ChanOptions& options, SolverResult& result,
               std::vector<ChanCandidate>& candidates) {
  using Vec = Eigen::Matrix<double, D, 1>;
  // Chan works on differences against one reference anchor.
  std::optional<TdoaMeasurement> converted;
  const TdoaMeasurement* reference_form = &measurement;
  if (!referenceAnchorOf(measurement.pairs)) {
    converted = toReferenceForm(measurement, static_cast<int>(anchors.cols()));
    if (!converted) {
      result = failure(SolverStatus::InvalidInput, "pairs cannot be put in a reference form");
      return;
    }
    reference_form = &*converted;
  }
  internal::Problem<D> problem;
  internal::BuildOutcome built = internal::buildProblem<D>(anchors, *reference_form, options.known_z_m, problem);
  if (built.status != SolverStatus::Success) {
    result = failure(built.status, built.detail);
    return;
  }
  // Residuals are reported on the pairs as measured.
  internal::Problem<D> original;
  const internal::Problem<D>* scoring = &problem;
  if (converted) {
    built = internal::buildProblem<D>(anchors, measurement, options.known_z_m, original);
    if (built.status != SolverStatus::Success) {
      result = failure(built.status, built.detail);
      return;
    }
    scoring = &original;
  }
  std::vector<Vec> positions;
  const auto add = [&](const Vec& p, SolverBranch branch) {
    positions.push_back(p);
    candidates.push_back({problem.toOutput(p), branch, scoring->cost(p)});
  };

  std::size_t chosen = 0;
  if (problem.size() == D) {
    const auto subset = internal::chooseMinimalSubset(problem);
    const internal::MinimalRoots<D> roots =
        subset ? internal::chanMinimal(problem, *subset, options.validity_sigmas)
               : internal::MinimalRoots<D>{};
    if (roots.singular) {
      result = failure(SolverStatus::DegenerateGeometry, "closed-form system singular");
      return;
    }
    for (const Vec& p : roots.valid) add(p, SolverBranch::ChanMinimal);
    if (positions.empty() && !roots.invalid.empty()) {
      // Noise made both roots slightly invalid: keep the less invalid one.
      const auto least = std::min_element(roots.invalid.begin(), roots.invalid.end(),
                                          [](const auto& a, const auto& b) { return a.second < b.second; });
      add(least->first, SolverBranch::ChanMinimal);
    }
    if (positions.empty()) {
      result = failure(SolverStatus::DegenerateGeometry, "closed form has no real root");
      return;
    }
    std::vector<Eigen::VectorXd> outputs;
    for (const ChanCandidate& candidate : candidates) outputs.push_back(candidate.position_m);
    chosen = choosePreferred(outputs, options.prior,
                             options.known_z_m ? Eigen::MatrixXd(anchors.topRows(2)) : anchors);
  } else {
    const internal::Stage1<D> stage1 = internal::chanStage1(problem, options.stage1_reweights);
    if (!stage1.valid) {
      result = failure(SolverStatus::DegenerateGeometry,
                       "stage-1 system singular (all range differences ~0: the anchors' circumcentre)");
      return;
    }
    const auto stage2 = internal::chanStage2(problem, stage1);
    if (stage2) add(*stage2, SolverBranch::ChanHo);
    add(problem.anchors.col(problem.pairs.front().a) + stage1.offset, SolverBranch::ChanStage1);
    chosen = 0;  // stage 2 when valid, else stage 1
  }
  internal::finishResult(*scoring, positions[chosen], result);
  result.branch = candidates[chosen].branch;
  result.iterations = 0;
}

}  // namespace

ChanSolver::ChanSolver(ChanOptions options) : options_(std::move(options)) {
  if (options_.stage1_reweights < 0 || !(options_.validity_sigmas >= 0.0)) {
    throw std::invalid_argument("[ChanSolver::ChanSolver] negative stage1_reweights or validity_sigmas");
  }
}

ChanSolver& ChanSolver::compute(const Eigen::MatrixXd& anchors, const TdoaMeasurement& measurement) {
  candidates_.clear();
  result_ = SolverResult{};
  switch (internal::solveDimension(anchors, options_.known_z_m)) {
    case 2: solveChan<2>(anchors, measurement, options_, result_, candidates_); break;
    case 3: solveChan<3>(anchors, measurement, options_, result_, candidates_); break;
    default:
      result_ = failure(SolverStatus::InvalidInput,
                        "anchors must be 2×N or 3×N (a known height needs 3-D anchors)");
  }
  return *this;
}

}  // namespace rail_planner::uwb
