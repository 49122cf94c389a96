"""Colour sharpening: spmorph.sharpen per method, operator assembly included.

Targets: a 30,000-vertex mesh (all three channels, one iteration, assembly
from positions included) in under 50 ms; a 1,000,000-vertex mesh in under
2 s.  No other library has these five variants; the reference points are a
plain libigl cotmatrix + massmatrix assembly on the same mesh (no colours
touched) and the paper's MeshLab plug-in, 2.6-5.1 s for about 30,000
vertices (Afrose & Shen 2016, Table 1).

    python benchmarks/bench_sharpen.py [--size 30000] [--size 1000000]

The mesh is spmorph.shapes.fibonacci_sphere(size) (irregular, closed) with
random colours; "fresh" builds a new TriMesh each time (edges, CSR pattern,
lengths and areas from scratch), "cached" reuses one.
"""

from __future__ import annotations

from functools import partial

import numpy as np
from _harness import main


def _mesh(size: str):
    import spmorph

    m = spmorph.shapes.fibonacci_sphere(int(size))
    V, F = np.array(m.vertices), np.array(m.faces)
    C = np.random.default_rng(0).random((V.shape[0], 3))
    return V, F, C


def spmorph_fresh(method: str, size: str, **options):
    import spmorph

    V, F, C = _mesh(size)

    def run():
        spmorph.sharpen(spmorph.TriMesh(V, F, colors=C), method, strength=0.3, **options)
        return "new TriMesh each time: edges, CSR pattern, lengths, operator, 3 channels"

    return run


def spmorph_cached(method: str, size: str):
    import spmorph

    V, F, C = _mesh(size)
    mesh = spmorph.TriMesh(V, F, colors=C)
    spmorph.sharpen(mesh, method, strength=0.3)  # fills the mesh's caches (edges, pattern, lengths)

    def run():
        spmorph.sharpen(mesh, method, strength=0.3)
        return "edges, CSR pattern and lengths already on the mesh; operator and 3 channels"

    return run


def libigl(size: str):
    import igl

    V, F, _ = _mesh(size)

    def run():
        igl.cotmatrix(V, F)
        igl.massmatrix(V, F, igl.MASSMATRIX_TYPE_VORONOI)
        return "cotmatrix + massmatrix(VORONOI) only (no colours)"

    return run


CASES = {f"spmorph sharpen {m} (fresh mesh)": partial(spmorph_fresh, m)
         for m in ("pinkall", "meyer", "mayer", "desbrun1", "desbrun2")}
CASES["spmorph sharpen desbrun2 absolute (fresh mesh)"] = partial(
    spmorph_fresh, "desbrun2", differences="absolute"
)
CASES["spmorph sharpen meyer (cached mesh)"] = partial(spmorph_cached, "meyer")
CASES["libigl cotmatrix+massmatrix"] = libigl

if __name__ == "__main__":
    main(
        CASES,
        ["30000", "1000000"],
        packages=("spmorph", "numpy", "scipy", "libigl"),
        repeat=7,
        title="spmorph.sharpen per method (size = vertices of a Fibonacci sphere); paper: MeshLab 2.6-5.1 s "
              "at 30k",
    )
