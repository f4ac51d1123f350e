#!/usr/bin/env bash
# The devel space of a plain CMake build is what ROS users (and phase 2's
# shell tests) source: with it, rospack finds the package, rosmsg / rossrv
# show our definitions, and the Python messages that rostopic pub / echo use
# import. No master needed.
#   devel_space_test.sh BUILD/devel SOURCE_DIR
set -eo pipefail
devel="$1"
source_dir="$2"
# shellcheck disable=SC1091
source "$devel/setup.bash"
set -u
fail() { echo "devel_space_test: $*" >&2; exit 1; }

[ "$(rospack find rail_planner)" = "$source_dir" ] || fail "rospack finds $(rospack find rail_planner)"
# (Output captured first: grep -q would close the pipe on rosmsg.)
task=$(rosmsg show rail_planner/DeliveryTask) || fail "rosmsg show DeliveryTask failed"
grep -q '^bool has_robot$' <<<"$task" || fail "rosmsg show DeliveryTask: $task"
paths=$(rosmsg show rail_planner/ReservedPaths) || fail "rosmsg show ReservedPaths failed"
grep -q 'bool open_ended' <<<"$paths" || fail "rosmsg show ReservedPaths (nested): $paths"
add_task=$(rossrv show rail_planner/AddTask) || fail "rossrv show AddTask failed"
grep -q '^string error$' <<<"$add_task" || fail "rossrv show AddTask: $add_task"
# Debian's ROS is in the system Python; a pyenv shim on PATH would not see it.
/usr/bin/python3 -c '
import roslib.message
task = roslib.message.get_message_class("rail_planner/DeliveryTask")(task_id=1, from_station=339, to_station=1127)
assert task.PRIORITY_OF_ROBOT == 0 and not task.has_robot
assert roslib.message.get_service_class("rail_planner/ReportFault") is not None
' || fail "the Python messages do not import"
echo "devel_space_test: ok"
