#!/usr/bin/env bash
# Installs the Debian packages rail_planner needs; only the missing ones, so a
# machine that has them all returns in a second. Needs root (or sudo).
#
#   scripts/install_deps.sh [GROUP ...]     (default: all)
#
# Groups, so that a build installs only what it uses:
#   core   the library, the command line, its tests and benchmarks
#   ros    the ROS 1 node, its messages and rostests (Debian's ROS, in /usr)
#   lcm    the LCM types, the bridge and the robot agent
#   java   LCM's Java implementation (the wire-format interop test)
#   fuzz   clang and its runtime for the libFuzzer targets (scripts/fuzz.sh)
#   all    every group (scripts/test.sh builds and tests everything)
set -euo pipefail

CORE=(build-essential cmake ninja-build pkg-config
      libeigen3-dev libboost-graph-dev libyaml-cpp-dev libgtest-dev libgmock-dev libbenchmark-dev
      libcli11-dev nlohmann-json3-dev librsvg2-bin)
# iproute2: test/netns_run.sh (the ROS and LCM network tests run in a namespace of their own).
ROS=(ros-core-dev ros-std-msgs ros-geometry-msgs ros-visualization-msgs catkin
     python3-rostopic python3-roslaunch python3-rostest python3-rosbag rosbash iproute2)
LCM=(liblcm-dev liblcm-bin libglib2.0-dev iproute2)
JAVA=(liblcm-java default-jdk-headless)   # liblcm-java brings no JDK
FUZZ=(clang libclang-rt-14-dev)

groups=("$@")
if [ ${#groups[@]} -eq 0 ]; then groups=(all); fi
PACKAGES=()
for group in "${groups[@]}"; do
  case "$group" in
    core) PACKAGES+=("${CORE[@]}") ;;
    ros)  PACKAGES+=("${CORE[@]}" "${ROS[@]}") ;;
    lcm)  PACKAGES+=("${CORE[@]}" "${LCM[@]}") ;;
    java) PACKAGES+=("${JAVA[@]}") ;;
    fuzz) PACKAGES+=("${FUZZ[@]}") ;;
    all)  PACKAGES+=("${CORE[@]}" "${ROS[@]}" "${LCM[@]}" "${JAVA[@]}" "${FUZZ[@]}") ;;
    *) echo "[install_deps] unknown group '$group' (core, ros, lcm, java, fuzz, all)" >&2; exit 2 ;;
  esac
done
mapfile -t PACKAGES < <(printf '%s\n' "${PACKAGES[@]}" | awk '!seen[$0]++')

missing=()
for package in "${PACKAGES[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$package" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$package")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "[install_deps] all ${#PACKAGES[@]} packages of ${groups[*]} present"
  exit 0
fi

SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
echo "[install_deps] installing ${#missing[@]} missing packages (${groups[*]}): ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -q
$SUDO apt-get install -y -q --no-install-recommends "${missing[@]}"
