"""The example gallery's image scraper: the PNG files an example script writes become its figures.

The scripts of ``examples/`` save their pictures the way a user's script would, as PNG files in the
working directory (``spectrum_plot(..., path=...)``, ``render(..., path=...)``, ``fig.savefig``);
sphinx-gallery runs each script in its own folder.  After each code block this scraper moves the
PNG files that block wrote into the gallery's image folder and shows them below the block, so the
source folder stays clean and every figure the page shows is one the script itself wrote.
"""

from __future__ import annotations

import shutil
from pathlib import Path
from typing import Any


def png_files(block: Any, block_vars: dict[str, Any], gallery_conf: dict[str, Any]) -> str:
    """Move the PNG files written beside the example into the gallery and return their reST.

    Parameters
    ----------
    block : tuple
        The code block just run (unused: the files it wrote are what counts).
    block_vars : dict
        sphinx-gallery's state of the example: ``src_file`` and ``image_path_iterator``.
    gallery_conf : dict
        The gallery configuration (``src_dir``, for the relative image paths).

    Returns
    -------
    str
        The reST of the figures, empty when the block wrote none.
    """
    from sphinx_gallery.scrapers import figure_rst

    written = sorted(Path(block_vars["src_file"]).parent.glob("*.png"), key=lambda p: p.stat().st_mtime)
    images = []
    for png, target in zip(written, block_vars["image_path_iterator"], strict=False):
        shutil.move(png, target)
        images.append(target)
    return figure_rst(images, gallery_conf["src_dir"])
