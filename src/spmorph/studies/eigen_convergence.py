"""Eigenvalue convergence of Lagrange finite elements (P1, P2, P3), flat and curved, on three closed surfaces.

For the unit sphere (exact ``l(l+1)``), a ring torus and an ellipsoid
(reference eigenvalues from a very fine P3 solve on curved elements, stated
in the tables and the report) the relative error of the first ``k`` non-zero
eigenvalues is measured against the number of degrees of freedom under
uniform refinement, for

* P1 (the cotangent stiffness with the linear-FEM mass),
* P2 and P3 on the mesh's flat triangles,
* P2 and P3 on curved elements through the exact surface (``project``),
* P2 and P3 on curved elements through the PN-triangle estimate of the
  surface from the mesh's vertex normals (what a scan gets),

with the convergence rate in the mesh size fitted over the three finest
refinements.  The expected rates are ``h^(2p)`` for degree ``p`` on a
geometry of sufficient order (Dziuk 1988; Demlow 2009) and ``h²`` on flat
triangles, whatever the degree.

References
----------
M. Reuter, F.-E. Wolter and N. Peinecke, "Laplace–Beltrami spectra as
'Shape-DNA' of surfaces and solids", Computer-Aided Design 38(4), 2006.
G. Dziuk, "Finite elements for the Beltrami operator on arbitrary surfaces",
Lecture Notes in Mathematics 1357, 1988.  A. Demlow, "Higher-order finite
element methods and pointwise error estimates for elliptic problems on
surfaces", SIAM J. Numer. Anal. 47(2), 2009.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import cast

import numpy as np

from .._typing import FloatArray
from ..errors import DegenerateFaceError
from ..geometry import TriMesh, shapes
from ..operators import LaplaceOperator, laplacian
from ..spectral import eigs
from .results import LineFigure, Series, Table, markdown_table

__all__ = ["ConvergenceConfig", "Surface", "SURFACES", "VARIANTS", "eigen_convergence", "surface"]


@dataclass(frozen=True)
class ConvergenceConfig:
    """What :func:`eigen_convergence` computes."""

    eigenvalues: int = 49
    """Non-zero eigenvalues compared (the first 49 are l = 1..6 on the sphere)."""
    max_dofs: int = 45_000
    """The largest problem solved in a refinement series (the reference solves excepted)."""
    refinements: int = 7
    """Meshes per surface (fewer when ``max_dofs`` stops a series earlier)."""
    coarser_reference: int = 0
    """Refinements below each surface's :attr:`Surface.reference_refinement` for the reference solves.

    Quick runs use a coarser reference.
    """


@dataclass(frozen=True)
class Surface:
    """A closed surface: its meshes under refinement, its projection and (the sphere's) exact eigenvalues."""

    name: str
    description: str
    mesh: Callable[[int], TriMesh]
    project: Callable[[FloatArray], FloatArray]
    exact: Callable[[int], FloatArray] | None = None
    reference_refinement: int = 0
    """Without exact eigenvalues: the refinement of the reference P3 solve (P3 series stop below it)."""


_SUBSCRIPTS = str.maketrans("0123456789", "₀₁₂₃₄₅₆₇₈₉")
_R, _r = 1.0, 0.4
_AXES = (1.5, 1.0, 0.7)


def _torus(j: int) -> TriMesh:
    return shapes.torus(_R, _r, n_major=8 * 2**j, n_minor=4 * 2**j)


def _ellipsoid(j: int) -> TriMesh:
    return shapes.ellipsoid(*_AXES, level=j)


SURFACES: tuple[Surface, ...] = (
    Surface("sphere", "unit sphere, icospheres of levels 0, 1, ...", shapes.icosphere,
            shapes.sphere_projection(), shapes.sphere_spectrum),
    Surface("torus", f"torus R = {_R:g}, r = {_r:g}, (u, v) grids 8·2^j × 4·2^j", _torus,
            shapes.torus_projection(_R, _r), reference_refinement=4),
    Surface("ellipsoid",
            f"ellipsoid {', '.join(f'{a:g}' for a in _AXES)}, scaled icospheres of levels 0, 1, ...",
            _ellipsoid, shapes.ellipsoid_projection(*_AXES), reference_refinement=5),
)

#: A matplotlib line style: a name or ``(offset, (on, off, ...))``.
_LineStyle = str | tuple[float, tuple[float, ...]]

VARIANTS: tuple[tuple[str, int, str, bool, str, _LineStyle, str], ...] = (
    # solid: P1; dotted: flat; dash-dot: curved on the exact surface; dashed: curved on the PN estimate
    ("P1 (cotan, FEM mass)", 1, "flat", False, "C0", "-", "o"),
    ("P2 flat", 2, "flat", False, "C1", (0, (1, 1.5)), "s"),
    ("P3 flat", 3, "flat", False, "C2", (0, (1, 4)), "^"),
    ("P2 curved (exact surface)", 2, "curved", True, "C3", (0, (6, 2, 1, 2)), "D"),
    ("P3 curved (exact surface)", 3, "curved", True, "C4", (0, (6, 2, 1, 2, 1, 2)), "v"),
    ("P2 curved (PN estimate)", 2, "curved", False, "C5", (0, (4, 2)), "P"),
    ("P3 curved (PN estimate)", 3, "curved", False, "C6", (0, (10, 3)), "X"),
)
"""``(label, order, geometry, on the exact surface, colour, line style, marker)`` of each series."""


def surface(name: str) -> Surface:
    """One of :data:`SURFACES` by name.

    Parameters
    ----------
    name : str
        ``"sphere"``, ``"torus"`` or ``"ellipsoid"``.

    Returns
    -------
    Surface
    """
    return next(s for s in SURFACES if s.name == name)


def _dofs(mesh: TriMesh, order: int) -> int:
    return mesh.n_vertices + (order - 1) * mesh.n_edges + (order - 1) * (order - 2) // 2 * mesh.n_faces


def _spectrum(mesh: TriMesh, order: int, geometry: str, project: object, k: int) -> FloatArray:
    op = cast(LaplaceOperator, laplacian(mesh, "fem", order=order, geometry=geometry, project=project))
    return eigs(op, k + 1).eigenvalues[1:]


def _slope(x: Sequence[float], y: Sequence[float]) -> float:
    return float(np.polyfit(np.log(np.asarray(x)), np.log(np.asarray(y)), 1)[0])


def eigen_convergence(config: ConvergenceConfig | None = None, *,
                      step: Callable[[str], None] | None = None, surfaces: Sequence[Surface] = SURFACES
                      ) -> tuple[tuple[Table, ...], tuple[LineFigure, ...], str]:
    """The tables, figures (one per surface) and the report section of the convergence study.

    Parameters
    ----------
    config : ConvergenceConfig, optional
        The eigenvalues, the largest problem and the reference; default :class:`ConvergenceConfig`.
    step : callable, optional
        ``step(message)`` after each reference solve and each surface.
    surfaces : sequence of Surface, optional
        The surfaces; default :data:`SURFACES`.

    Returns
    -------
    tables
        ``eigen_convergence`` (one row per surface, variant and mesh),
        ``eigen_rates`` (fitted rates) and ``eigen_reference`` (the reference
        eigenvalues and how they were obtained).
    figures
        ``eigen_convergence_<surface>``: max relative error against degrees
        of freedom, log–log, one series per variant.
    report
        Markdown.
    """
    cfg = config or ConvergenceConfig()
    k = int(cfg.eigenvalues)
    rows: list[tuple[object, ...]] = []
    rate_rows: list[tuple[object, ...]] = []
    ref_rows: list[tuple[object, ...]] = []
    figures: list[LineFigure] = []
    for surf in surfaces:
        j_ref = max(1, surf.reference_refinement - cfg.coarser_reference)
        if surf.exact is not None:
            reference = surf.exact(k + 1)[1:]
            ref_note = "exact l(l+1)"
        else:
            t0 = time.perf_counter()
            mesh = surf.mesh(j_ref)
            reference = _spectrum(mesh, 3, "curved", surf.project, k)
            # its own error, estimated from the next coarser solve and the h⁶ rate (Richardson)
            coarser = _spectrum(surf.mesh(j_ref - 1), 3, "curved", surf.project, k)
            own = float(np.max(np.abs(coarser - reference) / reference)) / (2**6 - 1)
            ref_note = (f"P3 curved (exact surface, quartic maps) at refinement {j_ref}, {mesh.n_vertices} "
                        f"vertices, {_dofs(mesh, 3)} degrees of freedom; its own max relative error, "
                        f"estimated from refinement {j_ref - 1} and the h⁶ rate: {own:.1g}")
            if step is not None:
                step(f"{surf.name}: reference P3 solve ({_dofs(mesh, 3)} dofs, "
                     f"{time.perf_counter() - t0:.0f} s)")
        for i, lam in enumerate(reference, 1):
            ref_rows.append((surf.name, i, float(lam), ref_note))
        series: list[Series] = []
        for label, order, geometry, projected, colour, style, marker in VARIANTS:
            dofs, errs, edges = [], [], []
            for j in range(cfg.refinements):
                if surf.exact is None and order == 3 and j >= j_ref:
                    break
                mesh = surf.mesh(j)
                n = _dofs(mesh, order)
                if n > cfg.max_dofs:
                    break
                if n <= k + 2:
                    continue
                t0 = time.perf_counter()
                try:
                    lam = _spectrum(mesh, order, geometry, surf.project if projected else None, k)
                except DegenerateFaceError:  # a mesh too coarse for the surface: curved elements fold over
                    continue
                rel = np.abs(lam - reference) / reference
                h = float(np.mean(mesh.unique_edge_lengths))
                nodes = ("exact" if projected else "PN estimate" if geometry == "curved" and order > 1
                         else "flat")
                rows.append((surf.name, label, order, geometry, nodes, j,
                             mesh.n_vertices, n, h, float(rel.max()), float(rel.mean()),
                             time.perf_counter() - t0))
                dofs.append(n)
                errs.append(float(rel.max()))
                edges.append(h)
            if len(errs) >= 2:
                use = slice(max(0, len(errs) - 3), len(errs))
                rate = _slope(edges[use], errs[use])
                rate_rows.append((surf.name, label, order, geometry, rate, -_slope(dofs[use], errs[use]),
                                  len(errs[use]), dofs[-1], errs[-1]))
                name = f"{label}: h^{rate:.1f}"
            else:
                name = label
            if errs:
                series.append(Series(name, np.array(dofs, float), np.array(errs), marker=marker,
                                     linestyle=style, color=colour))
        if step is not None:
            step(f"{surf.name}: eigenvalue convergence of {len(VARIANTS)} element variants")
        figures.append(LineFigure(
            f"eigen_convergence_{surf.name}",
            f"Finite elements on the {surf.name}: first {k} non-zero eigenvalues",
            "degrees of freedom", f"max relative error of λ₁ … λ{str(k).translate(_SUBSCRIPTS)}",
                                  tuple(series),
            logx=True, logy=True,
            caption=(f"{surf.description}; reference: {ref_note}. Each curve is one element variant under "
                     "uniform refinement; its label gives the rate in the mesh size h fitted over the three "
                     "finest meshes (h ∝ dofs^(−1/2), so a slope of −2 in this plot is h⁴).")))
    tables = (
        Table.from_rows("eigen_convergence",
                        ("surface", "variant", "order", "geometry", "surface_nodes", "refinement",
                         "n_vertices", "dofs", "mean_edge", "max_rel_error", "mean_rel_error",
                         "seconds"), rows,
                        f"relative error of the first {k} non-zero eigenvalues of one element variant on one "
                        "mesh (surface_nodes: exact = projected onto the surface, PN estimate = on the PN "
                        "triangles, flat = on the mesh's triangles)"),
        Table.from_rows("eigen_rates", ("surface", "variant", "order", "geometry", "rate_h", "rate_dofs",
                                        "meshes_fitted", "finest_dofs", "finest_max_rel_error"), rate_rows,
                        "least-squares slope of log(max relative error) against log(mean edge length) "
                        "(rate_h) and against log(1/dofs) (rate_dofs) over the three finest meshes"),
        Table.from_rows("eigen_reference", ("surface", "index", "eigenvalue", "source"), ref_rows,
                        "the reference eigenvalues of each surface and where they come from"),
    )
    return tables, tuple(figures), _report(tables, figures, k)


def _report(tables: tuple[Table, ...], figures: Sequence[LineFigure], k: int) -> str:
    data, rates, reference = tables
    lines = ["## Higher-order finite elements: eigenvalue convergence", "",
             f"Relative error of the first {k} non-zero eigenvalues of `spmorph.laplacian(mesh, \"fem\", "
             "order=p, geometry=...)` under uniform refinement: P1 (cotan with the FEM mass), P2 and P3 on "
             "flat triangles, on curved elements through the exact surface (`project=`) and through the "
             "PN-triangle estimate of the surface from the vertex normals. Expected: h^(2p) on an accurate "
             "geometry, h² on flat triangles.", ""]
    for surf in dict.fromkeys(reference.column("surface").tolist()):
        source = reference.where(surface=surf).column("source")[0]
        lines.append(f"- {surf}: reference {source}.")
    lines += ["", markdown_table(("surface", "variant", "rate in h", "finest dofs", "finest max error"),
                                 [(r[0], r[1], r[4], r[7], r[8]) for r in rates.rows()], floats=".3g"), ""]
    for fig in figures:
        lines += [f"![{fig.title}]({fig.name}.png)", "", f"*{fig.caption}*", ""]
    best = {}
    for surf in dict.fromkeys(data.column("surface").tolist()):
        t = data.where(surface=surf)
        p1 = t.where(variant=VARIANTS[0][0])
        p2 = t.where(variant=VARIANTS[3][0])
        if p1.n_rows and p2.n_rows:
            target = float(p1.column("max_rel_error")[-1])
            ok = [(int(n), float(e))
                  for n, e in zip(p2.column("dofs"), p2.column("max_rel_error"), strict=True)
                  if float(e) <= target]
            if ok:
                best[surf] = (int(p1.column("dofs")[-1]), target, ok[0][0], ok[0][1])
    if best:
        lines += ["", "Degrees of freedom for P1's finest accuracy: "
                  + "; ".join(f"{s}: P1 needs {a} dofs for {b:.2g}, curved P2 reaches {d:.2g} with {c}"
                              for s, (a, b, c, d) in best.items()) + "."]
    return "\n".join(lines + [""])


def rate_of(tables: tuple[Table, ...], surface_name: str, variant: str) -> float:
    """The fitted ``h`` rate of one series (``nan`` when it was not fitted)."""
    t = tables[1].where(surface=surface_name, variant=variant)
    return float(t.column("rate_h")[0]) if t.n_rows else math.nan
