# A delivery: drive to from_station, load, drive to to_station, unload (and
# stay there until the next task). Published on `tasks`, or sent with the
# `add_task` service. Stations and robots are the ids of the workshop file.

uint64 task_id        # the sender's id, echoed in warnings and replies

int64 from_station    # station id where the material is picked up
int64 to_station      # station id where it is delivered (!= from_station)

# The robot that must drive it. has_robot false: the planner picks one (then
# robot_id must be left at 0, so that a forgotten has_robot is an error, not a
# silently reassigned task).
bool has_robot
int64 robot_id

# >= 1, smaller = higher priority. 0 (the default): the priority of the robot
# that drives it, as configured in the fleet.
int32 PRIORITY_OF_ROBOT=0
int32 priority

# Earliest time the robot may set off. Zero (the default): as soon as possible.
time release_time
