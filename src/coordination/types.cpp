// The coordinator's vocabulary: names and the strategy comparison.
#include "rail_planner/coordination/types.hpp"

namespace rail_planner::coordination {

using common::RobotId;

const char* toString(Strategy strategy) {
  switch (strategy) {
    case Strategy::Initial: return "initial";
    case Strategy::DelayWaiting: return "delay_waiting";
    case Strategy::Replanning: return "replanning";
    case Strategy::Forced: return "forced";
    case Strategy::Hold: return "hold";
    case Strategy::Joint: return "joint";
    case Strategy::FollowOrder: return "follow_order";
  }
  return "initial";
}

FallbackFigures& FallbackFigures::operator+=(const FallbackFigures& other) {
  runs += other.runs;
  searches += other.searches;
  solved += other.solved;
  held_before += other.held_before;
  planned += other.planned;
  robots_moved += other.robots_moved;
  knots_found += other.knots_found;
  knots_untied += other.knots_untied;
  work += other.work;
  limited += other.limited;
  if (!other.last_status.empty()) last_status = other.last_status;
  return *this;
}

LateFigures& LateFigures::operator+=(const LateChoice& choice) {
  ++events;
  if (choice.compared) ++compared;
  if (choice.order_feasible) ++order_feasible;
  if (choice.followed_order) {
    ++followed_order;
  } else {
    ++rule;
  }
  return *this;
}

const char* toString(RobotStatus status) {
  switch (status) {
    case RobotStatus::Planned: return "planned";
    case RobotStatus::Held: return "held";
    case RobotStatus::Faulted: return "faulted";
    case RobotStatus::Stranded: return "stranded";
    case RobotStatus::NoRoute: return "no_route";
  }
  return "planned";
}

const char* toString(RobotChange::What what) {
  switch (what) {
    case RobotChange::What::Added: return "added";
    case RobotChange::What::Removed: return "removed";
    case RobotChange::What::Delayed: return "delayed";
    case RobotChange::What::Faulted: return "faulted";
    case RobotChange::What::Stranded: return "stranded";
    case RobotChange::What::Resumed: return "resumed";
    case RobotChange::What::Replanned: return "replanned";
    case RobotChange::What::Held: return "held";
  }
  return "replanned";
}

std::vector<RobotId> EventResult::replanned() const {
  std::vector<RobotId> out;
  for (const RobotChange& change : changes) {
    if (change.decision) out.push_back(change.robot);
  }
  return out;
}

StrategyComparison compareStrategies(const Decision& d) {
  StrategyComparison c;
  if (!d.delay_waiting.feasible || !d.replanning.feasible) return c;
  const auto pct = [](double value, double reference) {
    return reference > 0.0 ? 100.0 * (value - reference) / reference : 0.0;
  };
  c.delay_time_pct = pct(d.delay_waiting.travel_time, d.initial.travel_time);
  c.replan_time_pct = pct(d.replanning.travel_time, d.initial.travel_time);
  c.delay_distance_pct = pct(d.delay_waiting.distance_m, d.initial.distance_m);
  c.replan_distance_pct = pct(d.replanning.distance_m, d.initial.distance_m);
  const bool replanned = d.chosen == Strategy::Replanning;
  const double chosen = replanned ? d.replanning.travel_time : d.delay_waiting.travel_time;
  const double other = replanned ? d.delay_waiting.travel_time : d.replanning.travel_time;
  c.saving_pct = other > 0.0 ? 100.0 * (other - chosen) / other : 0.0;
  return c;
}

}  // namespace rail_planner::coordination
