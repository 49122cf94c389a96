"""Point-cloud Laplacians: Burago–Ivanov–Kurylev ε-graphs and Belkin–Niyogi Gaussian kernels.

Both are graph Laplacians on the points, weighted by a vertex measure ``μ``
(the area each point stands for), in spmorph's form ``L φ = λ M φ``:

* ``burago``: edges between points closer than ``ρ``, weights
  ``w_ij = 2(n+2) / (ν_n ρ^(n+2)) μ_i μ_j``, mass ``M = diag(μ)``;
* ``belkin-niyogi``: Gaussian weights
  ``w_ij = μ_i μ_j exp(−|x_i − x_j|² / 4t) / (t (4πt)^(n/2))`` cut off at
  ``|x_i − x_j| < cutoff · √(2t)``, mass ``M = diag(μ)``.

With ``L_ij = −w_ij`` (``i ≠ j``) and ``L_ii = Σ_j w_ij``,
``Δu(x_i) = −(M⁻¹ L u)_i = (1/μ_i) Σ_j w_ij (u_j − u_i)``.  Neighbours come
from :func:`spmorph.geometry.neighbors.radius_pairs` (a KD-tree): time
``O(n log n)`` plus the pairs, memory proportional to the pairs.
"""

from __future__ import annotations

import math
from typing import Literal

import numpy as np
import scipy.sparse as sp

from .._typing import FloatArray
from ..errors import ArrayShapeError, MeshError, OptionError, SpmorphError, check_choice
from ..geometry import PointCloud, TriMesh, mixed_areas
from ..geometry.neighbors import radius_pairs
from ..geometry.point_measures import MEASURES, point_measure
from ._registry import Option, register_operator
from .base import LaplaceOperator

__all__ = [
    "burago_weights",
    "gaussian_weights",
    "pair_laplacian",
    "default_radius",
    "resolve_measure",
    "DISTANCES",
    "POINT_MEASURES",
]

Distance = Literal["euclidean", "sphere"]

#: Distances the point-cloud operators accept.
DISTANCES: tuple[str, ...] = ("euclidean", "sphere")
#: Measure names the point-cloud operators accept (besides an array of weights).
POINT_MEASURES: tuple[str, ...] = ("mesh", *MEASURES)

#: Default mean number of neighbours within ρ that :func:`default_radius` aims at, for 20,000 points.
_NEIGHBORS_AT_20K = 50.0


def _points_of(geometry: TriMesh | PointCloud) -> FloatArray:
    return np.asarray(geometry.vertices if isinstance(geometry, TriMesh) else geometry.points)


def default_radius(points: FloatArray, dimension: int = 2, *, area: float | None = None) -> float:
    """The default ``ρ`` of :func:`burago`: about 50 · (N/20000)^(1/3) neighbours per point in 2-D.

    With ``h = (A / N)^(1/n)`` the mean spacing of ``N`` points on an
    ``n``-manifold of volume ``A``, ``ρ = (k / ν_n)^(1/n) h`` with
    ``k = 50 (N / 20000)^(n/(n+4))`` expected neighbours, so that
    ``ρ ∝ N^(−4/(n(n+4)))`` (``N^(−1/3)`` for surfaces): ``ρ`` shrinks, so
    the ``O(ρ²)`` bias falls, and the mean degree grows, so the random
    fluctuation (``∝ (N ρ^(n+2))^(−1/2)``) falls too.  (The bias–variance
    optimum of kernel Laplacians, Singer 2006, shrinks ``ρ`` more slowly,
    ``N^(−1/(n+6))``, at a far higher cost in edges; measured on the unit
    sphere with the local measure, this default's worst error over
    ``l <= 3`` falls from 4.5 % at 5,000 points to 1.2 % at 40,000.)  ``A``
    defaults to an estimate from the mean nearest-neighbour distance of
    Poisson points when not given.  On the unit sphere with 20,000 points,
    ``ρ ≈ 0.1``.

    Parameters
    ----------
    points : (N, d) array of float
        The points, ``N >= 2`` (the nearest-neighbour estimate needs two).
    dimension : int, default 2
        The intrinsic dimension ``n`` of the sampled manifold.
    area : float, optional
        The manifold's volume ``A`` (area for surfaces), in the points' units
        to the power ``n``; None: estimated from the mean nearest-neighbour
        distance.

    Returns
    -------
    float
        ``ρ``, in the units of the points.

    References
    ----------
    .. [1] A. Singer, "From graph to manifold Laplacian: the convergence
       rate", Applied and Computational Harmonic Analysis 21 (2006) 128–134.

    Examples
    --------
    >>> from spmorph.geometry.spheres import sphere_points
    >>> round(default_radius(sphere_points(20000, rng=0), area=4 * np.pi), 3)
    0.1
    """
    X = np.asarray(points, dtype=np.float64)
    N = X.shape[0]
    n = int(dimension)
    log_ball = _log_unit_ball_volume(n)
    if area is None:
        from scipy.spatial import cKDTree

        d1 = cKDTree(X).query(X, k=2)[0][:, 1]
        # Poisson points of density δ in n dimensions: E[d1]^n ≈ c / δ with c = Γ(1 + 1/n)^n / ν_n (for n = 2,
        # E[d1] = 1/(2√δ)), so the spacing h = δ^(−1/n) = E[d1] c^(−1/n); in logarithms, finite for any n
        log_c = n * math.lgamma(1.0 + 1.0 / n) - log_ball
        h = float(d1.mean()) * math.exp(-log_c / n)
    else:
        h = math.exp((math.log(float(area)) - math.log(N)) / n)
    k = _NEIGHBORS_AT_20K * (N / 20000.0) ** (n / (n + 4))
    return float(math.exp((math.log(k) - log_ball) / n) * h)


