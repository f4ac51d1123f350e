#!/usr/bin/env bash
# The node's CPU time per second of a live fleet (issue 11's benchmark): a
# roscore and the node on the fab layout (../shared/data/fab, converted to a
# workshop file in a temporary directory), with bench/node_cpu_traffic.py
# sending tasks and robot reports; the node's utime + stime from
# /proc/<pid>/stat over a steady window, and its peak RSS (VmHWM). Run it
# inside a namespace of its own; every process is started with setsid and
# stopped by its PID.
#   test/netns_run.sh --timeout 300 -- bench/node_cpu.sh BUILD_DEVEL [ROBOTS] [WINDOW_S] [WARMUP_S] [MAP]
# e.g. test/netns_run.sh --timeout 300 -- bench/node_cpu.sh build/full/devel 200 60 40
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
devel=$(cd "$1" && pwd)
robots="${2:-200}"
window_s="${3:-60}"
warmup_s="${4:-40}"
shared="${SHARED_DATA_DIR:-$here/../../shared/data}"
map="${5:-$shared/fab/fab20k.map}"
if [ ! -f "$map" ]; then
  echo "SKIPPED: $map is absent (../shared/data/fab, or set SHARED_DATA_DIR)"
  exit 0
fi
port=11712
work=$(mktemp -d -t node_cpu.XXXXXX)  # logs stay here
echo "logs: $work"
# shellcheck disable=SC1091
set +u  # catkin's setup files read unset variables
source "$devel/setup.bash"
set -u
export ROS_MASTER_URI="http://127.0.0.1:$port" ROS_IP=127.0.0.1 ROS_HOME="$work/ros_home"
pids=()
stop() {
  for pid in "${pids[@]}"; do kill -TERM -- "-$pid" 2>/dev/null || true; done
  for pid in "${pids[@]}"; do wait "$pid" 2>/dev/null || true; done
}
trap stop EXIT
# test/netns_run.sh makes a PID namespace but leaves the host's /proc: $! is
# the namespace's PID, /proc/<pid> the host's. So each measured process
# writes the PID /proc knows it by (bash's `read` opens /proc/self itself,
# no fork), then becomes the command: "$as_proc" PIDFILE COMMAND ARGS...
as_proc='read -r p _ < /proc/self/stat; echo "$p" > "$1"; shift; exec "$@"'

python="python3"; [ -x /usr/bin/python3 ] && python=/usr/bin/python3  # rospy is a Debian package
"$python" "$here/fab_workshop.py" "$map" "$work/fab.yaml" "$robots"
setsid roscore -p "$port" >"$work/roscore.log" 2>&1 &
pids+=($!)
for _ in $(seq 1 100); do
  timeout 3 rosparam get /rosdistro >/dev/null 2>&1 && break
  sleep 0.2
done
# Started directly: rosrun does not find executables under the repository's build/ (docs/ros_lcm.md).
setsid bash -c "$as_proc" node.pid "$work/node.pid" "$devel/lib/rail_planner/node" \
  _config_file:="$work/fab.yaml" >"$work/node.log" 2>&1 &
pids+=($!)
for _ in $(seq 1 300); do
  timeout 3 rostopic list 2>/dev/null | grep -q '^/reserved_paths$' && break
  sleep 0.2
done

tck=$(getconf CLK_TCK)
cpu_s() { [ -r "/proc/$1/stat" ] || { echo nan; return; }; awk -v t="$tck" '{ sub(/^.*\) /, ""); print ($12 + $13) / t }' "/proc/$1/stat"; }
now_s() { date +%s.%N; }
alive() { [ -r "/proc/$1/stat" ] && ! grep -q '^[0-9]* (.*) [ZX] ' "/proc/$1/stat"; }  # by /proc, not kill: PIDs differ

setsid bash -c "$as_proc" traffic.pid "$work/traffic.pid" "$python" "$here/node_cpu_traffic.py" \
  "$map" "$robots" --warmup-s "$warmup_s" --window-s "$window_s" >"$work/traffic.log" 2>&1 &
traffic_job=$!
pids+=($traffic_job)
for _ in $(seq 1 50); do [ -s "$work/traffic.pid" ] && break; sleep 0.1; done
node=$(cat "$work/node.pid"); traffic=$(cat "$work/traffic.pid")
sleep "$warmup_s"
alive "$traffic" || { echo "the traffic generator ended early:"; tail -5 "$work/traffic.log"; exit 1; }
c0=$(cpu_s "$node"); g0=$(cpu_s "$traffic"); w0=$(now_s)
sleep "$window_s"
for p in "$node" "$traffic"; do
  alive "$p" || { echo "process $p ended during the window (node $node, traffic $traffic)"; break; }
done
c1=$(cpu_s "$node"); g1=$(cpu_s "$traffic"); w1=$(now_s)
hwm=$(awk '/^VmHWM/ { print $2 / 1024 }' "/proc/$node/status")
wait "$traffic_job" || true
load=$(cut -d' ' -f1 /proc/loadavg)

printf '\nnode CPU on %s, %s robots, window %.1f s after %s s warm-up (load average %s)\n' \
  "$(basename "$map")" "$robots" "$(awk -v a="$w0" -v b="$w1" 'BEGIN { print b - a }')" "$warmup_s" "$load"
printf '| process | CPU s | CPU s per s | peak RSS |\n|---|---|---|---|\n'
awk -v a="$c0" -v b="$c1" -v w0="$w0" -v w1="$w1" -v m="$hwm" \
  'BEGIN { printf "| node | %.2f | %.3f | %.0f MiB |\n", b - a, (b - a) / (w1 - w0), m }'
awk -v a="$g0" -v b="$g1" -v w0="$w0" -v w1="$w1" \
  'BEGIN { printf "| traffic generator | %.2f | %.3f | |\n", b - a, (b - a) / (w1 - w0) }'
echo "traffic in the window:"
sed 's/^/  /' "$work/traffic.log"
echo "node warnings: $(grep -c WARN "$work/node.log" || true)"
grep WARN "$work/node.log" | sed 's/\x1b\[[0-9;]*m//g; s/^.*\]: //' | cut -c1-90 | sort | uniq -c | sort -rn | head -5 || true
if ! alive "$node"; then
  echo "the node ended:"; tail -5 "$work/node.log"; exit 1
fi
echo "node still running"
