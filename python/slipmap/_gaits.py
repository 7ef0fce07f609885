"""Periodic gaits and self-stability (fixed points, the stability grid, the survival count)
and viability (vibly's ``compute_QV``)."""

from __future__ import annotations

from typing import Any, Optional

import numpy as np

from . import _native
from ._core import (
    as_count,
    as_float_arrays,
    as_vector,
    documented,
    method_args,
    raise_row_error,
    scalar_or_array,
)

#: The failure reasons of :func:`viability` (``""`` for a step that does not fail).
FAILURES = tuple(_native.FAILURES)

_SEARCH = """scan_points : int
        Heights scanned for sign changes of ``P(y) - y`` (default 64), denser near the
        touchdown height ``l0 cos(touchdown_angle)``; every sign change is polished by Brent's
        method to ``height_tolerance * l0`` (default 1e-13). Two fixed points closer than the
        scan step (near a fold) can be missed: a finer scan shows whether the set is complete.
    derivative_step : float
        The largest difference step ``h`` of the multiplier, in units of ``l0`` (default
        4e-3); the multiplier ``lambda = dP/dy`` is Richardson-extrapolated from central
        differences at ``h``, ``h/2``, ``h/4`` (the step is kept below 1/32 of the distance
        to the touchdown height, where ``P`` has a square-root singularity), and
        ``multiplier_error`` is the difference of the last two extrapolants."""


def _documented(function):
    function.__doc__ = function.__doc__.replace("{search}", _SEARCH)
    return documented(function)


def _search_args(scan_points, height_tolerance, derivative_step):
    return (
        as_count("scan_points", scan_points, 2),
        float(height_tolerance),
        float(derivative_step),
    )


class FixedPoints:
    """The periodic gaits of many conditions, as one table with a row per gait.

    Attributes
    ----------
    shape : tuple
        The broadcast shape of the conditions.
    count : int array of ``shape``
        The number of gaits of each condition.
    cell : int array, one element per gait
        The condition of the gait, as a flat index into ``shape`` (``index`` unravels it).
    apex_height, apex_speed : float arrays, one element per gait (m, m/s)
        The gait's apex, in increasing height within each condition.
    residual : float array (m)
        ``y' - y`` of that apex fed back through the map.
    multiplier : float array
        The non-trivial Floquet multiplier ``lambda = dP/dy`` of the reduced map at the gait's
        energy; NaN where the map fails within every difference step tried.
    multiplier_error : float array
        Its estimated absolute error (NaN with it).
    stable : bool array
        Self-stable: ``|lambda| < 1``.

    ``of(i, j, ...)`` gives the gaits of one condition; ``lowest_stable(field)`` the field of
    each condition's lowest self-stable gait (NaN where it has none).
    """

    __slots__ = (
        "shape", "count", "cell", "apex_height", "apex_speed", "residual", "multiplier",
        "multiplier_error", "stable",
    )

    def __init__(self, shape, arrays: dict):
        self.shape = tuple(shape)
        for name in self.__slots__[2:]:
            setattr(self, name, arrays[name])
        self.count = scalar_or_array(arrays["count"].astype(np.int64), shape)

    @property
    def index(self) -> tuple:
        """Each gait's condition as a tuple of index arrays (``np.unravel_index`` of ``cell``)."""
        return np.unravel_index(self.cell, self.shape)

    def __len__(self) -> int:
        return len(self.cell)

    def of(self, *index) -> "FixedPoints":
        """The gaits of the condition at ``index`` (one integer per dimension of ``shape``)."""
        flat = int(np.ravel_multi_index(index, self.shape)) if self.shape else 0
        rows = self.cell == flat
        arrays = {name: getattr(self, name)[rows] for name in self.__slots__[3:]}
        arrays["cell"] = np.zeros(int(rows.sum()), dtype=np.uint64)
        arrays["count"] = np.array([rows.sum()], dtype=np.uint64)
        return FixedPoints((), arrays)

    def lowest_stable(self, field: str = "apex_height") -> Any:
        """``field`` (``"apex_height"``, ``"apex_speed"``, ``"multiplier"`` ...) of each
        condition's lowest self-stable gait, in ``shape``; NaN where a condition has none."""
        values = np.asarray(getattr(self, field), dtype=np.float64)
        out = np.full(int(np.prod(self.shape, dtype=np.int64)), np.nan)
        stable = np.flatnonzero(self.stable)
        # The gaits of a condition are in increasing height: its first stable one is lowest.
        cells, first = np.unique(self.cell[stable], return_index=True)
        out[cells.astype(np.intp)] = values[stable[first]]
        return scalar_or_array(out, self.shape)

    def __repr__(self) -> str:
        stable = int(np.count_nonzero(self.stable))
        return f"FixedPoints(shape={self.shape}, {len(self)} gaits, {stable} self-stable)"


