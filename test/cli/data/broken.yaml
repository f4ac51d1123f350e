name: broken
kinematics: {v_s: -1, v_g: 0.5, L_n: 2.0, L_a: 1.0, max_robots_per_segment: 4, turn_angle_deg: 30}
track:
  stations:
    - {id: 1, kind: junction, x: 0, y: 0}
    - {id: 2, kind: depot, x: 5, y: 0}
  segments:
    - {from: 1, to: 3}
