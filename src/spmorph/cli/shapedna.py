"""``spmorph shapedna MESH...``: pairwise Shape-DNA distances."""

from __future__ import annotations

from pathlib import Path
from typing import cast

from ..descriptors import DISTANCES, SHAPE_DNA_MASS, distance_matrix, shape_dna
from ..operators import laplacian
from ..operators.base import LaplaceOperator
from ..spectral import eigs
from ._common import (
    Progress,
    add_operator_options,
    add_time_limit,
    check_file_output,
    check_operator_extras,
    check_pairs,
    describe_spectrum,
    help_formatter,
    operator_kwargs,
    positive_int,
    read_input,
    sidecar,
    write_table,
    zero_modes,
)

HELP = (
    "pairwise Shape-DNA distances (Reuter et al. 2006; cotan with their linear FEM mass by default) between "
    "meshes or point clouds, as a CSV table"
)
EXAMPLE = """examples:
  spmorph shapedna a.ply b.ply c.obj -k 30 --out distances.csv
  spmorph shapedna a.xyz b.xyz -k 20 --operator burago --out cloud-distances.csv
writes the table and, beside it, TABLE.json (operator, options, k, inputs, version)
"""


def register(sub) -> None:  # noqa: ANN001
    """Add the ``spmorph shapedna`` parser (its options and help) to the subparsers ``sub``."""
    p = sub.add_parser(
        "shapedna", help=HELP, description=HELP, epilog=EXAMPLE, formatter_class=help_formatter
    )
    p.add_argument("meshes", nargs="+", help="two or more mesh files (or point clouds: .xyz, .npy, --points)")
    p.add_argument("-k", type=positive_int, default=30, help="non-zero eigenvalues per mesh (default 30)")
    add_operator_options(p, points=True, mass=SHAPE_DNA_MASS)  # Reuter's Shape-DNA (and lapy's): linear FEM
    add_time_limit(p)
    p.add_argument("--metric", default="euclidean", choices=DISTANCES, help="distance between sequences")
    p.add_argument("--out", required=True, type=Path, help="CSV file to write (and OUT.json beside it)")
    p.add_argument("--force", action="store_true", help="replace OUT (and OUT.json) if they exist")
    p.set_defaults(run=run)


def run(args) -> int:  # noqa: ANN001
    """Run ``spmorph shapedna`` with the parsed ``args``; return the exit status (0 on success)."""
    if len(args.meshes) < 2:
        from ..errors import OptionError

        raise OptionError("give at least two meshes to compare")
    inputs = [Path(m) for m in args.meshes]
    for target in (args.out, sidecar(args.out)):
        check_file_output(target, inputs=inputs, force=args.force)
    options = operator_kwargs(args)
    check_operator_extras(args.operator, options)
    progress = Progress(len(args.meshes))
    dnas, used = [], ""
    for path in args.meshes:
        progress(f"spectrum of {path}")
        # the parser offers solvable methods only
        op = cast(LaplaceOperator, laplacian(read_input(path, args), args.operator, **options))
        zeros = zero_modes(op)  # one zero eigenvalue per part is dropped from the Shape-DNA
        check_pairs(args.k, args.k + zeros, op, path)
        spec = eigs(op, k=args.k + zeros, time_limit=args.time_limit)
        dnas.append(shape_dna(spec, k=args.k))
        used = describe_spectrum(spec)
    D = distance_matrix(dnas, metric=args.metric)
    names = [Path(m).name for m in args.meshes]
    write_table(
        args.out,
        ["mesh", *names],
        ([name, *map(float, row)] for name, row in zip(names, D, strict=True)),
        args,
        overwrite=args.force,
        operator=args.operator,
        options=options,
        k=args.k,
        metric=args.metric,
        normalization="area",
        inputs=[str(m) for m in args.meshes],
    )
    print(f"wrote {args.out}: {len(names)} x {len(names)} {args.metric} Shape-DNA distances "
          f"(k = {args.k}, {used})")
    return 0
