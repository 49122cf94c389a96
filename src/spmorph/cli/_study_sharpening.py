"""Afrose & Shen (2016): mesh colour sharpening with five Laplace-Beltrami discretizations.

A red/blue checkered cube (generated) and Spot's piecewise-constant patches
(spot_vertex_colors.ply) are blurred by neighbour averaging and sharpened
back by pinkall, meyer, mayer, desbrun1, desbrun2 (and the paper's printed
forms: Meyer with the pure Voronoi area, Desbrun-2 with |f_j - f_i|) over a
sweep of strengths that extends itself while the best strength sits at an
end.  The textures of Spot and the ogre are baked into vertex colours on the
mesh and its midpoint subdivisions and compared with the texture itself,
before and after sharpening (the paper's figure 7).  An image seen as a grid
mesh is sharpened by the five operators beside Pillow's unsharp mask and the
paper's image Laplacian (figures 1-2).  The ogre and Bob are rendered before
and after in close-ups, and every method is timed on every mesh (Table 1).
The paper's claims are judged in claims.csv.  Without the sample data folder
the study runs on the cube and a synthetic image and says what it skipped.
"""

from __future__ import annotations

import argparse
from dataclasses import replace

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
                   help="initial strengths swept (default: 23 values from 0.005 to 10, log-spaced; extended "
                        "past an end while the best strength sits there)")
    p.add_argument("--cube-n", type=positive_int, default=None,
                   help="cube subdivisions per edge (default 24)")
    p.add_argument("--squares", type=positive_int, default=4,
                   help="checker squares per cube edge (default 4)")
    p.add_argument("--blur-iterations", type=int, default=1, help="neighbour-averaging passes (default 1)")
    p.add_argument("--space", choices=("srgb", "linear"), default="srgb",
                   help="sharpen the stored sRGB values or linear light (default srgb)")
    p.add_argument("--repeats", type=positive_int, default=None,
                   help="timing repeats per method and mesh (default 5)")
    p.add_argument("--image", default=None, metavar="NAME",
                   help="image of the grid-mesh experiment: a textured sample mesh (spot, ogre, bob) or "
                        "'synthetic' (default ogre)")
    p.add_argument("--seed", type=int, default=0, help="seed of the surface samples (default 0)")


def run(args: argparse.Namespace, progress) -> StudyResult:  # noqa: ANN001
    cfg = SharpeningConfig.quick_config(args.seed) if args.quick else SharpeningConfig(seed=args.seed)
    changes: dict[str, object] = {"cube_squares": args.squares, "blur_iterations": args.blur_iterations,
                                  "space": args.space}
    for key, value in (("strengths", args.strengths), ("cube_n", args.cube_n),
                       ("timing_repeats", args.repeats), ("image", args.image)):
        if value is not None:
            changes[key] = tuple(value) if isinstance(value, list) else value
    return sharpening_study(replace(cfg, **changes), progress=progress)  # type: ignore[arg-type]
