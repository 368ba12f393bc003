#!/usr/bin/env python3
"""Plans the default throw of a config and plots it with matplotlib (headless Agg backend):
joint positions and velocities, the tool speed against the robot's Cartesian cap, and side and
top views of the object's path (carried, then flying) with the box opening.

    PYTHONPATH=<build>/python /usr/bin/python3 examples/python/plan_and_plot.py \
        [--config configs/panda_ball.yaml] [--target X,Y,Z] [--out plan.png]
"""
import argparse
import json
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import throwkit  # noqa: E402


def box_outline(centre, size):
    """Corners (closed) of the box opening, size = (x, y) in m, in the horizontal plane."""
    hx, hy = size[0] / 2, size[1] / 2
    xs = centre[0] + np.array([-hx, hx, hx, -hx, -hx])
    ys = centre[1] + np.array([-hy, -hy, hy, hy, -hy])
    return xs, ys


def plot(plan, setup, out):
    j = json.loads(plan.to_json())
    tool = np.array(j["tool_path"]["tool"])           # tool link position at every sample (m)
    carried = np.array(j["tool_path"]["object_centre"])
    speed = np.linalg.norm(np.gradient(tool, plan.t, axis=0), axis=1)  # finite difference (m/s)
    flight = plan.predicted_flight
    centre, size = j["target"], j["box_size"]
    t_rel = plan.release.time

    fig, ax = plt.subplots(2, 2, figsize=(11, 8))
    for k, name in enumerate(plan.joint_names):
        ax[0, 0].plot(plan.t, plan.q[:, k], label=name)
        ax[0, 1].plot(plan.t, plan.qd[:, k])
    for a, ylabel in ((ax[0, 0], "q (rad)"), (ax[0, 1], "qd (rad/s)")):
        a.axvline(t_rel, color="k", ls="--", lw=0.8)
        a.set_xlabel("t (s)")
        a.set_ylabel(ylabel)
    ax[0, 0].legend(fontsize=6)
    twin = ax[0, 1].twinx()
    twin.plot(plan.t, speed, color="k", lw=1.5, label="tool speed")
    if setup.tool_speed_limit > 0:
        twin.axhline(setup.tool_speed_limit, color="r", lw=1, label="cap")
    twin.set_ylabel("tool speed (m/s)")
    twin.legend(fontsize=7, loc="upper left")

    ax[1, 0].plot(np.hypot(carried[:, 0], carried[:, 1]), carried[:, 2], label="carried")
    ax[1, 0].plot(np.hypot(flight[:, 0], flight[:, 1]), flight[:, 2], label="flight")
    r_box = np.hypot(centre[0], centre[1])
    ax[1, 0].plot([r_box - size[0] / 2, r_box + size[0] / 2], [centre[2]] * 2, "r", lw=3, label="opening")
    ax[1, 0].set_xlabel("distance from base (m)")
    ax[1, 0].set_ylabel("z (m)")
    ax[1, 0].set_title("side view (approx., along the throw)")
    ax[1, 0].legend(fontsize=7)
    ax[1, 1].plot(carried[:, 0], carried[:, 1], label="carried")
    ax[1, 1].plot(flight[:, 0], flight[:, 1], label="flight")
    ax[1, 1].plot(*box_outline(centre, size), "r", label="opening")
    ax[1, 1].set_aspect("equal")
    ax[1, 1].set_xlabel("x (m)")
    ax[1, 1].set_ylabel("y (m)")
    ax[1, 1].set_title("top view")
    ax[1, 1].legend(fontsize=7)
    fig.suptitle(f"throw to {tuple(round(c, 3) for c in centre)}: release at {t_rel:.3f} s, "
                 f"{np.linalg.norm(plan.release.velocity):.2f} m/s")
    fig.tight_layout()
    fig.savefig(out, dpi=90)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--config", default="configs/panda_ball.yaml")
    ap.add_argument("--target", help="x,y,z (m); default: the config's default target")
    ap.add_argument("--out", default="plan.png")
    a = ap.parse_args()
    setup = throwkit.Setup.from_config(a.config)
    target = tuple(float(v) for v in a.target.split(",")) if a.target else tuple(setup.default_target)
    plan = throwkit.Planner(setup).plan(target=target)
    if not plan.feasible:
        print(f"infeasible ({plan.status.name}): {plan.reason}", file=sys.stderr)
        return 2
    plot(plan, setup, a.out)
    print(f"wrote {a.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
