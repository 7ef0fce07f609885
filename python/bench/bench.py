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


def best_of(repeat, run):
    times = []
    for _ in range(repeat):
        start = time.perf_counter()
        run()
        times.append(time.perf_counter() - start)
    return min(times)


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

    python_s = best_of(args.repeat, python_run)

    with tempfile.TemporaryDirectory() as tmp:
        source, target = pathlib.Path(tmp, "in.csv"), pathlib.Path(tmp, "out.csv")
        with open(source, "w", newline="") as f:
            w = csv.writer(f)
            w.writerow(COLUMNS)
            w.writerows(rows.tolist())  # repr: the CLI reads back the same doubles
        command = [str(args.cli), "map", "--method", "exact", "--quiet", "--input", str(source),
                   "--output", str(target)]
        cli_s = best_of(args.repeat, lambda: subprocess.run(command, check=True,
                                                            capture_output=True))
        # The two agree bit for bit (checked on the first rows; the tests check more).
        with open(target, newline="") as f:
            reader = csv.DictReader(f)
            for i, row in zip(range(1000), reader):
                cell = row["next_apex_height"]
                ours = result.next_apex_height[i]
                assert (cell == "" and np.isnan(ours)) or float(cell) == ours, i

    sample = rows[: args.scipy_rows]
    start = time.perf_counter()
    for r in sample:
        apex_step(*r)
    scipy_s = (time.perf_counter() - start) / len(sample) * args.rows

    print(f"{args.rows} exact apex maps, {os.cpu_count()} cores, best of {args.repeat}")
    print(f"slipmap.apex_map   {python_s:8.3f} s   {args.rows / python_s / 1e3:9.1f} k/s")
    print(f"slipmap map (CLI)  {cli_s:8.3f} s   {args.rows / cli_s / 1e3:9.1f} k/s")
    print(f"SciPy solve_ivp    {scipy_s:8.1f} s   {args.rows / scipy_s / 1e3:9.3f} k/s "
          f"(extrapolated from {len(sample)} rows, one core)")
    print(f"Python / CLI throughput: {cli_s / python_s:.2f}")
    print(f"Python / SciPy throughput: {scipy_s / python_s:.0f}")


if __name__ == "__main__":
    main()
