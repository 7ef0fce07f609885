"""Gaits, self-stability and viability: bit for bit those of ``slipmap gaits`` and ``slipmap
viability`` on the same small grids (the CLI prints the shortest decimal that round-trips), and
consistent with the single steps they are made of."""

import csv
import json
import subprocess

import numpy as np
import pytest

import slipmap

BODY = """
[body]
mass = 80.0
leg_length = 1.0
gravity = 9.81
"""

GAITS_TOML = BODY + """
[energy]
apex_height = 1.0
apex_speed = 5.0

[grid]
stiffness = { min = 10000.0, max = 20000.0, count = 2 }
angle_of_attack_deg = { min = 56.0, max = 70.0, count = 8 }

[[methods]]
name = "exact"
method = "exact"

[[methods]]
name = "geyer"
method = "geyer"
"""

VIABILITY_TOML = "stiffness = 8200.0\n" + BODY + """
[energy]
apex_height = 0.85
apex_speed = 5.5

[grid]
state = { min = 0.1, max = 0.995, count = 24 }
touchdown_angle_deg = { min = -10.0, max = 70.0, count = 21 }

[[methods]]
name = "exact"
method = "exact"

[[methods]]
name = "gravity-averaged"
method = "gravity-averaged"
"""


def run_study(cli, tmp_path, command, toml):
    config = tmp_path / f"{command}.toml"
    config.write_text(toml)
    out = tmp_path / command
    subprocess.run([cli, command, "--config", str(config), "--out", str(out), "--quiet"],
                   check=True, capture_output=True)
    return out


def number(text):
    return float(text) if text else np.nan


def same(a, b):
    """Equal to the last bit, NaN where the other is NaN."""
    a, b = np.asarray(a, dtype=np.float64), np.asarray(b, dtype=np.float64)
    return a.shape == b.shape and bool(np.all((a == b) | (np.isnan(a) & np.isnan(b))))


@pytest.fixture(scope="module")
def gaits_csv(cli, tmp_path_factory):
    out = run_study(cli, tmp_path_factory.mktemp("gaits"), "gaits", GAITS_TOML)
    with open(out / "gaits.csv", newline="") as f:
        return list(csv.DictReader(f))


@pytest.mark.parametrize("method", ["exact", "geyer"])
def test_the_stability_grid_is_that_of_slipmap_gaits(gaits_csv, method):
    rows = [r for r in gaits_csv if r["method"] == method]
    stiffness = np.unique([float(r["stiffness"]) for r in rows])
    # The angles in the file's order (stiffness-major, angle fastest).
    angles = np.array([float(r["angle_of_attack_deg"]) for r in rows if float(r["stiffness"])
                       == stiffness[0]])
    angles = angles[np.sort(np.unique(angles, return_index=True)[1])]
    grid = slipmap.stability_grid(stiffness, angles, 1.0, 5.0, mass=80.0, method=method)
    assert grid.shape == (2, 8)
    gaits = grid.gaits
    expected = []
    for r in rows:
        i = int(np.flatnonzero(stiffness == float(r["stiffness"]))[0])
        j = int(np.flatnonzero(angles == float(r["angle_of_attack_deg"]))[0])
        assert grid.touchdown_angle[j] == float(r["touchdown_angle"])
        assert grid.survived_strides[i, j] == int(r["survived_strides"])
        if r["apex_height"]:
            expected.append((i * 8 + j, r))
        else:
            assert grid.gaits.count[i, j] == 0
    assert len(gaits) == len(expected)
    for k, (cell, r) in enumerate(expected):
        assert gaits.cell[k] == cell
        for field in ("apex_height", "apex_speed", "multiplier", "multiplier_error", "residual"):
            assert same(getattr(gaits, field)[k], number(r[field])), (field, r)
        assert gaits.stable[k] == (r["stable"] == "true")
    if method == "exact":
        # The band of Seyfarth et al.: stable near 58 degrees at 10 kN/m and 68 at 20 kN/m.
        assert grid.stable[0, 1] and grid.stable[1, 6] and grid.stable.sum() >= 2
        assert np.all(grid.survived_strides[grid.stable] == 24)


