"""A proxy-preconditioned LOBPCG for the Burago operator, beside the shift-invert path (an experiment).

The question: can the 50 smallest pairs of the dense ε-graph (default ρ,
85 neighbours at 100,000 points) be found without factoring it, by LOBPCG
on the full operator preconditioned by the factorization of a sparse proxy
of the same cloud (the Burago operator at ``PROXY_RATIO`` times the default
ρ, a quarter of the neighbours: ρ = 0.03 at 100,000 points) and started from
the proxy's eigenvectors (spmorph's shift-invert path on the proxy)?  The
prototype lives here, not in the library: it did not meet the bar (at least
3× faster than the CHOLMOD path with eigenvalues within 1e-8 relative and
backward errors at the solver's tolerance); docs/benchmarks.md has the
numbers.  The unknowns are put in reverse Cuthill–McKee order first, which
makes the products with the operator about 5× faster than in the points'
random order (and leaves the factorizations, which order for themselves,
as they were).

Each timed call builds the operator(s) from the points and solves; the
reference pairs of the shift-invert path are computed before the clock
starts, and the note gives the largest relative difference of the 49
non-zero eigenvalues from them, the largest backward error and where the
time went.  One BLAS (and MKL) thread.

    python benchmarks/bench_proxy_lobpcg.py [--size 20000 --size 100000]

References: A. V. Knyazev, "Toward the optimal preconditioned eigensolver:
locally optimal block preconditioned conjugate gradient method", SIAM J.
Sci. Comput. 23(2), 517–541, 2001; D. Burago, S. Ivanov and Y. Kurylev, "A
graph discretization of the Laplace–Beltrami operator", J. Spectral Theory
4(4), 675–714, 2014.
"""

from __future__ import annotations

import time
import warnings

import numpy as np
from _harness import main

K = 50
#: The block: every pair up to l = 8 on the sphere (81), so that the cluster l = 7 the 50th opens is whole.
BLOCK = 81
#: Proxy radius ÷ default radius: 0.03 / 0.0585 at 100,000 points, a quarter of the neighbours.
PROXY_RATIO = 0.513
MAXITER = 40


def _points(size: str):
    from spmorph.geometry import sphere_points

    return sphere_points(int(size), rng=0)


def _reference(X):
    import spmorph

    op = spmorph.laplacian(spmorph.PointCloud(X), "burago")
    return spmorph.eigs(op, K, blas_threads=1).eigenvalues


def _relative(lam, ref) -> float:
    return float((np.abs(lam[1:K] - ref[1:]) / np.abs(ref[1:])).max())


def shift_invert_default(size: str):
    import spmorph
    from spmorph.spectral.solvers import backward_errors

    X = _points(size)
    ref = _reference(X)

    def run():
        op = spmorph.laplacian(spmorph.PointCloud(X), "burago")
        spec = spmorph.eigs(op, K, blas_threads=1)
        s = spec.solver
        be = backward_errors(op.stiffness, op.mass, spec.eigenvalues, spec.eigenvectors).max()
        return (f"{s.solver}, {s.factorization}, {s.solves} solves; relative difference from the reference "
                f"{_relative(spec.eigenvalues, ref):.1e} (two runs of one path), backward error {be:.1e}")

    return run


def proxy_lobpcg(size: str):
    import scipy.linalg as sla
    import scipy.sparse as sp
    import scipy.sparse.linalg as spla
    from scipy.sparse.csgraph import reverse_cuthill_mckee
    from threadpoolctl import threadpool_limits

    import spmorph
    from spmorph.operators import LaplaceOperator
    from spmorph.spectral.factorizations import factorize
    from spmorph.spectral.solvers import backward_errors

    X = _points(size)
    ref = _reference(X)

    def run():
        parts = {}
        clock = time.perf_counter()

        def lap(what):
            nonlocal clock
            now = time.perf_counter()
            parts[what] = now - clock
            clock = now

        with threadpool_limits(1):
            op = spmorph.laplacian(spmorph.PointCloud(X), "burago")
            rho = op.parameters["rho"]
            lap("operator")
            proxy = spmorph.laplacian(spmorph.PointCloud(X), "burago", rho=PROXY_RATIO * rho)
            lap("proxy operator")
            order = reverse_cuthill_mckee(sp.csr_matrix(op.stiffness), symmetric_mode=True)
            L = sp.csr_matrix(op.stiffness[order][:, order])
            M = sp.csr_matrix(op.mass[order][:, order])
            Lp = sp.csr_array(proxy.stiffness[order][:, order])
            lap("ordering")
            proxy_op = LaplaceOperator(Lp, sp.csr_array(M), "proxy")
            start = spmorph.eigs(proxy_op, BLOCK, tol=1e-8, blas_threads=1)
            lap("proxy pairs")
            s = float(np.mean(L.diagonal() / M.diagonal()))
            solve, _ = factorize(sp.csr_array(Lp + 1e-5 * s * M), "pardiso")
            lap("proxy factorization")
            P = spla.LinearOperator(L.shape, matvec=solve, matmat=solve, dtype=np.float64)
            with warnings.catch_warnings():
                warnings.simplefilter("ignore")  # lobpcg warns when it stops at maxiter; the errors decide
                X0 = np.ascontiguousarray(start.eigenvectors)
                lam, phi, history = spla.lobpcg(L, X0, B=M, M=P, largest=False, tol=1e-12 * s,
                                                maxiter=MAXITER, retResidualNormsHistory=True)
            lap("lobpcg")
            G, H = phi.T @ (M @ phi), phi.T @ (L @ phi)  # the final Rayleigh-Ritz on the full operator
            lam, Y = sla.eigh(0.5 * (H + H.T), 0.5 * (G + G.T))
            phi = phi @ Y[:, :K]
            be = backward_errors(sp.csr_array(L), sp.csr_array(M), lam[:K], phi).max()
            lap("Rayleigh-Ritz")
        where = ", ".join(f"{k} {v:.1f} s" for k, v in parts.items())
        degree = 2 * proxy.parameters["pairs"] / len(X)
        return (f"{len(history)} iterations, proxy {degree:.0f} neighbours; relative difference "
                f"{_relative(lam, ref):.1e}, backward error {be:.1e}; {where}")

    return run


if __name__ == "__main__":
    main({"burago + 50 eigs, shift-invert (default)": shift_invert_default,
          "burago + 50 eigs, proxy-preconditioned LOBPCG": proxy_lobpcg},
         ["20000", "100000"], packages=("spmorph", "numpy", "scipy", "pypardiso", "mkl"), repeat=1,
         title=f"{K} smallest pairs of the Burago operator (default rho): shift-invert, proxy-LOBPCG")
