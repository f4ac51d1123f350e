#!/usr/bin/env bash
# Runs lcm_bridge_latency against a real roscore and rail_planner_lcm_bridge
# inside a network namespace of its own (multicast never leaves it); every
# process is started with setsid and stopped by its PID.
#   test/netns_run.sh --timeout 120 -- bench/lcm_bridge_latency.sh BUILD_DEVEL_LIB CONFIG [ROBOTS] [SAMPLES] [HEARTBEAT_HZ]
# e.g. test/netns_run.sh --timeout 120 -- bench/lcm_bridge_latency.sh build/full/devel/lib/rail_planner config/workshop_demo.yaml 50 300
set -euo pipefail
bin="$1"
config="$2"
robots="${3:-50}"
samples="${4:-300}"
heartbeat_hz="${5:-0}"  # the bridge's ~heartbeat_rate_hz (0: every OK state)
url="udpm://239.255.76.67:7667?ttl=0"
port=11711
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
setsid "$bin/rail_planner_lcm_bridge" _config_file:="$config" _lcm_url:="$url" _heartbeat_rate_hz:="$heartbeat_hz" >"$work/bridge.log" 2>&1 &
pids+=($!)
setsid "$bin/lcm_bridge_latency" planner "$config" "$robots" >"$work/planner.log" 2>&1 &
pids+=($!)
status=0
"$bin/lcm_bridge_latency" robots "$url" "$config" "$robots" "$samples" || status=$?
stop
pids=()
grep "stopped" "$work/bridge.log" || true
tail -1 "$work/planner.log"
# UDP datagrams the namespace dropped for full receive buffers (RcvbufErrors).
awk '/^Udp:/ { if (!h) { split($0, n); h = 1 } else { split($0, v); for (i = 2; i <= NF; i++) if (n[i] == "RcvbufErrors") print "udp receive buffer drops:", v[i] } }' /proc/net/snmp
exit "$status"
