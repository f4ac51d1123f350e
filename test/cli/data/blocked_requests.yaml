# Requests for config/workshop_demo.yaml where robot 2 stands at its goal 819
# for good, which is robot 1's goal too: robot 1 has no plan (held,
# goal_blocked) and `fleet` exits 3.
requests:
  - {robot: 1, priority: 1, start: 339, goal: 819}
  - {robot: 2, priority: 2, start: 819, goal: 819}
