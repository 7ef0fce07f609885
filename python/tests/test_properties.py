"""Property tests: any float input gives a result or a ValueError, never another exception,
and the results keep their invariants."""

import math

import numpy as np
from hypothesis import example, given, settings, strategies as st

import slipmap
from slipmap._maps import FIELDS
from slipmap import Outcome

METHODS = [m.name for m in slipmap.methods()]
anything = st.floats(allow_nan=True, allow_infinity=True, allow_subnormal=True)
# Mostly physical values, with the extremes mixed in.
plausible = st.one_of(st.floats(-2.0, 10.0), st.floats(1.0, 5e3), anything)


def check_invariants(r):
    outcome = np.atleast_1d(r.outcome)
    assert set(outcome.tolist()) <= {o.value for o in Outcome}
    # A next apex exists exactly when the step reaches one (forwards, or bouncing backwards).
    ok = np.isin(outcome, [Outcome.OK, Outcome.REVERSES])
    for name in FIELDS:
        values = np.atleast_1d(getattr(r, name))
        # Defined values are finite: no silent inf.
        assert not np.isinf(values).any(), name
    for name in ("next_apex_x", "next_apex_height", "next_apex_speed"):
        values = np.atleast_1d(getattr(r, name))
        assert np.isfinite(values[ok]).all() and np.isnan(values[~ok]).all(), name
    assert (np.atleast_1d(r.next_apex_height)[ok] > 0).all()


@settings(max_examples=300, deadline=None)
@given(st.tuples(*[plausible] * 7), st.sampled_from(METHODS))
def test_any_floats_give_a_result_or_a_value_error(values, method):
    height, speed, angle, stiffness, mass, leg_length, gravity = values
    try:
        r = slipmap.apex_map(height, speed, angle, stiffness, mass=mass, leg_length=leg_length,
                             gravity=gravity, method=method)
    except ValueError as e:
        assert str(e), "a ValueError says what is wrong"
        return
    check_invariants(r)
    # Raising and marking agree on every valid row.
    marked = slipmap.apex_map(height, speed, angle, stiffness, mass=mass, leg_length=leg_length,
                              gravity=gravity, method=method, invalid="mark")
    assert marked.outcome == r.outcome


@settings(max_examples=100, deadline=None)
@given(st.lists(st.tuples(*[plausible] * 4), min_size=1, max_size=30), st.sampled_from(METHODS))
def test_marking_never_raises_and_keeps_the_valid_rows(rows, method):
    rows = np.array(rows, dtype=np.float64)
    r = slipmap.apex_map(*rows.T, method=method, invalid="mark")
    check_invariants(r)
    for i in range(len(rows)):
        if r.outcome[i] in (Outcome.INVALID_INPUT, Outcome.ERROR):
            continue
        one = slipmap.apex_map(*rows[i], method=method)
        assert one.outcome == r.outcome[i]
        for name in FIELDS:
            a, b = getattr(one, name), getattr(r, name)[i]
            assert (math.isnan(a) and math.isnan(b)) or a == b


@settings(max_examples=60, deadline=None)
@given(st.floats(1.05, 2.0), st.floats(0.0, 6.0), st.floats(-0.3, 0.6), st.floats(100.0, 3000.0))
def test_energy_is_conserved_by_the_exact_step(height, speed, angle, stiffness):
    r = slipmap.apex_map(height, speed, angle, stiffness)
    if r.outcome in (Outcome.OK, Outcome.REVERSES):
        before = 9.81 * height + speed**2 / 2
        after = 9.81 * r.next_apex_height + r.next_apex_speed**2 / 2
        assert abs(after - before) <= 1e-9 * before


@settings(max_examples=60, deadline=None)
@given(st.lists(st.integers(0, 3), min_size=0, max_size=3), st.lists(st.integers(0, 3),
                                                                     min_size=0, max_size=3))
def test_results_have_the_broadcast_shape(shape_a, shape_b):
    a = np.full(shape_a, 1.2)
    b = np.full(shape_b, 0.2)
    try:
        expected = np.broadcast_shapes(a.shape, b.shape)
    except ValueError:
        return
    r = slipmap.apex_map(a, 3.0, b, 500.0)
    assert r.shape == expected
    assert all(np.shape(getattr(r, n)) == expected for n in FIELDS + ("outcome",))


@settings(max_examples=100, deadline=None)
@given(st.tuples(*[plausible] * 3))
def test_neutral_angle_of_any_floats_is_an_angle_nan_or_a_value_error(values):
    height, speed, stiffness = values
    try:
        angle = slipmap.neutral_angle(height, speed, stiffness)
    except ValueError:
        return
    assert math.isnan(angle) or 0.0 <= angle < math.pi / 2


# Gaits, viability and terrain: any floats give a result or a ValueError. Each value is mostly
# physical for its role (so that the invariants are exercised) with any float mixed in; small
# searches keep each example fast, and the invariants hold for any search.
def mostly(lo, hi):
    return st.one_of(st.floats(lo, hi), st.floats(lo, hi), st.floats(lo, hi), anything)


angle, stiffness_ = mostly(-0.3, 0.8), mostly(100.0, 5e4)
mass_, leg, gravity_ = mostly(1.0, 100.0), mostly(0.5, 2.0), mostly(1.0, 20.0)
@settings(max_examples=60, deadline=None)
@given(st.tuples(angle, stiffness_, mostly(10.0, 3000.0), mass_, leg, gravity_), st.booleans(),
       st.sampled_from(METHODS))
