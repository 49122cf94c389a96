"""``spmorph view MESH``: a self-contained interactive HTML viewer of eigenfunctions and colours."""

from __future__ import annotations

from pathlib import Path
from typing import cast

import numpy as np

from ..operators import laplacian
from ..operators.base import LaplaceOperator
from ..spectral import eigs
from ..viz.html import write_viewer
from ._common import (
    Progress,
    add_operator_options,
    add_time_limit,
    check_file_output,
    check_operator_extras,
    check_pairs,
    describe_spectrum,
    help_formatter,
    make_parents,
    operator_kwargs,
    positive_int,
    read_mesh,
)

HELP = "write an interactive HTML viewer (works offline) of a mesh's eigenfunctions and colours"
EXAMPLE = """example:
  spmorph view face.ply -k 20 --out face-viewer.html
"""


def register(sub) -> None:  # noqa: ANN001
    """Add the ``spmorph view`` parser (its options and help) to the subparsers ``sub``."""
    p = sub.add_parser("view", help=HELP, description=HELP, epilog=EXAMPLE, formatter_class=help_formatter)
    p.add_argument("mesh", help="mesh file")
    p.add_argument("-k", type=positive_int, default=20, help="eigenfunctions 1..k (default 20)")
    add_operator_options(p)
    add_time_limit(p)
    p.add_argument("--out", required=True, type=Path, help="HTML file to write")
    p.add_argument("--force", action="store_true", help="replace OUT if it exists")
    p.set_defaults(run=run)


def run(args) -> int:  # noqa: ANN001
    """Run ``spmorph view`` with the parsed ``args``; return the exit status (0 on success)."""
    check_file_output(args.out, inputs=[Path(args.mesh)], force=args.force)
    options = operator_kwargs(args)
    check_operator_extras(args.operator, options)
    progress = Progress(3)
    progress(f"reading {args.mesh}")
    mesh = read_mesh(args.mesh, args)
    # the parser offers solvable methods only
    op = cast(LaplaceOperator, laplacian(mesh, args.operator, **options))
    check_pairs(args.k, args.k + 1, op, args.mesh)  # the constant eigenfunction 0 is computed, not shown
    progress(f"eigenfunctions 1..{args.k} ({args.operator})")
    spec = eigs(op, k=args.k + 1, time_limit=args.time_limit)
    fields: dict[str, np.ndarray] = {}
    if mesh.colors is not None:
        fields["vertex colours"] = np.asarray(mesh.colors)
    for i in range(1, args.k + 1):
        fields[f"eigenfunction {i} (λ = {spec.eigenvalues[i]:.4g})"] = spec.vertex_values()[:, i]
    progress(f"writing {args.out}")
    write_viewer(
        make_parents(args.out),
        mesh,
        fields,
        title=f"{Path(args.mesh).name}: {describe_spectrum(spec)}",
        caption=f"Eigenfunctions 1 to {args.k} of {describe_spectrum(spec)} (pick one in the list; blue "
        "negative, red positive, the colour bar gives its range), and the mesh's own colours if it "
        "has them.",
    )
    print(f"wrote {args.out}: {len(fields)} fields, eigenfunctions 1..{args.k} of {describe_spectrum(spec)}")
    return 0
