"""Sphinx configuration: the pages, the API reference and the example gallery.

The docs/*.md pages (MyST), an API reference from the numpy-style docstrings and the example gallery
of ``examples/`` (sphinx-gallery).

Build with ``python -m sphinx -W -b html docs docs/_build/html`` (warnings as errors); this runs every
example script.  ``-D plot_gallery=0`` builds the gallery pages without running them, as
tests/test_tooling.py does (tests/test_examples.py runs the scripts themselves).
"""

from __future__ import annotations

import importlib.metadata
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).parent))  # _gallery.py, the gallery's image scraper

project = "spmorph"
author = "The spmorph developers"
copyright = "The spmorph developers"  # noqa: A001 - the name Sphinx reads
release = importlib.metadata.version("spmorph")
version = release

extensions = [
    "sphinx.ext.autodoc",
    "sphinx.ext.mathjax",
    "numpydoc",
    "myst_parser",
    "sphinx_gallery.gen_gallery",
]

source_suffix = {".rst": "restructuredtext", ".md": "markdown"}
root_doc = "index"
exclude_patterns = ["_build", "Thumbs.db", ".DS_Store"]

# MyST: the pages link to each other's sections by GitHub-style anchors (fem.md#measured-convergence).
myst_heading_anchors = 4
myst_enable_extensions = ["dollarmath"]

# autodoc: the members each public module exports in __all__, in source order, with signatures
# kept short (types are in the numpydoc Parameters sections).
autodoc_default_options = {"members": True, "member-order": "bysource"}
autodoc_typehints = "none"
autodoc_preserve_defaults = True
# numpydoc renders the sections; class members are listed by autodoc, not by an autosummary table.
numpydoc_show_class_members = False
numpydoc_class_members_toctree = False
numpydoc_xref_param_type = False

# The gallery: every examples/plot_*.py is run in examples/ and its page written to docs/auto_examples/
# (generated, ignored by git).  The scripts save their figures as PNG files, which _gallery.png_files
# collects, so no figure is taken from matplotlib's global state.
sphinx_gallery_conf = {
    "examples_dirs": "../examples",
    "gallery_dirs": "auto_examples",
    "filename_pattern": r"/plot_",
    "image_scrapers": ("_gallery.png_files",),
    "capture_repr": (),  # a page shows what a script prints, not the value of its last expression
    "download_all_examples": False,
    "backreferences_dir": None,
    "remove_config_comments": True,
    "min_reported_time": 1,
    "write_computation_times": False,
}

html_theme = "alabaster"
html_title = f"spmorph {release}"
html_static_path: list[str] = []


def _write_toplevel_names() -> None:
    """Write ``api/toplevel_names.inc``: each name of ``spmorph.__all__`` linked to where it is documented."""
    import types
    from pathlib import Path

    import spmorph

    lines = []
    for name in spmorph.__all__:
        obj = getattr(spmorph, name)
        if name == "__version__":
            lines.append(f"- ``spmorph.__version__``: the installed version (``{spmorph.__version__}``)")
        elif isinstance(obj, types.ModuleType):
            lines.append(f"- :mod:`spmorph.{name} <{obj.__name__}>`")
        else:
            lines.append(f"- :obj:`spmorph.{name} <{obj.__module__}.{obj.__qualname__}>`")
    Path(__file__).with_name("api").joinpath("toplevel_names.inc").write_text("\n".join(lines) + "\n")


_write_toplevel_names()