def test_fixed_points_broadcast_and_agree_with_the_grid(gaits_csv):
    grid = slipmap.stability_grid([10e3, 20e3], [58.0, 68.0], 1.0, 5.0, mass=80.0)
    energy = slipmap.apex_energy(1.0, 5.0, mass=80.0)
    assert energy == grid.energy
    theta = grid.touchdown_angle
    fp = slipmap.fixed_points(theta, np.array([[10e3], [20e3]]), energy=energy, mass=80.0)
    assert fp.shape == (2, 2) and np.array_equal(fp.count, grid.gaits.count)
    for name in ("apex_height", "multiplier", "multiplier_error", "residual"):
        assert same(getattr(fp, name), getattr(grid.gaits, name)), name
    assert same(fp.lowest_stable(), grid.stable_apex_height)
    one = fp.of(1, 1)
    assert one.shape == () and len(one) == int(fp.count[1, 1])
    assert same(one.apex_height, fp.apex_height[fp.cell == 3])
    # Scalars: the gaits of one condition; each is a fixed point of the step it repeats.
    g = slipmap.fixed_points(theta[1], 20e3, energy=energy, mass=80.0)
    assert g.shape == () and int(g.count) == len(g) >= 1
    for y, v, res in zip(g.apex_height, g.apex_speed, g.residual):
        step = slipmap.apex_map(y, v, theta[1], 20e3, mass=80.0)
        assert step.next_apex_height - y == res and abs(res) <= 1e-9
        assert 80.0 * 9.81 * y + 40.0 * v * v == pytest.approx(energy, rel=1e-14)
    assert np.array_equal(g.stable, np.abs(g.multiplier) < 1)


def test_fixed_points_at_an_apex_speed_repeat_their_apex():
    g = slipmap.fixed_points([0.35, 0.4], 20000.0, apex_speed=5.0, max_height=1.5, mass=80.0)
    assert len(g) >= 2
    assert np.all(g.apex_speed == 5.0)
    step = slipmap.apex_map(g.apex_height, 5.0, np.array([0.35, 0.4])[g.cell], 20000.0,
                            mass=80.0)
    assert np.all(np.abs(step.next_apex_height - g.apex_height) <= 1e-9)
    # The multiplier is taken at the gait's energy: the same as fixed_points at that energy.
    y, cell = g.apex_height[0], g.cell[0]
    at_energy = slipmap.fixed_points([0.35, 0.4][cell], 20000.0, mass=80.0,
                                     energy=slipmap.apex_energy(y, 5.0, mass=80.0))
    k = np.argmin(np.abs(at_energy.apex_height - y))
    assert at_energy.multiplier[k] == pytest.approx(g.multiplier[0], abs=1e-6)


def test_gait_arguments_are_checked_with_the_librarys_messages():
    with pytest.raises(ValueError, match="exactly one of energy"):
        slipmap.fixed_points(0.3, 500.0)
    with pytest.raises(ValueError, match="max_height goes with apex_speed"):
        slipmap.fixed_points(0.3, 500.0, apex_speed=3.0)
    with pytest.raises(ValueError, match=r"invalid energy = -1: must be greater than zero \(at "
                                         r"index 1\)"):
        slipmap.fixed_points(0.3, 500.0, energy=[20.0, -1.0])
    with pytest.raises(ValueError, match="max_height = 0.5"):
        slipmap.fixed_points(0.3, 500.0, apex_speed=3.0, max_height=0.5)
    with pytest.raises(ValueError, match="invalid scan_points = 1"):
        slipmap.fixed_points(0.3, 500.0, energy=20.0, scan_points=1)
    with pytest.raises(ValueError, match="invalid stiffness = -5"):
        slipmap.stability_grid([500.0, -5.0], [60.0], 1.0, 3.0)
    with pytest.raises(ValueError, match="invalid survival_limit = 0"):
        slipmap.stability_grid([500.0], [60.0], 1.0, 3.0, survival_limit=0)
    with pytest.raises(ValueError, match="1-D"):
        slipmap.stability_grid([[500.0]], [60.0], 1.0, 3.0)


