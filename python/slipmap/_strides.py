"""Strides in a row and the predicted path of one stance."""

from __future__ import annotations

import enum
from typing import Optional

import numpy as np

from . import _native
from ._core import Outcome, as_count, documented, loss_args, method_args


class Phase(enum.IntEnum):
    """The phase of a trajectory sample."""

    FLIGHT = 0
    STANCE = 1

    def __str__(self) -> str:
        return self.name.lower()


class Trajectory:
    """A sampled trajectory in world coordinates (the first apex at ``x = 0``): arrays
    ``stride`` (index), ``phase`` (:class:`Phase` codes), ``t`` (s), body ``x``, ``y`` (m),
    ``vx``, ``vy`` (m/s) and ``toe_x`` (m, NaN in flight)."""

    __slots__ = ("stride", "phase", "t", "x", "y", "vx", "vy", "toe_x")

    def __init__(self, arrays: dict):
        for name in self.__slots__:
            setattr(self, name, arrays["trajectory_" + name])

    def __len__(self) -> int:
        return len(self.t)

    def __repr__(self) -> str:
        return f"Trajectory({len(self)} samples, t = 0 .. {self.t[-1] if len(self) else 0:.4g} s)"


class Simulation:
    """The result of :func:`simulate`.

    Attributes
    ----------
    t, x, apex_height, apex_speed : float arrays (s, m, m, m/s)
        The apexes reached, in world coordinates: the start of every stride and, when
        ``final_apex`` is true, the apex after the last one.
    touchdown_angle, stiffness, energy_input, outcome : arrays, one element per stride taken
        Its controls (rad, N/m, J) and its :class:`Outcome` code.
    ended_with : Outcome
        The outcome of the last stride: ``OK`` when every stride reached its next apex;
        otherwise the run ended at the first stride that did not (``FALLS`` also for a stride
        whose apex is below its touchdown height; ``REVERSES`` with ``final_apex`` true and a
        negative last ``apex_speed`` when the body bounced backwards).
    trajectory : Trajectory or None
        The sampled flight and stance, when asked for.
    """

    __slots__ = (
        "t", "x", "apex_height", "apex_speed", "touchdown_angle", "stiffness", "energy_input",
        "outcome", "final_apex", "ended_with", "trajectory",
    )

    def __init__(self, arrays: dict, trajectory: bool):
        for name in self.__slots__[:9]:
            setattr(self, name, arrays[name])
        self.ended_with = Outcome(int(self.outcome[-1])) if len(self.outcome) else Outcome.OK
        self.trajectory = Trajectory(arrays) if trajectory else None

    def __repr__(self) -> str:
        return f"Simulation({len(self.outcome)} strides, ended_with={self.ended_with!s})"


def _per_stride(name: str, values, strides: int) -> list:
    values = np.atleast_1d(np.asarray(values, dtype=np.float64))
    if values.ndim != 1:
        raise ValueError(f"{name} must be a number or a 1-D sequence (one value per stride)")
    if len(values) == 1:
        return [float(values[0])] * strides
    if len(values) < strides:
        raise ValueError(f"{name} lists {len(values)} values but {strides} strides were asked for")
    return values[:strides].tolist()


