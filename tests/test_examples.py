"""The gallery's scripts (``examples/plot_*.py``) run as a user would run them, and write their figures.

The documentation build (tests/test_tooling.py) renders the gallery pages without running the scripts
(``-D plot_gallery=0``); here each script runs by itself in an empty folder, with warnings as errors,
and must leave there exactly the PNG files it names, each a picture of a sensible size.
"""

from __future__ import annotations

import importlib.util
import os
import re
import subprocess
import sys
from pathlib import Path

import pytest

from extras import require

REPO = Path(__file__).resolve().parents[1]
EXAMPLES = sorted((REPO / "examples").glob("plot_*.py"))


def _pngs_named_in(script: Path) -> set[str]:
    return set(re.findall(r"""["']([\w.-]+\.png)["']""", script.read_text(encoding="utf-8")))


def test_every_example_names_the_figures_it_writes():
    assert EXAMPLES, "examples/ holds no plot_*.py scripts"
    for script in EXAMPLES:
        assert _pngs_named_in(script), f"{script.name} writes no PNG file the gallery could show"


@pytest.mark.slow
@pytest.mark.parametrize("script", EXAMPLES, ids=[s.stem for s in EXAMPLES])
def test_the_example_runs_and_writes_its_figures(script, tmp_path):
    for module, extra in (("pyvista", "viz"), ("matplotlib", "viz"), ("trimesh", "interop")):
        require(module, extra)
    from PIL import Image

    env = {**os.environ, "MPLBACKEND": "Agg"}
    proc = subprocess.run([sys.executable, "-W", "error", str(script)], cwd=tmp_path, capture_output=True,
                          text=True, timeout=600, env=env)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    assert proc.stdout.strip(), f"{script.name} printed nothing"
    # the scripts write their pictures, and only them, where they run (the gallery collects *.png there)
    written = {p.name for p in tmp_path.iterdir()}
    assert written == _pngs_named_in(script)
    for name in written:
        with Image.open(tmp_path / name) as image:
            assert image.format == "PNG" and min(image.size) >= 200, (name, image.format, image.size)


def _load_scraper():
    pytest.importorskip("sphinx_gallery")
    spec = importlib.util.spec_from_file_location("_gallery", REPO / "docs" / "_gallery.py")
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_the_gallery_scraper_moves_the_pngs_a_block_wrote_in_order(tmp_path):
    scraper = _load_scraper()
    src, images = tmp_path / "examples", tmp_path / "docs" / "auto_examples" / "images"
    src.mkdir()
    images.mkdir(parents=True)
    (src / "plot_demo.py").write_text("", encoding="utf-8")
    for name, written_at in (("second.png", 2_000_000), ("first.png", 1_000_000)):
        (src / name).write_bytes(name.encode())
        os.utime(src / name, (written_at, written_at))
    targets = iter([images / "sphx_glr_plot_demo_001.png", images / "sphx_glr_plot_demo_002.png"])
    rst = scraper.png_files(None, {"src_file": str(src / "plot_demo.py"), "image_path_iterator": targets},
                            {"src_dir": str(tmp_path / "docs")})
    assert not list(src.glob("*.png"))  # moved out of the examples' folder
    assert (images / "sphx_glr_plot_demo_001.png").read_bytes() == b"first.png"  # in the order written
    assert (images / "sphx_glr_plot_demo_002.png").read_bytes() == b"second.png"
    assert rst.index("sphx_glr_plot_demo_001.png") < rst.index("sphx_glr_plot_demo_002.png")
    # a block that wrote nothing shows nothing
    assert scraper.png_files(None, {"src_file": str(src / "plot_demo.py"), "image_path_iterator": iter([])},
                             {"src_dir": str(tmp_path / "docs")}) == ""
