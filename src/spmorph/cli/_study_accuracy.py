"""Accuracy of cotan and heat-kernel Laplacians on the sphere (the SP-MORPH report's comparisons and beyond).

Applies cotan (mixed mass), heat and heat-voronoi (Belkin, Sun & Wang 2008)
to f = x² (exact Δf = 2 − 6x²) and to the harmonic Y_3^1 on latitude-
longitude, icosphere, Fibonacci and random unit spheres of about 8000
points, over a log range of h; sweeps the density (1,000 to 32,000 points)
for the optimal h against the mean edge length and the convergence rates;
compares eigenvalues with l(l+1), Euclidean with geodesic kernels, and the
curvature estimates with the exact ones on spheres, an ellipsoid and a
torus.  The default run takes about 3 minutes on two cores.  The geodesic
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
HELP = "accuracy of cotan and heat-kernel Laplacians on spheres: errors vs h, density, eigenvalues, curvature"
EXAMPLE = """examples:
  spmorph study accuracy --out accuracy-study
  spmorph study accuracy --sizes 1000,4000,16000,64000 --out accuracy-64k
  spmorph study accuracy --quick --out quick"""

GEODESIC_SKIPPED = ('the comparison of Euclidean with heat-method geodesic and great-circle distances in the kernel '
                    '(it needs potpourri3d: pip install "spmorph[geodesic]")')


def configure(p: argparse.ArgumentParser) -> None:
    p.add_argument("--points", type=positive_int, default=None, help="points of each main sphere (default 8000)")
    p.add_argument("--sizes", type=comma_list(positive_int, what="point counts"), default=None, metavar="N,N,...",
                   help="point counts of the density sweep (default 1000,2000,4000,8000,16000,32000)")
    p.add_argument("--h-factors", type=comma_list(float, what="numbers"), default=None, metavar="F,F,...",
                   help="h as multiples of the squared mean edge length (default 0.25,0.5,...,16)")
    p.add_argument("--seed", type=int, default=0, help="seed of the random spheres (default 0)")


def run(args: argparse.Namespace, progress) -> StudyResult:  # noqa: ANN001
    cfg = AccuracyConfig.quick_config(args.seed) if args.quick else AccuracyConfig(seed=args.seed)
    changes = {k: v for k, v in (("n_points", args.points), ("sizes", args.sizes), ("h_factors", args.h_factors))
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
                       {**dict(result.parameters), "left_out": [GEODESIC_SKIPPED]})
