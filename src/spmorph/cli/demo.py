"""``spmorph demo``: the main job on built-in surfaces, no input files needed.

1. analytic surfaces: area and Euler characteristic of icospheres under
   refinement against the exact sphere (``sphere_refinement.csv``);
2. the cotangent Laplacian (mixed mass) of a 10,242-vertex icosphere: its 50
   smallest eigenvalues beside the exact l(l+1) (``sphere_spectrum.csv``,
   ``sphere_spectrum.npz``);
3. the same on a torus and an ellipsoid, written as meshes with their
   summaries (``meshes/*.ply``, ``summary.json``);
4. pictures: the sphere spectrum against l(l+1) (``sphere_spectrum.png``),
   eigenfunctions of the sphere (each eigenspace in the real spherical
   harmonics' basis) and of the torus with their nodal curves
   (``sphere_eigenfunctions.png``, ``torus_eigenfunctions.png``) and an
   interactive viewer of the torus's first 20 eigenfunctions (``viewer.html``);
5. ``report.md`` and ``report.html`` (one self-contained page with the
   pictures, their captions and tables).

Without the pictures extra (``pip install "spmorph[viz]"``: PyVista and
matplotlib) the demo says so at once and writes everything but the pictures
and ``report.html``.  ``provenance.json`` records the version and the settings.
"""

from __future__ import annotations

import sys
from pathlib import Path
from typing import cast

import numpy as np

from .. import io, shapes
from .._files import atomic_folder, atomic_output
from .._optional import available
from ..geometry import TriMesh, summarize
from ..operators import laplacian
from ..operators.base import LaplaceOperator
from ..spectral import Spectrum, eigs
from ..studies import (
    FigureSpec,
    LineFigure,
    MeshFigure,
    Series,
    StudyResult,
    Table,
    ViewerSpec,
    mode_label,
    subscript,
)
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

HELP = "run spmorph's main job on built-in surfaces and write tables, spectra, meshes, pictures and a report"
EXAMPLE = """examples:
  spmorph demo --out spmorph-demo
  spmorph demo --quick --out demo-quick
"""

TABLES = ("sphere_refinement.csv", "sphere_spectrum.csv")
PICTURES = ("sphere_spectrum.png", "sphere_eigenfunctions.png", "torus_eigenfunctions.png", "report.html")


def register(sub) -> None:  # noqa: ANN001
    """Add the ``spmorph demo`` parser (its options and help) to the subparsers ``sub``."""
    p = sub.add_parser("demo", help=HELP, description=HELP + ".\n\n" + (__doc__ or "").split("\n\n", 1)[1],
                       epilog=EXAMPLE, formatter_class=help_formatter)
    p.add_argument(
        "--out", type=Path, default=Path("spmorph-demo"), help="output folder (default spmorph-demo)"
    )
    p.add_argument(
        "--quick",
        action="store_true",
        help="smaller surfaces (a 642-vertex icosphere, 16 eigenpairs): seconds, for trying it out",
    )
    p.add_argument("--force", action="store_true", help="replace the folder of an earlier demo as a whole")
    p.set_defaults(run=run)