@documented
def simulate(
    apex_height,
    apex_speed,
    touchdown_angle,
    stiffness,
    *,
    strides: Optional[int] = None,
    mass=_native.PAPER_MASS,
    leg_length=_native.PAPER_LEG_LENGTH,
    gravity=_native.PAPER_GRAVITY,
    damping=None,
    damping_ratio=None,
    energy_input=0.0,
    liftoff="rest-length",
    method="exact",
    trajectory: bool = False,
    sample_dt: float = 0.005,
    **method_options,
) -> Simulation:
    """Strides of the apex return map from one apex (``apex_height`` m, ``apex_speed`` m/s),
    stopping at the first stride whose outcome is not ``OK``.

    ``touchdown_angle`` (rad), ``stiffness`` (N/m) and ``energy_input`` (J) are one value for
    every stride or a sequence with one value per stride (then ``strides`` defaults to the
    longest; with single values ``strides`` is required), as ``slipmap simulate`` takes them.
    With ``trajectory=True`` the body is also sampled every ``sample_dt`` seconds in flight
    and along the map's predicted stance path (maps without a path contribute only flight). ``mass`` (kg), ``leg_length`` (m), ``gravity`` (m/s^2),
    ``method`` and its options as in :func:`apex_map`; invalid values raise ``ValueError``.

    {conventions}

    {losses}

    A damped leg loses energy every stride; an ``energy_input`` per stride can give it back.

    Examples
    --------
    >>> sim = slipmap.simulate(1.2, 3.0, 0.2, 500.0, strides=5)
    >>> sim.ended_with, len(sim.apex_height)
    (Outcome.OK, 6)
    """
    listed = max(np.size(touchdown_angle), np.size(stiffness), np.size(energy_input))
    if strides is None:
        if listed <= 1:
            raise ValueError(
                "strides is required when a single angle, stiffness and energy input are given"
            )
        strides = listed
    strides = as_count("strides", strides, 1)
    angles = _per_stride("touchdown_angle", touchdown_angle, strides)
    stiffnesses = _per_stride("stiffness", stiffness, strides)
    energy_inputs = _per_stride("energy_input", energy_input, strides)
    # The body's energy input is the first stride's; each stride then uses its own.
    losses = loss_args(damping, damping_ratio, energy_inputs[0], liftoff)
    name, options = method_args(method, method_options)
    arrays = _native.simulate(
        name, options, float(apex_height), float(apex_speed), angles, stiffnesses, energy_inputs,
        float(mass), float(leg_length), float(gravity), losses,
        float(sample_dt) if trajectory else None,
    )
    return Simulation(arrays, trajectory)


class StancePath:
    """The stance after one apex, as predicted by a stance map.

    Attributes
    ----------
    outcome : Outcome
    fall_time : float, s
        From the apex to touchdown.
    toe_x : float, m
        The toe's position, the apex at ``x = 0``.
    t : float array, s
        Time since touchdown of each sample.
    leg_length, leg_angle, leg_length_rate, leg_angle_rate : float arrays (m, rad, m/s, rad/s)
        The polar state about the toe (angle from the vertical, positive with the toe ahead).
    x, y, vx, vy : float arrays (m, m/s)
        The same states in Cartesian coordinates, the body relative to the toe.
    """

    __slots__ = (
        "outcome", "fall_time", "toe_x", "t", "leg_length", "leg_angle", "leg_length_rate",
        "leg_angle_rate", "x", "y", "vx", "vy",
    )

    def __init__(self, arrays: dict):
        for name in self.__slots__:
            setattr(self, name, arrays[name])
        self.outcome = Outcome(self.outcome)

    def __len__(self) -> int:
        return len(self.t)

    def __repr__(self) -> str:
        return f"StancePath(outcome={self.outcome!s}, {len(self)} samples)"


@documented
def stance_path(
    apex_height,
    apex_speed,
    touchdown_angle,
    stiffness,
    *,
    samples: int = 100,
    mass=_native.PAPER_MASS,
    leg_length=_native.PAPER_LEG_LENGTH,
    gravity=_native.PAPER_GRAVITY,
    damping=None,
    damping_ratio=None,
    energy_input=0.0,
    liftoff="rest-length",
    method="exact",
    **method_options,
) -> Optional[StancePath]:
    """The stance trajectory that follows an apex (``apex_height`` m, ``apex_speed`` m/s) with
    the leg at ``touchdown_angle`` (rad) and stiffness ``stiffness`` (N/m): about ``samples``
    states from touchdown to liftoff, as predicted by ``method``.

    The path is empty when the stance does not lift off (``NO_STANCE``, ``FALLS`` ...);
    ``None`` is returned for a map that predicts only the liftoff state (every built-in map
    predicts a path). Other arguments as in
    :func:`apex_map`; invalid values raise ``ValueError``.

    {conventions}

    {losses}

    With ``liftoff="zero-force"`` and damping the path ends before the leg is back at its
    rest length.

    Examples
    --------
    >>> p = slipmap.stance_path(1.2, 3.0, 0.25, 500.0, samples=50)
    >>> p.outcome, bool(abs(p.leg_length[0] - 1.0) < 1e-12)
    (Outcome.OK, True)
    """
    samples = as_count("samples", samples, 2)
    name, options = method_args(method, method_options)
    arrays = _native.stance_path(
        name, options, float(apex_height), float(apex_speed), float(touchdown_angle),
        float(stiffness), float(mass), float(leg_length), float(gravity),
        loss_args(damping, damping_ratio, energy_input, liftoff), samples,
    )
    return StancePath(arrays) if arrays["path"] else None
