#!/usr/bin/env bash
# The Python package's tests (scripts/test.sh calls this): a virtual environment of the
# project's own, target/venv, with the tools of python/requirements-dev.txt from PyPI; the
# package built into it by maturin on the release profile, which shares its compiled
# dependencies with `cargo build --release`; then pytest.
set -euo pipefail
cd "$(dirname "$0")/.."
venv="$PWD/target/venv"
[ -x "$venv/bin/python" ] || python3 -m venv "$venv"
"$venv/bin/pip" install --quiet --disable-pip-version-check -r python/requirements-dev.txt
# The command line the tests compare the package with, bit for bit.
cargo build --release --quiet --bin slipmap
VIRTUAL_ENV="$venv" PATH="$venv/bin:$PATH" \
    maturin develop --release --quiet --manifest-path python/Cargo.toml
SLIPMAP_CLI="$PWD/target/release/slipmap" "$venv/bin/python" -m pytest python/tests -q
