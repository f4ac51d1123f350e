#include "rail_planner/tasks/task_loader.hpp"

#include <map>
#include <set>
#include <sstream>

#include "common/yaml_reader.hpp"
#include "common/problem_collector.hpp"
#include "common/text_file.hpp"

namespace rail_planner::tasks {
namespace {

using common::yaml::Entry;
using common::yaml::Fields;
using common::yaml::indexed;
using common::yaml::lineOf;
using common::yaml::Reader;

std::string number(double value) {
  std::ostringstream out;
  out << value;
  return out.str();
}

/// Reports "first on line N" duplicates of a key value; true when `value` is new.
template <typename Key>
bool firstOf(Reader& reader, std::map<Key, int>& seen, const Key& value, const Fields& fields,
             const char* key, const std::string& what) {
  const YAML::Mark mark = fields.markOf(key);
  const auto [it, inserted] = seen.emplace(value, lineOf(mark));
  if (!inserted) {
    reader.report(fields.pathOf(key), mark,
                  "duplicate " + what + " (first on line " + std::to_string(it->second) + ")");
  }
  return inserted;
}

/// The workshop station with id `id`, of `kind` when given; reported otherwise.
std::optional<common::StationIndex> stationOf(Reader& reader, const track::TrackMap& map,
                                              const Fields& fields, const char* key, long long id,
                                              std::optional<track::StationKind> kind) {
  const auto index = map.findStation(static_cast<common::StationId>(id));
  if (!index) {
    reader.report(fields.pathOf(key), fields.markOf(key),
                  "the workshop has no station " + std::to_string(id));
    return std::nullopt;
  }
  if (kind && map.station(*index).kind != *kind) {
    reader.report(fields.pathOf(key), fields.markOf(key),
                  "station " + std::to_string(id) + " is a " +
                      track::toString(map.station(*index).kind) + ", not a " +
                      track::toString(*kind));
    return std::nullopt;
  }
  return index;
}

/// Reads `materials:`; returns every name given (a material with another
/// problem still counts, so that references to it are not reported too).
std::set<std::string> readMaterials(Reader& reader, const Fields& top, std::vector<Material>& materials) {
  std::set<std::string> names;
  const auto items = reader.list(top, "materials");
  if (!items) return names;
  if (items->empty()) reader.report("materials", top.markOf("materials"), "no materials given");
  std::map<std::string, int> seen;
  for (std::size_t i = 0; i < items->size(); ++i) {
    const auto fields =
        reader.fields((*items)[i], top.markOf("materials"), indexed("materials", i),
                      {"name", "unit_kg"}, {});
    if (!fields) continue;
    const std::size_t before = reader.problemCount();
    const auto name = reader.nonEmptyString(*fields, "name");
    const auto unit_kg = reader.number(*fields, "unit_kg");
    if (name) {
      firstOf(reader, seen, *name, *fields, "name", "material \"" + *name + "\"");
      names.insert(*name);
    }
    if (unit_kg && *unit_kg <= 0.0) {
      reader.report(fields->pathOf("unit_kg"), fields->markOf("unit_kg"),
                    "unit_kg must be > 0, got " + number(*unit_kg));
    }
    if (reader.problemCount() == before) materials.push_back({*name, *unit_kg});
  }
  return names;
}

void readDepots(Reader& reader, const Fields& top, const track::TrackMap& map,
                const std::set<std::string>& material_names, std::vector<Depot>& depots) {
  const auto items = reader.list(top, "depots");
  if (!items) return;
  if (items->empty()) reader.report("depots", top.markOf("depots"), "no depots given");
  std::map<long long, int> seen;
  for (std::size_t i = 0; i < items->size(); ++i) {
    const std::string path = indexed("depots", i);
    const auto fields = reader.fields((*items)[i], top.markOf("depots"), path, {"station", "stocks"}, {});
    if (!fields) continue;
    const std::size_t before = reader.problemCount();
    Depot depot;
    if (const auto id = reader.integer<long long>(*fields, "station")) {
      if (firstOf(reader, seen, *id, *fields, "station", "depot station " + std::to_string(*id))) {
        const auto index =
            stationOf(reader, map, *fields, "station", *id, track::StationKind::MaterialStation);
        if (index) depot.station = *index;
      }
    }
    if (const auto stocks = reader.list(*fields, "stocks")) {
      if (stocks->empty()) {
        reader.report(fields->pathOf("stocks"), fields->markOf("stocks"), "a depot stocks at least one material");
      }
      std::set<std::string> listed;
      for (std::size_t k = 0; k < stocks->size(); ++k) {
        const std::string item_path = indexed(fields->pathOf("stocks"), k);
        const auto name = reader.stringItem((*stocks)[k], item_path);
        if (!name) continue;
        if (material_names.count(*name) == 0) {
          reader.report(item_path, (*stocks)[k].Mark(), "unknown material \"" + common::yaml::shortened(*name) + "\"");
        } else if (!listed.insert(*name).second) {
          reader.report(item_path, (*stocks)[k].Mark(), "material \"" + *name + "\" listed twice");
        } else {
          depot.stocks.push_back(*name);
        }
      }
    }
    if (reader.problemCount() == before) depots.push_back(std::move(depot));
  }
}

void readRobots(Reader& reader, const Fields& top, const track::WorkshopConfig& workshop,
                std::vector<DeliveryRobot>& robots) {
  const auto items = reader.list(top, "robots");
  if (!items) return;
  if (items->empty()) reader.report("robots", top.markOf("robots"), "no robots given");
  std::map<long long, int> seen;
  std::map<common::StationIndex, common::RobotId> home_of;
  for (std::size_t i = 0; i < items->size(); ++i) {
    const auto fields = reader.fields((*items)[i], top.markOf("robots"), indexed("robots", i),
                                      {"robot"}, {"payload_kg", "home"});
    if (!fields) continue;
    const std::size_t before = reader.problemCount();
    const auto id = reader.integer<long long>(*fields, "robot");
    const auto payload = reader.number(*fields, "payload_kg");
    const auto home = reader.integer<long long>(*fields, "home");
    const track::RobotSpec* spec = nullptr;
    if (id && firstOf(reader, seen, *id, *fields, "robot", "robot " + std::to_string(*id))) {
      for (const track::RobotSpec& s : workshop.fleet) {
        if (s.id == *id) spec = &s;
      }
      if (spec == nullptr) {
        reader.report(fields->pathOf("robot"), fields->markOf("robot"),
                      "the workshop's fleet has no robot " + std::to_string(*id));
      }
    }
    if (payload && *payload <= 0.0) {
      reader.report(fields->pathOf("payload_kg"), fields->markOf("payload_kg"),
                    "payload_kg must be > 0, got " + number(*payload));
    }
    if (spec != nullptr && !fields->has("payload_kg") && spec->payload_kg <= 0.0) {
      reader.report(fields->pathOf("payload_kg"), fields->mark(),
                    "missing: the workshop gives robot " + std::to_string(*id) + " no payload_kg");
    }
    if (spec == nullptr) continue;
    DeliveryRobot robot;
    robot.start = *workshop.track.findStation(spec->home);
    robot.home = robot.start;
    if (home) {
      const auto index = stationOf(reader, workshop.track, *fields, "home", *home, std::nullopt);
      if (!index) continue;
      robot.home = *index;
    }
    const auto [it, inserted] = home_of.emplace(robot.home, spec->id);
    if (!inserted) {
      reader.report(fields->pathOf("home"), fields->markOf("home"),
                    "station " + std::to_string(workshop.track.station(robot.home).id) +
                        " is already the home of robot " + std::to_string(it->second) +
                        " (robots park at their homes: give each its own)");
    }
    if (reader.problemCount() != before) continue;
    robot.id = spec->id;
    robot.priority = spec->priority;
    robot.name = spec->name;
    robot.payload_kg = payload.value_or(spec->payload_kg);
    robots.push_back(std::move(robot));
  }
}

void readDwell(Reader& reader, const Fields& top, Dwell& dwell) {
  const Entry* entry = top.find("dwell");
  if (entry == nullptr) return;
  const auto fields = reader.fields(entry->value, entry->key_mark, "dwell", {"load_s", "unload_s"}, {});
  if (!fields) return;
  for (const auto& [key, out] : {std::pair{"load_s", &dwell.load_s}, std::pair{"unload_s", &dwell.unload_s}}) {
    const auto value = reader.number(*fields, key);
    if (value && *value < 0.0) {
      reader.report(fields->pathOf(key), fields->markOf(key), std::string(key) + " must be >= 0, got " + number(*value));
    } else if (value) {
      *out = *value;
    }
  }
}

void readNotifications(Reader& reader, const Fields& top, const track::TrackMap& map,
                       const std::set<std::string>& material_names,
                       const std::set<std::string>& stocked, std::vector<Notification>& out) {
  const auto items = reader.list(top, "notifications");
  if (!items) return;
  std::map<long long, int> seen;
  for (std::size_t i = 0; i < items->size(); ++i) {
    const auto fields = reader.fields((*items)[i], top.markOf("notifications"), indexed("notifications", i),
                                      {"id", "workstation", "material", "quantity", "release_s"}, {"due_s"});
    if (!fields) continue;
    const std::size_t before = reader.problemCount();
    Notification n;
    if (const auto id = reader.integer<long long>(*fields, "id")) {
      firstOf(reader, seen, *id, *fields, "id", "notification id " + std::to_string(*id));
      n.id = *id;
    }
    if (const auto ws = reader.integer<long long>(*fields, "workstation")) {
      const auto index = stationOf(reader, map, *fields, "workstation", *ws, track::StationKind::Workstation);
      if (index) n.workstation = *index;
    }
    if (const auto material = reader.nonEmptyString(*fields, "material")) {
      if (material_names.count(*material) == 0) {
        reader.report(fields->pathOf("material"), fields->markOf("material"),
                      "unknown material \"" + common::yaml::shortened(*material) + "\"");
      } else if (stocked.count(*material) == 0) {
        reader.report(fields->pathOf("material"), fields->markOf("material"),
                      "no depot stocks \"" + *material + "\"");
      }
      n.material = *material;
    }
    if (const auto quantity = reader.integer<long long>(*fields, "quantity")) {
      if (*quantity < 1 || *quantity > 1000000) {
        reader.report(fields->pathOf("quantity"), fields->markOf("quantity"),
                      "quantity must be in [1, 1000000] units, got " + std::to_string(*quantity));
      }
      n.quantity = static_cast<int>(*quantity);
    }
    if (const auto release = reader.number(*fields, "release_s")) {
      if (*release < 0.0) {
        reader.report(fields->pathOf("release_s"), fields->markOf("release_s"),
                      "release_s must be >= 0, got " + number(*release));
      }
      n.release_s = *release;
    }
    if (const auto due = reader.number(*fields, "due_s")) {
      if (*due < n.release_s) {
        reader.report(fields->pathOf("due_s"), fields->markOf("due_s"),
                      "due_s " + number(*due) + " is before release_s " + number(n.release_s));
      }
      n.due_s = *due;
    }
    if (reader.problemCount() == before) out.push_back(std::move(n));
  }
}

}  // namespace

TaskConfig parseTaskConfig(const std::string& yaml_text, const std::string& file_name_for_messages,
                           const track::WorkshopConfig& workshop) {
  common::ProblemCollector problems(file_name_for_messages);
  Reader reader(problems);
  TaskConfig config;
  config.source_file = file_name_for_messages;
  const std::optional<YAML::Node> root = common::yaml::parseDocument(yaml_text, problems);
  if (root && root->IsNull()) {
    reader.report("", YAML::Mark::null_mark(), "the file is empty: expected materials, depots, robots and dwell");
  } else if (root) {
    const auto top = reader.fields(*root, YAML::Mark::null_mark(), "", {"materials", "depots", "robots", "dwell"},
                                   {"notifications"});
    if (top) {
      DeliverySetup& setup = config.setup;
      const std::set<std::string> names = readMaterials(reader, *top, setup.materials);
      readDepots(reader, *top, workshop.track, names, setup.depots);
      std::set<std::string> stocked;
      for (const Depot& d : setup.depots) stocked.insert(d.stocks.begin(), d.stocks.end());
      readRobots(reader, *top, workshop, setup.robots);
      readDwell(reader, *top, setup.dwell);
      readNotifications(reader, *top, workshop.track, names, stocked, config.notifications);
    }
  }
  problems.throwIfAny();
  return config;
}

TaskConfig loadTaskConfig(const std::string& path, const track::WorkshopConfig& workshop) {
  return parseTaskConfig(common::readTextFile(path), path, workshop);
}

}  // namespace rail_planner::tasks
