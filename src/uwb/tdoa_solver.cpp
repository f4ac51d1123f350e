#include "rail_planner/uwb/tdoa_solver.hpp"

#include "rail_planner/uwb/chan_solver.hpp"
#include "rail_planner/uwb/robust_solver.hpp"
#include "rail_planner/uwb/taylor_solver.hpp"

namespace rail_planner::uwb {

const char* toString(SolverMethod method) {
  switch (method) {
    case SolverMethod::Robust: return "robust";
    case SolverMethod::Chan: return "chan";
    case SolverMethod::Taylor: return "taylor";
  }
  return "unknown";
}

std::optional<SolverMethod> solverMethodFromString(const std::string& name) {
  if (name == "robust") return SolverMethod::Robust;
  if (name == "chan") return SolverMethod::Chan;
  if (name == "taylor") return SolverMethod::Taylor;
  return std::nullopt;
}

SolverResult solveTdoa(const Eigen::MatrixXd& anchors, const TdoaMeasurement& measurement,
                       const SolveOptions& options) {
  switch (options.method) {
    case SolverMethod::Chan: {
      ChanOptions chan;
      chan.prior = options.prior;
      chan.known_z_m = options.known_z_m;
      return ChanSolver(chan).compute(anchors, measurement).result();
    }
    case SolverMethod::Taylor: {
      TaylorOptions taylor;
      taylor.known_z_m = options.known_z_m;
      taylor.max_iterations = options.taylor_max_iterations;
      TaylorSolver solver(taylor);
      if (options.initial_m.size() > 0) return solver.compute(anchors, measurement, options.initial_m).result();
      if (options.prior.last_fix_m.size() > 0) {
        return solver.compute(anchors, measurement, options.prior.last_fix_m).result();
      }
      return solver.compute(anchors, measurement).result();
    }
    case SolverMethod::Robust:
    default: {
      RobustOptions robust;
      robust.prior = options.prior;
      robust.known_z_m = options.known_z_m;
      return RobustSolver(robust).compute(anchors, measurement).result();
    }
  }
}

}  // namespace rail_planner::uwb
