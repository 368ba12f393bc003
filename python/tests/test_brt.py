"""setup.brt().required_speed against the gravity closed form (configs/panda_ball.yaml flies
with flight/gravity)."""
import math

import pytest


def closed_form_speed(d, z, gamma, g=9.81):
    """Speed that flies a distance d (m) horizontally while dropping from z above to the opening
    height, at pitch gamma (rad), without drag: z + d tan(gamma) = g d^2 / (2 v^2 cos^2(gamma))."""
    return math.sqrt(g * d * d / (2 * math.cos(gamma) ** 2 * (z + d * math.tan(gamma))))


@pytest.mark.parametrize("d,z,gamma", [(0.4, 0.6, 0.7), (0.8, 0.5, 0.8), (0.5, 0.4, 0.5), (0.3, 0.6, 0.4)])
def test_required_speed_matches_gravity_closed_form(setup, d, z, gamma):
    brt = setup.brt()
    assert len(brt) > 1000
    r = brt.required_speed(-d, z, gamma)
    assert r.in_tube, r.status
    # brt.hpp documents 3e-4 relative against the gravity closed form.
    assert r.speed == pytest.approx(closed_form_speed(d, z, gamma), rel=3e-4)
    assert r.speed_min <= r.speed <= r.speed_max
    assert r.flight_time == pytest.approx(d / (r.speed * math.cos(gamma)), rel=1e-3)


def test_required_speed_outside_index(setup):
    r = setup.brt().required_speed(-0.6, 50.0, 0.6)
    assert not r.in_tube and r.status != "in tube"
