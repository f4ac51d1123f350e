requests:
  - {robot: 1, priority: 1, start: 339, goal: 99999}
  - {robot: 1, priority: 2, start: 435, goal: 180}
