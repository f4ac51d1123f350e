# rail_planner workshop file: track, kinematics and fleet of one workshop.
#
# Format (strict: unknown keys, missing required keys, wrong types, duplicate
# ids and dangling references are errors, reported all at once with the key
# path and the line; see docs/config_format.md or the README):
#
#   name: <string>                  optional; default: the file name's stem
#   kinematics:                     required, all six keys required
#     v_s: <m/s > 0>                speed on straight track and straight passes
#     v_g: <m/s > 0>                speed while turning through a station
#     L_n: <m > 0>                  length of a station zone, centred on the station
#     L_a: <m >= 0>                 length of a robot
#     max_robots_per_segment: <int >= 1>
#     turn_angle_deg: <[0, 180]>    a pass is a turn above this heading change
#   track:                          required: exactly one of the two forms
#     stations:                     explicit form: stations and segments
#       - {id: <int>, kind: material_station|workstation|junction,
#          x: <m>, y: <m>, name: <string, optional>}
#     segments:                     two-way single-lane segments
#       - {from: <station id>, to: <station id>, length_m: <m, optional>}
#                                   length_m defaults to the distance between
#                                   the positions; every segment must be at
#                                   least L_a + L_n long
#     raster:                       or the paper's raster form (its Figure 8)
#       cell_m: <m >= L_a + L_n>    side of a cell = length of every segment
#       rows: |                     one text line per grid row, same width:
#         ...                       '.' track, 'M' material station,
#                                   'W' workstation, '@' or '#' blocked
#   fleet:                          optional list; default: no robots
#     - {id: <int>, home: <station id>, priority: <int >= 1, smaller = higher>,
#        payload_kg: <kg >= 0, optional>, name: <string, optional>}
#                                   ids unique, homes distinct stations
#
# In the raster form the cell in row r, column c (0-based) is station
# r * width + c + 1 (the paper's 1-based row-major cell number) at position
# (c * cell_m, r * cell_m) m; 4-neighbouring track cells are joined by a
# segment. Material stations and workstations are named M1, M2, ... and
# W1, W2, ... in row-major order; the station id is the number to use.
#
# This workshop (48 x 25 cells of 5 m; 288 stations, 299 segments):
#  * a loop aisle (rows 2 and 22, columns 4 and 45) halved by a middle aisle
#    (row 12); five cross-aisles (columns 11, 18, 25, 32, 39) cut the upper
#    half into six bays, two (columns 15, 30) cut the lower half into three;
#  * a depot line west of the loop (column 2, rows 4-20), joined to it at
#    rows 4, 12 and 20, with the material stations M1 = 339, M2 = 579 and
#    M3 = 819 where the fleet is parked;
#  * 36 workstations: on one-cell spurs into the bays and outside the loop,
#    and three on the rail itself (599, 613 on the middle aisle, 1065 on the
#    bottom aisle);
#  * the bottom aisle between the lower cross-aisles (stations 1072 .. 1087)
#    is a 75 m single-lane corridor where robots meet head-on; a passing
#    siding beside it (row 20, leaving the corridor at 1076 and 1083) and the
#    middle aisle are the ways around.
name: workshop_demo
kinematics: {v_s: 1.0, v_g: 0.5, L_n: 2.0, L_a: 1.0, max_robots_per_segment: 4, turn_angle_deg: 30}
track:
  raster:
    cell_m: 5.0
    rows: |
      @@@@@@@@@@@@@@@@@@@@@@@@@@@@@@@@@@@@@@@@@@@@@@@@
      @@@@@@@@W@@@@@@W@@@@@@W@@@@@@W@@@@@@W@@@@@W@@@@@
      @@@@..........................................@@
      @@@@.@@W@@@.@@W@@@.@@W@@@.@@W@@@.@@W@@@.@@W@@.@@
      @@...@@@@@@.@@@@@@.@@@@@@.@@@@@@.@@@@@@.@@@@@.@@
      @@.@.@@@@@@.@@@@@@.@@@@@@.@@@@@@.@@@@@@.@@@@@.@@
      @@.@.@@@@@@.@@@@@@.@@@@@@.@@@@@@.@@@@@@.@@@@@.@@
      @@M@.@@@@@@.@@@@@@.@@@@@@.@@@@@@.@@@@@@.@@@@@.W@
      @@.@.@@@@@@.@@@@@@.@@@@@@.@@@@@@.@@@@@@.@@@@@.@@
      @@.@.@@@@@@.@@@@@@.@@@@@@.@@@@@@.@@@@@@.@@@@@.@@
      @@.@.@@@@@@.@@@@@@.@@@@@@.@@@@@@.@@@@@@.@@@@@.@@
      @@.@.@@@W@@.@@@W@@.@@@W@@.@@@W@@.@@@W@@.@@@W@.@@
      @@M...................W.............W.........@@
      @@.@.@@@W@@W@@@.@@@@W@@@@W@@@@.@@@@W@@@@W@@@@.@@
      @@.@.@@@@@@@@@@.@@@@@@@@@@@@@@.@@@@@@@@@@@@@@.@@
      @@.@.@@@@@@@@@@.@@@@@@@@@@@@@@.@@@@@@@@@@@@@@.@@
      @@.@.@@@@@@@@@@.@@@@@@@@@@@@@@.@@@@@@@@@@@@@@.@@
      @@M@.@@@@@@@@@@.@@@@@@@@@@@@@@.@@@@@@@@@@@@@@.W@
      @@.@.@@@@@@@@@@.@@@@@@@@@@@@@@.@@@@@@@@@@@@@@.@@
      @@.@.@@@@@@@@@@.@@@@@@@@@@@@@@.@@@@@@@@@@@@@@.@@
      @@...@@@@@@@@@@.@@@........@@@.@@@@@@@@@@@@@@.@@
      @@@@.@@@@W@@@@@.@@@.@@@@@@.@@@.@@@@@W@@@@W@@@.@@
      @@@@....W.....................................@@
      @@@@@@@@@@W@@@@@@@@@@@W@@@@@@@@@@@W@@@@@W@@@@@@@
      @@@@@@@@@@@@@@@@@@@@@@@@@@@@@@@@@@@@@@@@@@@@@@@@
fleet:
  - {id: 1, home: 339, priority: 1, name: r1}   # at M1
  - {id: 2, home: 579, priority: 2, name: r2}   # at M2
  - {id: 3, home: 819, priority: 3, name: r3}   # at M3
  - {id: 4, home: 435, priority: 4, name: r4}   # depot line, between M1 and M2
  - {id: 5, home: 675, priority: 5, name: r5}   # depot line, between M2 and M3
  - {id: 6, home: 915, priority: 6, name: r6}   # depot line, south of M3
