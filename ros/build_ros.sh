#!/usr/bin/env bash
# Builds the catkin package ros/throwkit_ros into <build>/ros (devel space <build>/ros/devel)
# against the main build in <build> (default: build). Exit 0 with a message when ROS 1 (catkin)
# is not installed; THROWKIT_ROS=0 skips it too. Called by scripts/build.sh and by the ros_build
# test (the fixture of the ROS tests).
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
build="$(cd "${1:-$root/build}" && pwd)"
ros_prefix=""
if [ -f /usr/share/catkin/cmake/catkinConfig.cmake ]; then
  ros_prefix=/usr
else
  for d in /opt/ros/*; do [ -f "$d/share/catkin/cmake/catkinConfig.cmake" ] && ros_prefix=$d; done
fi
if [ "${THROWKIT_ROS:-1}" = 0 ]; then echo "build_ros.sh: THROWKIT_ROS=0: the ROS package is not built"; exit 0; fi
if [ -z "$ros_prefix" ]; then
  echo "build_ros.sh: ROS 1 (catkin) not found: the ROS package is not built (scripts/install-deps.sh installs it)"
  exit 0
fi
if [ ! -f "$build/throwkit-build/throwkitConfig.cmake" ]; then
  echo "build_ros.sh: $build/throwkit-build/throwkitConfig.cmake missing: configure the main build first" >&2
  exit 1
fi
# The main build's compiler launcher (e.g. ccache) is reused.
launcher=$(sed -n 's/^CMAKE_CXX_COMPILER_LAUNCHER:[A-Z]*=//p' "$build/CMakeCache.txt")
# Configured once (catkin's configure takes ~10 s); later builds re-run it only when a CMake
# input changed (cmake --build does that).
[ -f "$build/ros/CMakeCache.txt" ] || cmake -S "$root/ros/throwkit_ros" -B "$build/ros" -DCMAKE_BUILD_TYPE=Release -DPYTHON_EXECUTABLE=/usr/bin/python3 \
  -DCMAKE_PREFIX_PATH="$ros_prefix" -Dthrowkit_DIR="$build/throwkit-build" -DCATKIN_ENABLE_TESTING=OFF \
  ${launcher:+-DCMAKE_CXX_COMPILER_LAUNCHER=$launcher} >/dev/null
cmake --build "$build/ros" -j"${THROWKIT_JOBS:-2}"
