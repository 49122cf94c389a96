"""``spmorph demo``: the main job on built-in surfaces, no input files needed.

1. analytic surfaces: area and Euler characteristic of icospheres under
   refinement against the exact sphere (``sphere_refinement.csv``);
2. the cotangent Laplacian (mixed mass) of a 10,242-vertex icosphere: its 50
   smallest eigenvalues beside the exact l(l+1) (``sphere_spectrum.csv``,
   ``sphere_spectrum.npz``);
3. the same on a torus and an ellipsoid, written as meshes with their
   summaries (``meshes/*.ply``, ``summary.json``);
4. pictures: the sphere spectrum against l(l+1) (``sphere_spectrum.png``),
   eigenfunctions of the sphere and the torus with their nodal curves
   (``sphere_eigenfunctions.png``, ``torus_eigenfunctions.png``) and an
   interactive viewer of the torus's first 20 eigenfunctions (``viewer.html``).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from .. import io, shapes
from ..geometry import summarize
from ..operators import laplacian
from ..spectral import eigs
from ._common import Progress, check_outputs, help_formatter, write_csv, write_json

HELP = "run spmorph's main job on built-in surfaces and write tables, spectra and meshes"
EXAMPLE = """example:
  spmorph demo --out spmorph-demo
"""

OUTPUTS = ("sphere_refinement.csv", "sphere_spectrum.csv", "sphere_spectrum.npz", "summary.json",
           "meshes/icosphere5.ply", "meshes/torus.ply", "meshes/ellipsoid.ply", "sphere_spectrum.png",
           "sphere_eigenfunctions.png", "torus_eigenfunctions.png", "viewer.html")


def register(sub) -> None:  # noqa: ANN001
    p = sub.add_parser("demo", help=HELP, description=HELP + ".\n\n" + (__doc__ or "").split("\n\n", 1)[1],
                       epilog=EXAMPLE, formatter_class=help_formatter)
    p.add_argument("--out", type=Path, default=Path("spmorph-demo"), help="output folder (default spmorph-demo)")
    p.add_argument("--force", action="store_true", help="overwrite the outputs of an earlier demo")
    p.set_defaults(run=run)


def run(args) -> int:  # noqa: ANN001
    out: Path = args.out
    check_outputs([out / name for name in OUTPUTS], force=args.force)
    (out / "meshes").mkdir(parents=True, exist_ok=True)
    progress = Progress(6)

    progress("icospheres of levels 0..6: area and Euler characteristic")
    rows = []
    for level in range(7):
        mesh = shapes.icosphere(level)
        rows.append((level, mesh.n_vertices, mesh.n_faces, mesh.area, abs(mesh.area - 4 * np.pi) / (4 * np.pi),
                     mesh.euler_characteristic, mesh.genus))
    write_csv(out / "sphere_refinement.csv",
              ["level", "vertices", "faces", "area", "relative_area_error", "euler_characteristic", "genus"], rows)

    progress("cotan Laplacian (mixed mass) of a 10,242-vertex icosphere: 50 eigenpairs")
    sphere = shapes.icosphere(5)
    spec = eigs(laplacian(sphere, "cotan", mass="mixed"), k=50)
    exact = shapes.sphere_spectrum(50)
    rel = np.abs(spec.eigenvalues - exact) / np.where(exact > 0, exact, 1.0)
    write_csv(out / "sphere_spectrum.csv", ["index", "eigenvalue", "exact", "relative_error"],
              ((i, float(a), float(b), float(c)) for i, (a, b, c) in enumerate(zip(spec.eigenvalues, exact, rel, strict=True))))
    spec.save(out / "sphere_spectrum.npz")

    progress("torus and ellipsoid: meshes and summaries")
    surfaces = {"icosphere5": sphere, "torus": shapes.torus(1.0, 0.4), "ellipsoid": shapes.ellipsoid(1.0, 0.8, 0.6)}
    summary: dict[str, object] = {}
    for name, mesh in surfaces.items():
        io.write(out / "meshes" / f"{name}.ply", mesh, overwrite=True)
        summary[name] = summarize(mesh).to_dict()
    summary["sphere_spectrum"] = {
        "operator": spec.operator, "parameters": dict(spec.parameters), "solver": spec.solver.to_dict(),
        "max_relative_error_vs_l(l+1)": float(rel[1:].max()),
    }
    write_json(out / "summary.json", summary)

    progress("pictures: spectrum plot and eigenfunction renders")
    from ..viz import grid, spectrum_plot, write_viewer

    spectrum_plot([spec], labels=["cotan, mixed mass (10,242 vertices)"], exact=exact,
                  path=out / "sphere_spectrum.png")
    # one row per eigenspace l = 1, 2, 3 (eigenfunctions 1-3, 4-8, 9-15)
    modes = [[spec.eigenvectors[:, i] for i in range(l * l, (l + 1) ** 2)] for l in (1, 2, 3)]  # noqa: E741
    grid(sphere, modes, row_titles=["l = 1", "l = 2", "l = 3"], cell_size=(200, 200), camera="front",
         nodal=True, path=out / "sphere_eigenfunctions.png")
    torus = surfaces["torus"]
    torus_spec = eigs(laplacian(torus, "cotan", mass="mixed"), k=21)
    grid(torus, [[torus_spec.eigenvectors[:, i] for i in range(1, 6)], [torus_spec.eigenvectors[:, i] for i in range(6, 11)]],
         cell_size=(240, 240), camera="front", nodal=True, path=out / "torus_eigenfunctions.png")
    progress("interactive viewer of the torus's eigenfunctions")
    write_viewer(out / "viewer.html", torus,
                 {f"eigenfunction {i} (λ = {torus_spec.eigenvalues[i]:.4g})": torus_spec.eigenvectors[:, i]
                  for i in range(1, 21)}, title="spmorph demo: torus eigenfunctions")

    progress(f"done: results in {out}")
    print(f"spmorph demo: icosphere area error {rows[-1][4]:.2e} at level 6 (Euler characteristic "
          f"{rows[-1][5]}); sphere eigenvalues 1..49 within {rel[1:].max():.2%} of l(l+1) "
          f"({spec.solver.seconds:.2f} s, {spec.solver.factorization}); wrote {out}/")
    return 0
