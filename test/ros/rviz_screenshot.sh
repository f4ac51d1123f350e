#!/usr/bin/env bash
# A screenshot of real RViz (launch/rviz.launch's config) showing the node's
# markers on the demo workshop: four robots driving tasks, one broken down.
# Runs under Xvfb inside test/netns_run.sh; not part of ctest (it needs the
# rviz, xvfb and imagemagick packages, which the tests do not).
#   test/netns_run.sh --timeout 120 -- test/ros/rviz_screenshot.sh BUILD/devel OUT.png
set -eo pipefail
devel="$1"
out="$2"
# shellcheck disable=SC1091
source "$devel/setup.bash"
set -u
export ROS_MASTER_URI=http://127.0.0.1:11311 ROS_IP=127.0.0.1 DISPLAY=:99 LIBGL_ALWAYS_SOFTWARE=1
ROS_HOME=$(mktemp -d)
export ROS_HOME
pids=()
trap 'for pid in "${pids[@]}"; do kill -TERM -- "-$pid" 2>/dev/null || true; done; sleep 1; rm -rf "$ROS_HOME"' EXIT
setsid Xvfb :99 -screen 0 1500x900x24 >"$ROS_HOME/xvfb.log" 2>&1 &
pids+=($!)
setsid roslaunch -p 11311 rail_planner rviz.launch >"$ROS_HOME/launch.log" 2>&1 &
pids+=($!)
timeout 60 bash -c 'until rosservice list 2>/dev/null | grep -q "^/add_task$"; do sleep 0.5; done'
for task in "1, from_station: 339, to_station: 1127" "2, from_station: 579, to_station: 665" \
            "3, from_station: 819, to_station: 1145" "4, from_station: 435, to_station: 613"; do
  timeout 20 rosservice call /add_task "{task: {task_id: $task}}" >/dev/null
done
sleep 6
timeout 20 rosservice call /report_fault "{robot_id: 2}" >/dev/null
sleep 8   # RViz draws the latched markers
import -window root "$out"
echo "rviz_screenshot: wrote $out"
