// `rail_planner plan --config FILE --scenario NAME [--out DIR]`: the main job.
// Plays a coordination scenario (the paper's Section 3.3 on our map): the
// classic routes and their conflicts, the coordinated plan, the strategy
// comparison of every decision (Table 7) and the events; writes plan.json and
// the pictures (routes and space-time diagrams, before and after).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <map>
#include <memory>
#include <sstream>

#include "cli/commands.hpp"
#include "rail_planner/common/config_error.hpp"
#include "rail_planner/coordination/coordinator.hpp"
#include "rail_planner/coordination/scenario.hpp"
#include "rail_planner/io/plan_json.hpp"
#include "rail_planner/io/spacetime_svg.hpp"
#include "rail_planner/io/svg_document.hpp"
#include "rail_planner/io/track_svg.hpp"
#include "rail_planner/timing/route_timing.hpp"
#include "rail_planner/track/workshop_loader.hpp"
#include "rail_planner/validation/validator.hpp"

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

/// One itinerary per robot for the pictures: the pieces of a robot that stopped
/// on a segment and drove on are joined (the stations are consecutive).
std::vector<timing::Itinerary> joinPieces(const std::vector<timing::Itinerary>& plans) {
  std::vector<timing::Itinerary> joined;
  for (const auto& it : plans) {
    if (!joined.empty() && joined.back().robot == it.robot) {
      auto& last = joined.back();
      last.visits.insert(last.visits.end(), it.visits.begin(), it.visits.end());
      last.arrival = it.arrival;
      last.travel_time = it.travel_time;
      last.distance_m += it.distance_m;
      last.waiting += it.waiting;
      continue;
    }
    joined.push_back(it);
  }
  return joined;
}

std::string robotName(const Coordinator& c, common::RobotId id) {
  const auto& request = c.request(id);
  return request.name.empty() ? "r" + std::to_string(id) : request.name;
}

