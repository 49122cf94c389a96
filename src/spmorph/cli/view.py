"""``spmorph view MESH``: a self-contained interactive HTML viewer of eigenfunctions and colours."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from .. import io
from ..operators import laplacian
from ..spectral import eigs
from ..viz.html import write_viewer
from ._common import Progress, add_operator_options, check_outputs, help_formatter, operator_kwargs

HELP = "write an interactive HTML viewer (works offline) of a mesh's eigenfunctions and colours"
EXAMPLE = """example:
  spmorph view face.ply -k 20 --out face-viewer.html
"""


def register(sub) -> None:  # noqa: ANN001
    p = sub.add_parser("view", help=HELP, description=HELP, epilog=EXAMPLE, formatter_class=help_formatter)
    p.add_argument("mesh", help="mesh file")
    p.add_argument("-k", type=int, default=20, help="eigenfunctions 1..k (default 20)")
    add_operator_options(p)
    p.add_argument("--out", required=True, type=Path, help="HTML file to write")
    p.add_argument("--force", action="store_true", help="overwrite OUT if it exists")
    p.set_defaults(run=run)


def run(args) -> int:  # noqa: ANN001
    check_outputs([args.out], inputs=[Path(args.mesh)], force=args.force)
    progress = Progress(3)
    progress(f"reading {args.mesh}")
    mesh = io.read(args.mesh)
    progress(f"{args.k + 1} eigenpairs ({args.operator})")
    spec = eigs(laplacian(mesh, args.operator, **operator_kwargs(args)), k=args.k + 1)  # type: ignore[arg-type]
    fields: dict[str, np.ndarray] = {}
    if mesh.colors is not None:
        fields["vertex colours"] = np.asarray(mesh.colors)
    for i in range(1, args.k + 1):
        fields[f"eigenfunction {i} (λ = {spec.eigenvalues[i]:.4g})"] = spec.vertex_values()[:, i]
    progress(f"writing {args.out}")
    args.out.parent.mkdir(parents=True, exist_ok=True)
    write_viewer(args.out, mesh, fields, title=Path(args.mesh).name)
    print(f"wrote {args.out}: {len(fields)} fields")
    return 0