def _distances(points: FloatArray, radius: float, distance: str, *, what: str,
               hint: str) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Pairs closer than ``radius`` in the chosen distance, with that distance.

    ``what`` and ``hint`` are as for :func:`~spmorph.geometry.neighbors.radius_pairs`.
    """
    check_choice("distance", distance, DISTANCES)
    if distance == "euclidean":
        return radius_pairs(points, radius, what=what, hint=hint)
    R = float(np.linalg.norm(points, axis=1).mean())
    if not R > 0:
        raise OptionError("distance='sphere' needs points on a sphere about the origin")
    if radius >= math.pi * R:
        chord = 2 * R * (1 + 1e-12)
    else:
        chord = 2 * R * math.sin(radius / (2 * R))
    i, j, d = radius_pairs(points, chord * (1 + 1e-12), what=what, hint=hint)
    geo = 2 * R * np.arcsin(np.clip(d / (2 * R), 0.0, 1.0))
    keep = geo < radius
    return i[keep], j[keep], geo[keep]


def pair_laplacian(i: np.ndarray, j: np.ndarray, w: np.ndarray, n: int) -> sp.csr_array:
    """The symmetric graph Laplacian with ``L_ij = L_ji = −w`` on each pair and zero row sums.

    Parameters
    ----------
    i, j : (p,) array of int
        The two points of each pair, in ``0..n-1``; each unordered pair once,
        ``i != j``.
    w : (p,) array of float
        The weight of each pair.
    n : int
        The number of points.

    Returns
    -------
    (n, n) scipy.sparse.csr_array
        ``L`` with ``−w`` off the diagonal at ``(i, j)`` and ``(j, i)`` and the
        weighted degrees on it.
    """
    deg = np.bincount(i, weights=w, minlength=n) + np.bincount(j, weights=w, minlength=n)
    rows = np.concatenate([i, j, np.arange(n)])
    cols = np.concatenate([j, i, np.arange(n)])
    data = np.concatenate([-w, -w, deg])
    coo = sp.coo_array((data, (rows, cols)), shape=(n, n))
    # COO -> CSR sorts and sums the entries as one list; row by row, on the CSR, is 2.4x faster
    coo.has_canonical_format = True
    L = coo.tocsr()
    L.sort_indices()
    L.sum_duplicates()  # only where pairs repeat: a check otherwise
    return L


def resolve_measure(
    geometry: TriMesh | PointCloud, measure: object, area: float | None, dimension: int = 2
) -> tuple[FloatArray, str]:
    """The weights ``μ`` for a measure option, and a name for it.

    ``None`` picks the default: the mesh's mixed Voronoi areas on a
    :class:`TriMesh` (``"mesh"``); on a point cloud ``"local"`` (tangent-plane
    Voronoi cells, :func:`~spmorph.geometry.local_voronoi_areas`) when the
    intrinsic dimension is 2, ``"uniform"`` (which needs ``area``) otherwise.

    Parameters
    ----------
    geometry : TriMesh or PointCloud
        The points (a mesh's vertices) the measure is for.
    measure : str or (n,) array of float or None
        A name in :data:`POINT_MEASURES`, one positive weight per point, or
        None for the default.
    area : float, optional
        The total area, for ``"uniform"`` (which spreads it evenly).
    dimension : int, default 2
        The intrinsic dimension, which picks the default on a point cloud.

    Returns
    -------
    mu : (n,) ndarray of float64
        The weight of each point, finite and positive.
    name : str
        The measure's name, or ``"given"`` for an array.

    Raises
    ------
    OptionError
        An unknown name, ``"mesh"`` on a point cloud, or a weight that is not
        finite and positive.
    ArrayShapeError
        When an array of weights does not have one entry per point.
    MeshError
        When the named measure cannot be computed on these points.
    """
    X = _points_of(geometry)
    n = X.shape[0]
    if measure is None:
        if isinstance(geometry, TriMesh):
            measure = "mesh"
        else:
            measure = "local" if dimension == 2 else "uniform"
    if isinstance(measure, str):
        check_choice("measure", measure, POINT_MEASURES)
        if measure == "mesh":
            if not isinstance(geometry, TriMesh):
                raise OptionError("measure 'mesh' needs a TriMesh; a point cloud has no triangles")
            mu = mixed_areas(geometry)
        else:
            mu = _point_measure(X, measure, area)
        name = measure
    else:
        mu = np.asarray(measure, dtype=np.float64)
        if mu.shape != (n,):
            raise ArrayShapeError(f"measure must be a name in {POINT_MEASURES} or an ({n},) array; got shape "
                                  f"{mu.shape}")
        name = "given"
    bad = np.flatnonzero(~(np.isfinite(mu) & (mu > 0)))
    if bad.size:
        from ..errors import describe_indices

        raise OptionError(f"measure: points {describe_indices(bad)} have a weight that is not finite and > 0")
    return mu, name


def _log_unit_ball_volume(n: int) -> float:
    """``log ν_n`` (``ν_n = π^(n/2) / Γ(n/2 + 1)``), finite also where ``ν_n`` itself over- or underflows."""
    return 0.5 * n * math.log(math.pi) - math.lgamma(0.5 * n + 1.0)


def _point_measure(X: FloatArray, measure: str, area: float | None) -> FloatArray:
    """:func:`~spmorph.geometry.point_measures.point_measure`, the libraries' errors as one-line MeshError.

    Qhull's and robust-laplacian's own errors on too few or degenerate points become one-line
    :class:`~spmorph.errors.MeshError`.
    """
    try:
        return point_measure(X, measure, area=area)  # type: ignore[arg-type]
    except SpmorphError:
        raise
    except (RuntimeError, ValueError) as exc:  # QhullError is a RuntimeError
        detail = (str(exc).strip().splitlines() or [type(exc).__name__])[0]
        raise MeshError(f"measure {measure!r} cannot be computed on these {X.shape[0]} points ({detail}); "
                        "too few or degenerate points: pass another measure, or weights") from None


def _dimension(geometry: TriMesh | PointCloud, dimension: int) -> int:
    """The intrinsic dimension, at most the ambient one (3 for a mesh, ``PointCloud.dimension`` otherwise)."""
    ambient = geometry.dimension if isinstance(geometry, PointCloud) else 3
    if not 1 <= dimension <= ambient:
        raise OptionError(f"dimension (the intrinsic dimension n of the sampled manifold) must be an integer "
                          f"in [1, {ambient}] for points in R^{ambient}; got {dimension!r}")
    return int(dimension)


def _pair_scale(mu: np.ndarray, log_constant: float, what: str, option: str) -> tuple[float, np.ndarray]:
    """``(K, μ/μ̄)`` with ``K = exp(log_constant) μ̄²``, so that ``c μ_i μ_j = K (μ_i/μ̄)(μ_j/μ̄)``.

    Factoring out the mean weight ``μ̄`` (and taking the constant ``c`` as a
    logarithm) keeps the product in floating-point range at any scale of
    the points and any dimension; a ``K`` outside that range is refused.
    """
    mean = float(np.mean(mu))
    log_k = log_constant + 2.0 * math.log(mean)
    if not -700.0 < log_k < 700.0:
        raise OptionError(f"the weights of {what} are outside floating-point range (about "
                          f"1e{log_k / math.log(10):.0f}) at this scale and dimension; choose {option} near "
                          "its default (leave it out)")
    return math.exp(log_k), mu / mean


def burago_weights(d: np.ndarray, mu_i: np.ndarray, mu_j: np.ndarray, rho: float,
                   dimension: int) -> np.ndarray:
    """``w = 2(n+2) / (ν_n ρ^(n+2)) μ_i μ_j`` for pairs closer than ``ρ`` (``d`` unused but for its shape).

    Parameters
    ----------
    d : (p,) array of float
        The pairs' distances (all below ``rho``); only their shape is used.
    mu_i, mu_j : (p,) array of float
        The measures of the two points of each pair.
    rho : float
        The neighbourhood radius ``ρ > 0``, in the points' units.
    dimension : int
        The intrinsic dimension ``n``.

    Returns
    -------
    (p,) ndarray of float64
        The weight of each pair.

    References
    ----------
    D. Burago, S. Ivanov and Y. Kurylev, "A graph discretization of the
    Laplace–Beltrami operator", Journal of Spectral Theory 4(4), 2014.

    Examples
    --------
    >>> w = burago_weights(np.array([0.05]), np.array([1.0]), np.array([1.0]), 0.1, 2)
    >>> round(float(w[0] * np.pi * 0.1**4), 12)
    8.0
    """
    return math.exp(_burago_log_constant(rho, dimension)) * mu_i * mu_j * np.ones_like(d)


def _burago_log_constant(rho: float, dimension: int) -> float:
    """``log(2(n+2) / (ν_n ρ^(n+2)))``, the constant of :func:`burago_weights`."""
    return (math.log(2.0 * (dimension + 2)) - _log_unit_ball_volume(dimension)
            - (dimension + 2) * math.log(rho))


def gaussian_weights(d: np.ndarray, mu_i: np.ndarray, mu_j: np.ndarray, t: float,
                     dimension: int) -> np.ndarray:
    """``w = μ_i μ_j exp(−d² / 4t) / (t (4πt)^(n/2))`` (Belkin & Niyogi's heat-kernel weights).

    Parameters
    ----------
    d : (p,) array of float
        The pairs' distances, in the points' units.
    mu_i, mu_j : (p,) array of float
        The measures of the two points of each pair.
    t : float
        The heat-kernel time ``t > 0`` (a squared length).
    dimension : int
        The intrinsic dimension ``n``.

    Returns
    -------
    (p,) ndarray of float64
        The weight of each pair.

    References
    ----------
    M. Belkin and P. Niyogi, "Convergence of Laplacian eigenmaps", NIPS 2006
    (2007); "Towards a theoretical foundation for Laplacian-based manifold
    methods", Journal of Computer and System Sciences 74(8), 2008.
    """
    return mu_i * mu_j * np.exp(-(d * d) / (4.0 * t)) / (t * (4.0 * math.pi * t) ** (dimension / 2))


def _refuse_no_pairs(i: np.ndarray, X: np.ndarray, what: str, option: str, value: float) -> None:
    if i.size:
        return
    from scipy.spatial import cKDTree

    gap = float(np.min(cKDTree(X).query(X, k=2)[0][:, 1])) if X.shape[0] > 1 else float("nan")
    also = " or cutoff" if option == "t" else ""
    raise OptionError(f"{what} with {option}={value:.3g} couples no two points (the closest two are "
                      f"{gap:.3g} apart), so the operator would be zero; pass a larger {option}{also} "
                      "(or leave it out for the default)")


_MEASURE = Option.weights(
    "measure", POINT_MEASURES, "the area each point stands for (a name, or one weight per point)",
    default_doc="mesh on a TriMesh; local for dimension 2, else uniform")
_DIMENSION = Option.integer("dimension", 2,
                            "intrinsic dimension n of the sampled manifold (at most the ambient one)",
                            minimum=1, examples=(1, 3))
_DISTANCE = Option.choice("distance", DISTANCES, "euclidean",
                          "sphere: the geodesic distance 2R arcsin(d/2R) on a sphere about the origin")


@register_operator(
    "burago",
    summary="ε-graph Laplacian of points: edges closer than rho, weights 2(n+2)/(ν_n ρ^(n+2)) μ_i μ_j, "
            "mass μ",
    reference="Burago, Ivanov & Kurylev 2014, A graph discretization of the Laplace–Beltrami operator",
    options=(
        Option.number("rho", None, "neighbourhood radius", minimum=0.0, strict=True, examples=(0.4, 0.8),
                      default_doc="default_radius: about 50 (N/20000)^(1/3) neighbours per point "
                                  "(0.1 for 20,000 points on the unit sphere)"),
        _DIMENSION,
        _MEASURE,
        Option.number("area", None, "total area, for measure='uniform' and the default rho", minimum=0.0,
                      strict=True, examples=(4 * math.pi,), default_doc="the sum of the measure"),
        _DISTANCE,
    ),
    geometry=(TriMesh, PointCloud),
)
def _burago(geometry: TriMesh | PointCloud, *, rho: float | None, dimension: int, measure: object,
            area: float | None, distance: Distance) -> LaplaceOperator:
    """The Burago–Ivanov–Kurylev graph Laplacian (see the module docstring).

    On a :class:`TriMesh` only the vertices are used (the faces give the
    default measure, the mixed Voronoi areas).  ``distance="sphere"`` uses the
    geodesic distance ``2R arcsin(d / 2R)`` of a sphere about the origin of
    radius ``R`` = the mean norm of the points (the only surface whose
    geodesics spmorph knows in closed form); Euclidean and geodesic distances
    differ by ``O(d³)``, which moves eigenvalues by ``O(ρ²)``.
    """
    n = _dimension(geometry, dimension)
    X = _points_of(geometry)
    mu, mname = resolve_measure(geometry, measure, area, n)
    r = default_radius(X, n, area=area if area is not None else float(mu.sum())) if rho is None else rho
    what = f"burago with rho={r:.3g}"
    i, j, d = _distances(X, r, distance, what=f"the neighbour pairs of {what}", hint="pass a smaller rho")
    _refuse_no_pairs(i, X, "burago", "rho", r)
    K, nu = _pair_scale(mu, _burago_log_constant(r, n), what, "rho")
    L = pair_laplacian(i, j, K * nu[i] * nu[j], X.shape[0])
    params = {"rho": r, "dimension": n, "measure": mname, "distance": distance, "pairs": int(i.size)}
    return LaplaceOperator(L, sp.diags_array(mu).tocsr(), "burago", params)


@register_operator(
    "belkin-niyogi",
    summary="Gaussian-kernel point-cloud Laplacian, weights μ_i μ_j exp(-d²/4t)/(t (4πt)^(n/2)), mass μ",
    reference="Belkin & Niyogi 2007 (NIPS 2006), Convergence of Laplacian eigenmaps; "
              "Belkin & Niyogi 2008, JCSS 74",
    options=(
        Option.number("t", None, "heat-kernel time t, bandwidth sqrt(2t)", minimum=0.0, strict=True,
                      examples=(0.005, 0.02),
                      default_doc="(default_radius/3)^2, so neighbours within 1.89 default_radius"),
        Option.number("cutoff", 4.0, "neighbours within cutoff*sqrt(2t)", minimum=0.0, strict=True,
                      examples=(2.0, 6.0)),
        _DIMENSION,
        _MEASURE,
        Option.number("area", None, "total area, for measure='uniform' and the default t", minimum=0.0,
                      strict=True, examples=(4 * math.pi,), default_doc="the sum of the measure"),
        _DISTANCE,
    ),
    geometry=(TriMesh, PointCloud),
)
def _belkin_niyogi(geometry: TriMesh | PointCloud, *, t: float | None, cutoff: float, dimension: int,
                   measure: object, area: float | None, distance: Distance) -> LaplaceOperator:
    """The Belkin–Niyogi point-cloud Laplacian (see the module docstring).

    The truncation at ``cutoff · √(2t)`` drops a fraction of the kernel's
    second moment ``(1 + c²/2) exp(−c²/2)`` in two dimensions (3·10⁻³ at the
    default ``c = 4``; 6 % at 3).
    """
    n = _dimension(geometry, dimension)
    X = _points_of(geometry)
    mu, mname = resolve_measure(geometry, measure, area, n)
    if t is None:
        t = (default_radius(X, n, area=area if area is not None else float(mu.sum())) / 3.0) ** 2
    what = f"belkin-niyogi with t={t:.3g}, cutoff={cutoff:g}"
    i, j, d = _distances(X, cutoff * math.sqrt(2 * t), distance, what=f"the neighbour pairs of {what}",
                         hint="pass a smaller t or cutoff")
    _refuse_no_pairs(i, X, "belkin-niyogi", "t", t)
    K, nu = _pair_scale(mu, -math.log(t) - 0.5 * n * math.log(4.0 * math.pi * t), what, "t")
    z = d / (2.0 * math.sqrt(t))
    L = pair_laplacian(i, j, K * nu[i] * nu[j] * np.exp(-(z * z)), X.shape[0])
    params = {"t": t, "cutoff": cutoff, "dimension": n, "measure": mname, "distance": distance,
              "pairs": int(i.size)}
    return LaplaceOperator(L, sp.diags_array(mu).tocsr(), "belkin-niyogi", params)
