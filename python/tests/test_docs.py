"""The README's Python section, the example script, the docstrings' examples and the type
stubs, checked as written."""

import ast
import doctest
import inspect
import os
import pathlib
import re
import subprocess
import sys

import numpy as np

import slipmap
import slipmap._gaits
import slipmap._maps
import slipmap._strides
import slipmap._terrain

ROOT = pathlib.Path(__file__).resolve().parents[2]
PACKAGE = pathlib.Path(slipmap.__file__).parent


def readme_python_section():
    text = (ROOT / "README.md").read_text()
    section = re.search(r"^## Python\n(.*?)(?=^## )", text, re.S | re.M)
    assert section, "the README has a '## Python' section"
    return re.findall(r"```(\w+)\n(.*?)```", section.group(1), re.S)


def run(args, **kwargs):
    done = subprocess.run(args, capture_output=True, text=True, cwd=ROOT, **kwargs)
    assert done.returncode == 0, done.stderr
    return done.stdout


def test_the_readmes_shell_lines_run_as_written():
    shell = [code for lang, code in readme_python_section() if lang == "sh"]
    assert shell and "source target/venv/bin/activate" in shell[0]
    # The README's set-up command is what runs these tests; the rest runs as written, in the
    # virtual environment it activates.
    lines = [l for l in shell[0].splitlines() if not l.startswith("bash scripts/test.sh")]
    assert pathlib.Path(sys.prefix) == ROOT / "target/venv", "tests run in target/venv"
    out = run(["bash", "-euo", "pipefail", "-c", "\n".join(lines)])
    assert out.startswith("ApexMapResult(outcome=ok, next_apex_x=")


def test_the_readmes_python_blocks_run_as_written():
    blocks = [code for lang, code in readme_python_section() if lang == "python"]
    assert blocks
    for code in blocks:
        run([sys.executable, "-c", code])


def test_the_example_scripts_run():
    out = run([sys.executable, str(ROOT / "examples/python_quickstart.py")])
    assert "brackets" in out and "failed: False" in out
    out = run([sys.executable, str(ROOT / "examples/python_gaits_terrain.py")])
    # Seyfarth's band at 20 kN/m (README, Gaits), the kernel, and three controllers' trials.
    assert "k =   20 kN/m: stable for alpha0 in 66.5-68.5 deg" in out
    assert "viable states" in out and out.count(", RMS error ") == 3


def test_the_docstrings_examples_hold():
    for module in (slipmap._maps, slipmap._strides, slipmap._gaits, slipmap._terrain):
        result = doctest.testmod(module, extraglobs={"np": np, "slipmap": slipmap})
        assert result.attempted > 0 and result.failed == 0, module.__name__


def test_every_public_function_states_units_and_the_angle_convention():
    functions = [name for name in slipmap.__all__ if callable(getattr(slipmap, name))
                 and not isinstance(getattr(slipmap, name), type)]
    assert len(functions) >= 10
    for name in set(functions) - {"methods", "outcome_names"}:
        doc = " ".join(getattr(slipmap, name).__doc__.split())
        assert "SI units" in doc and "positive when the toe is ahead of the hip" in doc, name
    assert "positive with the foot ahead" in " ".join(slipmap.vibly.p_map.__doc__.split())


def test_the_stubs_match_the_package():
    tree = ast.parse((PACKAGE / "__init__.pyi").read_text())
    functions = {n.name: n for n in tree.body if isinstance(n, ast.FunctionDef)}
    classes = {n.name: n for n in tree.body if isinstance(n, ast.ClassDef)}
    public = set(slipmap.__all__) - {"vibly"}
    assert set(functions) | set(classes) == public
    for name, node in functions.items():
        stub = [a.arg for a in node.args.args + node.args.kwonlyargs]
        real = [p.name for p in inspect.signature(getattr(slipmap, name)).parameters.values()
                if p.kind is not p.VAR_KEYWORD]
        assert stub == real, name
    members = [t.targets[0].id for t in classes["Outcome"].body if isinstance(t, ast.Assign)]
    assert members == [o.name for o in slipmap.Outcome], "the stub lists every outcome"


def test_every_outcome_is_described():
    from slipmap._core import _OUTCOME_DOCS

    assert set(_OUTCOME_DOCS) == set(slipmap._native.OUTCOMES)
    for outcome in slipmap.Outcome:
        assert f"``{outcome.name}`` = {outcome.value}" in slipmap.Outcome.__doc__
