"""Rendering a 100,000-face mesh with a field to a 1024x1024 PNG (target: under 2 s).

spmorph.viz.render beside plain PyVista (the same VTK pipeline without spmorph's
field handling, colour bar, level sets and atomic PNG write).

    python benchmarks/bench_viz.py
"""

from __future__ import annotations

import os
import tempfile

import numpy as np
from _harness import main


def _mesh():
    import spmorph

    # a 224 x 224 grid torus: 100,352 faces
    return spmorph.shapes.torus(1.0, 0.4, n_major=224, n_minor=224)


def spmorph_render(size: str):
    from spmorph.viz.render import render

    mesh = _mesh()
    field = np.sin(3 * mesh.vertices[:, 0]) * np.cos(2 * mesh.vertices[:, 2])
    out = os.path.join(tempfile.mkdtemp(), "r.png")
    render(mesh, field, size=(64, 64))  # warm the VTK/EGL context

    def run():
        render(mesh, field, path=out, size=(int(size), int(size)), nodal=True)
        return f"{mesh.n_faces} faces, field + colour bar + nodal curve + PNG"

    return run


def pyvista_plain(size: str):
    os.environ.setdefault("VTK_DEFAULT_OPENGL_WINDOW", "vtkEGLRenderWindow")
    import pyvista as pv

    mesh = _mesh()
    F = np.asarray(mesh.faces)
    poly = pv.PolyData(np.asarray(mesh.vertices), np.column_stack([np.full(len(F), 3), F]).ravel())
    poly.point_data["f"] = np.sin(3 * mesh.vertices[:, 0]) * np.cos(2 * mesh.vertices[:, 2])
    out = os.path.join(tempfile.mkdtemp(), "p.png")

    def run():
        p = pv.Plotter(off_screen=True, window_size=(int(size), int(size)))
        p.add_mesh(poly, scalars="f", cmap="RdBu_r", smooth_shading=True)
        p.screenshot(out)
        p.close()
        return "Plotter + add_mesh + screenshot"

    return run


if __name__ == "__main__":
    main({"spmorph.viz.render": spmorph_render, "pyvista (plain)": pyvista_plain}, ["1024"],
         packages=("spmorph", "pyvista", "vtk", "numpy"), repeat=3,
         title="render a 100,352-face torus with a field to PNG (size = pixels a side)")