@documented
def apex_energy(apex_height, apex_speed, *, mass=_native.PAPER_MASS,
                gravity=_native.PAPER_GRAVITY):
    """The total energy ``E = m g y_a + m v_a**2 / 2`` (J, from the ground) of an apex at height
    ``apex_height`` (m) moving at ``apex_speed`` (m/s), for every element of the broadcast
    arguments: the energy level :func:`fixed_points` and :func:`viability` take, computed as
    ``slipmap gaits`` and ``slipmap viability`` compute it from their ``[energy]`` apex.

    {conventions}

    Examples
    --------
    >>> round(float(slipmap.apex_energy(1.0, 5.0, mass=80.0)), 9)  # Seyfarth et al. 2002
    1784.8
    """
    shape, columns = as_float_arrays(apex_height=apex_height, apex_speed=apex_speed, mass=mass,
                                     gravity=gravity)
    energy, first_error = _native.apex_energy(columns)
    raise_row_error(first_error, shape)
    return scalar_or_array(energy, shape)


@_documented
def fixed_points(
    touchdown_angle,
    stiffness,
    *,
    energy=None,
    apex_speed=None,
    max_height=None,
    mass=_native.PAPER_MASS,
    leg_length=_native.PAPER_LEG_LENGTH,
    gravity=_native.PAPER_GRAVITY,
    method="exact",
    scan_points=_native.SCAN_POINTS,
    height_tolerance=_native.HEIGHT_TOLERANCE,
    derivative_step=_native.DERIVATIVE_STEP,
    **method_options,
) -> FixedPoints:
    """Every periodic gait (period-1 fixed point of the apex return map) at a touchdown angle
    ``touchdown_angle`` (rad) and leg stiffness ``stiffness`` (N/m), with its multiplier and
    an estimate of the multiplier's error, for every element of the broadcast arguments.

    Give exactly one of

    - ``energy`` (J, e.g. from :func:`apex_energy`): the fixed points of the reduced map
      ``P_E: y -> y'`` at that total energy (Seyfarth et al. 2002; Ghigliazza et al. 2003),
      for heights between touchdown ``l0 cos(touchdown_angle)`` and standstill ``E / (m g)``;
    - ``apex_speed`` (m/s) with ``max_height`` (m): the fixed points of ``y -> y'(y,
      apex_speed)`` at that apex speed, for heights from touchdown up to ``max_height``.

    A gait's multiplier is ``lambda = dP_E/dy`` at the gait's own energy (also at fixed
    speed, since energy decides its stability); it is self-stable when ``|lambda| < 1``.
    Gaits running backwards are not gaits. ``mass`` (kg), ``leg_length`` (the rest length l0,
    m), ``gravity`` (m/s^2), ``method`` and its options as in :func:`apex_map`; they broadcast
    too. Invalid values raise ``ValueError``, naming the element's index.

    {conventions}

    Parameters
    ----------
    {search}

    Returns
    -------
    FixedPoints
        One table row per gait (``cell`` says of which condition), ``count`` per condition.

    The conditions are spread over all cores with the GIL released; the numbers are bit for
    bit those of ``slipmap gaits`` for the same cell.

    Examples
    --------
    >>> E = slipmap.apex_energy(1.0, 5.0, mass=80.0)
    >>> g = slipmap.fixed_points(np.radians(90 - 68.0), 20000.0, energy=E, mass=80.0)
    >>> int(g.count), g.stable.tolist(), np.round(g.apex_height, 4).tolist()
    (2, [True, False], [0.9403, 1.3377])
    >>> np.round(g.multiplier, 4).tolist(), bool(g.multiplier_error[0] < 1e-8)
    ([-0.1613, 1.687], True)
    """
    if (energy is None) == (apex_speed is None):
        raise ValueError("give exactly one of energy (J) and apex_speed (m/s)")
    if (max_height is None) == (energy is None):
        raise ValueError("max_height goes with apex_speed (and only with it)")
    at_speed = apex_speed is not None
    shape, columns = as_float_arrays(
        touchdown_angle=touchdown_angle,
        stiffness=stiffness,
        level=apex_speed if at_speed else energy,
        max_height=max_height if at_speed else np.nan,
        mass=mass,
        leg_length=leg_length,
        gravity=gravity,
    )
    search = _search_args(scan_points, height_tolerance, derivative_step)
    name, options = method_args(method, method_options)
    arrays, first_error = _native.fixed_points(name, options, columns, at_speed, *search)
    raise_row_error(first_error, shape)
    return FixedPoints(shape, arrays)


