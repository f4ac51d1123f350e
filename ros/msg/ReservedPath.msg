# One robot's reservation: the stations it holds, and when. Published on
# `robots/<id>/reserved_path` when its plan changes, and inside ReservedPaths.
# A robot follows it: it enters a station no earlier than t_in and leaves it
# no later than t_out, and it may rely on the track being free for it up to
# valid_until.

Header header         # stamp: when this plan was issued; frame_id: the map frame
int64 robot_id
int32 priority        # >= 1 (smaller = higher); 0 while faulted
uint64 plan_id        # grows with every change of this robot's plan: a robot drops one older than the plan it drives

# What the robot is doing in the plan.
uint8 PLANNED=0       # it has a route to its goal
uint8 HELD=1          # no feasible plan: it stands where it is (open-ended), retried on later events
uint8 FAULTED=2       # broke down: its track is closed until it is cleared
uint8 STRANDED=3      # stopped on track another robot's fault closed; resumes with it
uint8 NO_ROUTE=4      # the track joins no route to its goal: it stands at its start
uint8 status

# How the plan came about.
uint8 INITIAL=0       # its fastest route, no conflict to resolve
uint8 DELAY_WAITING=1 # the same route with waits at stations
uint8 REPLANNING=2    # a new time-windowed route
uint8 FORCED=3        # set by an event (a reported delay, a fault)
uint8 HOLD=4          # no feasible plan: it stands
uint8 JOINT=5         # planned jointly with others by the config-space fallback
uint8 FOLLOW_ORDER=6  # behind a late robot in the pass order: the same route, later windows
uint8 strategy

StationVisit[] visits # in driving order; consecutive stations are joined by a segment
float64 distance_m    # length of the route, m
time arrival          # when it is centred at its goal; the largest ROS time when it has none
time valid_until      # the planning horizon's end: conflict-free up to here; the largest ROS time without a horizon
