#!/usr/bin/env bash
# The live run of issue 11 (about 40 s): a ROS master, the node, the LCM
# bridge and six robot agents (rail_planner_robot, one process each) on LCM
# multicast, inside a network namespace this script makes itself
# (test/netns_run.sh: only lo, multicast routed to it, and every process ends
# with it). Tasks are sent with `rostopic pub`; robot 2 breaks down on its
# way and is repaired. It prints deliveries done, replans and the worst
# reservation latency, and stops every process it started, by PID.
#   scripts/live_demo.sh [BUILD_DIR]     (default build/full, built if needed)
set -euo pipefail
cd "$(dirname "$0")/.."
ROOT=$(pwd)
BUILD=${1:-build/full}
CONFIG=config/workshop_demo.yaml
ANCHORS=config/anchors_demo.csv
RUN_S=${LIVE_DEMO_SECONDS:-35}

if [ -z "${RAIL_PLANNER_LIVE_DEMO_NETNS:-}" ]; then
  # Configure once; build the three programs every time (a no-op when they are
  # up to date, and never a stale binary after a pull).
  if [ ! -f "$BUILD/build.ninja" ]; then
    cmake -S . -B "$BUILD" -G Ninja -DCMAKE_BUILD_TYPE=Release -DRAIL_PLANNER_BUILD_ROS=ON -DRAIL_PLANNER_BUILD_LCM=ON >/dev/null
  fi
  cmake --build "$BUILD" --target rail_planner_node rail_planner_robot rail_planner_lcm_bridge_node -j "$(nproc)"
  # The monitor and rostopic need the Python messages of the devel space.
  cmake --build "$BUILD" --target rail_planner_generate_messages -j "$(nproc)" >/dev/null
  exec test/netns_run.sh --timeout $((RUN_S + 60)) -- env RAIL_PLANNER_LIVE_DEMO_NETNS=1 "$0" "$BUILD"
fi

# ------------------------------------------------------ inside the namespace
BIN="$ROOT/$BUILD/devel/lib/rail_planner"
set +u  # catkin's setup files read unset variables
# shellcheck disable=SC1091
source "$ROOT/$BUILD/devel/setup.bash"
set -u
URL="udpm://239.255.76.67:7667?ttl=0"
PORT=11811
WORK=$(mktemp -d)
export ROS_MASTER_URI="http://127.0.0.1:$PORT" ROS_IP=127.0.0.1 ROS_HOME="$WORK/ros_home"
PIDS=()
stop() {
  for pid in "${PIDS[@]}"; do kill -TERM -- "-$pid" 2>/dev/null || true; done
  for pid in "${PIDS[@]}"; do wait "$pid" 2>/dev/null || true; done
}
trap stop EXIT

setsid roscore -p "$PORT" >"$WORK/roscore.log" 2>&1 &
PIDS+=($!)
for _ in $(seq 1 100); do
  timeout 3 rosparam get /rosdistro >/dev/null 2>&1 && break
  sleep 0.2
done
setsid "$BIN/node" _config_file:="$ROOT/$CONFIG" _anchors_file:="$ROOT/$ANCHORS" _tag_height_m:=0.5 \
  >"$WORK/node.log" 2>&1 &
PIDS+=($!)
setsid "$BIN/rail_planner_lcm_bridge" _config_file:="$ROOT/$CONFIG" _lcm_url:="$URL" \
  _anchors_file:="$ROOT/$ANCHORS" >"$WORK/bridge.log" 2>&1 &
PIDS+=($!)
for id in 1 2 3 4 5 6; do
  extra=()
  if [ "$id" = 2 ]; then extra=(--fault-at 12 --repair-after 8); fi
  setsid "$BIN/rail_planner_robot" --id "$id" --config "$ROOT/$CONFIG" --lcm-url "$URL" \
    --anchors "$ROOT/$ANCHORS" --tag-height 0.5 "${extra[@]}" >"$WORK/robot$id.log" 2>&1 &
  PIDS+=($!)
done
# Until the node has published its first plans.
timeout 20 rostopic echo -n 1 /reserved_paths/header >/dev/null

# Each task starts where its robot is parked, so the loaded leg starts at once.
TASKS=("1:339:243" "2:579:583" "5:675:580" "6:915:963")
PYTHON=python3; [ -x /usr/bin/python3 ] && PYTHON=/usr/bin/python3  # rospy is a Debian package
setsid "$PYTHON" "$ROOT/scripts/live_demo_monitor.py" "$RUN_S" "${TASKS[@]}" >"$WORK/monitor.log" 2>&1 &
monitor=$!
PIDS+=("$monitor")
sleep 1
n=0
pubs=()
for task in "${TASKS[@]}"; do
  IFS=: read -r robot from to <<<"$task"
  n=$((n + 1))
  timeout 20 rostopic pub -1 /tasks rail_planner/DeliveryTask \
    "{task_id: $n, from_station: $from, to_station: $to, has_robot: true, robot_id: $robot}" >/dev/null &
  pubs+=($!)
  echo "task $n: robot $robot, $from -> $to"
done
for pid in "${pubs[@]}"; do wait "$pid"; done
wait "$monitor" || true
cat "$WORK/monitor.log"
echo "--- robot 2 (breaks down and is repaired):"
cat "$WORK/robot2.log"
echo "--- node warnings: $(grep -c "WARN" "$WORK/node.log" || true), the first ones:"
grep "WARN" "$WORK/node.log" | sed 's/^.*\]: //' | head -5 || true
