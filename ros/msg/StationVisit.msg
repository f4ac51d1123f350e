# One station of a reserved path: the robot holds the station's zone from
# t_in (its front enters) to t_out (its rear leaves). Robots wait only inside
# station zones; between two visits they drive without stopping.

int64 station         # station id
time t_in
time t_out            # the largest ROS time (4294967295.999999999) when open_ended
bool open_ended       # true: it holds the station until further notice (parked at its goal, held, faulted)

# The pass order (issue 15): robots that must have left this station before
# this robot may enter it. Empty until the planner provides pass orders.
int64[] after_robots
