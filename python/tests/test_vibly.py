"""slipmap.vibly.p_map against slipmap's own exact map and an independent Cartesian
integration in vibly's conventions."""

import math

import numpy as np
import pytest

import slipmap
from slipmap.vibly import p_map
from scipy_reference import apex_step

P = {"mass": 80.0, "stiffness": 8200.0, "resting_length": 0.9, "actuator_resting_length": 0.1,
     "gravity": 9.81, "angle_of_attack": 1 / 5 * np.pi}


def apex_state(x, y, xdot, p=P):
    """An apex state with the foot where vibly's reset_leg puts it."""
    l0 = p["resting_length"] + p["actuator_resting_length"]
    a = p["angle_of_attack"]
    return np.array([x, y, xdot, 0.0, x + np.sin(a) * l0, y - np.cos(a) * l0, 0.0])


def test_one_step_agrees_with_the_exact_map_to_1e_12():
    x = apex_state(0.3, 1.0, 5.5)
    x_next, failed = p_map(x, P)
    assert failed is False
    r = slipmap.apex_map(1.0, 5.5, P["angle_of_attack"], 8200.0, mass=80.0, leg_length=1.0)
    expected = apex_state(0.3 + float(r.next_apex_x), float(r.next_apex_height),
                          float(r.next_apex_speed))
    np.testing.assert_allclose(x_next, expected, rtol=0, atol=1e-12)


def test_one_step_agrees_with_an_independent_cartesian_integration():
    x_next, failed = p_map(apex_state(0.0, 1.0, 5.5), P)
    outcome, dx, height, speed = apex_step(1.0, 5.5, P["angle_of_attack"], 8200.0, mass=80.0)
    assert outcome == "ok" and not failed
    np.testing.assert_allclose(x_next[:3], [dx, height, speed], atol=1e-8)


def test_a_state_past_its_apex_maps_through_the_apex():
    g = 9.81
    apex = apex_state(0.0, 1.0, 5.5)
    # 0.05 s after the apex, still in flight.
    later = apex_state(5.5 * 0.05, 1.0 - g * 0.05**2 / 2, 5.5)
    later[3] = -g * 0.05
    a, _ = p_map(apex, P)
    b, _ = p_map(later, P)
    np.testing.assert_allclose(a, b, atol=1e-12)


def test_many_states_at_once_and_vibly_failures():
    states = np.stack([
        apex_state(0.0, 1.0, 5.5),
        apex_state(0.0, 0.7, 5.5),  # foot below ground: infeasible
        apex_state(0.0, 1.0, 0.3),  # slow: runs backwards, a failure in vibly
        apex_state(0.0, 1.0, 5.5),
    ], axis=1)
    soft = dict(P, stiffness=2000.0)
    x_next, failed = p_map(states, P)
    assert x_next.shape == (7, 4) and failed.tolist() == [False, True, True, False]
    np.testing.assert_array_equal(x_next[:, 1], states[:, 1])
    np.testing.assert_array_equal(x_next[:, 0], x_next[:, 3])
    one, _ = p_map(states[:, 0], P)
    np.testing.assert_array_equal(x_next[:, 0], one)
    _, fell = p_map(apex_state(0.0, 1.0, 5.5), soft)
    assert fell is True


def test_older_spring_resting_length_and_bad_states():
    old = {k: v for k, v in P.items() if k != "resting_length"}
    old["spring_resting_length"] = 0.9
    np.testing.assert_array_equal(p_map(apex_state(0.0, 1.0, 5.5), old)[0],
                                  p_map(apex_state(0.0, 1.0, 5.5), P)[0])
    wrong_foot = apex_state(0.0, 1.0, 5.5)
    wrong_foot[4] += 0.1
    with pytest.raises(ValueError, match="reset_leg"):
        p_map(wrong_foot, P)
    with pytest.raises(ValueError, match="shape"):
        p_map(np.zeros(6), P)
    with pytest.raises(ValueError, match="invalid stiffness"):
        p_map(apex_state(0.0, 1.0, 5.5), dict(P, stiffness=-1.0))
    assert math.isclose(slipmap.vibly.leg_length(P), 1.0)
