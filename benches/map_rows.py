"""Writes N rows of `slipmap map` input over the study's ranges (SPEC section 4), touchdown
angles around neutral, each number with 17 significant digits: the input of the command-line
throughput measurement in README's "Speed" section. Deterministic (a fixed seed).

    python3 benches/map_rows.py 1000000 > target/map-rows-1m.csv
"""

import random
import sys


def main():
    n = int(sys.argv[1]) if len(sys.argv) > 1 else 1_000_000
    rng = random.Random(1)
    out = sys.stdout
    out.write("apex_height,apex_speed,touchdown_angle,stiffness\n")
    for _ in range(n):
        out.write("%.17g,%.17g,%.17g,%.17g\n" % (
            rng.uniform(1.1, 1.5), rng.uniform(0.0, 8.0), rng.uniform(-0.1, 0.5),
            rng.uniform(125.0, 1000.0)))


if __name__ == "__main__":
    main()
