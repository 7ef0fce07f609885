"""simulate and stance_path: consistent with the single step they repeat."""

import numpy as np
import pytest

import slipmap
from slipmap import Outcome, Phase


def test_strides_chain_single_steps():
    sim = slipmap.simulate(1.2, 3.0, 0.2, 500.0, strides=4)
    assert sim.ended_with is Outcome.OK and sim.final_apex
    assert len(sim.outcome) == 4 and len(sim.apex_height) == 5
    for i in range(4):
        step = slipmap.apex_map(sim.apex_height[i], sim.apex_speed[i], 0.2, 500.0)
        assert step.next_apex_height == sim.apex_height[i + 1]
        assert step.next_apex_speed == sim.apex_speed[i + 1]
        assert sim.x[i] + step.next_apex_x == sim.x[i + 1]
    assert np.all(np.diff(sim.t) > 0)


def test_per_stride_controls_and_the_first_failure_ends_the_run():
    sim = slipmap.simulate(1.2, 3.0, [0.25, 0.2, 0.0, 0.3], [500.0, 600.0, 300.0, 500.0])
    assert sim.touchdown_angle.tolist() == [0.25, 0.2, 0.0, 0.3]
    assert sim.stiffness.tolist() == [500.0, 600.0, 300.0, 500.0]
    # The fourth stride falls: its apex is below the touchdown height for 0.3 rad.
    assert sim.ended_with is Outcome.FALLS and not sim.final_apex and len(sim.apex_height) == 4
    assert sim.apex_height[3] < np.cos(0.3)
    sim = slipmap.simulate(1.2, 3.0, 0.0, 300.0, strides=3)
    assert sim.ended_with is Outcome.DESCENDING_LIFTOFF and not sim.final_apex
    assert len(sim.outcome) == 1 and len(sim.apex_height) == 1
    with pytest.raises(ValueError, match="strides is required"):
        slipmap.simulate(1.2, 3.0, 0.25, 500.0)
    with pytest.raises(ValueError, match="lists 2 values but 3 strides"):
        slipmap.simulate(1.2, 3.0, [0.25, 0.2], 500.0, strides=3)
    with pytest.raises(ValueError, match="invalid stiffness = -5"):
        slipmap.simulate(1.2, 3.0, 0.25, [500.0, -5.0])


def test_the_trajectory_joins_flight_and_stance():
    sim = slipmap.simulate(1.2, 3.0, 0.25, 500.0, strides=2, trajectory=True, sample_dt=0.002)
    tr = sim.trajectory
    assert len(tr) > 100 and set(np.unique(tr.phase)) == {Phase.FLIGHT, Phase.STANCE}
    assert np.all(np.diff(tr.t) >= 0) and tr.stride.max() == 1
    stance = tr.phase == Phase.STANCE
    assert np.isnan(tr.toe_x[~stance]).all() and np.isfinite(tr.toe_x[stance]).all()
    # In stance the leg is at most its rest length.
    leg = np.hypot(tr.x[stance] - tr.toe_x[stance], tr.y[stance])
    assert leg.max() <= 1.0 + 1e-9
    # The samples pass through the apexes reached.
    for t, h in zip(sim.t, sim.apex_height):
        assert np.min(np.abs(tr.t - t)) < 1e-12 and tr.y[np.argmin(np.abs(tr.t - t))] == pytest.approx(h, abs=1e-12)
    assert slipmap.simulate(1.2, 3.0, 0.25, 500.0, strides=2).trajectory is None


def test_the_stance_path_runs_from_touchdown_to_the_liftoff_of_the_step():
    step = slipmap.apex_map(1.2, 3.0, 0.25, 500.0)
    path = slipmap.stance_path(1.2, 3.0, 0.25, 500.0, samples=80)
    assert path.outcome is Outcome.OK and len(path) >= 80
    assert path.t[0] == 0.0 and path.t[-1] == pytest.approx(step.stance_time, abs=1e-12)
    assert path.leg_angle[0] == 0.25
    assert path.leg_angle[-1] == pytest.approx(step.liftoff_angle, abs=1e-10)
    assert path.vx[-1] == pytest.approx(step.liftoff_vx, abs=1e-9)
    np.testing.assert_allclose(np.hypot(path.x, path.y), path.leg_length, atol=1e-12)
    # The samples straddle the bottom, which lies between two of them.
    assert 0.0 <= step.max_compression - (1.0 - path.leg_length.min()) < 1e-4
    # Every built-in map predicts a path, ending at its own liftoff.
    for m in slipmap.methods():
        path = slipmap.stance_path(1.2, 3.0, 0.25, 500.0, method=m.name)
        step = slipmap.apex_map(1.2, 3.0, 0.25, 500.0, method=m.name)
        assert path.leg_angle[-1] == pytest.approx(step.liftoff_angle, abs=1e-9), m.name
    # No stance, an empty path.
    empty = slipmap.stance_path(1.2, 8.0, -0.5, 500.0)
    assert empty.outcome is Outcome.NO_STANCE and len(empty) == 0
    with pytest.raises(ValueError, match="apex_height"):
        slipmap.stance_path(0.5, 3.0, 0.25, 500.0)


def test_a_run_ends_at_a_next_apex_that_runs_backwards():
    sim = slipmap.simulate(1.2, 3.0, 0.25, 500.0, strides=6)
    assert sim.final_apex and sim.ended_with is Outcome.REVERSES and len(sim.outcome) < 6
    assert sim.apex_speed[-1] < 0 and np.all(sim.apex_speed[:-1] >= 0)
    last = slipmap.apex_map(sim.apex_height[-2], sim.apex_speed[-2], 0.25, 500.0)
    assert last.outcome is Outcome.REVERSES and last.next_apex_speed == sim.apex_speed[-1]
    assert len(sim.apex_height) == len(sim.outcome) + 1
