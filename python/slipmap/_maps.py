"""The apex return map and the neutral touchdown angle over arrays of conditions."""

from __future__ import annotations

from typing import Any

import numpy as np

from . import _native
from ._core import (
    Outcome,
    documented,
    as_float_arrays,
    loss_columns,
    method_args,
    outcome_names,
    raise_row_error,
    scalar_or_array,
)

#: The result fields of :func:`apex_map`, in the order of the command line's ``map`` columns.
FIELDS = tuple(_native.FIELDS)

class ApexMapResult:
    """The result of :func:`apex_map`: one array per field, all of the broadcast shape of the
    arguments (NumPy scalars when every argument is a scalar).

    Attributes
    ----------
    outcome : uint8 array of :class:`Outcome` codes (an ``Outcome`` for scalar arguments).
        Only ``Outcome.OK`` steps have a next apex; ``names()`` gives the outcome names.
    next_apex_x : float array, m
        Horizontal distance from this apex to the next.
    next_apex_height, next_apex_speed : float arrays, m and m/s
        The next apex; its speed is negative when the body bounced backwards.
    liftoff_vx, liftoff_vy : float arrays, m/s
        Body velocity at liftoff (also for ``DESCENDING_LIFTOFF``).
    liftoff_angle : float array, rad
        Leg angle at liftoff (from the vertical, positive with the toe ahead).
    stance_time : float array, s
    max_compression : float array
        ``(l0 - r_min) / l0``.

    Every float is NaN where the outcome leaves it undefined (no liftoff, no next apex, or a
    map that does not predict it).
    """

    __slots__ = ("outcome",) + FIELDS + ("shape",)

    def __init__(self, shape, codes, values):
        self.shape = tuple(shape)
        self.outcome = scalar_or_array(codes, shape)
        if self.shape == ():
            self.outcome = Outcome(int(self.outcome))
        for j, name in enumerate(FIELDS):
            setattr(self, name, scalar_or_array(values[:, j], shape))

    def names(self) -> Any:
        """The outcome names (``'ok'``, ``'falls'`` ...), an array of strings."""
        return outcome_names(self.outcome)

    def as_dict(self) -> dict:
        """The fields as a dict of arrays (``outcome`` as names), e.g. for ``pandas.DataFrame``."""
        out = {"outcome": self.names()}
        out.update((name, getattr(self, name)) for name in FIELDS)
        return out

    def __repr__(self) -> str:
        if self.shape == ():
            fields = ", ".join(f"{n}={float(getattr(self, n))!r}" for n in FIELDS)
            return f"ApexMapResult(outcome={self.outcome!s}, {fields})"
        names, counts = np.unique(self.names(), return_counts=True)
        tally = ", ".join(f"{n}: {c}" for n, c in zip(names, counts))
        return f"ApexMapResult(shape={self.shape}, outcomes {{{tally}}})"


