#include "rail_planner/sim/sim_metrics.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace rail_planner::sim {

double quantile(std::vector<double> values, double q) {
  if (values.empty()) return 0.0;
  std::sort(values.begin(), values.end());
  const double rank = std::ceil(std::clamp(q, 0.0, 1.0) * static_cast<double>(values.size()));
  const std::size_t index = rank < 1.0 ? 0 : static_cast<std::size_t>(rank) - 1;
  return values[std::min(index, values.size() - 1)];
}

std::string metricsTable(const SimMetrics& m) {
  std::string out;
  const auto row = [&out](const char* name, const std::string& value) {
    char line[160];
    std::snprintf(line, sizeof(line), "  %-30s %s\n", name, value.c_str());
    out += line;
  };
  const auto num = [](double v, const char* format) {
    char b[64];
    std::snprintf(b, sizeof(b), format, v);
    return std::string(b);
  };
  const auto count = [](std::size_t v) { return std::to_string(v); };
  row("simulated hours", num(m.hours, "%.2f"));
  row("robots", count(m.robots));
  row("notifications released", count(m.notifications));
  row("deliveries released", count(m.deliveries_released));
  row("deliveries done", count(m.deliveries_done));
  row("deliveries pending at the end", count(m.deliveries_pending));
  row("deliveries lost", count(m.deliveries_lost));
  row("deliveries re-issued", count(m.deliveries_reissued));
  row("throughput", num(m.throughput_per_hour, "%.1f / h"));
  row("delivery time mean", num(m.delivery_time_mean_s, "%.1f s"));
  row("delivery time p95", num(m.delivery_time_p95_s, "%.1f s"));
  row("waiting (robot-seconds)", num(m.waiting_s, "%.0f s"));
  row("distance", num(m.distance_m, "%.0f m"));
  row("legs", count(m.legs));
  row("replans", count(m.replans));
  row("coordinating calls", count(m.coordinated_calls));
  row("late events", count(m.late_events));
  row("lag events", count(m.lag_events));
  row("pass-order holds", count(m.pass_order_holds) + num(m.pass_order_hold_s, " (%.0f robot-seconds)"));
  row("faults / repairs", count(m.faults) + " / " + count(m.repairs) + " (" + count(m.faults_on_segments) +
                              " on segments)");
  row("delays", count(m.delays));
  row("horizon rolls", count(m.rolls));
  row("refused plans", count(m.refused_plans));
  row("rejected session calls", count(m.rejected_calls));
  row("unresolved conflicts", count(m.unresolved_conflicts));
  row("planning per call (wall)", num(m.planning_median_ms, "median %.2f ms") + num(m.planning_p99_ms, ", p99 %.2f ms"));
  row("dispatcher calls", count(m.dispatcher_calls) + " (" + count(m.reassigned) + " deliveries reassigned)");
  row("dispatcher per call (wall)", num(m.dispatcher_median_ms, "median %.2f ms") + num(m.dispatcher_p99_ms, ", p99 %.2f ms") +
                                        num(m.dispatcher_mean_ms, ", mean %.2f ms"));
  row("safety violations", count(m.safety_violations) + " (" + count(m.safety_checks) + " checks)");
  if (m.plans_validated > 0) row("plans validated", count(m.plans_validated) + " (" + count(m.invalid_plans) + " invalid)");
  row("wall clock", num(m.wall_s, "%.2f s") + num(m.sim_hours_per_wall_s, " (%.2f simulated h per s)"));
  return out;
}

}  // namespace rail_planner::sim
