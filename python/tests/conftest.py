import os
import pathlib
import sys

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]
sys.path.insert(0, str(pathlib.Path(__file__).parent))


@pytest.fixture(scope="session")
def cli():
    """The command line built from the same library (scripts/python-test.sh builds it)."""
    candidates = [os.environ.get("SLIPMAP_CLI"), ROOT / "target/release/slipmap"]
    for path in candidates:
        if path and pathlib.Path(path).is_file():
            return str(path)
    pytest.fail("no slipmap binary: run `cargo build --release` (or set SLIPMAP_CLI)")

