#!/usr/bin/env python3
"""Sweeps box targets over a grid on the floor, plans a throw to each and draws a success map:
per target the planner's outcome and, with --trials N, the share of N seeded simulation trials
(the perturbations of `throwkit simulate`) that end in the box.

    PYTHONPATH=<build>/python /usr/bin/python3 examples/python/sweep_success_map.py \
        [--config configs/panda_ball.yaml] [--x 0.5,1.6,12] [--y -0.7,0.7,15] [--z -0.2] \
        [--trials 5] [--seed 1] [--out success_map.png]
"""
import argparse
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import throwkit  # noqa: E402


def axis(text):
    lo, hi, n = text.split(",")
    return np.linspace(float(lo), float(hi), int(n))


def sweep(setup, xs, ys, z, trials, seed):
    """success[i, j] for target (xs[j], ys[i], z): NaN when the planner found no throw, else the
    simulated success rate (1 without trials: a verified plan)."""
    planner = throwkit.Planner(setup)
    success = np.full((len(ys), len(xs)), np.nan)
    statuses = {}
    total, done = len(xs) * len(ys), 0
    for i, y in enumerate(ys):
        for j, x in enumerate(xs):
            plan = planner.plan(target=(x, y, z))
            statuses[plan.status.name] = statuses.get(plan.status.name, 0) + 1
            if plan.feasible:
                success[i, j] = throwkit.simulate(setup, plan, trials=trials, seed=seed).success_rate if trials else 1.0
            done += 1
            print(f"\r{done}/{total} targets", end="", file=sys.stderr, flush=True)
    print(file=sys.stderr)
    return success, statuses


def draw(xs, ys, z, success, statuses, trials, out):
    fig, ax = plt.subplots(figsize=(7, 6))
    dx, dy = (xs[1] - xs[0]) / 2 if len(xs) > 1 else 0.05, (ys[1] - ys[0]) / 2 if len(ys) > 1 else 0.05
    extent = (xs[0] - dx, xs[-1] + dx, ys[0] - dy, ys[-1] + dy)
    cmap = plt.get_cmap("viridis").copy()
    cmap.set_bad("lightgrey")
    im = ax.imshow(np.ma.masked_invalid(success), origin="lower", extent=extent, vmin=0, vmax=1, cmap=cmap,
                   aspect="equal")
    fig.colorbar(im, ax=ax, label=f"success rate ({trials} simulated trials)" if trials else "verified plan")
    ax.plot(0, 0, "k^", ms=10, label="arm base")
    ax.set_xlabel("box x (m)")
    ax.set_ylabel("box y (m)")
    ax.set_title(f"box opening at z = {z} m; grey: no throw\n" +
                 ", ".join(f"{k}: {v}" for k, v in sorted(statuses.items())), fontsize=9)
    ax.legend(loc="upper left", fontsize=8)
    fig.tight_layout()
    fig.savefig(out, dpi=90)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--config", default="configs/panda_ball.yaml")
    ap.add_argument("--x", default="0.5,1.6,12", help="lo,hi,count (m)")
    ap.add_argument("--y", default="-0.7,0.7,15", help="lo,hi,count (m)")
    ap.add_argument("--z", type=float, default=-0.2, help="opening height (m, arm base frame)")
    ap.add_argument("--trials", type=int, default=0, help="simulation trials per feasible target (0: none)")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--out", default="success_map.png")
    a = ap.parse_args()
    setup = throwkit.Setup.from_config(a.config)
    xs, ys = axis(a.x), axis(a.y)
    success, statuses = sweep(setup, xs, ys, a.z, a.trials, a.seed)
    draw(xs, ys, a.z, success, statuses, a.trials, a.out)
    print(f"wrote {a.out}: {np.sum(~np.isnan(success))} of {success.size} targets planned")
    return 0


if __name__ == "__main__":
    sys.exit(main())
