#!/usr/bin/env bash
# Configures and builds throwkit into ./build (Release, -j2). Extra arguments go to cmake configure.
# When ROS 1 is installed, also builds the ROS package ros/throwkit_ros into build/ros (devel
# space: `source build/ros/devel/setup.bash`, docs/ros.md); THROWKIT_ROS=0 skips that.
set -euo pipefail
cd "$(dirname "$0")/.."
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release "$@" >/dev/null
cmake --build build -j"${THROWKIT_JOBS:-2}"
ros/build_ros.sh build
