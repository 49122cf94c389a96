"""The heat-kernel Laplacian (Belkin, Sun & Wang 2008) on 100,000 vertices with about 100 neighbours each.

Target: under 5 s and under 2 GB.  Beside it: the same neighbour
search and kernel weights written directly with scipy (cKDTree pairs, COO to
CSR), and, for scale, a one-ring operator (libigl's cotmatrix) and
robust-laplacian's point-cloud Laplacian (30-nearest-neighbour local
triangulations; a different operator, listed for its cost).

    python benchmarks/bench_heat.py [--size 100000]

``size`` is the number of Fibonacci-sphere points; h is set so that each
vertex has about 100 neighbours within the default cutoff radius:
``π (c √h)² = 100 · 4π / n``.
"""

from __future__ import annotations

import math

import numpy as np
from _harness import main

NEIGHBOURS = 100


def _mesh(size: str):
    import spmorph

    mesh = spmorph.shapes.fibonacci_sphere(int(size))
    from spmorph.operators.heat import DEFAULT_CUTOFF

    h = NEIGHBOURS * 4.0 / (mesh.n_vertices * DEFAULT_CUTOFF**2)
    return mesh, h, DEFAULT_CUTOFF


def spmorph_heat(size: str):
    import spmorph

    mesh, h, _ = _mesh(size)
    mesh.edge_lengths  # noqa: B018  (the mass needs them; cached on a TriMesh)

    def run():
        op = spmorph.laplacian(mesh, "heat", h=h)
        return f"h={h:.3g}, {(op.stiffness.nnz - op.n) / op.n:.0f} neighbours per vertex"

    return run


def spmorph_heat_voronoi(size: str):
    import spmorph

    mesh, h, _ = _mesh(size)
    mesh.edge_lengths  # noqa: B018

    def run():
        spmorph.laplacian(mesh, "heat-voronoi", h=h)
        return "mixed Voronoi areas"

    return run


def scipy_direct(size: str):
    import scipy.sparse as sp
    from scipy.spatial import cKDTree

    mesh, h, c = _mesh(size)
    V = np.array(mesh.vertices)
    F = np.array(mesh.faces)
    n = V.shape[0]

    def run():
        A = np.bincount(
            F.ravel(),
            np.repeat(
                0.5 * np.linalg.norm(np.cross(V[F[:, 1]] - V[F[:, 0]], V[F[:, 2]] - V[F[:, 0]]), axis=1) / 3,
                3,
            ),
            minlength=n,
        )
        D = cKDTree(V).sparse_distance_matrix(cKDTree(V), c * math.sqrt(h), output_type="coo_matrix")
        W = sp.csr_array(
            (A[D.row] * A[D.col] * np.exp(-(D.data**2) / (4 * h)) / (4 * math.pi * h * h), (D.row, D.col)),
            shape=(n, n),
        )
        sp.diags_array(np.asarray(W.sum(axis=1)).ravel()) - W
        return "cKDTree.sparse_distance_matrix + COO->CSR (no symmetry used)"

    return run


def libigl_cotmatrix(size: str):
    import igl

    mesh, _, _ = _mesh(size)
    V, F = np.array(mesh.vertices), np.array(mesh.faces)

    def run():
        igl.cotmatrix(V, F)
        return "one-ring cotangent matrix (about 6 neighbours), for scale"

    return run


def robust_pointcloud(size: str):
    import robust_laplacian as rl

    mesh, _, _ = _mesh(size)
    P = np.array(mesh.vertices)

    def run():
        rl.point_cloud_laplacian(P)
        return "point-cloud Laplacian, 30-NN local triangulations (a different operator)"

    return run


if __name__ == "__main__":
    main(
        {
            "spmorph heat": spmorph_heat,
            "spmorph heat-voronoi": spmorph_heat_voronoi,
            "scipy direct": scipy_direct,
            "libigl cotmatrix": libigl_cotmatrix,
            "robust-laplacian point cloud": robust_pointcloud,
        },
        ["100000"],
        packages=("spmorph", "numpy", "scipy", "libigl", "robust-laplacian"),
        repeat=3,
        title="heat-kernel Laplacian, ~100 neighbours per vertex (size = vertices)",
    )
