#!/usr/bin/env bash
# Makes the Python environment of benches/scipy_study.py: a venv with SciPy from PyPI.
set -euo pipefail
cd "$(dirname "$0")/.."
venv="${SCIPY_BENCH_VENV:-target/scipy-bench-venv}"
python3 -m venv "$venv"
"$venv/bin/pip" install --quiet "numpy>=1.26" "scipy>=1.11"
echo "ready: $venv/bin/python benches/scipy_study.py"
