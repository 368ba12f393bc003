#!/usr/bin/env bash
# Installs every Debian 12 package throwkit's build, tests and benchmarks need. Idempotent.
set -euo pipefail
PKGS=(
  build-essential cmake pkg-config git
  libeigen3-dev
  libompl-dev libboost-serialization-dev libboost-filesystem-dev libboost-system-dev
  libboost-dev
  libfcl-dev libccd-dev liboctomap-dev
  liburdfdom-dev liburdfdom-headers-dev
  libnlopt-dev libnlopt-cxx-dev
  libyaml-cpp-dev
  libignition-plugin-dev
  libmujoco-dev libgl-dev libglu1-mesa-dev libglfw3-dev libqhull-dev libegl-dev libgles-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  libcli11-dev nlohmann-json3-dev
  libtbb-dev
  libceres-dev libopencv-ml-dev
  coinor-libclp-dev glpk-utils libglpk-dev
  python3 python3-jsonschema
  pybind11-dev python3-dev python3-numpy python3-pytest python3-matplotlib python3-scipy
  # ROS 1 as Debian packages it (the throwkit_ros package and its rostest tests)
  ros-core-dev ros-message-generation libgeometry-msgs-dev libtrajectory-msgs-dev
  libsensor-msgs-dev libstd-msgs-dev librostest-dev python3-rostest python3-rospy
  python3-roslaunch rosbash python3-geometry-msgs python3-sensor-msgs python3-trajectory-msgs
  # headless browser for the viewer's rendering test
  chromium
)
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
missing=()
for p in "${PKGS[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ "${#missing[@]}" -eq 0 ]; then
  echo "install-deps: all ${#PKGS[@]} packages already installed"
  exit 0
fi
echo "install-deps: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
