"""An independent exact SLIP step with SciPy's ``solve_ivp``: the stance in Cartesian
coordinates about the toe (not slipmap's polar DOP853), closed-form flight. The tests check
slipmap's conventions against it and the benchmark times it."""

import math

from scipy.integrate import solve_ivp


def apex_step(apex_height, apex_speed, touchdown_angle, stiffness, mass=1.0, leg_length=1.0,
              gravity=9.81, rtol=1e-12, atol=1e-12):
    """Apex -> next apex. Returns ``(outcome, next_apex_x, next_apex_height, next_apex_speed)``
    with outcome ``'ok'``, ``'descending_liftoff'`` or ``'falls'`` (NaN fields unless ok)."""
    g, l0 = gravity, leg_length
    # Flight to touchdown: the toe reaches the ground at y = l0 cos(theta).
    fall_time = math.sqrt(2.0 * (apex_height - l0 * math.cos(touchdown_angle)) / g)
    toe_x = apex_speed * fall_time + l0 * math.sin(touchdown_angle)
    # The body relative to the toe, toe ahead for a positive angle.
    start = [-l0 * math.sin(touchdown_angle), l0 * math.cos(touchdown_angle),
             apex_speed, -g * fall_time]
    w = stiffness / mass

    def dynamics(_t, s):
        x, y, vx, vy = s
        r = math.hypot(x, y)
        a = w * (l0 - r) / r
        return [vx, vy, a * x, a * y - g]

    def liftoff(_t, s):
        return math.hypot(s[0], s[1]) - l0
    liftoff.terminal, liftoff.direction = True, 1.0

    def ground(_t, s):
        return s[1]
    ground.terminal, ground.direction = True, -1.0

    nan = float("nan")
    horizon = 50.0 * math.pi / math.sqrt(w)
    sol = solve_ivp(dynamics, (0.0, horizon), start, method="DOP853", events=(liftoff, ground),
                    rtol=rtol, atol=atol)
    if sol.status != 1 or len(sol.t_events[0]) == 0:
        return "falls", nan, nan, nan
    x, y, vx, vy = sol.y_events[0][0]
    if vy <= 0.0:
        return "descending_liftoff", nan, nan, nan
    rise = vy / g
    return "ok", toe_x + x + vx * rise, y + vy * vy / (2.0 * g), vx
