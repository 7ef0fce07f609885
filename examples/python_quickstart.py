# %% [markdown]
# # slipmap from Python
#
# A notebook-style tour (cells marked `# %%`, for Jupyter, VS Code or `python` alone):
# one step, a whole grid in one call, neutral angles, the approximate maps' accuracy,
# strides with their trajectory, and vibly's `p_map`. SI units; leg angles in rad from the
# vertical, positive when the toe is ahead of the hip.

# %%
import numpy as np

import slipmap

# %% [markdown]
# ## One step of the apex return map

# %%
step = slipmap.apex_map(1.2, 3.0, 0.25, 500.0)  # apex height, speed, touchdown angle, k
print(step)
print("next apex:", step.outcome, float(step.next_apex_height), "m")

# %% [markdown]
# ## A grid in one call
# Arguments broadcast like NumPy's: 101 angles against 50 stiffnesses is one call, computed
# in parallel with the GIL released.

# %%
angles = np.linspace(0.0, 0.5, 101)
stiffness = np.linspace(200.0, 2000.0, 50)[:, None]
grid = slipmap.apex_map(1.2, 4.0, angles, stiffness)
ok = grid.outcome == slipmap.Outcome.OK
print(f"grid {grid.shape}: {ok.mean():.0%} of the conditions reach a next apex")
names, counts = np.unique(grid.names(), return_counts=True)
print(dict(zip(names.tolist(), counts.tolist())))

# %% [markdown]
# ## Period-1 running: where the next apex height equals this one
# Along each stiffness row, a sign change of `next_apex_height - 1.2` between two steps that
# reach an apex brackets a fixed point.

# %%
defect = grid.next_apex_height - 1.2
both = np.isfinite(defect[:, 1:]) & np.isfinite(defect[:, :-1])
rows, cols = np.nonzero(both & (np.sign(defect[:, 1:]) != np.sign(defect[:, :-1])))
print(f"{len(rows)} brackets; e.g. k = {stiffness[rows[0], 0]:.0f} N/m between "
      f"{angles[cols[0]]:.3f} and {angles[cols[0] + 1]:.3f} rad")

# %% [markdown]
# ## Neutral angles and the approximate maps' accuracy
# At the neutral angle the stance is symmetric; the approximate maps are compared with the
# exact one at the same conditions.

# %%
speeds = np.linspace(1.0, 6.0, 6)
neutral = slipmap.neutral_angle(1.2, speeds, 1000.0)
print("neutral angles (rad):", np.round(neutral, 4))
exact = slipmap.apex_map(1.2, speeds, neutral + 0.05, 1000.0)
for method in ["geyer", "gravity-corrected", "gravity-averaged"]:
    approx = slipmap.apex_map(1.2, speeds, neutral + 0.05, 1000.0, method=method)
    error = np.abs(approx.next_apex_height - exact.next_apex_height)
    print(f"{method:>18}: max |error in next apex height| = {np.nanmax(error):.2e} m")

# %% [markdown]
# ## Strides and their trajectory

# %%
sim = slipmap.simulate(1.2, 3.0, 0.25, 500.0, strides=10, trajectory=True, sample_dt=0.002)
print(sim)
print("apex heights:", np.round(sim.apex_height, 4))
tr = sim.trajectory
stance = tr.phase == slipmap.Phase.STANCE
print(f"{len(tr)} samples, {stance.mean():.0%} in stance; x from 0 to {tr.x[-1]:.2f} m")

# %% [markdown]
# ## vibly users: one changed import

# %%
from slipmap.vibly import p_map  # instead of: from models.slip import p_map

p = {"mass": 80.0, "stiffness": 8200.0, "resting_length": 0.9,
     "actuator_resting_length": 0.1, "gravity": 9.81, "angle_of_attack": np.pi / 5}
aoa, l0 = p["angle_of_attack"], 1.0
x0 = np.array([0.0, 1.0, 5.5, 0.0, np.sin(aoa) * l0, 1.0 - np.cos(aoa) * l0, 0.0])
x1, failed = p_map(x0, p)
print("vibly state after one step:", np.round(x1, 4), "failed:", failed)
