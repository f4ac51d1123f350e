#include "rail_planner/track/workshop_loader.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <string>

#include "track/loader_test_helpers.hpp"

namespace rail_planner::track {
namespace {

using test::configErrorOf;
using test::expectProblem;

const char* const kFile = "cfg/test.yaml";

common::ConfigError errorOf(const std::string& yaml) {
  return configErrorOf([&] { parseWorkshopConfig(yaml, kFile); });
}

// Line numbers in the tests below count from the first line of each text.
const char* const kExplicit = R"(name: small
kinematics: {v_s: 1.0, v_g: 0.5, L_n: 2.0, L_a: 1.0, max_robots_per_segment: 4, turn_angle_deg: 30}
track:
  stations:
    - {id: 1, kind: material_station, x: 0.0, y: 0.0, name: M1}
    - {id: 2, kind: junction, x: 5.0, y: 0.0}
    - {id: 3, kind: workstation, x: 5.0, y: 5.0}
  segments:
    - {from: 1, to: 2}
    - {from: 2, to: 3, length_m: 12.5}
fleet:
  - {id: 7, home: 1, priority: 1}
  - {id: 8, home: 3, priority: 2, payload_kg: 30, name: carrier}
)";

TEST(WorkshopLoaderTest, LoadsExplicitForm) {
  const WorkshopConfig config = parseWorkshopConfig(kExplicit, kFile);
  EXPECT_EQ(config.name, "small");
  EXPECT_EQ(config.source_file, kFile);
  EXPECT_DOUBLE_EQ(config.kinematics.straight_speed_mps, 1.0);
  EXPECT_DOUBLE_EQ(config.kinematics.turn_speed_mps, 0.5);
  EXPECT_DOUBLE_EQ(config.kinematics.station_zone_m, 2.0);
  EXPECT_DOUBLE_EQ(config.kinematics.robot_length_m, 1.0);
  EXPECT_EQ(config.kinematics.max_robots_per_segment, 4);
  EXPECT_DOUBLE_EQ(config.kinematics.turn_angle_deg, 30.0);

  ASSERT_EQ(config.track.stationCount(), 3u);
  ASSERT_EQ(config.track.segmentCount(), 2u);
  const Station& m1 = config.track.station(config.track.indexOf(1));
  EXPECT_EQ(m1.kind, StationKind::MaterialStation);
  EXPECT_EQ(m1.name, "M1");
  EXPECT_EQ(config.track.station(config.track.indexOf(3)).kind, StationKind::Workstation);
  EXPECT_EQ(config.track.station(config.track.indexOf(2)).name, "");
  EXPECT_DOUBLE_EQ(config.track.station(config.track.indexOf(3)).position_m.y(), 5.0);
  EXPECT_DOUBLE_EQ(config.track.segment(0).length_m, 5.0);   // from the positions
  EXPECT_DOUBLE_EQ(config.track.segment(1).length_m, 12.5);  // given

  ASSERT_EQ(config.fleet.size(), 2u);
  EXPECT_EQ(config.fleet[0].id, 7);
  EXPECT_EQ(config.fleet[0].home, 1);
  EXPECT_EQ(config.fleet[0].priority, 1);
  EXPECT_DOUBLE_EQ(config.fleet[0].payload_kg, 0.0);
  EXPECT_DOUBLE_EQ(config.fleet[1].payload_kg, 30.0);
  EXPECT_EQ(config.fleet[1].name, "carrier");
}

TEST(WorkshopLoaderTest, SegmentDirectionForwardIsOneWayFromFromToTo) {
  const WorkshopConfig config = parseWorkshopConfig(R"(kinematics: {v_s: 1, v_g: 0.5, L_n: 2, L_a: 1, max_robots_per_segment: 4, turn_angle_deg: 30}
track:
  stations:
    - {id: 1, kind: junction, x: 0, y: 0}
    - {id: 2, kind: junction, x: 5, y: 0}
    - {id: 3, kind: junction, x: 5, y: 5}
    - {id: 4, kind: junction, x: 0, y: 5}
  segments:
    - {from: 2, to: 1, direction: forward}
    - {from: 2, to: 3, direction: both}
    - {from: 3, to: 4}
)", kFile);
  const TrackMap& map = config.track;
  ASSERT_EQ(map.segmentCount(), 3u);
  EXPECT_EQ(map.oneWayCount(), 1u);
  EXPECT_EQ(map.segment(0).direction, SegmentDirection::Forward);
  EXPECT_EQ(map.segment(1).direction, SegmentDirection::Both);
  EXPECT_EQ(map.segment(2).direction, SegmentDirection::Both);  // the default
  const auto idx = [&](common::StationId id) { return map.indexOf(id); };
  EXPECT_TRUE(map.canDrive(idx(2), idx(1)));
  EXPECT_FALSE(map.canDrive(idx(1), idx(2)));
  EXPECT_TRUE(map.canDrive(idx(2), idx(3)));
  EXPECT_TRUE(map.canDrive(idx(3), idx(2)));
  EXPECT_FALSE(map.canDrive(idx(1), idx(3)));  // not joined at all
  // The adjacency still lists both ends (the track is there), flagged.
  ASSERT_EQ(map.neighbours(idx(1)).size(), 1u);
  EXPECT_FALSE(map.neighbours(idx(1))[0].drivable);
}

TEST(WorkshopLoaderTest, BadSegmentDirectionIsAnErrorWithItsLine) {
  const common::ConfigError error = errorOf(R"(kinematics: {v_s: 1, v_g: 0.5, L_n: 2, L_a: 1, max_robots_per_segment: 4, turn_angle_deg: 30}
track:
  stations:
    - {id: 1, kind: junction, x: 0, y: 0}
    - {id: 2, kind: junction, x: 5, y: 0}
    - {id: 3, kind: junction, x: 5, y: 5}
  segments:
    - {from: 1, to: 2, direction: backward}
    - {from: 2, to: 3, direction: Forward}
    - {from: 3, to: 1,
       direction: [forward]}
)");
  expectProblem(error, kFile, "track.segments[0].direction", 8,
                "direction must be both or forward, got 'backward'");
  expectProblem(error, kFile, "track.segments[1].direction", 9,
                "direction must be both or forward, got 'Forward'");
  expectProblem(error, kFile, "track.segments[2].direction", 11, "expected");
  EXPECT_EQ(error.problems().size(), 3u);
}

TEST(WorkshopLoaderTest, NameDefaultsToFileStemAndFleetIsOptional) {
  const WorkshopConfig config = parseWorkshopConfig(R"(kinematics: {v_s: 1, v_g: 0.5, L_n: 2, L_a: 1, max_robots_per_segment: 4, turn_angle_deg: 30}
track:
  stations: [{id: 1, kind: junction, x: 0, y: 0}, {id: 2, kind: junction, x: 3, y: 0}]
  segments: [{from: 1, to: 2}]
)",
                                                    "some/dir/plant_a.yaml");
  EXPECT_EQ(config.name, "plant_a");
  EXPECT_TRUE(config.fleet.empty());
  EXPECT_EQ(config.track.segmentCount(), 1u);
}

