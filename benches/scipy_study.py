"""The default study's exact part in SciPy: the reference that `slipmap reproduce` is timed
against.

Same grid as `slipmap reproduce` (SPEC §4: y_a 1.1-1.5 m in 5, ẋ_a 0-8 m/s in 17, k 125-1000
N/m in 15, θ_rel −0.4-0.4 rad in 20; m = l0 = 1, g = 9.81), same dimensionless stance
dynamics and events (liftoff r = l0 rising, bottom r·ṙ = 0, ground y = 0), same integrator
family and tolerance (DOP853, rtol = atol = 1e-12) and the same neutral search (a scan from
θ = 0 in steps of 0.02 rad, then Brent's method to 1e-13 rad). What it leaves out is cheap in
slipmap: the five closed-form maps (about 5 % of its run time), statistics and figures.

    bash benches/scipy_setup.sh
    target/scipy-bench-venv/bin/python benches/scipy_study.py [--processes 2]

prints the wall and CPU time and the number of valid conditions (compare with
`slipmap reproduce`'s first line).
"""

import argparse
import math
import multiprocessing
import os
import time

import numpy as np
from scipy.integrate import solve_ivp
from scipy.optimize import brentq

G, L0, M = 9.81, 1.0, 1.0
HEIGHTS = np.linspace(1.1, 1.5, 5)
SPEEDS = np.linspace(0.0, 8.0, 17)
STIFFNESSES = np.linspace(125.0, 1000.0, 15)
RELATIVE = np.linspace(-0.4, 0.4, 20)
TOL = 1e-12
SCAN_STEP, SCAN_MARGIN, ANGLE_TOL = 0.02, 0.02, 1e-13


def stance(kappa, height, speed, angle):
    """Liftoff state (dimensionless x, y, ẋ, ẏ), bottom radius, or None (no stance / falls)."""
    # Flight from the apex to touchdown at y = l0 cos θ (units of l0 and sqrt(g l0)).
    y_td = math.cos(angle)
    drop = height - y_td
    if drop < 0.0:
        return None
    vy = -math.sqrt(2.0 * drop)
    vx = speed / math.sqrt(G * L0)
    z0 = [-math.sin(angle), y_td, vx, vy]
    r0 = math.hypot(z0[0], z0[1])
    if z0[0] * z0[2] + z0[1] * z0[3] >= 0.0:
        return None  # the leg does not compress

    def rhs(_t, z):
        r = math.sqrt(z[0] * z[0] + z[1] * z[1])
        s = kappa * (1.0 / r - 1.0)
        return [z[2], z[3], s * z[0], s * z[1] - 1.0]

    def liftoff(_t, z):
        return math.sqrt(z[0] * z[0] + z[1] * z[1]) - r0

    liftoff.terminal, liftoff.direction = True, 1.0

    def bottom(_t, z):
        return z[0] * z[2] + z[1] * z[3]

    bottom.direction = 1.0

    def ground(_t, z):
        return z[1]

    ground.terminal, ground.direction = True, -1.0
    t_max = 20.0 + 20.0 * 2.0 * math.pi / math.sqrt(kappa)
    sol = solve_ivp(rhs, (0.0, t_max), z0, method="DOP853", rtol=TOL, atol=TOL,
                    events=(liftoff, bottom, ground))
    if len(sol.t_events[0]) == 0:
        return None
    z = sol.y_events[0][0]
    r_min = min((math.hypot(b[0], b[1]) for b in sol.y_events[1]), default=r0)
    return z, r_min


def defect(kappa, height, speed, angle):
    s = stance(kappa, height, speed, angle)
    if s is None:
        return None
    z = s[0]
    return -math.atan2(z[0], z[1]) + angle


def neutral(kappa, height, speed):
    if speed == 0.0:
        return 0.0
    first = 0.0 if height >= L0 else math.acos(height / L0) + 1e-9
    last = math.pi / 2 - SCAN_MARGIN
    previous, k = None, 0
    while True:
        a = first + SCAN_STEP * k
        if a > last:
            return None
        k += 1
        f = defect(kappa, height, speed, a)
        if f is None:
            previous = None
            continue
        if previous is not None and previous[1] < 0.0 < f:
            return brentq(lambda x: defect(kappa, height, speed, x), previous[0], a,
                          xtol=ANGLE_TOL, maxiter=200)
        previous = (a, f)


def triple(args):
    """The neutral search and the true steps of one (y_a, ẋ_a, k); the number of valid ones."""
    height, speed, k = args
    kappa = k * L0 / (M * G)
    n = neutral(kappa, height, speed)
    if n is None:
        return 0
    valid = 0
    for rel in RELATIVE:
        angle = n + rel
        if abs(angle) >= math.pi / 2:
            continue
        s = stance(kappa, height, speed, angle)
        if s is None:
            continue
        z, r_min = s
        if z[3] <= 0.0:
            continue  # descending liftoff
        next_height = z[1] + 0.5 * z[3] ** 2
        if next_height >= 1.0 and 1.0 - r_min <= 0.25:
            valid += 1
    return valid


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--processes", type=int, default=os.cpu_count())
    args = parser.parse_args()
    tasks = [(h, v, k) for h in HEIGHTS for v in SPEEDS for k in STIFFNESSES]
    wall, cpu = time.perf_counter(), time.process_time()
    pool = multiprocessing.Pool(args.processes)
    valid = sum(pool.map(triple, tasks, chunksize=4))
    pool.close()
    pool.join()  # the workers' CPU time counts once they are reaped
    wall = time.perf_counter() - wall
    children = os.times()
    cpu = time.process_time() - cpu + children.children_user + children.children_system
    n = len(tasks) * len(RELATIVE)
    print(f"{valid} of {n} conditions valid")
    print(f"scipy study: {wall:.2f} s wall, {cpu:.2f} s CPU, {args.processes} processes")


if __name__ == "__main__":
    main()
