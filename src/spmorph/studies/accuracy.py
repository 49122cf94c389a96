"""How accurately discrete Laplacians reproduce the sphere's: the SP-MORPH comparisons and beyond.

:func:`accuracy_study` applies cotan (mixed mass), ``heat`` and
``heat-voronoi`` (Belkin, Sun & Wang 2008) to ``f = x²`` on the unit sphere,
whose exact Laplacian is ``2 − 6x²``, and to the spherical harmonic ``Y₃¹``
(``ΔY = −12 Y``), and measures the normalized L2 error
``‖Δf − Δ_h f‖ / ‖Δf‖`` in two norms: the plain vertex sum
``(Σ_i e_i²)^½`` and the area-weighted one ``(Σ_i A_i e_i²)^½`` with ``A_i``
the mixed Voronoi areas (the same weights for every operator).  It does so

* on the report's three sphere discretizations of about 8000 points:
  latitude–longitude (uniform in the azimuth–elevation plane, dense at the
  poles), near-uniform (icosphere and Fibonacci spiral), and random uniform
  points (convex hull), for the heat operators over a log range of ``h``;
* over a sweep of densities (Fibonacci and random points), giving the error
  against ``h`` per density, the optimal ``h`` as a function of the mean edge
  length ``ē`` (with a fit ``h* = C ē^p``) and the observed convergence rate
  of every operator, the heat operators with ``h`` from the default rule of
  :func:`spmorph.operators.heat.default_h` and at their optimum;
* on the eigenvalues (``l(l+1)``, multiplicity ``2l+1``) of each operator;
* with geodesic instead of Euclidean distances in the kernel (small meshes);
* for the curvature estimates of :mod:`spmorph.geometry.curvature` on
  spheres, an ellipsoid and a torus;
* and for the eigenvalues of Lagrange finite elements of order 1 to 3, flat
  and curved, against degrees of freedom on a sphere, a torus and an
  ellipsoid (:mod:`spmorph.studies.eigen_convergence`).

The heat operators' errors over many ``h`` come from
:func:`spmorph.operators.heat.heat_apply` (one neighbour search, no matrix),
which computes exactly ``op.apply`` of :func:`spmorph.laplacian`'s heat
operators (a test checks this); eigenvalues use the assembled operators.
"""

# ruff: noqa: E741 - l is the standard name of a spherical-harmonic degree

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from .._typing import FloatArray, ProgressCallback
from ..errors import OptionError
from ..geometry import TriMesh, curvatures, mixed_areas, shapes
from ..operators import laplacian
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
from .eigen_convergence import ConvergenceConfig, eigen_convergence
from .results import LineFigure, MeshFigure, Series, StudyResult, Table, markdown_table

__all__ = ["AccuracyConfig", "accuracy_study", "sphere_discretization", "DISCRETIZATIONS", "OPERATORS",
           "FUNCTIONS", "relative_error", "continuous_heat_eigenvalue"]

#: The sphere discretizations: SP-MORPH's three kinds, near-uniform in two constructions.
DISCRETIZATIONS: tuple[str, ...] = ("latlon", "icosphere", "fibonacci", "random")
#: The operators compared.
OPERATORS: tuple[str, ...] = ("cotan", "heat", "heat-voronoi")
#: Test functions: x² (exact Δ = 2 − 6x²) and the real spherical harmonic Y_3^1 (exact Δ = −12 Y).
FUNCTIONS: tuple[str, ...] = ("x^2", "Y_3^1")
_HEAT = ("heat", "heat-voronoi")
_DESCRIPTION = {
    "latlon": "latitude-longitude (uniform in azimuth-elevation, dense at the poles)",
    "icosphere": "subdivided icosahedron (near-uniform)",
    "fibonacci": "Fibonacci spiral points, convex hull (near-uniform)",
    "random": "uniform random points, convex hull",
}


@dataclass(frozen=True)
class AccuracyConfig:
    """What :func:`accuracy_study` computes; :meth:`quick` is a configuration that runs in seconds."""

    n_points: int = 8000
    """Points of each main discretization (the icosphere takes the nearest level)."""
    sizes: tuple[int, ...] = (1000, 2000, 4000, 8000, 16000, 32000)
    """Point counts of the density sweep (Fibonacci and random)."""
    h_factors: tuple[float, ...] = (0.25, 0.5, 1.0, 2.0, 4.0, 8.0, 16.0)
    """``h / ē²`` of the sweep (``ē`` the mean edge length of each mesh)."""
    eig_points: int = 2562
    """Points of the meshes whose first 25 eigenvalues are compared."""
    geodesic_points: int = 2562
    """Points of the meshes of the geodesic-distance comparison (0 skips it)."""
    curvature_level: int = 5
    """Icosphere level of the ellipsoid; the torus has ``32·2^(level−3)`` × half that vertices."""
    cutoff: float = DEFAULT_CUTOFF
    seed: int = 0
    quick: bool = False
    density_kinds: tuple[str, ...] = ("fibonacci", "random")
    """Discretizations of the density sweep."""
    map_cell: int = 300
    """Pixel size of each error-map cell."""
    fem_eigenvalues: int = 49
    """Non-zero eigenvalues of the finite-element convergence study."""
    fem_max_dofs: int = 45_000
    """Largest problem of its refinement series (0 skips that part)."""
    fem_coarser_reference: int = 0
    """Refinements below the default of its reference solves (torus, ellipsoid)."""

    @classmethod
    def quick_config(cls, seed: int = 0) -> AccuracyConfig:
        """Small meshes (a few hundred points) and few ``h``: seconds, for trying it out and for tests."""
        return cls(n_points=600, sizes=(400, 800), h_factors=(0.5, 1.0, 2.0, 4.0, 8.0), eig_points=162,
                   geodesic_points=162, curvature_level=3, seed=seed, quick=True, map_cell=160,
                   fem_eigenvalues=15, fem_max_dofs=1500, fem_coarser_reference=2)