const char* const kRaster = R"(kinematics: {v_s: 1, v_g: 0.5, L_n: 2, L_a: 1, max_robots_per_segment: 4, turn_angle_deg: 30}
track:
  raster:
    cell_m: 5.0
    rows: |
      @@@@@@@
      @M...W@
      @.@@@.@
      @.....@
      @@@@@@@
fleet:
  - {id: 1, home: 9, priority: 1}
)";

TEST(WorkshopLoaderTest, LoadsRasterForm) {
  const WorkshopConfig config = parseWorkshopConfig(kRaster, kFile);
  // 5 + 2 + 5 track cells; a ring of 12 cells has 12 segments.
  ASSERT_EQ(config.track.stationCount(), 12u);
  EXPECT_EQ(config.track.segmentCount(), 12u);
  const Station& m = config.track.station(config.track.indexOf(9));  // row 1, col 1
  EXPECT_EQ(m.kind, StationKind::MaterialStation);
  EXPECT_EQ(m.name, "M1");
  EXPECT_DOUBLE_EQ(m.position_m.x(), 5.0);
  EXPECT_DOUBLE_EQ(m.position_m.y(), 5.0);
  const Station& w = config.track.station(config.track.indexOf(13));  // row 1, col 5
  EXPECT_EQ(w.kind, StationKind::Workstation);
  EXPECT_EQ(w.name, "W1");
  EXPECT_EQ(config.track.station(config.track.indexOf(27)).kind, StationKind::Junction);
  for (const Segment& segment : config.track.segments()) EXPECT_DOUBLE_EQ(segment.length_m, 5.0);
  ASSERT_EQ(config.fleet.size(), 1u);
  EXPECT_EQ(config.fleet[0].home, 9);
}

