"""``spmorph spectrum MESH``: the k smallest eigenpairs, as CSV and .npz."""

from __future__ import annotations

from pathlib import Path
from typing import cast

from .._files import atomic_folder
from ..operators import laplacian
from ..operators.base import LaplaceOperator
from ..spectral import eigs
from ..spectral.spectrum import NORMALIZATIONS
from ._common import (
    Progress,
    add_deprecated_alias,
    add_operator_options,
    add_time_limit,
    check_folder_output,
    check_operator_extras,
    check_pairs,
    describe_spectrum,
    help_formatter,
    make_parents,
    operator_kwargs,
    positive_int,
    provenance,
    read_input,
    size_of,
    solver_summary,
    write_csv,
    write_json,
)

HELP = "the k smallest Laplace-Beltrami eigenpairs of a mesh or point cloud (eigenvalues CSV + Spectrum .npz)"
EXAMPLE = """examples:
  spmorph spectrum face.ply -k 50 --operator cotan --mass mixed --normalization area --out face-spectrum
  spmorph spectrum points.xyz -k 20 --operator burago --out cloud-spectrum
writes DIR/eigenvalues.csv, DIR/spectrum.npz and DIR/provenance.json (operator, options, k, version)
"""


def register(sub) -> None:  # noqa: ANN001
    """Add the ``spmorph spectrum`` parser (its options and help) to the subparsers ``sub``."""
    p = sub.add_parser(
        "spectrum", help=HELP, description=HELP, epilog=EXAMPLE, formatter_class=help_formatter
    )
    p.add_argument("mesh", help="mesh file, or a point cloud (.xyz, .npy, or any with --points)")
    p.add_argument("-k", type=positive_int, default=50, help="number of eigenpairs (default 50)")
    add_operator_options(p, points=True)
    add_time_limit(p)
    p.add_argument("--normalization", default="none", choices=NORMALIZATIONS,
                   help="also list eigenvalues normalized this way (mass or area: times 1'M1; first: "
                        "over the first non-zero one)")
    add_deprecated_alias(p, "--normalize", "--normalization")
    p.add_argument("--out", required=True, type=Path, help="output folder (created; refused if not empty)")
    p.add_argument("--force", action="store_true", help="replace a non-empty output folder as a whole")
    p.set_defaults(run=run)


def run(args) -> int:  # noqa: ANN001
    """Run ``spmorph spectrum`` with the parsed ``args``; return the exit status (0 on success)."""
    out: Path = args.out
    check_folder_output(out, inputs=[Path(args.mesh)], force=args.force)
    options = operator_kwargs(args)
    check_operator_extras(args.operator, options)
    progress = Progress(3)
    progress(f"reading {args.mesh}")
    geometry = read_input(args.mesh, args)
    progress(f"{args.operator} operator on {size_of(geometry)}")
    # the parser offers solvable methods only
    op = cast(LaplaceOperator, laplacian(geometry, args.operator, **options))
    check_pairs(args.k, args.k, op, args.mesh)
    progress(f"{args.k} eigenpairs")
    spec = eigs(op, k=args.k, time_limit=args.time_limit)
    normalized = spec.normalized(args.normalization)
    with atomic_folder(make_parents(out), overwrite=args.force) as staging:
        write_csv(
            staging / "eigenvalues.csv",
            ["index", "eigenvalue", f"normalized_{args.normalization}"],
            (
                (i, float(a), float(b))
                for i, (a, b) in enumerate(zip(spec.eigenvalues, normalized, strict=True))
            ),
        )
        spec.save(staging / "spectrum.npz")
        write_json(staging / "provenance.json", provenance(
            args, operator=spec.operator, options=dict(spec.parameters), k=args.k,
            normalization=args.normalization, inputs=[str(args.mesh)],
            tables={"eigenvalues.csv": "index, eigenvalue, normalized eigenvalue"}))
    lam = spec.eigenvalues
    print(f"{args.mesh}: {spec.k} eigenvalues {lam[0]:.4g}..{lam[-1]:.4g} of {describe_spectrum(spec)} "
          f"({solver_summary(spec)}) -> {out}/")
    return 0