class StabilityGrid:
    """The result of :func:`stability_grid`, over ``(stiffness, angle_of_attack_deg)``.

    Attributes
    ----------
    stiffness : float array (N/m), angle_of_attack_deg : float array (degrees)
        The axes.
    touchdown_angle : float array (rad)
        ``radians(90 - angle_of_attack_deg)``, from the vertical.
    energy : float
        The total energy of the grid (J).
    survived_strides : int array of the grid's shape
        Strides survived from the start apex at a fixed touchdown angle, at most
        ``survival_limit`` (Seyfarth's criterion).
    gaits : FixedPoints of the grid's shape
        Every gait of every cell.
    stable : bool array of the grid's shape
        The cell has a self-stable gait.
    stable_apex_height, stable_multiplier : float arrays of the grid's shape
        Of each cell's lowest self-stable gait; NaN where there is none.
    """

    __slots__ = (
        "stiffness", "angle_of_attack_deg", "touchdown_angle", "energy", "survived_strides",
        "gaits",
    )

    def __init__(self, stiffness, angle_of_attack_deg, energy, arrays: dict):
        shape = (len(stiffness), len(angle_of_attack_deg))
        self.stiffness = stiffness
        self.angle_of_attack_deg = angle_of_attack_deg
        self.touchdown_angle = arrays["touchdown_angle"]
        self.energy = energy
        self.survived_strides = arrays["survived_strides"].astype(np.int64).reshape(shape)
        self.gaits = FixedPoints(shape, arrays)

    @property
    def shape(self) -> tuple:
        return self.gaits.shape

    @property
    def stable(self) -> np.ndarray:
        return np.isfinite(self.stable_apex_height)

    @property
    def stable_apex_height(self) -> np.ndarray:
        return self.gaits.lowest_stable("apex_height")

    @property
    def stable_multiplier(self) -> np.ndarray:
        return self.gaits.lowest_stable("multiplier")

    def __repr__(self) -> str:
        return (f"StabilityGrid(shape={self.shape}, {int(self.stable.sum())} cells with a "
                f"self-stable gait)")


@_documented
def stability_grid(
    stiffness,
    angle_of_attack_deg,
    apex_height,
    apex_speed,
    *,
    mass=_native.PAPER_MASS,
    leg_length=_native.PAPER_LEG_LENGTH,
    gravity=_native.PAPER_GRAVITY,
    method="exact",
    survival_limit=_native.SURVIVAL_LIMIT,
    backwards_is_failure=True,
    scan_points=_native.SCAN_POINTS,
    height_tolerance=_native.HEIGHT_TOLERANCE,
    derivative_step=_native.DERIVATIVE_STEP,
    **method_options,
) -> StabilityGrid:
    """Self-stability over a grid of leg stiffness and angle of attack at fixed energy
    (Seyfarth, Geyer, Guenther & Blickhan, J. Biomech. 35, 2002), as ``slipmap gaits``
    computes it for one method.

    ``stiffness`` (N/m) and ``angle_of_attack_deg`` are the grid's axes (1-D). The angle of
    attack is Seyfarth's: **degrees from the horizontal**, ``alpha0 = 90 - theta_td``, where
    the touchdown angle ``theta_td`` is the package's angle from the vertical (the result
    gives both). The apex at ``apex_height`` (m) and ``apex_speed`` (m/s) fixes the energy
    ``E = m g y + m v**2 / 2`` and starts the survival count: the strides (at most
    ``survival_limit``) run at a fixed touchdown angle before the first failure (a fall, no
    next apex, the toe in the ground at apex, or with ``backwards_is_failure`` a next apex
    with ``v <= 0``). ``mass``, ``leg_length``, ``gravity`` (scalars), ``method`` and its
    options as in :func:`apex_map`.

    {conventions}

    Parameters
    ----------
    {search}

    Returns
    -------
    StabilityGrid
        Per cell every gait with its multiplier, the survival count and the lowest
        self-stable gait. The cells run in parallel with the GIL released.

    Examples
    --------
    >>> grid = slipmap.stability_grid([10e3, 20e3], [58.0, 68.0, 78.0], 1.0, 5.0, mass=80.0)
    >>> grid.stable.tolist(), grid.survived_strides.tolist()
    ([[True, False, False], [False, True, False]], [[24, 0, 0], [2, 24, 0]])
    """
    stiffness = as_vector("stiffness", stiffness)
    angles = as_vector("angle_of_attack_deg", angle_of_attack_deg)
    limit = as_count("survival_limit", survival_limit, 1)
    search = _search_args(scan_points, height_tolerance, derivative_step)
    name, options = method_args(method, method_options)
    arrays = _native.stability_grid(
        name, options, stiffness.tolist(), angles.tolist(), float(apex_height),
        float(apex_speed), float(mass), float(leg_length), float(gravity), *search, limit,
        bool(backwards_is_failure),
    )
    energy = float(apex_energy(apex_height, apex_speed, mass=mass, gravity=gravity))
    return StabilityGrid(stiffness, angles, energy, arrays)