TEST(WorkshopLoaderTest, RasterRowsMayBeAListOfStrings) {
  const WorkshopConfig config = parseWorkshopConfig(R"(kinematics: {v_s: 1, v_g: 0.5, L_n: 2, L_a: 1, max_robots_per_segment: 4, turn_angle_deg: 30}
track:
  raster:
    cell_m: 4
    rows: ["M..", "#.W"]
)",
                                                    kFile);
  EXPECT_EQ(config.track.stationCount(), 5u);
  EXPECT_EQ(config.track.segmentCount(), 5u);  // 1-2, 2-3, 5-6, 2-5, 3-6
  EXPECT_EQ(config.track.station(config.track.indexOf(6)).kind, StationKind::Workstation);
}

TEST(WorkshopLoaderTest, RasterCharacterErrorPointsIntoTheBlock) {
  const common::ConfigError error = errorOf(R"(kinematics: {v_s: 1, v_g: 0.5, L_n: 2, L_a: 1, max_robots_per_segment: 4, turn_angle_deg: 30}
track:
  raster:
    cell_m: 5.0
    rows: |
      @@@@
      @.x@
      @..@
      @.@
)");
  expectProblem(error, kFile, "track.raster.rows", 7, "unknown raster character 'x'");
  expectProblem(error, kFile, "track.raster.rows", 9, "raster row 4 has 3 cells");
  // Column: 6 spaces of indentation, then the third character.
  for (const auto& problem : error.problems()) {
    if (problem.line == 7) {
      EXPECT_EQ(problem.column, 9);
    }
  }
}

TEST(WorkshopLoaderTest, RasterListRowErrorHasItsLine) {
  const common::ConfigError error = errorOf(R"(kinematics: {v_s: 1, v_g: 0.5, L_n: 2, L_a: 1, max_robots_per_segment: 4, turn_angle_deg: 30}
track:
  raster:
    cell_m: 5.0
    rows:
      - "M.."
      - "..?"
)");
  expectProblem(error, kFile, "track.raster.rows", 7, "unknown raster character '?'");
  EXPECT_EQ(error.problems().at(0).column, 12);
}

TEST(WorkshopLoaderTest, RasterCellShorterThanMinimumSegment) {
  const common::ConfigError error = errorOf(R"(kinematics: {v_s: 1, v_g: 0.5, L_n: 2, L_a: 1, max_robots_per_segment: 4, turn_angle_deg: 30}
track:
  raster:
    cell_m: 2.5
    rows: "M.W"
)");
  expectProblem(error, kFile, "track.raster.cell_m", 4, "shorter than L_a + L_n = 3");
}

