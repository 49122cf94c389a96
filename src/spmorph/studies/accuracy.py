"""How accurately discrete Laplacians reproduce the sphere's: the SP-MORPH comparisons, tested claim by claim.

:func:`accuracy_study` applies cotan (mixed mass), ``heat`` and
``heat-voronoi`` (Belkin, Sun & Wang 2008) to ``f = x²`` on the unit sphere,
whose exact Laplacian is ``2 − 6x²``, and to the spherical harmonic ``Y₃¹``
(``ΔY = −12 Y``), and measures the normalized L2 error
``‖Δf − Δ_h f‖ / ‖Δf‖`` in two norms: the plain vertex sum
``(Σ_i e_i²)^½`` (the report's) and the area-weighted one
``(Σ_i A_i e_i²)^½`` with ``A_i`` the mixed Voronoi areas (the same weights
for every operator).  It does so

* on the report's sphere discretizations of about 8,000 points:
  latitude–longitude points (uniform in the azimuth–elevation plane, dense
  at the poles) triangulated as a program would triangulate them (their
  convex hull, the spherical Delaunay triangulation: ``latlon``) and as a
  structured grid split (``latlon-grid``), two near-uniform ones (an
  icosahedral geodesic sphere and Fibonacci spiral points) and random
  uniform points, for the heat operators over a log range of ``h``, with
  the pole-against-equator errors, the error against the triangles' edge
  ratios and the agreement of the error patterns between the near-uniform
  spheres;
* over a sweep of densities (Fibonacci, both lat–long triangulations and
  random points), giving the error against ``h`` per density (the report's
  Fig. 5 and 7), the optimal ``h`` against the mean edge length ``ē`` (with
  a fit ``h* = C ē^p``) and the observed convergence rates;
* on one point set with a controlled spread of vertex valences (a geodesic
  sphere with more and more edges flipped), for the heat operator's valence
  sensitivity;
* on the cost (non-zeros, bytes, build time) of the assembled heat operator
  against ``h``;
* on the eigenvalues (``l(l+1)``, multiplicity ``2l+1``) of each operator;
* with geodesic instead of Euclidean distances in the kernel (small meshes);
* for the curvature estimates of :mod:`spmorph.geometry.curvature` on
  spheres, an ellipsoid and a torus;
* and for the eigenvalues of Lagrange finite elements of order 1 to 3, flat
  and curved, against degrees of freedom on a sphere, a torus and an
  ellipsoid (:mod:`spmorph.studies.eigen_convergence`).

Each claim of the report these numbers touch is restated and judged with a
literal threshold (:mod:`spmorph.studies.accuracy_claims`); the ledger opens
the report.

The heat operators' errors over many ``h`` come from
:func:`spmorph.operators.heat.heat_apply` (one neighbour search, no matrix),
which computes exactly ``op.apply`` of :func:`spmorph.laplacian`'s heat
operators (a test checks this); eigenvalues use the assembled operators.
"""

# ruff: noqa: E741 - l is the standard name of a spherical-harmonic degree

from __future__ import annotations

import math
import time
from collections.abc import Sequence
from dataclasses import dataclass
from typing import cast

import numpy as np

from .._typing import FloatArray, ProgressCallback
from ..errors import OptionError
from ..geometry import TriMesh, curvatures, mixed_areas, shapes
from ..geometry.edits import random_edge_flips
from ..operators import LaplaceOperator, laplacian
from ..operators.cotan import mass_matrix_from_lengths
from ..operators.heat import (
    DEFAULT_CUTOFF,
    DEFAULT_H_EXPONENT,
    DEFAULT_H_FACTOR,
    default_h,
    heat_apply,
    heat_operator_from_pairs,
    heat_pairs,
)
from ..spectral import eigs
from . import accuracy_claims as ac
from .claims import Claim
from .eigen_convergence import ConvergenceConfig, eigen_convergence
from .results import (
    BarFigure,
    LineFigure,
    MeshFigure,
    Series,
    StepReporter,
    StudyResult,
    Table,
    markdown_table,
)

__all__ = ["AccuracyConfig", "accuracy_study", "sphere_discretization", "DISCRETIZATIONS", "OPERATORS",
           "FUNCTIONS", "REPORT_SPHERES", "NEAR_UNIFORM", "UNEVEN", "relative_error",
           "continuous_heat_eigenvalue", "pole_equator_ratio", "POLE_Z", "EQUATOR_Z"]

#: The sphere discretizations: the report's lat-long points in two triangulations, two near-uniform ones,
#: random.
DISCRETIZATIONS: tuple[str, ...] = ("latlon", "latlon-grid", "icosphere", "fibonacci", "random")
#: The three spheres of the report's Fig. 3 and 4 (lat-long and the two near-uniform ones).
REPORT_SPHERES: tuple[str, ...] = ("latlon", "icosphere", "fibonacci")
#: The near-uniform spheres (consistency is the spread of an operator's error over them).
NEAR_UNIFORM: tuple[str, ...] = ("icosphere", "fibonacci")
#: The report's uneven triangulations (its Fig. 6 and 7).
UNEVEN: tuple[str, ...] = ("latlon", "random")
#: The operators compared.
OPERATORS: tuple[str, ...] = ("cotan", "heat", "heat-voronoi")
#: Test functions: x² (exact Δ = 2 − 6x²) and the real spherical harmonic Y_3^1 (exact Δ = −12 Y).
FUNCTIONS: tuple[str, ...] = ("x^2", "Y_3^1")
#: The poles and the equator band of the pole-against-equator comparison (``|z|`` of the unit sphere).
POLE_Z, EQUATOR_Z = 0.95, 0.2
#: The range of the exact Δx² = 2 − 6x² on the unit sphere (its colour scale in Fig. 3).
_X2_RANGE = (-4.0, 2.0)
_HEAT = ("heat", "heat-voronoi")
_DESCRIPTION = {
    "latlon": "latitude-longitude points (uniform in azimuth-elevation, dense at the poles), convex hull "
              "(spherical Delaunay)",
    "latlon-grid": "the same latitude-longitude points, every quad split along the same diagonal",
    "icosphere": "icosahedral geodesic sphere, 10ν² + 2 vertices (near-uniform)",
    "fibonacci": "Fibonacci spiral points, convex hull (near-uniform)",
    "random": "uniform random points, convex hull",
}


@dataclass(frozen=True)
class AccuracyConfig:
    """What :func:`accuracy_study` computes; :meth:`quick_config` is a configuration that runs in seconds."""

    n_points: int = 8000
    """Points of each main discretization (about: lat-long and the geodesic sphere take the nearest count)."""
    sizes: tuple[int, ...] = (500, 1000, 2000, 4000, 8000)
    """Point counts of the density sweep."""
    h_factors: tuple[float, ...] = (0.25, 0.5, 1.0, 2.0, 4.0, 8.0)
    """``h / ē²`` of the sweep (``ē`` the mean edge length of each mesh)."""
    eig_points: int = 1000
    """Points of the meshes whose first 25 eigenvalues are compared (0 skips it)."""
    geodesic_points: int = 2562
    """Points of the meshes of the geodesic-distance comparison (0 skips it)."""
    curvature_level: int = 5
    """Icosphere level of the ellipsoid; the torus has ``32·2^(level−3)`` × half that vertices."""
    cutoff: float = DEFAULT_CUTOFF
    seed: int = 0
    quick: bool = False
    density_kinds: tuple[str, ...] = ("fibonacci", "latlon", "latlon-grid", "random")
    """Discretizations of the density sweep (the first is the near-uniform one of the report's Fig. 5)."""
    map_cell: int = 300
    """Pixel size of each error-map cell."""
    valence_points: int = 2562
    """Points of the geodesic sphere of the valence experiment (0 skips it)."""
    valence_flips: tuple[float, ...] = (0.0, 0.05, 0.1, 0.2, 0.3)
    """Shares of its edges flipped, in increasing order (the first should be 0: the unflipped sphere)."""
    cost_points: int = 2000
    """Points of the Fibonacci sphere whose assembled heat operator is timed over the h grid (0 skips it)."""
    fem_eigenvalues: int = 15
    """Non-zero eigenvalues of the finite-element convergence study (15: degrees l = 1..3 on the sphere)."""
    fem_max_dofs: int = 3000
    """Largest problem of its refinement series (0 skips that part)."""
    fem_coarser_reference: int = 2
    """Refinements below the default of its reference solves (torus, ellipsoid)."""

    @classmethod
    def quick_config(cls, seed: int = 0) -> AccuracyConfig:
        """Small meshes (a few hundred points) and few ``h``: seconds, for trying it out and for tests.

        Parameters
        ----------
        seed : int, optional
            Seed of the random sphere and of the edge flips.

        Returns
        -------
        AccuracyConfig
            The quick configuration (``quick=True``).
        """
        return cls(n_points=600, sizes=(300, 600), h_factors=(0.5, 1.0, 2.0, 4.0, 8.0), eig_points=162,
                   geodesic_points=162, curvature_level=3, seed=seed, quick=True, map_cell=160,
                   valence_points=252, valence_flips=(0.0, 0.1, 0.2), cost_points=2000,
                   fem_eigenvalues=8, fem_max_dofs=600, fem_coarser_reference=3)


