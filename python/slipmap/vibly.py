"""A drop-in for vibly's SLIP ``p_map`` (``models/slip.py``): change the import and keep the
rest of a vibly script::

    from slipmap.vibly import p_map   # instead of: from models.slip import p_map

The state is vibly's seven numbers ``[x, y, xdot, ydot, foot_x, foot_y, ground]`` and the
parameters its dict: ``mass`` (kg), ``stiffness`` (N/m), ``resting_length`` (the spring's rest
length, m; the older name ``spring_resting_length`` is accepted), ``actuator_resting_length``
(m, default 0), ``gravity`` (m/s^2) and ``angle_of_attack`` (rad). The SLIP's rest leg length
is ``resting_length + actuator_resting_length``. vibly's angle of attack is measured from the
vertical with the foot ahead of the body when positive, which is slipmap's touchdown angle.

Differences from vibly, all deliberate:

- The step is slipmap's exact map (closed-form flight, DOP853 stance to 1e-12), not
  ``solve_ivp`` with ``max_step`` limits: about a thousand times faster and more accurate.
- The state must be in flight with the foot where vibly's ``reset_leg`` puts it for
  ``angle_of_attack``; anything else raises ``ValueError``. A state with ``ydot != 0`` is
  mapped through its apex (flight is ballistic, so this is the same step).
- Heights are measured from ``ground`` (``x[6]``); vibly's fall test uses ``y = 0`` whatever
  the ground.
- Failure is reported as vibly does (``failed`` is true when the body falls, lifts off
  moving down, never compresses the leg, or the next apex runs backwards, ``xdot <= 0``),
  but ``x_next`` of a failed step is the input state, not the state at the failure event.
  vibly stops a stance that starts to run backwards (its reversal event); slipmap completes
  the stance, and a next apex with ``xdot <= 0`` is failed as in vibly's ``check_failure``.
- Invalid values (NaN, a negative stiffness ...) raise ``ValueError`` instead of failing.
- ``x`` may be one state ``(7,)`` or many, ``(7, N)``, with one parameter dict.
"""

from __future__ import annotations

from typing import Mapping, Tuple, Union

import numpy as np

from ._core import Outcome
from ._maps import apex_map

__all__ = ["p_map", "leg_length"]

#: How far (relative to the leg length) the foot may be from ``reset_leg``'s position.
FOOT_TOLERANCE = 1e-9


def leg_length(p: Mapping[str, float]) -> float:
    """The SLIP's rest leg length of a vibly parameter dict: spring plus actuator (m)."""
    if "resting_length" in p:
        spring = p["resting_length"]
    elif "spring_resting_length" in p:
        spring = p["spring_resting_length"]
    else:
        raise ValueError("p needs 'resting_length' (the spring's rest length, m)")
    return float(spring) + float(p.get("actuator_resting_length", 0.0))


def p_map(x, p: Mapping[str, float], *, method: str = "exact", **method_options) -> Tuple[np.ndarray, Union[bool, np.ndarray]]:
    """One step from an apex to the next, vibly-style: returns ``(x_next, failed)``.

    ``x`` is vibly's state ``[x, y, xdot, ydot, foot_x, foot_y, ground]`` (SI units), shape
    ``(7,)`` or ``(7, N)``; ``p`` vibly's parameter dict (see the module's documentation for
    the keys and for how this differs from vibly). ``x_next`` has the shape of ``x``;
    ``failed`` is a bool, or a bool array of shape ``(N,)``. Angles from the vertical, positive
    with the foot ahead of the body; ``method`` and its options as in
    :func:`slipmap.apex_map`.
    """
    if not isinstance(p, Mapping):
        raise TypeError("p must be a dict of parameters (one dict for every state)")
    state = np.array(x, dtype=np.float64)
    if state.ndim not in (1, 2) or state.shape[0] != 7:
        raise ValueError(f"x must have shape (7,) or (7, N), not {state.shape}")
    single = state.ndim == 1
    s = state.reshape(7, -1)
    l0 = leg_length(p)
    g = float(p["gravity"])
    aoa = float(p["angle_of_attack"])
    x0, y, vx, vy, foot_x, foot_y, ground = s
    # vibly's own feasibility test: the body or the foot below zero fails at once.
    feasible = ~((foot_y < 0) | (y < 0))
    dx, dy = np.sin(aoa) * l0, np.cos(aoa) * l0
    misplaced = feasible & ~(
        (np.abs(foot_x - (x0 + dx)) <= FOOT_TOLERANCE * l0)
        & (np.abs(foot_y - (y - dy)) <= FOOT_TOLERANCE * l0)
    )
    if misplaced.any():
        i = int(np.argmax(misplaced))
        raise ValueError(
            f"the foot of state {i} is at ({foot_x[i]}, {foot_y[i]}), not where vibly's "
            f"reset_leg puts it for angle_of_attack = {aoa} ({x0[i] + dx}, {y[i] - dy})"
        )
    # Through the apex of the flight: ydot/g later (or earlier, when descending).
    apex_x = x0 + vx * vy / g
    apex_height = y + vy * vy / (2.0 * g) - ground
    x_next = s.copy()
    failed = ~feasible
    rows = np.flatnonzero(feasible)
    if rows.size:
        step = apex_map(
            apex_height[rows], vx[rows], aoa, float(p["stiffness"]), mass=float(p["mass"]),
            leg_length=l0, gravity=g, method=method, **method_options,
        )
        ok = (step.outcome == Outcome.OK) & (step.next_apex_speed > 0)
        done = rows[ok]
        height = step.next_apex_height[ok] + ground[done]
        x_next[0, done] = apex_x[done] + step.next_apex_x[ok]
        x_next[1, done] = height
        x_next[2, done] = step.next_apex_speed[ok]
        x_next[3, done] = 0.0
        x_next[4, done] = x_next[0, done] + dx
        x_next[5, done] = height - dy
        # vibly's check_failure: on the ground, or not running forward.
        failed[rows] = ~ok
        failed[done] |= (height <= 0) | np.isclose(height, 0.0)
    if single:
        return x_next[:, 0], bool(failed[0])
    return x_next, failed
