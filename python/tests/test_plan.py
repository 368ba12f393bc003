"""The bindings against the CLI's JSON for the same query (issue 16, Deliver 5)."""
import gc
import json

import numpy as np
import pytest

import throwkit
from conftest import CONFIG, SOURCE_DIR, cli_json

# The plan JSON rounds times and joint values to 1e-6 (docs/output-format.md): the unrounded
# arrays are within half a unit of the last printed digit.
HALF_DIGIT = 0.5e-6 + 1e-12


@pytest.fixture(scope="module")
def default_plan(setup, planner):
    return planner.plan(target=tuple(setup.default_target))


@pytest.fixture(scope="module")
def cli_plan():
    code, j = cli_json("plan", "--config", CONFIG, "--json")
    assert code == 0, j.get("reason")
    return j


def test_default_target_plans_ok(default_plan):
    assert default_plan.status == throwkit.PlanStatus.ok
    assert default_plan.feasible
    assert default_plan.status.name == "ok"


def test_arrays_match_cli_json(default_plan, cli_plan):
    tr = cli_plan["trajectory"]
    assert cli_plan["status"] == default_plan.status.name
    assert default_plan.joint_names == cli_plan["joint_names"]
    assert default_plan.dt == pytest.approx(tr["dt"], abs=HALF_DIGIT)
    assert default_plan.t.shape == (len(tr["t"]),)
    np.testing.assert_allclose(default_plan.t, np.array(tr["t"]), rtol=0, atol=HALF_DIGIT)
    for name in ("q", "qd", "qdd"):
        np.testing.assert_allclose(getattr(default_plan, name), np.array(tr[name]), rtol=0, atol=HALF_DIGIT,
                                   err_msg=name)


def test_release_and_command_match_cli_json(default_plan, cli_plan):
    rel, cmd = cli_plan["release"], cli_plan["command"]
    r = default_plan.release
    assert r.time == pytest.approx(rel["time"], abs=HALF_DIGIT)
    np.testing.assert_allclose(r.position, rel["position"], rtol=0, atol=HALF_DIGIT)
    np.testing.assert_allclose(r.velocity, rel["velocity"], rtol=0, atol=HALF_DIGIT)
    np.testing.assert_allclose(r.q, rel["q"], rtol=0, atol=HALF_DIGIT)
    np.testing.assert_allclose(r.qd, rel["qd"], rtol=0, atol=HALF_DIGIT)
    np.testing.assert_allclose(r.window, rel["window"], rtol=0, atol=HALF_DIGIT)
    assert r.window_begin <= r.time <= r.window_end
    c = default_plan.effector_command
    assert c.kind == cmd["kind"]
    assert c.command_time == pytest.approx(cmd["time"], abs=HALF_DIGIT)
    assert [c.delay_min, c.delay_max] == pytest.approx(cmd["delay_window"], abs=HALF_DIGIT)


def test_flight_and_to_json_match_cli_json(default_plan, cli_plan):
    fl = np.array(cli_plan["flight"]["position"])
    assert default_plan.predicted_flight.shape == fl.shape
    np.testing.assert_array_equal(default_plan.predicted_flight, fl)
    mine = json.loads(default_plan.to_json())
    for j in (mine, cli_plan):
        j.pop("timing_ms", None)
    assert mine == cli_plan


def test_shapes_and_dtypes(default_plan):
    n, dof = default_plan.t.shape[0], len(default_plan.joint_names)
    assert n > 10 and dof == 7
    for name in ("q", "qd", "qdd"):
        a = getattr(default_plan, name)
        assert a.shape == (n, dof) and a.dtype == np.float64, name
    assert default_plan.t.dtype == np.float64
    assert np.all(np.diff(default_plan.t) > 0)
    assert default_plan.predicted_flight.shape[1] == 3 and default_plan.predicted_flight.dtype == np.float64
    assert default_plan.release.q.shape == (dof,)


