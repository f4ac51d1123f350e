#!/usr/bin/env bash
# Three robot agents as separate processes on udpm://, inside the network
# namespace test/netns_run.sh makes, and lcm_fleet_check as their planner and
# judge. SCENARIO fault (the default): robot 2 breaks down 5 s after its
# first reservation and is repaired 4 s later. late: robot 2 is stopped
# 0.5 s after it sets off, for 25 s (still in the zone of M2 = 579, where
# robot 3 is to follow it 22 s later), and the others follow the pass order.
# Every agent is started with setsid and stopped by its PID (SIGTERM), and
# must exit 0.
#   fleet_run.sh ROBOT CHECK CONFIG REQUESTS [SCENARIO]
set -euo pipefail
robot="$1"
check="$2"
config="$3"
requests="$4"
scenario="${5:-fault}"
case "$scenario" in
  fault) robot2=(--fault-at 5 --repair-after 4); filter=LcmFleetRun.RobotsFollowTheirReservationsWithoutConflict ;;
  late) robot2=(--delay-after-departure 0.5 --delay-for 25); filter=LcmFleetRun.ALateRobotsFollowersWaitForItByThePassOrder ;;
  *) echo "fleet_run.sh: unknown scenario $scenario"; exit 2 ;;
esac
url="udpm://239.255.76.67:7667?ttl=0"
work=$(mktemp -d)

pids=()
stop() {
  for pid in "${pids[@]}"; do kill -TERM -- "-$pid" 2>/dev/null || true; done
  for pid in "${pids[@]}"; do wait "$pid" 2>/dev/null || true; done
}
trap stop EXIT

for id in 1 2 3; do
  extra=()
  if [ "$id" = 2 ]; then extra=("${robot2[@]}"); fi
  setsid "$robot" --id "$id" --config "$config" --lcm-url "$url" --rate 20 "${extra[@]}" >"$work/robot$id.log" 2>&1 &
  pids+=($!)
done

status=0
timeout 80 "$check" "$url" "$config" "$requests" --gtest_filter="$filter" || status=$?

for i in "${!pids[@]}"; do
  pid=${pids[$i]}
  if ! kill -0 "$pid" 2>/dev/null; then echo "robot $((i + 1)) is not running any more"; status=1; continue; fi
  kill -TERM "$pid"
  robot_status=0
  wait "$pid" || robot_status=$?
  if [ "$robot_status" -ne 0 ]; then echo "robot $((i + 1)) exited with $robot_status on SIGTERM"; status=1; fi
done
pids=()
for id in 1 2 3; do echo "--- robot $id"; cat "$work/robot$id.log"; done
exit "$status"
