// A coordination scenario played through a session, and its files: the
// pipeline load → coordinate → play events → detect → validate → write.
#include "rail_planner/session/scenario_run.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>
#include <stdexcept>

#include "rail_planner/common/config_error.hpp"
#include "rail_planner/coordination/conflict_detector.hpp"
#include "rail_planner/io/spacetime_svg.hpp"
#include "rail_planner/io/svg_document.hpp"
#include "rail_planner/io/track_svg.hpp"

namespace rail_planner::session {
namespace {

namespace fs = std::filesystem;
using coordination::ScenarioEvent;

constexpr std::size_t kMaxFinalRolls = 1000;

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

std::string robotLabel(const FleetSession& session, const ScenarioRun& run, common::RobotId id) {
  return robotName(session, run, id) + " (P" + std::to_string(run.request(session, id).priority) + ")";
}

/// One colour per robot of the run, removed robots included, by ascending id.
std::map<common::RobotId, std::size_t> colours(const FleetSession& session, const ScenarioRun& run) {
  auto ids = session.coordinator().robots();
  for (const auto& [id, request] : run.removed) ids.push_back(id);
  std::sort(ids.begin(), ids.end());
  std::map<common::RobotId, std::size_t> colour_of;
  for (const auto id : ids) colour_of.emplace(id, colour_of.size());
  return colour_of;
}

io::TrackSvgOptions routeOverlays(const FleetSession& session, const ScenarioRun& run,
                                  const std::vector<timing::Itinerary>& pieces, const std::string& title,
                                  const std::vector<timing::Closure>& closures) {
  const auto plans = joinPieces(pieces);
  io::TrackSvgOptions options;
  options.title = title;
  const auto colour_of = colours(session, run);
  for (const auto& it : plans) {
    if (it.empty()) continue;
    io::RouteOverlay overlay;
    overlay.stations = it.route();
    overlay.label = robotLabel(session, run, it.robot);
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

io::SpaceTimeOptions spaceTimeOptions(const FleetSession& session, const ScenarioRun& run,
                                      const std::vector<timing::Itinerary>& plans, const std::string& title) {
  io::SpaceTimeOptions options;
  options.title = title;
  const auto colour_of = colours(session, run);
  for (const auto& it : plans) {
    options.labels.push_back(robotLabel(session, run, it.robot));
    options.colours.push_back(io::seriesColour(colour_of.count(it.robot) ? colour_of.at(it.robot) : 0));
  }
  return options;
}

void save(const std::string& path, const std::string& text, std::vector<std::string>& written) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error("cannot write " + path);
  out << text;
  if (!out) throw std::runtime_error("failed writing " + path);
  written.push_back(path);
}

/// When an event happens: its time, or for a late event without one when the
/// robot comes into the station (as the coordinator takes it).
common::Time eventTime(const FleetSession& session, const ScenarioEvent& event) {
  if (event.at) return *event.at;
  const auto station = session.station(event.station);
  const auto ids = session.coordinator().robots();
  if (!station || !std::binary_search(ids.begin(), ids.end(), event.robot)) return session.now();
  for (const auto& visit : session.coordinator().itinerary(event.robot).visits) {
    if (visit.station == *station && visit.t_in >= session.now()) return visit.t_in;
  }
  return session.now();
}

bool insideWindow(const FleetSession& session) {
  const auto& c = session.coordinator();
  for (const auto id : c.robots()) {
    const auto status = c.status(id);
    if (status == coordination::RobotStatus::Held) return false;
    if (status == coordination::RobotStatus::Planned && c.itinerary(id).arrival > session.horizonEnd()) return false;
  }
  return true;
}

}  // namespace

const PlayedEvent* ScenarioRun::refused() const {
  for (const auto& p : played) {
    if (!p.result.applied()) return &p;
  }
  return nullptr;
}

const coordination::Request& ScenarioRun::request(const FleetSession& session, common::RobotId robot) const {
  const auto ids = session.coordinator().robots();
  if (std::binary_search(ids.begin(), ids.end(), robot)) return session.coordinator().request(robot);
  const auto found = removed.find(robot);
  if (found == removed.end()) {
    throw std::invalid_argument("[ScenarioRun::request] unknown robot " + std::to_string(robot));
  }
  return found->second;
}

std::string robotName(const FleetSession& session, common::RobotId robot) {
  const auto& request = session.coordinator().request(robot);
  return request.name.empty() ? "r" + std::to_string(robot) : request.name;
}

std::string robotName(const FleetSession& session, const ScenarioRun& run, common::RobotId robot) {
  const auto& request = run.request(session, robot);
  return request.name.empty() ? "r" + std::to_string(robot) : request.name;
}

SessionResult applyScenarioEvent(FleetSession& session, const coordination::Scenario& scenario,
                                 const ScenarioEvent& event) {
  switch (event.type) {
    case ScenarioEvent::Type::Late: {
      const auto station = session.station(event.station);
      if (!station) {
        SessionResult r;
        r.status = SessionStatus::Rejected;
        r.message = "station " + std::to_string(event.station) + " is not on the map";
        return r;
      }
      return session.robotLate(event.robot, *station, event.delay, event.at);
    }
    case ScenarioEvent::Type::Fault: return session.robotFault(event.robot, *event.at);
    case ScenarioEvent::Type::Clear: return session.faultCleared(event.robot, *event.at);
    case ScenarioEvent::Type::Request: {
      planning::Request request;
      try {
        request = coordination::eventRequest(scenario, event, session.map());
      } catch (const common::ConfigError& error) {
        SessionResult r;
        r.status = SessionStatus::Rejected;
        r.message = error.what();
        return r;
      }
      return session.addRequest(request, *event.at);
    }
    case ScenarioEvent::Type::Remove: return session.removeRobot(event.robot, *event.at);
  }
  SessionResult r;
  r.status = SessionStatus::Rejected;
  r.message = "unknown event type";
  return r;
}

ScenarioRun runScenario(FleetSession& session, const coordination::Scenario& scenario) {
  const auto requests = coordination::scenarioRequests(scenario, session.map());
  ScenarioRun run;
  StartResult started = session.start(requests);
  if (!started) {
    throw common::ConfigError(scenario.source_file, "robots", 0, 0, started.message);
  }
  run.report = std::move(started.report);
  const bool windowed = std::isfinite(session.options().horizon_s);
  const auto rollUpTo = [&](common::Time t) {
    while (windowed && session.nextRoll() <= t) {
      session.tick(session.nextRoll());
      ++run.rolls;
    }
  };
  run.coordinated = session.itineraries();
  const auto& c = session.coordinator();
  for (std::size_t e = 0; e < scenario.events.size(); ++e) {
    const ScenarioEvent& event = scenario.events[e];
    rollUpTo(eventTime(session, event));
    PlayedEvent p;
    p.event = event;
    p.index = e;
    const auto before = session.itineraries();
    const auto known = c.robots();
    std::optional<coordination::Request> leaving;
    if (event.type == ScenarioEvent::Type::Remove && std::binary_search(known.begin(), known.end(), event.robot)) {
      leaving = c.request(event.robot);
    }
    p.result = applyScenarioEvent(session, scenario, event);
    // The picture of the moment: everyone as before, the event's robot as it now is.
    const auto ids = c.robots();
    const bool exists = std::binary_search(ids.begin(), ids.end(), event.robot);
    if (leaving && !exists) run.removed[event.robot] = *leaving;
    for (const auto& it : before) {
      const bool own = it.robot == event.robot;
      if (own && (event.type == ScenarioEvent::Type::Remove || !exists)) continue;
      p.hit.push_back(own ? c.itinerary(it.robot) : it);
    }
    if (event.type == ScenarioEvent::Type::Request && exists &&
        std::none_of(before.begin(), before.end(), [&](const auto& it) { return it.robot == event.robot; })) {
      p.hit.push_back(c.itinerary(event.robot));
    }
    p.closures = c.closures();
    run.played.push_back(std::move(p));
  }
  for (std::size_t i = 0; windowed && i < kMaxFinalRolls && !insideWindow(session); ++i) {
    session.tick(session.nextRoll());
    ++run.rolls;
  }
  run.final_plans = session.itineraries();
  const coordination::ConflictDetector detector(session.map(), session.config().kinematics);
  run.conflicts_after = detector.detect(run.final_plans, c.closures());
  run.validation = validation::validate(session.map(), session.config().kinematics, run.final_plans, c.closures());
  return run;
}

std::vector<std::string> writeScenarioFiles(const FleetSession& session, const coordination::Scenario& scenario,
                                            const ScenarioRun& run, const std::string& out_dir) {
  fs::create_directories(out_dir);
  const auto& map = session.map();
  const auto& kin = session.config().kinematics;
  const auto& c = session.coordinator();
  std::vector<std::string> written;
  {
    std::ostringstream json;
    session.writePlan(json);
    save((fs::path(out_dir) / "plan.json").string(), json.str(), written);
  }
  const std::string what = scenario.name + ": ";
  // Every piece of track that was closed during the scenario (faults).
  std::vector<timing::Closure> closed = c.closures();
  for (const auto& p : run.played) closed.insert(closed.end(), p.closures.begin(), p.closures.end());
  save((fs::path(out_dir) / "routes_before.svg").string(),
       io::renderTrackSvg(map, routeOverlays(session, run, run.report.before,
                                             what + "classic Dijkstra routes (before)", {})),
       written);
  save((fs::path(out_dir) / "routes_after.svg").string(),
       io::renderTrackSvg(map, routeOverlays(session, run, run.final_plans,
                                             what + "coordinated routes (after)" +
                                                 (closed.empty() ? "" : "; black: track closed by a fault"),
                                             closed)),
       written);
  const coordination::ConflictDetector detector(map, kin);
  const auto before_conflicts = detector.detect(run.report.before);
  save((fs::path(out_dir) / "spacetime_before.svg").string(),
       io::renderSpaceTimeSvg(map, kin, run.report.before, before_conflicts,
                              spaceTimeOptions(session, run, run.report.before,
                                               what + "space-time, before coordination (" +
                                                   std::to_string(before_conflicts.size()) + " conflicts)")),
       written);
  // Markers for the events on the final picture.
  const auto final_joined = joinPieces(run.final_plans);
  const auto joined_conflicts = detector.detect(final_joined, c.closures());
  io::SpaceTimeOptions after_options = spaceTimeOptions(
      session, run, final_joined,
      what + "space-time, after coordination (" + std::to_string(run.conflicts_after.size()) + " conflicts)");
  for (const auto& p : run.played) {
    for (std::size_t k = 0; k < final_joined.size(); ++k) {
      if (final_joined[k].robot != p.event.robot || !p.event.at) continue;
      after_options.markers.push_back({k, *p.event.at, coordination::toString(p.event.type)});
    }
  }
  save((fs::path(out_dir) / "spacetime_after.svg").string(),
       io::renderSpaceTimeSvg(map, kin, final_joined,
                              run.conflicts_after.empty() ? run.conflicts_after : joined_conflicts, after_options),
       written);
  for (std::size_t e = 0; e < run.played.size(); ++e) {
    const auto& p = run.played[e];
    const auto hit_conflicts = detector.detect(p.hit, p.closures);
    io::SpaceTimeOptions options = spaceTimeOptions(
        session, run, p.hit,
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
  return written;
}

}  // namespace rail_planner::session
