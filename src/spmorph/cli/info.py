"""``spmorph info MESH``: counts, topology, quality and validation findings."""

from __future__ import annotations

import json

from ..geometry import summarize
from ._common import add_input_format, help_formatter, read_mesh

HELP = "counts, area, genus, boundaries, components, quality and validation findings"
EXAMPLE = """example:
  spmorph info face.ply
  spmorph info face.ply --json > face.json
"""


def register(sub) -> None:  # noqa: ANN001 - argparse private type
    """Add the ``spmorph info`` parser (its options and help) to the subparsers ``sub``."""
    p = sub.add_parser("info", help=HELP, description=HELP, epilog=EXAMPLE, formatter_class=help_formatter)
    p.add_argument("mesh", help="mesh file (.ply, .obj, .off, .stl, .vtk, .vtu)")
    p.add_argument("--json", action="store_true", help="print JSON instead of text")
    add_input_format(p)
    p.set_defaults(run=run)


def format_summary(path: str, s) -> str:  # noqa: ANN001
    """The human-readable ``spmorph info`` report of the summary ``s`` of the mesh read from ``path``."""
    q = s.quality
    lines = [
        f"{path}",
        f"  vertices {s.n_vertices}  faces {s.n_faces}  edges {s.n_edges}",
        f"  area {s.area:.6g}  bounding box {tuple(round(v, 6) for v in s.bounding_box[0])}"
        f" .. {tuple(round(v, 6) for v in s.bounding_box[1])}",
        f"  components {s.n_components}  boundary loops {s.n_boundary_loops}  "
        f"Euler characteristic {s.euler_characteristic}  genus {s.genus}  "
        f"{'closed' if s.closed else 'open'}",
        f"  colours {'yes' if s.has_colors else 'no'}  UVs {'yes' if s.has_uvs else 'no'}",
        f"  angles {q.min_angle:.3g}..{q.max_angle:.3g} deg  aspect ratio {q.min_aspect_ratio:.3g}"
        f"..{q.max_aspect_ratio:.3g} (mean {q.mean_aspect_ratio:.3g})",
        f"  edge lengths {q.min_edge_length:.3g}..{q.max_edge_length:.3g} (mean {q.mean_edge_length:.3g})"
        f"  obtuse faces {q.n_obtuse}  degenerate faces {q.n_degenerate}",
    ]
    if s.valid:
        lines.append("  validation: all checks pass")
    else:
        lines.append(f"  validation: {len(s.findings)} problem(s)")
        lines += [f"    {check}: {message}" for check, message in s.findings]
    return "\n".join(lines)


def run(args) -> int:  # noqa: ANN001
    """Run ``spmorph info`` with the parsed ``args``; return the exit status (0 on success)."""
    summary = summarize(read_mesh(args.mesh, args))
    if args.json:
        print(json.dumps({"path": args.mesh, **summary.to_dict()}, indent=2))
    else:
        print(format_summary(args.mesh, summary))
    return 0
