"""``spmorph convert IN OUT``: change a mesh's file format."""

from __future__ import annotations

from pathlib import Path

from .. import io
from ._common import check_outputs, help_formatter

HELP = "convert a mesh between PLY, OBJ, OFF, STL, VTK, VTP and VTU (format from the suffix)"
EXAMPLE = """example:
  spmorph convert spot_triangulated.obj spot.ply --texture-colors
"""


def register(sub) -> None:  # noqa: ANN001
    p = sub.add_parser("convert", help=HELP, description=HELP, epilog=EXAMPLE, formatter_class=help_formatter)
    p.add_argument("input", help="mesh file to read")
    p.add_argument("output", help="mesh file to write")
    p.add_argument("--texture-colors", action="store_true",
                   help="OBJ input: bake the texture image into per-vertex colours")
    p.add_argument("--allow-external-textures", action="store_true",
                   help="let the OBJ's mtllib/map_Kd paths lead outside its folder (refused by default)")
    p.add_argument("--colors", action="store_true",
                   help="OFF output: write vertex colours (COFF, which lapy and VTK do not read; plain OFF otherwise)")
    p.add_argument("--ascii", action="store_true",
                   help="write text instead of binary where the format has both (.vtk is ASCII by default)")
    p.add_argument("--force", action="store_true", help="overwrite OUT if it exists")
    p.set_defaults(run=run)


def run(args) -> int:  # noqa: ANN001
    check_outputs([Path(args.output)], inputs=[Path(args.input)], force=args.force)
    mesh = io.read(args.input, texture_colors=args.texture_colors,
                   allow_external_textures=args.allow_external_textures)
    io.write(args.output, mesh, binary=False if args.ascii else None, colors=True if args.colors else None,
             overwrite=args.force)
    print(f"wrote {args.output}: {mesh.n_vertices} vertices, {mesh.n_faces} faces")
    return 0
