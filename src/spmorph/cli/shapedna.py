"""``spmorph shapedna MESH...``: pairwise Shape-DNA distances."""

from __future__ import annotations

from pathlib import Path

from .. import io
from ..descriptors import DISTANCES, SHAPE_DNA_MASS, distance_matrix, shape_dna
from ..operators import laplacian
from ..spectral import eigs
from ._common import Progress, add_operator_options, check_outputs, help_formatter, operator_kwargs, write_csv

HELP = "pairwise Shape-DNA distances (Reuter et al. 2006; cotan with their linear FEM mass by default) as a CSV table"
EXAMPLE = """example:
  spmorph shapedna a.ply b.ply c.obj -k 30 --out distances.csv
"""


def register(sub) -> None:  # noqa: ANN001
    p = sub.add_parser("shapedna", help=HELP, description=HELP, epilog=EXAMPLE, formatter_class=help_formatter)
    p.add_argument("meshes", nargs="+", help="two or more mesh files")
    p.add_argument("-k", type=int, default=30, help="non-zero eigenvalues per mesh (default 30)")
    add_operator_options(p)
    p.set_defaults(mass=SHAPE_DNA_MASS)  # Reuter's Shape-DNA (and lapy's): the linear FEM mass
    p.add_argument("--metric", default="euclidean", choices=DISTANCES, help="distance between sequences")
    p.add_argument("--out", required=True, type=Path, help="CSV file to write")
    p.add_argument("--force", action="store_true", help="overwrite OUT if it exists")
    p.set_defaults(run=run)


def run(args) -> int:  # noqa: ANN001
    if len(args.meshes) < 2:
        from ..errors import OptionError

        raise OptionError("give at least two meshes to compare")
    check_outputs([args.out], inputs=[Path(m) for m in args.meshes], force=args.force)
    progress = Progress(len(args.meshes))
    dnas = []
    for path in args.meshes:
        progress(f"spectrum of {path}")
        mesh = io.read(path)
        op = laplacian(mesh, args.operator, **operator_kwargs(args))  # type: ignore[arg-type]
        # one zero eigenvalue per component is dropped from the Shape-DNA
        zeros = mesh.n_components if args.boundary == "neumann" else 0
        dnas.append(shape_dna(eigs(op, k=args.k + zeros), k=args.k))
    D = distance_matrix(dnas, metric=args.metric)
    names = [Path(m).name for m in args.meshes]
    args.out.parent.mkdir(parents=True, exist_ok=True)
    write_csv(args.out, ["mesh", *names], ([name, *map(float, row)] for name, row in zip(names, D, strict=True)))
    print(f"wrote {args.out}: {len(names)} x {len(names)} {args.metric} Shape-DNA distances (k = {args.k}, "
          f"{args.operator}{' with the ' + args.mass + ' mass' if args.operator == 'cotan' else ''})")
    return 0
