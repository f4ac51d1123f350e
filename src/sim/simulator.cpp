#include "rail_planner/sim/simulator.hpp"

#include <cmath>
#include <stdexcept>

#include "sim/internal/sim_run.hpp"

namespace rail_planner::sim {

std::vector<std::string> SimulatorOptions::problems() const {
  std::vector<std::string> out;
  if (!(std::isfinite(hours) && hours > 0.0)) out.push_back("hours must be finite and > 0");
  if (!(std::isfinite(sample_period_s) && sample_period_s > 0.0)) out.push_back("sample_period_s must be finite and > 0");
  if (!(std::isfinite(speed_noise) && speed_noise >= 0.0 && speed_noise <= 0.5)) out.push_back("speed_noise must be in [0, 0.5]");
  if (horizon_s && !(*horizon_s > 0.0)) out.push_back("horizon_s must be > 0");
  if (late_tolerance_s && !(std::isfinite(*late_tolerance_s) && *late_tolerance_s > 0.0)) {
    out.push_back("late_tolerance_s must be finite and > 0");
  }
  if (!(lock_patience_s >= 0.0)) out.push_back("lock_patience_s must be >= 0");
  if (!(std::isfinite(progress_every_s) && progress_every_s > 0.0)) out.push_back("progress_every_s must be finite and > 0");
  if (!(window_to_s >= window_from_s)) out.push_back("the window must not end before it starts");
  for (const std::string& p : faults.problems()) out.push_back("faults: " + p);
  return out;
}

Simulator::Simulator(SimScenario scenario, SimulatorOptions options)
    : scenario_(std::move(scenario)), options_(std::move(options)) {
  const auto problems = options_.problems();
  if (!problems.empty()) throw std::invalid_argument("[Simulator] " + problems.front());
  if (scenario_.delivery.robots.empty()) throw std::invalid_argument("[Simulator] the fleet has no robots");
  if (!(std::isfinite(scenario_.rate_per_hour) && scenario_.rate_per_hour >= 0.0)) {
    throw std::invalid_argument("[Simulator] the notification rate must be finite and >= 0");
  }
  // The dispatcher and the session check the rest (setup, session: section) here, not half-way.
  internal::SimRun check(scenario_, options_);
  (void)check;
}

SimResult Simulator::run() const {
  internal::SimRun run(scenario_, options_);
  return run.run();
}

}  // namespace rail_planner::sim
