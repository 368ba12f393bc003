"""Flight models written in Python (issue 16, Deliver 3): registered under an alias at run time,
used by a setup, the same plan as the C++ plugin with the same equations, Python errors as
throwkit.Error."""
import numpy as np
import pytest

import throwkit
import py_models


@pytest.fixture(scope="module", autouse=True)
def registered():
    py_models.register_all()


def test_registered_models_are_listed_with_their_class():
    by_alias = {p["alias"]: p for p in throwkit.plugins()}
    drag = by_alias["flight/py_drag"]
    assert drag["kind"] == "flight" and drag["library"] == "python:py_models.PyDrag"
    assert drag["capabilities"] == {"closed_form": False, "backward": True, "drag": True, "planar": True}
    assert by_alias["flight/py_gravity"]["capabilities"]["closed_form"] is True


def test_registration_errors():
    with pytest.raises(throwkit.Error, match="flight/<name>"):
        throwkit.register_flight_model("py/nokind", py_models.PyDrag)
    with pytest.raises(throwkit.Error, match="already provided"):
        throwkit.register_flight_model("flight/drag", py_models.PyDrag, replace=True)  # a library's alias
    with pytest.raises(throwkit.Error, match="replace"):
        throwkit.register_flight_model("flight/py_drag", py_models.PyDrag)
    with pytest.raises(throwkit.Error, match="throwkit.FlightModel"):
        throwkit.register_flight_model("flight/not_a_model", dict)
    throwkit.register_flight_model("flight/py_tmp", py_models.PyDrag)
    assert throwkit.unregister_flight_model("flight/py_tmp")
    assert not throwkit.unregister_flight_model("flight/py_tmp")
    assert not throwkit.unregister_flight_model("flight/drag")  # library plugins stay
    assert "flight/py_tmp" not in {p["alias"] for p in throwkit.plugins()}


def test_python_drag_plans_as_flight_drag(small_brt_config):
    """Acceptance: a Python drag model with flight/drag's coefficients gives flight/drag's plan."""
    plans = {}
    for alias in ("flight/drag", "flight/py_drag"):
        setup = throwkit.Setup.from_config(small_brt_config, flight=alias)
        assert setup.flight.alias == alias
        planner = throwkit.Planner(setup)
        plans[alias] = [planner.plan(target=t) for t in ((0.9, 0.3, -0.2), (1.0, -0.2, -0.2))]
    for c, p in zip(plans["flight/drag"], plans["flight/py_drag"]):
        assert c.status == p.status == throwkit.PlanStatus.ok
        assert p.release.time == pytest.approx(c.release.time, abs=1e-9)
        np.testing.assert_allclose(p.release.velocity, c.release.velocity, rtol=0, atol=1e-9)
        np.testing.assert_allclose(p.q, c.q, rtol=0, atol=1e-9)
        np.testing.assert_allclose(p.predicted_flight, c.predicted_flight, rtol=0, atol=2e-6)
        np.testing.assert_allclose(p.predicted_landing, c.predicted_landing, rtol=0, atol=1e-8)


def test_closed_form_python_gravity_plans_as_flight_gravity(small_brt_config):
    ref = throwkit.Setup.from_config(small_brt_config)  # flight/gravity
    mine = throwkit.Setup.from_config(small_brt_config, flight="flight/py_gravity")
    a = throwkit.Planner(ref).plan(target=(0.9, 0.3, -0.2))
    b = throwkit.Planner(mine).plan(target=(0.9, 0.3, -0.2))
    assert a.status == b.status == throwkit.PlanStatus.ok
    np.testing.assert_allclose(b.q, a.q, rtol=0, atol=1e-9)
    assert b.release.time == pytest.approx(a.release.time, abs=1e-9)


def test_python_exception_becomes_error_with_its_message(setup):
    f = throwkit.make_flight_model("flight/py_failing", setup, {"fail_after": 3})
    s = throwkit.ObjectState([0, 0, 1], [1, 0, 1])
    with pytest.raises(throwkit.Error, match=r"flight/py_failing .*acceleration: ValueError: model broke on call 4"):
        f.propagate(s, 0.5)


def test_python_exception_during_setup_and_planning_is_an_error(small_brt_config):
    with pytest.raises(throwkit.Error, match="model broke on call"):
        throwkit.Setup.from_config(small_brt_config, flight="flight/py_failing", flight_params={"fail_after": 50})


def test_unknown_and_missing_params_name_the_key(small_brt_config, setup):
    with pytest.raises(throwkit.Error, match="colour"):
        throwkit.make_flight_model("flight/py_drag", setup, {"colour": "red"})
    with pytest.raises(throwkit.Error, match="mass"):
        throwkit.Setup.from_config(small_brt_config, flight="flight/py_drag", flight_params={"mass": -1})
    with pytest.raises(throwkit.Error, match="flight_params given without flight"):
        throwkit.Setup.from_config(small_brt_config, flight_params={"mass": 1})
