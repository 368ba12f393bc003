"""throwkit: plan verified robot throws into a box (Python bindings of the C++ library).

    import throwkit
    setup = throwkit.Setup.from_config("configs/panda_ball.yaml")
    planner = throwkit.Planner(setup)
    plan = planner.plan(target=(0.9, 0.3, -0.2))
    if plan.feasible:
        print(plan.release.time, plan.q.shape)

Errors in input (files, keys, values) raise throwkit.Error carrying the library's message.
"""
import json as _json

from ._throwkit import Brt, EffectorCommand, Error, Plan, Planner, PlanStatus, Release, RequiredSpeed, Setup, SimulationResult, simulate

for _cls in (Brt, EffectorCommand, Error, Plan, Planner, PlanStatus, Release, RequiredSpeed, Setup, SimulationResult):
    _cls.__module__ = "throwkit"

__all__ = ["Brt", "EffectorCommand", "Error", "Plan", "Planner", "PlanStatus", "Release", "RequiredSpeed", "Setup", "SimulationResult", "plugins", "simulate"]


def plugins():
    """The loaded plugins: a list of dicts with alias, kind, library, class and capabilities
    (the same listing as `throwkit plugins --json` prints under "plugins")."""
    return _json.loads(_throwkit._plugin_list_json())


from . import _throwkit  # noqa: E402  (used by plugins())
