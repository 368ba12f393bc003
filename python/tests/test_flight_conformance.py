"""The FlightModel conformance checks (tests/conformance/flight_conformance.cpp), ported to pytest
and run through the library's checked FlightModel interface (throwkit.make_flight_model) on the
C++ plugins flight/gravity and flight/drag and on Python models registered at run time
(py_models.py): a Python model must pass what every C++ flight plugin passes. Same tolerances as
the C++ suite; fewer random states (each Python model call is a Python round trip). Seeded;
failures print the state."""
import math

import numpy as np
import pytest

import throwkit
import py_models

MODELS = ["flight/gravity", "flight/drag", "flight/py_drag", "flight/py_gravity"]


@pytest.fixture(scope="module", autouse=True)
def registered():
    py_models.register_all()


def random_states(n, seed):
    """Release-like states: positions within 2 m, speeds up to 6 m/s per axis (as the C++ suite)."""
    rng = np.random.default_rng(seed)
    return [throwkit.ObjectState(rng.uniform(-2, 2, 3), rng.uniform(-6, 6, 3)) for _ in range(n)]


def desc(s):
    return f"p={s.p.tolist()} v={s.v.tolist()}"


@pytest.fixture(scope="module", params=MODELS)
def model(request, setup):
    return throwkit.make_flight_model(request.param, setup)


def test_forward_then_backward_returns_to_start(model):
    rng = np.random.default_rng(42)
    for s in random_states(25, 1):
        dt = rng.uniform(0.05, 1.5)
        scale = max(1.0, np.linalg.norm(s.p), np.linalg.norm(s.v))
        for first in (dt, -dt):
            back = model.propagate(model.propagate(s, first), -first)
            err = max(np.linalg.norm(back.p - s.p), np.linalg.norm(back.v - s.v)) / scale
            assert err <= 1e-9, f"{model.alias} {desc(s)} dt={first}"


def test_energy_never_increases(model):
    g = -model.acceleration(throwkit.ObjectState([0, 0, 0], [0, 0, 0]))[2]
    for s in random_states(6, 2):
        out = model.sample(s, 0.01, 200)
        e = 0.5 * np.sum(out[:, 3:] ** 2, axis=1) + g * out[:, 2]
        assert np.all(e[1:] <= e[:-1] + 1e-9 * (1 + np.abs(e[:-1]))), f"{model.alias} {desc(s)}"


def test_without_drag_equals_gravity_closed_form(model, setup):
    f = model
    if model.capabilities["drag"]:
        f = throwkit.make_flight_model(model.alias, setup, {"drag_coefficient": 0})
    g = 9.81  # configs/panda_ball.yaml: the default environment
    assert -f.acceleration(throwkit.ObjectState([0, 0, 0], [0, 0, 0]))[2] == pytest.approx(g, abs=1e-12)
    ez = np.array([0, 0, 1.0])
    for s in random_states(12, 3):
        for t in (0.3, 1.1, -0.7):
            o = f.propagate(s, t)
            p = s.p + s.v * t - 0.5 * g * t * t * ez
            v = s.v - g * t * ez
            assert np.linalg.norm(o.p - p) < 1e-9 * (1 + np.linalg.norm(p)), f"{f.alias} {desc(s)} t={t}"
            assert np.linalg.norm(o.v - v) < 1e-9 * (1 + np.linalg.norm(v)), f"{f.alias} {desc(s)} t={t}"


def test_stays_in_the_vertical_plane_of_the_initial_velocity(model):
    assert model.capabilities["planar"]
    for s in random_states(12, 4):
        if np.linalg.norm(s.v[:2]) < 0.1:
            continue
        n = np.array([-s.v[1], s.v[0], 0.0]) / np.linalg.norm(s.v[:2])
        out = model.sample(s, 0.02, 60)
        assert np.all(np.abs((out[:, :3] - s.p) @ n) < 1e-9), f"{model.alias} {desc(s)}"
        assert np.all(np.abs(out[:, 3:] @ n) < 1e-9), f"{model.alias} {desc(s)}"


def test_time_to_height_is_a_descending_crossing(model):
    states = random_states(15, 5)
    found = 0
    for s in states:
        z = s.p[2] - 0.5
        t = model.time_to_height(s, z, 5.0)
        if t < 0:
            continue
        found += 1
        o = model.propagate(s, t)
        assert o.p[2] == pytest.approx(z, abs=1e-8), desc(s)
        assert o.v[2] < 0, desc(s)
        before = model.sample(s, t / 100, 99)
        assert np.all(before[:, 2] > z - 1e-9), desc(s)
    assert found == len(states)  # every state 0.5 m above z falls through it within 5 s
    assert model.time_to_height(throwkit.ObjectState([0, 0, 0], [1, 0, 1]), 10.0, 5.0) < 0


def test_rejects_non_finite_input(model):
    ok = throwkit.ObjectState([0, 0, 1], [1, 0, 1])
    for bad in (math.nan, math.inf, -math.inf):
        s = throwkit.ObjectState([0, 0, 1], [1, bad, 1])
        for call in (lambda: model.propagate(s, 0.1), lambda: model.acceleration(s),
                     lambda: model.sample(s, 0.1, 3), lambda: model.time_to_height(s, 0.0)):
            with pytest.raises(throwkit.Error):
                call()
        s = throwkit.ObjectState([bad, 0, 1], [1, 0, 1])
        for call in (lambda: model.propagate(s, 0.1), lambda: model.propagate(ok, bad),
                     lambda: model.sample(ok, bad, 3), lambda: model.time_to_height(ok, bad)):
            with pytest.raises(throwkit.Error):
                call()
    with pytest.raises(throwkit.Error):
        model.sample(ok, 0.1, -1)
    with pytest.raises(throwkit.Error):
        model.time_to_height(ok, 0.0, -1.0)


BAD_PARAMS = [("mass", 0.1, [0, -0.1, math.nan, math.inf]),
              ("drag_coefficient", 0.47, [-0.1, math.nan]),
              ("reference_area", 0.003, [-1e-3, math.nan]),
              ("air_density", 1.2, [-1, math.nan]),
              ("gravity", 9.81, [0, -9.81, math.nan])]


def test_rejects_non_physical_parameters(model, setup):
    accepted = 0
    for key, good, bads in BAD_PARAMS:
        try:
            throwkit.make_flight_model(model.alias, setup, {key: good})
        except throwkit.Error:
            continue  # the model has no such key
        accepted += 1
        for v in bads:
            # json.dumps writes NaN / Infinity, which YAML does not read as numbers: pass them as
            # YAML's .nan / .inf strings, as a config file would.
            value = {math.inf: ".inf", -math.inf: "-.inf"}.get(v, ".nan" if isinstance(v, float) and math.isnan(v) else v)
            with pytest.raises(throwkit.Error, match=key):
                throwkit.make_flight_model(model.alias, setup, {key: value})
    if model.capabilities["drag"]:
        assert accepted >= 3, "a drag model should take mass, C_d, A"
    with pytest.raises(throwkit.Error, match="no_such_key"):
        throwkit.make_flight_model(model.alias, setup, {"no_such_key": 1})
