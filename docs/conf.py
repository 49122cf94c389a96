"""Sphinx configuration: the docs/*.md pages (MyST) and an API reference from the numpy-style docstrings.

Build with ``python -m sphinx -W -b html docs docs/_build/html`` (tests/test_tooling.py does, warnings
as errors).
"""

from __future__ import annotations

import importlib.metadata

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

