// `rail_planner plan --config FILE --scenario NAME [--out DIR] [--horizon S]`:
// the main job. Plays a coordination scenario (the paper's Section 3.3 on our
// map) through a fleet session (session::runScenario: coordinate, play the
// events, detect, validate, write plan.json and the pictures) and prints the
// classic routes and their conflicts, the coordinated plan, the strategy
// comparison of every decision (Table 7) and the events.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <sstream>

#include "cli/commands.hpp"
#include "cli/session_flags.hpp"
#include "rail_planner/common/config_error.hpp"
#include "rail_planner/coordination/coordinator.hpp"
#include "rail_planner/coordination/scenario.hpp"
#include "rail_planner/session/fleet_session.hpp"
#include "rail_planner/session/scenario_run.hpp"
#include "rail_planner/session/session_options.hpp"
#include "rail_planner/timing/route_timing.hpp"
#include "rail_planner/track/workshop_loader.hpp"

namespace rail_planner::cli {
namespace {

namespace fs = std::filesystem;
using timing::Conflict;
using coordination::Coordinator;
using coordination::Decision;
using coordination::EventResult;
using coordination::Scenario;
using coordination::Strategy;

struct PlanArgs {
  std::string config;
  std::string scenario;
  std::string out;
  bool list_conflicts = false;
  std::optional<double> horizon_s;
  track::SessionSettings session;  ///< --late-tolerance, --ahead-tolerance, --call-deadline
};

std::string fixed(double value, int digits = 1) {
  if (!std::isfinite(value)) return "-";
  std::ostringstream out;
  out << std::fixed << std::setprecision(digits) << value;
  return out.str();
}

std::string signedPct(double value) {
  std::ostringstream out;
  out << std::showpos << std::fixed << std::setprecision(2) << value << " %";
  return out.str();
}

/// A plain text table: columns as wide as their widest cell.
class Table {
 public:
  explicit Table(std::vector<std::string> header) { rows_.push_back(std::move(header)); }
  void add(std::vector<std::string> row) { rows_.push_back(std::move(row)); }
  void print(std::ostream& out, const std::string& indent = "  ") const {
    std::vector<std::size_t> width;
    for (const auto& row : rows_) {
      if (width.size() < row.size()) width.resize(row.size(), 0);
      for (std::size_t i = 0; i < row.size(); ++i) width[i] = std::max(width[i], row[i].size());
    }
    for (std::size_t r = 0; r < rows_.size(); ++r) {
      out << indent;
      for (std::size_t i = 0; i < rows_[r].size(); ++i) {
        out << std::left << std::setw(static_cast<int>(width[i]) + 2) << rows_[r][i];
      }
      out << '\n';
      if (r == 0) {
        out << indent;
        for (std::size_t i = 0; i < width.size(); ++i) out << std::string(width[i], '-') << "  ";
        out << '\n';
      }
    }
  }

