"""Afrose & Shen (2016): mesh colour sharpening with five Laplace–Beltrami discretizations.

A red/blue checkered cube (generated) and Spot's piecewise-constant patches
(spot_vertex_colors.ply) are blurred by neighbour averaging and sharpened
back by pinkall, meyer, mayer, desbrun1, desbrun2 (and the paper's printed
|f_j - f_i| form of desbrun2) over a sweep of strengths: RMSE, PSNR and
contrast across colour borders before and after, and the best strength per
method.  The ogre and Bob are rendered before and after each method, and
every method is timed on every mesh.  Without the sample data folder the
study runs on the cube alone and says what it skipped.
"""

from __future__ import annotations

import argparse

from ..studies import StudyResult
from ..studies.sharpening import SharpeningConfig, sharpening_study
from ._common import comma_list, positive_int

NAME = "sharpening"
HELP = "mesh colour sharpening with five Laplace-Beltrami discretizations (Afrose & Shen 2016)"
EXAMPLE = """examples:
  spmorph study sharpening --out sharpening-study
  spmorph study sharpening --space linear --blur-iterations 2 --out sharpening-linear
  spmorph study sharpening --quick --out quick"""


def configure(p: argparse.ArgumentParser) -> None:
    p.add_argument("--strengths", type=comma_list(float, what="numbers"), default=None, metavar="S,S,...",
                   help="strengths swept (default: 23 values from 0.005 to 10, log-spaced)")
    p.add_argument("--cube-n", type=positive_int, default=None, help="cube subdivisions per edge (default 24)")
    p.add_argument("--squares", type=positive_int, default=4, help="checker squares per cube edge (default 4)")
    p.add_argument("--blur-iterations", type=int, default=1, help="neighbour-averaging passes (default 1)")
    p.add_argument("--space", choices=("srgb", "linear"), default="srgb",
                   help="sharpen the stored sRGB values or linear light (default srgb)")
    p.add_argument("--repeats", type=positive_int, default=None, help="timing repeats per method and mesh (default 5)")


def run(args: argparse.Namespace, progress) -> StudyResult:  # noqa: ANN001
    defaults = SharpeningConfig()
    if args.quick:
        cfg = SharpeningConfig(strengths=(0.01, 0.05, 0.2, 1.0, 4.0), cube_n=12, cube_squares=args.squares,
                               blur_iterations=args.blur_iterations, space=args.space, timing_repeats=1,
                               cell_size=(160, 160), quick=True)
    else:
        cfg = SharpeningConfig(cube_n=defaults.cube_n, cube_squares=args.squares,
                               blur_iterations=args.blur_iterations, space=args.space)
    changes = {}
    if args.strengths is not None:
        changes["strengths"] = args.strengths
    if args.cube_n is not None:
        changes["cube_n"] = args.cube_n
    if args.repeats is not None:
        changes["timing_repeats"] = args.repeats
    if changes:
        cfg = SharpeningConfig(**{**cfg.__dict__, **changes})
    return sharpening_study(cfg, progress=progress)
