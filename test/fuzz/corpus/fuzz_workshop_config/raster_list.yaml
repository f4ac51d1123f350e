kinematics: {v_s: 1, v_g: 0.5, L_n: 2, L_a: 1, max_robots_per_segment: 4, turn_angle_deg: 30}
track:
  raster: {cell_m: 4, rows: ["M..", "#.W"]}