def run(args) -> int:  # noqa: ANN001
    """Run ``spmorph demo`` with the parsed ``args``; return the exit status (0 on success)."""
    out: Path = args.out
    check_folder_output(out, force=args.force)
    pictures = available("pyvista") and available("matplotlib") and available("markdown_it")
    if not pictures:
        print('spmorph demo: the pictures and report.html are skipped: they need PyVista, matplotlib and '
              'markdown-it-py; install them with: pip install "spmorph[viz]"', file=sys.stderr)
    level, k, levels = (3, 16, 5) if args.quick else (5, 50, 7)
    torus_size = {"n_major": 32, "n_minor": 16} if args.quick else {}
    progress = Progress(6 if pictures else 5)
    with atomic_folder(make_parents(out), overwrite=args.force) as staging:
        progress(f"icospheres of levels 0..{levels - 1}: area and Euler characteristic")
        rows = []
        for lv in range(levels):
            mesh = shapes.icosphere(lv)
            rows.append(
                (
                    lv,
                    mesh.n_vertices,
                    mesh.n_faces,
                    mesh.area,
                    abs(mesh.area - 4 * np.pi) / (4 * np.pi),
                    mesh.euler_characteristic,
                    mesh.genus,
                )
            )
        refinement = Table.from_rows(
            "sphere_refinement",
            ("level", "vertices", "faces", "area", "relative_area_error", "euler_characteristic", "genus"),
            rows,
            "one icosphere per row: its size, area and topology against the unit sphere's",
        )
        write_csv(staging / "sphere_refinement.csv", refinement.header, refinement.rows())

        sphere = shapes.icosphere(level)
        progress(f"cotan Laplacian (mixed mass) of a {sphere.n_vertices:,}-vertex icosphere: {k} eigenpairs")
        spec = eigs(cast(LaplaceOperator, laplacian(sphere, "cotan", mass="mixed")), k=k)
        exact = shapes.sphere_spectrum(k)
        rel = np.abs(spec.eigenvalues - exact) / np.where(exact > 0, exact, 1.0)
        spectrum = Table.from_rows(
            "sphere_spectrum",
            ("index", "eigenvalue", "exact", "relative_error"),
            [
                (i, float(a), float(b), float(c))
                for i, (a, b, c) in enumerate(zip(spec.eigenvalues, exact, rel, strict=True))
            ],
            f"one eigenvalue of the {sphere.n_vertices:,}-vertex icosphere's cotan Laplacian per row, beside "
            "l(l+1)",
        )
        write_csv(staging / "sphere_spectrum.csv", spectrum.header, spectrum.rows())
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
        torus_spec = eigs(cast(LaplaceOperator, laplacian(torus, "cotan", mass="mixed")), k=21)
        figures = _figures(sphere, spec, exact, torus, torus_spec, quick=args.quick)
        result = StudyResult(
            "demo", (refinement, spectrum), figures, _report(rows, spec, rel, pictures=pictures)
        )
        written: list[Path] = []
        if pictures:
            from ..viz import draw_figures, write_report_html

            progress("pictures: spectrum plot and eigenfunction renders")
            written = draw_figures(figures[:-1], staging)
        progress("interactive viewer of the torus's eigenfunctions; the report")
        from ..viz.html import write_viewer

        viewer = figures[-1]
        assert isinstance(viewer, ViewerSpec)  # _figures puts the viewer last
        write_viewer(staging / "viewer.html", viewer.mesh, dict(viewer.fields), title=viewer.title,
                     caption=viewer.caption)
        files = [*TABLES, "sphere_spectrum.npz", "summary.json", *(p.name for p in written), "viewer.html",
                 "report.md", "meshes"]
        if pictures:
            write_report_html(result, staging, files)
        with atomic_output(staging / "report.md", overwrite=False) as tmp:
            tmp.write_text(result.full_report(), encoding="utf-8")
        write_json(
            staging / "provenance.json",
            provenance(
                args,
                operator=spec.operator,
                options=dict(spec.parameters),
                k=k,
                quick=bool(args.quick),
                pictures=pictures,
                tables={
                    "sphere_refinement.csv": "icosphere area and Euler characteristic by level",
                    "sphere_spectrum.csv": "eigenvalues beside l(l+1)",
                },
            ),
        )
    progress(f"done: results in {out}")
    print(
        f"spmorph demo: icosphere area error {rows[-1][4]:.2e} at level {levels - 1} (Euler characteristic "
        f"{rows[-1][5]}); sphere eigenvalues 1..{k - 1} of {describe_spectrum(spec)} within "
        f"{rel[1:].max():.2%} "
        f"of l(l+1) ({solver_summary(spec)}); wrote {out}/" + ("" if pictures else " (no pictures)")
    )
    return 0


_HARMONICS = {
    1: ("y", "z", "x"),
    2: ("xy", "yz", "3z² − 1", "xz", "x² − y²"),
    3: ("y(3x² − y²)", "xyz", "y(5z² − 1)", "z(5z² − 3)", "x(5z² − 1)", "z(x² − y²)", "x(x² − 3y²)"),
}


