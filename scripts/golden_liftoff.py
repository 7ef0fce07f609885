#!/usr/bin/env python3
"""Golden liftoff states of the exact SLIP stance, independent of slipmap's integrator.

Integrates the stance in polar coordinates about the toe (SPEC §2),

    r'' = r θ'² + (k/m)(l0 − r) − g cos θ,    θ'' = (g sin θ − 2 r' θ') / r,

with mpmath's Taylor-series ODE solver (`mpmath.odefun`) at 40 significant digits, and
finds liftoff, the first return to r = l0, with `mpmath.findroot`. The inputs are the exact
binary values of the f64 literals in tests/golden.rs. Prints one Rust row per case.

Run: python3 scripts/golden_liftoff.py   (needs mpmath from PyPI: pip install mpmath)
"""
import mpmath as mp

mp.mp.dps = 40

# (mass, leg_length, stiffness, gravity, angle, length_rate, angle_rate) at touchdown, r = l0.
CASES = [
    (1.0, 1.0, 500.0, 9.81, 0.25, -1.5, -3.0),
    (1.0, 1.0, 2000.0, 9.81, 0.1, -2.0, -4.0),
    (1.0, 1.0, 100.0, 9.81, 0.3, -1.0, -2.5),
    (2.0, 0.9, 800.0, 9.81, 0.2, -1.2, -3.5),
]


def liftoff(m, l0, k, g, angle, length_rate, angle_rate):
    m, l0, k, g = (mp.mpf(v) for v in (m, l0, k, g))

    def f(t, y):
        r, th, rd, thd = y
        return [rd, thd, r * thd**2 + k / m * (l0 - r) - g * mp.cos(th),
                (g * mp.sin(th) - 2 * rd * thd) / r]

    y = mp.odefun(f, 0, [l0, mp.mpf(angle), mp.mpf(length_rate), mp.mpf(angle_rate)])
    # Scan in steps of a tenth of the spring's half period until the leg is back above l0.
    dt = mp.pi * mp.sqrt(m / k) / 10
    t = dt
    while y(t)[0] < l0:
        t += dt
    t_lo = mp.findroot(lambda s: y(s)[0] - l0, (t - dt, t), solver="anderson")
    r, th, rd, thd = y(t_lo)
    return t_lo, th, rd, thd


for case in CASES:
    t, th, rd, thd = liftoff(*case)
    inputs = ", ".join(repr(v) for v in case)
    print(f"    ([{inputs}], [{mp.nstr(t, 20)}, {mp.nstr(th, 20)}, {mp.nstr(rd, 20)}, {mp.nstr(thd, 20)}]),")
