#!/usr/bin/env bash
# Replanning rate of throwkit_node against a 100 Hz box_pose stream, for configured rates
# (default 5 20 50 100 Hz; D4.5's loop ran at 5 Hz), each with its own roscore and node:
#   bench/bench_ros_replan.sh [build dir] [out dir]     (BENCH_DURATION=10 s per rate; RATES="5 20")
# Writes <out dir>/rate_<R>.json and summary.md (default out: bench/results/ros-<date>).
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
build="$(cd "${1:-$root/build}" && pwd)"
out="${2:-$root/bench/results/ros-$(date -u +%Y-%m-%d)}"
mkdir -p "$out"
out="$(cd "$out" && pwd)"
for r in ${RATES:-5 20 50 100}; do
  echo "== configured rate $r Hz" >&2
  BENCH_OUT="$out/rate_$r.json" "$root/tests/ros/run_ros_test.sh" "$build" configs/panda_ball.yaml \
    "$root/bench/bench_ros_replan.py" _rate:="$r" _commit_time:=0.1 >"$out/rate_$r.log" 2>&1 || { cat "$out/rate_$r.log"; exit 1; }
done
/usr/bin/python3 - "$out" <<'PY'
import json, pathlib, sys, subprocess
out = pathlib.Path(sys.argv[1])
rows = []
for f in sorted(out.glob("rate_*.json"), key=lambda p: float(p.stem[5:])):
    j = json.loads(f.read_text())
    n, p, e = j["node_latency_ms"] or {}, j["planner_ms"] or {}, j["end_to_end_ms"] or {}
    rows.append(f"| {j['configured_rate_hz']:g} | {j['achieved_rate_hz']} | {j['median_interval_s']} | {j['replan_attempts']} | "
                f"{j['throws_committed']} | {n.get('median')} / {n.get('p99')} | {p.get('median')} / {p.get('p99')} | "
                f"{j['node_over_planner_median']} | {e.get('median')} / {e.get('p99')} |")
head = ("| configured Hz | achieved Hz (attempts / armed s) | median interval s | attempts | throws | node latency ms median / p99 "
        "| planner ms median / p99 | node / planner | end-to-end ms median / p99 |\n|---|---|---|---|---|---|---|---|---|")
commit = subprocess.run(["git", "-C", str(out), "rev-parse", "--short", "HEAD"], capture_output=True, text=True).stdout.strip()
(out / "summary.md").write_text(
    "# throwkit_node replanning against a 100 Hz box_pose stream\n\n"
    f"Command: `bench/bench_ros_replan.sh build {out.name}` at commit {commit} (configs/panda_ball.yaml, commit_time 0.1 s).\n\n"
    + head + "\n" + "\n".join(rows) + "\n")
print((out / "summary.md").read_text())
PY
