"""Throughput of slipmap.apex_map against the same rows through the command line (`slipmap
map`) and against a SciPy solve_ivp exact stance on a sample. A benchmark, not a test:

    target/venv/bin/python python/bench/bench.py [--rows 1000000] [--scipy-rows 200]

Both slipmap runs use the exact map (tolerance 1e-12) on every core; the CLI's time includes
reading and writing its CSV files, which is what a Python user shelling out to it pays. The
SciPy reference integrates the same stance (DOP853, rtol = atol = 1e-12, one core).
"""

import argparse
import csv
import os
import pathlib
import resource
import subprocess
import sys
import tempfile
import time

import numpy as np

import slipmap

ROOT = pathlib.Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "python/tests"))
from scipy_reference import apex_step  # noqa: E402

COLUMNS = ("apex_height", "apex_speed", "touchdown_angle", "stiffness")


def conditions(n, seed=1):
    """Rows over the paper's study grid (SPEC section 4), touchdown angles around neutral."""
    rng = np.random.default_rng(seed)
    return np.column_stack([rng.uniform(1.1, 1.5, n), rng.uniform(0.0, 8.0, n),
                            rng.uniform(-0.1, 0.5, n), rng.uniform(125.0, 1000.0, n)])


def cpu_seconds():
    """CPU time of this process and its finished children (all threads, user + system)."""
    own, children = resource.getrusage(resource.RUSAGE_SELF), resource.getrusage(
        resource.RUSAGE_CHILDREN)
    return own.ru_utime + own.ru_stime + children.ru_utime + children.ru_stime


def best_of(repeat, run):
    """The best wall time and the best CPU time of ``repeat`` runs: on a shared machine the
    CPU time is the steadier measure of the work done."""
    wall, cpu = [], []
    for _ in range(repeat):
        start, start_cpu = time.perf_counter(), cpu_seconds()
        run()
        wall.append(time.perf_counter() - start)
        cpu.append(cpu_seconds() - start_cpu)
    return min(wall), min(cpu)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--rows", type=int, default=1_000_000)
    parser.add_argument("--scipy-rows", type=int, default=200)
    parser.add_argument("--repeat", type=int, default=2)
    parser.add_argument("--cli", default=os.environ.get("SLIPMAP_CLI",
                                                        ROOT / "target/release/slipmap"))
    args = parser.parse_args()
    rows = conditions(args.rows)
    columns = dict(zip(COLUMNS, rows.T))

    result = None

    def python_run():
        nonlocal result
        result = slipmap.apex_map(**columns)

    python_s, python_cpu = best_of(args.repeat, python_run)

    with tempfile.TemporaryDirectory() as tmp:
        source, target = pathlib.Path(tmp, "in.csv"), pathlib.Path(tmp, "out.csv")
        with open(source, "w", newline="") as f:
            w = csv.writer(f)
            w.writerow(COLUMNS)
            w.writerows(rows.tolist())  # repr: the CLI reads back the same doubles
        command = [str(args.cli), "map", "--method", "exact", "--quiet", "--input", str(source),
                   "--output", str(target)]
        cli_s, cli_cpu = best_of(args.repeat, lambda: subprocess.run(command, check=True,
                                                            capture_output=True))
        # The two agree bit for bit (checked on the first rows; the tests check more).
        with open(target, newline="") as f:
            reader = csv.DictReader(f)
            for i, row in zip(range(1000), reader):
                cell = row["next_apex_height"]
                ours = result.next_apex_height[i]
                assert (cell == "" and np.isnan(ours)) or float(cell) == ours, i

    sample = rows[: args.scipy_rows]
    start, start_cpu = time.perf_counter(), cpu_seconds()
    for r in sample:
        apex_step(*r)
    scipy_s = (time.perf_counter() - start) / len(sample) * args.rows
    scipy_cpu = (cpu_seconds() - start_cpu) / len(sample) * args.rows

    n = args.rows
    print(f"{n} exact apex maps, {os.cpu_count()} cores, best of {args.repeat}")
    print(f"{'':18} {'wall s':>9} {'k/s wall':>10} {'CPU s':>9} {'k/CPU-s':>9}")
    print(f"{'slipmap.apex_map':18} {python_s:9.3f} {n / python_s / 1e3:10.1f} "
          f"{python_cpu:9.3f} {n / python_cpu / 1e3:9.1f}")
    print(f"{'slipmap map (CLI)':18} {cli_s:9.3f} {n / cli_s / 1e3:10.1f} "
          f"{cli_cpu:9.3f} {n / cli_cpu / 1e3:9.1f}")
    print(f"{'SciPy solve_ivp':18} {scipy_s:9.1f} {n / scipy_s / 1e3:10.3f} "
          f"{scipy_cpu:9.1f} {n / scipy_cpu / 1e3:9.3f} (from {len(sample)} rows, one core)")
    print(f"Python / CLI throughput: {cli_s / python_s:.2f} wall, {cli_cpu / python_cpu:.2f} CPU")
    print(f"Python / SciPy throughput: {scipy_s / python_s:.0f} wall, "
          f"{scipy_cpu / python_cpu:.0f} CPU")

if __name__ == "__main__":
    main()
