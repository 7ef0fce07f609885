"""Wall time of `slipmap reproduce`, the side of the comparison with benches/scipy_study.py.

Runs the release binary `--runs` times (default 21), each into a fresh output folder under
target/, and prints the least, median and largest wall time. Build it first:

    cargo build --release
    python3 benches/study_wall.py [--runs 21] [-- extra reproduce arguments]

Wall time is only worth comparing on a quiet machine (`uptime` load below 1).
"""

import argparse
import shutil
import statistics
import subprocess
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=21)
    parser.add_argument("extra", nargs="*", help="further arguments for reproduce")
    args = parser.parse_args()
    if args.runs < 1:
        parser.error(f"--runs must be at least 1, got {args.runs}")
    binary = ROOT / "target" / "release" / "slipmap"
    out = ROOT / "target" / "study-wall"
    times = []
    for _ in range(args.runs):
        shutil.rmtree(out, ignore_errors=True)
        start = time.perf_counter()
        subprocess.run(
            [binary, "reproduce", "--quiet", "--out", out, *args.extra],
            stdout=subprocess.DEVNULL,
            check=True,
        )
        times.append(time.perf_counter() - start)
    print(
        f"slipmap reproduce: {min(times):.4f} s least, {statistics.median(times):.4f} s median, "
        f"{max(times):.4f} s most wall time over {args.runs} runs"
    )


if __name__ == "__main__":
    main()