def _figures(sphere: TriMesh, spec: Spectrum, exact: np.ndarray, torus: TriMesh, torus_spec: Spectrum,
             *, quick: bool) -> tuple[FigureSpec, ...]:
    """The demo's pictures as figure specifications (drawn by spmorph.viz like a study's)."""
    from ..viz import harmonic_basis

    index = np.arange(spec.eigenvalues.size, dtype=float)
    spectrum = LineFigure(
        "sphere_spectrum",
        "Cotan Laplacian spectrum of the unit sphere against l(l+1)",
        "eigenvalue index i",
        "eigenvalue λᵢ (unit sphere, dimensionless)",
        (
            Series(
                f"cotan, mixed mass ({sphere.n_vertices:,} vertices)",
                index,
                spec.eigenvalues,
                marker="o",
                linestyle="",
            ),
            Series(
                "exact l(l+1)", index, exact, marker="", linestyle="--", drawstyle="steps-mid", color="black"
            ),
        ),
        caption=f"The {spec.eigenvalues.size} smallest eigenvalues of the cotan Laplacian (mixed mass) of a "
        f"{sphere.n_vertices:,}-vertex icosphere "
        "(dots) on the exact spectrum of the unit sphere (dashed staircase: l(l+1), 2l + 1 times, so each "
        "degenerate eigenvalue is a flat tread as wide as its multiplicity).",
        tables=("sphere_spectrum",),
    )
    rows, titles, worst = [], [], 1.0
    for l in (1, 2, 3):  # noqa: E741 - the degree's usual name
        block = spec.eigenvectors[:, l * l : (l + 1) ** 2]
        rotated, match = harmonic_basis(block, sphere.vertices, l, mass=spec.mass)
        worst = min(worst, float(match.min()))
        rows.append(tuple(rotated.T))
        titles.append(
            tuple(
                f"Y{subscript(l)},{subscript(m)} ∝ {poly}"
                for m, poly in zip(range(-l, l + 1), _HARMONICS[l], strict=True)
            )
        )
    row_titles = tuple(
        f"l = {l}\nλ ≈ {spec.eigenvalues[l * l : (l + 1) ** 2].mean():.4g}\n(exact {l * (l + 1)})"
        for l in (1, 2, 3)  # noqa: E741 - the degree's usual name
    )
    sphere_modes = MeshFigure(
        "sphere_eigenfunctions",
        "Sphere eigenfunctions l = 1, 2, 3 in the real spherical harmonics' basis",
        (sphere,),
        tuple(rows),
        row_titles=row_titles,
        cell_titles=tuple(titles),
        cell_size=(120, 120) if quick else (200, 200),
        normalize=True,
        colorbar_label="φ / max|φ| in each panel",
        render_options={"nodal": True, "camera": {"direction": (1.0, 0.7, 0.45), "view_up": (0.0, 0.0, 1.0)}},
        caption="One row per eigenspace l (2l + 1 eigenfunctions of the eigenvalue l(l+1)), with the nodal "
                "curves "
        "in black, seen from above the first octant with z up. The solver's basis of a degenerate "
        "eigenspace is an arbitrary mixture; each eigenspace here is rotated (an orthogonal Procrustes fit "
        "in the mass inner product) to best match the real spherical harmonics Y_lm, so each panel is "
        f"the computed eigenfunction closest to the named polynomial (match ≥ {worst:.4f}, 1 = exact). "
        "Each panel is scaled to its own largest |φ|.",
        tables=("sphere_spectrum",),
    )
    torus_rows = (tuple(range(1, 6)), tuple(range(6, 11)))
    torus_modes = MeshFigure(
        "torus_eigenfunctions",
        "Eigenfunctions 1–10 of the torus (R = 1, r = 0.4)",
        (torus,),
        tuple(tuple(torus_spec.eigenvectors[:, i] for i in row) for row in torus_rows),
        cell_titles=tuple(
            tuple(mode_label(i, float(torus_spec.eigenvalues[i]), digits=4) for i in row)
            for row in torus_rows
        ),
        cell_size=(140, 140) if quick else (240, 240),
        normalize=True,
        colorbar_label="φ / max|φ| in each panel",
        render_options={"nodal": True},
        caption="The first ten non-constant eigenfunctions of the cotan Laplacian (mixed mass) of a torus "
                "with "
        "radii 1 and 0.4, with their nodal curves in black and their eigenvalues above; pairs of equal "
        "eigenvalues are rotations of one pattern round the torus's axis. Each panel is scaled to its "
        "own largest |φ|.",
    )
    viewer = ViewerSpec(
        "viewer",
        "spmorph demo: torus eigenfunctions",
        torus,
        {
            f"eigenfunction {i} (λ = {torus_spec.eigenvalues[i]:.4g})": torus_spec.eigenvectors[:, i]
            for i in range(1, 21)
        },
        caption="The torus's first 20 non-constant eigenfunctions in 3-D: pick one in the list; blue is "
                "negative, "
        "red positive, and the colour bar gives the range.",
    )
    return spectrum, sphere_modes, torus_modes, viewer


def _report(rows: list[tuple], spec: Spectrum, rel: np.ndarray, *, pictures: bool) -> str:
    k, n = spec.eigenvalues.size, spec.eigenvectors.shape[0]
    lines = [
        "# spmorph demo: Laplace–Beltrami spectra of built-in surfaces",
        "",
        f"Icospheres of levels 0 to {rows[-1][0]} approach the unit sphere: at level {rows[-1][0]} the area "
        "is "
        f"within {rows[-1][4]:.2e} of "
        f"4π and the Euler characteristic is {rows[-1][5]} (`sphere_refinement.csv`).",
        "",
        f"The cotan Laplacian (mixed mass) of the {n:,}-vertex icosphere has its eigenvalues 1 to {k - 1} "
        "within "
        f"{rel[1:].max():.2%} of l(l+1) (`sphere_spectrum.csv`, `sphere_spectrum.npz`; "
        f"{solver_summary(spec)}).",
        "",
    ]
    if pictures:
        lines += [
            "![](sphere_spectrum.png)",
            "",
            "The eigenfunctions of the sphere and of a torus, and a viewer of the torus's first 20 "
            "(`viewer.html`):",
            "",
            "![](sphere_eigenfunctions.png)",
            "",
            "![](torus_eigenfunctions.png)",
            "",
        ]
    else:
        lines += [
            'The pictures were left out: they need PyVista and matplotlib (`pip install "spmorph[viz]"`).',
            "",
        ]
    lines += ["The meshes are in `meshes/`, their summaries in `summary.json`.", ""]
    return "\n".join(lines)
