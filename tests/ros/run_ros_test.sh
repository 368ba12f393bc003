#!/usr/bin/env bash
# Runs one ROS test against a real roscore on a free loopback port (docs/ros.md, "Tests"):
#   run_ros_test.sh <build dir> <config> <test.py> [node params as _name:=value ...]
# Starts `roscore -p PORT` (ROS_MASTER_URI=http://127.0.0.1:PORT, ROS_HOSTNAME=127.0.0.1), then
# throwkit_node with the config (from the source tree as working directory), waits for its
# services, runs the rospy test with /usr/bin/python3, and stops the node and roscore on every
# exit path. Exit 77 (ctest: skipped) when ROS 1 is not installed.
set -euo pipefail
build="$(cd "$1" && pwd)"; config="$2"; test_py="$(cd "$(dirname "$3")" && pwd)/$(basename "$3")"; shift 3
root="$(cd "$(dirname "$0")/../.." && pwd)"
if ! command -v roscore >/dev/null || [ ! -f /usr/share/catkin/cmake/catkinConfig.cmake -a -z "$(ls /opt/ros 2>/dev/null)" ]; then
  echo "SKIP: ROS 1 is not installed (roscore / catkin missing; scripts/install-deps.sh installs them)"
  exit 77
fi
if [ ! -f "$build/ros/devel/setup.bash" ]; then
  echo "FAIL: $build/ros/devel/setup.bash missing: build the ROS package (scripts/build.sh or ros/build_ros.sh $build)"
  exit 1
fi
log="$(mktemp -d "${TMPDIR:-/tmp}/throwkit-ros-test.XXXXXX")"
core_pid=""; node_pid=""
cleanup() {
  local rc=$?
  [ -n "$node_pid" ] && kill -INT "$node_pid" 2>/dev/null && { for _ in $(seq 50); do kill -0 "$node_pid" 2>/dev/null || break; sleep 0.1; done; kill -KILL "$node_pid" 2>/dev/null || true; }
  [ -n "$core_pid" ] && kill -INT "$core_pid" 2>/dev/null && { for _ in $(seq 50); do kill -0 "$core_pid" 2>/dev/null || break; sleep 0.1; done; kill -KILL "$core_pid" 2>/dev/null || true; }
  if [ "$rc" != 0 ]; then
    echo "---- node log ($log/node.log)"; tail -n 40 "$log/node.log" 2>/dev/null || true
    echo "---- roscore log"; tail -n 20 "$log/roscore.log" 2>/dev/null || true
  fi
  rm -rf "$log"
  exit "$rc"
}
trap cleanup EXIT
trap 'exit 130' INT TERM

# shellcheck disable=SC1091
set +u; source "$build/ros/devel/setup.bash"; set -u
port=$(/usr/bin/python3 -c 'import socket; s=socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])')
export ROS_MASTER_URI="http://127.0.0.1:$port" ROS_HOSTNAME=127.0.0.1 ROS_LOG_DIR="$log/ros"
export THROWKIT_BIN="$build/bin/throwkit" THROWKIT_ROOT="$root" THROWKIT_CONFIG="$config"
cd "$root"
roscore -p "$port" >"$log/roscore.log" 2>&1 &
core_pid=$!
for _ in $(seq 100); do rosparam list >/dev/null 2>&1 && break; kill -0 "$core_pid" || { echo "roscore died"; exit 1; }; sleep 0.1; done
rosparam list >/dev/null 2>&1 || { echo "FAIL: roscore on port $port did not answer within 10 s"; exit 1; }
rosrun throwkit_ros throwkit_node _config:="$config" "$@" >"$log/node.log" 2>&1 &
node_pid=$!
export THROWKIT_NODE_PID=$node_pid
/usr/bin/python3 "$test_py"
