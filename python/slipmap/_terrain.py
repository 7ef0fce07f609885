"""Uneven ground and controllers: closed-loop trials against the plant over a terrain."""

from __future__ import annotations

import enum
import json
from typing import Any, Mapping, Optional, Union

import numpy as np

from . import _native
from ._core import as_count, documented, method_args

StrideEnd = enum.IntEnum("StrideEnd", {n.upper(): i for i, n in enumerate(_native.STRIDE_ENDS)})
StrideEnd.__module__ = "slipmap"
StrideEnd.__doc__ = """How a stride over terrain ended: ``APEX`` (the next apex was reached, moving
forward above the ground), ``FALLS``, ``TRIPS`` (the toe met the riser of a step up),
``LEG_NOT_PLACED`` (the toe is below the ground already at the apex), ``NO_STANCE``,
``DESCENDING_LIFTOFF``, ``REVERSES`` (the next apex moves backwards) or ``NO_SOLUTION`` (an
approximate plant has no solution). ``str(member)`` is the name in ``strides.csv``."""
StrideEnd.__str__ = lambda self: self.name.lower()  # type: ignore[method-assign]
StrideEnd.__repr__ = lambda self: f"StrideEnd.{self.name}"  # type: ignore[method-assign]


class Aim(enum.IntEnum):
    """What a controller expected of its target: ``NONE`` (a fixed policy), ``REACHED`` (its
    model predicts the target is met) or ``UNREACHABLE`` (no admissible angle meets it; the
    closest was taken)."""

    NONE = 0
    REACHED = 1
    UNREACHABLE = 2

    def __str__(self) -> str:
        return self.name.lower()


class Terrain:
    """Piecewise-constant ground: at ``first_level`` (m) before the first step, then at
    ``step_height[i]`` from ``step_x[i]`` on (edges strictly increasing, all finite; only the
    toe touches the ground).

    ``Terrain()`` is flat ground at 0; ``Terrain(0.0, [(2.0, 0.1), (3.5, 0.0)])`` steps up by
    0.1 m at x = 2 m and back down at 3.5 m; :meth:`random` and :meth:`from_csv` give the
    terrain study's other kinds. Invalid steps raise ``ValueError``.
    """

    __slots__ = ("first_level", "step_x", "step_height")

    def __init__(self, first_level: float = 0.0, steps: Any = ()):
        steps = np.asarray(steps, dtype=np.float64)
        if steps.size == 0:
            steps = steps.reshape(0, 2)
        if steps.ndim != 2 or steps.shape[1] != 2:
            raise ValueError(f"steps must be pairs (x, level), not an array of shape {steps.shape}")
        self._set(float(first_level), steps[:, 0], steps[:, 1])

    def _set(self, first_level, step_x, step_height):
        step_x = np.ascontiguousarray(step_x, dtype=np.float64)
        step_height = np.ascontiguousarray(step_height, dtype=np.float64)
        _native.check_terrain(first_level, step_x.tolist(), step_height.tolist())
        self.first_level, self.step_x, self.step_height = first_level, step_x, step_height

    @classmethod
    def _of(cls, steps) -> "Terrain":
        terrain = cls.__new__(cls)
        first_level, step_x, step_height = steps
        terrain._set(first_level, step_x, step_height)
        return terrain

    @classmethod
    def random(cls, roughness: float, *, seed: int = 1, keys=(0, 0), step_length=(0.5, 1.5),
               run_up: float = 1.0, length: float = 100.0,
               leg_length: float = _native.PAPER_LEG_LENGTH) -> "Terrain":
        """Seeded random steps: flat at 0 for ``run_up`` m, then steps of uniform length in
        ``step_length`` (m) with levels uniform in ``[-A/2, A/2]``, ``A = roughness *
        leg_length``, up to ``length`` m (the last level goes on beyond).

        ``keys`` name one of ``seed``'s independent streams: trial ``t`` at roughness index
        ``r`` of ``slipmap terrain`` runs over the stream ``keys=(r, t)`` (its ground extends
        ``run_up + 20 l0`` per stride; a shorter ``length`` gives the first steps of the same
        ground)."""
        if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or not 0 <= seed < 2**64:
            raise ValueError(f"invalid seed = {seed!r}: must be an integer in [0, 2**64)")
        keys = [int(k) for k in keys]
        if any(not 0 <= k < 2**64 for k in keys):
            raise ValueError(f"invalid keys = {keys!r}: must be integers in [0, 2**64)")
        shortest, longest = (float(v) for v in step_length)
        return cls._of(_native.random_terrain(
            float(roughness), shortest, longest, float(run_up), float(length),
            float(leg_length), int(seed), keys,
        ))

    @classmethod
    def from_csv(cls, path) -> "Terrain":
        """A CSV profile with the columns ``x`` and ``height`` (m): the ground is at ``height``
        from ``x`` on, and at the first row's height before it (as ``kind = "profile"`` of
        the terrain study)."""
        return cls._of(_native.read_terrain(str(path)))

    def height_at(self, x) -> Any:
        """The ground height under ``x`` (m; any array shape)."""
        levels = np.concatenate([[self.first_level], self.step_height])
        return levels[np.searchsorted(self.step_x, np.asarray(x, dtype=np.float64), side="right")]

    def __repr__(self) -> str:
        return f"Terrain(first_level={self.first_level!r}, {len(self.step_x)} steps)"


