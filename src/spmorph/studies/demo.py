"""The demo: spmorph's main job on built-in surfaces, with exact answers to compare against.

1. icospheres under refinement: area and Euler characteristic against the
   unit sphere's (the ``sphere_refinement`` table);
2. the cotangent Laplacian (mixed mass) of an icosphere: its smallest
   eigenvalues beside the exact ``l(l+1)`` (the ``sphere_spectrum`` table);
3. a torus and an ellipsoid with their summaries, and the torus's first
   eigenfunctions;
4. figures: the sphere spectrum against ``l(l+1)``, the sphere's
   eigenfunctions in the real spherical harmonics' basis, the torus's with
   their nodal curves, and an interactive viewer of the torus's first 20.

:func:`demo_study` computes it all and never writes or draws; ``spmorph demo``
writes the tables, figures and report, the spectrum, the meshes and their
summaries.  The demo reproduces no paper, so it has no claims ledger: its
checks are against the exact values in its tables.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import cast

import numpy as np

from .._typing import FloatArray, ProgressCallback
from ..errors import check_integer
from ..geometry import TriMesh, shapes, summarize
from ..operators import laplacian
from ..operators.base import LaplaceOperator
from ..spectral import Spectrum, eigs
from ..spectral.bases import harmonic_basis
from .results import (
    FigureSpec,
    LineFigure,
    MeshFigure,
    Series,
    StepReporter,
    StudyResult,
    Table,
    ViewerSpec,
    mode_label,
    subscript,
)

__all__ = ["DemoConfig", "DemoRun", "demo_study"]

#: The real spherical harmonics of degrees 1 to 3 as polynomials on the unit sphere, m = −l..l.
_HARMONICS = {
    1: ("y", "z", "x"),
    2: ("xy", "yz", "3z² − 1", "xz", "x² − y²"),
    3: ("y(3x² − y²)", "xyz", "y(5z² − 1)", "z(5z² − 3)", "x(5z² − 1)", "z(x² − y²)", "x(x² − 3y²)"),
}

#: Eigenfunctions of the torus in the viewer (1..20, the constant one left out).
_VIEWER_MODES = 20


@dataclass(frozen=True)
class DemoConfig:
    """What :func:`demo_study` computes; :meth:`quick_config` runs in seconds.

    Parameters
    ----------
    level : int
        Subdivision level of the icosphere whose spectrum is computed (5: 10,242 vertices).
    k : int
        Eigenpairs of the sphere, at least 16 (the eigenspaces l = 0..3).
    levels : int
        Icospheres of levels ``0 .. levels − 1`` in the refinement table.
    torus_size : mapping of str to int
        ``n_major`` and ``n_minor`` of :func:`spmorph.shapes.torus` (empty: its defaults).
    cell, torus_cell : int
        Pixel size of a panel of the sphere's and of the torus's eigenfunctions.
    pictures : bool
        Whether the report shows the figures (``spmorph demo`` draws them only with the
        ``viz`` extra) or says that they were left out.
    quick : bool
        Whether this is the quick configuration (recorded in the parameters).
    """

    level: int = 5
    k: int = 50
    levels: int = 7
    torus_size: Mapping[str, int] = field(default_factory=dict)
    cell: int = 200
    torus_cell: int = 240
    pictures: bool = True
    quick: bool = False

    @classmethod
    def quick_config(cls, *, pictures: bool = True) -> DemoConfig:
        """A 642-vertex icosphere, 16 eigenpairs, a 32 × 16 torus: seconds.

        Parameters
        ----------
        pictures : bool
            As :attr:`pictures`.

        Returns
        -------
        DemoConfig
        """
        return cls(level=3, k=16, levels=5, torus_size={"n_major": 32, "n_minor": 16}, cell=120,
                   torus_cell=140, pictures=pictures, quick=True)


@dataclass(frozen=True)
class DemoRun:
    """What :func:`demo_study` computed: the study's result and what ``spmorph demo`` writes beside it.

    Parameters
    ----------
    result : StudyResult
        The tables ``sphere_refinement`` and ``sphere_spectrum``, the figures (the viewer
        last) and the report.
    spectrum : Spectrum
        The icosphere's spectrum.
    surfaces : mapping of str to TriMesh
        The icosphere (``icosphere<level>``), the torus and the ellipsoid.
    summary : mapping of str to object
        Each surface's :func:`spmorph.geometry.summarize` as a dictionary, and the sphere
        spectrum's operator, parameters and largest relative error.
    max_relative_error : float
        The largest relative error of the sphere's eigenvalues 1..k−1 against ``l(l+1)``.
    """

    result: StudyResult
    spectrum: Spectrum
    surfaces: Mapping[str, TriMesh]
    summary: Mapping[str, object]
    max_relative_error: float


def demo_study(config: DemoConfig | None = None, *, progress: ProgressCallback | None = None) -> DemoRun:
    """Run the demo (see the module docstring).

    Parameters
    ----------
    config : DemoConfig, optional
        Default :class:`DemoConfig` (a 10,242-vertex icosphere and 50 eigenpairs: seconds
        to a minute on two cores); ``DemoConfig.quick_config()`` runs in seconds.
    progress : callable, optional
        ``progress(done, total, message)`` after each of the three steps.

    Returns
    -------
    DemoRun
        The study's result with the surfaces, the spectrum and their summary.

    Examples
    --------
    >>> run = demo_study(DemoConfig(level=2, k=16, levels=3, quick=True))
    >>> [t.name for t in run.result.tables]
    ['sphere_refinement', 'sphere_spectrum']
    >>> bool(run.max_relative_error < 0.1)   # l(l+1) on a 162-vertex icosphere
    True
    """
    cfg = config if config is not None else DemoConfig()
    level = check_integer("level", cfg.level, minimum=1)
    k = check_integer("k", cfg.k, minimum=16)  # the figures show the eigenspaces l = 0..3
    levels = check_integer("levels", cfg.levels, minimum=1)
    tick = StepReporter(3, progress)

    rows = []
    for lv in range(levels):
        mesh = shapes.icosphere(lv)
        rows.append((lv, mesh.n_vertices, mesh.n_faces, mesh.area, abs(mesh.area - 4 * np.pi) / (4 * np.pi),
                     mesh.euler_characteristic, mesh.genus))
    refinement = Table.from_rows(
        "sphere_refinement",
        ("level", "vertices", "faces", "area", "relative_area_error", "euler_characteristic", "genus"),
        rows,
        "one icosphere per row: its size, area and topology against the unit sphere's",
    )
    tick(f"icospheres of levels 0..{levels - 1}: area and Euler characteristic")

    sphere = shapes.icosphere(level)
    spec = eigs(cast(LaplaceOperator, laplacian(sphere, "cotan", mass="mixed")), k=k)
    exact = shapes.sphere_spectrum(k)
    rel = np.abs(spec.eigenvalues - exact) / np.where(exact > 0, exact, 1.0)
    spectrum = Table.from_rows(
        "sphere_spectrum",
        ("index", "eigenvalue", "exact", "relative_error"),
        [(i, float(a), float(b), float(c))
         for i, (a, b, c) in enumerate(zip(spec.eigenvalues, exact, rel, strict=True))],
        f"one eigenvalue of the {sphere.n_vertices:,}-vertex icosphere's cotan Laplacian per row, beside "
        "l(l+1)",
    )
    tick(f"cotan Laplacian (mixed mass) of a {sphere.n_vertices:,}-vertex icosphere: {k} eigenpairs")

    surfaces = {f"icosphere{level}": sphere, "torus": shapes.torus(1.0, 0.4, **dict(cfg.torus_size)),
                "ellipsoid": shapes.ellipsoid(1.0, 0.8, 0.6, level=level - 1)}
    summary: dict[str, object] = {name: summarize(mesh).to_dict() for name, mesh in surfaces.items()}
    summary["sphere_spectrum"] = {
        "operator": spec.operator, "parameters": dict(spec.parameters),
        "max_relative_error_vs_l(l+1)": float(rel[1:].max()),
    }
    torus = surfaces["torus"]
    torus_spec = eigs(cast(LaplaceOperator, laplacian(torus, "cotan", mass="mixed")), k=_VIEWER_MODES + 1)
    tick("torus and ellipsoid: meshes, summaries and the torus's eigenfunctions")

    figures = demo_figures(sphere, spec, exact, torus, torus_spec, cell=cfg.cell, torus_cell=cfg.torus_cell)
    report = _report(rows, spec, rel, pictures=cfg.pictures)
    parameters = {"operator": spec.operator, "options": dict(spec.parameters), "level": level, "k": k,
                  "levels": levels, "torus_size": dict(cfg.torus_size), "quick": cfg.quick,
                  "pictures": cfg.pictures}
    result = StudyResult("demo", (refinement, spectrum), figures, report, parameters)
    return DemoRun(result, spec, surfaces, summary, float(rel[1:].max()))


def demo_figures(sphere: TriMesh, spec: Spectrum, exact: FloatArray, torus: TriMesh, torus_spec: Spectrum,
                 *, cell: int = 200, torus_cell: int = 240) -> tuple[FigureSpec, ...]:
    """The demo's figures as specifications (drawn by :func:`spmorph.viz.draw_figures`), the viewer last.

    Parameters
    ----------
    sphere : TriMesh
        The icosphere.
    spec : Spectrum
        Its spectrum, with at least the 16 eigenpairs of ``l = 0..3``.
    exact : (k,) ndarray
        ``l(l+1)``, each ``2l + 1`` times (:func:`spmorph.shapes.sphere_spectrum`).
    torus : TriMesh
        The torus (radii 1 and 0.4).
    torus_spec : Spectrum
        Its spectrum, with at least 21 eigenpairs.
    cell, torus_cell : int, optional
        Pixel size of a panel of the sphere's and of the torus's eigenfunctions.

    Returns
    -------
    tuple of figure specifications
        The sphere spectrum (a line figure), the sphere's and the torus's
        eigenfunctions (mesh figures) and the torus viewer.
    """
    index = np.arange(spec.eigenvalues.size, dtype=float)
    spectrum = LineFigure(
        "sphere_spectrum",
        "Cotan Laplacian spectrum of the unit sphere against l(l+1)",
        "eigenvalue index i",
        "eigenvalue λᵢ (unit sphere, dimensionless)",
        (
            Series(f"cotan, mixed mass ({sphere.n_vertices:,} vertices)", index, spec.eigenvalues, marker="o",
                   linestyle=""),
            Series("exact l(l+1)", index, exact, marker="", linestyle="--", drawstyle="steps-mid",
                   color="black"),
        ),
        caption=f"The {spec.eigenvalues.size} smallest eigenvalues of the cotan Laplacian (mixed mass) of a "
        f"{sphere.n_vertices:,}-vertex icosphere (dots) on the exact spectrum of the unit sphere (dashed "
        "staircase: l(l+1), 2l + 1 times, so each degenerate eigenvalue is a flat tread as wide as its "
        "multiplicity).",
        tables=("sphere_spectrum",),
    )
    rows, titles, worst = [], [], 1.0
    for l in (1, 2, 3):  # noqa: E741 - the degree's usual name
        block = spec.eigenvectors[:, l * l : (l + 1) ** 2]
        rotated, match = harmonic_basis(block, sphere.vertices, l, mass=spec.mass)
        worst = min(worst, float(match.min()))
        rows.append(tuple(rotated.T))
        titles.append(tuple(f"Y{subscript(l)},{subscript(m)} ∝ {poly}"
                            for m, poly in zip(range(-l, l + 1), _HARMONICS[l], strict=True)))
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
        cell_size=(cell, cell),
        normalize=True,
        colorbar_label="φ / max|φ| in each panel",
        render_options={"nodal": True, "camera": {"direction": (1.0, 0.7, 0.45), "view_up": (0.0, 0.0, 1.0)}},
        caption="One row per eigenspace l (2l + 1 eigenfunctions of the eigenvalue l(l+1)), with the nodal "
        "curves in black, seen from above the first octant with z up. The solver's basis of a degenerate "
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
        cell_titles=tuple(tuple(mode_label(i, float(torus_spec.eigenvalues[i]), digits=4) for i in row)
                          for row in torus_rows),
        cell_size=(torus_cell, torus_cell),
        normalize=True,
        colorbar_label="φ / max|φ| in each panel",
        render_options={"nodal": True},
        caption="The first ten non-constant eigenfunctions of the cotan Laplacian (mixed mass) of a torus "
        "with radii 1 and 0.4, with their nodal curves in black and their eigenvalues above; pairs of equal "
        "eigenvalues are rotations of one pattern round the torus's axis. Each panel is scaled to its "
        "own largest |φ|.",
    )
    viewer = ViewerSpec(
        "viewer",
        "spmorph demo: torus eigenfunctions",
        torus,
        {f"eigenfunction {i} (λ = {torus_spec.eigenvalues[i]:.4g})": torus_spec.eigenvectors[:, i]
         for i in range(1, _VIEWER_MODES + 1)},
        caption=f"The torus's first {_VIEWER_MODES} non-constant eigenfunctions in 3-D: pick one in the "
                "list; "
        "blue is negative, red positive, and the colour bar gives the range.",
    )
    return spectrum, sphere_modes, torus_modes, viewer


def _report(rows: list[tuple[int, int, int, float, float, int, int]], spec: Spectrum, rel: FloatArray, *,
            pictures: bool) -> str:
    """The demo's Markdown report: the two headline numbers, then the pictures or why they are missing."""
    k, n = spec.eigenvalues.size, spec.eigenvectors.shape[0]
    solver = spec.solver.summary() if spec.solver is not None else "solver not recorded"
    last = rows[-1]
    lines = [
        "# spmorph demo: Laplace–Beltrami spectra of built-in surfaces",
        "",
        f"Icospheres of levels 0 to {last[0]} approach the unit sphere: at level {last[0]} the area is "
        f"within {last[4]:.2e} of 4π and the Euler characteristic is {last[5]} (`sphere_refinement.csv`).",
        "",
        f"The cotan Laplacian (mixed mass) of the {n:,}-vertex icosphere has its eigenvalues 1 to {k - 1} "
        f"within {rel[1:].max():.2%} of l(l+1) (`sphere_spectrum.csv`, `sphere_spectrum.npz`; {solver}).",
        "",
    ]
    if pictures:
        lines += [
            "![](sphere_spectrum.png)",
            "",
            "The eigenfunctions of the sphere and of a torus, and a viewer of the torus's first "
            f"{_VIEWER_MODES} (`viewer.html`):",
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
