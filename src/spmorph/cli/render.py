"""``spmorph render MESH``: fields on a mesh as a PNG (one picture, or a grid of eigenfunctions)."""

from __future__ import annotations

import re
from pathlib import Path
from typing import cast

import numpy as np

from .._optional import check_available
from ..errors import OptionError
from ..operators import laplacian
from ..operators.base import LaplaceOperator
from ..spectral import eigs
from ..studies import mode_label
from ..viz.render import CAMERAS, DISPLAYS, grid, render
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
    read_mesh,
)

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
    """Add the ``spmorph render`` parser (its options and help) to the subparsers ``sub``."""
    p = sub.add_parser("render", help=HELP, description=HELP, epilog=EXAMPLE, formatter_class=help_formatter)
    p.add_argument("mesh", help="mesh file")
    p.add_argument("--field", default="none", help="what to draw (see below; default: none, the mesh alone)")
    add_operator_options(p)
    add_time_limit(p)
    p.add_argument(
        "--camera",
        default="auto",
        choices=CAMERAS,
        help="view (default auto: an open mesh such as a face from the front, upright; a closed one "
        "from a three-quarter view)",
    )
    p.add_argument(
        "--display",
        default="linear",
        choices=DISPLAYS,
        help="how values map to colours; quarter-root draws |u|^(1/4)",
    )
    p.add_argument("--nodal", action="store_true", help="draw the zero level set as a curve")
    p.add_argument("--wireframe", action="store_true", help="draw the edges")
    p.add_argument("--flat", action="store_true", help="flat shading")
    p.add_argument("--size", default=None,
                   help="image size WxH (default 1024x1024), or the cell size of a grid (default 320x320)")
    p.add_argument("--out", required=True, type=Path, help="PNG file to write")
    p.add_argument("--force", action="store_true", help="replace OUT if it exists")
    p.set_defaults(run=run)


def run(args) -> int:  # noqa: ANN001
    """Run ``spmorph render`` with the parsed ``args``; return the exit status (0 on success)."""
    kind, indices = parse_field(args.field)
    size = _size(args.size) if args.size is not None else None
    check_file_output(args.out, inputs=[Path(args.mesh)], force=args.force)
    check_available("pyvista", "viz", purpose="off-screen rendering")
    options = operator_kwargs(args) if kind == "eig" else {}
    if kind != "eig" and (args.option or args.mass or args.boundary or args.time_limit):
        raise OptionError("--option, --mass, --boundary and --time-limit apply to --field eig:... only")
    check_operator_extras(args.operator, options)
    progress = Progress(3 if kind == "eig" else 2)
    progress(f"reading {args.mesh}")
    mesh = read_mesh(args.mesh, args)
    style = {"camera": args.camera, "display": args.display, "nodal": args.nodal,
             "wireframe": args.wireframe, "shading": "flat" if args.flat else "smooth"}
    what = args.field
    name = Path(args.mesh).name
    if kind == "eig":
        # the parser offers solvable methods only
        op = cast(LaplaceOperator, laplacian(mesh, args.operator, **options))
        check_pairs(max(indices), max(indices) + 1, op, args.mesh, given=f"--field {args.field}",
                    bound="the largest eigenfunction index")
        progress(f"{max(indices) + 1} eigenpairs ({args.operator})")
        spec = eigs(op, k=max(indices) + 1, time_limit=args.time_limit)
        what = f"{args.field} of {describe_spectrum(spec)}"
        progress(f"rendering {len(indices)} eigenfunction(s)")
        what = f"{Path(args.mesh).name}, {args.operator} Laplacian"
        shown = "|φ|^(1/4)" if args.display == "quarter-root" else "φ"
        values = spec.vertex_values()
        if len(indices) == 1:
            i = indices[0]
            render(mesh, values[:, i], path=make_parents(args.out), size=size or (1024, 1024),
                   title=f"{mode_label(i, float(spec.eigenvalues[i]))} ({name}, {describe_spectrum(spec)})",
                   colorbar_label=f"{shown} (mass-normalized: ∫φ² dA = 1)", **style)
        else:
            cols = min(len(indices), 7)
            rows = [indices[r : r + cols] for r in range(0, len(indices), cols)]
            grid(
                mesh,
                [[values[:, i] for i in row] for row in rows],
                cell_titles=[
                    [mode_label(i, float(spec.eigenvalues[i]), digits=3) for i in row] for row in rows
                ],
                title=f"Eigenfunctions {indices[0]}–{indices[-1]} of {name} ({describe_spectrum(spec)})",
                caption="Each panel is one eigenfunction φᵢ with its eigenvalue λᵢ, scaled to its own "
                        "largest "
                + (
                    "|φ| and drawn as |φ|^(1/4), which flattens it away from zero (bright: far from zero)"
                    if args.display == "quarter-root"
                    else "|φ| (red positive, blue negative; the sign of an eigenfunction is arbitrary)"
                )
                + (", with its nodal curve (φ = 0) in black." if args.nodal else "."),
                normalize=True,
                colorbar_label=f"{'|φ / max|φ||^(1/4)' if args.display == 'quarter-root' else 'φ / max|φ|'}"
                " in each panel",
                cell_size=size or (320, 320),
                path=make_parents(args.out),
                **style,
            )
    else:
        progress("rendering")
        if kind == "colors" and mesh.colors is None:
            raise OptionError(f"{args.mesh} has no vertex colours")
        field = None if kind in ("none", "colors") else np.asarray(mesh.vertices)[:, "xyz".index(kind)]
        render(mesh, field, path=make_parents(args.out), size=size or (1024, 1024), title=name,
               colorbar_label=None if field is None else f"{kind} coordinate (mesh units)", **style)
    print(f"wrote {args.out}: {what}")
    return 0
