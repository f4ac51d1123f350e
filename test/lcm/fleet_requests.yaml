# Three robots of the demo workshop for lcm_fleet_run (about 30 s): r2 leaves
# M2 (579) east along the middle aisle, r3 comes up the depot line through
# 579 after it, r1 drives down the depot line from M1 and parks at 483.
requests:
  - {robot: 1, goal: 483}
  - {robot: 2, goal: 583}
  - {robot: 3, goal: 531}
