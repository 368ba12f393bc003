#!/usr/bin/env bash
# Dumps the planner's output (bench_plan_dump) for 500 seeded targets on every shipped config into
# DIR (default results/plan-dump): one <config>.txt each. Compare two such folders with
#   bench/compare_plan_dumps.py DIR_A DIR_B
# Usage: bench/plan_dump.sh [DIR] [BUILD_DIR]   (BUILD_DIR default: build)
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-results/plan-dump}
bin=${2:-build}/bench/bench_plan_dump
mkdir -p "$out"
run() {  # config, extra args
  local cfg=$1; shift
  local name; name=$(basename "$cfg" .yaml)
  echo "plan_dump: $name" >&2
  "$bin" --config "$cfg" --targets "${TARGETS:-500}" --seed 1 "$@" > "$out/$name.tmp"
  mv "$out/$name.tmp" "$out/$name.txt"
}
run configs/panda_ball.yaml
run configs/panda_box.yaml
run configs/panda_ball_robust.yaml
run configs/panda_box_robust.yaml
run configs/kairos_panda_ball.yaml --distance 1.0,2.2 --height -0.4,-0.1
run configs/panda_pneumatic_pollen.yaml --distance 1.3,2.1 --height -0.3,0.0
run configs/panda_pneumatic_dishwasher.yaml --distance 1.3,2.1 --height -0.3,0.0