TEST(WorkshopLoaderTest, RasterNonPositiveCell) {
  const common::ConfigError error = errorOf(R"(kinematics: {v_s: 1, v_g: 0.5, L_n: 2, L_a: 1, max_robots_per_segment: 4, turn_angle_deg: 30}
track:
  raster: {cell_m: 0, rows: "M.W"}
)");
  expectProblem(error, kFile, "track.raster.cell_m", 3, "cell_m must be > 0");
}

TEST(WorkshopLoaderTest, RasterMissingRowsAndUnknownKey) {
  const common::ConfigError error = errorOf(R"(kinematics: {v_s: 1, v_g: 0.5, L_n: 2, L_a: 1, max_robots_per_segment: 4, turn_angle_deg: 30}
track:
  raster:
    cell_m: 5
    cols: 3
)");
  expectProblem(error, kFile, "track.raster.rows", 4, "missing required key");
  expectProblem(error, kFile, "track.raster.cols", 5, "unknown key");
}

TEST(WorkshopLoaderTest, RasterWithoutTrackCells) {
  const common::ConfigError error = errorOf(R"(kinematics: {v_s: 1, v_g: 0.5, L_n: 2, L_a: 1, max_robots_per_segment: 4, turn_angle_deg: 30}
track:
  raster:
    cell_m: 5
    rows: |
      @@@
      @#@
)");
  expectProblem(error, kFile, "track.raster.rows", 6, "no track cell");
}

TEST(WorkshopLoaderTest, UnknownKeys) {
  const common::ConfigError error = errorOf(R"(name: x
kinematics: {v_s: 1, v_g: 0.5, L_n: 2, L_a: 1, max_robots_per_segment: 4, turn_angle_deg: 30, v_max: 3}
track:
  stations:
    - {id: 1, kind: junction, x: 0, y: 0}
    - {id: 2, kind: junction, x: 5, y: 0, colour: red}
  segments: [{from: 1, to: 2}]
planner: {}
)");
  expectProblem(error, kFile, "kinematics.v_max", 2, "unknown key");
  expectProblem(error, kFile, "track.stations[1].colour", 6, "unknown key (expected id, kind, x, y; optional name)");
  expectProblem(error, kFile, "planner", 8, "unknown key");
  EXPECT_EQ(error.problems().size(), 3u);
}

TEST(WorkshopLoaderTest, MissingRequiredKeys) {
  const common::ConfigError error = errorOf(R"(kinematics:
  v_s: 1
  v_g: 0.5
  L_n: 2
  max_robots_per_segment: 4
  turn_angle_deg: 30
fleet: []
)");
  expectProblem(error, kFile, "kinematics.L_a", 2, "missing required key");
  expectProblem(error, kFile, "track", 1, "missing required key");
}

TEST(WorkshopLoaderTest, MissingStationField) {
  const common::ConfigError error = errorOf(R"(kinematics: {v_s: 1, v_g: 0.5, L_n: 2, L_a: 1, max_robots_per_segment: 4, turn_angle_deg: 30}
track:
  stations:
    - {id: 1, kind: junction, x: 0, y: 0}
    - {id: 2, kind: junction, x: 5}
  segments: []
)");
  expectProblem(error, kFile, "track.stations[1].y", 5, "missing required key");
}

TEST(WorkshopLoaderTest, MissingSegmentsInExplicitForm) {
  const common::ConfigError error = errorOf(R"(kinematics: {v_s: 1, v_g: 0.5, L_n: 2, L_a: 1, max_robots_per_segment: 4, turn_angle_deg: 30}
track:
  stations: [{id: 1, kind: junction, x: 0, y: 0}]
)");
  expectProblem(error, kFile, "track.segments", 3, "missing required key");
}