@pytest.fixture(scope="module")
def viability_json(cli, tmp_path_factory):
    out = run_study(cli, tmp_path_factory.mktemp("viability"), "viability", VIABILITY_TOML)
    return json.loads((out / "viability.json").read_text())


@pytest.mark.parametrize("index", [0, 1])
def test_viability_is_that_of_slipmap_viability(viability_json, index):
    study = viability_json
    expected = study["methods"][index]
    states = np.array(study["states"])
    actions = np.radians(study["touchdown_angle_deg"])
    energy = slipmap.apex_energy(0.85, 5.5, mass=80.0)
    assert energy == study["energy"]
    v = slipmap.viability(states, actions, energy, 8200.0, mass=80.0, method=expected["name"])
    assert np.array_equal(v.failed, expected["failed"])
    next_state = np.array([[np.nan if s is None else s for s in row]
                           for row in expected["next_state"]])
    assert same(v.next_state, next_state)
    next_bin = np.array([[-1 if b is None else b for b in row] for row in expected["next_bin"]])
    assert np.array_equal(v.next_bin, next_bin)
    assert np.array_equal(v.viable, expected["viable"])
    assert np.array_equal(v.viable_states, expected["viable_states"])
    assert same(v.measure, expected["measure"])
    assert np.array_equal(v.failed, v.failure != "")
    assert v.viable_states.any() and not v.viable_states.all()


def test_viability_transitions_are_single_steps():
    energy = slipmap.apex_energy(0.85, 5.5, mass=80.0)
    states = np.linspace(0.1, 0.995, 12)
    actions = np.radians(np.linspace(-10.0, 70.0, 9))
    v = slipmap.viability(states, actions, energy, 8200.0, mass=80.0)
    height = states[:, None] * (energy / (80.0 * 9.81))
    speed = np.sqrt(2.0 * (energy / 80.0 - 9.81 * height))
    low = height <= np.cos(actions)
    low = low & np.ones(v.failed.shape, bool)
    assert np.all(v.failure[low] == "toe_in_ground") and low.any()
    step = slipmap.apex_map(np.where(low, 2.0, height), speed, actions, 8200.0, mass=80.0)
    ok = ~low & (step.outcome <= slipmap.Outcome.REVERSES)
    backwards = ok & (step.next_apex_speed <= 0)
    assert np.all(v.failure[backwards] == "backwards") and backwards.any()
    assert np.all(v.failure[~low & ~ok] == slipmap.outcome_names(step.outcome[~low & ~ok]))
    lands = ~v.failed
    potential = 9.81 * step.next_apex_height[lands]
    s_next = potential / (potential + 0.5 * step.next_apex_speed[lands] ** 2)
    np.testing.assert_allclose(v.next_state[lands], s_next, rtol=1e-12)
    assert np.array_equal(v.next_bin[lands], np.digitize(v.next_state[lands], states))
    # Allowing backwards steps only adds pairs that land.
    lenient = slipmap.viability(states, actions, energy, 8200.0, mass=80.0,
                                backwards_is_failure=False)
    assert np.all(lenient.failed <= v.failed) and np.any(lenient.failed < v.failed)
    with pytest.raises(ValueError, match="states must increase"):
        slipmap.viability([0.5, 0.4], actions, energy, 8200.0, mass=80.0)
    with pytest.raises(ValueError, match=r"invalid state = 1.5: must be in \(0, 1\]"):
        slipmap.viability([1.5], actions, energy, 8200.0, mass=80.0)
