#!/usr/bin/env bash
# rail_planner_lcm_bridge under a real ROS master, inside the network
# namespace test/netns_run.sh makes: roscore and the bridge started with
# setsid and stopped by PID (SIGTERM); lcm_bridge_peer checks both directions.
# The bridge must still be running after the bad messages and exit 0.
#   bridge_round_trip.sh BRIDGE PEER CONFIG
set -euo pipefail
bridge="$1"
peer="$2"
config="$3"
url="udpm://239.255.76.67:7667?ttl=0"
port=11611

work=$(mktemp -d)
export ROS_MASTER_URI="http://127.0.0.1:$port" ROS_IP=127.0.0.1 ROS_HOME="$work/ros_home"
pids=()
stop() {
  for pid in "${pids[@]}"; do kill -TERM -- "-$pid" 2>/dev/null || true; done
  for pid in "${pids[@]}"; do wait "$pid" 2>/dev/null || true; done
}
trap stop EXIT

setsid roscore -p "$port" >"$work/roscore.log" 2>&1 &
pids+=($!)
for _ in $(seq 1 100); do
  timeout 3 rosparam get /rosdistro >/dev/null 2>&1 && break
  sleep 0.2
done
timeout 3 rosparam get /rosdistro >/dev/null || { echo "roscore did not come up"; cat "$work/roscore.log"; exit 1; }

setsid "$bridge" _config_file:="$config" _lcm_url:="$url" >"$work/bridge.log" 2>&1 &
bridge_pid=$!
pids+=("$bridge_pid")

status=0
timeout 40 "$peer" "$url" || status=$?

if ! kill -0 "$bridge_pid" 2>/dev/null; then
  echo "the bridge is not running any more"; cat "$work/bridge.log"; exit 1
fi
grep -q "dropped" "$work/bridge.log" || { echo "the bridge warned about nothing"; cat "$work/bridge.log"; status=1; }
kill -TERM "$bridge_pid"
bridge_status=0
wait "$bridge_pid" || bridge_status=$?
cat "$work/bridge.log"
if [ "$bridge_status" -ne 0 ]; then echo "the bridge exited with $bridge_status on SIGTERM"; status=1; fi
exit "$status"