TEST(WorkshopLoaderTest, WrongTypes) {
  const common::ConfigError error = errorOf(R"(name: [a, b]
kinematics: {v_s: fast, v_g: 0.5, L_n: 2, L_a: 1, max_robots_per_segment: 4.5, turn_angle_deg: 30}
track:
  stations:
    - {id: "1", kind: junction, x: 0, y: 0}
    - {id: 2, kind: junction, x: [5], y: 0}
    - {id: 3, kind: {a: 1}, x: 5, y: 5}
  segments: {from: 1, to: 2}
fleet: yes
)");
  expectProblem(error, kFile, "name", 1, "expected a string, got a list");
  expectProblem(error, kFile, "kinematics.v_s", 2, "expected a number, got \"fast\"");
  expectProblem(error, kFile, "kinematics.max_robots_per_segment", 2, "expected an integer, got \"4.5\"");
  expectProblem(error, kFile, "track.stations[0].id", 5, "expected an integer, got \"1\"");
  expectProblem(error, kFile, "track.stations[1].x", 6, "expected a number, got a list");
  expectProblem(error, kFile, "track.stations[2].kind", 7, "expected a string, got a mapping");
  expectProblem(error, kFile, "track.segments", 8, "expected a list, got a mapping");
  expectProblem(error, kFile, "fleet", 9, "expected a list");
}

TEST(WorkshopLoaderTest, NullValueIsAWrongTypeOnItsKeyLine) {
  const common::ConfigError error = errorOf(R"(kinematics:
  v_s:
  v_g: 0.5
  L_n: 2
  L_a: 1
  max_robots_per_segment: 4
  turn_angle_deg: 30
track: {raster: {cell_m: 5, rows: "M.W"}}
)");
  expectProblem(error, kFile, "kinematics.v_s", 2, "expected a number, got nothing");
}

TEST(WorkshopLoaderTest, NonFiniteNumber) {
  const common::ConfigError error = errorOf(R"(kinematics: {v_s: .inf, v_g: 0.5, L_n: 2, L_a: 1, max_robots_per_segment: 4, turn_angle_deg: 30}
track:
  stations: [{id: 1, kind: junction, x: .nan, y: 0}]
  segments: []
)");
  expectProblem(error, kFile, "kinematics.v_s", 1, "expected a finite number");
  expectProblem(error, kFile, "track.stations[0].x", 3, "expected a finite number");
}

TEST(WorkshopLoaderTest, UnknownStationKind) {
  const common::ConfigError error = errorOf(R"(kinematics: {v_s: 1, v_g: 0.5, L_n: 2, L_a: 1, max_robots_per_segment: 4, turn_angle_deg: 30}
track:
  stations:
    - {id: 1, kind: depot, x: 0, y: 0}
  segments: []
)");
  expectProblem(error, kFile, "track.stations[0].kind", 4, "unknown station kind \"depot\"");
}

TEST(WorkshopLoaderTest, DuplicateStationIdAndDuplicateKey) {
  const common::ConfigError error = errorOf(R"(kinematics: {v_s: 1, v_g: 0.5, L_n: 2, L_a: 1, max_robots_per_segment: 4, turn_angle_deg: 30}
track:
  stations:
    - {id: 1, kind: junction, x: 0, y: 0}
    - {id: 2, kind: junction, x: 5, y: 0}
    - {id: 1, kind: junction, x: 9, y: 0}
    - {id: 3, kind: junction, x: 9, x: 1, y: 0}
  segments: []
)");
  expectProblem(error, kFile, "track.stations[2].id", 6, "duplicate station id 1 (first on line 4)");
  expectProblem(error, kFile, "track.stations[3].x", 7, "duplicate key");
}

