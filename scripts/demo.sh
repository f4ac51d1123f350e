#!/usr/bin/env bash
# The main job on the embedded default: installs what is missing, builds the
# command line, and runs it on config/workshop_demo.yaml. Outputs go to
# out/demo/ (override with OUT=...). It ends with a bounded live run (about
# 40 s: the ROS node, the LCM bridge and six robot agents in a network
# namespace of its own, scripts/live_demo.sh); LIVE=0 skips it.
set -euo pipefail
cd "$(dirname "$0")/.."
ROOT=$(pwd)
OUT=${OUT:-$ROOT/out/demo}
CONFIG=${CONFIG:-$ROOT/config/workshop_demo.yaml}

LIVE=${LIVE:-1}
if [ "$LIVE" = 1 ]; then scripts/install_deps.sh core ros lcm; else scripts/install_deps.sh core; fi

cmake -S . -B build/demo -G Ninja -DCMAKE_BUILD_TYPE=Release \
  -DRAIL_PLANNER_BUILD_ROS=OFF -DRAIL_PLANNER_BUILD_LCM=OFF \
  -DRAIL_PLANNER_BUILD_TESTS=OFF -DRAIL_PLANNER_BUILD_BENCH=OFF >/dev/null
cmake --build build/demo --target rail_planner_cli -j "$(nproc)"
RP=build/demo/src/cli/rail_planner
mkdir -p "$OUT"

echo
echo "=== the track: $CONFIG ==="
$RP map info "$CONFIG"
$RP render --config "$CONFIG" --out "$OUT/map.svg"

if $RP --help | grep -q '^ *route'; then
  echo
  echo "=== a classic Dijkstra route with its Table 1 windows ==="
  $RP route --config "$CONFIG" --from 339 --to 1127 --out "$OUT/route.json"
fi

if $RP --help | grep -q '^ *plan'; then
  for scenario in config/scenarios/*.yaml; do
    name=$(basename "$scenario" .yaml)
    echo
    echo "=== scenario $name ==="
    $RP plan --config "$CONFIG" --scenario "$name" --out "$OUT/$name"
  done
fi

echo
echo "outputs are in $OUT:"
find "$OUT" -type f | sort | sed "s|^$ROOT/||"

if [ "$LIVE" = 1 ]; then
  echo
  echo "=== live: node + LCM bridge + six robot agents (scripts/live_demo.sh, ~40 s) ==="
  scripts/live_demo.sh build/full
fi
