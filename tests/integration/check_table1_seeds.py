#!/usr/bin/env python3
"""`throwkit bench table1 --seeds N` / `--seed-list`: the summary over seeds equals an independent
recomputation from the per-seed files <out>/seed<S>/table1.json (mean, sample standard deviation and
the 95 % Student-t interval, with the t quantile from scipy.stats), on a tiny run (a few throws of
two configs). Also: --seed-list with two seeds (t with 1 degree of freedom), --reuse reproduces the
summary without rerunning, and bad input (a seed twice, --seeds with --seed) exits non-zero with a
message naming the option.

usage: check_table1_seeds.py <throwkit binary> <source dir> <work dir>
Exit 77 (skipped) when no simulator plugin is loaded.
"""
import json
import math
import os
import shutil
import subprocess
import sys

from scipy import stats

CLI, SRC, WORK = sys.argv[1], sys.argv[2], sys.argv[3]
FAILS = []


def fail(msg):
    FAILS.append(msg)
    print("FAIL", msg)


def run(args, expect=0):
    p = subprocess.run([CLI] + args, capture_output=True, text=True, timeout=240)
    if (p.returncode == 0) != (expect == 0):
        fail("%s exited %d (expected %s)\nstderr: %s" % (" ".join(args), p.returncode, expect, p.stderr[-2000:]))
    return p


def figure(entry, name):
    """A figure of one config entry of a per-seed table1.json, computed here from its fields."""
    if name == "planned_share":
        return entry["feasible"] / entry["throws"]
    if name == "in_box_thrown":
        return entry["success_rate_simulated"]
    if name == "in_box_all":
        return entry["success_rate_all_targets"]
    if name == "landing_error_mean_m":
        return entry["landing_error_m"]["mean"]
    if name == "landing_error_max_m":
        return entry["landing_error_m"]["max"]
    raise KeyError(name)


def close(a, b, tol=2e-6):
    if a is None or b is None:
        return a is None and b is None
    return abs(a - b) <= tol


def check_summary(out, summary, seeds, label):
    per = []
    for s in seeds:
        with open(os.path.join(out, "seed%d" % s, "table1.json")) as f:
            per.append(json.load(f))
        if per[-1]["seed"] != s:
            fail("%s: seed%d/table1.json has seed %s" % (label, s, per[-1]["seed"]))
    if summary["seeds"] != seeds:
        fail("%s: summary seeds %s, expected %s" % (label, summary["seeds"], seeds))
    n = len(seeds)
    t = stats.t.ppf(0.975, n - 1)
    if not close(summary["interval"]["t_quantile"], t, 1e-5):
        fail("%s: t quantile %s, scipy gives %.6f" % (label, summary["interval"]["t_quantile"], t))
    names = ["planned_share", "in_box_thrown", "in_box_all", "landing_error_mean_m", "landing_error_max_m"]
    for k, row in enumerate(summary["configs"]):
        for name in names:
            vals = [figure(p["configs"][k], name) for p in per]
            vals = [v for v in vals if v is not None and math.isfinite(v)]
            got = row["figures"][name]
            mean = sum(vals) / len(vals)
            sd = math.sqrt(sum((v - mean) ** 2 for v in vals) / (len(vals) - 1))
            # n = seeds where the figure is defined (a seed without a simulated throw has no error)
            hw = stats.t.ppf(0.975, len(vals) - 1) * sd / math.sqrt(len(vals))
            want = {"mean": mean, "sd": sd, "half_width": hw, "lo": mean - hw, "hi": mean + hw}
            for key, w in want.items():
                if not close(got[key], w):
                    fail("%s: %s %s %s = %s, recomputed from %s gives %.7f" %
                         (label, row["config"], name, key, got[key], vals, w))
            if got["n"] != len(vals) or got["missing"] != n - len(vals):
                fail("%s: %s %s n = %s, expected %d" % (label, row["config"], name, got["n"], len(vals)))


def main():
    p = run(["plugins", "--json"])
    kinds = {x["kind"] for x in json.loads(p.stdout).get("plugins", [])} if p.returncode == 0 else set()
    if "sim" not in kinds:
        print("SKIP: no simulator plugin loaded (MuJoCo not built)")
        return 77
    shutil.rmtree(WORK, ignore_errors=True)
    os.makedirs(WORK)
    cfgs = [os.path.join(SRC, "configs", c) for c in ("panda_ball_robust.yaml", "panda_pneumatic_pollen.yaml")]

    out = os.path.join(WORK, "three")
    p = run(["bench", "table1", "--configs"] + cfgs + ["--seeds", "3", "--throws", "3", "--out", out, "--json"])
    if p.returncode != 0:
        return 1
    printed = json.loads(p.stdout)
    with open(os.path.join(out, "table1_seeds.json")) as f:
        written = json.load(f)
    if printed != written:
        fail("--json output differs from table1_seeds.json")
    check_summary(out, written, [1, 2, 3], "--seeds 3")
    md = open(os.path.join(out, "table1_seeds.md")).read()
    if "Student-t" not in md or "## Per seed" not in md:
        fail("table1_seeds.md lacks the interval's name or the per-seed table")
    if "seed 3 (3 of 3)" not in p.stderr:
        fail("no per-seed progress on stderr: %s" % p.stderr[-500:])

    # --reuse: the same summary from the stored seeds, nothing rerun
    p = run(["bench", "table1", "--configs"] + cfgs + ["--seeds", "3", "--throws", "3", "--out", out, "--json",
                                                         "--reuse"])
    if p.stderr.count("reused") != 3:
        fail("--reuse did not reuse the 3 seeds: %s" % p.stderr[-800:])
    elif json.loads(p.stdout)["configs"] != written["configs"]:
        fail("--reuse gives another summary")
    # --reuse with other throws reruns (the stored seeds were made otherwise)
    out2 = os.path.join(WORK, "list")
    shutil.copytree(os.path.join(out, "seed2"), os.path.join(out2, "seed2"))
    p = run(["bench", "table1", "--configs"] + cfgs + ["--seed-list", "2,5", "--throws", "2", "--out", out2, "--json",
                                                         "--reuse"])
    if "reused" in p.stderr:
        fail("--reuse reused a seed made with 3 throws for a 2-throw run")
    if p.returncode == 0:
        check_summary(out2, json.loads(p.stdout), [2, 5], "--seed-list 2,5")

    p = run(["bench", "table1", "--configs", cfgs[0], "--seed-list", "4,4", "--throws", "1", "--out", out2], expect=1)
    if "--seed-list" not in p.stderr:
        fail("a seed twice: the message does not name --seed-list: %s" % p.stderr)
    p = run(["bench", "table1", "--configs", cfgs[0], "--seeds", "2", "--seed", "3", "--out", out2], expect=1)
    if "--seed" not in p.stderr:
        fail("--seeds with --seed: the message does not name the options: %s" % p.stderr)
    print("%d failure(s)" % len(FAILS))
    return 1 if FAILS else 0


if __name__ == "__main__":
    sys.exit(main())
