"""50 smallest eigenpairs of the cotan Laplacian, spmorph beside lapy and plain scipy.

Targets (issue 3): at 163,842 vertices at most 0.6x lapy with CHOLMOD and 0.4x
lapy's default; 655,362 vertices under 60 s and 2 GB.  Same tolerance
(tol=0: machine precision for ARPACK, lapy's default; the block solver's floor
of 1e-14, which gives the same backward errors) and one BLAS thread everywhere.

    python benchmarks/bench_eigs.py [--size 5 --size 6 --size 7 --size 8]
"""

from __future__ import annotations

import numpy as np
from _harness import main

K = 50
TOL = 0.0  # machine precision: lapy's default, used by every case


def _mesh(size: str):
    import spmorph

    return spmorph.shapes.icosphere(int(size))


def _one_blas_thread():
    from threadpoolctl import threadpool_limits

    return threadpool_limits(1, user_api="blas")


def spmorph_eigs(size: str, factorization: str = "auto", solver: str = "auto"):
    import spmorph

    op = spmorph.laplacian(_mesh(size), mass="barycentric")

    def run():
        spec = spmorph.eigs(op, k=K, tol=TOL, factorization=factorization, solver=solver, blas_threads=1)
        s = spec.solver
        solves = f", {s.solves} solves" if s.solves is not None else ""
        return (f"{s.solver}, {s.factorization}, backward error {s.max_backward_error:.1e}, "
                f"deflation rounds {s.deflation_rounds}{solves}")

    return run


def spmorph_eigs_arpack(size: str):
    return spmorph_eigs(size, solver="arpack")


def spmorph_eigs_scikit_sparse(size: str):
    import sksparse.cholmod  # noqa: F401 - skip the case when scikit-sparse is absent

    return spmorph_eigs(size, "scikit-sparse")


def _lapy(size: str, cholmod: bool):
    from lapy import Solver, TriaMesh

    mesh = _mesh(size)
    solver = Solver(TriaMesh(np.array(mesh.vertices), np.array(mesh.faces)), lump=True, use_cholmod=cholmod)

    def run():
        with _one_blas_thread():
            lam, _ = solver.eigs(k=K)  # lapy passes tol=0 to eigsh
        return f"use_cholmod={cholmod}"

    return run


def lapy_cholmod(size: str):
    return _lapy(size, True)


def lapy_default(size: str):
    return _lapy(size, False)


def scipy_superlu(size: str):
    import scipy.sparse.linalg as spla

    import spmorph

    L, M = spmorph.laplacian(_mesh(size), mass="barycentric")

    def run():
        with _one_blas_thread():
            spla.eigsh(L.tocsc(), k=K, M=M.tocsc(), sigma=-0.01, which="LM", tol=TOL)
        return "eigsh(sigma=-0.01) with scipy's default SuperLU"

    return run


if __name__ == "__main__":
    main({"spmorph eigs": spmorph_eigs, "spmorph eigs (ARPACK)": spmorph_eigs_arpack,
          "spmorph eigs (scikit-sparse)": spmorph_eigs_scikit_sparse,
          "lapy (CHOLMOD)": lapy_cholmod, "lapy (default)": lapy_default,
          "scipy eigsh + SuperLU": scipy_superlu},
         ["5", "6", "7"], packages=("spmorph", "numpy", "scipy", "cholespy", "lapy"), repeat=1,
         title=f"{K} smallest eigenpairs on icospheres (size = level: 5 = 10,242, 6 = 40,962, 7 = 163,842 vertices)")
