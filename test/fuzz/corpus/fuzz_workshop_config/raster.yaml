name: ring
kinematics:
  v_s: 1.0
  v_g: 0.5
  L_n: 2.0
  L_a: 1.0
  max_robots_per_segment: 4
  turn_angle_deg: 30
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
  - {id: 2, home: 10, priority: 2}