class Viability:
    """The result of :func:`viability`: vibly's ``compute_QV`` over ``(state, action)``.

    Attributes
    ----------
    states : float array
        The normalised apex heights ``s = m g y / E``.
    touchdown_angle : float array (rad)
        The actions.
    energy : float (J)
    failed : bool array (states, actions)
        The step fails (vibly's ``Q_F``).
    failure : str array (states, actions)
        Why: ``"falls"``, ``"descending_liftoff"``, ``"no_stance"``, ``"no_solution"``,
        ``"backwards"``, ``"toe_in_ground"``; ``""`` where the step does not fail.
    next_state : float array (states, actions)
        The next normalised height ``s'`` (vibly's ``xp2s`` of the next apex); NaN for a
        failure.
    next_bin : int array (states, actions)
        ``np.digitize(s', states)`` (the number of grid states ``<= s'``); -1 for a failure,
        where vibly's ``Q_map`` holds 0.
    viable : bool array (states, actions)
        The pair is viable (vibly's ``Q_V``).
    viable_states : bool array (states,)
        The viability kernel on the grid (``S_V``).
    measure : float array (states,)
        The fraction of each state's actions that are viable (``S_M``).
    """

    __slots__ = ("states", "touchdown_angle", "energy", "failed", "failure", "next_state",
                 "next_bin", "viable", "viable_states", "measure")

    def __init__(self, states, actions, energy, arrays: dict):
        shape = (len(states), len(actions))
        self.states = states
        self.touchdown_angle = actions
        self.energy = energy
        codes = arrays["failure"].reshape(shape)
        self.failed = codes != 0
        self.failure = np.asarray(FAILURES)[codes]
        self.next_state = arrays["next_state"].reshape(shape)
        self.next_bin = arrays["next_bin"].reshape(shape)
        self.viable = arrays["viable"].reshape(shape)
        self.viable_states = arrays["viable_states"]
        self.measure = arrays["measure"]

    def __repr__(self) -> str:
        return (f"Viability({len(self.states)} states x {len(self.touchdown_angle)} actions, "
                f"{int(self.viable_states.sum())} viable states)")


@documented
def viability(
    states,
    touchdown_angle,
    energy,
    stiffness,
    *,
    mass=_native.PAPER_MASS,
    leg_length=_native.PAPER_LEG_LENGTH,
    gravity=_native.PAPER_GRAVITY,
    method="exact",
    backwards_is_failure=True,
    **method_options,
) -> Viability:
    """The viability kernel and measure on a state-action grid at the total energy ``energy``
    (J), after Heim & Sproewitz, "Beyond basins of attraction", IEEE T-RO 35 (2019): vibly's
    ``compute_QV``, cell by cell.

    ``states`` are normalised apex heights ``s = m g y / E`` in ``(0, 1]``, increasing (the
    apex speed follows from the energy); the actions are the touchdown angles
    ``touchdown_angle`` (rad, 1-D; vibly's ``angle_of_attack`` is the same angle). Every pair
    is stepped once through ``method``: it fails (a fall, no next apex, the toe in the ground
    at apex, or with ``backwards_is_failure`` a next apex with ``v <= 0``, as vibly) or lands
    at ``s'``. A pair is viable while its step does not fail, lands on the grid and both grid
    states bounding its bin are viable; pairs are pruned until the viable states stop changing.
    ``stiffness`` (N/m), ``mass``, ``leg_length``, ``gravity`` (scalars), ``method`` and its
    options as in :func:`apex_map`; :func:`apex_energy` gives the energy of an apex.

    {conventions}

    Returns
    -------
    Viability
        ``failed``, ``failure``, ``next_state``, ``next_bin``, ``viable`` per pair;
        ``viable_states`` and ``measure`` per state. The states run in parallel with the GIL
        released; the numbers are bit for bit those of ``slipmap viability``.

    Examples
    --------
    >>> E = slipmap.apex_energy(0.85, 5.5, mass=80.0)
    >>> v = slipmap.viability(np.linspace(0.1, 0.995, 30), np.radians(np.linspace(-10, 70, 33)),
    ...                       E, 8200.0, mass=80.0)
    >>> int(v.viable_states.sum()), round(float(v.measure.max()), 3)
    (28, 0.273)
    """
    states = as_vector("states", states)
    actions = as_vector("touchdown_angle", touchdown_angle)
    name, options = method_args(method, method_options)
    arrays = _native.viability(
        name, options, states.tolist(), actions.tolist(), float(energy), float(stiffness),
        float(mass), float(leg_length), float(gravity), bool(backwards_is_failure),
    )
    return Viability(states, actions, float(energy), arrays)
