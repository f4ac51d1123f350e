# Requests for `rail_planner fleet --config config/workshop_demo.yaml
#   --requests config/requests/demo_requests.yaml --out plan.json`
# (format: docs/fleet_requests.md). The six robots of the demo fleet leave
# their depots for workstations; robot 4 waits 5 s before it may leave, and
# robot 6 must arrive within 300 s. Robots 1-3 take their priority and home
# from the fleet; 4-6 give them explicitly.
requests:
  - {robot: 1, goal: 1065}
  - {robot: 2, goal: 180}
  - {robot: 3, goal: 599}
  - {robot: 4, priority: 4, start: 435, goal: 1145, release_s: 5.0}
  - {robot: 5, priority: 5, start: 675, goal: 57}
  - {robot: 6, priority: 6, start: 915, goal: 613, deadline_s: 300.0}
