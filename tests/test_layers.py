"""The package layers hold: a lower layer never imports a higher one.

cli > batch > viz > studies > applications > descriptors > spectral > (operators | io) > geometry:
import-linter's layers contract in pyproject.toml (docs/architecture.md explains the order).
"""

import shutil
import subprocess
import sys
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]


def test_lower_layers_never_import_higher_ones():
    exe = Path(sys.executable).parent / "lint-imports"
    exe = str(exe) if exe.exists() else shutil.which("lint-imports")
    if exe is None:
        pytest.skip("lint-imports (import-linter) is not installed (pip install -e '.[test]')")
    proc = subprocess.run(
        [exe, "--config", str(REPO / "pyproject.toml"), "--no-cache"],
        capture_output=True, text=True, cwd=REPO, timeout=120,
    )
    assert proc.returncode == 0, proc.stdout + proc.stderr
