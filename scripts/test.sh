#!/usr/bin/env bash
# The test command: installs what is missing, builds the core alone and then
# everything (ROS, LCM), runs the whole ctest suite both times, and builds an
# outside consumer against the installed package.
set -euo pipefail
cd "$(dirname "$0")/.."
ROOT=$(pwd)
JOBS=${JOBS:-$(nproc)}

scripts/install_deps.sh all

step() { printf '\n=== %s ===\n' "$*"; }

step "core only (ROS and LCM off)"
cmake -S . -B build/core -G Ninja -DCMAKE_BUILD_TYPE=Release \
  -DRAIL_PLANNER_BUILD_ROS=OFF -DRAIL_PLANNER_BUILD_LCM=OFF -DRAIL_PLANNER_BUILD_BENCH=ON \
  -DCMAKE_INSTALL_PREFIX="$ROOT/build/install"
cmake --build build/core -j "$JOBS"
(cd build/core && ctest --output-on-failure -j "$JOBS")

step "install and build an outside consumer (test/cmake_export)"
cmake --install build/core >/dev/null
cmake -S test/cmake_export -B build/cmake_export -G Ninja \
  -DCMAKE_PREFIX_PATH="$ROOT/build/install" -DCMAKE_BUILD_TYPE=Release
cmake --build build/cmake_export
build/cmake_export/consumer "$ROOT/config/workshop_demo.yaml"

step "everything (ROS and LCM on)"
cmake -S . -B build/full -G Ninja -DCMAKE_BUILD_TYPE=Release \
  -DRAIL_PLANNER_BUILD_ROS=ON -DRAIL_PLANNER_BUILD_LCM=ON -DRAIL_PLANNER_BUILD_BENCH=ON
cmake --build build/full -j "$JOBS"
(cd build/full && ctest --output-on-failure -j "$JOBS")

if [ -x scripts/fuzz.sh ]; then
  step "fuzz the loaders (bounded time)"
  FUZZ_SECONDS=${FUZZ_SECONDS:-20} scripts/fuzz.sh
fi

step "all tests passed"
