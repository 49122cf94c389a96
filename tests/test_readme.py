"""The README's "What is in it" block runs as it stands, on the built-in shapes it uses."""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np
import pytest

import spmorph

README = Path(__file__).resolve().parents[1] / "README.md"


def _block() -> str:
    found = re.search(
        r"^## What is in it\n\n```python\n(.*?)^```", README.read_text(encoding="utf-8"), re.S | re.M
    )
    assert found is not None, "README.md has no python block under 'What is in it'"
    return found.group(1)


@pytest.mark.slow
def test_the_what_is_in_it_block_runs(tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)  # the block writes sphere.ply into the working folder
    names: dict[str, object] = {}
    exec(compile(_block(), str(README), "exec"), names)  # noqa: S102 - the README is ours
    assert (tmp_path / "sphere.ply").is_file()
    # what the comments say each line gives
    assert isinstance(names["mesh"], spmorph.TriMesh) and isinstance(names["op"], spmorph.LaplaceOperator)
    spec, exact = names["spec"], names["exact"]
    assert isinstance(spec, spmorph.Spectrum) and spec.eigenvalues.shape == (50,)
    # the first eigenvalues approach l(l+1) of the unit sphere (the "exact reference values")
    np.testing.assert_allclose(spec.eigenvalues[:4], exact[:4], atol=0.02)
    assert names["phi"].shape == (names["sphere"].n_vertices, 50)
    sharp = names["sharp"]
    assert isinstance(sharp, spmorph.TriMesh) and sharp.colors is not None
    printed = capsys.readouterr().out
    assert printed.startswith(f"{names['mesh'].n_vertices} ")
