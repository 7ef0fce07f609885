"""slipmap: the spring-loaded inverted pendulum (SLIP) from NumPy, at Rust speed.

The exact hybrid simulator (closed-form flight, DOP853 stance) and the approximate stance maps
of Arslan, Saranli & Morgul (ICRA 2009) -- Geyer et al. 2005, Schwind & Koditschek 2000, the
paper's gravity correction -- and the gravity-averaged map, as vectorised NumPy functions:

- :func:`apex_map`: apex -> next apex for arrays of conditions (broadcasting);
- :func:`neutral_angle`: the touchdown angle of a symmetric stance;
- :func:`simulate`: strides in a row, with the sampled trajectory on request;
- :func:`stance_path`: the predicted stance trajectory after one apex;
- :func:`methods`: the stance maps, their references and options;
- :func:`fixed_points`: periodic gaits with their multipliers, at fixed energy or apex speed;
- :func:`stability_grid`: self-stability and the survival count over stiffness x angle of
  attack (Seyfarth et al. 2002); :func:`apex_energy`: the energy level of an apex;
- :func:`viability`: the viability kernel and measure of a state-action grid (vibly's
  ``compute_QV``);
- :func:`run_trial`: a controller against the plant over a :class:`Terrain`;
- :mod:`slipmap.vibly`: a drop-in for vibly's SLIP ``p_map``.

Conventions (SI units): ``x`` forward, ``y`` up, flat ground at ``y = 0``, the apex at
``x = 0``. Leg angles are measured from the vertical and are positive when the toe is ahead of
the hip. Invalid values raise ``ValueError`` with the library's message; physical outcomes (a
fall, a descending liftoff ...) are data: :class:`Outcome`.

The computations release the GIL and split large arrays over all cores (rayon's threads;
``RAYON_NUM_THREADS`` sets their number).
"""

from ._core import Method, Outcome, methods, outcome_names
from ._maps import ApexMapResult, apex_map, neutral_angle
from ._strides import Phase, Simulation, StancePath, Trajectory, simulate, stance_path
from ._gaits import (
    FixedPoints,
    StabilityGrid,
    Viability,
    apex_energy,
    fixed_points,
    stability_grid,
    viability,
)
from ._terrain import Aim, StrideEnd, Terrain, Trial, run_trial
from . import vibly

__all__ = [
    "Aim",
    "ApexMapResult",
    "FixedPoints",
    "Method",
    "Outcome",
    "Phase",
    "Simulation",
    "StabilityGrid",
    "StancePath",
    "StrideEnd",
    "Terrain",
    "Trajectory",
    "Trial",
    "Viability",
    "apex_energy",
    "apex_map",
    "fixed_points",
    "methods",
    "neutral_angle",
    "outcome_names",
    "run_trial",
    "simulate",
    "stability_grid",
    "stance_path",
    "viability",
    "vibly",
]