# Seyfarth's runner at 0.4 rad: two gaits at its energy (one self-stable), one at its speed.
@example((0.4, 20000.0, 1784.8, 80.0, 1.0, 9.81), False, "exact")
@example((0.4, 20000.0, 5.0, 80.0, 1.0, 9.81), True, "geyer")
@example((0.0, 100.0, 1.47e-213, 1.0, 1.0, 9.81), True, "exact")  # hopping in place
def test_fixed_points_of_any_floats_are_gaits_or_a_value_error(values, at_speed, method):
    angle, stiffness, level, mass, leg_length, gravity = values
    level_args = dict(apex_speed=level, max_height=2.0 * leg_length) if at_speed else dict(
        energy=level)
    try:
        g = slipmap.fixed_points(angle, stiffness, mass=mass, leg_length=leg_length,
                                 gravity=gravity, method=method, scan_points=8, **level_args)
    except ValueError as e:
        assert str(e)
        return
    assert int(g.count) == len(g)
    assert np.all(g.apex_height > leg_length * np.cos(angle))
    # Apex speeds are >= 0 (a gait may hop in place: a vanishing speed rounds to 0 through
    # the energy).
    assert np.all(np.isfinite(g.apex_height)) and np.all(g.apex_speed >= 0)
    assert np.array_equal(g.stable, np.abs(g.multiplier) < 1)
    assert np.array_equal(np.isnan(g.multiplier), np.isnan(g.multiplier_error))


@settings(max_examples=40, deadline=None)
@given(st.tuples(stiffness_, mostly(40.0, 89.0), mostly(0.8, 1.5), mostly(0.0, 8.0), mass_,
                 gravity_), st.integers(1, 4))
@example((20000.0, 68.0, 1.0, 5.0, 80.0, 9.81), 4)
def test_stability_grids_of_any_floats_are_grids_or_a_value_error(values, limit):
    stiffness, angle_of_attack, height, speed, mass, gravity = values
    try:
        grid = slipmap.stability_grid([stiffness], [angle_of_attack, 70.0], height, speed,
                                      mass=mass, gravity=gravity, survival_limit=limit,
                                      scan_points=8)
    except ValueError as e:
        assert str(e)
        return
    assert grid.shape == (1, 2)
    assert np.all((0 <= grid.survived_strides) & (grid.survived_strides <= limit))
    assert np.array_equal(grid.stable, np.isfinite(grid.stable_multiplier))


@settings(max_examples=60, deadline=None)
@given(st.tuples(mostly(10.0, 3000.0), stiffness_, mass_, leg, gravity_),
       st.lists(angle, min_size=1, max_size=3))
@example((1877.08, 8200.0, 80.0, 1.0, 9.81), [0.0, 0.35, 0.6])  # vibly's demo energy
def test_viability_of_any_floats_is_a_kernel_or_a_value_error(values, actions):
    energy, stiffness, mass, leg_length, gravity = values
    states = [0.2, 0.5, 0.9]
    try:
        v = slipmap.viability(states, actions, energy, stiffness, mass=mass,
                              leg_length=leg_length, gravity=gravity)
    except ValueError as e:
        assert str(e)
        return
    assert v.failed.shape == (3, len(actions))
    assert np.array_equal(np.isnan(v.next_state), v.failed)
    assert np.all(v.viable <= ~v.failed)
    assert np.array_equal(v.viable_states, v.viable.any(axis=1))
    assert np.all((0 <= v.measure) & (v.measure <= 1))


@settings(max_examples=60, deadline=None)
@given(st.tuples(mostly(0.8, 1.5), mostly(0.0, 8.0), stiffness_, mass_, gravity_,
                 mostly(0.8, 1.5)),
       st.lists(st.tuples(mostly(0.5, 10.0), mostly(-0.1, 0.1)), max_size=3),
       st.sampled_from(["fixed-angle", "retraction", "deadbeat-geyer"]))
@example((1.0, 5.0, 20000.0, 80.0, 9.81, 1.0), [(2.0, 0.05), (4.0, 0.0)], "deadbeat-geyer")
def test_trials_of_any_floats_are_data_or_a_value_error(values, steps, controller):
    height, speed, stiffness, mass, gravity, target = values
    try:
        terrain = slipmap.Terrain(0.0, steps)
        trial = slipmap.run_trial(height, speed, stiffness, mass=mass, gravity=gravity,
                                  terrain=terrain, controller=controller, strides=3,
                                  target_height=target)
    except ValueError as e:
        assert str(e)
        return
    assert trial.survived <= len(trial) <= 3
    assert trial.outcome in ("completed",) + tuple(str(e) for e in slipmap.StrideEnd)
    reached = trial.end == slipmap.StrideEnd.APEX
    assert np.all(np.isfinite(trial.next_apex_height[reached]))
    assert np.all(np.isnan(trial.next_apex_height[~reached]))


@settings(max_examples=80, deadline=None)
@given(mostly(0.0, 0.5), mostly(0.1, 1.0), mostly(1.0, 2.0), mostly(0.0, 2.0),
       mostly(1.0, 50.0), leg)
def test_random_terrain_of_any_floats_is_ground_or_a_value_error(roughness, shortest, longest,
                                                                 run_up, length, leg_length):
    try:
        t = slipmap.Terrain.random(roughness, step_length=(shortest, longest), run_up=run_up,
                                   length=length, leg_length=leg_length)
    except ValueError as e:
        assert str(e)
        return
    assert np.all(np.diff(t.step_x) > 0) and np.all(np.isfinite(t.step_height))
    assert np.all(np.abs(t.step_height) <= 0.5 * roughness * leg_length)
    if len(t.step_x):
        assert t.step_x[0] == run_up and t.step_x[-1] < length
