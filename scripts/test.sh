#!/usr/bin/env bash
# The test suite: everything CI runs after formatting and lints.
set -euo pipefail
cd "$(dirname "$0")/.."
# With the release profile the tests reuse every dependency `cargo run --release` compiled
# (the test profile would compile them all again). The suite has no debug assertions to lose.
cargo test --release
# The Python package, built into target/venv and tested there.
bash scripts/python-test.sh
bash scripts/e2e.sh
