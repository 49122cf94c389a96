"""``spmorph spectrum MESH``: the k smallest eigenpairs, as CSV and .npz."""

from __future__ import annotations

from pathlib import Path

from .. import io
from ..operators import laplacian
from ..spectral import eigs
from ._common import Progress, add_operator_options, check_outputs, help_formatter, operator_kwargs, write_csv

HELP = "the k smallest Laplace-Beltrami eigenpairs of a mesh (eigenvalues CSV + Spectrum .npz)"
EXAMPLE = """example:
  spmorph spectrum face.ply -k 50 --operator cotan --mass mixed --normalize area --out face-spectrum
writes face-spectrum/eigenvalues.csv and face-spectrum/spectrum.npz
"""


def register(sub) -> None:  # noqa: ANN001
    p = sub.add_parser("spectrum", help=HELP, description=HELP, epilog=EXAMPLE, formatter_class=help_formatter)
    p.add_argument("mesh", help="mesh file")
    p.add_argument("-k", type=int, default=50, help="number of eigenpairs (default 50)")
    add_operator_options(p)
    p.add_argument("--normalize", default="none", choices=("none", "area", "mass", "first"),
                   help="also list eigenvalues normalized this way (area: times 1'M1)")
    p.add_argument("--out", required=True, type=Path, help="output folder")
    p.add_argument("--force", action="store_true", help="overwrite existing outputs")
    p.set_defaults(run=run)


def run(args) -> int:  # noqa: ANN001
    out: Path = args.out
    csv_path, npz_path = out / "eigenvalues.csv", out / "spectrum.npz"
    check_outputs([csv_path, npz_path], inputs=[Path(args.mesh)], force=args.force)
    progress = Progress(3)
    progress(f"reading {args.mesh}")
    mesh = io.read(args.mesh)
    progress(f"{args.operator} operator on {mesh.n_vertices} vertices")
    op = laplacian(mesh, args.operator, **operator_kwargs(args))  # type: ignore[arg-type]
    progress(f"{args.k} eigenpairs")
    spec = eigs(op, k=args.k)
    out.mkdir(parents=True, exist_ok=True)
    normalized = spec.normalized(args.normalize)
    write_csv(csv_path, ["index", "eigenvalue", f"normalized_{args.normalize}"],
              ((i, float(a), float(b)) for i, (a, b) in enumerate(zip(spec.eigenvalues, normalized, strict=True))))
    spec.save(npz_path)
    lam = spec.eigenvalues
    print(f"{args.mesh}: {spec.k} eigenvalues {lam[0]:.4g}..{lam[-1]:.4g} ({args.operator}"
          f"{'/' + args.mass if args.operator == 'cotan' else ''}, {spec.solver.factorization}, "
          f"{spec.solver.seconds:.2f} s, backward error {spec.solver.max_backward_error:.1e}) -> {out}")
    return 0
