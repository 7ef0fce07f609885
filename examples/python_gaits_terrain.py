# %% [markdown]
# # Gaits, viability and rough terrain from Python
#
# A notebook-style tour (cells marked `# %%`, for Jupyter, VS Code or `python` alone) of what
# researchers use apex maps for: periodic gaits and their self-stability (Seyfarth et al.
# 2002), the viability kernel (Heim & Sproewitz 2019, vibly's `compute_QV`), and controllers
# running over rough ground. SI units; touchdown angles in rad from the vertical, positive
# when the toe is ahead of the hip; Seyfarth's angle of attack is in degrees from the
# horizontal, `alpha0 = 90 - theta_td`.

# %%
import numpy as np

import slipmap

RUNNER = dict(mass=80.0, leg_length=1.0, gravity=9.81)  # Seyfarth et al.'s runner

# %% [markdown]
# ## Periodic gaits at fixed energy
# The energy of an apex at 1 m and 5 m/s; at 20 kN/m and an angle of attack of 68 degrees the
# reduced map `y -> y'` has two fixed points: a self-stable one (`|lambda| < 1`) and an
# unstable one above it.

# %%
energy = slipmap.apex_energy(1.0, 5.0, mass=80.0)
gaits = slipmap.fixed_points(np.radians(90.0 - 68.0), 20000.0, energy=energy, **RUNNER)
for y, v, lam, err in zip(gaits.apex_height, gaits.apex_speed, gaits.multiplier,
                          gaits.multiplier_error):
    print(f"gait at y* = {y:.4f} m, {v:.3f} m/s: lambda = {lam:+.5f} (+- {err:.0e})")

# %% [markdown]
# ## Where self-stable running exists
# Seyfarth's grid: every gait of every (stiffness, angle of attack) cell, and the strides
# survived (at most 24) from the energy's apex at a fixed angle. The stable band moves to
# flatter legs as the leg stiffens.

# %%
stiffness = np.array([10e3, 20e3, 40e3])
angles = np.arange(54.0, 78.01, 0.5)
grid = slipmap.stability_grid(stiffness, angles, 1.0, 5.0, **RUNNER)
print(grid)
for k, row in zip(stiffness, grid.stable):
    band = angles[row]
    print(f"k = {k / 1e3:4.0f} kN/m: stable for alpha0 in "
          + (f"{band.min():.1f}-{band.max():.1f} deg" if band.size else "none"))
survive = grid.survived_strides == 24
print(f"{survive.sum()} cells survive 24 strides, {grid.stable.sum()} hold a stable gait")

# %% [markdown]
# ## Viability: which apexes can be kept running by choosing the touchdown angle
# vibly's SLIP demo, on a coarser grid: states are normalised apex heights `s = m g y / E`.

# %%
energy = slipmap.apex_energy(0.85, 5.5, mass=80.0)
states = np.linspace(0.1, 0.995, 60)
actions = np.radians(np.linspace(-10.0, 70.0, 81))
v = slipmap.viability(states, actions, energy, 8200.0, **RUNNER)
kernel = states[v.viable_states]
print(f"{v}: kernel s = {kernel.min():.3f}-{kernel.max():.3f}, "
      f"largest measure {v.measure.max():.3f}")
reasons, counts = np.unique(v.failure[v.failed], return_counts=True)
print("why steps fail:", dict(zip(reasons.tolist(), counts.tolist())))

# %% [markdown]
# ## Running over rough ground
# The terrain study's random ground (its stream for roughness index 4, trial 0: 20 % of the
# leg length), run by a fixed angle and by deadbeat control on two maps.

# %%
ground = slipmap.Terrain.random(0.2, seed=1, keys=(4, 0), length=60.0)
print(ground, "first levels:", np.round(ground.step_height[:4], 3))
for controller in ["fixed-angle", "deadbeat-geyer", "deadbeat-gravity-averaged"]:
    trial = slipmap.run_trial(1.0, 5.0, 20000.0, terrain=ground, strides=20,
                              controller=controller, **RUNNER)
    rms = "-" if trial.rms_error is None else f"{1e3 * trial.rms_error:.2f} mm"
    print(f"{controller:>26}: {trial.survived:2d} strides, {trial.outcome}, RMS error {rms}")
