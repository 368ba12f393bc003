"""Plan.from_json (the library's plan_from_json, core/src/plan_json_read.cpp): a plan JSON read
back gives the JSON again when the library writes it anew from what it read (finger, pneumatic and
mobile-base configs, feasible and not), the arrays of the plan it came from, and errors naming the
key for malformed or schema-breaking documents."""
import copy
import gc
import json
import os

import numpy as np
import pytest

import throwkit
from conftest import CONFIG, SOURCE_DIR

HALF_DIGIT = 0.5e-6 + 1e-12
CONFIGS = {
    "finger": (CONFIG, [None, (1.0, -0.2, -0.2), (5.0, 0.0, -0.2)]),
    "pneumatic": (os.path.join(SOURCE_DIR, "configs", "panda_pneumatic_pollen.yaml"), [None]),
    "mobile": (os.path.join(SOURCE_DIR, "configs", "kairos_panda_ball.yaml"), [None]),
}


@pytest.fixture(scope="module", params=sorted(CONFIGS))
def case(request):
    path, targets = CONFIGS[request.param]
    setup = throwkit.Setup.from_config(path)
    planner = throwkit.Planner(setup)
    plans = [planner.plan(target=t if t else tuple(setup.default_target)) for t in targets]
    return request.param, setup, plans


def test_rewritten_json_equals_the_json_read(case):
    name, setup, plans = case
    for p in plans:
        j = json.loads(p.to_json())
        back = throwkit.Plan.from_json(p.to_json(), setup)
        assert json.loads(back.to_json()) == j, name
        # Without a setup to_json is the document itself.
        assert json.loads(throwkit.Plan.from_json(p.to_json()).to_json()) == j


def test_plan_read_has_the_arrays_and_fields_of_the_plan(case):
    name, setup, plans = case
    if name == "mobile" and not plans[0].feasible:
        pytest.skip("the mobile config's default target did not plan")
    for p in plans:
        r = throwkit.Plan.from_json(p.to_json())
        assert (r.status, r.feasible, r.reason, r.joint_names) == (p.status, p.feasible, p.reason, p.joint_names)
        assert r.t.shape == p.t.shape and r.q.shape == p.q.shape
        np.testing.assert_allclose(r.t, p.t, rtol=0, atol=HALF_DIGIT)
        np.testing.assert_allclose(r.q, p.q, rtol=0, atol=HALF_DIGIT)
        np.testing.assert_allclose(r.qd, p.qd, rtol=0, atol=HALF_DIGIT)
        arm = len([n for n in p.joint_names if n not in ("base_x", "base_y")])
        np.testing.assert_allclose(r.qdd[:, :arm], p.qdd[:, :arm], rtol=0, atol=HALF_DIGIT)
        if not p.feasible:
            continue
        assert r.release.time == pytest.approx(p.release.time, abs=HALF_DIGIT)
        np.testing.assert_allclose(r.release.velocity, p.release.velocity, rtol=0, atol=HALF_DIGIT)
        np.testing.assert_allclose(r.release.window, p.release.window, rtol=0, atol=HALF_DIGIT)
        assert r.effector_command.kind == p.effector_command.kind
        assert r.effector_command.command_time == pytest.approx(p.effector_command.command_time, abs=HALF_DIGIT)
        assert r.effector_command.pressure_bar == pytest.approx(p.effector_command.pressure_bar, abs=0.5e-4)
        np.testing.assert_array_equal(r.predicted_flight, p.predicted_flight)


def test_mobile_base_plans():
    """The round trip above covers the base columns only when the mobile config plans."""
    setup = throwkit.Setup.from_config(CONFIGS["mobile"][0])
    p = throwkit.Planner(setup).plan(target=tuple(setup.default_target))
    assert p.feasible, p.reason
    assert p.joint_names[-2:] == ["base_x", "base_y"]
    assert "base" in json.loads(p.to_json())["trajectory"]


