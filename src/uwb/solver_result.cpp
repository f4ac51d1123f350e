#include "rail_planner/uwb/solver_result.hpp"

namespace rail_planner::uwb {

const char* toString(SolverStatus status) {
  switch (status) {
    case SolverStatus::Success: return "success";
    case SolverStatus::DegenerateGeometry: return "degenerate_geometry";
    case SolverStatus::NoConvergence: return "no_convergence";
    case SolverStatus::InvalidInput: return "invalid_input";
  }
  return "unknown";
}

const char* toString(SolverBranch branch) {
  switch (branch) {
    case SolverBranch::None: return "none";
    case SolverBranch::ChanMinimal: return "minimal";
    case SolverBranch::ChanHo: return "chan_ho";
    case SolverBranch::ChanStage1: return "stage1";
    case SolverBranch::Taylor: return "taylor";
  }
  return "unknown";
}

}  // namespace rail_planner::uwb
