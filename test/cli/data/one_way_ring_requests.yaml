# For one_way_ring.yaml: 1 -> 2 only the long way round (1, 4, 3, 2).
requests:
  - {robot: 1, priority: 1, start: 1, goal: 2}
