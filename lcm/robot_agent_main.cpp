// rail_planner_robot: one simulated robot as its own process on LCM.
//   rail_planner_robot --id N --config FILE --lcm-url URL [--fault-at T | --fault-after-departure T]
//                      [--repair-after S] [--delay-after-departure T --delay-for S] [--seed S] ...
// Stops cleanly on SIGTERM or SIGINT (exit 0).
#include <algorithm>
#include <atomic>
#include <chrono>
#include <csignal>
#include <exception>
#include <iostream>
#include <string>

#include <CLI/CLI.hpp>
#include <lcm/lcm-cpp.hpp>

#include "rail_planner/session/session_options.hpp"
#include "rail_planner/sim/uwb_tag.hpp"
#include "rail_planner/track/workshop_loader.hpp"
#include "robot_agent.hpp"

namespace {

std::atomic<bool> g_stop{false};

void onSignal(int /*signal*/) { g_stop = true; }

double unixNow() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

}  // namespace

int main(int argc, char** argv) {
  std::signal(SIGTERM, onSignal);  // first: a stop during start-up is a clean stop too
  std::signal(SIGINT, onSignal);
  CLI::App app{"rail_planner_robot: a simulated robot that drives its LCM reservations"};
  rail_planner_lcm::RobotAgentOptions options;
  std::string config_file;
  std::string url;
  std::string anchors_file;
  double fault_at = -1.0;
  double fault_after_departure = -1.0;
  double repair_after = -1.0;
  double delay_after_departure = -1.0;
  bool ignore_pass_order = false;
  std::int64_t seed = -1;
  double late_tolerance = -1.0;
  double duration = 0.0;
  app.add_option("--id", options.robot, "robot id (of the workshop's fleet)")->required();
  app.add_option("--config", config_file, "workshop YAML file")->required()->check(CLI::ExistingFile);
  app.add_option("--lcm-url", url, "LCM URL, e.g. udpm://239.255.76.67:7667?ttl=0")->required();
  app.add_option("--fault-at", fault_at, "break down this many seconds after the first reservation");
  app.add_option("--fault-after-departure", fault_after_departure,
                 "or: break down this many seconds after it first sets off")
      ->excludes("--fault-at");
  app.add_option("--repair-after", repair_after, "repaired this many seconds after breaking down");
  app.add_option("--delay-after-departure", delay_after_departure,
                 "made late: stopped where it is this many seconds after it first sets off")
      ->needs(app.add_option("--delay-for", options.delay_for_s, "for this many seconds (> 0)"));
  app.add_option("--stale-after", options.stale_after_s,
                 "another robot's state older than this (s) is stale (the pass order waits)")
      ->capture_default_str();
  app.add_flag("--ignore-pass-order", ignore_pass_order,
               "enter stations without waiting for the robots the pass order names (to show what it prevents)");
  app.add_option("--seed", seed, "seed of the speed and UWB noise (default: the robot id)");
  app.add_option("--rate", options.state_rate_hz, "robot_state_t per second")->capture_default_str();
  app.add_option("--tdoa-rate", options.tdoa_rate_hz, "tdoa_cycle_t per second, 0: none")->capture_default_str();
  app.add_option("--speed-noise", options.motion.speed_noise, "σ of the relative speed error")
      ->capture_default_str();
  app.add_option("--late-tolerance", late_tolerance,
                 "late beyond this many seconds (default: the workshop's session.late_tolerance_s)");
  app.add_option("--anchors", anchors_file, "anchors CSV id,x,y[,z] (default: around the track)")
      ->check(CLI::ExistingFile);
  app.add_option("--uwb-sigma", options.uwb_sigma_m, "σ of each anchor's range noise, m")->capture_default_str();
  app.add_option("--tag-height", options.tag_height_m, "UWB tag height, m")->capture_default_str();
  app.add_option("--duration", duration, "exit after this many seconds (0: run until SIGTERM)");
  options.motion.speed_noise = 0.02;
  CLI11_PARSE(app, argc, argv);

  try {
    const auto workshop = rail_planner::track::loadWorkshopConfig(config_file);
    options.motion.seed = static_cast<std::uint64_t>(seed >= 0 ? seed : options.robot);
    options.motion.late_tolerance_s =
        late_tolerance > 0.0 ? late_tolerance : rail_planner::session::sessionOptions(workshop).late_tolerance_s;
    if (fault_at >= 0.0) options.fault_at_s = fault_at;
    if (fault_after_departure >= 0.0) options.fault_after_departure_s = fault_after_departure;
    if (repair_after >= 0.0) options.repair_after_s = repair_after;
    if (delay_after_departure >= 0.0) options.delay_after_departure_s = delay_after_departure;
    options.follow_pass_order = !ignore_pass_order;
    options.anchors = anchors_file.empty() ? rail_planner::sim::anchorsAroundTrack(workshop.track)
                                           : rail_planner::uwb::loadAnchorsCsv(anchors_file);

    lcm::LCM lcm(url);
    if (!lcm.good()) {
      std::cerr << "rail_planner_robot: LCM cannot start on " << url << "\n";
      return 1;
    }
    rail_planner_lcm::RobotAgent agent(workshop, options, lcm, unixNow);
    const double end = duration > 0.0 ? unixNow() + duration : 0.0;
    std::cerr << "[robot " << options.robot << "] up on " << url << "\n";
    while (!g_stop && (end == 0.0 || unixNow() < end)) {
      const double next = agent.step();
      const double wait_ms = std::clamp((next - unixNow()) * 1000.0, 1.0, 100.0);
      if (lcm.handleTimeout(static_cast<int>(wait_ms)) < 0) {
        if (g_stop) break;  // the signal interrupted LCM's wait
        std::cerr << "rail_planner_robot: LCM failed\n";
        return 1;
      }
    }
    std::cerr << "[robot " << options.robot << "] stopped: " << agent.reservationsTaken() << " plans taken, "
              << agent.reservationsDropped() << " dropped\n";
    return 0;
  } catch (const std::exception& error) {
    std::cerr << "rail_planner_robot: " << error.what() << "\n";
    return 1;
  }
}
