"""slipmap: the spring-loaded inverted pendulum (SLIP) from NumPy, at Rust speed.

The exact hybrid simulator (closed-form flight, DOP853 stance) and the approximate stance maps
of Arslan, Saranli & Morgul (ICRA 2009) -- Geyer et al. 2005, Schwind & Koditschek 2000, the
paper's gravity correction -- and the gravity-averaged map, as vectorised NumPy functions:

- :func:`apex_map`: apex -> next apex for arrays of conditions (broadcasting);
- :func:`neutral_angle`: the touchdown angle of a symmetric stance;
- :func:`simulate`: strides in a row, with the sampled trajectory on request;
- :func:`stance_path`: the predicted stance trajectory after one apex;
- :func:`methods`: the stance maps, their references and options;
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
from . import vibly

__all__ = [
    "ApexMapResult",
    "Method",
    "Outcome",
    "Phase",
    "Simulation",
    "StancePath",
    "Trajectory",
    "apex_map",
    "methods",
    "neutral_angle",
    "outcome_names",
    "simulate",
    "stance_path",
    "vibly",
]
