#!/usr/bin/env bash
# Installs the Debian packages rail_planner needs; only the missing ones, so a
# machine that has them all returns in a second. Needs root (or sudo).
set -euo pipefail

PACKAGES=(
  build-essential cmake ninja-build pkg-config iproute2
  ros-core-dev ros-std-msgs ros-geometry-msgs ros-visualization-msgs catkin
  python3-rostopic python3-roslaunch python3-rostest python3-rosbag rosbash
  libeigen3-dev libboost-graph-dev libyaml-cpp-dev libgtest-dev libgmock-dev libbenchmark-dev
  liblcm-dev liblcm-bin libglib2.0-dev liblcm-java default-jdk-headless
  libcli11-dev nlohmann-json3-dev librsvg2-bin
  clang libclang-rt-14-dev
)

missing=()
for package in "${PACKAGES[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$package" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$package")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "[install_deps] all ${#PACKAGES[@]} packages present"
  exit 0
fi

SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
echo "[install_deps] installing ${#missing[@]} missing packages: ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -q
$SUDO apt-get install -y -q --no-install-recommends "${missing[@]}"
