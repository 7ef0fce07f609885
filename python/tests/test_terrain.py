"""Terrain and controllers: ``run_trial`` is bit for bit the trial of ``slipmap terrain`` (its
strides.csv and runs.csv) on given and on random ground, and flat ground is the flat map."""

import csv
import subprocess

import numpy as np
import pytest

import slipmap
from slipmap import Aim, StrideEnd, Terrain

HEAD = """seed = 7
trials = {trials}
strides = 12

[body]
mass = 80.0
leg_length = 1.0
stiffness = 20000.0
gravity = 9.81

[start]
apex_height = 1.0
apex_speed = 5.0

[target]
apex_height = 1.0
"""

CONTROLLERS = """
[example]
controller = "{example}"
roughness = {roughness}
trial = {trial}

[[controllers]]
controller = "fixed-angle"

[[controllers]]
controller = "retraction"
rate = 1.5

[[controllers]]
controller = "deadbeat"
model = {{ method = "geyer" }}
"""

STEPS = [(2.0, 0.04), (3.5, -0.03), (6.0, 0.02), (8.0, 0.0)]
STEPS_TOML = (HEAD.format(trials=1)
              + "\n[terrain]\nkind = \"steps\"\nfirst_level = 0.0\nsteps = "
              + repr([list(s) for s in STEPS]) + "\n"
              + CONTROLLERS.format(example="deadbeat-geyer", roughness=0.07, trial=0))
RANDOM_TOML = (HEAD.format(trials=2)
               + "\n[terrain]\nkind = \"random\"\nroughness = [0.0, 0.15]\n"
               "step_length = [0.5, 1.5]\nrun_up = 1.0\n"
               + CONTROLLERS.format(example="retraction", roughness=0.15, trial=1))
# The study's ground: its run-up and 20 leg lengths per stride.
LENGTH = 1.0 + 12 * 20.0
SPECS = {
    "fixed-angle": "fixed-angle",
    "retraction": {"controller": "retraction", "rate": 1.5},
    "deadbeat-geyer": "deadbeat-geyer",
}


def run_study(cli, tmp_path, toml):
    config = tmp_path / "terrain.toml"
    config.write_text(toml)
    out = tmp_path / "out"
    subprocess.run([cli, "terrain", "--config", str(config), "--out", str(out), "--quiet"],
                   check=True, capture_output=True, cwd=tmp_path)
    read = lambda name: list(csv.DictReader(open(out / name, newline="")))
    return read("runs.csv"), read("strides.csv")


def number(text):
    return float(text) if text else np.nan


def same(a, b):
    a, b = np.asarray(a, dtype=np.float64), np.asarray(b, dtype=np.float64)
    return a.shape == b.shape and bool(np.all((a == b) | (np.isnan(a) & np.isnan(b))))


def trial_of(spec, terrain):
    return slipmap.run_trial(1.0, 5.0, 20000.0, mass=80.0, controller=spec, terrain=terrain,
                             strides=12, target_height=1.0)


def check_run(row, trial):
    assert trial.controller == row["controller"]
    assert trial.survived == int(row["strides_survived"])
    assert trial.outcome == row["outcome"]
    assert same(trial.rms_error if trial.rms_error is not None else np.nan,
                number(row["rms_apex_error"]))
    assert same(trial.reachable_rms_error if trial.reachable_rms_error is not None else np.nan,
                number(row["rms_apex_error_reachable"]))
    assert trial.reachable_apexes == int(row["reachable_apexes"])
    assert trial.unreachable == int(row["unreachable_strides"])


def check_strides(rows, trial):
    assert len(trial) == len(rows)
    for name in ("t", "x", "apex_height", "ground_under_apex", "apex_speed", "touchdown_angle",
                 "landing_level", "toe_x", "predicted_miss", "next_apex_height",
                 "apex_height_error"):
        assert same(getattr(trial, name), [number(r[name]) for r in rows]), name
    assert [str(Aim(a)) for a in trial.aim] == [r["aim"] for r in rows]
    assert trial.ends().tolist() == [r["end"] for r in rows]
    assert trial.model_evaluations.tolist() == [int(r["model_evaluations"]) for r in rows]


def test_trials_over_given_steps_are_those_of_slipmap_terrain(cli, tmp_path):
    runs, strides = run_study(cli, tmp_path, STEPS_TOML)
    terrain = Terrain(0.0, STEPS)
    for row in runs:
        check_run(row, trial_of(SPECS[row["controller"]], terrain))
    check_strides(strides, trial_of("deadbeat-geyer", terrain))


