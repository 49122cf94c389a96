"""Accuracy of cotan and heat-kernel Laplacians on the sphere: the SP-MORPH report's claims, one by one.

Applies cotan (mixed mass), heat and heat-voronoi (Belkin, Sun & Wang 2008)
to f = x² (exact Δf = 2 − 6x²) and to the harmonic Y_3^1 on spheres of
about 8000 points: the report's latitude-longitude points triangulated by
their convex hull (latlon, spherical Delaunay) and by the grid (latlon-grid),
an icosahedral geodesic sphere, Fibonacci points and random points, over a
log range of h; sweeps the density (500 to 8000 points) for the optimal h
and the convergence rates; spreads the vertex valences of one point set by
edge flips; times the heat operator against h; compares eigenvalues with
l(l+1), Euclidean with geodesic kernels, curvature estimates with the exact
ones, and higher-order finite elements.  Every claim of the report these
numbers touch is judged in claims.csv, at the top of report.md.  The
default run takes about 2 to 3 minutes on two cores.  The geodesic
comparison needs potpourri3d (pip install "spmorph[geodesic]"); without it
the study runs the rest and its report says what it left out.
"""

from __future__ import annotations

import argparse
from dataclasses import replace

from .._optional import available
from ..studies import StudyResult
from ..studies.accuracy import AccuracyConfig, accuracy_study
from ._common import comma_list, positive_int

NAME = "accuracy"
HELP = "accuracy of cotan and heat-kernel Laplacians on spheres, with the SP-MORPH report's claims judged"
EXAMPLE = """examples:
  spmorph study accuracy --out accuracy-study
  spmorph study accuracy --sizes 1000,4000,16000,32000 --out accuracy-32k
  spmorph study accuracy --quick --out quick"""

GEODESIC_SKIPPED = ('the comparison of Euclidean with heat-method geodesic and great-circle distances in the '
                    'kernel (it needs potpourri3d: pip install "spmorph[geodesic]")')


def configure(p: argparse.ArgumentParser) -> None:
    p.add_argument("--points", type=positive_int, default=None,
                   help="points of each main sphere (default 8000)")
    p.add_argument("--sizes", type=comma_list(positive_int, what="point counts"), default=None,
                   metavar="N,N,...",
                   help="point counts of the density sweep (default 500,1000,2000,4000,8000)")
    p.add_argument("--h-factors", type=comma_list(float, what="numbers"), default=None, metavar="F,F,...",
                   help="h as multiples of the squared mean edge length (default 0.25,0.5,1,2,4,8)")
    p.add_argument("--seed", type=int, default=0, help="seed of the random spheres (default 0)")


def run(args: argparse.Namespace, progress) -> StudyResult:  # noqa: ANN001
    cfg = AccuracyConfig.quick_config(args.seed) if args.quick else AccuracyConfig(seed=args.seed)
    changes = {k: v
               for k, v in (("n_points", args.points), ("sizes", args.sizes), ("h_factors", args.h_factors))
               if v is not None}
    geodesic = available("potpourri3d")
    if not geodesic:
        changes["geodesic_points"] = 0
    if changes:
        cfg = replace(cfg, **changes)
    result = accuracy_study(cfg, progress=progress)
    if geodesic:
        return result
    report = result.report.rstrip("\n") + f"\n\n## Left out\n\n- {GEODESIC_SKIPPED}.\n"
    return StudyResult(result.name, result.tables, result.figures, report,
                       {**dict(result.parameters), "left_out": [GEODESIC_SKIPPED]}, result.claims)
