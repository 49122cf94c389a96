"""Dyer, Zhang & Möller (2007): eigenvalues and eigenfunctions of mesh Laplacians under decimation and flips.

MESH arguments are mesh files or sample dataset names (spmorph.io.datasets);
without any, the study uses the sample meshes spot and bob (skipped, with a
note, when the data folder is absent) and an icosphere of 2,562 vertices.
Each mesh is decimated by quadric error and by random vertex removal to the
given fractions of its vertices (each directly from the input) and has edges
flipped at random on its own vertex set (the paper's test by default: nearly
coplanar faces, and a new edge that subtends no angle above 150 degrees).
Beside them, independent unit spheres (icospheres, Fibonacci and random
samplings of 642 to 16,000 vertices) are measured against a 40,962-vertex
icosphere.  Every operator's first k non-zero eigenvalues (normalized by
1ᵀM1) are compared with the reference mesh's, and so are its eigenfunctions
(principal angles, order swaps, sign flips) and the spectral coefficients of
the vertex coordinates.  An ellipsoid family (major semi-axis 1.59 to 1.65,
others 0.5 and 0.7) shows an eigenfunction order swap.  The paper's claims
are judged per mesh and per decimation method in claims.csv.
"""

from __future__ import annotations

import argparse
from dataclasses import replace
from pathlib import Path

from ..errors import DataNotFoundError
from ..geometry import TriMesh, shapes
from ..geometry.edits import FLIP_CRITERIA
from ..operators import SOLVABLE_METHODS
from ..studies import StudyResult
from ..studies.robustness import DEFAULT_OPERATORS, FAMILIES, OPERATORS, RobustnessConfig, robustness_study
from ._common import add_input_format, comma_list, positive_int

NAME = "robustness"
HELP = "spectral robustness of mesh Laplacians under decimation and edge flips (Dyer, Zhang & Möller 2007)"
EXAMPLE = """examples:
  spmorph study robustness --out robustness-study
  spmorph study robustness spot.obj --operators bary-cot,kirchhoff --families flips --out flips
  spmorph study robustness --quick --out quick"""

DEFAULT_DATASETS = ("spot", "bob")
#: The study's named operators, then every other method that has a spectrum.
OPERATOR_CHOICES = tuple(OPERATORS) + tuple(m for m in SOLVABLE_METHODS if m not in OPERATORS)


def configure(p: argparse.ArgumentParser) -> None:
    p.add_argument("meshes", nargs="*", metavar="MESH",
                   help="mesh files or sample dataset names (default: spot, bob and an icosphere)")
    p.add_argument("--operators", type=comma_list(choices=OPERATOR_CHOICES, what="operators"),
                   default=",".join(DEFAULT_OPERATORS), metavar="OP,OP,...",
                   help="comma-separated: kirchhoff, tutte, sym-cot, bary-cot, fem, mixed-cot, or any method "
                        "of 'spmorph operators' that has a spectrum (default: the first six)")
    p.add_argument("--families", type=comma_list(choices=FAMILIES, what="families"),
                   default=",".join(FAMILIES), metavar="F,F,...",
                   help=f"comma-separated mesh families of {', '.join(FAMILIES)} (default: all)")
    p.add_argument("--fractions", type=comma_list(float, what="numbers"), default=None, metavar="F,F,...",
                   help="decimation targets as fractions of the vertex count (default 0.8,0.6,0.45,0.3,0.2)")
    p.add_argument("--flips", type=comma_list(float, what="numbers"), default=None, metavar="F,F,...",
                   help="edge-flip snapshots as fractions of the edge count (default 0.01,0.03,0.1,0.2)")
    p.add_argument("-k", type=positive_int, default=None, help="non-zero eigenvalues compared (default 50)")
    p.add_argument("--normal-threshold", type=float, default=0.95,
                   help="flip an edge only if its faces' normals have a dot product above this "
                        "(default 0.95)")
    p.add_argument("--flip-criterion", choices=FLIP_CRITERIA, default="subtended",
                   help="the angle test of a flip: subtended (the paper's: the new edge subtends at most "
                        "--max-subtended-angle) or min-angle (every new angle at least --min-angle); default "
                        "subtended")
    p.add_argument("--max-subtended-angle", type=float, default=150.0,
                   help="largest angle (degrees) the new edge may subtend, for --flip-criterion subtended "
                        "(default 150)")
    p.add_argument("--min-angle", type=float, default=2.0,
                   help="smallest angle (degrees) a flip may create, for --flip-criterion min-angle (default "
                        "2)")
    p.add_argument("--no-sphere", action="store_true", help="leave out the generated icosphere")
    p.add_argument("--no-sphere-family", action="store_true",
                   help="leave out the family of independent spheres (icospheres, Fibonacci and random "
                        "samplings)")
    p.add_argument("--no-ellipsoids", action="store_true", help="leave out the ellipsoid family")
    p.add_argument("--seed", type=int, default=0, help="random seed (default 0)")
    add_input_format(p)


def inputs(args: argparse.Namespace) -> list[Path]:
    """The mesh files among the arguments (never inside an output folder that --force replaces)."""
    return [Path(m) for m in args.meshes if Path(m).exists()]


def _load(spec: str, fmt: str | None = None) -> tuple[str, TriMesh]:
    from ..io import datasets, read

    path = Path(spec)
    if path.exists():
        return path.stem, read(path, format=fmt)  # type: ignore[arg-type]
    return spec, datasets.load(spec)


def run(args: argparse.Namespace, progress) -> StudyResult:  # noqa: ANN001
    notes: list[str] = []
    meshes: list[tuple[str, TriMesh]] = [_load(m, args.format) for m in args.meshes]
    cfg = RobustnessConfig.quick_config(args.seed) if args.quick else RobustnessConfig(seed=args.seed)
    if not args.meshes:
        if not args.quick:
            for name in DEFAULT_DATASETS:
                try:
                    meshes.append((name, _load(name)[1]))
                except DataNotFoundError as exc:
                    notes.append(f"sample mesh {name} skipped: {exc}")
        if not args.no_sphere:
            meshes.append(("icosphere", shapes.icosphere(3 if args.quick else 4)))
    changes: dict[str, object] = {
        "operators": tuple(args.operators), "families": tuple(args.families),
        "normal_threshold": args.normal_threshold, "flip_criterion": args.flip_criterion,
        "max_subtended_angle": args.max_subtended_angle, "min_angle": args.min_angle}
    if args.fractions is not None:
        changes["fractions"] = tuple(args.fractions)
    if args.flips is not None:
        changes["flip_fractions"] = tuple(args.flips)
    if args.k is not None:
        changes["k"] = args.k
    if args.no_sphere_family:
        changes["spheres"] = ()
    if args.no_ellipsoids:
        changes["ellipsoid_axes"] = ()
    result = robustness_study(meshes, replace(cfg, **changes), progress=progress)  # type: ignore[arg-type]
    if not notes:
        return result
    report = result.report + "\n\n## Skipped inputs\n\n" + "\n".join(f"- {n}" for n in notes) + "\n"
    return StudyResult(result.name, result.tables, result.figures, report,
                       {**dict(result.parameters), "skipped": notes}, claims=result.claims)
