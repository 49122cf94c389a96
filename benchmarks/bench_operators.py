"""Assembly of the cotan stiffness L and a lumped mass M, spmorph beside the usual libraries.

Target: spmorph's cotan + mixed mass at most 0.5x libigl's time on the
655,362-vertex icosphere, peak memory at most libigl's.

    python benchmarks/bench_operators.py [--size 8]
"""

from __future__ import annotations

import numpy as np
from _harness import icosphere_arrays, main


def spmorph_fresh(size: str):
    import spmorph

    V, F = icosphere_arrays(size)

    def run():
        spmorph.laplacian(spmorph.TriMesh(V, F), "cotan", mass="mixed")
        return "new TriMesh each time: includes edges, CSR pattern and lengths"

    return run


def spmorph_cached(size: str):
    import spmorph

    V, F = icosphere_arrays(size)
    mesh = spmorph.TriMesh(V, F)
    # what a TriMesh computes once and keeps: its edges, their CSR pattern, the edge lengths
    mesh.edge_topology.laplacian_pattern  # noqa: B018
    mesh.edge_lengths  # noqa: B018

    def run():
        spmorph.laplacian(mesh, "cotan", mass="mixed")
        return "edges, CSR pattern and lengths already on the mesh"

    return run


def libigl(size: str):
    import igl

    V, F = icosphere_arrays(size)

    def run():
        igl.cotmatrix(V, F)
        igl.massmatrix(V, F, igl.MASSMATRIX_TYPE_VORONOI)
        return "cotmatrix + massmatrix(VORONOI)"

    return run


def lapy(size: str):
    from lapy import Solver, TriaMesh

    V, F = icosphere_arrays(size)

    def run():
        Solver(TriaMesh(V, F), lump=True)
        return "Solver(lump=True): FEM stiffness + lumped mass"

    return run


def robust_laplacian(size: str):
    import robust_laplacian as rl

    V, F = icosphere_arrays(size)

    def run():
        rl.mesh_laplacian(V, F)
        return "intrinsic Delaunay + mollification"

    return run


def scipy_coo(size: str):
    import scipy.sparse as sp

    V, F = icosphere_arrays(size)
    n = V.shape[0]

    def run():
        # the textbook numpy/scipy assembly: per-corner cotangents scattered as COO triplets
        P = V[F]
        u, v = P[:, [1, 2, 0]] - P, P[:, [2, 0, 1]] - P
        cross = np.linalg.norm(np.cross(u, v), axis=2)
        cot = np.einsum("fij,fij->fi", u, v) / cross
        i, j = F[:, [1, 2, 0]].ravel(), F[:, [2, 0, 1]].ravel()
        W = sp.coo_array((0.5 * cot.ravel(), (i, j)), shape=(n, n)).tocsr()
        W = W + W.T
        sp.diags_array(np.asarray(W.sum(axis=1)).ravel()) - W
        sp.diags_array(np.bincount(F.ravel(), np.repeat(cross[:, 0] / 6, 3), minlength=n))
        return "COO triplets + barycentric mass"

    return run


if __name__ == "__main__":
    main(
        {
            "spmorph cotan+mixed (fresh mesh)": spmorph_fresh,
            "spmorph cotan+mixed (cached mesh)": spmorph_cached,
            "libigl": libigl,
            "lapy": lapy,
            "robust-laplacian": robust_laplacian,
            "scipy COO": scipy_coo,
        },
        ["7", "8"],
        packages=("spmorph", "numpy", "scipy", "libigl", "lapy", "robust-laplacian"),
        repeat=3,
        title="cotan L and lumped M assembly on icospheres (size = level; 8 is 655,362 vertices)",
    )
