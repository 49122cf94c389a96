"""``spmorph clean IN -o OUT``: repair a mesh and say what changed.

Merges duplicate vertices, drops degenerate and unused elements and orients the faces.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from ..geometry import TriMesh
from ..geometry import clean as clean_mesh
from ..geometry.validation import inconsistent_orientation_faces
from ._common import (
    add_input_format,
    add_output_format,
    check_file_output,
    help_formatter,
    output_format,
    read_mesh,
    write_mesh,
)

HELP = "repair a mesh: merge duplicate vertices, drop degenerate, duplicate and unused elements, orient faces"
EXAMPLE = """examples:
  spmorph clean scan.stl -o scan-clean.ply
  spmorph clean scan.ply -o scan-clean.ply --merge-tolerance 1e-6 --json

Steps, in order: merge vertices closer than --merge-tolerance (0: exact
duplicates); drop faces that repeat a vertex or have zero area, duplicate
faces and vertices no face uses; orient the faces of each connected part
consistently (closed parts outward).  The report says what each step did.
"""


def _distance(text: str) -> float:
    import argparse
    import math

    try:
        value = float(text)
    except ValueError:
        value = -1.0
    if not (math.isfinite(value) and value >= 0):
        raise argparse.ArgumentTypeError(f"expected a finite distance >= 0; got {text!r}")
    return value


def register(sub) -> None:  # noqa: ANN001
    """Add the ``spmorph clean`` parser (its options and help) to the subparsers ``sub``."""
    p = sub.add_parser(
        "clean", help=HELP, description=HELP + ".", epilog=EXAMPLE, formatter_class=help_formatter
    )
    p.add_argument("input", help="mesh file to read")
    p.add_argument("-o", "--output", required=True, help="mesh file to write")
    p.add_argument("--merge-tolerance", type=_distance, default=0.0, metavar="DISTANCE",
                   help="merge vertices closer than this (default 0: exact duplicates only)")
    p.add_argument("--no-merge", action="store_true", help="merge no vertices, not even exact duplicates")
    p.add_argument(
        "--keep-degenerate", action="store_true", help="keep faces that repeat a vertex or have zero area"
    )
    p.add_argument(
        "--keep-duplicates", action="store_true", help="keep faces that use the same three vertices"
    )
    p.add_argument("--keep-unreferenced", action="store_true", help="keep vertices that no face uses")
    p.add_argument("--no-orient", action="store_true", help="leave the faces' orientation as it is")
    p.add_argument("--json", action="store_true", help="print the report as JSON instead of text")
    p.add_argument("--drop-attributes", action="store_true",
                   help="write without the colours or UVs that the output format cannot hold")
    p.add_argument(
        "--ascii", action="store_true", help="write text instead of binary where the format has both"
    )
    add_input_format(p)
    add_output_format(p)
    p.add_argument("--force", action="store_true", help="replace OUTPUT if it exists")
    p.set_defaults(run=run)


def orient(mesh: TriMesh) -> tuple[TriMesh, int, int]:
    """``(mesh, flipped, inconsistent)``: the faces oriented consistently, closed parts outward.

    Faces are flipped so that neighbours across each manifold edge traverse
    it in opposite directions, each closed part with positive signed volume.

    A breadth-first search over the faces' edge adjacency (one tree per
    connected part, from a virtual root) gives each face the parity of the
    flips on its path; a part that is not orientable (a Möbius strip) keeps
    ``inconsistent`` edges however it is oriented.
    """
    import scipy.sparse as sp
    from scipy.sparse.csgraph import breadth_first_order, connected_components

    V, F = np.asarray(mesh.vertices), np.asarray(mesh.faces).copy()
    m, n = F.shape[0], mesh.n_vertices
    if m == 0:
        return mesh, 0, 0
    a, b = F.ravel(), F[:, [1, 2, 0]].ravel()
    key = np.minimum(a, b) * n + np.maximum(a, b)
    forward = a < b
    face = np.repeat(np.arange(m), 3)
    order = np.argsort(key, kind="stable")
    key, forward, face = key[order], forward[order], face[order]
    _, start, count = np.unique(key, return_index=True, return_counts=True)
    pair = start[count == 2]  # manifold interior edges: exactly two faces
    f1, f2 = face[pair], face[pair + 1]
    keep = f1 != f2
    f1, f2, differ = f1[keep], f2[keep], (forward[pair] == forward[pair + 1])[keep]
    # the relation "these two faces need opposite flips" as edge data (1 + differ, so that no value is 0)
    adjacency = sp.coo_array((np.concatenate([1 + differ, 1 + differ]).astype(np.int8),
                              (np.concatenate([f1, f2]), np.concatenate([f2, f1]))), shape=(m, m)).tocsr()
    n_parts, part = connected_components(adjacency, directed=False)
    roots = np.unique(part, return_index=True)[1]
    forest = sp.bmat(
        [
            [
                adjacency,
                sp.csr_array(
                    (np.ones(roots.size, np.int8), (roots, np.zeros(roots.size, int))), shape=(m, 1)
                ),
            ],
            [None, sp.csr_array((1, 1), dtype=np.int8)],
        ],
        format="csr",
    )
    forest = (forest + forest.T).tocsr()
    _, parent = breadth_first_order(forest, m, directed=False, return_predecessors=True)
    parent = parent[:m]
    relation = np.zeros(m, dtype=np.int8)
    child = np.flatnonzero(parent != m)
    if child.size:  # the flip relation of each face to its parent in the tree, looked up among the pairs
        keys = np.concatenate([f1 * m + f2, f2 * m + f1])
        order = np.argsort(keys)
        keys, needs = keys[order], np.concatenate([differ, differ])[order]
        relation[child] = needs[np.searchsorted(keys, child * m + parent[child])]
    up = np.where(parent == m, np.arange(m), parent)
    parity = relation.copy()
    for _ in range(
        max(1, int(np.ceil(np.log2(m + 1))) + 1)
    ):  # pointer jumping: XOR of the flips up to the root
        parity ^= np.where(up != np.arange(m), parity[up], 0).astype(np.int8)
        up = up[up]
    flip = parity.astype(bool)
    # a closed part whose volume comes out negative faces inward: flip the whole part
    closed = np.ones(n_parts, dtype=bool)
    open_edges = start[count == 1]
    closed[np.unique(part[face[open_edges]])] = False
    G = np.where(flip[:, None], F[:, [0, 2, 1]], F)
    volume = np.einsum("ij,ij->i", V[G[:, 0]], np.cross(V[G[:, 1]], V[G[:, 2]]))
    inward = closed & (np.bincount(part, weights=volume, minlength=n_parts) < 0)
    flip ^= inward[part]
    F = np.where(flip[:, None], F[:, [0, 2, 1]], F)
    out = TriMesh(V, F, colors=mesh.colors, uvs=mesh.uvs)
    return out, int(flip.sum()), int(inconsistent_orientation_faces(out).size)


def run(args) -> int:  # noqa: ANN001
    """Run ``spmorph clean`` with the parsed ``args``; return the exit status (0 on success)."""
    out = Path(args.output)
    fmt = output_format(out, args)
    check_file_output(out, inputs=[Path(args.input)], force=args.force)
    mesh = read_mesh(args.input, args)
    fixed, report = clean_mesh(
        mesh, merge_tolerance=None if args.no_merge else args.merge_tolerance,
        degenerate="keep" if args.keep_degenerate else "drop",
        duplicate_faces="keep" if args.keep_duplicates else "drop",
        unreferenced="keep" if args.keep_unreferenced else "drop")
    flipped = inconsistent = 0
    if not args.no_orient:
        fixed, flipped, inconsistent = orient(fixed)
    dropped = write_mesh(out, fixed, fmt, args, drop=args.drop_attributes)
    summary = {
        "input": str(args.input),
        "output": str(out),
        "vertices": [mesh.n_vertices, fixed.n_vertices],
        "faces": [mesh.n_faces, fixed.n_faces],
        "merged_vertices": report.merged_vertices,
        "dropped_unreferenced_vertices": report.dropped_vertices,
        "dropped_degenerate_faces": report.dropped_degenerate,
        "dropped_duplicate_faces": report.dropped_duplicates,
        "flipped_faces": flipped,
        "faces_still_inconsistently_oriented": inconsistent,
        "dropped_attributes": list(dropped),
    }
    if args.json:
        print(json.dumps(summary, indent=2))
    else:
        print(f"wrote {out}: {fixed.n_vertices} vertices (from {mesh.n_vertices}), {fixed.n_faces} faces "
              f"(from {mesh.n_faces}); merged {report.merged_vertices} vertices, dropped "
              f"{report.dropped_vertices} unused vertices, {report.dropped_degenerate} degenerate and "
              f"{report.dropped_duplicates} duplicate faces; flipped {flipped} faces"
              + (f"; {inconsistent} faces could not be oriented consistently (a non-orientable part)"
                 if inconsistent else "")
              + (f"; without its {' and '.join(dropped)}" if dropped else ""))
    return 0
