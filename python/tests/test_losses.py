"""The leg's losses and actuation (damping, damping_ratio, energy_input, liftoff): the same
numbers as the command line, the energy balance, the approximate maps' refusal and the
errors."""

import csv
import subprocess

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

import slipmap
from slipmap import Outcome
from test_shared_set import COLUMNS, assert_bit_identical, keywords, shared_set, through_cli

LOSS_COLUMNS = ("damping", "energy_input")


def damped_set():
    """The shared set with a damping and an energy input per row (some rows lossless)."""
    rows = shared_set()[:600]
    rng = np.random.default_rng(2010)
    damping = rng.choice([0.0, 0.5, 2.0, 8.0], len(rows)) * rng.uniform(0.5, 1.0, len(rows))
    energy = rng.choice([0.0, 0.0, 0.4, -0.2], len(rows))
    return np.column_stack([rows, damping, energy])


def energy(height, speed, mass=1.0, gravity=9.81):
    """The apex's total energy (J): the leg is at rest length in flight."""
    return mass * gravity * height + 0.5 * mass * speed ** 2


@pytest.mark.parametrize("method", ["exact", "damped"])
@pytest.mark.parametrize("liftoff", ["rest-length", "zero-force"])
def test_a_damped_set_matches_the_command_line_bit_for_bit(cli, tmp_path, method, liftoff):
    rows = damped_set()
    outcomes, values, _ = through_cli(cli, rows, tmp_path, method, ["--liftoff", liftoff],
                                      columns=COLUMNS + LOSS_COLUMNS)
    python = slipmap.apex_map(**keywords(rows[:, :7]), damping=rows[:, 7],
                              energy_input=rows[:, 8], liftoff=liftoff, method=method,
                              invalid="mark")
    assert_bit_identical(python, outcomes, values)
    assert {"ok", "falls", "invalid_input"} <= set(outcomes)


def test_scalar_losses_match_the_command_lines_flags(cli, tmp_path):
    rows = shared_set()[:300]
    flags = ["--damping-ratio", "0.05", "--energy-input", "0.3", "--liftoff", "zero-force"]
    outcomes, values, _ = through_cli(cli, rows, tmp_path, "exact", flags)
    python = slipmap.apex_map(**keywords(rows), damping_ratio=0.05, energy_input=0.3,
                              liftoff="zero-force", invalid="mark")
    assert_bit_identical(python, outcomes, values)


def test_neutral_angle_and_simulate_match_the_command_line(cli, tmp_path):
    body = ["--apex-height", "1.2", "--apex-speed", "4", "--stiffness", "500",
            "--damping-ratio", "0.1", "--energy-input", "0.5"]
    printed = subprocess.run([cli, "neutral", *body], check=True, capture_output=True,
                             text=True).stdout
    angle = slipmap.neutral_angle(1.2, 4.0, 500.0, damping_ratio=0.1, energy_input=0.5)
    assert float(printed) == angle and np.isfinite(angle)
    out = tmp_path / "apexes.csv"
    subprocess.run([cli, "simulate", "--apex-height", "1.2", "--apex-speed", "3",
                    "--touchdown-angle", "0.2", "--stiffness", "500", "--damping", "1.5",
                    "--energy-input", "0.6,0.2,0.9", "--liftoff", "zero-force",
                    "--output", str(out)], capture_output=True)
    with open(out, newline="") as f:
        apexes = list(csv.DictReader(f))
    sim = slipmap.simulate(1.2, 3.0, 0.2, 500.0, damping=1.5, energy_input=[0.6, 0.2, 0.9],
                           liftoff="zero-force")
    assert sim.energy_input.tolist() == [0.6, 0.2, 0.9]
    for name in ("t", "x", "apex_height", "apex_speed"):
        assert [float(a[name]) for a in apexes] == getattr(sim, name).tolist(), name


def test_damping_loses_energy_and_an_energy_input_adds_it():
    height, speed = 1.2, 3.0
    start = energy(height, speed)
    damped = slipmap.apex_map(height, speed, 0.25, 500.0, damping=[0.5, 2.0, 4.0])
    assert (damped.outcome == Outcome.OK).all()
    lost = start - energy(damped.next_apex_height, damped.next_apex_speed)
    # Positive, and more with more damping.
    assert (lost > 0).all() and (np.diff(lost) > 0).all()
    # A lossless leg gains exactly the energy input (the stiffness switch's balance, SPEC §7);
    # the default tolerance of the exact map is good to about 1e-10 relative here.
    added = np.array([-0.3, 0.2, 1.0])
    pushed = slipmap.apex_map(height, speed, 0.25, 500.0, energy_input=added)
    gained = energy(pushed.next_apex_height, pushed.next_apex_speed) - start
    assert np.allclose(gained, added, rtol=0, atol=1e-8 * start)
    # Zero losses are the lossless model to the bit, under either liftoff rule.
    lossless = slipmap.apex_map(height, speed, 0.25, 500.0)
    for rule in ("rest-length", "zero-force"):
        same = slipmap.apex_map(height, speed, 0.25, 500.0, damping=0.0, liftoff=rule)
        assert same.next_apex_height == lossless.next_apex_height


