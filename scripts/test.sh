#!/usr/bin/env bash
# The test suite: everything CI runs after formatting and lints.
set -euo pipefail
cd "$(dirname "$0")/.."
cargo test
# The Python package, built into target/venv and tested there.
bash scripts/python-test.sh
bash scripts/e2e.sh
