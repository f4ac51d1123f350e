#!/usr/bin/env bash
# Fuzzes the loaders with libFuzzer for a bounded time: builds the targets of
# test/fuzz/ with clang (address + undefined sanitizers) in build/fuzz, then
# runs each for FUZZ_SECONDS seconds (default 20), FUZZ_PARALLEL at a time
# (default 2). Exits non-zero when any target finds a crash; the input is then
# under build/fuzz/artifacts/<target>/ (fix the bug, and keep the input as a
# regression test under test/regression/inputs/<target>/).
set -euo pipefail
cd "$(dirname "$0")/.."

FUZZ_SECONDS=${FUZZ_SECONDS:-20}
FUZZ_PARALLEL=${FUZZ_PARALLEL:-2}
BUILD=${FUZZ_BUILD_DIR:-build/fuzz}
TARGETS=(fuzz_workshop_config fuzz_raster fuzz_moving_ai_map fuzz_moving_ai_scenario)

if ! command -v clang++ >/dev/null; then
  echo "fuzz.sh: clang++ is needed for libFuzzer" >&2
  exit 1
fi

mkdir -p "$BUILD"
cmake -S . -B "$BUILD" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_CXX_COMPILER=clang++ -DRAIL_PLANNER_BUILD_FUZZ=ON \
  -DRAIL_PLANNER_BUILD_TESTS=OFF -DRAIL_PLANNER_BUILD_BENCH=OFF -DRAIL_PLANNER_BUILD_CLI=OFF \
  -DRAIL_PLANNER_BUILD_ROS=OFF -DRAIL_PLANNER_BUILD_LCM=OFF >"$BUILD/configure.log" ||
  { cat "$BUILD/configure.log" >&2; exit 1; }
cmake --build "$BUILD" --target "${TARGETS[@]}" -j "${JOBS:-$(nproc)}"

export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1}

declare -A PID_OF=()
failed=()

# Starts one target in the background; its working corpus starts from the seeds.
start() {
  local target=$1
  local work="$BUILD/corpus/$target" artifacts="$BUILD/artifacts/$target"
  mkdir -p "$work" "$artifacts"
  local extra=()
  local dict="test/fuzz/${target#fuzz_}.dict"
  [ -f "$dict" ] && extra+=("-dict=$dict")
  "$BUILD/test/fuzz/$target" "$work" "test/fuzz/corpus/$target" \
    -max_total_time="$FUZZ_SECONDS" -timeout=10 -rss_limit_mb=2048 -max_len=4096 \
    -print_final_stats=1 -artifact_prefix="$artifacts/" "${extra[@]}" \
    >"$BUILD/$target.log" 2>&1 &
  PID_OF[$target]=$!
}

finish() {
  local target=$1
  if wait "${PID_OF[$target]}"; then
    local runs
    runs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$BUILD/$target.log" | grep -o '[0-9]*$' || echo '?')
    echo "fuzz.sh: $target: no crash in ${FUZZ_SECONDS} s ($runs inputs)"
  else
    echo "fuzz.sh: $target FOUND A CRASH; log: $BUILD/$target.log" >&2
    tail -n 40 "$BUILD/$target.log" >&2
    ls -1 "$BUILD/artifacts/$target" >&2 || true
    failed+=("$target")
  fi
}

running=()
for target in "${TARGETS[@]}"; do
  start "$target"
  running+=("$target")
  if [ "${#running[@]}" -ge "$FUZZ_PARALLEL" ]; then
    finish "${running[0]}"
    running=("${running[@]:1}")
  fi
done
for target in "${running[@]}"; do finish "$target"; done

if [ "${#failed[@]}" -gt 0 ]; then
  echo "fuzz.sh: crashes in: ${failed[*]}" >&2
  echo "reproduce with: $BUILD/test/fuzz/<target> $BUILD/artifacts/<target>/<file>" >&2
  exit 1
fi
echo "fuzz.sh: all ${#TARGETS[@]} targets ran ${FUZZ_SECONDS} s without a crash"