def test_the_damping_ratio_is_c_over_two_root_k_m():
    zeta, k, m = 0.1, 500.0, 1.3
    by_ratio = slipmap.apex_map(1.2, 3.0, 0.25, k, mass=m, damping_ratio=zeta)
    by_c = slipmap.apex_map(1.2, 3.0, 0.25, k, mass=m, damping=2 * zeta * np.sqrt(k * m))
    assert np.isclose(by_ratio.next_apex_height, by_c.next_apex_height, rtol=1e-12)


def test_a_zero_force_liftoff_ends_the_damped_path_before_the_rest_length():
    path = slipmap.stance_path(1.2, 3.0, 0.25, 500.0, damping=3.0, liftoff="zero-force")
    assert path.outcome is Outcome.OK and path.leg_length[-1] < 1.0 - 1e-6
    rest = slipmap.stance_path(1.2, 3.0, 0.25, 500.0, damping=3.0)
    assert abs(rest.leg_length[-1] - 1.0) < 1e-12


def cli_row_message(cli, tmp_path, header, row):
    """The message of `slipmap map` for one input row."""
    rows = np.array([row], dtype=np.float64)
    outcomes, _, messages = through_cli(cli, rows, tmp_path, "exact", columns=header)
    assert outcomes.tolist() == ["invalid_input"]
    return messages[0]


def test_giving_damping_and_damping_ratio_is_the_librarys_error(cli, tmp_path):
    row = [1.2, 3.0, 0.25, 500.0, 1.0, 1.0, 9.81, 1.0, 0.1]
    message = cli_row_message(cli, tmp_path, COLUMNS + ("damping", "damping_ratio"), row)
    assert "not both" in message
    for function, args in [(slipmap.apex_map, (1.2, 3.0, 0.25, 500.0)),
                           (slipmap.neutral_angle, (1.2, 3.0, 500.0)),
                           (slipmap.stance_path, (1.2, 3.0, 0.25, 500.0)),
                           (slipmap.simulate, (1.2, 3.0, 0.25, 500.0))]:
        with pytest.raises(ValueError) as e:
            extra = {"strides": 2} if function is slipmap.simulate else {}
            function(*args, damping=1.0, damping_ratio=0.1, **extra)
        assert str(e.value) == message, function.__name__


@pytest.mark.parametrize("method", ["geyer", "gravity-corrected", "schwind",
                                    "gravity-averaged"])
def test_approximate_maps_refuse_losses_with_the_librarys_message(cli, tmp_path, method):
    rows = np.array([[1.2, 3.0, 0.25, 500.0, 1.0, 1.0, 9.81, 2.0, 0.0],
                     [1.2, 3.0, 0.25, 500.0, 1.0, 1.0, 9.81, 0.0, 0.5],
                     [1.2, 3.0, 0.25, 500.0, 1.0, 1.0, 9.81, 0.0, 0.0]])
    outcomes, _, messages = through_cli(cli, rows, tmp_path, method,
                                        columns=COLUMNS + LOSS_COLUMNS)
    # As in the command line's rows: the refusal is the row's outcome, its message the error.
    marked = slipmap.apex_map(1.2, 3.0, 0.25, 500.0, damping=rows[:, 7],
                              energy_input=rows[:, 8], method=method, invalid="mark")
    assert marked.names().tolist() == outcomes.tolist() == ["invalid_input"] * 2 + ["ok"]
    for i, losses in enumerate([{"damping": 2.0}, {"energy_input": 0.5}]):
        assert method in messages[i]
        with pytest.raises(ValueError) as e:
            slipmap.apex_map(1.2, 3.0, 0.25, 500.0, method=method, **losses)
        assert str(e.value) == messages[i]
        for function, args in [(slipmap.stance_path, (1.2, 3.0, 0.25, 500.0)),
                               (slipmap.neutral_angle, (1.2, 3.0, 500.0))]:
            with pytest.raises(ValueError, match=f"method {method} does not model"):
                function(*args, method=method, **losses)


def test_an_unknown_liftoff_rule_is_the_librarys_error():
    with pytest.raises(ValueError, match="liftoff.*rest-length.*zero-force"):
        slipmap.apex_map(1.2, 3.0, 0.25, 500.0, liftoff="early")
    with pytest.raises(TypeError, match="liftoff must be a string"):
        slipmap.simulate(1.2, 3.0, 0.25, 500.0, strides=1, liftoff=1.0)


anything = st.floats(allow_nan=True, allow_infinity=True, allow_subnormal=True)
plausible = st.one_of(st.floats(-1.0, 20.0), anything)
optional = st.one_of(st.none(), plausible)


@settings(max_examples=60, deadline=None)
@given(optional, optional, plausible, st.sampled_from(["rest-length", "zero-force"]),
       st.sampled_from([m.name for m in slipmap.methods()]))
def test_any_float_losses_give_a_result_or_a_value_error(damping, damping_ratio, energy_input,
                                                        liftoff, method):
    losses = dict(damping=damping, damping_ratio=damping_ratio, energy_input=energy_input,
                  liftoff=liftoff, method=method)
    calls = [
        lambda: slipmap.apex_map(1.2, 3.0, 0.25, 500.0, **losses),
        lambda: slipmap.neutral_angle(1.2, 3.0, 500.0, **losses),
        lambda: slipmap.stance_path(1.2, 3.0, 0.25, 500.0, samples=10, **losses),
        lambda: slipmap.simulate(1.2, 3.0, 0.25, 500.0, strides=2, **losses),
    ]
    for call in calls:
        try:
            call()
        except ValueError as e:
            assert str(e)