def sphere_discretization(kind: str, n: int, *, seed: int = 0) -> TriMesh:
    """A unit sphere of about ``n`` vertices of one of :data:`DISCRETIZATIONS`.

    ``latlon``: ``latlon_sphere(k, 2k)`` with ``k = round(√(n/2))``;
    ``icosphere``: the level nearest ``n`` in log scale; ``fibonacci`` and
    ``random`` (seeded): exactly ``n`` points.

    Examples
    --------
    >>> [sphere_discretization(k, 8000).n_vertices for k in DISCRETIZATIONS]
    [7814, 10242, 8000, 8000]
    """
    if kind == "latlon":
        k = max(2, round(math.sqrt(n / 2)))
        return shapes.latlon_sphere(k, 2 * k)
    if kind == "icosphere":
        return shapes.icosphere(max(0, min(10, round(math.log(max(n - 2, 10) / 10) / math.log(4)))))
    if kind == "fibonacci":
        return shapes.fibonacci_sphere(n)
    if kind == "random":
        return shapes.random_sphere(n, rng=seed)
    raise OptionError(f"unknown discretization {kind!r}; valid values are {', '.join(map(repr, DISCRETIZATIONS))}")


def relative_error(approx: FloatArray, exact: FloatArray, weights: FloatArray | None = None) -> float:
    """``‖approx − exact‖ / ‖exact‖`` in the vertex-sum norm, or weighted by ``weights`` (areas).

    Examples
    --------
    >>> relative_error(np.array([1.0, 2.0]), np.array([1.0, 1.0]))
    0.7071067811865476
    """
    e = np.asarray(approx) - np.asarray(exact)
    w = np.ones(e.shape[0]) if weights is None else np.asarray(weights)
    return float(math.sqrt(np.sum(w * e * e) / np.sum(w * np.asarray(exact) ** 2)))


def _functions(mesh: TriMesh) -> tuple[FloatArray, FloatArray]:
    """``(n, 2)`` values of x² and Y_3^1 and their exact Laplacians."""
    V = np.asarray(mesh.vertices)
    x = V[:, 0]
    y = shapes.real_spherical_harmonic(3, 1, V)
    return np.stack([x * x, y], axis=1), np.stack([shapes.sphere_laplacian_of_x_squared(V), -12.0 * y], axis=1)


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
    mean_edge: float
    h_values: FloatArray
    h_rule: float
    cotan: FloatArray  # (2 functions, 2 norms)
    heat: FloatArray  # (2 operators, len(h), 2 functions, 2 norms)
    heat_rule: FloatArray  # (2 operators, 2 functions, 2 norms)
    cotan_field: FloatArray  # (n,) pointwise |error| of x²
    heat_fields: FloatArray  # (2 operators, len(h), n) pointwise |error| of x²


def _mesh_errors(name: str, mesh: TriMesh, h_factors: Sequence[float], cutoff: float) -> _MeshErrors:
    F, exact = _functions(mesh)
    weights = mixed_areas(mesh)
    ebar = float(np.mean(mesh.unique_edge_lengths))
    hs = np.asarray(h_factors, dtype=np.float64) * ebar * ebar
    h_rule = default_h(mesh)
    cot = laplacian(mesh, "cotan", mass="mixed").apply(F)
    cotan = np.array([[relative_error(cot[:, k], exact[:, k], w) for w in (None, weights)] for k in range(2)])
    out = heat_apply(mesh, F, np.append(hs, h_rule), areas=_vertex_areas(mesh), cutoff=cutoff)
    err = np.array([[[[relative_error(out[i, a, :, k], exact[:, k], w) for w in (None, weights)]
                      for k in range(2)] for i in range(out.shape[0])] for a in range(2)])
    fields = np.abs(out[:-1, :, :, 0] - exact[None, None, :, 0]).transpose(1, 0, 2)
    return _MeshErrors(name, mesh, ebar, hs, h_rule, cotan, err[:, :-1], err[:, -1],
                       np.abs(cot[:, 0] - exact[:, 0]), fields)


def _optimum(hs: FloatArray, errors: FloatArray) -> tuple[float, float]:
    """The minimizing ``h`` and error, refined by a parabola through the three grid points around the minimum (log–log)."""
    k = int(np.argmin(errors))
    if 0 < k < len(hs) - 1:
        x, y = np.log(hs[k - 1:k + 2]), np.log(errors[k - 1:k + 2])
        a, b, c = np.polyfit(x, y, 2)
        if a > 0:
            xm = float(np.clip(-b / (2 * a), x[0], x[-1]))
            return math.exp(xm), math.exp(float(np.polyval([a, b, c], xm)))
    return float(hs[k]), float(errors[k])


