"""``spmorph render MESH``: fields on a mesh as a PNG (one picture, or a grid of eigenfunctions)."""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np

from .. import io
from ..errors import OptionError
from ..operators import laplacian
from ..spectral import eigs
from ..viz.render import CAMERAS, DISPLAYS, grid, render
from ._common import Progress, add_operator_options, check_outputs, help_formatter, operator_kwargs

HELP = "render fields on a mesh off-screen to PNG (eigenfunctions, coordinates, vertex colours)"
EXAMPLE = """examples:
  spmorph render face.ply --field eig:1-14 --display quarter-root --nodal --out modes.png
  spmorph render face.ply --field colors --camera front --out face.png
  spmorph render sphere.ply --field x --nodal --out x.png
fields: eig:I or eig:I-J (eigenfunctions, 0 = constant), x, y, z, colors, none
"""

_EIG = re.compile(r"^eig:(\d+)(?:-(\d+))?$")


def parse_field(spec: str) -> tuple[str, list[int]]:
    """``"eig:1-14"`` -> ("eig", [1..14]); ``"x"`` -> ("x", []); unknown specs raise OptionError."""
    m = _EIG.match(spec)
    if m:
        lo = int(m.group(1))
        hi = int(m.group(2) or lo)
        if hi < lo:
            raise OptionError(f"field {spec!r}: the range must ascend (eig:I-J with I <= J)")
        return "eig", list(range(lo, hi + 1))
    if spec in ("x", "y", "z", "colors", "none"):
        return spec, []
    raise OptionError(f"unknown field {spec!r}; use eig:I, eig:I-J, x, y, z, colors or none")


def _size(text: str) -> tuple[int, int]:
    m = re.match(r"^(\d+)x(\d+)$", text)
    if not m:
        raise OptionError(f"--size must look like 1024x768; got {text!r}")
    return int(m.group(1)), int(m.group(2))


def register(sub) -> None:  # noqa: ANN001
    p = sub.add_parser("render", help=HELP, description=HELP, epilog=EXAMPLE, formatter_class=help_formatter)
    p.add_argument("mesh", help="mesh file")
    p.add_argument("--field", default="none", help="what to draw (see below; default: the mesh alone)")
    add_operator_options(p)
    p.add_argument("--camera", default="fitted", choices=CAMERAS, help="view (default: fitted)")
    p.add_argument("--display", default="linear", choices=DISPLAYS, help="quarter-root draws |u|^(1/4)")
    p.add_argument("--nodal", action="store_true", help="draw the zero level set as a curve")
    p.add_argument("--wireframe", action="store_true", help="draw the edges")
    p.add_argument("--flat", action="store_true", help="flat shading")
    p.add_argument("--size", default="1024x1024", help="image size WxH (one picture) or cell size (a grid)")
    p.add_argument("--out", required=True, type=Path, help="PNG file to write")
    p.add_argument("--force", action="store_true", help="overwrite OUT if it exists")
    p.set_defaults(run=run)


def run(args) -> int:  # noqa: ANN001
    kind, indices = parse_field(args.field)
    size = _size(args.size)
    check_outputs([args.out], inputs=[Path(args.mesh)], force=args.force)
    progress = Progress(3 if kind == "eig" else 2)
    progress(f"reading {args.mesh}")
    mesh = io.read(args.mesh)
    options = {"camera": args.camera, "display": args.display, "nodal": args.nodal,
               "wireframe": args.wireframe, "shading": "flat" if args.flat else "smooth"}
    args.out.parent.mkdir(parents=True, exist_ok=True)
    if kind == "eig":
        progress(f"{max(indices) + 1} eigenpairs ({args.operator})")
        op = laplacian(mesh, args.operator, **operator_kwargs(args))  # type: ignore[arg-type]
        spec = eigs(op, k=max(indices) + 1)
        progress(f"rendering {len(indices)} eigenfunction(s)")
        if len(indices) == 1:
            i = indices[0]
            render(mesh, spec.vertex_values()[:, i], path=args.out, size=size,
                   title=f"eigenfunction {i}, λ = {spec.eigenvalues[i]:.4g}", **options)
        else:
            cols = min(len(indices), 7)
            rows = [indices[r : r + cols] for r in range(0, len(indices), cols)]
            fields = [[spec.vertex_values()[:, i] for i in row] for row in rows]
            titles = [f"φ{i} λ={spec.eigenvalues[i]:.3g}" for i in rows[0]] if len(rows) == 1 else None
            grid(mesh, fields, col_titles=titles, cell_size=size if args.size != "1024x1024" else (320, 320),
                 path=args.out, **options)
    else:
        progress("rendering")
        if kind == "colors" and mesh.colors is None:
            raise OptionError(f"{args.mesh} has no vertex colours")
        field = None if kind in ("none", "colors") else np.asarray(mesh.vertices)[:, "xyz".index(kind)]
        render(mesh, field, path=args.out, size=size, **options)
    print(f"wrote {args.out}")
    return 0
