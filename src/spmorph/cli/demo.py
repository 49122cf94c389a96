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

Without the pictures extra (``pip install "spmorph[viz]"``: PyVista and
matplotlib) the demo says so at once and writes everything but the PNG
pictures.  ``provenance.json`` records the version and the settings.
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

from .. import io, shapes
from .._files import atomic_folder
from .._optional import available
from ..geometry import summarize
from ..operators import laplacian
from ..spectral import eigs
from ._common import (
    Progress,
    check_folder_output,
    describe_spectrum,
    help_formatter,
    make_parents,
    provenance,
    solver_summary,
    write_csv,
    write_json,
)

HELP = "run spmorph's main job on built-in surfaces and write tables, spectra, meshes and pictures"
EXAMPLE = """examples:
  spmorph demo --out spmorph-demo
  spmorph demo --quick --out demo-quick
"""

TABLES = ("sphere_refinement.csv", "sphere_spectrum.csv")
PICTURES = ("sphere_spectrum.png", "sphere_eigenfunctions.png", "torus_eigenfunctions.png")


def register(sub) -> None:  # noqa: ANN001
    p = sub.add_parser("demo", help=HELP, description=HELP + ".\n\n" + (__doc__ or "").split("\n\n", 1)[1],
                       epilog=EXAMPLE, formatter_class=help_formatter)
    p.add_argument("--out", type=Path, default=Path("spmorph-demo"), help="output folder (default spmorph-demo)")
    p.add_argument("--quick", action="store_true",
                   help="smaller surfaces (a 642-vertex icosphere, 16 eigenpairs): seconds, for trying it out")
    p.add_argument("--force", action="store_true", help="replace the folder of an earlier demo as a whole")
    p.set_defaults(run=run)


def run(args) -> int:  # noqa: ANN001
    out: Path = args.out
    check_folder_output(out, force=args.force)
    pictures = available("pyvista") and available("matplotlib")
    if not pictures:
        print('spmorph demo: the pictures are skipped: they need PyVista and matplotlib; install them with: '
              'pip install "spmorph[viz]"', file=sys.stderr)
    level, k, levels = (3, 16, 5) if args.quick else (5, 50, 7)
    torus_size = {"n_major": 32, "n_minor": 16} if args.quick else {}
    cell = 96 if args.quick else 200
    progress = Progress(6 if pictures else 5)
    with atomic_folder(make_parents(out), overwrite=args.force) as staging:
        progress(f"icospheres of levels 0..{levels - 1}: area and Euler characteristic")
        rows = []
        for lv in range(levels):
            mesh = shapes.icosphere(lv)
            rows.append((lv, mesh.n_vertices, mesh.n_faces, mesh.area, abs(mesh.area - 4 * np.pi) / (4 * np.pi),
                         mesh.euler_characteristic, mesh.genus))
        write_csv(staging / "sphere_refinement.csv",
                  ["level", "vertices", "faces", "area", "relative_area_error", "euler_characteristic", "genus"], rows)

        sphere = shapes.icosphere(level)
        progress(f"cotan Laplacian (mixed mass) of a {sphere.n_vertices:,}-vertex icosphere: {k} eigenpairs")
        spec = eigs(laplacian(sphere, "cotan", mass="mixed"), k=k)
        exact = shapes.sphere_spectrum(k)
        rel = np.abs(spec.eigenvalues - exact) / np.where(exact > 0, exact, 1.0)
        write_csv(staging / "sphere_spectrum.csv", ["index", "eigenvalue", "exact", "relative_error"],
                  ((i, float(a), float(b), float(c))
                   for i, (a, b, c) in enumerate(zip(spec.eigenvalues, exact, rel, strict=True))))
        spec.save(staging / "sphere_spectrum.npz")

        progress("torus and ellipsoid: meshes and summaries")
        surfaces = {f"icosphere{level}": sphere, "torus": shapes.torus(1.0, 0.4, **torus_size),
                    "ellipsoid": shapes.ellipsoid(1.0, 0.8, 0.6, level=level - 1)}
        summary: dict[str, object] = {}
        for name, mesh in surfaces.items():
            io.write(make_parents(staging / "meshes" / f"{name}.ply"), mesh)
            summary[name] = summarize(mesh).to_dict()
        summary["sphere_spectrum"] = {
            "operator": spec.operator, "parameters": dict(spec.parameters),
            "max_relative_error_vs_l(l+1)": float(rel[1:].max()),
        }
        write_json(staging / "summary.json", summary)
        torus = surfaces["torus"]
        torus_spec = eigs(laplacian(torus, "cotan", mass="mixed"), k=21)
        if pictures:
            progress("pictures: spectrum plot and eigenfunction renders")
            from ..viz import grid, spectrum_plot

            spectrum_plot([spec], labels=[f"cotan, mixed mass ({sphere.n_vertices:,} vertices)"], exact=exact,
                          path=staging / "sphere_spectrum.png")
            # one row per eigenspace l = 1, 2, 3 (eigenfunctions 1-3, 4-8, 9-15); --quick draws l = 1, 2
            ls = (1, 2) if args.quick else (1, 2, 3)
            modes = [[spec.eigenvectors[:, i] for i in range(l * l, (l + 1) ** 2)] for l in ls]  # noqa: E741
            grid(sphere, modes, row_titles=[f"l = {l}" for l in ls], cell_size=(cell, cell), camera="front",  # noqa: E741
                 nodal=True, path=staging / "sphere_eigenfunctions.png")
            torus_rows = ((1, 6),) if args.quick else ((1, 6), (6, 11))
            grid(torus, [[torus_spec.eigenvectors[:, i] for i in range(a, b)] for a, b in torus_rows],
                 cell_size=(cell + cell // 5, cell + cell // 5), camera="front", nodal=True, path=staging / "torus_eigenfunctions.png")
        progress("interactive viewer of the torus's eigenfunctions")
        from ..viz.html import write_viewer

        write_viewer(staging / "viewer.html", torus,
                     {f"eigenfunction {i} (λ = {torus_spec.eigenvalues[i]:.4g})": torus_spec.eigenvectors[:, i]
                      for i in range(1, 21)}, title="spmorph demo: torus eigenfunctions")
        write_json(staging / "provenance.json", provenance(
            args, operator=spec.operator, options=dict(spec.parameters), k=k, quick=bool(args.quick),
            pictures=pictures, tables={"sphere_refinement.csv": "icosphere area and Euler characteristic by level",
                                       "sphere_spectrum.csv": "eigenvalues beside l(l+1)"}))
    progress(f"done: results in {out}")
    print(f"spmorph demo: icosphere area error {rows[-1][4]:.2e} at level {levels - 1} (Euler characteristic "
          f"{rows[-1][5]}); sphere eigenvalues 1..{k - 1} of {describe_spectrum(spec)} within {rel[1:].max():.2%} "
          f"of l(l+1) ({solver_summary(spec)}); wrote {out}/" + ("" if pictures else " (no pictures)"))
    return 0
