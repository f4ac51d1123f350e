#pragma once

#include <optional>
#include <string>

#include <Eigen/Core>

#include "rail_planner/uwb/position_prior.hpp"
#include "rail_planner/uwb/solver_result.hpp"
#include "rail_planner/uwb/tdoa_measurement.hpp"

namespace rail_planner::uwb {

/// The solvers a caller can pick by name (the CLI's --method).
enum class SolverMethod { Robust, Chan, Taylor };

/// "robust", "chan", "taylor".
const char* toString(SolverMethod method);
/// Inverse of toString(); nullopt for an unknown name.
std::optional<SolverMethod> solverMethodFromString(const std::string& name);

/// What solveTdoa() needs besides the data.
struct SolveOptions {
  SolverMethod method = SolverMethod::Robust;
  std::optional<double> known_z_m;
  PositionPrior prior;
  /// Taylor's start; when empty: the prior's last fix, else the anchors' centroid.
  Eigen::VectorXd initial_m;
  /// Taylor's iteration cap (the method "taylor" only).
  int taylor_max_iterations = 20;
};

/// One fix with the chosen method and default solver options otherwise.
/// @param anchors D×N anchors
/// @param measurement one cycle
/// @param options method, known height, prior
/// @return the solver's result; never throws for bad input
SolverResult solveTdoa(const Eigen::MatrixXd& anchors, const TdoaMeasurement& measurement,
                       const SolveOptions& options = {});

}  // namespace rail_planner::uwb