def continuous_heat_eigenvalue(l: int, h: float, distance: str = "euclidean") -> float:
    """Eigenvalue of ``−L_h`` on the degree-``l`` harmonics of the unit sphere, for the continuous heat operator.

    By the Funk–Hecke theorem ``L_h Y_l = μ_l Y_l`` with
    ``μ_l = (2π / 4πh²) ∫_{−1}^{1} exp(−d(t)²/4h) (P_l(t) − 1) dt``, ``d² = 2 − 2t``
    (chord, ``"euclidean"``) or ``d = arccos t`` (``"great-circle"``); the
    value returned is ``−μ_l``, to compare with ``l(l+1)``: the bias of the
    kernel itself, with no mesh involved.  For chords and small ``h`` the
    relative bias is ``−(l−1)(l+2)h/2`` (Taylor expansion of ``P_l`` at 1).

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
        op = (laplacian(mesh, "cotan", mass="mixed") if op_name == "cotan"
              else laplacian(mesh, op_name, cutoff=cutoff))
        h = float(op.parameters.get("h", float("nan")))  # type: ignore[arg-type]
        ev = eigs(op, 25).eigenvalues
        limit = {d: (continuous_heat_eigenvalue(d, h) if op_name != "cotan" else float("nan")) for d in range(1, 5)}
        for i in range(1, 25):
            rows.append((kind, mesh.n_vertices, op_name, h, i, int(l[i]), float(exact[i]), float(ev[i]),
                         float((ev[i] - exact[i]) / exact[i]), float((limit[int(l[i])] - exact[i]) / exact[i])))
    return rows


def _geodesic_rows(kind: str, mesh: TriMesh, factors: Sequence[float], cutoff: float) -> list[tuple[object, ...]]:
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
            M = mass_matrix_from_lengths(np.asarray(mesh.faces), np.asarray(mesh.edge_lengths), mesh.n_vertices,
                                         areas)  # type: ignore[arg-type]
            for f, h in zip(factors, hs, strict=True):
                op = heat_operator_from_pairs(M, i, j, d, h, cutoff=cutoff, areas=areas)
                rows.append((kind, mesh.n_vertices, op_name, distance, h, f,
                             relative_error(op.apply(F[:, 0]), exact[:, 0])))
    return rows


def accuracy_study(config: AccuracyConfig | None = None, *, progress: ProgressCallback | None = None) -> StudyResult:
    """Run the accuracy study (see the module docstring) and return its tables, figures and report.

    Parameters
    ----------
    config : AccuracyConfig, optional
        Sizes and ranges; default :class:`AccuracyConfig` (about 3 minutes on
        two cores, plus the finite-element convergence); ``AccuracyConfig.quick_config()`` runs in seconds.
    progress : callable, optional
        ``progress(done, total, message)``.

    Returns
    -------
    StudyResult
        Tables ``errors`` (main discretizations), ``density``, ``optimal_h``,
        ``h_fit``, ``convergence``, ``eigenvalues``, ``geodesic``,
        ``curvature`` and (unless ``fem_max_dofs`` is 0) ``eigen_convergence``,
        ``eigen_rates`` and ``eigen_reference``; error maps, error-vs-h
        curves, density curves, convergence and optimal-h plots, the
        finite-element convergence plots ``eigen_convergence_<surface>``; a
        Markdown report.

    References
    ----------
    M. Belkin, J. Sun and Y. Wang, "Discrete Laplace operator on meshed
    surfaces", SoCG 2008.  M. Meyer, M. Desbrun, P. Schröder and A. H. Barr,
    "Discrete differential-geometry operators for triangulated 2-manifolds",
    2002.  The SP-MORPH spectral-processing report (its sphere comparisons).

    Examples
    --------
    >>> cfg = AccuracyConfig(n_points=200, sizes=(200,), h_factors=(1.0, 4.0), eig_points=0,
    ...                      geodesic_points=0, curvature_level=1, density_kinds=("fibonacci",), fem_max_dofs=0)
    >>> result = accuracy_study(cfg)
    >>> sorted(set(result.table("errors").columns["operator"]))
    ['cotan', 'heat', 'heat-voronoi']
    """
    cfg = config or AccuracyConfig()
    for kind in cfg.density_kinds:
        if kind not in DISCRETIZATIONS:
            raise OptionError(f"unknown density kind {kind!r}; valid values are {', '.join(map(repr, DISCRETIZATIONS))}")
    if not cfg.h_factors or min(cfg.h_factors) <= 0:
        raise OptionError(f"h_factors must be positive numbers; got {cfg.h_factors}")
    sizes = tuple(sorted(set(int(s) for s in cfg.sizes)))
    eig_kinds = DISCRETIZATIONS if cfg.eig_points > 0 else ()
    geo_kinds = ("icosphere", "latlon") if cfg.geodesic_points > 0 else ()
    total = (len(DISCRETIZATIONS) + len(cfg.density_kinds) * len(sizes) + len(eig_kinds) + len(geo_kinds) + 2
             + (5 if cfg.fem_max_dofs > 0 else 0))
    done = 0

    def step(message: str) -> None:
        nonlocal done
        done += 1
        if progress is not None:
            progress(done, total, message)

    header = ("discretization", "n", "mean_edge", "operator", "h", "h_over_e2", "h_rule", "function",
              "error_vertex", "error_mass")

    def rows_of(r: _MeshErrors) -> list[tuple[object, ...]]:
        out: list[tuple[object, ...]] = []
        e2 = r.mean_edge**2
        for k, fn in enumerate(FUNCTIONS):
            out.append((r.name, r.mesh.n_vertices, r.mean_edge, "cotan", float("nan"), float("nan"), False, fn,
                        float(r.cotan[k, 0]), float(r.cotan[k, 1])))
            for a, op in enumerate(_HEAT):
                for i, h in enumerate(r.h_values):
                    out.append((r.name, r.mesh.n_vertices, r.mean_edge, op, float(h), float(h / e2), False, fn,
                                float(r.heat[a, i, k, 0]), float(r.heat[a, i, k, 1])))
                out.append((r.name, r.mesh.n_vertices, r.mean_edge, op, r.h_rule, r.h_rule / e2, True, fn,
                            float(r.heat_rule[a, k, 0]), float(r.heat_rule[a, k, 1])))
        return out

    # 1. the three discretizations of the report (near-uniform in two constructions)
    main: dict[str, _MeshErrors] = {}
    for kind in DISCRETIZATIONS:
        mesh = sphere_discretization(kind, cfg.n_points, seed=cfg.seed)
        main[kind] = _mesh_errors(kind, mesh, cfg.h_factors, cfg.cutoff)
        step(f"{kind} sphere, {mesh.n_vertices} vertices: cotan and heat over {len(cfg.h_factors)} h")
    errors = Table.from_rows("errors", header, [row for r in main.values() for row in rows_of(r)],
                             "one operator, function and h on one of the main sphere discretizations "
                             "(h_rule marks the default rule's h)")

    # 2. density sweep
    sweep: dict[tuple[str, int], _MeshErrors] = {}
    for kind in cfg.density_kinds:
        for n in sizes:
            if n == main[kind].mesh.n_vertices:
                sweep[(kind, n)] = main[kind]
            else:
                mesh = sphere_discretization(kind, n, seed=cfg.seed)
                sweep[(kind, n)] = _mesh_errors(kind, mesh, cfg.h_factors, cfg.cutoff)
            step(f"density sweep: {kind}, {n} points")
    density = Table.from_rows("density", header, [row for r in sweep.values() for row in rows_of(r)],
                              "as errors, for the density sweep")

    # 3. optimal h, its fit against the mean edge length, convergence rates
    opt_rows: list[tuple[object, ...]] = []
    fit_rows: list[tuple[object, ...]] = []
    conv_rows: list[tuple[object, ...]] = []
    for kind in cfg.density_kinds:
        runs = [sweep[(kind, n)] for n in sizes]
        ebars = [r.mean_edge for r in runs]
        for a, op in enumerate(_HEAT):
            for k, fn in enumerate(FUNCTIONS):
                opts = [_optimum(r.h_values, r.heat[a, :, k, 0]) for r in runs]
                opts_mass = [_optimum(r.h_values, r.heat[a, :, k, 1]) for r in runs]
                inside = [bool(r.h_values[0] < h < r.h_values[-1]) for r, (h, _) in zip(runs, opts, strict=True)]
                for r, (h, e), ok in zip(runs, opts, inside, strict=True):
                    opt_rows.append((kind, r.mesh.n_vertices, r.mean_edge, op, fn, h, h / r.mean_edge**2, e, ok))
                use = [i for i, ok in enumerate(inside) if ok]
                if len(use) >= 2:
                    p, logc = np.polyfit(np.log([ebars[i] for i in use]), np.log([opts[i][0] for i in use]), 1)
                    fit_rows.append((kind, op, fn, float(math.exp(logc)), float(p), len(use)))
                if len(runs) >= 2:
                    conv_rows.append((kind, op + " (optimal h)", fn, _slope(ebars, [e for _, e in opts]),
                                      _slope(ebars, [e for _, e in opts_mass])))
                    conv_rows.append((kind, op + " (default rule)", fn, _slope(ebars, [r.heat_rule[a, k, 0] for r in runs]),
                                      _slope(ebars, [r.heat_rule[a, k, 1] for r in runs])))
        if len(runs) >= 2:
            for k, fn in enumerate(FUNCTIONS):
                conv_rows.append((kind, "cotan", fn, _slope(ebars, [r.cotan[k, 0] for r in runs]),
                                  _slope(ebars, [r.cotan[k, 1] for r in runs])))
    step("optimal h and convergence rates")
    optimal = Table.from_rows("optimal_h", ("kind", "n", "mean_edge", "operator", "function", "h_opt", "h_opt_over_e2",
                                            "error_at_opt", "inside_grid"), opt_rows,
                              "the h minimizing the vertex-sum error (parabola through the grid minimum, log-log); "
                              "inside_grid is false when the minimum sits at an end of the h range")
    h_fit = Table.from_rows("h_fit", ("kind", "operator", "function", "C", "p", "sizes_used"), fit_rows,
                            "least-squares fit h_opt = C * mean_edge^p over the sweep sizes whose optimum is inside "
                            "the h range (unit spheres)")
    convergence = Table.from_rows("convergence", ("kind", "operator", "function", "rate_vertex", "rate_mass"), conv_rows,
                                  "slope of log error against log mean edge length over the density sweep")

    # 4. eigenvalues
    eig_rows: list[tuple[object, ...]] = []
    for kind in eig_kinds:
        eig_rows += _eigen_rows(kind, sphere_discretization(kind, cfg.eig_points, seed=cfg.seed), cfg.cutoff)
        step(f"eigenvalues on the {kind} sphere")
    eigen = Table.from_rows("eigenvalues", ("discretization", "n", "operator", "h", "index", "l", "exact", "computed",
                                            "relative_error", "continuous_limit_error"), eig_rows,
                            "eigenvalue i (1..24) of L phi = lambda M phi beside l(l+1); heat operators at the default h, "
                            "with the relative error of the continuous heat operator at that h (Funk-Hecke)")

    # 5. geodesic distances
    geo_rows: list[tuple[object, ...]] = []
    for kind in geo_kinds:
        geo_rows += _geodesic_rows(kind, sphere_discretization(kind, cfg.geodesic_points, seed=cfg.seed),
                                   (0.5, 1.0, 2.0, 4.0), cfg.cutoff)
        step(f"geodesic distances on the {kind} sphere")
    geodesic = Table.from_rows("geodesic", ("discretization", "n", "operator", "distance", "h", "h_over_e2",
                                            "error_vertex"), geo_rows,
                               "x^2 error with Euclidean, heat-method geodesic (potpourri3d) and exact great-circle "
                               "distances in the kernel")

    # 6. curvature
    curv = Table.from_rows("curvature", ("shape", "discretization", "n", "quantity", "rel_l2_error", "rel_max_error",
                                         "gauss_bonnet_residual"), _curvature_rows(cfg.curvature_level),
                           "curvature estimates against the exact H and K (area-weighted L2 and max, relative to "
                           "the RMS of the exact value); Gauss-Bonnet residual sum(K A) - 2 pi chi")
    step("curvature")

    # 7. finite elements of order 1-3: eigenvalue convergence
    fem_tables: tuple[Table, ...] = ()
    fem_figures: tuple[LineFigure, ...] = ()
    fem_report = ""
    if cfg.fem_max_dofs > 0:
        fem_tables, fem_figures, fem_report = eigen_convergence(
            ConvergenceConfig(eigenvalues=cfg.fem_eigenvalues, max_dofs=cfg.fem_max_dofs,
                              coarser_reference=cfg.fem_coarser_reference), step=step)

    figures = _figures(main, sweep, sizes, cfg, optimal, h_fit) + fem_figures
    tables = (errors, density, optimal, h_fit, convergence, eigen, geodesic, curv)
    tables += fem_tables
    report = _report(main, sweep, sizes, cfg, tables, figures, fem_report)
    params = {"n_points": cfg.n_points, "sizes": list(sizes), "h_factors": list(cfg.h_factors),
              "eig_points": cfg.eig_points, "geodesic_points": cfg.geodesic_points,
              "curvature_level": cfg.curvature_level, "cutoff": cfg.cutoff, "seed": cfg.seed, "quick": cfg.quick,
              "density_kinds": list(cfg.density_kinds), "default_h_rule": [DEFAULT_H_FACTOR, DEFAULT_H_EXPONENT],
              "fem_eigenvalues": cfg.fem_eigenvalues, "fem_max_dofs": cfg.fem_max_dofs,
              "fem_coarser_reference": cfg.fem_coarser_reference}
    return StudyResult("accuracy", tables, figures, report, params)


def _best(r: _MeshErrors, a: int, k: int = 0, norm: int = 0) -> tuple[int, float]:
    i = int(np.argmin(r.heat[a, :, k, norm]))
    return i, float(r.heat[a, i, k, norm])


def _figures(main: dict[str, _MeshErrors], sweep: dict[tuple[str, int], _MeshErrors], sizes: Sequence[int],
             cfg: AccuracyConfig, optimal: Table, h_fit: Table) -> tuple[LineFigure | MeshFigure, ...]:
    figs: list[LineFigure | MeshFigure] = []
    error_label = "‖Δf − Δ_h f‖ / ‖Δf‖ (dimensionless)"
    h_label = "heat-kernel time h (length², unit sphere)"
    # error maps (the report's figure 4): cotan and the heat operators at their best h, one row per discretization,
    # each seen from the equator and from a pole (where the latitude-longitude sphere's slivers meet); one colour
    # scale per row, topped at the 99th percentile of its heat-voronoi error
    rows, meshes, row_scales = [], [], []
    for r in main.values():
        fields = [r.cotan_field] + [r.heat_fields[a, _best(r, a)[0]] for a in range(2)]
        top = float(np.percentile(fields[2], 99)) or 1.0
        rows.append(tuple(f for f in fields for _ in range(2)))
        meshes.append(r.mesh)
        row_scales.append(top)
    views = ({"camera": {"direction": (1.0, 0.35, 0.0), "view_up": (0.0, 0.0, 1.0)}},
             {"camera": {"direction": (0.0, 0.0, 1.0), "view_up": (0.0, 1.0, 0.0)}})
    figs.append(MeshFigure(
        "error_maps", "Pointwise error |Δf − Δ_h f| of f = x² on four unit-sphere discretizations", tuple(meshes),
        tuple(rows), row_titles=tuple(main), col_titles=tuple(f"{op}, {v}" for op in OPERATORS
                                                               for v in ("equator", "north pole")),
        cell_size=(cfg.map_cell, cfg.map_cell), render_options={"colormap": "viridis"},
        row_options=tuple({"clim": (0.0, top)} for top in row_scales), column_options=views * len(OPERATORS),
        colorbar="rows", colorbar_label=tuple(f"|Δf − Δ_h f|, {kind}" for kind in main),
        caption="Each row is one discretization of the unit sphere, each pair of columns one operator (the heat "
                "operators at the h of their smallest error), seen from the equator (z up) and from the north "
                "pole. Colour: the absolute error of Δ_h x² against the exact 2 − 6x² at each vertex, on the "
                "row's scale (right), which tops out at the 99th percentile of the row's heat-voronoi error: "
                "brighter is worse, and values above it are drawn at the top colour.",
        tables=("errors",)))
    # error against h on each discretization (both norms), the report's figures 5 and 7
    for kind, r in main.items():
        series = []
        for a, op in enumerate(_HEAT):
            series.append(Series(f"{op} (vertex sum)", r.h_values, r.heat[a, :, 0, 0], linestyle="-"))
            series.append(Series(f"{op} (area-weighted)", r.h_values, r.heat[a, :, 0, 1], linestyle="--"))
        flat = np.array([r.h_values[0], r.h_values[-1]])
        series.append(Series("cotan (vertex sum)", flat, np.full(2, r.cotan[0, 0]), marker="", linestyle="-"))
        series.append(Series("cotan (area-weighted)", flat, np.full(2, r.cotan[0, 1]), marker="", linestyle="--"))
        figs.append(LineFigure(
            f"error_vs_h_{kind}", f"Relative L2 error of Δx² against h, {kind} sphere ({r.mesh.n_vertices} vertices)",
            h_label, error_label, tuple(series), logx=True, logy=True,
            caption="Error of the heat operators (markers) against their time parameter h, in the vertex-sum norm "
                    "(solid) and the area-weighted norm (dashed); the cotan Laplacian has no h and is the flat line "
                    "of its colour. The minimum of a curve is that operator's best h on this mesh.",
            tables=("errors",)))
    # per density (figure 5): one panel per point count, cotan beside the heat operators
    for kind in cfg.density_kinds:
        series = []
        for n in sizes:
            run = sweep[(kind, n)]
            panel = f"n = {n}"
            for a, op in enumerate(_HEAT):
                series.append(Series(op, run.h_values, run.heat[a, :, 0, 0], panel=panel))
            series.append(Series("cotan (no h)", np.array([run.h_values[0], run.h_values[-1]]),
                                 np.full(2, run.cotan[0, 0]), marker="", panel=panel))
        figs.append(LineFigure(
            f"density_{kind}", f"Error of Δx² against h at each density, {kind} spheres", h_label,
            error_label + ", vertex sum", tuple(series), logx=True, logy=True,
            caption=f"One panel per point count n of the {kind} unit sphere (shared axes): the heat operators' "
                    "error against h beside the cotan Laplacian's (flat: it has no h). The minimum moves to "
                    "smaller h as n grows; where a heat curve dips below the cotan line, that operator at that h "
                    "beats cotan.",
            tables=("density",)))
    # convergence under refinement
    for kind in cfg.density_kinds:
        runs = [sweep[(kind, n)] for n in sizes]
        e = np.array([r.mean_edge for r in runs])
        series = [Series("cotan", e, np.array([r.cotan[0, 0] for r in runs]))]
        for a, op in enumerate(_HEAT):
            series.append(Series(f"{op}, default h", e, np.array([r.heat_rule[a, 0, 0] for r in runs])))
            series.append(Series(f"{op}, optimal h", e, np.array([_optimum(r.h_values, r.heat[a, :, 0, 0])[1] for r in runs]),
                                 linestyle="--"))
        figs.append(LineFigure(
            f"convergence_{kind}", f"Error of Δx² under refinement, {kind} spheres", "mean edge length ē (unit sphere)",
            error_label + ", vertex sum", tuple(series), logx=True, logy=True, reference_slopes=(1.0, 2.0),
            reference_labels=("O(ē)", "O(ē²)"),
            caption="Error against the mean edge length ē (finer meshes to the left) for cotan and for the heat "
                    "operators with the default h rule and with the best h of the sweep (dashed); the grey guides "
                    "have slopes 1 and 2, so a curve parallel to O(ē²) converges quadratically.",
            tables=("convergence", "density")))
    # optimal h against the mean edge length
    series = []
    for kind in cfg.density_kinds:
        for op in _HEAT:
            t = optimal.where(kind=kind, operator=op, function="x^2")
            series.append(Series(f"{op}, {kind}", t.column("mean_edge").astype(float), t.column("h_opt").astype(float)))
    if series and len(sizes) >= 2:
        e = np.array(sorted({float(v) for s in series for v in s.x}))
        series.append(Series(f"default rule {DEFAULT_H_FACTOR:g} ē^{DEFAULT_H_EXPONENT:g}", e,
                             DEFAULT_H_FACTOR * e**DEFAULT_H_EXPONENT, marker="", linestyle=":"))
        series.append(Series("ē²", e, e**2, marker="", linestyle="-."))
        figs.append(LineFigure(
            "optimal_h", "Optimal h against the mean edge length (unit spheres, f = x²)",
            "mean edge length ē (unit sphere)", "optimal heat-kernel time h* (length²)", tuple(series),
            logx=True, logy=True,
            caption="The h of the smallest error of Δx² at each density (markers) against the mean edge length, "
                    "beside the default rule and ē² (lines without markers); a slope of 2 means h* ∝ ē².",
            tables=("optimal_h", "h_fit")))
    return tuple(figs)


def _fmt(v: float) -> str:
    return f"{v:.3g}"


def _report(main: dict[str, _MeshErrors], sweep: dict[tuple[str, int], _MeshErrors], sizes: Sequence[int],
            cfg: AccuracyConfig, tables: tuple[Table, ...], figures: Sequence[object], fem_report: str = "") -> str:
    errors, density, optimal, h_fit, convergence, eigen, geodesic, curv = tables[:8]
    lines = ["# Accuracy of discrete Laplace–Beltrami operators on the sphere", ""]
    lines += [
        "Operators: `cotan` (mixed mass, Pinkall & Polthier 1993; Meyer et al. 2002), `heat` and `heat-voronoi` "
        "(Belkin, Sun & Wang 2008; barycentric and mixed Voronoi vertex areas), applied to f = x² on the unit "
        "sphere (exact Δf = 2 − 6x²) and to Y₃¹ (exact ΔY = −12Y). Error: ‖Δf − Δ_h f‖ / ‖Δf‖ in the vertex-sum "
        "norm (as the report) and area-weighted with the mixed areas. ē is the mean edge length; "
        f"h is swept over {', '.join(f'{f:g}' for f in cfg.h_factors)} × ē², and the default rule "
        f"h = {DEFAULT_H_FACTOR:g} ē^{DEFAULT_H_EXPONENT:g} ℓ^{2 - DEFAULT_H_EXPONENT:g} (ℓ = √(area/4π)) is marked "
        f"`h_rule`. Kernel cutoff {cfg.cutoff:g}√h.", ""]
    if cfg.quick:
        lines += ["*Quick configuration: small meshes; the numbers are indicative only.*", ""]
    # main comparison
    rows = []
    for kind, r in main.items():
        best = [_best(r, a) for a in range(2)]
        bestm = [_best(r, a, 0, 1) for a in range(2)]
        rows.append((kind, r.mesh.n_vertices, r.cotan[0, 0], best[0][1], r.h_values[best[0][0]] / r.mean_edge**2,
                     best[1][1], r.h_values[best[1][0]] / r.mean_edge**2, r.heat_rule[0, 0, 0], r.heat_rule[1, 0, 0],
                     r.cotan[0, 1], bestm[0][1], bestm[1][1]))
    lines += ["## The three discretizations (f = x²)", "",
              markdown_table(("sphere", "n", "cotan", "heat best", "at h/ē²", "heat-voronoi best", "at h/ē²",
                              "heat (rule)", "heat-voronoi (rule)", "cotan (area)", "heat best (area)",
                              "heat-voronoi best (area)"), rows), "",
              "Error maps (the report's figure 4): cotan and the heat operators at their best h on each sphere.", "",
              "![error maps](error_maps.png)", "",
              "Error against h on each sphere, both norms, cotan as horizontal lines; the latitude–longitude and "
              "random spheres are the report's non-uniform cases (its figure 7).", ""]
    lines += [f"![error vs h {kind}](error_vs_h_{kind}.png)" for kind in main] + [""]
    # comparison with SP-MORPH's conclusions
    lines += ["## Against the SP-MORPH report's conclusions", ""]
    lines += _conclusions(main)
    # density, optimal h, convergence
    lines += ["## Density sweep, optimal h and convergence", "",
              "Error against h per density (the report's figure 5): density_*.png; the error under refinement: "
              "convergence_*.png; the optimal h against ē: optimal_h.png.", ""]
    if convergence.n_rows:
        lines += ["Fit of the optimal h (vertex-sum error) as h* = C ē^p over the sweep "
                  f"({', '.join(map(str, sizes))} points), using the sizes whose optimum lies inside the h range:", "",
                  markdown_table(h_fit.header, h_fit.rows()) if h_fit.n_rows else "(no optimum inside the h range)", ""]
        lines += [f"The default rule of `spmorph.laplacian(..., 'heat')` is h = {DEFAULT_H_FACTOR:g} ē^{DEFAULT_H_EXPONENT:g} "
                  "on a unit sphere."]
        lines += _fixed_ratio(sweep, sizes, cfg) + [""]
        lines += ["Observed convergence rates (slope of log error against log ē):", "",
                  markdown_table(convergence.header, convergence.rows()), ""]
        for kind in cfg.density_kinds:
            lines += [f"![convergence {kind}](convergence_{kind}.png)"]
            lines += [f"![density {kind}](density_{kind}.png)"]
        lines += ["![optimal h](optimal_h.png)", ""]
        rows = [(r[0], r[1], r[3], r[4], r[5], r[6], r[7], r[8]) for r in optimal.rows() if r[4] == "x^2"]
        lines += [markdown_table(("kind", "n", "operator", "function", "h*", "h*/ē²", "error at h*", "inside h range"),
                                 rows), ""]
    # eigenvalues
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
                rows.append((kind, int(t.column("n")[0]), op, *[float(np.mean(rel[l == d])) for d in range(1, 5)]))
                if op != "cotan":
                    lim = t.column("continuous_limit_error").astype(float)
                    rows.append((kind, "", f"{op}: continuous limit at h = {float(t.column('h')[0]):.3g}",
                                 *[float(lim[l == d][0]) for d in range(1, 5)]))
        lines += [markdown_table(("sphere", "n", "operator", "l=1", "l=2", "l=3", "l=4"), rows, floats=".2e"), "",
                  "The continuous-limit rows are the eigenvalues of the heat operator on the exact sphere at the same "
                  "h (Funk–Hecke), so the difference between a heat row and its limit row is the mesh's share of the "
                  "error, the limit row the kernel's own bias.", ""]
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
                    by = dict(zip(u.column("distance").tolist(), u.column("error_vertex").astype(float), strict=True))
                    rows.append((kind, op, f, by.get("euclidean"), by.get("geodesic"), by.get("great-circle")))
        lines += [markdown_table(("sphere", "operator", "h/ē²", "euclidean", "heat-method geodesic", "great-circle"),
                                 rows), ""]
        hs = sorted(set(geodesic.column("h").astype(float).tolist()))
        bias = [(f"{h:.3g}", continuous_heat_eigenvalue(2, h) / 6 - 1,
                 continuous_heat_eigenvalue(2, h, "great-circle") / 6 - 1) for h in hs]
        lines += ["The kernel's own bias on the exact sphere (relative error of the degree-2 eigenvalue of the "
                  "continuous operator, Funk–Hecke) with chord and with arc distances:", "",
                  markdown_table(("h", "chord (euclidean)", "arc (great-circle)"), bias), ""]
    lines += ["## Curvature (Meyer et al. 2002)", "",
              "H = ½|Δx| (cotan Laplacian of the positions over the mixed area, sign from the normal), "
              "K = angle deficit over the mixed area; errors area-weighted and relative to the RMS of the exact value.",
              "", markdown_table(curv.header, curv.rows(), floats=".3g"), ""]
    if fem_report:
        lines += [fem_report]
    lines += ["## Tables", ""] + [f"- `{t.name}.csv`: {t.description}" for t in tables] + [""]
    return "\n".join(lines)


def _conclusions(main: dict[str, _MeshErrors]) -> list[str]:
    out: list[str] = []
    # 1. sensitivity to h
    spans = {k: float(r.heat[0, :, 0, 0].max() / r.heat[0, :, 0, 0].min()) for k, r in main.items()}
    out.append("1. **The report: the heat-kernel operator is sensitive to h.** Ours: over the swept range of h "
               "the heat operator's error varies by a factor of "
               + ", ".join(f"{_fmt(v)} ({k})" for k, v in spans.items())
               + "; below about ē² the kernel is narrower than the mesh spacing and the error grows fast, above "
                 "the optimum a bias of order h takes over. "
               + ("**Agrees.**" if min(spans.values()) > 3 else "**Differs** (the error is flat over the range)."))
    # 2. Voronoi weighting on non-uniform meshes
    parts, agree = [], []
    for kind in ("latlon", "random"):
        if kind in main:
            r = main[kind]
            h, hv = _best(r, 0)[1], _best(r, 1)[1]
            parts.append(f"{kind}: heat {_fmt(h)}, heat-voronoi {_fmt(hv)} at their best h")
            agree.append(hv < h)
    verdict = ("**Agrees.**" if all(agree) else "**Agrees on the latitude–longitude sphere**, not on random points."
               if agree and agree[0] else "**Differs.**")
    out.append("2. **The report: Voronoi weighting helps on non-uniform meshes.** Ours: " + "; ".join(parts) + ". "
               + verdict)
    # 3. cotan accurate on near-uniform
    parts, agree = [], []
    for kind in ("icosphere", "fibonacci"):
        if kind in main:
            r = main[kind]
            parts.append(f"{kind}: cotan {_fmt(r.cotan[0, 0])}, heat best {_fmt(_best(r, 0)[1])}, "
                         f"heat-voronoi best {_fmt(_best(r, 1)[1])}")
            agree.append(r.cotan[0, 0] < _best(r, 0)[1])
    beaten = [kind for kind in ("icosphere", "fibonacci") if kind in main and _best(main[kind], 1)[1] < main[kind].cotan[0, 0]]
    out.append("3. **The report: cotan is accurate on near-uniform meshes.** Ours: " + "; ".join(parts) + ". "
               + ("**Agrees** (cotan below heat)." if all(agree) else "**Differs.**")
               + (f" Heat-voronoi at its best h does beat cotan on the {', '.join(beaten)} sphere." if beaten else "")
               + (f" On random points cotan's vertex-sum error is {_fmt(main['random'].cotan[0, 0])} against "
                  f"{_fmt(_best(main['random'], 0)[1])} for heat at its best h: the hull's sliver and obtuse "
                  "triangles give cotan large errors all over the mesh (error_maps.png)." if "random" in main else ""))
    return out + [""]


def _fixed_ratio(sweep: dict[tuple[str, int], _MeshErrors], sizes: Sequence[int], cfg: AccuracyConfig) -> list[str]:
    """What happens to the heat error at a fixed h/ē² (a fixed neighbour count) under refinement."""
    if len(sizes) < 2:
        return []
    out = []
    for kind in cfg.density_kinds:
        lo, hi = sweep[(kind, sizes[0])], sweep[(kind, sizes[-1])]
        parts = []
        for i, f in enumerate(cfg.h_factors):
            parts.append(f"{f:g} ē²: {_fmt(lo.heat[0, i, 0, 0])} → {_fmt(hi.heat[0, i, 0, 0])}")
        out.append(f"At fixed h/ē² (a fixed number of neighbours), heat's error on {kind} spheres from "
                   f"{sizes[0]} to {sizes[-1]} points: " + "; ".join(parts) + ".")
    return out
