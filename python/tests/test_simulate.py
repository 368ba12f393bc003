"""throwkit.simulate against `throwkit simulate --json --details` for the same plan and seed."""
import numpy as np
import pytest

import throwkit
from conftest import CONFIG, cli_json

TRIALS, SEED = 5, 3


@pytest.fixture(scope="module")
def plan(setup, planner):
    return planner.plan(target=tuple(setup.default_target))


def test_simulate_matches_cli(setup, plan):
    r = throwkit.simulate(setup, plan, trials=TRIALS, seed=SEED)
    code, j = cli_json("simulate", "--config", CONFIG, "--trials", str(TRIALS), "--seed", str(SEED), "--json",
                       "--details")
    assert code == 0
    assert (r.trials, r.successes, r.unstable) == (j["trials"], j["successes"], j["unstable"])
    assert r.simulator == j["simulator"]
    det = j["details"]
    assert r.landing.shape == (TRIALS, 3) and r.landing.dtype == np.float64
    assert r.in_box.shape == (TRIALS,) and r.in_box.dtype == np.bool_
    np.testing.assert_allclose(r.landing, [d["landing"] for d in det], rtol=0, atol=0.5e-6 + 1e-12)
    np.testing.assert_allclose(r.rest, [d["rest"] for d in det], rtol=0, atol=0.5e-6 + 1e-12)
    np.testing.assert_allclose(r.landing_error, [d["landing_error"] for d in det], rtol=0, atol=0.5e-6 + 1e-12)
    assert list(r.in_box) == [d["in_box"] for d in det]
    assert list(r.ok) == [d["ok"] for d in det]
    assert r.success_rate == pytest.approx(r.successes / TRIALS)


def test_nominal_trials_repeat(setup, plan):
    r = throwkit.simulate(setup, plan, trials=2, seed=9, perturbations=False)
    assert not r.perturbations
    np.testing.assert_array_equal(r.landing[0], r.landing[1])


def test_simulate_rejects_infeasible_plan_and_bad_trials(setup, planner, plan):
    bad = planner.plan(target=(5.0, 0.0, -0.2))
    with pytest.raises(throwkit.Error, match="no_candidate"):
        throwkit.simulate(setup, bad, trials=1, seed=1)
    with pytest.raises(throwkit.Error):
        throwkit.simulate(setup, plan, trials=0, seed=1)