def test_trials_over_random_ground_are_those_of_slipmap_terrain(cli, tmp_path):
    runs, strides = run_study(cli, tmp_path, RANDOM_TOML)
    roughness = [0.0, 0.15]
    for row in runs:
        r = roughness.index(float(row["roughness"]))
        terrain = Terrain.random(roughness[r], seed=7, keys=(r, int(row["trial"])), length=LENGTH)
        check_run(row, trial_of(SPECS[row["controller"]], terrain))
    example = trial_of(SPECS["retraction"], Terrain.random(0.15, seed=7, keys=(1, 1),
                                                           length=LENGTH))
    check_strides(strides, example)


def test_flat_ground_is_the_flat_apex_map():
    trial = slipmap.run_trial(1.0, 5.0, 20000.0, mass=80.0, controller={
        "controller": "fixed-angle", "angle": 0.41}, strides=6)
    sim = slipmap.simulate(1.0, 5.0, 0.41, 20000.0, mass=80.0, strides=6)
    n = len(trial)
    assert np.all(trial.touchdown_angle == 0.41) and np.all(trial.aim == Aim.NONE)
    assert same(trial.apex_height, sim.apex_height[:n]) and same(trial.x, sim.x[:n])
    assert same(trial.t, sim.t[:n]) and np.all(trial.ground_under_apex == 0.0)
    ok = trial.end == StrideEnd.APEX
    assert same(trial.next_apex_height[ok], sim.apex_height[1:n + 1][ok])


def test_deadbeat_control_meets_its_target_and_errors_are_data():
    ground = Terrain(0.0, [(3.0, 0.05), (6.0, -0.05)])
    oracle = slipmap.run_trial(1.0, 5.0, 20000.0, mass=80.0, terrain=ground, strides=8,
                               controller="deadbeat-exact", target_height=1.02)
    assert oracle.outcome == "completed" and oracle.survived == 8
    # The exact model is the plant: every apex meets the target to the root tolerance.
    reached = oracle.aim == Aim.REACHED
    assert reached.any() and np.all(np.abs(oracle.apex_height_error[reached]) < 1e-8)
    speed = slipmap.run_trial(1.0, 5.0, 20000.0, mass=80.0, strides=4, target_speed=5.2,
                              controller="deadbeat-exact")
    reached = speed.aim[:-1] == Aim.REACHED
    assert reached.any() and np.all(np.abs(speed.apex_speed[1:][reached] - 5.2) < 1e-6)
    # A step up too high to clear: the toe trips, and the trial says so.
    wall = slipmap.run_trial(1.0, 5.0, 20000.0, mass=80.0, terrain=Terrain(0.0, [(1.0, 0.5)]),
                             strides=5)
    assert wall.outcome == "trips" and wall.end[-1] == StrideEnd.TRIPS
    assert np.isnan(wall.touchdown_angle[-1])
    with pytest.raises(ValueError, match="strictly increasing"):
        Terrain(0.0, [(1.0, 0.1), (1.0, 0.2)])
    with pytest.raises(ValueError, match="invalid ground_height = nan|invalid ground_height = NaN"):
        Terrain(float("nan"))
    with pytest.raises(ValueError, match="controller: unknown variant `pid`"):
        slipmap.run_trial(1.0, 5.0, 20000.0, controller="pid")
    with pytest.raises(ValueError, match="invalid stiffness = -1"):
        slipmap.run_trial(1.0, 5.0, -1.0)
    with pytest.raises(ValueError, match="at most one of target_height and target_speed"):
        slipmap.run_trial(1.0, 5.0, 500.0, target_height=1.0, target_speed=2.0)


def test_terrain_profiles_and_heights(tmp_path):
    profile = tmp_path / "ground.csv"
    profile.write_text("x,height\n-1.0,0.0\n2.0,0.1\n3.5,0.0\n")
    t = Terrain.from_csv(profile)
    assert t.first_level == 0.0 and t.step_x.tolist() == [2.0, 3.5]
    assert t.height_at([1.0, 2.0, 3.0, 3.5, 9.0]).tolist() == [0.0, 0.1, 0.1, 0.0, 0.0]
    profile.write_text("x,height\n0,0\n1,abc\n")
    with pytest.raises(ValueError, match='line 3, column height: "abc" is not a number'):
        Terrain.from_csv(profile)
    random = Terrain.random(0.2, seed=3, length=40.0)
    shorter = Terrain.random(0.2, seed=3, length=10.0)
    # A shorter ground is the first steps of the same ground.
    assert same(random.step_x[:len(shorter.step_x)], shorter.step_x)
    assert np.all(np.abs(random.step_height) <= 0.1) and random.step_x[0] == 1.0
    assert len(Terrain.random(0.0, length=10.0).step_x) == 0  # zero roughness: flat, exactly
