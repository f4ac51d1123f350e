# For lane_workshop.yaml: robots 1 and 2 trade the ends of the lane, robot 3
# stands between them. Prioritized planning leaves robots standing; the
# config-space solver (`--solver lacam`, or `auto`) plans them all.
requests:
  - {robot: 1, priority: 1, start: 11, goal: 20}
  - {robot: 2, priority: 1, start: 20, goal: 11}
  - {robot: 3, priority: 2, start: 17, goal: 13}
