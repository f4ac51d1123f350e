name: small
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
