# A crossing for the `rail_planner validate` tests (validator_test.cpp's crossMap).
#            4
#  1 ------- 2 - 3
#            5
name: cross
kinematics: {v_s: 1.0, v_g: 0.5, L_n: 1.0, L_a: 1.0, max_robots_per_segment: 4, turn_angle_deg: 30}
track:
  stations:
    - {id: 1, kind: material_station, x: 0, y: 0, name: M1}
    - {id: 2, kind: junction, x: 10, y: 0}
    - {id: 3, kind: workstation, x: 12, y: 0}
    - {id: 4, kind: workstation, x: 10, y: 2}
    - {id: 5, kind: workstation, x: 10, y: -2}
  segments:
    - {from: 1, to: 2}
    - {from: 2, to: 3}
    - {from: 2, to: 4}
    - {from: 2, to: 5}
