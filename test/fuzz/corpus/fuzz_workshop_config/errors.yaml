kinematics: {v_s: 0, v_g: 0.5, L_n: 2, L_a: 1, max_robots_per_segment: 4, turn_angle_deg: 200}
track:
  stations:
    - {id: 1, kind: junction, x: 0, y: 0, extra: 1}
    - {id: 1, kind: depot, x: .nan, y: 0}
    - &s {id: 3, kind: junction, x: 9, y: 9}
    - *s
  segments: [{from: 1, to: 7}, {from: 3, to: 3}, {from: 1, to: 3, length_m: -1}]
  raster: {cell_m: 1}
fleet: [{id: 1, home: 1}, {id: 1, home: 1, priority: 0, payload_kg: -1}]
