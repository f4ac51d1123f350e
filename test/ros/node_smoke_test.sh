#!/usr/bin/env bash
# Smoke test of the node as a user runs it: a master, `rosrun rail_planner
# node`, a task with `rostopic pub`, its reservation with `rostopic echo`, a
# bad task through `rosservice call` (answered with the error), and the node
# still up. Every wait is bounded; every process is started with setsid and
# stopped by its PID (PLATFORM.md). ctest runs it inside test/netns_run.sh (a
# network namespace with only lo: the master's port is its own).
#   node_smoke_test.sh BUILD/devel
set -eo pipefail
devel="$1"
# shellcheck disable=SC1091
source "$devel/setup.bash"
set -u
port=${ROS_SMOKE_PORT:-11311}
export ROS_MASTER_URI="http://127.0.0.1:$port" ROS_IP=127.0.0.1
ROS_HOME=$(mktemp -d)
export ROS_HOME
work="$ROS_HOME"
# rosrun skips everything under <package>/build/ (rosbuild's build folder),
# which is where this repository's build trees, and so their devel spaces,
# are: it finds the node through a link to the devel space (docs/ros_lcm.md).
ln -s "$(cd "$devel" && pwd)" "$work/devel"
export CMAKE_PREFIX_PATH="$work/devel:$CMAKE_PREFIX_PATH"
pids=()
stop_all() {
  for pid in "${pids[@]}"; do kill -TERM -- "-$pid" 2>/dev/null || kill -TERM "$pid" 2>/dev/null || true; done
  for _ in $(seq 50); do
    alive=0
    for pid in "${pids[@]}"; do kill -0 "$pid" 2>/dev/null && alive=1; done
    [ "$alive" = 0 ] && break
    sleep 0.1
  done
  for pid in "${pids[@]}"; do kill -KILL -- "-$pid" 2>/dev/null || true; done
}
fail() {
  echo "node_smoke_test: $*" >&2
  for log in "$work"/*.log; do echo "--- $log" >&2; tail -20 "$log" >&2; done
  exit 1
}
trap 'stop_all; rm -rf "$work"' EXIT

setsid roscore -p "$port" >"$work/roscore.log" 2>&1 &
pids+=($!)
timeout 30 bash -c 'until timeout 3 rosparam get /rosdistro >/dev/null 2>&1; do sleep 0.2; done' ||
  fail "roscore did not come up"

setsid rosrun rail_planner node _horizon_s:=60 >"$work/node.log" 2>&1 &
node_pid=$!
pids+=("$node_pid")
timeout 30 bash -c 'until rosservice list 2>/dev/null | grep -q "^/add_task$"; do sleep 0.2; done' ||
  fail "the node did not come up"

# A task on the topic: robot 1 (parked at 339) drives it.
timeout 20 rostopic pub -1 /tasks rail_planner/DeliveryTask \
  "{task_id: 1, from_station: 339, to_station: 1127, has_robot: true, robot_id: 1}" >"$work/pub.log" 2>&1 ||
  fail "rostopic pub failed"
timeout 20 bash -c 'until rostopic echo -n 1 /robots/1/reserved_path >"$0/path.txt" 2>&1 &&
                          grep -q "^plan_id: 1$" "$0/path.txt"; do sleep 0.2; done' "$work" ||
  fail "no new reservation for robot 1: $(cat "$work/path.txt")"
grep -q "station: 1127" "$work/path.txt" || fail "robot 1's reservation does not end at 1127"

# Every robot's reservation, latched.
timeout 20 rostopic echo -n 1 /reserved_paths >"$work/all.txt" 2>&1 || fail "no reserved_paths"
[ "$(grep -c '^    robot_id:' "$work/all.txt")" = 6 ] || fail "reserved_paths does not hold the 6 robots"

# A bad task through the service: answered with the error, the node stays up.
reply=$(timeout 20 rosservice call /add_task "{task: {task_id: 2, from_station: 77, to_station: 1127}}" 2>&1) ||
  fail "rosservice call failed: $reply"
grep -q "ok: False" <<<"$reply" || fail "a bad task was accepted: $reply"
grep -q "from_station 77 is not a station" <<<"$reply" || fail "the error does not name the problem: $reply"
kill -0 "$node_pid" 2>/dev/null || fail "the node died"
grep -q "WARN.*from_station 77" "$work/node.log" || fail "no warning in the node's log"

# A workshop file that does not exist: the node says so and exits non-zero.
set +e
timeout 20 rosrun rail_planner node __name:=bad_node _config_file:=/nonexistent/workshop.yaml >"$work/bad.log" 2>&1
status=$?
set -e
[ "$status" -ne 0 ] && [ "$status" -ne 124 ] || fail "a node on a missing workshop file did not fail (status $status)"
grep -q "/nonexistent/workshop.yaml" "$work/bad.log" || fail "the failure does not name the file: $(cat "$work/bad.log")"
echo "node_smoke_test: ok"
