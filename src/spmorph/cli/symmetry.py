"""``spmorph symmetry FACE... --out table.csv``: spectral asymmetry index and classical baseline per scan."""

from __future__ import annotations

import argparse
from pathlib import Path

from ..applications.symmetry import DEFAULT_K, analyze_symmetry
from ._common import (
    Progress,
    add_operator_options,
    add_time_limit,
    check_file_output,
    check_operator_extras,
    describe_spectrum,
    help_formatter,
    operator_kwargs,
    positive_int,
    read_mesh,
    sidecar,
    write_table,
)

HELP = "spectral asymmetry index and classical per-vertex asymmetry (Claes et al. 2011) of face scans, as CSV"
EXAMPLE = """example:
  spmorph symmetry scan1.ply scan2.obj -k 14 --out asymmetry.csv
writes the table and, beside it, TABLE.json (operator, options, k, correspondence, version)
"""

HEADER = ["mesh", "n_vertices", "spectral_asymmetry_index", "baseline_rms", "baseline_mean", "baseline_max",
          "plane_normal_x", "plane_normal_y", "plane_normal_z", "plane_offset", "plane_residual", "seconds"]


def register(sub) -> None:  # noqa: ANN001
    """Add the ``spmorph symmetry`` parser (its options and help) to the subparsers ``sub``."""
    p = sub.add_parser(
        "symmetry", help=HELP, description=HELP, epilog=EXAMPLE, formatter_class=help_formatter
    )
    p.add_argument("meshes", nargs="+", help="face meshes (open scans, disk-like with holes allowed, "
                   "roughly bilaterally symmetric; a closed or non-disk mesh gets a warning)")
    p.add_argument("-k", type=positive_int, default=DEFAULT_K,
                   help=f"non-zero eigenfunctions in the index (default {DEFAULT_K})")
    add_operator_options(p)
    add_time_limit(p)
    p.add_argument("--correspondence", default="closest", choices=("closest", "lscm"),
                   help="left-right correspondence (default closest: mirrored closest points)")
    p.add_argument("--out", required=True, type=Path, help="CSV file to write (and OUT.json beside it)")
    p.add_argument("--force", action="store_true", help="replace OUT (and OUT.json) if they exist")
    p.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    """Run ``spmorph symmetry`` with the parsed ``args``; return the exit status (0 on success)."""
    inputs = [Path(m) for m in args.meshes]
    for target in (args.out, sidecar(args.out)):
        check_file_output(target, inputs=inputs, force=args.force)
    options = operator_kwargs(args)
    check_operator_extras(args.operator, options)
    progress = Progress(len(args.meshes))
    rows, used = [], ""
    for path in args.meshes:
        progress(f"symmetry of {path}")
        mesh = read_mesh(path, args)
        a = analyze_symmetry(mesh, correspondence=args.correspondence, operator=args.operator, k=args.k,
                             operator_options=options, time_limit=args.time_limit, name=str(path))
        used = describe_spectrum(a.spectrum)
        rows.append([Path(path).name, mesh.n_vertices, a.index, a.baseline.rms, a.baseline.mean,
                     a.baseline.max, *map(float, a.plane.normal), a.plane.offset, a.plane.residual,
                     a.seconds])
    write_table(args.out, HEADER, rows, args, overwrite=args.force, operator=args.operator,
                options=options, k=args.k, correspondence=args.correspondence,
                inputs=[str(m) for m in args.meshes])
    print(f"wrote {args.out}: spectral asymmetry index and baseline of {len(rows)} scan(s) "
          f"(k = {args.k}, {used}, {args.correspondence} correspondence)")
    return 0