def test_recomputed_tool_path_and_flight_agree_to_rounding(case):
    """What plan_json(doc, setup) keeps from the document instead of recomputing (docs say why)
    agrees with a recomputation from the rounded values within a few units of the last digit."""
    name, setup, plans = case
    p = plans[0]
    if not p.feasible:
        pytest.skip("infeasible")
    j = json.loads(p.to_json())
    back = throwkit.Plan.from_json(p.to_json(), setup)
    # The rebuilt trajectory, sampled by the library's FK, against the document's tool path.
    arm = len([n for n in p.joint_names if n not in ("base_x", "base_y")])
    tool = np.array([setup.tool_position(q[:arm]) for q in back.q])
    if arm < len(p.joint_names):
        tool[:, :2] += back.q[:, arm:arm + 2]
    np.testing.assert_allclose(tool, j["tool_path"]["tool"], rtol=0, atol=5e-6)
    f = setup.flight
    st = throwkit.ObjectState(back.release.position, back.release.velocity)
    flight = f.sample(st, 0.01, len(j["flight"]["t"]) - 2)
    np.testing.assert_allclose(flight[:, :3], np.array(j["flight"]["position"])[:-1], rtol=0, atol=1e-5)


def _valid():
    s = throwkit.Setup.from_config(CONFIG)
    return json.loads(throwkit.Planner(s).plan(target=tuple(s.default_target)).to_json())


@pytest.fixture(scope="module")
def valid():
    return _valid()


def _broken(doc, path, value=KeyError):
    d = copy.deepcopy(doc)
    node = d
    for k in path[:-1]:
        node = node[k]
    if value is KeyError:
        del node[path[-1]]
    else:
        node[path[-1]] = value
    return json.dumps(d)


@pytest.mark.parametrize("path,value,message", [
    (("release",), KeyError, r"release: missing"),
    (("release", "window"), [0.1], r"release\.window: expected 2 entries, got 1"),
    (("release", "q"), [0.0] * 3, r"release\.q: expected 7 entries"),
    (("release", "time"), "soon", r"release\.time: expected a number, got string"),
    (("trajectory", "q"), [[0.0] * 7], r"trajectory\.q: expected \d+ entries, got 1"),
    (("trajectory", "t"), [], r"trajectory\.t: no samples"),
    (("status",), "great", r"status: unknown plan status 'great'"),
    (("feasible",), False, r"feasible: contradicts status 'ok'"),
    (("schema_version",), "2.0", r"schema_version: '2\.0' is not 1\.x"),
    (("rejections",), [{"stage": "nowhere", "source": "x", "quantity": "none", "count": 1, "detail": ""}],
     r"rejections\[0\]\.stage: unknown name 'nowhere'"),
    (("timing_ms", "lunch"), 1.0, r"timing_ms\.lunch: unknown planning stage"),
    (("command", "delay_window"), {"a": 1}, r"command\.delay_window: expected an array, got object"),
])
def test_malformed_documents_name_the_key(valid, path, value, message):
    with pytest.raises(throwkit.Error, match=message):
        throwkit.Plan.from_json(_broken(valid, path, value))


def test_not_json_and_wrong_setup():
    with pytest.raises(throwkit.Error, match="not valid JSON"):
        throwkit.Plan.from_json("{\"status\": ")
    s = throwkit.Setup.from_config(CONFIGS["mobile"][0])
    with pytest.raises(throwkit.Error, match="base_x"):
        throwkit.Plan.from_json(json.dumps(_valid()), s)


def test_arrays_of_a_plan_read_survive_it(valid):
    p = throwkit.Plan.from_json(json.dumps(valid))
    q, ref = p.q, np.array(valid["trajectory"]["q"])
    del p
    gc.collect()
    junk = [throwkit.Plan.from_json(json.dumps(valid)).qd for _ in range(3)]
    assert junk
    np.testing.assert_allclose(q, ref, rtol=0, atol=HALF_DIGIT)
