"""Python flight models the tests register: quadratic drag written as flight/drag writes it
(plugins/flight_drag/flight_drag.cpp: a = -g e_z - k |v| v, k = rho C_d A / (2 m), the same
parameters and defaults, the same order of floating-point operations), gravity with its closed
form, and a model that fails on purpose."""
import math

import throwkit


def _physical(params, key, default, lower, open_bound, unit):
    v = params.get(key, default)
    if not isinstance(v, float) or not math.isfinite(v) or (v <= lower if open_bound else v < lower):
        params.fail(key, f"= {v} is not physical: expected a finite value {'>' if open_bound else '>='} {lower} {unit}")
    return v


class PyDrag(throwkit.FlightModel):
    drag = True

    def configure(self, params, context):
        m = _physical(params, "mass", context["mass"], 0.0, True, "kg")
        cd = _physical(params, "drag_coefficient", context["drag_coefficient"], 0.0, False, "")
        area = _physical(params, "reference_area", context["reference_area"], 0.0, False, "m^2")
        rho = _physical(params, "air_density", context["air_density"], 0.0, False, "kg/m^3")
        self.g = _physical(params, "gravity", context["gravity"], 0.0, True, "m/s^2")
        self.k = rho * cd * area / (2.0 * m)

    def acceleration(self, state):
        vx, vy, vz = state.v
        c = self.k * math.sqrt(vx * vx + vy * vy + vz * vz)
        return (-c * vx, -c * vy, -self.g - c * vz)


class PyGravityClosedForm(throwkit.FlightModel):
    """Gravity only, with its closed form as propagate (no integration)."""

    def configure(self, params, context):
        self.g = _physical(params, "gravity", context["gravity"], 0.0, True, "m/s^2")

    def acceleration(self, state):
        return (0.0, 0.0, -self.g)

    def propagate(self, state, dt):
        p = state.p + state.v * dt
        p[2] -= 0.5 * self.g * dt * dt
        v = state.v.copy()
        v[2] -= self.g * dt
        return throwkit.ObjectState(p, v)


class FailingModel(throwkit.FlightModel):
    """Raises from acceleration once it has been called `fail_after` times."""

    def configure(self, params, context):
        self.fail_after = int(params.get("fail_after", 0.0))
        self.calls = 0

    def acceleration(self, state):
        self.calls += 1
        if self.calls > self.fail_after:
            raise ValueError(f"model broke on call {self.calls}")
        return (0.0, 0.0, -9.81)


def register_all():
    throwkit.register_flight_model("flight/py_drag", PyDrag, replace=True)
    throwkit.register_flight_model("flight/py_gravity", PyGravityClosedForm, replace=True)
    throwkit.register_flight_model("flight/py_failing", FailingModel, replace=True)
