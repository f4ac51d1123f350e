// plan.json: exact round trip, the schema's keys, and reader errors that name
// the key path.
#include "rail_planner/io/plan_json.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <set>
#include <sstream>

#include <unistd.h>

#include <nlohmann/json.hpp>

#include "rail_planner/common/config_error.hpp"
#include "rail_planner/validation/validator.hpp"
#include "fixtures/track_fixtures.hpp"

namespace rail_planner::io {
namespace {

using common::kInfiniteTime;

// 11 —10 m— 12 —10 m— 13
track::TrackMap lineMap() { return test::lineMap({0, 10, 20}, 11, "M.W"); }

PlanDocument samplePlan() {
  PlanDocument plan;
  plan.config = "config/line.yaml";
  plan.kinematics.straight_speed_mps = 1.0;
  plan.kinematics.turn_speed_mps = 0.5;
  plan.kinematics.station_zone_m = 1.0;
  plan.kinematics.robot_length_m = 1.0;
  plan.kinematics.max_robots_per_segment = 3;
  plan.kinematics.turn_angle_deg = 45.0;

  PlannedRobot a;
  a.status = PlanRobotStatus::Success;
  a.itinerary.robot = 4;
  a.itinerary.priority = 2;
  a.itinerary.visits = {{0, 0.1 + 0.2, 1.3}, {1, 9.3, 11.3}, {2, 19.3, kInfiniteTime}};
  a.itinerary.departure = 1.3;
  a.itinerary.arrival = 20.3;
  a.itinerary.travel_time = 20.0;
  a.itinerary.waiting = 1e-7;
  a.itinerary.distance_m = 20.0;
  a.itinerary.weighted_distance = 23.456789012345678;
  a.itinerary.turns = 0;
  PlannedRobot b;
  b.status = PlanRobotStatus::NoRoute;
  b.itinerary.robot = 7;
  b.itinerary.priority = 1;
  plan.robots = {a, b};

  timing::Closure station;
  station.resource = timing::Closure::Resource::Station;
  station.index = 1;
  station.from = 30.0;
  station.cause = 9;
  timing::Closure segment;
  segment.resource = timing::Closure::Resource::Segment;
  segment.index = 1;
  segment.from = 5.5;
  segment.until = 60.25;
  plan.closures = {station, segment};
  return plan;
}

std::string write(const PlanDocument& plan, const track::TrackMap& map) {
  std::ostringstream out;
  writePlanJson(out, plan, map);
  return out.str();
}

TEST(PlanJsonTest, RoundTripIsExact) {
  const auto map = lineMap();
  const PlanDocument plan = samplePlan();
  const std::string text = write(plan, map);
  const PlanDocument back = parsePlanJson(text, "plan.json", map);

  EXPECT_EQ(back.config, plan.config);
  EXPECT_EQ(back.kinematics.straight_speed_mps, 1.0);
  EXPECT_EQ(back.kinematics.turn_speed_mps, 0.5);
  EXPECT_EQ(back.kinematics.station_zone_m, 1.0);
  EXPECT_EQ(back.kinematics.robot_length_m, 1.0);
  EXPECT_EQ(back.kinematics.max_robots_per_segment, 3);
  EXPECT_EQ(back.kinematics.turn_angle_deg, 45.0);
  ASSERT_EQ(back.robots.size(), 2u);
  for (std::size_t r = 0; r < 2; ++r) {
    const auto& x = plan.robots[r];
    const auto& y = back.robots[r];
    EXPECT_EQ(y.status, x.status);
    EXPECT_EQ(y.itinerary.robot, x.itinerary.robot);
    EXPECT_EQ(y.itinerary.priority, x.itinerary.priority);
    ASSERT_EQ(y.itinerary.visits.size(), x.itinerary.visits.size());
    for (std::size_t v = 0; v < x.itinerary.visits.size(); ++v) {
      EXPECT_EQ(y.itinerary.visits[v].station, x.itinerary.visits[v].station);
      EXPECT_EQ(y.itinerary.visits[v].t_in, x.itinerary.visits[v].t_in);  // bit for bit
      EXPECT_EQ(y.itinerary.visits[v].t_out, x.itinerary.visits[v].t_out);
    }
    EXPECT_EQ(y.itinerary.distance_m, x.itinerary.distance_m);
    EXPECT_EQ(y.itinerary.weighted_distance, x.itinerary.weighted_distance);
    EXPECT_EQ(y.itinerary.travel_time, x.itinerary.travel_time);
    EXPECT_EQ(y.itinerary.waiting, x.itinerary.waiting);
    EXPECT_EQ(y.itinerary.turns, x.itinerary.turns);
  }
  // Derived on reading: departure = visits[0].t_out, arrival = t_in(goal) + t_e.
  EXPECT_EQ(back.robots[0].itinerary.departure, 1.3);
  EXPECT_DOUBLE_EQ(back.robots[0].itinerary.arrival, 20.3);
  ASSERT_EQ(back.closures.size(), 2u);
  EXPECT_EQ(back.closures[0].resource, timing::Closure::Resource::Station);
  EXPECT_EQ(back.closures[0].index, 1u);
  EXPECT_EQ(back.closures[0].from, 30.0);
  EXPECT_EQ(back.closures[0].until, kInfiniteTime);
  EXPECT_EQ(back.closures[0].cause, 9);
  EXPECT_EQ(back.closures[1].resource, timing::Closure::Resource::Segment);
  EXPECT_EQ(back.closures[1].index, 1u);
  EXPECT_EQ(back.closures[1].until, 60.25);
  EXPECT_EQ(back.closures[1].cause, -1);
  // Writing what was read gives the same text.
  EXPECT_EQ(write(back, map), text);
}

TEST(PlanJsonTest, WritesTheSchemaKeysWithUserStationIds) {
  const auto map = lineMap();
  const auto json = nlohmann::json::parse(write(samplePlan(), map));
  const auto keys = [](const nlohmann::json& object) {
    std::set<std::string> out;
    for (const auto& item : object.items()) out.insert(item.key());
    return out;
  };
  EXPECT_EQ(keys(json), (std::set<std::string>{"config", "kinematics", "robots", "closures"}));
  EXPECT_EQ(keys(json["kinematics"]), (std::set<std::string>{"v_s", "v_g", "L_n", "L_a",
                                                             "max_robots_per_segment",
                                                             "turn_angle_deg"}));
  const auto& robot = json["robots"][0];
  EXPECT_EQ(keys(robot), (std::set<std::string>{"id", "priority", "status", "visits", "distance",
                                                "weighted_distance", "time", "waiting", "turns"}));
  EXPECT_EQ(keys(robot["visits"][0]), (std::set<std::string>{"station", "t_in", "t_out"}));
  EXPECT_EQ(robot["visits"][0]["station"], 11);
  EXPECT_EQ(robot["visits"][2]["station"], 13);
  EXPECT_TRUE(robot["visits"][2]["t_out"].is_null());
  EXPECT_TRUE(json["robots"][1]["visits"].empty());
  EXPECT_EQ(json["closures"][0]["kind"], "station");
  EXPECT_EQ(json["closures"][0]["station"], 12);
  EXPECT_TRUE(json["closures"][0]["until_t"].is_null());
  EXPECT_EQ(json["closures"][1]["kind"], "segment");
  EXPECT_EQ(json["closures"][1]["from"], 12);
  EXPECT_EQ(json["closures"][1]["to"], 13);
  EXPECT_TRUE(json["closures"][1]["cause"].is_null());
}

TEST(PlanJsonTest, EachVisitNamesTheVisitBeforeItAtItsStation) {
  // The pass order (issue 15): robot 5 stands at 11 first, robot 4 starts
  // there after it; robot 5 comes into 12 after robot 4 passed it.
  const auto map = lineMap();
  PlanDocument plan = samplePlan();
  PlannedRobot c;
  c.status = PlanRobotStatus::Success;
  c.itinerary.robot = 5;
  c.itinerary.priority = 3;
  c.itinerary.visits = {{0, 0.0, 0.2}, {1, 12.0, kInfiniteTime}};
  plan.robots.push_back(c);
  const auto json = nlohmann::json::parse(write(plan, map));
  const auto& four = json["robots"][0]["visits"];
  const auto& five = json["robots"][2]["visits"];
  // At 11 robot 5 stood first (t_in 0.0), robot 4 came in after it.
  EXPECT_FALSE(five[0].contains("after"));
  EXPECT_EQ(four[0]["after"], (nlohmann::json{{"robot", 5}, {"visit", 0}}));
  EXPECT_FALSE(four[1].contains("after"));
  EXPECT_EQ(five[1]["after"], (nlohmann::json{{"robot", 4}, {"visit", 1}}));
  EXPECT_FALSE(four[2].contains("after"));
  // Read back and written again: the same text (the order comes from the times).
  EXPECT_EQ(write(parsePlanJson(write(plan, map), "plan.json", map), map), write(plan, map));
}

TEST(PlanJsonTest, WriterRejectsNonFiniteTimes) {
  const auto map = lineMap();
  PlanDocument plan = samplePlan();
  plan.robots[0].itinerary.visits[1].t_in = kInfiniteTime;
  std::ostringstream out;
  EXPECT_THROW(writePlanJson(out, plan, map), std::invalid_argument);
  plan = samplePlan();
  plan.robots[0].itinerary.visits[1].station = 99;
  EXPECT_THROW(writePlanJson(out, plan, map), std::invalid_argument);
}

/// The problems of a ConfigError as "key: message" lines.
std::vector<std::string> problemsOf(const std::string& text, const track::TrackMap& map) {
  try {
    parsePlanJson(text, "bad.json", map);
  } catch (const common::ConfigError& error) {
    std::vector<std::string> out;
    for (const auto& p : error.problems()) out.push_back(p.key_path + ": " + p.message);
    return out;
  }
  ADD_FAILURE() << "no ConfigError for:\n" << text;
  return {};
}

/// samplePlan()'s JSON with one edit applied.
std::string edited(const std::function<void(nlohmann::json&)>& edit) {
  auto json = nlohmann::json::parse(write(samplePlan(), lineMap()));
  edit(json);
  return json.dump();
}

TEST(PlanJsonTest, ReaderNamesTheKeyPath) {
  const auto map = lineMap();
  using Lines = std::vector<std::string>;
  EXPECT_EQ(problemsOf(edited([](auto& j) { j["robots"][0]["visits"][1]["station"] = 999; }), map),
            Lines{"robots[0].visits[1].station: unknown station id 999"});
  EXPECT_EQ(problemsOf(edited([](auto& j) { j["robots"][0]["visits"][2]["t_in"] = "soon"; }), map),
            Lines{"robots[0].visits[2].t_in: expected a number, got a string"});
  EXPECT_EQ(problemsOf(edited([](auto& j) { j["robots"][0]["visits"][0].erase("t_out"); }), map),
            Lines{"robots[0].visits[0].t_out: missing required key"});
  EXPECT_EQ(problemsOf(edited([](auto& j) { j["kinematics"].erase("v_g"); }), map),
            Lines{"kinematics.v_g: missing required key"});
  EXPECT_EQ(problemsOf(edited([](auto& j) { j["kinematics"]["max_robots_per_segment"] = 2.5; }), map),
            Lines{"kinematics.max_robots_per_segment: expected an integer, got a number"});
  EXPECT_EQ(problemsOf(edited([](auto& j) { j["kinematics"]["v_s"] = -1; }), map),
            Lines{"kinematics: v_s must be a finite number > 0, got -1"});
  EXPECT_EQ(problemsOf(edited([](auto& j) { j["robots"][1]["id"] = 4; }), map),
            Lines{"robots[1].id: duplicate robot id 4"});
  EXPECT_EQ(problemsOf(edited([](auto& j) { j["robots"][1]["turns"] = nullptr; }), map),
            Lines{"robots[1].turns: expected an integer, got a null"});
  EXPECT_EQ(problemsOf(edited([](auto& j) { j["robots"] = nlohmann::json::object(); }), map),
            Lines{"robots: expected an array, got an object"});
  EXPECT_EQ(problemsOf(edited([](auto& j) { j.erase("config"); }), map),
            Lines{"config: missing required key"});
  EXPECT_EQ(problemsOf(edited([](auto& j) { j["closures"][0]["kind"] = "aisle"; }), map),
            Lines{"closures[0].kind: expected \"station\" or \"segment\", got \"aisle\""});
  EXPECT_EQ(problemsOf(edited([](auto& j) { j["closures"][1]["from"] = 11; }), map),
            Lines{"closures[1]: stations 11 and 13 are not joined by a segment"});
  EXPECT_EQ(problemsOf(edited([](auto& j) { j["closures"][1]["until_t"] = 1.0; }), map),
            Lines{"closures[1].until_t: until_t is before from_t"});
  EXPECT_EQ(problemsOf("[1, 2]", map), Lines{": expected an object at the top level, got an array"});
}

TEST(PlanJsonTest, ReaderReportsEveryProblemAtOnce) {
  const auto map = lineMap();
  const auto problems = problemsOf(edited([](auto& j) {
                                     j["robots"][0]["visits"][0]["station"] = 5;
                                     j["robots"][0]["visits"][1]["t_out"] = true;
                                     j["robots"][1].erase("status");
                                   }),
                                   map);
  EXPECT_EQ(problems, (std::vector<std::string>{
                          "robots[0].visits[0].station: unknown station id 5",
                          "robots[0].visits[1].t_out: expected a number or null, got a boolean",
                          "robots[1].status: missing required key"}));
}

TEST(PlanJsonTest, TheStatusSetReasonAndGoalRoundTrip) {
  const auto map = lineMap();
  PlanDocument plan = samplePlan();
  PlannedRobot held;
  held.status = PlanRobotStatus::Held;
  held.reason = "goal_blocked";
  held.goal = 2;
  held.itinerary.robot = 9;
  held.itinerary.priority = 3;
  held.itinerary.visits = {{0, 0.0, kInfiniteTime}};
  plan.robots.push_back(held);
  plan.robots[0].goal = 2;  // its visits end there: not written
  const std::string text = write(plan, map);
  const auto json = nlohmann::json::parse(text);
  EXPECT_FALSE(json["robots"][0].contains("goal"));
  EXPECT_FALSE(json["robots"][0].contains("reason"));
  EXPECT_EQ(json["robots"][2]["status"], "held");
  EXPECT_EQ(json["robots"][2]["reason"], "goal_blocked");
  EXPECT_EQ(json["robots"][2]["goal"], 13);  // the user's station id
  const PlanDocument back = parsePlanJson(text, "plan.json", map);
  EXPECT_EQ(back.robots[2].status, PlanRobotStatus::Held);
  EXPECT_EQ(back.robots[2].reason, "goal_blocked");
  EXPECT_EQ(back.robots[2].goal, 2u);
  EXPECT_EQ(back.robots[0].goal, common::kNoStation);
  EXPECT_EQ(write(back, map), text);
}

TEST(PlanJsonTest, StatusesOutsideTheSetAreRefusedOlderSpellingsRead) {
  const auto map = lineMap();
  EXPECT_EQ(problemsOf(edited([](auto& j) { j["robots"][0]["status"] = "time_limit"; }), map),
            std::vector<std::string>{"robots[0].status: unknown status \"time_limit\" (expected success, "
                                     "held, no_route, faulted or stranded)"});
  EXPECT_EQ(problemsOf(edited([](auto& j) { j["robots"][1]["goal"] = 42; }), map),
            std::vector<std::string>{"robots[1].goal: unknown station id 42"});
  // The planner's words, as `fleet` and `mapf` wrote them before the set.
  const auto old = parsePlanJson(edited([](auto& j) {
                                   j["robots"][0]["status"] = "window_infeasible";
                                   j["robots"][1]["status"] = "no_path";
                                 }),
                                 "old.json", map);
  EXPECT_EQ(old.robots[0].status, PlanRobotStatus::Held);
  EXPECT_EQ(old.robots[0].reason, "window_infeasible");
  EXPECT_EQ(old.robots[1].status, PlanRobotStatus::NoRoute);
  EXPECT_EQ(old.robots[1].reason, "");
}

TEST(PlanStatusTest, EveryOutcomeMapsOntoTheSet) {
  using planning::PlanStatus;
  EXPECT_EQ(planStatus(PlanStatus::Success).status, PlanRobotStatus::Success);
  EXPECT_EQ(planStatus(PlanStatus::NoPath).status, PlanRobotStatus::NoRoute);
  for (const auto failed : {PlanStatus::GoalBlocked, PlanStatus::StartBlocked, PlanStatus::WindowInfeasible,
                            PlanStatus::Timeout, PlanStatus::Interrupted}) {
    const auto outcome = planStatus(failed);
    EXPECT_EQ(outcome.status, PlanRobotStatus::Held);
    EXPECT_EQ(outcome.reason, planning::toString(failed));
    // Read back, the planner's word gives the same outcome.
    const auto read = parsePlanStatus(planning::toString(failed));
    ASSERT_TRUE(read);
    EXPECT_EQ(read->status, PlanRobotStatus::Held);
  }
  using coordination::RobotStatus;
  EXPECT_EQ(planStatus(RobotStatus::Planned).status, PlanRobotStatus::Success);
  EXPECT_EQ(planStatus(RobotStatus::Held).status, PlanRobotStatus::Held);
  EXPECT_EQ(planStatus(RobotStatus::Faulted).status, PlanRobotStatus::Faulted);
  EXPECT_EQ(planStatus(RobotStatus::Stranded).status, PlanRobotStatus::Stranded);
  EXPECT_EQ(planStatus(RobotStatus::NoRoute).status, PlanRobotStatus::NoRoute);
  // The coordinator's spellings are the file's (plan.json of `plan` unchanged).
  for (const auto s : {RobotStatus::Held, RobotStatus::Faulted, RobotStatus::Stranded, RobotStatus::NoRoute}) {
    EXPECT_STREQ(toString(planStatus(s).status), coordination::toString(s));
  }
  EXPECT_FALSE(parsePlanStatus("time_limit"));
  EXPECT_FALSE(parsePlanStatus("Success"));
}

TEST(PlanJsonTest, ClosureCauseMayBeOmitted) {
  const auto map = lineMap();
  const auto plan = parsePlanJson(edited([](auto& j) { j["closures"][0].erase("cause"); }), "x", map);
  EXPECT_EQ(plan.closures[0].cause, -1);
}

TEST(PlanJsonTest, UnknownKeysAreIgnored) {
  const auto map = lineMap();
  const auto plan = parsePlanJson(edited([](auto& j) {
                                    j["fleet"] = {{"makespan", 20.3}};
                                    j["robots"][0]["arrival"] = 20.3;
                                  }),
                                  "x", map);
  EXPECT_EQ(plan.robots.size(), 2u);
}

TEST(PlanJsonTest, SyntaxErrorGivesLineAndColumn) {
  const auto map = lineMap();
  try {
    parsePlanJson("{\n  \"config\": \"x\",\n  \"robots\": [,]\n}\n", "broken.json", map);
    FAIL() << "no ConfigError";
  } catch (const common::ConfigError& error) {
    ASSERT_EQ(error.problems().size(), 1u);
    EXPECT_EQ(error.problems()[0].line, 3);
    EXPECT_EQ(error.problems()[0].column, 14);  // the comma
    EXPECT_EQ(std::string(error.what()).rfind("broken.json:3:14: invalid JSON", 0), 0u) << error.what();
  }
}

TEST(PlanJsonTest, ReadsFilesAndValidatesThem) {
  const auto map = lineMap();
  const auto path = std::filesystem::temp_directory_path() /
                    ("rail_planner_plan_json_test_" + std::to_string(::getpid()) + ".json");
  {
    std::ofstream out(path);
    writePlanJson(out, samplePlan(), map);
  }
  const PlanDocument plan = readPlanJson(path.string(), map);
  std::filesystem::remove(path);
  std::vector<timing::Itinerary> itineraries;
  for (const auto& robot : plan.robots) itineraries.push_back(robot.itinerary);
  // The sample robot passes 12 during [9.3, 11.3]; the closure of 12 starts at 30
  // and that of 12-13 during [5.5, 60.25) meets its occupancy [10.3, 20.3].
  const auto report = validation::validate(map, plan.kinematics, itineraries, plan.closures);
  ASSERT_EQ(report.violations.size(), 1u) << report.summary();
  EXPECT_EQ(report.violations[0].kind, validation::ViolationKind::Closure);
  EXPECT_EQ(report.violations[0].from_id, 12);
  EXPECT_THROW(readPlanJson(path.string(), map), common::ConfigError);  // gone now
}

}  // namespace
}  // namespace rail_planner::io
