"""The checks beyond the tests, run by the test command: ruff (style, docstrings), mypy (types), the docs.

Each runs the tool of the test extra (``pip install -e ".[test]"``) the way a
contributor would by hand (``ruff check src tests benchmarks examples``, ``mypy``,
``sphinx-build -W docs docs/_build/html``), and skips with a reason where the
tool is not installed (the core-only install lane of ``.ci/run``).
"""

from __future__ import annotations

import importlib.util
import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]


def _tool(name: str) -> str:
    """The console script ``name`` of this interpreter's environment (else on PATH), or skip."""
    exe = Path(sys.executable).parent / name
    found = str(exe) if exe.exists() else shutil.which(name)
    if found is None:
        pytest.skip(f"{name} is not installed (pip install -e '.[test]')")
    return found


def _module(name: str) -> None:
    if importlib.util.find_spec(name) is None:
        pytest.skip(f"{name} is not installed (pip install -e '.[test]')")


def _run(args: list[str], timeout: float) -> subprocess.CompletedProcess[str]:
    env = {**os.environ, "NO_COLOR": "1"}
    return subprocess.run(args, capture_output=True, text=True, cwd=REPO, timeout=timeout, env=env)


def test_ruff_finds_nothing():
    proc = _run([_tool("ruff"), "check", "--no-cache", "src", "tests", "benchmarks", "examples"], timeout=120)
    assert proc.returncode == 0, proc.stdout + proc.stderr


@pytest.mark.slow
def test_mypy_finds_nothing():
    _module("mypy")
    # mypy's own incremental cache (.mypy_cache, ignored by git) reports the same errors as a cold run:
    # about 25 s cold on two idle cores, a few seconds warm
    proc = _run([sys.executable, "-m", "mypy"], timeout=600)
    assert proc.returncode == 0, proc.stdout + proc.stderr


@pytest.mark.slow
def test_the_documentation_builds_without_warnings(tmp_path):
    for module in ("sphinx", "numpydoc", "myst_parser", "sphinx_gallery"):
        _module(module)
    out = tmp_path / "html"
    # the gallery's pages without running its scripts (tests/test_examples.py runs them): about 1 s
    # instead of about 17 s of CPU on top of the 17 s of the rest of the site
    proc = _run(
        [sys.executable, "-m", "sphinx", "-W", "--keep-going", "-q", "-b", "html", "-D", "plot_gallery=0",
         "-d", str(tmp_path / "doctrees"), str(REPO / "docs"), str(out)],
        timeout=600,
    )
    assert proc.returncode == 0, proc.stdout + proc.stderr
    index = (out / "index.html").read_text(encoding="utf-8")
    assert "spmorph" in index
    # the API reference is generated from the code: laplacian's docstring (with its generated option list)
    api = (out / "api" / "operators.html").read_text(encoding="utf-8")
    assert "spmorph.operators.laplacian" in api and "mollify" in api
    # the example gallery: one page per script of examples/, linked from its index and from the front page
    gallery = (out / "auto_examples" / "index.html").read_text(encoding="utf-8")
    assert "auto_examples/index.html" in index
    for script in sorted((REPO / "examples").glob("plot_*.py")):
        assert f"{script.stem}.html" in gallery and (out / "auto_examples" / f"{script.stem}.html").is_file()