def test_out_of_range_target_gives_no_candidate(planner):
    p = planner.plan(target=(5.0, 0.0, -0.2))
    assert p.status == throwkit.PlanStatus.no_candidate
    assert not p.feasible
    assert "5.00 m" in p.reason
    assert p.q.shape == (0, 7) and p.predicted_flight.shape == (0, 3)
    code, j = cli_json("plan", "--config", CONFIG, "--target", "5,0,-0.2", "--json")
    assert code == 2 and j["status"] == "no_candidate" and j["reason"] == p.reason


def test_bad_config_path_raises_error_with_path():
    with pytest.raises(throwkit.Error, match="/no/such/dir/cfg.yaml"):
        throwkit.Setup.from_config("/no/such/dir/cfg.yaml")


def test_bad_config_key_raises_error_with_key(tmp_path):
    text = open(CONFIG).read()
    bad = tmp_path / "bad.yaml"
    text = text.replace("../", SOURCE_DIR + "/")  # the robot and object files, from elsewhere
    bad.write_text(text + "\nno_such_key_xyz: 1\n")
    with pytest.raises(throwkit.Error, match="no_such_key_xyz"):
        throwkit.Setup.from_config(str(bad))


def test_bad_start_raises_error(planner, setup):
    with pytest.raises(throwkit.Error):
        planner.plan(target=tuple(setup.default_target), start=[0.0, 0.0])


def test_arrays_are_copies_that_survive_the_plan_and_planner():
    s = throwkit.Setup.from_config(CONFIG)
    pl = throwkit.Planner(s)
    p = pl.plan(target=tuple(s.default_target))
    q, t, flight = p.q, p.t, p.predicted_flight
    q_ref, t_ref, f_ref = q.copy(), t.copy(), flight.copy()
    q[0, 0] += 1.0  # writing to one returned array does not change the plan
    assert p.q[0, 0] == q_ref[0, 0]
    del p, pl, s
    gc.collect()
    # Fill freed memory with other data: the arrays must keep their values.
    s2 = throwkit.Setup.from_config(CONFIG)
    other = [throwkit.Planner(s2).plan(target=(0.8 + 0.01 * k, 0.2, -0.2)).q for k in range(3)]
    assert other
    q[0, 0] -= 1.0
    np.testing.assert_array_equal(q, q_ref)
    np.testing.assert_array_equal(t, t_ref)
    np.testing.assert_array_equal(flight, f_ref)


@pytest.mark.parametrize("name", ["panda_pneumatic_pollen.yaml", "kairos_panda_ball.yaml"])
def test_other_configs_match_cli_json(name):
    """The pneumatic tool and the mobile base: the bindings' plan JSON is the CLI's, and the
    arrays are within half a unit of its last printed digit (base columns from trajectory.base)."""
    import os
    cfg = os.path.join(SOURCE_DIR, "configs", name)
    s = throwkit.Setup.from_config(cfg)
    p = throwkit.Planner(s).plan(target=tuple(s.default_target))
    code, j = cli_json("plan", "--config", cfg, "--json")
    assert code == 0 and p.feasible, p.reason
    mine = json.loads(p.to_json())
    for d in (mine, j):
        d.pop("timing_ms", None)
    assert mine == j
    tr = j["trajectory"]
    arm = len(tr["q"][0])
    np.testing.assert_allclose(p.q[:, :arm], tr["q"], rtol=0, atol=HALF_DIGIT)
    if "base" in tr:
        np.testing.assert_allclose(p.q[:, arm:], tr["base"], rtol=0, atol=HALF_DIGIT)
        np.testing.assert_allclose(p.qd[:, arm:], tr["base_qd"], rtol=0, atol=HALF_DIGIT)
    if p.effector_command.kind == "pneumatic_push":
        assert p.effector_command.pressure_bar == pytest.approx(j["pneumatic"]["pressure_bar"], abs=0.5e-4)
        np.testing.assert_allclose(p.effector_command.tool_pose, j["pneumatic"]["tool_pose"], rtol=0, atol=HALF_DIGIT)