TEST(WorkshopLoaderTest, DanglingSegmentEndsAndFleetHome) {
  const common::ConfigError error = errorOf(R"(kinematics: {v_s: 1, v_g: 0.5, L_n: 2, L_a: 1, max_robots_per_segment: 4, turn_angle_deg: 30}
track:
  stations:
    - {id: 1, kind: junction, x: 0, y: 0}
    - {id: 2, kind: junction, x: 5, y: 0}
  segments:
    - {from: 1, to: 2}
    - {from: 2, to: 99}
fleet:
  - {id: 1, home: 42, priority: 1}
)");
  expectProblem(error, kFile, "track.segments[1].to", 8, "no station with id 99");
  // The track had a problem, so the fleet's homes are not checked against it.
  EXPECT_EQ(error.problems().size(), 1u);

  const common::ConfigError fleet_error = errorOf(R"(kinematics: {v_s: 1, v_g: 0.5, L_n: 2, L_a: 1, max_robots_per_segment: 4, turn_angle_deg: 30}
track:
  raster: {cell_m: 5, rows: "M.W"}
fleet:
  - {id: 1, home: 1, priority: 1}
  - {id: 2, home: 42, priority: 2}
)");
  expectProblem(fleet_error, kFile, "fleet[1].home", 6, "no station with id 42");
}

TEST(WorkshopLoaderTest, NonPositiveLengths) {
  const common::ConfigError error = errorOf(R"(kinematics: {v_s: 1, v_g: 0.5, L_n: 2, L_a: 1, max_robots_per_segment: 4, turn_angle_deg: 30}
track:
  stations:
    - {id: 1, kind: junction, x: 0, y: 0}
    - {id: 2, kind: junction, x: 5, y: 0}
    - {id: 3, kind: junction, x: 5, y: 0}
    - {id: 4, kind: junction, x: 5, y: 9}
  segments:
    - {from: 1, to: 2, length_m: 0}
    - {from: 2, to: 3}
    - {from: 3, to: 4, length_m: -4}
)");
  expectProblem(error, kFile, "track.segments[0].length_m", 9, "length_m must be > 0, got 0");
  expectProblem(error, kFile, "track.segments[1]", 10, "has length 0 from the station positions");
  expectProblem(error, kFile, "track.segments[2].length_m", 11, "length_m must be > 0, got -4");
}

TEST(WorkshopLoaderTest, SegmentShorterThanRobotPlusZone) {
  const common::ConfigError error = errorOf(R"(kinematics: {v_s: 1, v_g: 0.5, L_n: 2, L_a: 1, max_robots_per_segment: 4, turn_angle_deg: 30}
track:
  stations:
    - {id: 1, kind: junction, x: 0, y: 0}
    - {id: 2, kind: junction, x: 2, y: 0}
    - {id: 3, kind: junction, x: 20, y: 0}
  segments:
    - {from: 1, to: 2}
    - {from: 2, to: 3, length_m: 2.9}
    - {from: 1, to: 3, length_m: 3.0}
)");
  expectProblem(error, kFile, "track.segments[0]", 8, "is 2 m long, shorter than L_a + L_n = 3 m");
  expectProblem(error, kFile, "track.segments[1].length_m", 9, "is 2.9 m long, shorter than L_a + L_n = 3 m");
  EXPECT_EQ(error.problems().size(), 2u);  // exactly L_a + L_n is drivable
}

TEST(WorkshopLoaderTest, SelfLoopAndDuplicateSegment) {
  const common::ConfigError error = errorOf(R"(kinematics: {v_s: 1, v_g: 0.5, L_n: 2, L_a: 1, max_robots_per_segment: 4, turn_angle_deg: 30}
track:
  stations:
    - {id: 1, kind: junction, x: 0, y: 0}
    - {id: 2, kind: junction, x: 5, y: 0}
  segments:
    - {from: 1, to: 2}
    - {from: 2, to: 2}
    - {from: 2, to: 1}
)");
  expectProblem(error, kFile, "track.segments[1]", 8, "to itself");
  expectProblem(error, kFile, "track.segments[2]", 9, "duplicate segment 2-1 (first on line 7)");
}

