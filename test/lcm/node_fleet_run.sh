#!/usr/bin/env bash
# The live fleet as a user runs it, inside the network namespace
# test/netns_run.sh makes: a real master (roscore), the node (rosrun
# rail_planner node), the LCM bridge and a robot agent for every robot of
# the fleet (rail_planner_robot, one process each; three of them are tasked,
# the parked ones move when the node moves them out of the way, and the
# tasked ones wait for them by the pass order) on udpm://, tasks sent on the
# node's add_task service (one rospy client); robot 2 breaks down 2.5 s after it sets off
# (on the segment 579 -> 580, which robot 5's route takes after it) and is
# repaired 12 s later. lcm_node_fleet_check listens on LCM and judges what the
# agents report (every delivery done, no shared zone, no head-on, robot 2
# routed around). Every wait is bounded; every process is started with setsid
# and stopped by its PID (SIGTERM, then SIGKILL); the agents and the bridge
# must exit 0 on SIGTERM.
#   node_fleet_run.sh BUILD/devel CHECK CONFIG
set -eo pipefail
devel="$1"
check="$2"
config="$3"
# shellcheck disable=SC1091
source "$devel/setup.bash"
set -u
url="udpm://239.255.76.67:7667?ttl=0"
port=11711
export ROS_MASTER_URI="http://127.0.0.1:$port" ROS_IP=127.0.0.1
ROS_HOME=$(mktemp -d)
export ROS_HOME
work="$ROS_HOME"
# rosrun skips everything under <package>/build/: it finds the programs
# through a link to the devel space (docs/ros_lcm.md).
ln -s "$(cd "$devel" && pwd)" "$work/devel"
export CMAKE_PREFIX_PATH="$work/devel:$CMAKE_PREFIX_PATH"

# robot:from:to, each from where its robot is parked; sent in this order.
tasks=("2:579:583" "5:675:533" "1:339:243")
pids=()
stop_all() {
  for pid in "${pids[@]}"; do kill -TERM -- "-$pid" 2>/dev/null || true; done
  for _ in $(seq 50); do
    alive=0
    for pid in "${pids[@]}"; do kill -0 "$pid" 2>/dev/null && alive=1; done
    [ "$alive" = 0 ] && break
    sleep 0.1
  done
  for pid in "${pids[@]}"; do kill -KILL -- "-$pid" 2>/dev/null || true; done
  pids=()
}
logs() {
  for log in "$work"/*.log; do echo "--- $log"; tail -40 "$log"; done
}
fail() {
  echo "node_fleet_run: $*" >&2
  logs >&2
  exit 1
}
trap 'stop_all; rm -rf "$work"' EXIT

setsid roscore -p "$port" >"$work/roscore.log" 2>&1 &
pids+=($!)
timeout 60 bash -c 'until timeout 3 rosparam get /rosdistro >/dev/null 2>&1; do sleep 0.2; done' ||
  fail "roscore did not come up"

setsid rosrun rail_planner node _config_file:="$config" >"$work/node.log" 2>&1 &
node_pid=$!
pids+=("$node_pid")
setsid rosrun rail_planner rail_planner_lcm_bridge _config_file:="$config" _lcm_url:="$url" >"$work/bridge.log" 2>&1 &
bridge_pid=$!
pids+=("$bridge_pid")
timeout 60 bash -c 'until rosservice list 2>/dev/null | grep -q "^/add_task$"; do sleep 0.2; done' ||
  fail "the node did not come up"

# The judge listens before anything moves.
setsid "$check" "$url" "$config" 2 "${tasks[@]}" >"$work/check.log" 2>&1 &
check_pid=$!
pids+=("$check_pid")
timeout 30 bash -c 'until grep -q "checker: listening" "$0"; do sleep 0.1; done' "$work/check.log" ||
  fail "the checker did not start"

agent_pids=()
fleet=(1 2 3 4 5 6)
for id in "${fleet[@]}"; do
  extra=()
  if [ "$id" = 2 ]; then extra=(--fault-after-departure 2.5 --repair-after 12); fi
  setsid rosrun rail_planner rail_planner_robot --id "$id" --config "$config" --lcm-url "$url" --rate 20 \
    --tdoa-rate 0 "${extra[@]}" >"$work/robot$id.log" 2>&1 &
  agent_pids+=($!)
  pids+=($!)
done
# Until every agent drives its first reservation (the fleet parked at home).
for id in "${fleet[@]}"; do
  timeout 60 bash -c 'until grep -q "drives plan" "$0"; do sleep 0.2; done' "$work/robot$id.log" ||
    fail "robot $id got no reservation"
done

# All three through the add_task service from one client, a few milliseconds
# apart (one rosservice process per task would space them by its start-up,
# seconds on a loaded machine): robot 5 then sets off right behind robot 2.
PYTHON=python3; [ -x /usr/bin/python3 ] && PYTHON=/usr/bin/python3  # rospy is a Debian package
timeout 60 "$PYTHON" - "${tasks[@]}" >"$work/tasks.log" 2>&1 <<'PY' || fail "the tasks were not all taken: $(cat "$work/tasks.log")"
import sys
import rospy
from rail_planner.msg import DeliveryTask
from rail_planner.srv import AddTask
rospy.wait_for_service("/add_task", timeout=30)
add = rospy.ServiceProxy("/add_task", AddTask)
for n, spec in enumerate(sys.argv[1:], start=1):
    robot, start, goal = (int(x) for x in spec.split(":"))
    reply = add(DeliveryTask(task_id=n, from_station=start, to_station=goal, has_robot=True, robot_id=robot))
    print("task %d: robot %d, %d -> %d: ok %s %s" % (n, robot, start, goal, reply.ok, reply.error))
    if not reply.ok:
        sys.exit(1)
PY
cat "$work/tasks.log"

status=0
timeout 260 tail --pid="$check_pid" -f /dev/null || fail "the checker did not finish"
wait "$check_pid" || status=$?

for pid in "$node_pid" "$bridge_pid" "${agent_pids[@]}"; do
  kill -0 "$pid" 2>/dev/null || { echo "process $pid is not running any more"; status=1; }
done
for pid in "$bridge_pid" "${agent_pids[@]}"; do
  kill -TERM "$pid" 2>/dev/null || true
  code=0
  wait "$pid" || code=$?
  if [ "$code" -ne 0 ]; then echo "process $pid exited with $code on SIGTERM"; status=1; fi
done
cat "$work/check.log"
grep -h "broke down\|repaired" "$work/robot2.log" || true
if [ "$status" -ne 0 ]; then logs; fi
stop_all
echo "node_fleet_run: status $status"
exit "$status"
