#include "rail_planner/uwb/position_prior.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

namespace rail_planner::uwb {
namespace {

struct Score {
  bool outside = false;
  double rail = 0.0;
  double last = 0.0;
  double centre = 0.0;
};

}  // namespace

std::size_t choosePreferred(const std::vector<Eigen::VectorXd>& candidates,
                            const PositionPrior& prior, const Eigen::MatrixXd& anchors) {
  if (candidates.empty()) throw std::invalid_argument("[choosePreferred] no candidates");
  if (candidates.size() == 1) return 0;
  Eigen::VectorXd low = prior.work_area_min_m;
  Eigen::VectorXd high = prior.work_area_max_m;
  if (low.size() == 0 || high.size() == 0 || low.size() != high.size()) {
    low = anchors.rowwise().minCoeff();
    high = anchors.rowwise().maxCoeff();
  }
  const Eigen::VectorXd centre = 0.5 * (low + high);
  const auto score = [&](const Eigen::VectorXd& x) {
    Score s;
    const Eigen::Index dims = std::min(x.size(), low.size());
    const double slack = 1e-9 * (1.0 + (high - low).norm());
    for (Eigen::Index d = 0; d < dims; ++d) {
      if (x[d] < low[d] - slack || x[d] > high[d] + slack) s.outside = true;
    }
    if (prior.rail_distance_m) s.rail = prior.rail_distance_m(x);
    if (prior.last_fix_m.size() == x.size()) s.last = (x - prior.last_fix_m).norm();
    s.centre = (x.head(dims) - centre.head(dims)).norm();
    return s;
  };
  std::size_t best = 0;
  Score best_score = score(candidates[0]);
  for (std::size_t i = 1; i < candidates.size(); ++i) {
    const Score s = score(candidates[i]);
    bool better = false;
    if (s.outside != best_score.outside) {
      better = !s.outside;
    } else if (prior.rail_distance_m && std::abs(s.rail - best_score.rail) > prior.rail_tie_m) {
      better = s.rail < best_score.rail;
    } else if (prior.last_fix_m.size() > 0 && s.last != best_score.last) {
      better = s.last < best_score.last;
    } else {
      better = s.centre < best_score.centre;
    }
    if (better) {
      best = i;
      best_score = s;
    }
  }
  return best;
}

}  // namespace rail_planner::uwb
