# A single lane of 1 m cells with one siding (station 5, above cell 15):
# robots stand in the lane in each other's way (issue 15).
name: lane
kinematics: {v_s: 1.0, v_g: 0.5, L_n: 0.5, L_a: 0.4, max_robots_per_segment: 4, turn_angle_deg: 30}
track:
  raster:
    cell_m: 1.0
    rows: |
      @@@@.@@@@@
      ..........
