"""Point-cloud Laplacian and its 50 smallest eigenpairs, spmorph's burago beside robust-laplacian.

Target: 100,000 uniform random points on the unit sphere, graph
Laplacian plus the 50 smallest eigenpairs under 20 s and 4 GB on two cores.
Each timed call builds the operator from the points (KD-tree pairs, the local
Voronoi measure) and solves; the note gives the worst relative error of the
49 non-zero eigenvalues against l(l+1) (l = 1..6 and the first of l = 7).  robust-laplacian's
``point_cloud_laplacian`` (tufted intrinsic Delaunay of local triangulations,
Sharp & Crane 2020) gets the same points and the same eigensolver.

Target (spectra at scale): the default-ρ case at most 2.5x the time of the
163,842-vertex icosphere's cotan Laplacian (barycentric mass) + 50 pairs,
assembly included, in the same run (the icosphere case ignores the size), and
at least 3x faster than the CHOLMOD (cholespy) path; ``eigs`` takes PARDISO
first when pypardiso is installed.  One BLAS (and MKL) thread.

    python benchmarks/bench_pointcloud.py [--size 20000 --size 100000]

A million points (85 neighbours a point; about 12 GiB, 10 minutes)::

    SPMORPH_MAX_BYTES=16000000000 python benchmarks/bench_pointcloud.py --size 1000000 \
        --only "spmorph burago (85 neighbours) + 50 eigs" --repeat 1
"""

from __future__ import annotations

import math
import os
import time

import numpy as np
from _harness import main

K = 50


def _points(size: str):
    from spmorph.geometry import sphere_points

    return sphere_points(int(size), rng=0)


def _timed(work):  # noqa: ANN001, ANN202
    """``work`` with the process's CPU seconds and the load average appended to its note.

    The machine is shared, so the CPU seconds are the steadier figure.
    """

    def run() -> str:
        cpu = time.process_time()
        note = work()
        return f"{note}; cpu {time.process_time() - cpu:.1f} s; load {os.getloadavg()[0]:.1f}"

    return run


def _note(spec, extra: str = "") -> str:
    import spmorph

    exact = spmorph.shapes.sphere_spectrum(K)[1:]
    err = float(np.abs(spec.eigenvalues[1:] / exact - 1).max())
    s = spec.solver
    return f"{extra}worst error of 49 {100 * err:.1f} %, {s.solver}, {s.factorization}"


def _burago(size: str, factorization: str = "auto", **options):
    import spmorph

    X = _points(size)

    def run():
        op = spmorph.laplacian(spmorph.PointCloud(X), "burago", **options)
        spec = spmorph.eigs(op, K, factorization=factorization, blas_threads=1)
        degree = 2 * op.parameters["pairs"] / len(X)
        return _note(spec, f"rho {op.parameters['rho']:.3f}, mean degree {degree:.0f}, ")

    return _timed(run)


def burago_default(size: str):
    return _burago(size)


def burago_default_cholespy(size: str):
    return _burago(size, "cholespy")


def icosphere_reference(size: str):  # noqa: ARG001 - the same mesh at every size, for the ratio
    import spmorph

    mesh = spmorph.shapes.icosphere(7)

    def run():
        op = spmorph.laplacian(mesh, mass="barycentric")
        spec = spmorph.eigs(op, K, blas_threads=1)
        return (f"163,842 vertices, cotan + barycentric assembly included, {spec.solver.solver}, "
                f"{spec.solver.factorization}")

    return _timed(run)


def burago_rho_003(size: str):
    return _burago(size, rho=0.03)


def burago_85_neighbours(size: str):
    """ρ for 85 neighbours a point at any size (N ρ² / 4 on the unit sphere): the default's degree at 100,000.

    At 1,000,000 points the default ρ gives about 180 neighbours, whose factor does not fit in 24 GB;
    this case does, with ``SPMORPH_MAX_BYTES`` raised above the 4 GiB default for the neighbour pairs.
    """
    return _burago(size, rho=2.0 * math.sqrt(85.0 / int(size)))


def burago_graph_only(size: str):
    import spmorph

    X = _points(size)

    def run():
        op = spmorph.laplacian(spmorph.PointCloud(X), "burago")
        return f"operator only (KD-tree + local Voronoi measure), rho {op.parameters['rho']:.3f}"

    return _timed(run)


def robust_laplacian_eigs(size: str):
    import robust_laplacian

    import spmorph
    from spmorph.operators import LaplaceOperator

    X = _points(size)

    def run():
        L, M = robust_laplacian.point_cloud_laplacian(X)
        spec = spmorph.eigs(LaplaceOperator(L, M, "robust-laplacian"), K, blas_threads=1)
        return _note(spec, "point_cloud_laplacian, ")

    return run


if __name__ == "__main__":
    main({"spmorph burago (default rho) + 50 eigs": burago_default,
          "spmorph burago (default rho) + 50 eigs, cholespy": burago_default_cholespy,
          "icosphere(7) cotan + 50 eigs": icosphere_reference,
          "spmorph burago (rho 0.03) + 50 eigs": burago_rho_003,
          "spmorph burago (85 neighbours) + 50 eigs": burago_85_neighbours,
          "spmorph burago operator only": burago_graph_only,
          "robust-laplacian + spmorph eigs": robust_laplacian_eigs},
         ["20000", "100000"],
         packages=("spmorph", "numpy", "scipy", "cholespy", "pypardiso", "mkl", "robust-laplacian"), repeat=1,
         title=f"point-cloud Laplacian + {K} smallest eigenpairs, uniform random points on the unit sphere")
