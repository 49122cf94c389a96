"""Symmetric face templates made asymmetric by p percent: eigenfunctions, scores, swaps, spectral index, baseline.

The face is a mesh file or a sample-data name (default: ``ict_face`` from
the sample data folder when it is there, otherwise a generated symmetric
face-like surface).  Templates are made exactly symmetric by averaging with
mirror images: the face alone, the face with generated variants of it (a
stand-in for the report's average of many scans), and spmorph's generated
face with its variants.  Then the left side grows by each asymmetry level
(plain scaling of its distances to the mid-sagittal plane, as the SP-MORPH
report's Fig. 8; --band smooths the midline); the study follows the
eigenfunctions on the template and on the deformed faces, their symmetry
scores and order swaps, the spectral asymmetry index and the classical
per-vertex baseline (Claes et al. 2011), runs the diffusion (heat) operator
beside cotan, and judges the report's claims in claims.csv.  It is meant
for open face scans: a closed or non-disk mesh gets a warning.
"""

from __future__ import annotations

import argparse
from pathlib import Path

from ..errors import OptionError
from ..operators import SOLVABLE_METHODS
from ..studies.symmetry import DEFAULT_LEVELS, DEFAULT_VARIANTS, symmetry_study
from ._common import add_input_format, comma_list, positive_int

NAME = "symmetry"
HELP = "symmetric face templates made asymmetric by p percent: eigenfunctions, swaps, spectral index, claims"
EXAMPLE = """example:
  spmorph study symmetry ict_face --levels 0,2,6,12,20 --out symmetry-study
  spmorph study symmetry scan.ply --operator heat --compare none --out symmetry-heat
"""


def configure(p: argparse.ArgumentParser) -> None:
    p.add_argument("face", nargs="?", default=None,
                   help="mesh file or sample-data name (default: ict_face, else a generated face)")
    p.add_argument("--levels", type=comma_list(float, what="percentages"), default=None, metavar="P,P,...",
                   help="asymmetry levels in percent, starting at 0 (default 0,2,6,12,20; --quick: 0,6,20)")
    p.add_argument("-k", type=positive_int, default=14, help="non-zero eigenfunctions (default 14; --quick: at most 6)")
    p.add_argument("--operator", default="cotan", choices=SOLVABLE_METHODS,
                   help="Laplace-Beltrami method (default cotan with mixed mass; heat)")
    p.add_argument("--compare", default="heat", choices=(*SOLVABLE_METHODS, "none"),
                   help="a second operator run beside it on the smallest template (default heat, the report's "
                   "diffusion operator; none skips it)")
    p.add_argument("--correspondence", default="closest", choices=("closest", "lscm", "resample"),
                   help="left-right correspondence used for the template (default closest; resample: "
                   "resample the face on a symmetric grid of its LSCM parameter domain first)")
    p.add_argument("--side", type=int, default=1, choices=(1, -1),
                   help="which side of the plane grows (default 1: +x, the subject's left)")
    p.add_argument("--band", type=float, default=None, metavar="F",
                   help="smooth the scaling over a band across the midline, F (in (0, 1]) times the largest plane "
                   "distance wide (default: none, plain scaling as the report)")
    p.add_argument("--variants", type=int, default=None, metavar="N",
                   help=f"generated variants averaged with each face into its main template (default "
                   f"{DEFAULT_VARIANTS}; --quick: 2; 0: the faces alone)")
    p.add_argument("--no-synthetic", action="store_true", help="leave out spmorph's generated face as a template")
    p.add_argument("--seed", type=int, default=0, help="seed of the generated variants (default 0)")
    add_input_format(p)


def inputs(args: argparse.Namespace) -> list[Path]:
    """The face file, if the argument names one (never inside an output folder that --force replaces)."""
    return [Path(args.face)] if args.face is not None and Path(args.face).exists() else []


def load_face(name: str | None, *, quick: bool = False, fmt: str | None = None):  # noqa: ANN201
    """(mesh, label) for a file path, a sample-data name, or None (the default face)."""
    from ..geometry import synthetic_face
    from ..io import datasets, read

    if name is None:
        if "ict_face" in datasets.available() and not quick:
            return datasets.load("ict_face"), "ict_face"
        if "mediapipe_face" in datasets.available() and quick:
            return datasets.load("mediapipe_face"), "mediapipe_face"
        r = 10 if quick else 48
        return synthetic_face(r, holes=True), f"synthetic_face({r}, holes=True) (no sample data)"
    if Path(name).exists():
        return read(name, format=fmt), Path(name).name  # type: ignore[arg-type]
    if name in datasets.names():
        return datasets.load(name), name
    raise OptionError(f"{name}: no such file, and not a sample-data name ({', '.join(datasets.names())})")


def run(args: argparse.Namespace, progress):  # noqa: ANN001, ANN201
    face, label = load_face(args.face, quick=args.quick, fmt=args.format)
    k = min(args.k, 6) if args.quick else args.k
    if args.levels is not None:
        levels = list(args.levels)
    else:
        levels = [0.0, 6.0, 20.0] if args.quick else list(DEFAULT_LEVELS)
    variants = args.variants if args.variants is not None else (2 if args.quick else DEFAULT_VARIANTS)
    return symmetry_study(face, face_name=label, levels=levels, k=k, operator=args.operator,
                          compare_operator=None if args.compare == "none" else args.compare,
                          correspondence=args.correspondence, side=args.side, band=args.band, variants=variants,
                          synthetic=not args.no_synthetic, synthetic_resolution=10 if args.quick else 32,
                          seed=args.seed,
                          cell_size=(120, 120) if args.quick else (220, 220), progress=progress)
