"""Smallest eigenpairs of the cotan Laplacian, spmorph beside lapy and plain scipy, in one run.

Targets: 50 pairs at 655,362 vertices at most 0.6x lapy with CHOLMOD and at most
1.5 GB above the inputs; k = 500 at 40,962 vertices at most 0.3x lapy with
CHOLMOD; k = 1,000 at 163,842 vertices in bounded memory, every backward error
at most 1e-10.  lapy 1.7's ``use_cholmod=True`` is CHOLMOD through cholespy
(simplicial, nested dissection), the same build as spmorph's cholespy
backend; ``use_cholmod=False`` is SuperLU.  One BLAS thread everywhere.  Each
note gives the process's CPU seconds of the timed call and the load average
(the machine is shared: compare the ratios within one run).

A size is ``level`` or ``level:k`` (icosphere level 5 = 10,242, 6 = 40,962,
7 = 163,842, 8 = 655,362 vertices; k = 50 by default), or ``gF[:k]``, the
geodesic sphere of frequency F (10 F² + 2 vertices: g317 = 1,004,892).  spmorph runs at its
default tol=1e-12; the notes give every case's largest backward error.

    python benchmarks/bench_eigs.py [--size 7 --size 8 --size 6:500 --size 7:1000]
"""

from __future__ import annotations

import os
import time

import numpy as np
from _harness import main

TOL = 1e-12  # spmorph's default; lapy's ARPACK call always uses tol=0


def _parse(size: str) -> tuple[str, int]:
    mesh, _, k = size.partition(":")
    return mesh, int(k or 50)


def _mesh(size: str):
    import spmorph

    mesh = _parse(size)[0]
    if mesh.startswith("g"):
        return spmorph.shapes.geodesic_sphere(int(mesh[1:]))
    return spmorph.shapes.icosphere(int(mesh))


def _one_blas_thread():
    from threadpoolctl import threadpool_limits

    return threadpool_limits(1, user_api="blas")


def _timed_note(work) -> str:  # noqa: ANN001
    cpu = time.process_time()
    note = work()
    return f"{note}; cpu {time.process_time() - cpu:.1f} s; load {os.getloadavg()[0]:.1f}"


def spmorph_eigs(size: str, factorization: str = "auto", solver: str = "auto"):
    import spmorph

    op = spmorph.laplacian(_mesh(size), mass="barycentric")
    k = _parse(size)[1]

    def run():
        def work() -> str:
            spec = spmorph.eigs(op, k=k, tol=TOL, factorization=factorization, solver=solver, blas_threads=1)
            s = spec.solver
            bands = f", {s.bands} bands" if s.bands else ""
            return (f"{s.solver}, {s.factorization}, backward error {s.max_backward_error:.1e}, "
                    f"{s.solves} solves{bands}")

        return _timed_note(work)

    return run


def spmorph_eigs_cholespy(size: str):
    return spmorph_eigs(size, "cholespy")


def spmorph_eigs_block(size: str):
    return spmorph_eigs(size, solver="block")


def _lapy(size: str, cholmod: bool):
    from lapy import Solver, TriaMesh

    from spmorph.spectral.solvers import backward_errors

    mesh = _mesh(size)
    solver = Solver(TriaMesh(np.array(mesh.vertices), np.array(mesh.faces)), lump=True, use_cholmod=cholmod)
    k = _parse(size)[1]

    def run():
        def work() -> str:
            with _one_blas_thread():
                lam, phi = solver.eigs(k=k)  # lapy passes tol=0 to eigsh
            worst = backward_errors(solver.stiffness.tocsr(), solver.mass.tocsr(), lam, phi).max()
            return f"use_cholmod={cholmod}, backward error {worst:.1e}"

        return _timed_note(work)

    return run


def lapy_cholmod(size: str):
    return _lapy(size, True)


def lapy_default(size: str):
    return _lapy(size, False)


def scipy_superlu(size: str):
    import scipy.sparse.linalg as spla

    import spmorph

    L, M = spmorph.laplacian(_mesh(size), mass="barycentric")
    k = _parse(size)[1]

    def run():
        def work() -> str:
            with _one_blas_thread():
                spla.eigsh(L.tocsc(), k=k, M=M.tocsc(), sigma=-0.01, which="LM", tol=0)
            return "eigsh(sigma=-0.01, tol=0) with scipy's default SuperLU"

        return _timed_note(work)

    return run


if __name__ == "__main__":
    main({"spmorph eigs": spmorph_eigs, "spmorph eigs (cholespy)": spmorph_eigs_cholespy,
          "spmorph eigs (block)": spmorph_eigs_block,
          "lapy (CHOLMOD)": lapy_cholmod, "lapy (default)": lapy_default,
          "scipy eigsh + SuperLU": scipy_superlu},
         ["7", "8"], packages=("spmorph", "numpy", "scipy", "cholespy", "pypardiso", "mkl", "lapy"), repeat=1,
         title="smallest eigenpairs on icospheres (size = level[:k]; 7 = 163,842, 8 = 655,362 vertices)")
