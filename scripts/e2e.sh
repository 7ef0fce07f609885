#!/usr/bin/env bash
# End-to-end tests of the browser explorer (`slipmap serve`) in headless Chromium, driven by
# Playwright. Installs Debian's chromium and the locked npm packages when missing and fails
# loudly when it cannot: these tests are never skipped.
set -euo pipefail
cd "$(dirname "$0")/.."
if ! command -v chromium >/dev/null 2>&1; then
  echo "e2e: installing Debian's chromium" >&2
  apt-get update
  apt-get install -y chromium
fi
command -v chromium >/dev/null 2>&1 || { echo "e2e: chromium is not installed" >&2; exit 1; }
(cd e2e && npm ci --no-audit --no-fund)
# The release binary, which `cargo test --release` in scripts/test.sh has just built.
cargo build --release --quiet --bin slipmap
SLIPMAP_BIN="$PWD/target/release/slipmap" node --test e2e/
