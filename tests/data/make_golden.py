"""Regenerate the golden reference values of tests/data/*.npz (see tests/data/README.md).

Run from the repository root with libigl and lapy installed (``pip install -e ".[test]"``)::

    python tests/data/make_golden.py

Each file stores its input meshes (vertices and faces, so the checks do not depend on how spmorph's
shape generators round), what the reference library computed on them, and a ``provenance`` entry
(the command, the library versions, the date).  spmorph itself only makes the input meshes here:
every reference value comes from the other library.
"""

from __future__ import annotations

import datetime
import importlib.metadata
import json
import sys
from pathlib import Path

import numpy as np
import scipy.sparse as sp

HERE = Path(__file__).resolve().parent


def _versions(*packages: str) -> dict[str, str]:
    return {p: importlib.metadata.version(p) for p in packages}


def _provenance(library: str, packages: tuple[str, ...]) -> str:
    return json.dumps(
        {
            "command": "python tests/data/make_golden.py",
            "reference": library,
            "versions": {"python": sys.version.split()[0], **_versions(*packages)},
            "date": datetime.date.today().isoformat(),
        },
        sort_keys=True,
    )


def _csr(prefix: str, A: object) -> dict[str, np.ndarray]:
    A = sp.csr_array(A, dtype=np.float64)
    A.sum_duplicates()
    A.sort_indices()
    return {
        f"{prefix}_data": A.data,
        f"{prefix}_indices": A.indices.astype(np.int64),
        f"{prefix}_indptr": A.indptr.astype(np.int64),
        f"{prefix}_shape": np.array(A.shape, dtype=np.int64),
    }


def _jittered_cap(level: int = 3, z0: float = 0.3, jitter: float = 0.2, seed: int = 3):
    """The part of a jittered icosphere above z = z0: one boundary loop, obtuse angles opposite some of it."""
    import spmorph

    ico = spmorph.shapes.icosphere(level)
    rng = np.random.default_rng(seed)
    V = np.array(ico.vertices) + jitter * ico.unique_edge_lengths.mean() * rng.normal(
        size=(ico.n_vertices, 3)
    )
    F = ico.faces[ico.vertices[ico.faces].mean(axis=1)[:, 2] > z0]
    used = np.unique(F)
    inverse = np.full(ico.n_vertices, -1)
    inverse[used] = np.arange(used.size)
    return V[used], inverse[F]


def meshes() -> dict[str, tuple[np.ndarray, np.ndarray]]:
    """The input meshes: closed and bounded, regular and with obtuse angles, with and without cone points."""
    import spmorph

    shapes = spmorph.shapes
    harmonic = shapes.harmonic_sphere({(2, 1): 0.15, (3, -2): 0.1}, level=2)
    flipped = spmorph.geometry.random_edge_flips(harmonic, 60, rng=0, normal_threshold=0.95, min_angle=2.0)
    rng = np.random.default_rng(0)
    spiky = np.array(shapes.icosphere(1).vertices)
    spiky[rng.choice(len(spiky), 3, replace=False)] *= rng.uniform(3, 8, size=(3, 1))
    out = {
        "harmonic": harmonic,
        "flipped": flipped,
        "random": shapes.random_sphere(500, rng=4),
        "shapedna": shapes.harmonic_sphere({(2, 1): 0.3, (3, -2): 0.2}, level=3),
    }
    arrays = {k: (np.array(m.vertices), np.array(m.faces)) for k, m in out.items()}
    arrays["cap"] = _jittered_cap()
    arrays["spiky"] = (spiky, np.array(shapes.icosphere(1).faces))
    return arrays


def make_libigl(inputs: dict[str, tuple[np.ndarray, np.ndarray]]) -> dict[str, np.ndarray]:
    import igl

    out: dict[str, np.ndarray] = {"provenance": np.array(_provenance("libigl", ("libigl", "numpy", "scipy")))}
    for name in ("harmonic", "flipped", "random", "cap", "spiky"):
        V, F = inputs[name]
        out[f"{name}_vertices"], out[f"{name}_faces"] = V, F
        out.update(_csr(f"{name}_cotmatrix", igl.cotmatrix(V, F)))
        out[f"{name}_mass_barycentric"] = sp.csr_array(
            igl.massmatrix(V, F, igl.MASSMATRIX_TYPE_BARYCENTRIC)
        ).diagonal()
        out[f"{name}_mass_voronoi"] = sp.csr_array(
            igl.massmatrix(V, F, igl.MASSMATRIX_TYPE_VORONOI)
        ).diagonal()
        out[f"{name}_gaussian_curvature"] = np.asarray(igl.gaussian_curvature(V, F), dtype=np.float64)
        L_idt = igl.intrinsic_delaunay_cotmatrix(V, F)
        out.update(
            _csr(f"{name}_intrinsic_delaunay_cotmatrix", L_idt[0] if isinstance(L_idt, tuple) else L_idt)
        )
    return out


def make_lapy(inputs: dict[str, tuple[np.ndarray, np.ndarray]]) -> dict[str, np.ndarray]:
    import lapy
    from lapy import shapedna

    out: dict[str, np.ndarray] = {"provenance": np.array(_provenance("lapy", ("lapy", "numpy", "scipy")))}
    for name in ("shapedna", "cap"):
        V, F = inputs[name]
        out[f"{name}_vertices"], out[f"{name}_faces"] = V, F
        tria = lapy.TriaMesh(V, F)
        solver = lapy.Solver(tria, lump=False, use_cholmod=False)
        out.update(_csr(f"{name}_stiffness", solver.stiffness))
        out.update(_csr(f"{name}_mass", solver.mass))
        lam, _ = solver.eigs(k=21)
        out[f"{name}_eigenvalues"] = np.asarray(lam, dtype=np.float64)
        # Reuter's Shape-DNA as lapy computes it: 20 non-zero eigenvalues times the area ("geometry")
        dna = shapedna.compute_shapedna(tria, k=21)["Eigenvalues"]
        out[f"{name}_shape_dna"] = np.asarray(shapedna.normalize_ev(tria, dna), dtype=np.float64)[1:]
    return out


def main() -> None:
    inputs = meshes()
    np.savez_compressed(HERE / "golden_libigl.npz", **make_libigl(inputs))
    np.savez_compressed(HERE / "golden_lapy.npz", **make_lapy(inputs))
    for f in sorted(HERE.glob("golden_*.npz")):
        print(f"wrote {f.relative_to(HERE.parents[1])} ({f.stat().st_size / 1024:.0f} KiB)")


if __name__ == "__main__":
    main()