def sphere_discretization(kind: str, n: int, *, seed: int = 0) -> TriMesh:
    """A unit sphere of about ``n`` vertices of one of :data:`DISCRETIZATIONS`.

    ``latlon`` and ``latlon-grid``: the points of ``latlon_sphere(k, 2k)``
    with ``k = round(√(n/2))``, triangulated by their convex hull or by the
    grid; ``icosphere``: the geodesic sphere of frequency
    ``ν = round(√((n − 2)/10))``; ``fibonacci`` and ``random`` (seeded):
    exactly ``n`` points.

    Parameters
    ----------
    kind : str
        One of :data:`DISCRETIZATIONS`.
    n : int
        The vertex count aimed at.
    seed : int, optional
        Seed of the ``random`` sphere.

    Returns
    -------
    TriMesh
        The sphere.

    Raises
    ------
    OptionError
        An unknown ``kind``.

    Examples
    --------
    >>> [sphere_discretization(k, 8000).n_vertices for k in DISCRETIZATIONS]
    [7814, 7814, 7842, 8000, 8000]
    """
    if kind in ("latlon", "latlon-grid"):
        k = max(2, round(math.sqrt(n / 2)))
        return shapes.latlon_sphere(k, 2 * k, triangulation="delaunay" if kind == "latlon" else "grid")
    if kind == "icosphere":
        return shapes.geodesic_sphere(max(1, round(math.sqrt(max(n - 2, 10) / 10))))
    if kind == "fibonacci":
        return shapes.fibonacci_sphere(n)
    if kind == "random":
        return shapes.random_sphere(n, rng=seed)
    raise OptionError(f"unknown discretization {kind!r}; valid values are "
                      f"{', '.join(map(repr, DISCRETIZATIONS))}")


def relative_error(approx: FloatArray, exact: FloatArray, weights: FloatArray | None = None) -> float:
    """``‖approx − exact‖ / ‖exact‖`` in the vertex-sum norm, or weighted by ``weights`` (areas).

    Parameters
    ----------
    approx, exact : (n,) ndarray
        Computed and exact values at the vertices.
    weights : (n,) ndarray, optional
        Weights of the squared errors (vertex areas); default one per vertex.

    Returns
    -------
    float
        The relative L2 error.

    Examples
    --------
    >>> relative_error(np.array([1.0, 2.0]), np.array([1.0, 1.0]))
    0.7071067811865476
    """
    e = np.asarray(approx) - np.asarray(exact)
    w = np.ones(e.shape[0]) if weights is None else np.asarray(weights)
    return float(math.sqrt(np.sum(w * e * e) / np.sum(w * np.asarray(exact) ** 2)))


def _functions(mesh: TriMesh, functions: Sequence[str] = FUNCTIONS) -> tuple[FloatArray, FloatArray]:
    """``(n, k)`` values of the named test functions (of :data:`FUNCTIONS`) and their exact Laplacians."""
    V = np.asarray(mesh.vertices)
    values, exact = [], []
    for name in functions:
        if name == "x^2":
            values.append(V[:, 0] ** 2)
            exact.append(shapes.sphere_laplacian_of_x_squared(V))
        else:
            y = shapes.real_spherical_harmonic(3, 1, V)
            values.append(y)
            exact.append(-12.0 * y)
    return np.stack(values, axis=1), np.stack(exact, axis=1)


def _vertex_areas(mesh: TriMesh) -> FloatArray:
    """``(n, 2)``: barycentric (``heat``) and mixed (``heat-voronoi``) areas."""
    bary = mass_matrix_from_lengths(np.asarray(mesh.faces), np.asarray(mesh.edge_lengths), mesh.n_vertices,
                                    "barycentric").diagonal()
    return np.stack([bary, mixed_areas(mesh)], axis=1)


@dataclass
class _MeshErrors:
    """Errors of every operator on one mesh: cotan once, the heat operators per h."""

    name: str
    mesh: TriMesh
    functions: tuple[str, ...]
    mean_edge: float
    h_values: FloatArray
    h_rule: float
    cotan: FloatArray  # (functions, 2 norms)
    heat: FloatArray  # (2 operators, len(h), functions, 2 norms)
    heat_rule: FloatArray  # (2 operators, functions, 2 norms)
    heat_rule_max: FloatArray  # (2 operators,) largest pointwise |error| of x² at the default h
    cotan_field: FloatArray  # (n,) pointwise signed error of x²
    heat_fields: FloatArray  # (2 operators, len(h), n) pointwise signed error of x²

    def best(self, a: int, k: int = 0, norm: int = 0) -> tuple[int, float]:
        """Grid index and error of the smallest error of heat operator ``a`` (measured, not interpolated)."""
        i = int(np.argmin(self.heat[a, :, k, norm]))
        return i, float(self.heat[a, i, k, norm])

    def best_error(self, op: str) -> float:
        """The operator's error of x² (vertex sum); the heat operators at their best h of the grid."""
        return float(self.cotan[0, 0]) if op == "cotan" else self.best(_HEAT.index(op))[1]

    def optimal_h(self, op: str) -> float:
        """The heat operator's optimal h, refined by a parabola through the grid minimum (log-log)."""
        return _optimum(self.h_values, self.heat[_HEAT.index(op), :, 0, 0])[0]

    def error_field(self, op: str) -> FloatArray:
        """Signed pointwise error of Δ_h x² (the heat operators at their best h of the grid)."""
        if op == "cotan":
            return self.cotan_field
        a = _HEAT.index(op)
        return self.heat_fields[a, self.best(a)[0]]


def _mesh_errors(name: str, mesh: TriMesh, h_factors: Sequence[float], cutoff: float,
                 functions: Sequence[str] = FUNCTIONS) -> _MeshErrors:
    F, exact = _functions(mesh, functions)
    weights = mixed_areas(mesh)
    ebar = float(np.mean(mesh.unique_edge_lengths))
    hs = np.asarray(h_factors, dtype=np.float64) * ebar * ebar
    h_rule = default_h(mesh)
    nf = F.shape[1]
    cot = laplacian(mesh, "cotan", mass="mixed").apply(F).reshape(-1, nf)
    cotan = np.array([[relative_error(cot[:, k], exact[:, k], w) for w in (None, weights)]
                      for k in range(nf)])
    out = heat_apply(mesh, F, np.append(hs, h_rule), areas=_vertex_areas(mesh), cutoff=cutoff)
    err = np.array([[[[relative_error(out[i, a, :, k], exact[:, k], w) for w in (None, weights)]
                      for k in range(nf)] for i in range(out.shape[0])] for a in range(2)])
    fields = (out[:, :, :, 0] - exact[None, None, :, 0]).transpose(1, 0, 2)  # (2, len(h) + 1, n)
    return _MeshErrors(name, mesh, tuple(functions), ebar, hs, h_rule, cotan, err[:, :-1], err[:, -1],
                       np.abs(fields[:, -1]).max(axis=1), cot[:, 0] - exact[:, 0], fields[:, :-1])


def pole_equator_ratio(mesh: TriMesh, error: FloatArray) -> float:
    """RMS of ``error`` where ``|z| > 0.95`` (the poles) over its RMS where ``|z| < 0.2`` (the equator).

    Parameters
    ----------
    mesh : TriMesh
        A unit sphere with its poles on the z axis.
    error : (n,) ndarray
        An error at each vertex.

    Returns
    -------
    float
        The ratio (1: the same error at the poles as at the equator).

    Raises
    ------
    OptionError
        A mesh with no vertex near a pole or none near the equator.

    Examples
    --------
    >>> m = shapes.latlon_sphere(20, 40)
    >>> pole_equator_ratio(m, np.ones(m.n_vertices))  # an error that is the same everywhere
    1.0
    >>> # z² ≥ 0.95² at the poles, < 0.2² at the equator
    >>> bool(pole_equator_ratio(m, m.vertices[:, 2] ** 2) > 0.95**2 / 0.2**2)
    True
    """
    z = np.abs(np.asarray(mesh.vertices)[:, 2])
    e = np.asarray(error, dtype=np.float64)
    pole, equator = e[z > POLE_Z], e[z < EQUATOR_Z]
    if not (pole.size and equator.size):
        raise OptionError(f"the mesh has no vertex with |z| > {POLE_Z} or none with |z| < {EQUATOR_Z}")
    return float(np.sqrt(np.mean(pole**2)) / max(np.sqrt(np.mean(equator**2)), 1e-300))


def _edge_ratio_per_vertex(mesh: TriMesh) -> FloatArray:
    """Longest over shortest edge of the worst triangle at each vertex."""
    L = np.asarray(mesh.edge_lengths)
    ratio = L.max(axis=1) / L.min(axis=1)
    out = np.zeros(mesh.n_vertices)
    np.maximum.at(out, np.asarray(mesh.faces).ravel(), np.repeat(ratio, 3))
    return out


def _aspect_quartile_ratio(mesh: TriMesh, error: FloatArray) -> tuple[float, float, float]:
    """RMS error in the top quarter of worst edge ratio over the bottom quarter, and the two quartiles."""
    r = _edge_ratio_per_vertex(mesh)
    lo, hi = np.quantile(r, [0.25, 0.75])
    e = np.asarray(error)
    top, bottom = e[r >= hi], e[r <= lo]
    return float(np.sqrt(np.mean(top**2)) / np.sqrt(np.mean(bottom**2))), float(lo), float(hi)


def _pattern_correlation(a: TriMesh, ea: FloatArray, b: TriMesh, eb: FloatArray) -> float:
    """Pearson correlation of ``|ea|`` with ``|eb|`` at the vertex of ``b`` nearest each vertex of ``a``."""
    from scipy.spatial import cKDTree

    _, idx = cKDTree(np.asarray(b.vertices)).query(np.asarray(a.vertices))
    return float(np.corrcoef(np.abs(ea), np.abs(eb)[idx])[0, 1])


def _neighbours_within(mesh: TriMesh, h: float) -> float:
    """Mean number of other vertices within ``2√h`` (the kernel's 1/e radius) of a vertex."""
    from scipy.spatial import cKDTree

    V = np.asarray(mesh.vertices)
    return float(np.mean(cKDTree(V).query_ball_point(V, 2.0 * math.sqrt(h), return_length=True)) - 1.0)


