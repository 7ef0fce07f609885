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
# The binary as `cargo test` builds it for the API tests (fresh after `cargo test`).
cargo test --no-run --test serve
SLIPMAP_BIN="$PWD/target/debug/slipmap" node --test e2e/
