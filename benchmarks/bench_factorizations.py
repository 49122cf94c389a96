"""The parts of a shift-invert solve on icospheres: each factorization, one block solve, one SpMV.

For each icosphere level given (6 = 40,962, 7 = 163,842, 8 = 655,362
vertices; cotan + barycentric mass, ``L − σM`` at eigs' default shift) and
each factorization backend installed (PARDISO, CHOLMOD through cholespy):
the factorization's time beside its time-limit estimate (a probe of
``PROBE_SIZE`` unknowns extrapolated by the backend's growth), one solve of a
block of 6 right-hand sides (the block solver's step) and one SpMV with
``L``.  One BLAS (and MKL) thread; MKL is loaded before the limit is set.

    python benchmarks/bench_factorizations.py 6 7 8
"""

from __future__ import annotations

import sys
import time

import numpy as np
import scipy.sparse as sp
from threadpoolctl import threadpool_limits

import spmorph
from spmorph.spectral import factorizations
from spmorph.spectral.solvers import BLOCK, DEFAULT_SHIFT


def profile(level: int) -> None:
    L, M = spmorph.laplacian(spmorph.shapes.icosphere(level), mass="barycentric")
    n = L.shape[0]
    scale = float(np.mean(L.diagonal() / M.diagonal()))
    A = sp.csr_array(L + DEFAULT_SHIFT * scale * M)
    block = np.random.default_rng(0).standard_normal((n, BLOCK))
    start = time.perf_counter()
    for _ in range(20):
        L @ block[:, 0]
    spmv = (time.perf_counter() - start) / 20
    for name in ("pardiso", "cholespy"):
        backend = factorizations.FACTORIZATION_BACKENDS[name]
        if not backend.available:
            print(f"n={n:,} {name}: not installed ({backend.install})")
            continue
        estimate, how = factorizations.estimate_seconds(A, backend.build, backend.growth)
        start = time.perf_counter()
        solve = backend.build(A)
        seconds = time.perf_counter() - start
        start = time.perf_counter()
        for _ in range(5):
            solve(block)
        per_solve = (time.perf_counter() - start) / 5
        print(f"n={n:,} {name}: factorization {seconds:.2f} s (estimate {estimate:.2f} s: {how}); "
              f"one solve of {BLOCK} right-hand sides {per_solve:.3f} s; one SpMV {spmv * 1e3:.1f} ms",
              flush=True)
        del solve


if __name__ == "__main__":
    factorizations.FACTORIZATION_BACKENDS["pardiso"].available  # noqa: B018 - loads MKL before the limit
    with threadpool_limits(1, user_api="blas"):
        for arg in sys.argv[1:] or ["6", "7"]:
            profile(int(arg))