def _mean_valence(mesh: TriMesh) -> float:
    return float(np.mean(np.bincount(np.asarray(mesh.edges).ravel(), minlength=mesh.n_vertices)))


@dataclass
class _ValenceRun:
    """One flip level of the valence experiment."""

    label: str
    flips: int
    valence_std: float
    min_angle: float
    max_edge_ratio: float
    errors: _MeshErrors


def _valence_runs(cfg: AccuracyConfig) -> list[_ValenceRun]:
    """One geodesic sphere with more and more edges flipped: a controlled spread of valences."""
    base = sphere_discretization("icosphere", cfg.valence_points)
    counts = [int(round(f * base.n_edges)) for f in cfg.valence_flips]
    meshes = (cast(tuple[TriMesh, ...], random_edge_flips(base, max(counts), rng=cfg.seed, snapshots=counts))
              if max(counts) else (base,))
    runs = []
    for f, count, mesh in zip(cfg.valence_flips, counts, meshes, strict=True):
        valence = np.bincount(np.asarray(mesh.edges).ravel(), minlength=mesh.n_vertices)
        L = np.asarray(mesh.edge_lengths)
        runs.append(_ValenceRun(f"{100 * f:g} % flipped", count, float(valence.std()),
                                float(np.degrees(np.asarray(mesh.corner_angles).min())),
                                float((L.max(axis=1) / L.min(axis=1)).max()),
                                _mesh_errors(f"icosphere, {100 * f:g} % flipped", mesh, cfg.h_factors,
                                             cfg.cutoff, ("x^2",))))
    return runs


def _cost_rows(mesh: TriMesh, factors: Sequence[float], cutoff: float) -> list[tuple[object, ...]]:
    """Non-zeros, bytes and build time of the assembled heat operator at each h."""
    ebar = float(np.mean(mesh.unique_edge_lengths))
    rows: list[tuple[object, ...]] = []
    for f in factors:
        h = f * ebar * ebar
        t0 = time.perf_counter()
        op = cast(LaplaceOperator, laplacian(mesh, "heat", h=h, cutoff=cutoff))
        seconds = time.perf_counter() - t0
        S = op.stiffness
        nbytes = int(S.data.nbytes + S.indices.nbytes + S.indptr.nbytes)
        rows.append(("fibonacci", mesh.n_vertices, float(f), h, int(S.nnz), S.nnz / mesh.n_vertices, nbytes,
                     seconds))
    return rows


def _optimum(hs: FloatArray, errors: FloatArray) -> tuple[float, float]:
    """The minimizing ``h`` and error, refined by a parabola through the minimum's three grid points.

    The parabola is fitted in log–log coordinates.
    """
    k = int(np.argmin(errors))
    if 0 < k < len(hs) - 1:
        x, y = np.log(hs[k - 1:k + 2]), np.log(errors[k - 1:k + 2])
        a, b, c = np.polyfit(x, y, 2)
        if a > 0:
            xm = float(np.clip(-b / (2 * a), x[0], x[-1]))
            return math.exp(xm), math.exp(float(np.polyval([a, b, c], xm)))
    return float(hs[k]), float(errors[k])


def continuous_heat_eigenvalue(l: int, h: float, distance: str = "euclidean") -> float:
    """Eigenvalue of the continuous heat operator ``−L_h`` on the unit sphere's degree-``l`` harmonics.

    By the Funk–Hecke theorem ``L_h Y_l = μ_l Y_l`` with
    ``μ_l = (2π / 4πh²) ∫_{−1}^{1} exp(−d(t)²/4h) (P_l(t) − 1) dt``, ``d² = 2 − 2t``
    (chord, ``"euclidean"``) or ``d = arccos t`` (``"great-circle"``); the
    value returned is ``−μ_l``, to compare with ``l(l+1)``: the bias of the
    kernel itself, with no mesh involved.  For chords and small ``h`` the
    relative bias is ``−(l−1)(l+2)h/2`` (Taylor expansion of ``P_l`` at 1).

    Parameters
    ----------
    l : int
        The degree of the harmonics, >= 0.
    h : float
        The heat kernel's time parameter.
    distance : {"euclidean", "great-circle"}, optional
        The distance in the kernel: chords or arcs.

    Returns
    -------
    float
        ``−μ_l``.

    Examples
    --------
    >>> round(continuous_heat_eigenvalue(2, 0.01) / 6 - 1, 4)   # relative bias ≈ −(l−1)(l+2)h/2 = −0.02
    -0.02
    """
    from numpy.polynomial import legendre
    from scipy.integrate import quad

    coef = np.zeros(l + 1)
    coef[l] = 1.0

    def d2(t: float) -> float:
        return 2.0 - 2.0 * t if distance == "euclidean" else math.acos(min(1.0, max(-1.0, t))) ** 2

    def integrand(t: float) -> float:
        return math.exp(-d2(t) / (4.0 * h)) * (float(legendre.legval(t, coef)) - 1.0)

    start = max(-1.0, 1.0 - 200.0 * h)   # the kernel is below e^-50 beyond
    value = quad(integrand, start, 1.0, limit=200, epsabs=0.0, epsrel=1e-10)[0]
    return -value * 2.0 * math.pi / (4.0 * math.pi * h * h)


def _slope(x: Sequence[float], y: Sequence[float]) -> float:
    """Least-squares slope of log y against log x."""
    return float(np.polyfit(np.log(np.asarray(x)), np.log(np.asarray(y)), 1)[0])