TEST(WorkshopLoaderTest, KinematicsOutOfRange) {
  const common::ConfigError error = errorOf(R"(kinematics:
  v_s: -1
  v_g: 0.5
  L_n: 2
  L_a: 1
  max_robots_per_segment: 0
  turn_angle_deg: 200
track: {raster: {cell_m: 5, rows: "M.W"}}
)");
  expectProblem(error, kFile, "kinematics.v_s", 2, "v_s must be a finite number > 0, got -1");
  expectProblem(error, kFile, "kinematics.max_robots_per_segment", 6, "must be >= 1");
  expectProblem(error, kFile, "kinematics.turn_angle_deg", 7, "turn_angle_deg must be in [0, 180]");
}

TEST(WorkshopLoaderTest, BothOrNeitherTrackForm) {
  const common::ConfigError both = errorOf(R"(kinematics: {v_s: 1, v_g: 0.5, L_n: 2, L_a: 1, max_robots_per_segment: 4, turn_angle_deg: 30}
track:
  stations: []
  segments: []
  raster: {cell_m: 5, rows: "M.W"}
)");
  expectProblem(both, kFile, "track", 3, "not both");
  const common::ConfigError neither = errorOf(R"(kinematics: {v_s: 1, v_g: 0.5, L_n: 2, L_a: 1, max_robots_per_segment: 4, turn_angle_deg: 30}
track: {}
)");
  expectProblem(neither, kFile, "track", 2, "either stations + segments or raster");
}

TEST(WorkshopLoaderTest, FleetProblems) {
  const common::ConfigError error = errorOf(R"(kinematics: {v_s: 1, v_g: 0.5, L_n: 2, L_a: 1, max_robots_per_segment: 4, turn_angle_deg: 30}
track: {raster: {cell_m: 5, rows: "M.W"}}
fleet:
  - {id: 1, home: 1, priority: 1}
  - {id: 1, home: 2, priority: 2}
  - {id: 3, home: 1, priority: 0}
  - {id: 4, home: 3, priority: 4, payload_kg: -5}
  - {id: 5, priority: 5}
)");
  expectProblem(error, kFile, "fleet[1].id", 5, "duplicate robot id 1 (first on line 4)");
  expectProblem(error, kFile, "fleet[2].home", 6, "already the home of robot 1");
  expectProblem(error, kFile, "fleet[2].priority", 6, "priority must be >= 1");
  expectProblem(error, kFile, "fleet[3].payload_kg", 7, "payload_kg must be >= 0");
  expectProblem(error, kFile, "fleet[4].home", 8, "missing required key");
}

TEST(WorkshopLoaderTest, CollectsEveryProblemOfTheFile) {
  const common::ConfigError error = errorOf(R"(kinematics: {v_s: 0, v_g: 0.5, L_n: 2, L_a: 1, max_robots_per_segment: 4, turn_angle_deg: 30}
track:
  stations:
    - {id: 1, kind: junction, x: 0, y: 0, extra: 1}
    - {id: 1, kind: junction, x: 5, y: 0}
  segments: [{from: 1, to: 7}]
fleet: [{id: 1, home: 1}]
)");
  EXPECT_EQ(error.problems().size(), 5u) << error.what();
  expectProblem(error, kFile, "kinematics.v_s", 1, "v_s must be");
  expectProblem(error, kFile, "track.stations[0].extra", 4, "unknown key");
  expectProblem(error, kFile, "track.stations[1].id", 5, "duplicate station id 1");
  expectProblem(error, kFile, "track.segments[0].to", 6, "no station with id 7");
  expectProblem(error, kFile, "fleet[0].priority", 7, "missing required key");
  // One problem a line in what().
  const std::string what = error.what();
  EXPECT_EQ(std::count(what.begin(), what.end(), '\n'), 4);
}

TEST(WorkshopLoaderTest, StopsCollectingAfterAHundredProblems) {
  std::string yaml = "kinematics: {v_s: 1, v_g: 0.5, L_n: 2, L_a: 1, max_robots_per_segment: 4, "
                     "turn_angle_deg: 30}\ntrack:\n  stations:\n";
  for (int i = 0; i < 500; ++i) yaml += "    - {id: 1, kind: junction, x: 0, y: 0}\n";
  yaml += "  segments: []\n";
  const common::ConfigError error = errorOf(yaml);
  EXPECT_EQ(error.problems().size(), 101u);
  EXPECT_NE(std::string(error.what()).find("too many problems, stopped after 100"),
            std::string::npos);
}

