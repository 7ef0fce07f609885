"""Python's results equal the Rust library's to the last bit: the same rows through
``slipmap map`` (the CLI over the same library, its CSV printing the shortest decimal that
round-trips) and through ``slipmap.apex_map``."""

import csv
import subprocess

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

import slipmap
from slipmap._maps import FIELDS

COLUMNS = ("apex_height", "apex_speed", "touchdown_angle", "stiffness", "mass", "leg_length",
           "gravity")


def shared_set():
    """Rows over and beyond the paper's grid, with every outcome and some invalid rows."""
    rng = np.random.default_rng(20090512)
    n = 1500
    rows = np.column_stack([
        rng.uniform(0.9, 1.6, n), rng.uniform(0.0, 9.0, n), rng.uniform(-0.6, 0.7, n),
        rng.uniform(20.0, 3000.0, n), rng.choice([1.0, 1.0, 2.5], n),
        rng.choice([1.0, 1.0, 0.8], n), rng.choice([9.81, 9.81, 1.62], n),
    ])
    rows[:8] = [
        [1.2, 3.0, 0.25, 500.0, 1, 1, 9.81],
        [1.2, 0.0, 0.0, 500.0, 1, 1, 9.81],  # hopping in place
        [1.2, 3.0, 0.25, -1.0, 1, 1, 9.81],  # invalid stiffness
        [0.5, 3.0, 0.25, 500.0, 1, 1, 9.81],  # apex below the touchdown height
        [1.2, 3.0, 1.6, 500.0, 1, 1, 9.81],  # angle past the horizontal
        [1.2, 8.0, -0.5, 500.0, 1, 1, 9.81],  # no stance
        [1.2, 1.0, 0.2, 20.0, 1, 1, 9.81],  # falls
        [1e300, 3.0, 0.2, 500.0, 1, 1, 9.81],  # overflows
    ]
    return rows


def through_cli(cli, rows, tmp_path, method, options=(), columns=COLUMNS):
    source, target = tmp_path / "in.csv", tmp_path / "out.csv"
    with open(source, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(columns)
        w.writerows([[repr(float(v)) for v in row] for row in rows])  # repr round-trips
    subprocess.run([cli, "map", "--method", method, *options, "--input", str(source),
                    "--output", str(target)], check=True, capture_output=True)
    with open(target, newline="") as f:
        out = list(csv.DictReader(f))
    outcomes = np.array([r["outcome"] for r in out], dtype=object)
    values = {n: np.array([float(r[n]) if r[n] else np.nan for r in out]) for n in FIELDS}
    return outcomes, values, [r["message"] for r in out]


def keywords(rows):
    """The rows as apex_map's arguments."""
    return dict(zip(COLUMNS, rows.T))


def through_python(rows, method, **options):
    return slipmap.apex_map(**keywords(rows), method=method, invalid="mark", **options)


def assert_bit_identical(python, cli_outcomes, cli_values):
    assert python.names().tolist() == cli_outcomes.tolist()
    for name in FIELDS:
        ours, theirs = getattr(python, name), cli_values[name]
        assert np.array_equal(np.isnan(ours), np.isnan(theirs)), name
        defined = ~np.isnan(ours)
        assert np.array_equal(ours[defined].view(np.uint64), theirs[defined].view(np.uint64)), name


@pytest.mark.parametrize("method, options, cli_options", [
    ("exact", {}, []),
    ("exact", {"tolerance": 1e-9}, ["--tolerance", "1e-9"]),
    ("geyer", {}, []),
    ("gravity-corrected", {}, []),
    ("schwind", {"mean_point": "turning-point"}, ["--mean-point", "turning-point"]),
    ("gravity-averaged", {}, []),
    ("damped", {}, []),
])
def test_the_shared_set_matches_the_command_line_bit_for_bit(cli, tmp_path, method, options,
                                                            cli_options):
    rows = shared_set()
    outcomes, values, messages = through_cli(cli, rows, tmp_path, method, cli_options)
    python = through_python(rows, method, **options)
    assert_bit_identical(python, outcomes, values)
    assert {"ok", "descending_liftoff", "falls", "no_stance", "invalid_input"} <= set(outcomes)
    # The error raised for an invalid row is the CLI's message for it.
    for i in np.flatnonzero(outcomes == "invalid_input")[:3]:
        with pytest.raises(ValueError) as e:
            slipmap.apex_map(**keywords(rows[i]), method=method, **options)
        assert str(e.value) == messages[i]


finite = st.floats(allow_nan=False, allow_infinity=False, width=64)


@settings(max_examples=25, deadline=None)
@given(st.lists(st.tuples(st.floats(0.5, 3.0), st.floats(0.0, 12.0), st.floats(-1.0, 1.0),
                          st.floats(1.0, 1e4), st.floats(0.1, 10.0), st.floats(0.3, 2.0),
                          st.floats(0.5, 30.0)), min_size=1, max_size=40))
def test_random_rows_match_the_command_line_bit_for_bit(cli, tmp_path_factory, rows):
    rows = np.array(rows, dtype=np.float64)
    outcomes, values, _ = through_cli(cli, rows, tmp_path_factory.mktemp("rows"), "exact")
    assert_bit_identical(through_python(rows, "exact"), outcomes, values)