class Trial:
    """The result of :func:`run_trial`: one array element per stride taken (the apex it
    started from, the controller's command and how it ended), and the trial's summary.

    Attributes
    ----------
    t, x : float arrays (s, m)
        The stride's start apex in world coordinates.
    apex_height, ground_under_apex, apex_speed : float arrays (m, m, m/s)
        Its height above the ground under it, that ground, and its speed.
    touchdown_angle, landing_level, toe_x : float arrays (rad, m, m)
        Where the leg landed (NaN where it tripped or was not placed).
    aim : uint8 array of :class:`Aim` codes; predicted_miss : float array
        What the controller expected (its model's miss; NaN for ``Aim.NONE``).
    model_evaluations : uint32 array
        Stance-map evaluations of the decision.
    end : uint8 array of :class:`StrideEnd` codes
    next_apex_height, apex_height_error : float arrays (m)
        The next apex above the ground under it, and its miss of the target height (NaN
        where the stride did not reach it).
    decision_seconds : float array
        Wall-clock time of each decision (the one field that varies between runs).
    controller : str
        The controller's key (as in ``runs.csv``).
    survived : int
        Strides that reached their next apex.
    outcome : str
        ``"completed"`` or the end of the stride that ended the trial.
    rms_error, reachable_rms_error : float or None (m)
        RMS apex-height error over the apexes reached (and over those whose target was not
        reported unreachable); None before any.
    reachable_apexes, unreachable, total_model_evaluations : int
    """

    __slots__ = (
        "t", "x", "apex_height", "ground_under_apex", "apex_speed", "touchdown_angle",
        "landing_level", "toe_x", "aim", "predicted_miss", "model_evaluations", "end",
        "next_apex_height", "apex_height_error", "decision_seconds", "controller", "survived",
        "outcome", "rms_error", "reachable_rms_error", "reachable_apexes", "unreachable",
        "total_model_evaluations",
    )

    def __init__(self, arrays: dict):
        for name in self.__slots__:
            setattr(self, name, arrays[name])

    def __len__(self) -> int:
        return len(self.t)

    def ends(self) -> np.ndarray:
        """The stride ends as names (``'apex'``, ``'trips'`` ...)."""
        return np.asarray(_native.STRIDE_ENDS)[self.end]

    def __repr__(self) -> str:
        return (f"Trial({self.controller}: {self.survived} strides survived, "
                f"outcome={self.outcome})")