TEST(WorkshopLoaderTest, YamlSyntaxErrorHasItsLine) {
  const common::ConfigError error = errorOf(R"(kinematics: {v_s: 1, v_g: 0.5, L_n: 2, L_a: 1, max_robots_per_segment: 4, turn_angle_deg: 30}
track:
  stations: [{id: 1, kind: junction, x: 0, y: 0}
  segments: []
)");
  ASSERT_EQ(error.problems().size(), 1u);
  EXPECT_GE(error.problems()[0].line, 3);
  EXPECT_NE(error.problems()[0].message.find("YAML error"), std::string::npos);
  EXPECT_EQ(std::string(error.what()).rfind(std::string(kFile) + ":", 0), 0u);
}

TEST(WorkshopLoaderTest, EmptyAndMultiDocumentFiles) {
  expectProblem(errorOf(""), kFile, "", 0, "the file is empty");
  expectProblem(errorOf("# only a comment\n"), kFile, "", 0, "the file is empty");
  expectProblem(errorOf("a: 1\n---\nb: 2\n"), kFile, "", 2, "a second YAML document starts here");
  expectProblem(errorOf("~\n"), kFile, "", 0, "the file is empty");
  expectProblem(errorOf("- 1\n- 2\n"), kFile, "", 1, "expected a mapping, got a list");
}

// yaml-cpp 0.7.0 loops forever on these in YAML::LoadAll (jbeder/yaml-cpp#1040);
// test/regression/ replays the fuzzer's input, these pin the message.
TEST(WorkshopLoaderTest, StrayCommaIsASyntaxErrorNotAHang) {
  expectProblem(errorOf(","), kFile, "", 1, "YAML error: unexpected ','");
  expectProblem(errorOf("- a\n,\n"), kFile, "", 2, "YAML error: unexpected ','");
  expectProblem(errorOf("{a: 1}\n,"), kFile, "", 2, "YAML error: unexpected ','");
  expectProblem(errorOf("---\n,"), kFile, "", 2, "YAML error: unexpected ','");
}

TEST(WorkshopLoaderTest, NonStringKey) {
  const common::ConfigError error = errorOf(R"(kinematics: {v_s: 1, v_g: 0.5, L_n: 2, L_a: 1, max_robots_per_segment: 4, turn_angle_deg: 30}
track: {raster: {cell_m: 5, rows: "M.W"}}
? [a, b]
: 1
)");
  expectProblem(error, kFile, "", 3, "a key must be a plain string");
}

TEST(WorkshopLoaderTest, UnreadableFile) {
  const std::string missing = "/nonexistent/rail_planner/none.yaml";
  const common::ConfigError error = configErrorOf([&] { loadWorkshopConfig(missing); });
  expectProblem(error, missing, "", 0, "cannot open file");
  const common::ConfigError directory = configErrorOf([] { loadWorkshopConfig("/tmp"); });
  expectProblem(directory, "/tmp", "", 0, "it is a directory");
}

TEST(WorkshopLoaderTest, LoadsFromFile) {
  const test::TempFile file("plant.yaml", kRaster);
  const WorkshopConfig config = loadWorkshopConfig(file.path());
  EXPECT_EQ(config.source_file, file.path());
  EXPECT_EQ(config.name, "plant");
  EXPECT_EQ(config.track.stationCount(), 12u);

  const test::TempFile bad("bad.yaml", "kinematics: 1\ntrack: {}\n");
  const common::ConfigError error = configErrorOf([&] { loadWorkshopConfig(bad.path()); });
  expectProblem(error, bad.path(), "kinematics", 1, "expected a mapping");
}

}  // namespace
}  // namespace rail_planner::track