def _curvature_rows(level: int) -> list[tuple[object, ...]]:
    """Relative L2 (area-weighted) and max errors of H and K on spheres, an ellipsoid and a torus."""
    rows: list[tuple[object, ...]] = []
    cases: list[tuple[str, str, TriMesh, FloatArray, FloatArray]] = []
    n = 10 * 4**level + 2
    for kind in DISCRETIZATIONS:
        m = sphere_discretization(kind, n)
        cases.append(("sphere", kind, m, np.ones(m.n_vertices), np.ones(m.n_vertices)))
    a, b, c = 1.5, 1.0, 0.7
    e = shapes.ellipsoid(a, b, c, level=level)
    H, K = shapes.ellipsoid_curvature(a, b, c, e.vertices)
    cases.append((f"ellipsoid {a:g},{b:g},{c:g}", "icosphere", e, H, K))
    nu = 32 * 2 ** max(0, level - 3)
    t = shapes.torus(1.0, 0.4, n_major=nu, n_minor=nu // 2)
    H, K = shapes.torus_curvature(1.0, 0.4, t.vertices)
    cases.append(("torus 1,0.4", "uv grid", t, H, K))
    for shape, kind, mesh, H, K in cases:
        cv = curvatures(mesh)
        gb = float(np.sum(cv.gaussian * cv.areas)) - 2 * math.pi * mesh.euler_characteristic
        for quantity, est, ref in (("H", cv.mean, H), ("K", cv.gaussian, K)):
            scale = float(np.sqrt(np.sum(cv.areas * ref * ref) / np.sum(cv.areas)))
            l2 = float(np.sqrt(np.sum(cv.areas * (est - ref) ** 2) / np.sum(cv.areas))) / scale
            rows.append((shape, kind, mesh.n_vertices, quantity, l2, float(np.max(np.abs(est - ref))) / scale,
                         gb if quantity == "K" else float("nan")))
    return rows


def _eigen_rows(kind: str, mesh: TriMesh, cutoff: float) -> list[tuple[object, ...]]:
    exact = shapes.sphere_spectrum(25)
    l = np.floor(np.sqrt(np.arange(25))).astype(int)
    rows: list[tuple[object, ...]] = []
    for op_name in OPERATORS:
        op = cast(LaplaceOperator, laplacian(mesh, "cotan", mass="mixed") if op_name == "cotan"
                  else laplacian(mesh, op_name, cutoff=cutoff))
        h = float(op.parameters.get("h", float("nan")))  # type: ignore[arg-type]
        ev = eigs(op, 25).eigenvalues
        limit = {d: (continuous_heat_eigenvalue(d, h) if op_name != "cotan" else float("nan"))
                 for d in range(1, 5)}
        for i in range(1, 25):
            rows.append((kind, mesh.n_vertices, op_name, h, i, int(l[i]), float(exact[i]), float(ev[i]),
                         float((ev[i] - exact[i]) / exact[i]),
                         float((limit[int(l[i])] - exact[i]) / exact[i])))
    return rows


def _geodesic_rows(kind: str, mesh: TriMesh, factors: Sequence[float],
                   cutoff: float) -> list[tuple[object, ...]]:
    F, exact = _functions(mesh)
    ebar = float(np.mean(mesh.unique_edge_lengths))
    hs = [f * ebar * ebar for f in factors]
    rows: list[tuple[object, ...]] = []
    for distance in ("euclidean", "geodesic", "great-circle"):
        if distance == "great-circle":   # the exact geodesic of the unit sphere, from the chords
            i, j, d = heat_pairs(mesh, max(hs), cutoff=cutoff)
            d = 2.0 * np.arcsin(np.minimum(d / 2.0, 1.0))
        else:
            i, j, d = heat_pairs(mesh, max(hs), cutoff=cutoff, distance=distance)  # type: ignore[arg-type]
        for areas, op_name in (("barycentric", "heat"), ("mixed", "heat-voronoi")):
            M = mass_matrix_from_lengths(np.asarray(mesh.faces), np.asarray(mesh.edge_lengths),
                                         mesh.n_vertices, areas)  # type: ignore[arg-type]
            for f, h in zip(factors, hs, strict=True):
                op = heat_operator_from_pairs(M, i, j, d, h, cutoff=cutoff, areas=areas)
                rows.append((kind, mesh.n_vertices, op_name, distance, h, f,
                             relative_error(op.apply(F[:, 0]), exact[:, 0])))
    return rows


_ERROR_HEADER = ("discretization", "n", "mean_edge", "operator", "h", "h_over_e2", "h_rule", "function",
                 "error_vertex", "error_mass")


def _error_rows(r: _MeshErrors) -> list[tuple[object, ...]]:
    out: list[tuple[object, ...]] = []
    e2 = r.mean_edge**2
    for k, fn in enumerate(r.functions):
        out.append((r.name, r.mesh.n_vertices, r.mean_edge, "cotan", float("nan"), float("nan"), False, fn,
                    float(r.cotan[k, 0]), float(r.cotan[k, 1])))
        for a, op in enumerate(_HEAT):
            for i, h in enumerate(r.h_values):
                out.append((r.name, r.mesh.n_vertices, r.mean_edge, op, float(h), float(h / e2), False, fn,
                            float(r.heat[a, i, k, 0]), float(r.heat[a, i, k, 1])))
            out.append((r.name, r.mesh.n_vertices, r.mean_edge, op, r.h_rule, r.h_rule / e2, True, fn,
                        float(r.heat_rule[a, k, 0]), float(r.heat_rule[a, k, 1])))
    return out


def accuracy_study(config: AccuracyConfig | None = None, *,
                   progress: ProgressCallback | None = None) -> StudyResult:
    """Run the accuracy study (see the module docstring) and return its tables, figures, ledger and report.

    Parameters
    ----------
    config : AccuracyConfig, optional
        Sizes and ranges; default :class:`AccuracyConfig` (about 2 minutes on
        two cores, the finite-element convergence included);
        ``AccuracyConfig.quick_config()`` runs in seconds.
    progress : callable, optional
        ``progress(done, total, message)``.

    Returns
    -------
    StudyResult
        Tables ``errors`` (main discretizations), ``regions`` (pole, equator
        and edge-ratio errors per operator), ``density``, ``optimal_h``,
        ``h_fit``, ``convergence``, ``valence``, ``cost``, ``eigenvalues``,
        ``geodesic``, ``curvature`` and (unless ``fem_max_dofs`` is 0)
        ``eigen_convergence``, ``eigen_rates`` and ``eigen_reference``; the
        exact and discrete Δx² (the report's Fig. 3), error maps (Fig. 4),
        wireframes (Fig. 6), error-vs-h curves, density curves (Fig. 5 and
        7), convergence, optimal-h, valence, pole and cost plots, the
        finite-element convergence plots; the claims ledger; a Markdown
        report.

    References
    ----------
    M. Belkin, J. Sun and Y. Wang, "Discrete Laplace operator on meshed
    surfaces", SoCG 2008.  M. Meyer, M. Desbrun, P. Schröder and A. H. Barr,
    "Discrete differential-geometry operators for triangulated 2-manifolds",
    2002.  The SP-MORPH spectral-processing report (its sphere comparisons).

    Examples
    --------
    >>> cfg = AccuracyConfig(n_points=200, sizes=(200,), h_factors=(1.0, 4.0), eig_points=0,
    ...                      geodesic_points=0, curvature_level=1, density_kinds=("fibonacci",),
    ...                      fem_max_dofs=0, valence_points=0, cost_points=0)
    >>> result = accuracy_study(cfg)
    >>> sorted(set(result.table("errors").columns["operator"]))
    ['cotan', 'heat', 'heat-voronoi']
    """
    cfg = config or AccuracyConfig()
    for kind in cfg.density_kinds:
        if kind not in DISCRETIZATIONS:
            raise OptionError(f"unknown density kind {kind!r}; valid values are "
                              f"{', '.join(map(repr, DISCRETIZATIONS))}")
    if not cfg.h_factors or min(cfg.h_factors) <= 0:
        raise OptionError(f"h_factors must be positive numbers; got {cfg.h_factors}")
    flips = list(cfg.valence_flips)
    if cfg.valence_points and (not flips or flips[0] != 0.0 or flips != sorted(flips) or max(flips) >= 1):
        raise OptionError(f"valence_flips must rise from 0 and stay below 1; got {cfg.valence_flips}")
    sizes = tuple(sorted(set(int(s) for s in cfg.sizes)))
    eig_kinds = DISCRETIZATIONS if cfg.eig_points > 0 else ()
    geo_kinds = ("icosphere", "latlon") if cfg.geodesic_points > 0 else ()
    total = (len(DISCRETIZATIONS) + len(cfg.density_kinds) * len(sizes) + len(eig_kinds) + len(geo_kinds) + 3
             + (1 if cfg.valence_points else 0) + (1 if cfg.cost_points else 0)
             + (6 if cfg.fem_max_dofs > 0 else 0))
    step = StepReporter(total, progress)

    # 1. the main discretizations
    main: dict[str, _MeshErrors] = {}
    for kind in DISCRETIZATIONS:
        mesh = sphere_discretization(kind, cfg.n_points, seed=cfg.seed)
        main[kind] = _mesh_errors(kind, mesh, cfg.h_factors, cfg.cutoff)
        step(f"{kind} sphere, {mesh.n_vertices} vertices: cotan and heat over {len(cfg.h_factors)} h")
    errors = Table.from_rows("errors", _ERROR_HEADER, [row for r in main.values() for row in _error_rows(r)],
                             "one operator, function and h on one of the main sphere discretizations "
                             "(h_rule marks the default rule's h)")
    regions = _region_table(main)

    # 2. density sweep (x² only)
    sweep: dict[tuple[str, int], _MeshErrors] = {}
    for kind in cfg.density_kinds:
        for n in sizes:
            if n == cfg.n_points:
                sweep[(kind, n)] = main[kind]
            else:
                mesh = sphere_discretization(kind, n, seed=cfg.seed)
                sweep[(kind, n)] = _mesh_errors(kind, mesh, cfg.h_factors, cfg.cutoff, ("x^2",))
            step(f"density sweep: {kind}, {n} points")
    density = Table.from_rows("density", _ERROR_HEADER,
                              [row for r in sweep.values() for row in _error_rows(r) if row[7] == "x^2"],
                              "as errors, for the density sweep (f = x²)")

    # 3. optimal h, its fit against the mean edge length, convergence rates
    optimal, h_fit, convergence = _optimum_tables(sweep, sizes, cfg)
    step("optimal h and convergence rates")

    # 4. valence, neighbourhood cost
    valence_runs = _valence_runs(cfg) if cfg.valence_points else []
    if valence_runs:
        step(f"valence: {len(valence_runs)} flip levels of a {valence_runs[0].errors.mesh.n_vertices}-vertex "
             "sphere")
    valence = Table.from_rows(
        "valence", ("flipped_share", "flips", "valence_std", "min_angle_deg", "max_edge_ratio", "operator",
                    "h_opt", "error_vertex"),
        [(cfg.valence_flips[i], v.flips, v.valence_std, v.min_angle, v.max_edge_ratio, op,
          float("nan") if op == "cotan" else v.errors.optimal_h(op), v.errors.best_error(op))
         for i, v in enumerate(valence_runs) for op in OPERATORS],
        "the same points (a geodesic sphere) with a share of its edges flipped: valence spread, triangle "
        "quality and each operator's x² error (heat operators at their best h of the grid)")
    cost_rows = (_cost_rows(sphere_discretization("fibonacci", cfg.cost_points), cfg.h_factors, cfg.cutoff)
                 if cfg.cost_points else [])
    if cost_rows:
        step("cost of the assembled heat operator against h")
    cost = Table.from_rows("cost",
                           ("discretization", "n", "h_over_e2", "h", "nonzeros", "nonzeros_per_row", "bytes",
                            "build_seconds"), cost_rows,
                           "the assembled heat operator (stiffness) at each h: non-zeros, bytes of its CSR "
                           "arrays and build time (wall clock, machine-dependent)")

    # 5. eigenvalues
    eig_rows: list[tuple[object, ...]] = []
    for kind in eig_kinds:
        eig_rows += _eigen_rows(kind, sphere_discretization(kind, cfg.eig_points, seed=cfg.seed), cfg.cutoff)
        step(f"eigenvalues on the {kind} sphere")
    eigen = Table.from_rows("eigenvalues",
                            ("discretization", "n", "operator", "h", "index", "l", "exact", "computed",
                             "relative_error", "continuous_limit_error"), eig_rows,
                            "eigenvalue i (1..24) of L phi = lambda M phi beside l(l+1); heat operators at "
                            "the default h, with the relative error of the continuous heat operator at that "
                            "h (Funk-Hecke)")

    # 6. geodesic distances
    geo_rows: list[tuple[object, ...]] = []
    for kind in geo_kinds:
        geo_rows += _geodesic_rows(kind, sphere_discretization(kind, cfg.geodesic_points, seed=cfg.seed),
                                   (0.5, 1.0, 2.0, 4.0), cfg.cutoff)
        step(f"geodesic distances on the {kind} sphere")
    geodesic = Table.from_rows("geodesic", ("discretization", "n", "operator", "distance", "h", "h_over_e2",
                                            "error_vertex"), geo_rows,
                               "x^2 error with Euclidean, heat-method geodesic (potpourri3d) and exact "
                               "great-circle distances in the kernel")

    # 7. curvature
    curv = Table.from_rows("curvature",
                           ("shape", "discretization", "n", "quantity", "rel_l2_error", "rel_max_error",
                            "gauss_bonnet_residual"), _curvature_rows(cfg.curvature_level),
                           "curvature estimates against the exact H and K (area-weighted L2 and max, "
                           "relative to the RMS of the exact value); Gauss-Bonnet residual sum(K A) - 2 pi "
                           "chi")
    step("curvature")

    # 8. finite elements of order 1-3: eigenvalue convergence
    fem_tables: tuple[Table, ...] = ()
    fem_figures: tuple[LineFigure, ...] = ()
    fem_report = ""
    if cfg.fem_max_dofs > 0:
        fem_tables, fem_figures, fem_report = eigen_convergence(
            ConvergenceConfig(eigenvalues=cfg.fem_eigenvalues, max_dofs=cfg.fem_max_dofs,
                              coarser_reference=cfg.fem_coarser_reference), step=step)

    claims = _claims(main, sweep, sizes, cfg, valence_runs, cost, geodesic)
    step("claims ledger")
    figures = _figures(main, sweep, sizes, cfg, optimal, valence_runs, cost) + fem_figures
    tables = (errors, regions, density, optimal, h_fit, convergence, valence, cost, eigen, geodesic,
              curv) + fem_tables
    report = _report(main, sweep, sizes, cfg, tables, valence_runs, fem_report)
    params = {"n_points": cfg.n_points, "sizes": list(sizes), "h_factors": list(cfg.h_factors),
              "eig_points": cfg.eig_points, "geodesic_points": cfg.geodesic_points,
              "curvature_level": cfg.curvature_level, "cutoff": cfg.cutoff, "seed": cfg.seed,
              "quick": cfg.quick, "density_kinds": list(cfg.density_kinds),
              "default_h_rule": [DEFAULT_H_FACTOR, DEFAULT_H_EXPONENT], "valence_points": cfg.valence_points,
              "valence_flips": list(cfg.valence_flips), "cost_points": cfg.cost_points,
              "fem_eigenvalues": cfg.fem_eigenvalues, "fem_max_dofs": cfg.fem_max_dofs,
              "fem_coarser_reference": cfg.fem_coarser_reference}
    return StudyResult("accuracy", tables, figures, report, params, claims)


def _region_table(main: dict[str, _MeshErrors]) -> Table:
    rows: list[tuple[object, ...]] = []
    for kind, r in main.items():
        for op in OPERATORS:
            field = r.error_field(op)
            quart, lo, hi = _aspect_quartile_ratio(r.mesh, field)
            rows.append((kind, r.mesh.n_vertices, op, pole_equator_ratio(r.mesh, field), quart, lo, hi,
                         float(np.quantile(np.abs(field), ac.VISIBLE_QUANTILE)), float(np.abs(field).max())))
    return Table.from_rows("regions",
                           ("discretization", "n", "operator", "pole_over_equator", "aspect_top_over_bottom",
                            "edge_ratio_q25", "edge_ratio_q75", "abs_error_p99", "abs_error_max"), rows,
                           "where each operator errs on x² (heat operators at their best h): RMS error over "
                           f"|z| > {POLE_Z:g} over RMS error over |z| < {EQUATOR_Z:g}; RMS error at the "
                           "vertices in the top quarter of worst-triangle edge ratio over the bottom "
                           "quarter; 99th percentile and maximum of |error|")


def _optimum_tables(sweep: dict[tuple[str, int], _MeshErrors], sizes: Sequence[int],
                    cfg: AccuracyConfig) -> tuple[Table, Table, Table]:
    opt_rows: list[tuple[object, ...]] = []
    fit_rows: list[tuple[object, ...]] = []
    conv_rows: list[tuple[object, ...]] = []
    for kind in cfg.density_kinds:
        runs = [sweep[(kind, n)] for n in sizes]
        ebars = [r.mean_edge for r in runs]
        for a, op in enumerate(_HEAT):
            opts = [_optimum(r.h_values, r.heat[a, :, 0, 0]) for r in runs]
            opts_mass = [_optimum(r.h_values, r.heat[a, :, 0, 1]) for r in runs]
            inside = [bool(r.h_values[0] < h < r.h_values[-1]) for r, (h, _) in zip(runs, opts, strict=True)]
            for r, (h, e), ok in zip(runs, opts, inside, strict=True):
                opt_rows.append((kind, r.mesh.n_vertices, r.mean_edge, op, "x^2", h, h / r.mean_edge**2, e,
                                 ok))
            use = [i for i, ok in enumerate(inside) if ok]
            if len(use) >= 2:
                p, logc = np.polyfit(np.log([ebars[i] for i in use]), np.log([opts[i][0] for i in use]), 1)
                fit_rows.append((kind, op, "x^2", float(math.exp(logc)), float(p), len(use)))
            if len(runs) >= 2:
                conv_rows.append((kind, op + " (optimal h)", "x^2", _slope(ebars, [e for _, e in opts]),
                                  _slope(ebars, [e for _, e in opts_mass])))
                conv_rows.append((kind, op + " (default rule)", "x^2",
                                  _slope(ebars, [r.heat_rule[a, 0, 0] for r in runs]),
                                  _slope(ebars, [r.heat_rule[a, 0, 1] for r in runs])))
        if len(runs) >= 2:
            conv_rows.append((kind, "cotan", "x^2", _slope(ebars, [r.cotan[0, 0] for r in runs]),
                              _slope(ebars, [r.cotan[0, 1] for r in runs])))
    optimal = Table.from_rows("optimal_h",
                              ("kind", "n", "mean_edge", "operator", "function", "h_opt", "h_opt_over_e2",
                               "error_at_opt", "inside_grid"), opt_rows,
                              "the h minimizing the vertex-sum error (parabola through the grid minimum, "
                              "log-log); inside_grid is false when the minimum sits at an end of the h range")
    h_fit = Table.from_rows("h_fit", ("kind", "operator", "function", "C", "p", "sizes_used"), fit_rows,
                            "least-squares fit h_opt = C * mean_edge^p over the sweep sizes whose optimum is "
                            "inside the h range (unit spheres)")
    convergence = Table.from_rows("convergence", ("kind", "operator", "function", "rate_vertex", "rate_mass"),
                                  conv_rows,
                                  "slope of log error against log mean edge length over the density sweep")
    return optimal, h_fit, convergence


def _claims(main: dict[str, _MeshErrors], sweep: dict[tuple[str, int], _MeshErrors], sizes: Sequence[int],
            cfg: AccuracyConfig, valence_runs: list[_ValenceRun], cost: Table,
            geodesic: Table) -> tuple[Claim, ...]:
    """The ledger: this run's numbers handed to the claim tests of :mod:`spmorph.studies.accuracy_claims`."""
    claims: list[Claim] = []
    report = [k for k in REPORT_SPHERES if k in main]
    grid = main.get("latlon-grid")
    # Fig. 3 / Fig. 4
    claims.append(ac.visual_similarity(
        {k: {op: float(np.quantile(np.abs(main[k].error_field(op)), ac.VISIBLE_QUANTILE)) for op in OPERATORS}
         for k in report}, _X2_RANGE[1] - _X2_RANGE[0]))
    claims.append(ac.cotan_more_accurate({k: main[k].best_error("cotan") for k in report},
                                         {k: main[k].best_error("heat") for k in report}))
    claims.append(ac.cotan_more_consistent({op: {k: main[k].best_error(op) for k in NEAR_UNIFORM}
                                            for op in OPERATORS}))
    a, b = (main[k] for k in NEAR_UNIFORM)
    claims.append(ac.heat_patterns_differ({
        op: _pattern_correlation(a.mesh, a.error_field(op), b.mesh, b.error_field(op)) for op in OPERATORS}))
    ll = main["latlon"]

    def grid_note(op: str) -> str:
        if grid is None:
            return ""
        return f"latlon-grid: {pole_equator_ratio(grid.mesh, grid.error_field(op)):.3g}"

    claims.append(ac.cotan_pole_errors(pole_equator_ratio(ll.mesh, ll.error_field("cotan")),
                                       grid_note("cotan")))
    claims.append(ac.heat_no_pole_errors(pole_equator_ratio(ll.mesh, ll.error_field("heat")),
                                         grid_note("heat")))
    # quantitative comparisons: uneven triangulations, aspect ratios, valence
    ratio = {k: main[k].best_error("cotan") / main[k].best_error("heat") for k in (*UNEVEN, *NEAR_UNIFORM)}
    claims.append(ac.cotan_hurt_by_uneven_triangulations(ratio, UNEVEN, NEAR_UNIFORM))
    claims.append(ac.cotan_hurt_by_aspect_ratio(
        {k: _aspect_quartile_ratio(main[k].mesh, main[k].error_field("cotan"))[0] for k in UNEVEN}))
    claims.append(ac.noise_not_testable())
    if len(valence_runs) >= 2:
        errs = {v.label: {op: v.errors.best_error(op) for op in OPERATORS} for v in valence_runs}
        spread = {v.label: v.valence_std for v in valence_runs}
        claims.append(ac.heat_sensitive_to_valence(errs, spread))
        claims.append(ac.voronoi_attenuates_valence(errs, spread))
    # Fig. 5: the near-uniform density sweep
    uniform = cfg.density_kinds[0] if cfg.density_kinds and cfg.density_kinds[0] in NEAR_UNIFORM else None
    if uniform is not None:
        runs = {f"n={n}": sweep[(uniform, n)] for n in sizes}
        claims.append(ac.valley_in_h({d: (r.h_values, r.heat[0, :, 0, 0]) for d, r in runs.items()}))
        claims.append(ac.optimum_depends_on_density({d: r.optimal_h("heat") for d, r in runs.items()}))
        cases = {f"{uniform} {d}": r for d, r in runs.items()}
        cases.update({f"{k} n={main[k].mesh.n_vertices}": main[k] for k in NEAR_UNIFORM if k != uniform})
        claims.append(ac.cotan_always_best(*({c: r.best_error(op) for c, r in cases.items()}
                                             for op in OPERATORS)))
        claims.append(ac.voronoi_lowers_error_and_h(
            *({d: r.best_error(op) for d, r in runs.items()} for op in _HEAT),
            *({d: r.optimal_h(op) for d, r in runs.items()} for op in _HEAT)))
        claims.append(ac.density_improves_all({op: {d: r.best_error(op) for d, r in runs.items()}
                                               for op in OPERATORS}))
        claims.append(ac.heat_converges_pointwise({d: float(r.heat_rule_max[0]) for d, r in runs.items()}))
    # Fig. 7: lat-long and random sweeps
    if "latlon" in cfg.density_kinds:
        runs = {f"n={n}": sweep[("latlon", n)] for n in sizes}
        other = ({f"n={n}": sweep[("latlon-grid", n)] for n in sizes}
                 if "latlon-grid" in cfg.density_kinds else {})
        note_sim = ("latlon-grid: " + ", ".join(f"{d} ×{r.best_error('cotan') / r.best_error('heat'):.3g}"
                                               for d, r in other.items())) if other else ""
        note_best = ("latlon-grid, heat-voronoi lowest at "
                     + (", ".join(d for d, r in other.items() if r.best_error("heat-voronoi")
                                  < min(r.best_error("cotan"),
                                        r.best_error("heat"))) or "no density")) if other else ""
        claims.append(ac.latlon_cotan_similar_to_heat({d: r.best_error("cotan") for d, r in runs.items()},
                                                      {d: r.best_error("heat") for d, r in runs.items()},
                                                      note_sim))
        cotan, heat, voronoi = ({d: r.best_error(op) for d, r in runs.items()} for op in OPERATORS)
        claims.append(ac.latlon_voronoi_best(cotan, heat, voronoi, note_best))
    if "random" in cfg.density_kinds:
        runs = {f"n={n}": sweep[("random", n)] for n in sizes}
        claims.append(ac.random_cotan_worse(*({d: r.best_error(op) for d, r in runs.items()}
                                              for op in OPERATORS)))
        if uniform is not None:
            claims.append(ac.random_needs_larger_neighbourhood(
                {op: {d: r.optimal_h(op) for d, r in runs.items()} for op in _HEAT},
                {op: {f"n={n}": sweep[(uniform, n)].optimal_h(op) for n in sizes} for op in _HEAT}))
        claims.append(ac.random_voronoi_little_impact(*({d: r.best_error(op) for d, r in runs.items()}
                                                        for op in _HEAT)))
    everything = {f"{k} n={r.mesh.n_vertices}": r for (k, _), r in sweep.items()}
    everything.update({f"{k} n={r.mesh.n_vertices}": r for k, r in main.items()})
    claims.append(ac.voronoi_helps_somewhere({
        c: (r.best_error("heat"), r.best_error("heat-voronoi"), r.optimal_h("heat"),
            r.optimal_h("heat-voronoi"))
        for c, r in everything.items()}))
    # neighbourhoods
    claims.append(ac.heat_needs_large_neighbourhoods(
        {k: (_neighbours_within(r.mesh, r.optimal_h("heat")), _mean_valence(r.mesh))
         for k, r in main.items()}))
    if cost.n_rows >= 2:
        claims.append(ac.large_neighbourhoods_cost(cost.column("h").astype(float),
                                                   cost.column("nonzeros_per_row"), cost.column("bytes"),
                                                   cost.column("build_seconds")))
    # geodesic distances
    if geodesic.n_rows:
        chord, arc, chord_small, arc_small = {}, {}, {}, {}
        for kind in dict.fromkeys(geodesic.column("discretization").tolist()):
            for op in _HEAT:
                t = geodesic.where(discretization=kind, operator=op)
                e = t.where(distance="euclidean")
                g = t.where(distance="great-circle")
                # the optimal h of this mesh's own grid (chords)
                h_values, h_errors = e.column("h").astype(float), e.column("error_vertex").astype(float)
                h_star = _optimum(h_values, h_errors)[0]
                for h, f, ee, eg in zip(h_values, e.column("h_over_e2"), h_errors,
                                        g.column("error_vertex").astype(float), strict=True):
                    case = f"{kind} {op} h={float(f):g}ē²"
                    chord[case], arc[case] = float(ee), float(eg)
                    if h <= h_star * (1 + 1e-12):
                        chord_small[case], arc_small[case] = float(ee), float(eg)
        claims.append(ac.geodesic_distances_better(chord, arc))
        claims.append(ac.chords_fine_for_small_h(chord_small, arc_small))
    return tuple(claims)


_EQUATOR_VIEW = {"camera": {"direction": (1.0, 0.35, 0.0), "view_up": (0.0, 0.0, 1.0)}}
_POLE_VIEW = {"camera": {"direction": (0.0, 0.0, 1.0), "view_up": (0.0, 1.0, 0.0)}}
_ERROR_LABEL = "‖Δf − Δ_h f‖ / ‖Δf‖ (dimensionless)"
_H_LABEL = "heat-kernel time h (length², unit sphere)"


def _figures(main: dict[str, _MeshErrors], sweep: dict[tuple[str, int], _MeshErrors], sizes: Sequence[int],
             cfg: AccuracyConfig, optimal: Table, valence_runs: list[_ValenceRun],
             cost: Table) -> tuple[LineFigure | MeshFigure | BarFigure, ...]:
    figs: list[LineFigure | MeshFigure | BarFigure] = []
    report = [k for k in REPORT_SPHERES if k in main]
    # the report's Fig. 3 with each operator's Δ_h x² beside it
    rows = []
    for k in report:
        r = main[k]
        exact = shapes.sphere_laplacian_of_x_squared(r.mesh.vertices)
        rows.append((exact, *(exact + r.error_field(op) for op in OPERATORS)))
    figs.append(MeshFigure(
        "laplacian_x2", "Exact Δx² = 2 − 6x² on the unit sphere beside each operator's Δ_h x²",
        tuple(main[k].mesh for k in report), tuple(rows), row_titles=tuple(report),
        col_titles=("exact (Fig. 3)", "cotan", "heat (best h)", "heat-voronoi (best h)"),
        cell_size=(cfg.map_cell, cfg.map_cell), render_options={"colormap": "viridis", "clim": _X2_RANGE,
                                                                **_EQUATOR_VIEW},
        colorbar="shared", colorbar_label="Δx² and Δ_h x² (dimensionless)",
        caption="The report's Fig. 3 (left column: the exact Laplacian of x², from −4 on the equator's x = "
                "±1 meridians to 2 on the circle x = 0) and each operator's discrete Laplacian of x² on the "
                "report's three spheres, all on one colour scale, seen from the equator (z up). How close to "
                "the eye the columns are is the ledger's visual-similarity row (99th percentile of the "
                "pointwise error).",
        tables=("regions",)))
    # the report's Fig. 4: error maps, each seen from the equator and from a pole
    rows, row_scales = [], []
    for r in main.values():
        fields = [np.abs(r.error_field(op)) for op in OPERATORS]
        row_scales.append(float(np.percentile(fields[2], 99)) or 1.0)
        rows.append(tuple(f for f in fields for _ in range(2)))
    figs.append(MeshFigure(
        "error_maps", "Pointwise error |Δf − Δ_h f| of f = x² on five unit-sphere discretizations",
        tuple(r.mesh for r in main.values()), tuple(rows), row_titles=tuple(main),
        col_titles=tuple(f"{op}, {v}" for op in OPERATORS for v in ("equator", "north pole")),
        cell_size=(cfg.map_cell, cfg.map_cell), render_options={"colormap": "viridis"},
        row_options=tuple({"clim": (0.0, top)} for top in row_scales),
        column_options=(_EQUATOR_VIEW, _POLE_VIEW) * len(OPERATORS),
        colorbar="rows", colorbar_label=tuple(f"|Δf − Δ_h f|, {kind}" for kind in main),
        caption="The report's Fig. 4 with the second lat-long triangulation and the random sphere added. "
                "Each row is one discretization of the unit sphere, each pair of columns one operator (the "
                "heat operators at the h of their smallest error), seen from the equator (z up) and from the "
                "north pole. Colour: the absolute error of Δ_h x² against the exact 2 − 6x² at each vertex, "
                "on the row's scale (right), which tops out at the 99th percentile of the row's heat-voronoi "
                "error: brighter is worse, and values above it are drawn at the top colour.",
        tables=("errors", "regions")))
    # the report's Fig. 6: the test spheres as wireframes, small enough to see the triangles
    small = {k: sphere_discretization(k, 800 if not cfg.quick else 200, seed=cfg.seed) for k in main}
    grey = tuple((np.full((m.n_vertices, 3), 0.85),) * 2 for m in small.values())
    figs.append(MeshFigure(
        "wireframes", "The test spheres' triangulations (about 800 points each)", tuple(small.values()), grey,
        row_titles=tuple(f"{k}, {m.n_vertices} vertices" for k, m in small.items()),
        col_titles=("equator", "north pole"), cell_size=(cfg.map_cell, cfg.map_cell),
        render_options={"wireframe": True, "shading": "flat"}, column_options=(_EQUATOR_VIEW, _POLE_VIEW),
        colorbar="none",
        caption="The report's Fig. 6 and its near-uniform counterparts: each discretization built as in the "
                "study but with about 800 points so the edges can be seen, from the equator and from the "
                "north pole. The lat-long points crowd at the poles in thin triangles (the two lat-long rows "
                "differ only in which diagonal splits each quad); random points give triangles of every size "
                "and shape.",
        tables=()))
    # error against h on each discretization (both norms)
    for kind, r in main.items():
        series = []
        for a, op in enumerate(_HEAT):
            series.append(Series(f"{op} (vertex sum)", r.h_values, r.heat[a, :, 0, 0], linestyle="-"))
            series.append(Series(f"{op} (area-weighted)", r.h_values, r.heat[a, :, 0, 1], linestyle="--"))
        flat = np.array([r.h_values[0], r.h_values[-1]])
        series.append(Series("cotan (vertex sum)", flat, np.full(2, r.cotan[0, 0]), marker="", linestyle="-"))
        series.append(Series("cotan (area-weighted)", flat, np.full(2, r.cotan[0, 1]), marker="",
                             linestyle="--"))
        figs.append(LineFigure(
            f"error_vs_h_{kind}",
            f"Relative L2 error of Δx² against h, {kind} sphere ({r.mesh.n_vertices} vertices)",
            _H_LABEL, _ERROR_LABEL, tuple(series), logx=True, logy=True,
            caption="Error of the heat operators (markers) against their time parameter h, in the vertex-sum "
                    "norm (solid) and the area-weighted norm (dashed); the cotan Laplacian has no h and is "
                    "the flat line of its colour. The minimum of a curve is that operator's best h on this "
                    "mesh.",
            tables=("errors",)))
    # per density (the report's Fig. 5 and 7): one panel per point count, cotan beside the heat operators
    for kind in cfg.density_kinds:
        series = []
        for n in sizes:
            run = sweep[(kind, n)]
            panel = f"n = {run.mesh.n_vertices}"
            for a, op in enumerate(_HEAT):
                series.append(Series(op, run.h_values, run.heat[a, :, 0, 0], panel=panel))
            series.append(Series("cotan (no h)", np.array([run.h_values[0], run.h_values[-1]]),
                                 np.full(2, run.cotan[0, 0]), marker="", panel=panel))
        which = "Fig. 5" if kind in NEAR_UNIFORM else "Fig. 7"
        figs.append(LineFigure(
            f"density_{kind}", f"Error of Δx² against h at each density, {kind} spheres ({which})", _H_LABEL,
            _ERROR_LABEL + ", vertex sum", tuple(series), logx=True, logy=True,
            caption=f"One panel per point count n of the {kind} unit sphere (shared axes): the heat "
                    "operators' error against h beside the cotan Laplacian's (flat: it has no h). The "
                    "minimum moves to smaller h as n grows; where a heat curve dips below the cotan line, "
                    "that operator at that h beats cotan.",
            tables=("density",)))
    # convergence under refinement
    for kind in cfg.density_kinds:
        runs = [sweep[(kind, n)] for n in sizes]
        e = np.array([r.mean_edge for r in runs])
        series = [Series("cotan", e, np.array([r.cotan[0, 0] for r in runs]))]
        for a, op in enumerate(_HEAT):
            series.append(Series(f"{op}, default h", e, np.array([r.heat_rule[a, 0, 0] for r in runs])))
            series.append(Series(f"{op}, optimal h", e, np.array([_optimum(r.h_values, r.heat[a, :, 0, 0])[1]
                                                                    for r in runs]), linestyle="--"))
        figs.append(LineFigure(
            f"convergence_{kind}", f"Error of Δx² under refinement, {kind} spheres",
            "mean edge length ē (unit sphere)",
            _ERROR_LABEL + ", vertex sum", tuple(series), logx=True, logy=True, reference_slopes=(1.0, 2.0),
            reference_labels=("O(ē)", "O(ē²)"),
            caption="Error against the mean edge length ē (finer meshes to the left) for cotan and for the "
                    "heat operators with the default h rule and with the best h of the sweep (dashed); the "
                    "grey guides have slopes 1 and 2, so a curve parallel to O(ē²) converges quadratically.",
            tables=("convergence", "density")))
    # optimal h against the mean edge length, one panel per heat operator
    series = []
    for op in _HEAT:
        for kind in cfg.density_kinds:
            t = optimal.where(kind=kind, operator=op)
            series.append(Series(kind, t.column("mean_edge").astype(float), t.column("h_opt").astype(float),
                                 panel=op))
    if series and len(sizes) >= 2:
        e = np.array(sorted({float(v) for s in series for v in s.x}))
        for op in _HEAT:
            series.append(Series(f"default rule {DEFAULT_H_FACTOR:g} ē^{DEFAULT_H_EXPONENT:g}", e,
                                 DEFAULT_H_FACTOR * e**DEFAULT_H_EXPONENT, marker="", linestyle=":",
                                 panel=op))
            series.append(Series("ē²", e, e**2, marker="", linestyle="-.", panel=op))
        figs.append(LineFigure(
            "optimal_h", "Optimal h against the mean edge length (unit spheres, f = x²)",
            "mean edge length ē (unit sphere)", "optimal heat-kernel time h* (length²)", tuple(series),
            logx=True, logy=True,
            caption="One panel per heat operator: the h of the smallest error of Δx² at each density of each "
                    "sweep (markers) against the mean edge length, beside the default rule and ē² (lines "
                    "without markers); a slope of 2 means h* ∝ ē².",
            tables=("optimal_h", "h_fit")))
    # pole against equator on the two lat-long triangulations
    lat = [k for k in ("latlon", "latlon-grid") if k in main]
    figs.append(BarFigure(
        "poles", "Pole against equator error on the lat-long sphere, per operator", OPERATORS,
        {k: [pole_equator_ratio(main[k].mesh, main[k].error_field(op)) for op in OPERATORS] for k in lat},
        ylabel=f"RMS error |z| > {POLE_Z:g} / RMS error |z| < {EQUATOR_Z:g}", xlabel="operator", logy=True,
        caption="How much larger each operator's error of Δx² is at the poles than on the equator (heat "
                "operators at their best h), on the lat-long points triangulated as their convex hull "
                "(latlon) and by the grid (latlon-grid). A bar at 1 means no difference; the ledger calls a "
                "ratio above 1.5 'bigger'.",
        tables=("regions",)))
    if valence_runs:
        x = np.array([v.valence_std for v in valence_runs])
        figs.append(LineFigure(
            "valence", "Error of Δx² against the spread of vertex valences (same points, flipped edges)",
            "standard deviation of the vertex valence", _ERROR_LABEL + ", vertex sum",
            tuple(Series(op if op == "cotan" else f"{op} (best h)", x,
                         np.array([v.errors.best_error(op) for v in valence_runs])) for op in OPERATORS),
            logy=True,
            caption=f"A geodesic sphere of {valence_runs[0].errors.mesh.n_vertices} vertices with "
                    + ", ".join(f"{100 * f:g}" for f in cfg.valence_flips)
                    + " % of its edges flipped at random (the points never move): each operator's error "
                      "against the valence spread. Flips also make thinner triangles (valence.csv gives the "
                      "smallest angle).",
            tables=("valence",)))
    if cost.n_rows:
        figs.append(LineFigure(
            "cost", "Size of the assembled heat operator against h", "h / ē² (ē the mean edge length)",
            "stored non-zeros per row of the stiffness matrix", (Series(
                f"heat, fibonacci {int(cost.column('n')[0])} points", cost.column("h_over_e2").astype(float),
                cost.column("nonzeros_per_row").astype(float)),), logx=True, logy=True,
            caption="Non-zeros per row of the heat operator's stiffness matrix (the vertices within the "
                    "kernel's cutoff) against its time parameter: memory and build time grow with it "
                    "(cost.csv has bytes and seconds).", tables=("cost",)))
    return tuple(figs)


def _fmt(v: float) -> str:
    return f"{v:.3g}"


def _latlon_choice(main: dict[str, _MeshErrors]) -> list[str]:
    """The effect of triangulating the lat-long points by their hull instead of the grid."""
    if not {"latlon", "latlon-grid"} <= set(main):
        return []
    hull, grid = main["latlon"], main["latlon-grid"]
    Lh = cast(LaplaceOperator, laplacian(hull.mesh, "cotan", mass="mixed"))
    Lg = cast(LaplaceOperator, laplacian(grid.mesh, "cotan", mass="mixed"))
    stiff = float(abs(Lh.stiffness - Lg.stiffness).max())
    z = np.abs(np.asarray(hull.mesh.vertices)[:, 2])
    mh, mg = Lh.mass.diagonal(), Lg.mass.diagonal()
    rel = np.abs(mh - mg) / mg
    rows = [(k, *(main[k].best_error(op) for op in OPERATORS),
             *(pole_equator_ratio(main[k].mesh, main[k].error_field(op)) for op in OPERATORS))
            for k in ("latlon", "latlon-grid")]
    return ["## The lat-long points: Delaunay or grid", "",
            "The same points in two triangulations: their convex hull (`latlon`, the spherical Delaunay "
            "triangulation a program computes from the points, as the report's would have been) and the grid "
            "split (`latlon-grid`, every quad cut along the same diagonal). Both are spherical Delaunay "
            "triangulations (each quad's corners are cocircular, so either diagonal passes the empty-circle "
            "test; the test suite checks it on a small one), and their cotan stiffness matrices agree to "
            f"{stiff:.1e}: the difference is in the vertex areas, whose triangles depend on the diagonal. "
            f"The mixed (Voronoi) areas differ by up to {100 * float(rel[z > POLE_Z].max()):.3g} % at the "
            f"poles (|z| > {POLE_Z:g}) and {100 * float(rel[z < EQUATOR_Z].max()):.3g} % on the equator.", "",
            markdown_table(("triangulation", "cotan", "heat (best h)", "heat-voronoi (best h)", "cotan "
                            "pole/equator",
                            "heat pole/equator", "heat-voronoi pole/equator"), rows), "",
            f"With the grid split cotan is {_fmt(hull.best_error('cotan') / grid.best_error('cotan'))} × "
            "more accurate than on the hull, and the lat-long claims of the report (Fig. 4 poles, Fig. 7 "
            "left) are judged on the hull; the grid's numbers stand beside them in the ledger's measured "
            "column.", "",
            "![poles](poles.png)", ""]


def _report(main: dict[str, _MeshErrors], sweep: dict[tuple[str, int], _MeshErrors], sizes: Sequence[int],
            cfg: AccuracyConfig, tables: tuple[Table, ...], valence_runs: list[_ValenceRun],
            fem_report: str = "") -> str:
    errors, regions, density, optimal, h_fit, convergence, valence, cost, eigen, geodesic, curv = tables[:11]
    lines = ["# Accuracy of discrete Laplace–Beltrami operators on the sphere", ""]
    lines += [
        "Operators: `cotan` (mixed mass, Pinkall & Polthier 1993; Meyer et al. 2002), `heat` and "
        "`heat-voronoi` (Belkin, Sun & Wang 2008; barycentric and mixed Voronoi vertex areas), applied to f "
        "= x² on the unit sphere (exact Δf = 2 − 6x², the report's test) and to Y₃¹ (exact ΔY = −12Y). "
        "Error: ‖Δf − Δ_h f‖ / ‖Δf‖ in the vertex-sum norm (the report's) and area-weighted with the mixed "
        f"areas. ē is the mean edge length; h is swept over {', '.join(f'{f:g}' for f in cfg.h_factors)} × "
        "ē² and each heat operator is judged at the h of its smallest error (\"best h\"); the default rule "
        f"h = {DEFAULT_H_FACTOR:g} ē^{DEFAULT_H_EXPONENT:g} ℓ^{2 - DEFAULT_H_EXPONENT:g} (ℓ = √(area/4π)) is "
        f"marked `h_rule`. Kernel cutoff {cfg.cutoff:g}√h. The claims ledger above restates each claim of "
        "the SP-MORPH report that these numbers touch, with its literal test; the sections below hold the "
        "numbers.", ""]
    if cfg.quick:
        lines += ["*Quick configuration: small meshes; the numbers and verdicts are indicative only.*", ""]
    rows: list[tuple[object, ...]] = []
    for kind, r in main.items():
        degree = np.bincount(np.asarray(r.mesh.edges).ravel(), minlength=r.mesh.n_vertices)
        L = np.asarray(r.mesh.edge_lengths)
        rows.append((kind, _DESCRIPTION[kind], r.mesh.n_vertices, r.mean_edge,
                     float(np.degrees(np.asarray(r.mesh.corner_angles).min())),
                     float((L.max(1) / L.min(1)).max()), float(degree.std())))
    lines += ["## The spheres", "",
              markdown_table(("sphere", "construction", "n", "mean edge", "min angle (°)", "max edge ratio",
                              "valence std"), rows), "",
              "![wireframes](wireframes.png)", ""]
    rows = []
    for kind, r in main.items():
        best = [r.best(a) for a in range(2)]
        bestm = [r.best(a, 0, 1) for a in range(2)]
        e2 = r.mean_edge**2
        rows.append((kind, r.mesh.n_vertices, r.cotan[0, 0], best[0][1], r.h_values[best[0][0]] / e2,
                     best[1][1], r.h_values[best[1][0]] / e2, r.heat_rule[0, 0, 0], r.heat_rule[1, 0, 0],
                     r.cotan[0, 1], bestm[0][1], bestm[1][1]))
    lines += ["## Errors on the main spheres (f = x²; the report's Fig. 3 and 4)", "",
              markdown_table(("sphere", "n", "cotan", "heat best", "at h/ē²", "heat-voronoi best", "at h/ē²",
                              "heat (rule)", "heat-voronoi (rule)", "cotan (area)", "heat best (area)",
                              "heat-voronoi best (area)"), rows), "",
              "![exact and discrete](laplacian_x2.png)", "", "![error maps](error_maps.png)", "",
              "Where the errors sit (pole against equator, worst triangles against the best, the pointwise "
              "size):", "",
              markdown_table(("sphere", "operator", "pole/equator", "edge-ratio top/bottom quarter", "p99 "
                              "|error|",
                              "max |error|"),
                             [(r[0], r[2], r[3], r[4], r[7], r[8]) for r in regions.rows()]), ""]
    lines += [f"![error vs h {kind}](error_vs_h_{kind}.png)" for kind in main] + [""]
    lines += _latlon_choice(main)
    if valence_runs:
        lines += ["## Valence: the same points, more and more edges flipped", "",
                  f"A geodesic sphere of {valence_runs[0].errors.mesh.n_vertices} vertices (valence 6 but "
                  "for 12 vertices of valence 5) with a share of its edges flipped at random "
                  "(`spmorph.geometry.edits.random_edge_flips`: each flip keeps the points and needs nearly "
                  "coplanar faces and angles of at least 2°). The valence spread grows; so does the "
                  "triangles' irregularity, which the cotan column shows.", "",
                  markdown_table(valence.header, valence.rows()), "", "![valence](valence.png)", ""]
    lines += ["## Density sweep, optimal h and convergence", "",
              "Error against h per density (the report's Fig. 5 on the near-uniform points, Fig. 7 on the "
              "lat-long and random ones): density_*.png; the error under refinement: convergence_*.png; the "
              "optimal h against ē: optimal_h.png.", ""]
    if convergence.n_rows:
        lines += ["Fit of the optimal h (vertex-sum error) as h* = C ē^p over the sweep "
                  f"({', '.join(map(str, sizes))} points), using the sizes whose optimum lies inside the h "
                  "range:", "",
                  markdown_table(h_fit.header,
                                 h_fit.rows()) if h_fit.n_rows else "(no optimum inside the h range)", ""]
        lines += [f"The default rule of `spmorph.laplacian(..., 'heat')` is h = {DEFAULT_H_FACTOR:g} "
                  f"ē^{DEFAULT_H_EXPONENT:g} on a unit sphere.", ""]
        lines += ["Observed convergence rates (slope of log error against log ē):", "",
                  markdown_table(convergence.header, convergence.rows()), ""]
        for kind in cfg.density_kinds:
            lines += [f"![density {kind}](density_{kind}.png)",
                      f"![convergence {kind}](convergence_{kind}.png)"]
        lines += ["![optimal h](optimal_h.png)", ""]
        rows = [(r[0], r[1], r[3], r[5], r[6], r[7], r[8]) for r in optimal.rows()]
        lines += [markdown_table(("kind", "n", "operator", "h*", "h*/ē²", "error at h*", "inside h range"),
                                 rows), ""]
    if cost.n_rows:
        lines += ["## Cost of large neighbourhoods", "",
                  markdown_table(cost.header, cost.rows()), "", "![cost](cost.png)", ""]
    if eigen.n_rows:
        lines += ["## Eigenvalues against l(l+1)", "",
                  "Mean relative error of the eigenvalues of degree l (heat operators at the default h):", ""]
        rows = []
        for kind in DISCRETIZATIONS:
            for op in OPERATORS:
                t = eigen.where(discretization=kind, operator=op)
                if not t.n_rows:
                    continue
                l = t.column("l").astype(int)
                rel = t.column("relative_error").astype(float)
                rows.append((kind, int(t.column("n")[0]), op,
                             *[float(np.mean(rel[l == d])) for d in range(1, 5)]))
                if op != "cotan":
                    lim = t.column("continuous_limit_error").astype(float)
                    rows.append((kind, "", f"{op}: continuous limit at h = {float(t.column('h')[0]):.3g}",
                                 *[float(lim[l == d][0]) for d in range(1, 5)]))
        lines += [markdown_table(("sphere", "n", "operator", "l=1", "l=2", "l=3", "l=4"), rows, floats=".2e"),
                  "",
                  "The continuous-limit rows are the eigenvalues of the heat operator on the exact sphere at "
                  "the same h (Funk–Hecke), so the difference between a heat row and its limit row is the "
                  "mesh's share of the error, the limit row the kernel's own bias.", ""]
    if geodesic.n_rows:
        lines += ["## Geodesic distances in the kernel", "",
                  "Error of Δx² (vertex sum) with the kernel on Euclidean distances, heat-method geodesics "
                  "(potpourri3d) and the exact great-circle distances:", ""]
        rows = []
        for kind in dict.fromkeys(geodesic.column("discretization").tolist()):
            for op in _HEAT:
                t = geodesic.where(discretization=kind, operator=op)
                for f in dict.fromkeys(t.column("h_over_e2").tolist()):
                    u = t.where(h_over_e2=f)
                    by = dict(zip(u.column("distance").tolist(), u.column("error_vertex").astype(float),
                                  strict=True))
                    rows.append((kind, op, f, by.get("euclidean"), by.get("geodesic"),
                                 by.get("great-circle")))
        lines += [markdown_table(("sphere", "operator", "h/ē²", "euclidean", "heat-method geodesic",
                                  "great-circle"), rows), ""]
        hs = sorted(set(geodesic.column("h").astype(float).tolist()))
        bias = [(f"{h:.3g}", continuous_heat_eigenvalue(2, h) / 6 - 1,
                 continuous_heat_eigenvalue(2, h, "great-circle") / 6 - 1) for h in hs]
        lines += ["The kernel's own bias on the exact sphere (relative error of the degree-2 eigenvalue of "
                  "the continuous operator, Funk–Hecke) with chord and with arc distances:", "",
                  markdown_table(("h", "chord (euclidean)", "arc (great-circle)"), bias), ""]
    lines += ["## Curvature (Meyer et al. 2002)", "",
              "H = ½|Δx| (cotan Laplacian of the positions over the mixed area, sign from the normal), "
              "K = angle deficit over the mixed area; errors area-weighted and relative to the RMS of the "
              "exact value.",
              "", markdown_table(curv.header, curv.rows(), floats=".3g"), ""]
    if fem_report:
        lines += [fem_report]
    lines += ["## Tables", "", "- `claims.csv`: the claims ledger."]
    lines += [f"- `{t.name}.csv`: {t.description}" for t in tables] + [""]
    return "\n".join(lines)