void printPlanTable(std::ostream& out, const Coordinator& c,
                    const std::vector<timing::Itinerary>& plans,
                    const std::map<common::RobotId, std::string>& strategy) {
  const auto& map = c.map();
  Table table({"robot", "priority", "start", "target", "route (turning points)", "time_s",
               "distance_m", "waiting_s", "strategy"});
  for (std::size_t k = 0; k < plans.size(); ++k) {
    const auto& it = plans[k];
    if (it.empty()) continue;
    const auto& request = c.request(it.robot);
    auto found = strategy.find(it.robot);
    const bool earlier_piece = k + 1 < plans.size() && plans[k + 1].robot == it.robot;
    const bool parked = it.visits.back().t_out == common::kInfiniteTime && it.goal() == request.goal;
    table.add({robotName(c, it.robot), "P" + std::to_string(request.priority),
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

void printDecision(std::ostream& out, const Coordinator& c, const Decision& d) {
  const auto& map = c.map();
  out << "  " << robotName(c, d.robot) << " (P" << c.request(d.robot).priority << "): " << d.why << '\n';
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

io::TrackSvgOptions routeOverlays(const Coordinator& c, const std::vector<timing::Itinerary>& pieces,
                                  const std::string& title,
                                  const std::vector<timing::Closure>& closures) {
  const auto plans = joinPieces(pieces);
  io::TrackSvgOptions options;
  options.title = title;
  std::map<common::RobotId, std::size_t> colour_of;
  for (const auto id : c.robots()) colour_of.emplace(id, colour_of.size());
  for (const auto& it : plans) {
    if (it.empty()) continue;
    io::RouteOverlay overlay;
    overlay.stations = it.route();
    overlay.label = robotName(c, it.robot) + " (P" + std::to_string(c.request(it.robot).priority) + ")";
    overlay.colour = io::seriesColour(colour_of.count(it.robot) ? colour_of.at(it.robot) : 0);
    options.routes.push_back(overlay);
  }
  for (const auto& closure : closures) {
    auto& list = closure.resource == timing::Closure::Resource::Station ? options.closed_stations
                                                                          : options.closed_segments;
    if (std::find(list.begin(), list.end(), closure.index) == list.end()) list.push_back(closure.index);
  }
  return options;
}

io::SpaceTimeOptions spaceTimeOptions(const Coordinator& c, const std::vector<timing::Itinerary>& plans,
                                      const std::string& title) {
  io::SpaceTimeOptions options;
  options.title = title;
  std::map<common::RobotId, std::size_t> colour_of;
  for (const auto id : c.robots()) colour_of.emplace(id, colour_of.size());
  for (const auto& it : plans) {
    options.labels.push_back(robotName(c, it.robot) + " (P" + std::to_string(c.request(it.robot).priority) + ")");
    options.colours.push_back(io::seriesColour(colour_of.count(it.robot) ? colour_of.at(it.robot) : 0));
  }
  return options;
}

void save(const std::string& path, const std::string& text, std::vector<std::string>& written) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error("cannot write " + path);
  out << text;
  written.push_back(path);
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
  const auto requests = coordination::scenarioRequests(scenario, config.track);
  const auto& map = config.track;
  const auto& kin = config.kinematics;
  const std::string out_dir = args.out.empty() ? "out/plan/" + scenario.name : args.out;
  fs::create_directories(out_dir);

  std::ostream& out = std::cout;
  out << "scenario " << scenario.name << " (" << scenario.source_file << ") on " << config.name
      << ": " << map.stationCount() << " stations, " << requests.size() << " robots, "
      << scenario.events.size() << " events\n";
  if (!scenario.description.empty()) out << "  " << scenario.description << '\n';

  coordination::CoordinatorOptions coordinator_options;
  coordinator_options.bound_replanning_by_delay_waiting = false;  // Table 7 shows both figures
  Coordinator coordinator(map, kin, coordinator_options);
  const auto report = coordinator.coordinate(requests);
  std::map<common::RobotId, std::string> classic_label;
  for (const auto& it : report.before) classic_label[it.robot] = "classic";

  // Events.
  struct Played {
    coordination::ScenarioEvent event;
    EventResult result;
    std::vector<timing::Itinerary> hit;  // the plans right after the event, before re-coordination
    std::vector<timing::Closure> closures;
  };
  const std::vector<timing::Itinerary> coordinated = coordinator.itineraries();
  std::vector<Played> played;
  for (const auto& event : scenario.events) {
    Played p;
    p.event = event;
    const auto before = coordinator.itineraries();
    p.result = coordination::applyScenarioEvent(coordinator, scenario, event);
    // The picture of the moment: everyone as before, the event's robot as it now is.
    for (const auto& it : before) {
      const bool own = it.robot == event.robot;
      if (own && event.type == coordination::ScenarioEvent::Type::Remove) continue;
      p.hit.push_back(own ? coordinator.itinerary(it.robot) : it);
    }
    if (event.type == coordination::ScenarioEvent::Type::Request &&
        std::none_of(before.begin(), before.end(), [&](const auto& it) { return it.robot == event.robot; })) {
      p.hit.push_back(coordinator.itinerary(event.robot));
    }
    p.closures = coordinator.closures();
    played.push_back(std::move(p));
  }

  const auto final_plans = coordinator.itineraries();
  const coordination::ConflictDetector detector(map, kin);
  const auto conflicts_after = detector.detect(final_plans, coordinator.closures());
  const auto validation = validation::validate(map, kin, final_plans, coordinator.closures());

  out << "conflicts: before " << report.conflicts_before.size() << ", after " << conflicts_after.size() << '\n';
  out << "validator on the final plan: " << validation.summary() << '\n';

  out << "\nbefore coordination (each robot on its classic Dijkstra route, no regard to the others):\n";
  printPlanTable(out, coordinator, report.before, classic_label);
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
  printPlanTable(out, coordinator, coordinated, coordinated_label);
  out << "  conflicts: " << report.conflicts_after.size() << '\n';

  if (!report.decisions.empty()) {
    out << "\nstrategy comparison (the paper's Table 7), one per decision:\n";
    for (const auto& d : report.decisions) printDecision(out, coordinator, d);
  }

  for (std::size_t e = 0; e < played.size(); ++e) {
    const auto& p = played[e];
    out << "\nevent " << e + 1 << ": " << p.result.event << ": conflicts before "
        << p.result.conflicts_before.size() << ", after " << p.result.conflicts_after.size() << '\n';
    printConflicts(out, map, p.result.conflicts_before, args.list_conflicts);
    for (const auto& change : p.result.changes) {
      out << "  " << robotName(coordinator, change.robot) << ": " << coordination::toString(change.what);
      if (change.decision) out << " (" << coordination::toString(change.strategy) << ")";
      out << " - " << change.why;
      if (std::isfinite(change.arrival_before) || std::isfinite(change.arrival_after)) {
        out << "; arrival " << fixed(change.arrival_before) << " -> " << fixed(change.arrival_after) << " s";
      }
      out << '\n';
    }
    for (const auto& change : p.result.changes) {
      if (change.decision) printDecision(out, coordinator, *change.decision);
    }
    out << "  unchanged: " << coordinator.robots().size() - p.result.changes.size()
        << " robots keep their itineraries\n";
  }
  if (!played.empty()) {
    std::map<common::RobotId, std::string> final_label;
    for (const auto id : coordinator.robots()) {
      final_label[id] = std::string(coordination::toString(coordinator.strategy(id))) +
                        (coordinator.status(id) == coordination::RobotStatus::Planned
                             ? ""
                             : std::string(", ") + coordination::toString(coordinator.status(id)));
    }
    out << "\nfinal plan after the events:\n";
    printPlanTable(out, coordinator, final_plans, final_label);
  }

  // Files.
  std::vector<std::string> written;
  io::PlanDocument document;
  document.config = args.config;
  document.kinematics = kin;
  document.closures = coordinator.closures();
  for (const auto id : coordinator.robots()) {
    io::PlannedRobot robot;
    robot.itinerary = coordinator.itinerary(id);
    robot.status = io::planStatus(coordinator.status(id)).status;
    robot.goal = coordinator.request(id).goal;
    document.robots.push_back(robot);
  }
  {
    std::ostringstream json;
    io::writePlanJson(json, document, map);
    save((fs::path(out_dir) / "plan.json").string(), json.str(), written);
  }
  const std::string what = scenario.name + ": ";
  // Every piece of track that was closed during the scenario (faults).
  std::vector<timing::Closure> closed = coordinator.closures();
  for (const auto& p : played) closed.insert(closed.end(), p.closures.begin(), p.closures.end());
  save((fs::path(out_dir) / "routes_before.svg").string(),
       io::renderTrackSvg(map, routeOverlays(coordinator, report.before,
                                             what + "classic Dijkstra routes (before)", {})),
       written);
  save((fs::path(out_dir) / "routes_after.svg").string(),
       io::renderTrackSvg(map, routeOverlays(coordinator, final_plans,
                                             what + "coordinated routes (after)" +
                                                 (closed.empty() ? "" : "; black: track closed by a fault"),
                                             closed)),
       written);
  const auto before_conflicts = detector.detect(report.before);
  save((fs::path(out_dir) / "spacetime_before.svg").string(),
       io::renderSpaceTimeSvg(map, kin, report.before, before_conflicts,
                              spaceTimeOptions(coordinator, report.before,
                                               what + "space-time, before coordination (" +
                                                   std::to_string(before_conflicts.size()) + " conflicts)")),
       written);
  // Markers for the events on the final picture.
  const auto final_joined = joinPieces(final_plans);
  const auto joined_conflicts = detector.detect(final_joined, coordinator.closures());
  io::SpaceTimeOptions after_options = spaceTimeOptions(
      coordinator, final_joined,
      what + "space-time, after coordination (" + std::to_string(conflicts_after.size()) + " conflicts)");
  for (const auto& p : played) {
    for (std::size_t k = 0; k < final_joined.size(); ++k) {
      if (final_joined[k].robot != p.event.robot || !p.event.at) continue;
      after_options.markers.push_back({k, *p.event.at, coordination::toString(p.event.type)});
    }
  }
  save((fs::path(out_dir) / "spacetime_after.svg").string(),
       io::renderSpaceTimeSvg(map, kin, final_joined, conflicts_after.empty() ? conflicts_after : joined_conflicts,
                              after_options),
       written);
  for (std::size_t e = 0; e < played.size(); ++e) {
    const auto& p = played[e];
    const auto hit_conflicts = detector.detect(p.hit, p.closures);
    io::SpaceTimeOptions options = spaceTimeOptions(
        coordinator, p.hit,
        what + "event " + std::to_string(e + 1) + " (" + coordination::toString(p.event.type) +
            "), before re-coordination (" + std::to_string(hit_conflicts.size()) + " conflicts)");
    for (std::size_t k = 0; k < p.hit.size(); ++k) {
      if (p.hit[k].robot == p.event.robot && p.event.at) {
        options.markers.push_back({k, *p.event.at, coordination::toString(p.event.type)});
      }
    }
    save((fs::path(out_dir) / ("spacetime_event" + std::to_string(e + 1) + ".svg")).string(),
         io::renderSpaceTimeSvg(map, kin, p.hit, hit_conflicts, options), written);
  }
  out << "\nwrote";
  for (const auto& path : written) out << ' ' << path;
  out << '\n';
  if (!conflicts_after.empty() || !validation.ok()) exitCode() = 1;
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
  plan->callback([args] { runPlan(*args); });
}

}  // namespace rail_planner::cli