@documented
def apex_map(
    apex_height,
    apex_speed,
    touchdown_angle,
    stiffness,
    *,
    mass=_native.PAPER_MASS,
    leg_length=_native.PAPER_LEG_LENGTH,
    gravity=_native.PAPER_GRAVITY,
    damping=None,
    damping_ratio=None,
    energy_input=0.0,
    liftoff="rest-length",
    method="exact",
    invalid="raise",
    **method_options,
) -> ApexMapResult:
    """One step of the SLIP's apex return map for every element of the (broadcast) arguments.

    From an apex at height ``apex_height`` (m) moving at ``apex_speed`` (m/s, >= 0), the body
    falls to touchdown with the leg at ``touchdown_angle`` (rad), runs the stance on a leg of
    stiffness ``stiffness`` (N/m) through the stance map ``method``, and rises to the next apex.
    Arguments are scalars or arrays that broadcast together (NumPy rules); any real dtype is
    converted to float64. ``mass`` (kg), ``leg_length`` (the rest length l0, m) and ``gravity``
    (m/s^2) broadcast too, and so do ``damping``, ``damping_ratio`` and ``energy_input`` (one
    value per element, as the loss columns of a ``slipmap map`` input file; ``liftoff`` is one
    rule for all).

    {conventions}

    {losses}

    With ``invalid="mark"`` such a refusal, as any broken rule, is an ``Outcome.INVALID_INPUT``
    element with its message, as in ``slipmap map``'s output.

    Parameters
    ----------
    method : str
        The stance map: ``"exact"`` (DOP853 ground truth), ``"geyer"``,
        ``"gravity-corrected"``, ``"schwind"``, ``"gravity-averaged"`` or ``"damped"`` (the
        damped, actuated stance); see
        :func:`slipmap.methods` for references and options.
    invalid : ``"raise"`` or ``"mark"``
        What to do with a condition that breaks a rule (a negative stiffness, an apex below
        the touchdown height ``l0 cos(touchdown_angle)`` ...): raise ``ValueError`` with the
        library's message and the element's index (default), or mark it
        ``Outcome.INVALID_INPUT`` (``Outcome.ERROR`` for a numerical failure) with NaN fields.
    **method_options
        The method's options, e.g. ``tolerance=1e-10`` (exact), ``iterations=5,
        mean_point="turning-point"`` (schwind).

    Returns
    -------
    ApexMapResult
        ``outcome`` and the eight result fields, NaN where undefined. Physical outcomes
        (``FALLS``, ``DESCENDING_LIFTOFF``, ``NO_STANCE``, ``NO_SOLUTION``) are data, not
        errors.

    The computation releases the GIL and splits the elements over all cores; the results are
    bit for bit those of ``slipmap map`` on the same rows.

    Examples
    --------
    >>> r = slipmap.apex_map(1.2, 3.0, 0.25, 500.0)
    >>> r.outcome, round(float(r.next_apex_height), 4)
    (Outcome.OK, 1.2882)
    >>> r = slipmap.apex_map(1.2, 3.0, np.linspace(0.0, 0.3, 4), [[300.0], [500.0]])
    >>> r.shape, r.names().tolist()
    ((2, 4), [['descending_liftoff', 'ok', 'ok', 'ok'], ['ok', 'ok', 'ok', 'ok']])
    """
    if invalid not in ("raise", "mark"):
        raise ValueError(f"invalid = {invalid!r}: must be 'raise' or 'mark'")
    loss_values, losses = loss_columns(damping, damping_ratio, energy_input, liftoff)
    shape, columns = as_float_arrays(
        apex_height=apex_height,
        apex_speed=apex_speed,
        touchdown_angle=touchdown_angle,
        stiffness=stiffness,
        mass=mass,
        leg_length=leg_length,
        gravity=gravity,
        **loss_values,
    )
    name, options = method_args(method, method_options)
    codes, values, first_error = _native.apex_map(name, options, columns, losses)
    if invalid == "raise":
        raise_row_error(first_error, shape)
    return ApexMapResult(shape, codes, values)


@documented
def neutral_angle(
    apex_height,
    apex_speed,
    stiffness,
    *,
    mass=_native.PAPER_MASS,
    leg_length=_native.PAPER_LEG_LENGTH,
    gravity=_native.PAPER_GRAVITY,
    damping=None,
    damping_ratio=None,
    energy_input=0.0,
    liftoff="rest-length",
    method="exact",
    **method_options,
):
    """The neutral touchdown angle (rad): the angle whose stance is symmetric,
    ``liftoff_angle == -touchdown_angle``, for every element of the broadcast arguments.

    The search scans outward from the vertical (toe ahead) until the symmetry defect changes
    sign, then polishes the root with Brent's method (to about 1e-13 rad with the exact map).
    With an approximate ``method`` it is the angle at which *that* map predicts a symmetric
    stance. NaN where no neutral angle exists in ``[0, pi/2)``; 0 for ``apex_speed == 0``.
    Units, options and the leg's losses (which broadcast) as in :func:`apex_map`; invalid
    values raise ``ValueError``. With damping the symmetric stance is that of the damped leg.

    {conventions}

    Examples
    --------
    >>> round(float(slipmap.neutral_angle(1.2, 4.0, 500.0)), 6)
    0.261658
    """
    loss_values, losses = loss_columns(damping, damping_ratio, energy_input, liftoff)
    shape, columns = as_float_arrays(
        apex_height=apex_height,
        apex_speed=apex_speed,
        stiffness=stiffness,
        mass=mass,
        leg_length=leg_length,
        gravity=gravity,
        **loss_values,
    )
    name, options = method_args(method, method_options)
    angles, first_error = _native.neutral_angle(name, options, columns, losses)
    raise_row_error(first_error, shape)
    return scalar_or_array(angles, shape)
