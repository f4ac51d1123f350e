#include "rail_planner/tasks/assignment.hpp"

#include <cstdio>

namespace rail_planner::tasks {

const char* toString(Objective objective) {
  return objective == Objective::Makespan ? "makespan" : "sum";
}

const char* toString(StopReason reason) {
  switch (reason) {
    case StopReason::Converged: return "converged";
    case StopReason::RoundLimit: return "round_limit";
    case StopReason::EvaluationLimit: return "evaluation_limit";
    case StopReason::TimeBudget: return "time_budget";
    case StopReason::Deadline: return "deadline";
    case StopReason::Interrupted: return "interrupted";
  }
  return "converged";
}

common::Time Assignment::objectiveValue() const {
  return objective == Objective::Makespan ? makespan : sum_of_completions;
}

std::string Assignment::summary() const {
  char text[256];
  std::snprintf(text, sizeof(text),
                "%zu deliveries, sum of completions %.1f s, makespan %.1f s, mean flow %.1f s, "
                "%zu late (%.1f s), %zu unassigned",
                deliveries, sum_of_completions, makespan, mean_flow_time, late, total_lateness,
                unassigned.size());
  return text;
}

}  // namespace rail_planner::tasks
