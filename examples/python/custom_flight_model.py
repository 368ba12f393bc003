#!/usr/bin/env python3
"""A flight model written in Python: quadratic air drag with a drag coefficient that grows with
speed (a stand-in for a learned model), registered under an alias and used to plan a throw. The
plot compares its predicted flight with the library's flight/drag (constant C_d) for the same
release.

    PYTHONPATH=<build>/python /usr/bin/python3 examples/python/custom_flight_model.py \
        [--config configs/panda_ball.yaml] [--cd-slope 0.5] [--out custom_flight.png]
"""
import argparse
import math
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import throwkit  # noqa: E402


class SpeedDependentDrag(throwkit.FlightModel):
    """a = -g e_z - k(|v|) |v| v with k = rho C_d(|v|) A / (2 m), C_d(s) = C_d0 + slope * s.
    The object's mass, C_d0 and area and the config's air density and gravity are the defaults."""

    drag = True

    def configure(self, params, context):
        self.m = params.get("mass", context["mass"])
        self.cd0 = params.get("drag_coefficient", context["drag_coefficient"])
        self.slope = params.get("cd_slope", 0.0)  # 1/(m/s)
        self.area = params.get("reference_area", context["reference_area"])
        self.rho = params.get("air_density", context["air_density"])
        self.g = params.get("gravity", context["gravity"])
        for key, v in (("mass", self.m), ("gravity", self.g)):
            if not v > 0:
                params.fail(key, f"= {v}: must be > 0")
        for key, v in (("drag_coefficient", self.cd0), ("cd_slope", self.slope), ("reference_area", self.area),
                       ("air_density", self.rho)):
            if not v >= 0:
                params.fail(key, f"= {v}: must be >= 0")

    def acceleration(self, state):
        vx, vy, vz = state.v
        s = math.sqrt(vx * vx + vy * vy + vz * vz)
        c = self.rho * (self.cd0 + self.slope * s) * self.area / (2 * self.m) * s
        return (-c * vx, -c * vy, -self.g - c * vz)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--config", default="configs/panda_ball.yaml")
    ap.add_argument("--target", default="1.2,0.0,-0.2", help="x,y,z (m), arm base frame")
    ap.add_argument("--cd-slope", type=float, default=0.5, help="growth of C_d per m/s of speed")
    ap.add_argument("--out", default="custom_flight.png")
    a = ap.parse_args()

    throwkit.register_flight_model("flight/speed_drag", SpeedDependentDrag, replace=True)
    setup = throwkit.Setup.from_config(a.config, progress=True, flight="flight/speed_drag",
                                       flight_params={"cd_slope": a.cd_slope})
    target = tuple(float(v) for v in a.target.split(","))
    plan = throwkit.Planner(setup).plan(target=target)
    if not plan.feasible:
        print(f"infeasible ({plan.status.name}): {plan.reason}", file=sys.stderr)
        return 2
    ref = throwkit.make_flight_model("flight/drag", setup)
    release = throwkit.ObjectState(plan.release.position, plan.release.velocity)
    n = len(plan.predicted_flight)
    constant = ref.sample(release, 0.01, n - 1)[:, :3]
    # Where the constant-C_d model would land the same release (crossing the opening height).
    t_ref = ref.time_to_height(release, target[2])
    miss = np.linalg.norm(ref.propagate(release, t_ref).p[:2] - plan.predicted_landing[:2]) if t_ref > 0 else math.nan

    fig, ax = plt.subplots(figsize=(7, 4.5))
    r = lambda p: np.hypot(p[:, 0] - p[0, 0], p[:, 1] - p[0, 1])  # noqa: E731 (distance along the throw)
    ax.plot(r(plan.predicted_flight), plan.predicted_flight[:, 2], label=f"flight/speed_drag (slope {a.cd_slope})")
    ax.plot(r(constant), constant[:, 2], "--", label="flight/drag (constant C_d)")
    ax.axhline(target[2], color="r", lw=1, label="box opening height")
    ax.set_xlabel("distance from release (m)")
    ax.set_ylabel("z (m)")
    ax.set_title(f"planned with a Python flight model: release {np.linalg.norm(plan.release.velocity):.3f} m/s "
                 f"at t = {plan.release.time:.3f} s;\nconstant C_d would land {1000 * miss:.1f} mm away", fontsize=9)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(a.out, dpi=90)
    print(f"wrote {a.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
