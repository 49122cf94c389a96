"""``spmorph convert IN OUT``: change a mesh's file format."""

from __future__ import annotations

from pathlib import Path

from ._common import (
    add_input_format,
    add_output_format,
    check_file_output,
    help_formatter,
    output_format,
    read_mesh,
    write_mesh,
)

HELP = "convert a mesh between PLY, OBJ, OFF, STL, VTK, VTP and VTU (formats from the suffixes)"
EXAMPLE = """example:
  spmorph convert spot_triangulated.obj spot.ply --texture-colors
  spmorph convert scan.ply scan.stl --drop-attributes

STL holds neither colours nor texture coordinates (UVs): converting a mesh
that has them to STL is refused unless --drop-attributes says to leave them out.
"""


def register(sub) -> None:  # noqa: ANN001
    """Add the ``spmorph convert`` parser (its options and help) to the subparsers ``sub``."""
    p = sub.add_parser("convert", help=HELP, description=HELP, epilog=EXAMPLE, formatter_class=help_formatter)
    p.add_argument("input", help="mesh file to read")
    p.add_argument("output", help="mesh file to write")
    p.add_argument("--texture-colors", action="store_true",
                   help="OBJ input: bake the texture image into per-vertex colours")
    p.add_argument("--allow-external-textures", action="store_true",
                   help="let the OBJ's mtllib/map_Kd paths lead outside its folder (refused by default)")
    p.add_argument(
        "--colors",
        action="store_true",
        help="OFF output: write vertex colours (COFF, which lapy and VTK do not read; plain OFF otherwise)",
    )
    p.add_argument("--drop-attributes", action="store_true",
                   help="write without the colours or UVs that the output format cannot hold")
    p.add_argument("--ascii", action="store_true",
                   help="write text instead of binary where the format has both (.vtk is ASCII by default)")
    add_input_format(p)
    add_output_format(p)
    p.add_argument("--force", action="store_true", help="replace OUTPUT if it exists")
    p.set_defaults(run=run)


def run(args) -> int:  # noqa: ANN001
    """Run ``spmorph convert`` with the parsed ``args``; return the exit status (0 on success)."""
    out = Path(args.output)
    fmt = output_format(out, args)
    check_file_output(out, inputs=[Path(args.input)], force=args.force)
    mesh = read_mesh(args.input, args, texture_colors=args.texture_colors,
                     allow_external_textures=args.allow_external_textures)
    dropped = write_mesh(out, mesh, fmt, args, drop=args.drop_attributes)
    note = f" (without its {' and '.join(dropped)})" if dropped else ""
    print(f"wrote {out}: {mesh.n_vertices} vertices, {mesh.n_faces} faces{note}")
    return 0
