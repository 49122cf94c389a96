"""``spmorph sharpen IN -o OUT``: sharpen a mesh's vertex colours (Afrose & Shen 2016)."""

from __future__ import annotations

from pathlib import Path
from typing import Any

from .. import io
from ..applications import sharpen
from ..errors import FormatError, OptionError
from ..operators.sharpening import SHARPENING_METHODS
from ._common import (
    add_input_format,
    add_output_format,
    check_file_output,
    help_formatter,
    holding,
    output_format,
    read_mesh,
    write_mesh,
)

HELP = "sharpen per-vertex colours with a discrete Laplace-Beltrami operator (geometry untouched)"
EXAMPLE = """examples:
  spmorph sharpen scan.ply -o scan-sharp.ply --method desbrun1 --strength 1
  spmorph sharpen spot_triangulated.obj -o spot-sharp.ply --method desbrun2 --strength 0.5
  spmorph sharpen scan.ply -o scan-sharp.ply --method pinkall --strength 0.5 --iterations 2 --space linear

Each colour channel c becomes c - s*k*Lap(c) (Lap negative at a colour peak;
k = n / trace(-Lap), one over the operator's mean eigenvalue, so that one
unit of strength is the same change for every method and at every scale;
desbrun1 is then plain unsharp masking; --raw-strength drops k).  An OBJ input
with texture coordinates has its texture image baked into vertex colours
(the map_Kd of its material, or --texture IMAGE); PLY keeps its own.
"""


def register(sub) -> None:  # noqa: ANN001
    """Add the ``spmorph sharpen`` parser (its options and help) to the subparsers ``sub``."""
    p = sub.add_parser(
        "sharpen", help=HELP, description=HELP + ".", epilog=EXAMPLE, formatter_class=help_formatter
    )
    p.add_argument(
        "input", help="mesh with vertex colours (PLY, OFF, VTK...) or an OBJ with UVs and a texture"
    )
    p.add_argument("-o", "--output", required=True,
                   help="mesh file to write: PLY, OFF, VTK or VTU (8-bit colours) or OBJ (exact); not STL")
    p.add_argument(
        "--method", default="desbrun2", choices=SHARPENING_METHODS, help="discretization (default desbrun2)"
    )
    p.add_argument("--strength", type=float, default=0.5, help="sharpening strength s (default 0.5)")
    p.add_argument("--iterations", type=int, default=1, help="how many sharpening steps (default 1)")
    p.add_argument("--space", choices=("srgb", "linear"), default="srgb",
                   help="sharpen the stored sRGB values or linear light (default srgb)")
    p.add_argument(
        "--absolute",
        action="store_true",
        help="desbrun2 only: the paper's printed |f_j - f_i| form (does not sharpen; for comparison)",
    )
    p.add_argument("--raw-strength", action="store_true", help="use c - s*Lap(c) without the scale factor k")
    p.add_argument(
        "--texture", metavar="IMAGE", help="OBJ input: the texture image to bake (default: from its material)"
    )
    p.add_argument(
        "--no-texture", action="store_true", help="OBJ input: use its 'v x y z r g b' colours, not a texture"
    )
    p.add_argument(
        "--ascii", action="store_true", help="write text instead of binary where the format has both"
    )
    add_input_format(p)
    add_output_format(p)
    p.add_argument("--force", action="store_true", help="replace OUTPUT if it exists")
    p.set_defaults(run=run)


def _read(args):  # noqa: ANN001, ANN202
    path = Path(args.input)
    if io.format_of(path, args.format) == "obj" and not args.no_texture:
        try:
            return (
                read_mesh(path, args, texture=args.texture)
                if args.texture
                else read_mesh(path, args, texture_colors=True)
            )
        except FormatError:
            if args.texture:
                raise
            mesh = read_mesh(path, args)  # no UVs or no texture found: the file's own vertex colours, if any
            if mesh.colors is None:
                raise
            return mesh
    if args.texture:
        raise OptionError("--texture applies to OBJ input only")
    return read_mesh(path, args)


def run(args) -> int:  # noqa: ANN001
    """Run ``spmorph sharpen`` with the parsed ``args``; return the exit status (0 on success)."""
    out = Path(args.output)
    fmt = output_format(out, args)
    holding(fmt, ("colours",), out, what="sharpen writes colours")
    check_file_output(out, inputs=[Path(args.input)], force=args.force)
    if args.absolute and args.method != "desbrun2":
        raise OptionError("--absolute applies to --method desbrun2 only")
    mesh = _read(args)
    options: dict[str, Any] = {"differences": "absolute"} if args.absolute else {}
    result = sharpen(mesh, args.method, strength=args.strength, iterations=args.iterations, space=args.space,
                     normalize=not args.raw_strength, **options)
    write_mesh(out, result, fmt, args, colors=True)  # the colours are what sharpen makes
    print(
        f"wrote {out}: {result.n_vertices} vertices, colours sharpened with {args.method} "
        f"(strength {args.strength:g}{', raw' if args.raw_strength else ''}, {args.iterations} iteration(s), "
        f"{args.space}{', absolute differences' if args.absolute else ''})"
    )
    return 0
