"""Symmetric face templates made asymmetric by p percent: eigenfunctions, swaps, spectral index, baseline.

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
from dataclasses import replace
from pathlib import Path

from .._typing import ProgressCallback
from ..applications.symmetry import DEFAULT_K
from ..errors import OptionError
from ..geometry import TriMesh
from ..io import MeshFormat
from ..operators import SOLVABLE_METHODS
from ..studies import StudyResult
from ..studies.symmetry import (
    DEFAULT_LEVELS,
    DEFAULT_VARIANTS,
    STUDY_CORRESPONDENCES,
    SymmetryConfig,
    symmetry_study,
)
from ._common import add_input_format, comma_list, positive_int

NAME = "symmetry"
HELP = "symmetric face templates made asymmetric by p percent: eigenfunctions, swaps, spectral index, claims"
EXAMPLE = """example:
  spmorph study symmetry ict_face --levels 0,2,6,12,20 --out symmetry-study
  spmorph study symmetry scan.ply --operator heat --compare none --out symmetry-heat
"""


def _listed(levels: tuple[float, ...]) -> str:
    return ",".join(f"{p:g}" for p in levels)


def configure(p: argparse.ArgumentParser) -> None:
    """Add the study's arguments.

    Parameters
    ----------
    p : argparse.ArgumentParser
        The parser of ``spmorph study symmetry``.
    """
    p.add_argument("face", nargs="?", default=None,
                   help="mesh file or sample-data name (default: ict_face, else a generated face)")
    p.add_argument("--levels", type=comma_list(float, what="percentages"), default=None, metavar="P,P,...",
                   help=f"asymmetry levels in percent, starting at 0 (default {_listed(DEFAULT_LEVELS)}; "
                   f"--quick: {_listed(SymmetryConfig.quick_config().levels)})")
    p.add_argument("-k", type=positive_int, default=DEFAULT_K,
                   help=f"non-zero eigenfunctions (default {DEFAULT_K}; --quick: at most 6)")
    p.add_argument("--operator", default="cotan", choices=SOLVABLE_METHODS,
                   help="Laplace-Beltrami method (default cotan with mixed mass; heat)")
    p.add_argument("--compare", default="heat", choices=(*SOLVABLE_METHODS, "none"),
                   help="a second operator run beside it on the smallest template (default heat, the "
                   "report's diffusion operator; none skips it)")
    p.add_argument("--correspondence", default="closest", choices=STUDY_CORRESPONDENCES,
                   help="left-right correspondence used for the template (default closest; resample: "
                   "resample the face on a symmetric grid of its LSCM parameter domain first)")
    p.add_argument("--side", type=int, default=1, choices=(1, -1),
                   help="which side of the plane grows (default 1: +x, the subject's left)")
    p.add_argument("--band", type=float, default=None, metavar="F",
                   help="smooth the scaling over a band across the midline, F (in (0, 1]) times the largest "
                   "plane distance wide (default: none, plain scaling as the report)")
    p.add_argument("--variants", type=int, default=None, metavar="N",
                   help=f"generated variants averaged with each face into its main template (default "
                   f"{DEFAULT_VARIANTS}; --quick: 2; 0: the faces alone)")
    p.add_argument("--no-synthetic", action="store_true",
                   help="leave out spmorph's generated face as a template")
    p.add_argument("--seed", type=int, default=0, help="seed of the generated variants (default 0)")
    add_input_format(p)


def inputs(args: argparse.Namespace) -> list[Path]:
    """The face file, if the argument names one (never inside an output folder that --force replaces).

    Parameters
    ----------
    args : argparse.Namespace
        The parsed arguments.

    Returns
    -------
    list of Path
        The face file, or nothing for a sample-data name or the default face.
    """
    return [Path(args.face)] if args.face is not None and Path(args.face).exists() else []


def load_face(name: str | None, *, quick: bool = False, fmt: MeshFormat | None = None) -> tuple[TriMesh, str]:
    """The face to study and its label in the report.

    Parameters
    ----------
    name : str or None
        A file path, a sample-data name, or None: the ICT face of the sample
        data (the MediaPipe face with ``quick``), else a generated face.
    quick : bool
        For ``--quick``: the smaller sample face, or a coarser generated one.
    fmt : str, optional
        The file's format (``--format``); default from its suffix.

    Returns
    -------
    mesh : TriMesh
    label : str
        The file name, the sample-data name, or how the face was generated.

    Raises
    ------
    OptionError
        When ``name`` is neither a file nor a sample-data name.
    """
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
        return read(name, format=fmt), Path(name).name
    if name in datasets.names():
        return datasets.load(name), name
    raise OptionError(f"{name}: no such file, and not a sample-data name ({', '.join(datasets.names())})")


def run(args: argparse.Namespace, progress: ProgressCallback) -> StudyResult:
    """Run the study the parsed arguments describe.

    Parameters
    ----------
    args : argparse.Namespace
        As :func:`configure` defines them, with ``quick`` and ``format``.
    progress : callable
        ``progress(done, total, message)``.

    Returns
    -------
    StudyResult
    """
    face, label = load_face(args.face, quick=args.quick, fmt=args.format)
    cfg = SymmetryConfig.quick_config(seed=args.seed) if args.quick else SymmetryConfig(seed=args.seed)
    cfg = replace(
        cfg,
        levels=tuple(args.levels) if args.levels is not None else cfg.levels,
        k=min(args.k, cfg.k) if args.quick else args.k,
        operator=args.operator,
        compare_operator=None if args.compare == "none" else args.compare,
        correspondence=args.correspondence,
        side=args.side,
        band=args.band,
        variants=args.variants if args.variants is not None else cfg.variants,
        synthetic=not args.no_synthetic,
    )
    return symmetry_study(face, cfg, face_name=label, progress=progress)