def _controller_table(controller: Union[str, Mapping[str, Any]]) -> str:
    if isinstance(controller, str):
        if controller.startswith("deadbeat-"):
            table = {"controller": "deadbeat", "model": {"method": controller[len("deadbeat-"):]}}
        else:
            table = {"controller": controller}
    elif isinstance(controller, Mapping):
        table = dict(controller)
    else:
        raise TypeError(f"controller must be a string or a dict, not {type(controller).__name__}")
    try:
        return json.dumps(table, allow_nan=False)
    except (TypeError, ValueError) as e:
        raise ValueError(f"controller {controller!r}: {e}") from None


@documented
def run_trial(
    apex_height,
    apex_speed,
    stiffness,
    *,
    controller: Union[str, Mapping[str, Any]] = "fixed-angle",
    terrain: Optional[Terrain] = None,
    strides: int = 100,
    target_height=None,
    target_speed=None,
    mass=_native.PAPER_MASS,
    leg_length=_native.PAPER_LEG_LENGTH,
    gravity=_native.PAPER_GRAVITY,
    method="exact",
    **method_options,
) -> Trial:
    """One closed-loop trial: a controller places the leg at every apex and the plant (the
    stance map ``method``, exact by default as in ``slipmap terrain``) runs the stride over
    ``terrain`` (a :class:`Terrain`; flat by default), for at most ``strides`` strides.

    The run starts at the apex ``apex_height`` (m above the ground at ``x = 0``) moving at
    ``apex_speed`` (m/s) on a leg of stiffness ``stiffness`` (N/m). ``controller`` is

    - ``"fixed-angle"``: the leg held at the start apex's neutral touchdown angle;
    - ``"retraction"``: swing-leg retraction at 1 rad/s through that angle at the
      flat-ground touchdown;
    - ``"deadbeat-<method>"``, e.g. ``"deadbeat-geyer"``: the touchdown angle for which the
      named map predicts the target in one stride, over the known terrain;
    - or a dict, a ``[[controllers]]`` table of a terrain study file, e.g. ``{"controller":
      "fixed-angle", "angle": 0.4}``, ``{"controller": "retraction", "rate": 2.0}`` or
      ``{"controller": "deadbeat", "model": {"method": "schwind", "iterations": 3},
      "options": {"scan_step": 0.01}}``.

    The deadbeat controllers aim at ``target_height`` (m above the ground under the next apex;
    default ``apex_height``) or ``target_speed`` (m/s); the errors are always of the height,
    against ``target_height`` (``apex_height`` when aiming at a speed). ``mass``,
    ``leg_length``, ``gravity`` (scalars), ``method`` and its options as in :func:`apex_map`;
    invalid values raise ``ValueError``. A trip, a fall or a backwards apex ends the trial:
    outcomes are data.

    {conventions} The terrain's levels are heights in the same frame; the start apex is at
    ``x = 0``.

    Examples
    --------
    >>> ground = slipmap.Terrain(0.0, [(3.0, 0.05), (6.0, -0.05)])
    >>> trial = slipmap.run_trial(1.0, 5.0, 20000.0, mass=80.0, terrain=ground, strides=8,
    ...                           controller="deadbeat-gravity-averaged")
    >>> trial.outcome, trial.survived, trial.ends()[:2].tolist()
    ('completed', 8, ['apex', 'apex'])
    >>> np.round(trial.touchdown_angle[:3], 4).tolist()  # rad, adapted to each step
    [0.4121, 0.4323, 0.3971]
    """
    if target_height is not None and target_speed is not None:
        raise ValueError("give at most one of target_height and target_speed")
    if target_speed is not None:
        target, value = "speed", float(target_speed)
    else:
        target = "apex_height"
        value = float(apex_height if target_height is None else target_height)
    terrain = Terrain() if terrain is None else terrain
    if not isinstance(terrain, Terrain):
        raise TypeError(f"terrain must be a slipmap.Terrain, not {type(terrain).__name__}")
    name, options = method_args(method, method_options)
    arrays = _native.run_trial(
        name, options, _controller_table(controller), float(apex_height), float(apex_speed),
        float(stiffness), float(mass), float(leg_length), float(gravity), terrain.first_level,
        terrain.step_x.tolist(), terrain.step_height.tolist(), as_count("strides", strides, 1),
        target, value,
    )
    return Trial(arrays)