 private:
  std::vector<std::vector<std::string>> rows_;
};

/// A route by its turning points (start, every station where it turns, goal),
/// the way the paper's Table 5 writes routes; "(+n)" counts the stations between.
std::string routeText(const track::TrackMap& map, const track::Kinematics& kinematics,
                      const std::vector<common::StationIndex>& route) {
  if (route.empty()) return "-";
  std::string text = std::to_string(map.station(route.front()).id);
  for (std::size_t i = 1; i < route.size(); ++i) {
    const bool last = i + 1 == route.size();
    const bool turn = !last && map.headingChangeDeg(route[i - 1], route[i], route[i + 1]) >
                                   kinematics.turn_angle_deg;
    if (last || turn) text += "-" + std::to_string(map.station(route[i]).id);
  }
  return text;
}

void printPlanTable(std::ostream& out, const session::FleetSession& session, const session::ScenarioRun& run,
                    const std::vector<timing::Itinerary>& plans,
                    const std::map<common::RobotId, std::string>& strategy) {
  const Coordinator& c = session.coordinator();
  const auto& map = c.map();
  Table table({"robot", "priority", "start", "target", "route (turning points)", "time_s",
               "distance_m", "waiting_s", "strategy"});
  for (std::size_t k = 0; k < plans.size(); ++k) {
    const auto& it = plans[k];
    if (it.empty()) continue;
    // A robot removed by a later event is in the earlier tables with the request it had.
    const auto& request = run.request(session, it.robot);
    auto found = strategy.find(it.robot);
    const bool earlier_piece = k + 1 < plans.size() && plans[k + 1].robot == it.robot;
    const bool parked = it.visits.back().t_out == common::kInfiniteTime && it.goal() == request.goal;
    table.add({session::robotName(session, run, it.robot), "P" + std::to_string(request.priority),
               std::to_string(map.station(request.start).id),
               std::to_string(map.station(request.goal).id),
               routeText(map, c.kinematics(), it.route()),
               parked ? fixed(it.travel_time) : "-", fixed(it.distance_m, 0), fixed(it.waiting),
               earlier_piece ? "(until its fault)" : found == strategy.end() ? "" : found->second});
  }
  table.print(out);
}

void printConflicts(std::ostream& out, const track::TrackMap& map,
                    const std::vector<Conflict>& conflicts, bool all) {
  const std::size_t shown = all ? conflicts.size() : std::min<std::size_t>(conflicts.size(), 12);
  for (std::size_t i = 0; i < shown; ++i) out << "    " << conflicts[i].describe(map) << '\n';
  if (shown < conflicts.size()) {
    out << "    ... and " << conflicts.size() - shown << " more (--list-conflicts shows all)\n";
  }
}

/// The config-space fallback's figures of one call, when it ran.
void printFallback(std::ostream& out, const coordination::FallbackFigures& f) {
  if (f.runs == 0) return;
  out << "  config-space fallback: " << f.planned << " of " << f.held_before << " held robots planned ("
      << f.robots_moved << " robots moved, " << f.searches << " searches); knots found " << f.knots_found
      << ", untied " << f.knots_untied;
  if (f.solved == 0 && !f.last_status.empty()) out << " (" << f.last_status << ")";
  out << '\n';
}

/// A late event's choice (issue 15 item 4): follow the pass order, or wait and replan.
void printLateChoice(std::ostream& out, const coordination::LateChoice& late) {
  if (!late.compared) return;
  out << "  late: " << (late.followed_order ? "followed the pass order" : "wait and replan (the rule)");
  if (!late.order_feasible) {
    out << "; the order could not be followed (" << late.order_reason << ")\n";
    return;
  }
  out << "; sum of arrivals over the " << late.robots << " robots either changes: order " << fixed(late.order_arrivals)
      << " s (" << late.order_changed << " robots), rule " << fixed(late.rule_arrivals) << " s ("
      << late.rule_changed << " robots)\n";
}

void printDecision(std::ostream& out, const session::FleetSession& session, const session::ScenarioRun& run,
                   const Decision& d) {
  const Coordinator& c = session.coordinator();
  const auto& map = c.map();
  out << "  " << session::robotName(session, run, d.robot) << " (P" << run.request(session, d.robot).priority
      << "): " << d.why << '\n';
  const auto cmp = coordination::compareStrategies(d);
  Table table({"adjusting policy", "path (turning points)", "travel_time_s", "distance_m", "waiting_s"});
  table.add({"initial planning", routeText(map, c.kinematics(), d.initial.route),
             fixed(d.initial.travel_time), fixed(d.initial.distance_m, 0), fixed(d.initial.waiting)});
  const bool both = d.delay_waiting.feasible && d.replanning.feasible;
  const auto row = [&](const char* name, const coordination::StrategyFigures& f, double time_pct,
                       double dist_pct) {
    if (!f.feasible) {
      table.add({name, (f.reason.rfind("not run", 0) == 0 ? "" : "infeasible: ") + f.reason, "-", "-", "-"});
      return;
    }
    table.add({name, routeText(map, c.kinematics(), f.route),
               fixed(f.travel_time) + (both ? " (" + signedPct(time_pct) + ")" : ""),
               fixed(f.distance_m, 0) + (both ? " (" + signedPct(dist_pct) + ")" : ""),
               fixed(f.waiting)});
  };
  row("delay waiting", d.delay_waiting, cmp.delay_time_pct, cmp.delay_distance_pct);
  row("replanning", d.replanning, cmp.replan_time_pct, cmp.replan_distance_pct);
  table.print(out, "    ");
  out << "    taken: " << coordination::toString(d.chosen);
  if (both) {
    const bool tie = std::abs(d.delay_waiting.arrival - d.replanning.arrival) <= 1e-6;
    out << (tie ? " (same arrival; the shorter distance, then the same route, decides)"
                : " (arrives earlier; saves " + fixed(cmp.saving_pct, 2) + " % of the other strategy's time)");
  } else if (d.chosen == Strategy::Hold) {
    out << " (no feasible plan: it stands where it is)";
  } else if (d.replanning.reason.rfind("not run", 0) == 0) {
    out << " (no route arrives earlier)";
  } else {
    out << " (the only feasible strategy)";
  }
  out << '\n';
}

std::string scenarioPath(const std::string& config, const std::string& name) {
  if (fs::exists(name) && fs::is_regular_file(name)) return name;
  const fs::path dir = fs::path(config).parent_path() / "scenarios";
  const fs::path with_ext = dir / (name + ".yaml");
  if (fs::exists(with_ext)) return with_ext.string();
  if (fs::exists(dir / name)) return (dir / name).string();
  throw common::ConfigError(with_ext.string(), "", 0, 0,
                            "no scenario '" + name + "' (looked for " + with_ext.string() + ")");
}

void runPlan(const PlanArgs& args) {
  const track::WorkshopConfig config = track::loadWorkshopConfig(args.config);
  const Scenario scenario = coordination::loadScenario(scenarioPath(args.config, args.scenario));
  session::SessionOptions options;
  options.bound_replanning_by_delay_waiting = false;  // Table 7 shows both figures
  track::SessionSettings overrides = args.session;  // the command line overrides the file
  overrides.horizon_s = args.horizon_s;
  options = session::sessionOptions(config, options, overrides);
  session::FleetSession session(config, options);
  const auto& map = session.map();
  const std::string out_dir = args.out.empty() ? "out/plan/" + scenario.name : args.out;

  std::ostream& out = std::cout;
  out << "scenario " << scenario.name << " (" << scenario.source_file << ") on " << config.name
      << ": " << map.stationCount() << " stations, " << scenario.robots.size() << " robots, "
      << scenario.events.size() << " events\n";
  if (!scenario.description.empty()) out << "  " << scenario.description << '\n';

  const session::ScenarioRun run = session::runScenario(session, scenario);
  if (const session::PlayedEvent* refused = run.refused()) {
    throw common::ConfigError(scenario.source_file, "events[" + std::to_string(refused->index) + "]",
                              refused->event.line, 0,
                              std::string(coordination::toString(refused->event.type)) + " event " +
                                  session::toString(refused->result.status) + ": " + refused->result.message);
  }
  const auto& coordinator = session.coordinator();
  const auto& report = run.report;
  std::map<common::RobotId, std::string> classic_label;
  for (const auto& it : report.before) classic_label[it.robot] = "classic";

  out << "conflicts: before " << report.conflicts_before.size() << ", after " << run.conflicts_after.size() << '\n';
  out << "validator on the final plan: " << run.validation.summary() << '\n';
  if (run.rolls > 0) {
    out << "rolling horizon: " << fixed(options.horizon_s) << " s, rolled " << run.rolls << " times every "
        << fixed(options.rollPeriod()) << " s\n";
  }
  const std::string monitor = monitorSummary(config.session, args.session, options);
  if (!monitor.empty()) out << "session: " << monitor << '\n';

  out << "\nbefore coordination (each robot on its classic Dijkstra route, no regard to the others):\n";
  printPlanTable(out, session, run, report.before, classic_label);
  if (!report.conflicts_before.empty()) {
    const auto counts = timing::countByKind(report.conflicts_before);
    out << "  " << report.conflicts_before.size() << " conflicts (";
    bool first = true;
    for (std::size_t k = 0; k < counts.size(); ++k) {
      if (counts[k] == 0) continue;
      out << (first ? "" : ", ") << counts[k] << ' '
          << timing::toString(static_cast<timing::ConflictKind>(k));
      first = false;
    }
    out << "):\n";
    printConflicts(out, map, report.conflicts_before, args.list_conflicts);
  }

  std::map<common::RobotId, std::string> coordinated_label;
  for (const auto& [id, s] : report.strategy) coordinated_label[id] = coordination::toString(s);
  out << "\nafter coordination (priorities: the higher robot keeps its route; the lower one waits or replans):\n";
  printPlanTable(out, session, run, run.coordinated, coordinated_label);
  out << "  conflicts: " << report.conflicts_after.size() << '\n';
  printFallback(out, report.fallback);

  if (!report.decisions.empty()) {
    out << "\nstrategy comparison (the paper's Table 7), one per decision:\n";
    for (const auto& d : report.decisions) printDecision(out, session, run, d);
  }

  // The fleet as the events change it: an event's robots are those there
  // before it and those it adds (a removed robot was there when it left).
  std::set<common::RobotId> fleet;
  for (const auto& it : run.coordinated) fleet.insert(it.robot);
  for (std::size_t e = 0; e < run.played.size(); ++e) {
    const EventResult& result = run.played[e].result.event;
    std::set<common::RobotId> at_event = fleet;
    for (const auto& change : result.changes) {
      if (change.what == coordination::RobotChange::What::Added) {
        at_event.insert(change.robot);
        fleet.insert(change.robot);
      } else if (change.what == coordination::RobotChange::What::Removed) {
        fleet.erase(change.robot);
      }
    }
    out << "\nevent " << e + 1 << ": " << result.event << ": conflicts before "
        << result.conflicts_before.size() << ", after " << result.conflicts_after.size() << '\n';
    printConflicts(out, map, result.conflicts_before, args.list_conflicts);
    for (const auto& change : result.changes) {
      out << "  " << session::robotName(session, run, change.robot) << ": " << coordination::toString(change.what);
      if (change.decision || change.strategy == coordination::Strategy::FollowOrder) {
        out << " (" << coordination::toString(change.strategy) << ")";
      }
      out << " - " << change.why;
      if (std::isfinite(change.arrival_before) || std::isfinite(change.arrival_after)) {
        out << "; arrival " << fixed(change.arrival_before) << " -> " << fixed(change.arrival_after) << " s";
      }
      out << '\n';
    }
    for (const auto& change : result.changes) {
      if (change.decision) printDecision(out, session, run, *change.decision);
    }
    printFallback(out, result.fallback);
    printLateChoice(out, result.late);
    out << "  unchanged: " << at_event.size() - result.changes.size()
        << " robots keep their itineraries\n";
  }
  if (!run.played.empty()) {
    std::map<common::RobotId, std::string> final_label;
    for (const auto id : coordinator.robots()) {
      final_label[id] = std::string(coordination::toString(coordinator.strategy(id))) +
                        (coordinator.status(id) == coordination::RobotStatus::Planned
                             ? ""
                             : std::string(", ") + coordination::toString(coordinator.status(id)));
    }
    out << "\nfinal plan after the events:\n";
    printPlanTable(out, session, run, run.final_plans, final_label);
    const auto ids = coordinator.robots();
    std::string removed;
    for (const auto& [id, request] : run.removed) {
      if (!std::binary_search(ids.begin(), ids.end(), id)) removed += " " + session::robotName(session, run, id);
    }
    if (!removed.empty()) out << "  removed from the fleet:" << removed << '\n';
  }

  const auto written = session::writeScenarioFiles(session, scenario, run, out_dir);
  out << "\nwrote";
  for (const auto& path : written) out << ' ' << path;
  out << '\n';
  if (!run.ok()) exitCode() = 1;
}

}  // namespace

void registerPlanCommand(CLI::App& app) {
  auto args = std::make_shared<PlanArgs>();
  auto* plan = app.add_subcommand(
      "plan", "Coordinate a scenario's robots (priorities; wait or replan; events) and draw it");
  plan->add_option("--config", args->config, "workshop YAML file")->required()->check(CLI::ExistingFile);
  plan->add_option("--scenario", args->scenario,
                   "scenario name (config/scenarios/NAME.yaml beside the config) or a file")
      ->required();
  plan->add_option("--out", args->out, "output directory (default out/plan/NAME)");
  plan->add_flag("--list-conflicts", args->list_conflicts, "print every conflict, not the first 12");
  plan->add_option("--horizon", args->horizon_s,
                   "rolling-horizon window in seconds (overrides the workshop's session.horizon_s; "
                   "default: whole plans)")
      ->check(CLI::PositiveNumber);
  addSessionFlags(*plan, args->session);
  plan->callback([args] { runPlan(*args); });
}

}  // namespace rail_planner::cli
