#!/usr/bin/env python3
"""The speed cost of a flight model written in Python (issue 16, Deliver 3), measured in one
process against the C++ plugin with the same equations: flight/drag against the Python drag
model of python/tests/py_models.py (same coefficients, same integrator and tolerances).

Reports median and p99 (ms) and the ratio Python / C++ for
  - one propagate of a 1 s flight (FlightPlugin.propagate),
  - a BRT build without the cache (throwkit.build_brt(setup, cache=False)),
  - one plan (Planner.plan over a fixed list of targets, after a warm-up).
The C++ figures are the same-run baseline. Machines shared with builds give noisy absolute
figures; the ratios are the result.

    PYTHONPATH=<build>/python THROWKIT_CACHE_DIR=<build>/test_cache /usr/bin/python3 \
        bench/bench_python_flight.py [--config configs/panda_ball.yaml] [--brt-repeats 3] \
        [--full-brt] [--plans 60] [--json out.json]

By default the BRT uses a coarse landing grid (270 samples, the tests' config) so that the
Python build takes seconds; --full-brt uses the config's own (2160 samples).
"""
import argparse
import json
import os
import sys
import time

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "python", "tests"))
import throwkit  # noqa: E402
import py_models  # noqa: E402

SMALL_BRT = "\nbrt:\n  landing: {positions: 3, speeds: 9, angles: 10}\n"


def stats(samples_s):
    a = np.array(samples_s) * 1e3
    return {"n": len(a), "median_ms": float(np.median(a)), "p99_ms": float(np.percentile(a, 99))}


def timed(f, repeats):
    out = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        f()
        out.append(time.perf_counter() - t0)
    return out


def config_for(path, full, tmp):
    if full:
        return path
    src = os.path.dirname(os.path.abspath(path))
    text = open(path).read().replace("../", os.path.dirname(src) + "/")
    out = os.path.join(tmp, "bench_python_flight.yaml")
    with open(out, "w") as f:
        f.write(text + SMALL_BRT)
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--config", default=os.path.join(HERE, "..", "configs", "panda_ball.yaml"))
    ap.add_argument("--brt-repeats", type=int, default=3)
    ap.add_argument("--full-brt", action="store_true")
    ap.add_argument("--plans", type=int, default=60)
    ap.add_argument("--json", help="also write the figures to this file")
    a = ap.parse_args()
    py_models.register_all()
    cfg = config_for(a.config, a.full_brt, os.environ.get("TMPDIR", "/tmp"))
    rng = np.random.default_rng(1)
    targets = [(rng.uniform(0.7, 1.2), rng.uniform(-0.4, 0.4), -0.2) for _ in range(a.plans)]
    state = throwkit.ObjectState([0, 0, 0.5], [2.0, 0.5, 2.5])
    results = {"config": cfg, "plans": a.plans, "brt_repeats": a.brt_repeats}
    for alias in ("flight/drag", "flight/py_drag"):
        setup = throwkit.Setup.from_config(cfg, flight=alias)  # BRT from the cache or built once
        f = setup.flight
        r = {"propagate_1s": stats(timed(lambda: f.propagate(state, 1.0), 200))}
        print(f"{alias}: BRT builds ...", file=sys.stderr, flush=True)
        r["brt_build"] = stats(timed(lambda: throwkit.build_brt(setup, cache=False), a.brt_repeats))
        planner = throwkit.Planner(setup)
        for t in targets[:5]:
            planner.plan(target=t)  # warm-up
        times, ok = [], 0
        for t in targets:
            t0 = time.perf_counter()
            p = planner.plan(target=t)
            times.append(time.perf_counter() - t0)
            ok += p.feasible
        r["plan"] = stats(times)
        r["plan"]["feasible"] = ok
        results[alias] = r
    c, p = results["flight/drag"], results["flight/py_drag"]
    results["ratio_python_over_cpp"] = {k: {m: p[k][m] / c[k][m] for m in ("median_ms", "p99_ms")}
                                        for k in ("propagate_1s", "brt_build", "plan")}
    print(f"{'':14s} {'flight/drag median / p99 (ms)':>32s} {'flight/py_drag median / p99 (ms)':>34s} {'ratio (median)':>15s}")
    for k in ("propagate_1s", "brt_build", "plan"):
        print(f"{k:14s} {c[k]['median_ms']:15.3f} / {c[k]['p99_ms']:<14.3f} {p[k]['median_ms']:17.3f} / "
              f"{p[k]['p99_ms']:<14.3f} {results['ratio_python_over_cpp'][k]['median_ms']:13.1f}x")
    print(f"plans feasible: flight/drag {c['plan']['feasible']}/{a.plans}, flight/py_drag {p['plan']['feasible']}/{a.plans}")
    if a.json:
        with open(a.json, "w") as fh:
            json.dump(results, fh, indent=1)
    return 0


if __name__ == "__main__":
    sys.exit(main())
