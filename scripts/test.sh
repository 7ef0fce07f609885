#!/usr/bin/env bash
# The test suite: everything CI runs after formatting and lints.
set -euo pipefail
cd "$(dirname "$0")/.."
cargo test
bash scripts/e2e.sh
