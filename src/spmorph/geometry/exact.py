"""Exact reference values of the analytic surfaces of :mod:`spmorph.geometry.shapes`.

Fields and values, for tests and accuracy studies:
:func:`real_spherical_harmonic`, :func:`sphere_laplacian_of_x_squared`,
:func:`sphere_spectrum`, :func:`sphere_distinct_eigenvalues`,
:func:`square_neumann_spectrum`, :func:`square_dirichlet_spectrum`,
:func:`ellipsoid_area`, :func:`sphere_curvature`,
:func:`ellipsoid_curvature` and :func:`torus_curvature`.

Closest-point maps onto the surfaces (for curved finite elements):
:func:`sphere_projection`, :func:`torus_projection` and
:func:`ellipsoid_projection`.

:mod:`spmorph.shapes <spmorph.geometry.shapes>` re-exports every name here, so
``shapes.sphere_spectrum`` and ``shapes.icosphere`` sit side by side.

Conventions
-----------
* The Laplace–Beltrami operator is ``Δ = div grad`` (negative
  semi-definite), matching spmorph's ``Δf = −M⁻¹ L f``; spectra are those of
  ``−Δ`` (non-negative, ascending, repeated by multiplicity).
* Mean curvature is ``H = (κ₁ + κ₂) / 2`` with the principal curvatures
  taken positive where the surface bends away from its outward normal, so
  ``H = 1/R`` on a sphere of radius R; Gaussian curvature is ``K = κ₁ κ₂``.
* Spherical coordinates: polar angle ``θ`` from +z, azimuth ``φ`` from +x
  towards +y.
"""

# ruff: noqa: E741 - l is the standard name of a spherical-harmonic degree

from __future__ import annotations

import math
from collections.abc import Callable
from typing import NamedTuple

import numpy as np

from .._typing import FloatArray, IntArray
from ..errors import OptionError, check_integer, check_positive, describe_indices
from .arrays import as_points, unit_directions

__all__ = [
    "check_degree_order",
    "real_spherical_harmonic",
    "sphere_laplacian_of_x_squared",
    "DistinctEigenvalues",
    "sphere_spectrum",
    "sphere_distinct_eigenvalues",
    "square_neumann_spectrum",
    "square_dirichlet_spectrum",
    "ellipsoid_area",
    "sphere_curvature",
    "ellipsoid_curvature",
    "torus_curvature",
    "sphere_projection",
    "torus_projection",
    "ellipsoid_projection",
]


# -- spherical harmonics --------------------------------------------------------


def _normalized_legendre(l: int, m: int, x: np.ndarray, s: np.ndarray) -> np.ndarray:
    """``N_lm P_l^m(x)`` for ``0 <= m <= l``, ``s = √(1 − x²)``, without the Condon–Shortley phase.

    ``N_lm = √((2l+1)/(4π) · (l−m)!/(l+m)!)``.  Computed by the standard
    stable three-term recurrences for the normalized functions (no
    factorials, so no overflow for large l).
    """
    p = np.full_like(x, 1.0 / math.sqrt(4.0 * math.pi))
    for k in range(1, m + 1):
        p = p * (s * math.sqrt((2 * k + 1) / (2 * k)))
    if l == m:
        return p
    p_prev, p = p, math.sqrt(2 * m + 3) * x * p
    for k in range(m + 2, l + 1):
        a = math.sqrt((4 * k * k - 1) / (k * k - m * m))
        b = math.sqrt(((k - 1) ** 2 - m * m) / (4 * (k - 1) ** 2 - 1))
        p_prev, p = p, a * (x * p - b * p_prev)
    return p


def _real_sh_unit(l: int, m: int, U: np.ndarray) -> np.ndarray:
    """Real ``Y_lm`` at unit vectors ``U`` (no checks)."""
    x, y, z = U[:, 0], U[:, 1], U[:, 2]
    s = np.hypot(x, y)
    P = _normalized_legendre(l, abs(m), np.clip(z, -1.0, 1.0), s)
    if m == 0:
        return P
    phi = np.arctan2(y, x)
    trig = np.cos(m * phi) if m > 0 else np.sin(-m * phi)
    return math.sqrt(2.0) * P * trig


def check_degree_order(l: object, m: object) -> tuple[int, int]:
    """Return a spherical harmonic's degree and order as ints if ``l >= 0`` and ``|m| <= l``.

    Parameters
    ----------
    l, m : int
        The degree and the order.

    Returns
    -------
    tuple of (int, int)
        ``(l, m)``.

    Raises
    ------
    OptionError
        Either is not an integer, ``l < 0`` or ``|m| > l``.

    Examples
    --------
    >>> check_degree_order(2, -1)
    (2, -1)
    """
    li = check_integer("degree l", l, minimum=0)
    mi = check_integer("order m", m)
    if abs(mi) > li:
        raise OptionError(f"order m must satisfy |m| <= l; got l={li}, m={mi}")
    return li, mi


def real_spherical_harmonic(l: int, m: int, points: object) -> FloatArray:
    """The real spherical harmonic ``Y_lm`` at the directions of ``points``.

    Parameters
    ----------
    l : int
        Degree, >= 0.
    m : int
        Order, ``−l <= m <= l``.
    points : (k, 3) array_like of float
        Points; only their directions ``p/|p|`` matter (the origin is an error).

    Returns
    -------
    (k,) ndarray of float64
        ``Y_lm(θ, φ)`` at each direction.

    Raises
    ------
    OptionError
        If ``l < 0``, ``|m| > l``, or a point is the origin.
    ArrayShapeError
        If ``points`` is not ``(k, 3)``.
    NonFiniteVertexError
        If a point has a NaN or infinite coordinate.

    Notes
    -----
    With ``N_lm = √((2l+1)/(4π) · (l−|m|)!/(l+|m|)!)`` and ``P_l^m`` the
    associated Legendre function **without** the Condon–Shortley phase
    ``(−1)^m``,

    * ``Y_l0 = N_l0 P_l(cos θ)``,
    * ``Y_lm = √2 N_lm P_l^m(cos θ) cos(m φ)`` for ``m > 0``,
    * ``Y_lm = √2 N_l|m| P_l^|m|(cos θ) sin(|m| φ)`` for ``m < 0``.

    So ``Y_1,1 = √(3/4π) x``, ``Y_1,−1 = √(3/4π) y``, ``Y_1,0 = √(3/4π) z``
    (all positive coefficients).  They are orthonormal in ``L²`` of the
    unit sphere (``∫ Y_lm Y_l'm' dA = δ_ll' δ_mm'``) and eigenfunctions of
    the Laplace–Beltrami operator: ``Δ Y_lm = −l(l+1) Y_lm``.  In terms of
    scipy's complex harmonics (which include the Condon–Shortley phase),
    ``Y_lm = √2 (−1)^m Re Y_l^m`` for ``m > 0`` and
    ``√2 (−1)^m Im Y_l^|m|`` for ``m < 0``.  Evaluated by stable recurrences
    for the normalized Legendre functions, so no scipy.special routine (and
    none of its deprecations) is involved.

    References
    ----------
    .. [1] Wikipedia, "Spherical harmonics", section "Real form".
    .. [2] S. A. Holmes and W. E. Featherstone, "A unified approach to the
       Clenshaw summation and the recursive computation of very high degree
       and order normalised associated Legendre functions", Journal of
       Geodesy 76 (2002) 279–299.

    Examples
    --------
    >>> pts = np.array([[1.0, 0.0, 0.0], [0.0, 0.0, 2.0]])
    >>> np.round(real_spherical_harmonic(1, 1, pts) / np.sqrt(3 / (4 * np.pi)), 12).tolist()
    [1.0, 0.0]
    """
    l, m = check_degree_order(l, m)
    return _real_sh_unit(l, m, unit_directions(points))


def sphere_laplacian_of_x_squared(points: object) -> FloatArray:
    """The exact Laplace–Beltrami operator of ``x²`` on the unit sphere: ``2 − 6x²``.

    Parameters
    ----------
    points : (k, 3) array_like of float
        Points; ``x`` is the first coordinate of the direction ``p/|p|``.

    Returns
    -------
    (k,) ndarray of float64
        ``Δ(x²) = 2 − 6x²`` at each direction.

    Notes
    -----
    ``Δ = div grad`` (negative semi-definite), the sign of spmorph's
    ``Δf = −M⁻¹ L f``, so ``op.apply(mesh.vertices[:, 0] ** 2)`` on a unit
    sphere mesh approximates this.  Derivation: ``x² = 1/3 + (x² − 1/3)``
    where ``x² − 1/3`` is a degree-2 harmonic, an eigenfunction with
    eigenvalue ``−6``; hence ``Δ(x²) = −6 (x² − 1/3) = 2 − 6x²``.

    Examples
    --------
    >>> sphere_laplacian_of_x_squared([[1.0, 0.0, 0.0], [0.0, 3.0, 0.0]]).tolist()
    [-4.0, 2.0]
    """
    U = unit_directions(points)
    return 2.0 - 6.0 * U[:, 0] ** 2


# -- spectra -----------------------------------------------------------------


class DistinctEigenvalues(NamedTuple):
    """Distinct eigenvalues (ascending) and their multiplicities."""

    eigenvalues: FloatArray
    """(d,) float64 distinct eigenvalues, ascending."""
    multiplicities: IntArray
    """(d,) int64 multiplicity of each."""


def sphere_spectrum(k: int, *, radius: float = 1.0) -> FloatArray:
    """The first ``k`` eigenvalues of ``−Δ`` on a sphere, with multiplicity.

    Parameters
    ----------
    k : int
        How many, >= 0.
    radius : float, default 1.0
        Sphere radius, > 0.

    Returns
    -------
    (k,) ndarray of float64
        ``l(l+1)/radius²`` repeated ``2l + 1`` times, ascending:
        ``0, 2, 2, 2, 6, 6, 6, 6, 6, 12, …`` on the unit sphere.

    See Also
    --------
    sphere_distinct_eigenvalues : the same values once each, with multiplicities.

    Examples
    --------
    >>> sphere_spectrum(10).tolist()
    [0.0, 2.0, 2.0, 2.0, 6.0, 6.0, 6.0, 6.0, 6.0, 12.0]
    """
    k = check_integer("k", k, minimum=0)
    radius = check_positive("radius", radius)
    i = np.arange(k, dtype=np.int64)
    l = np.floor(np.sqrt(i)).astype(np.int64)
    l += (l + 1) ** 2 <= i  # guard against rounding in sqrt
    l -= l * l > i
    return (l * (l + 1)).astype(np.float64) / radius**2


def sphere_distinct_eigenvalues(lmax: int, *, radius: float = 1.0) -> DistinctEigenvalues:
    """The distinct eigenvalues of ``−Δ`` on a sphere for degrees ``0..lmax``, with multiplicities.

    Parameters
    ----------
    lmax : int
        Highest degree, >= 0.
    radius : float, default 1.0
        Sphere radius, > 0.

    Returns
    -------
    DistinctEigenvalues
        ``eigenvalues`` ``(lmax + 1,)`` float64, ``l(l+1)/radius²``;
        ``multiplicities`` ``(lmax + 1,)`` int64, ``2l + 1`` (the dimension
        of the degree-l spherical harmonics).

    Examples
    --------
    >>> values, mult = sphere_distinct_eigenvalues(3)
    >>> values.tolist(), mult.tolist()
    ([0.0, 2.0, 6.0, 12.0], [1, 3, 5, 7])
    """
    lmax = check_integer("lmax", lmax, minimum=0)
    radius = check_positive("radius", radius)
    l = np.arange(lmax + 1, dtype=np.int64)
    return DistinctEigenvalues((l * (l + 1)).astype(np.float64) / radius**2, 2 * l + 1)


def _square_spectrum(k: int, side: float, start: int) -> FloatArray:
    k = check_integer("k", k, minimum=0)
    side = check_positive("side", side)
    if k == 0:
        return np.zeros(0)
    # Every (m, n) with m² + n² <= N² lies in the grid 0..N; the pairs with
    # m, n <= N/√2 (at least k of them) all do, and pairs outside the grid
    # have m² + n² > N², so the k smallest grid values are the k smallest.
    N = 2 * math.isqrt(k) + 4
    q = np.arange(start, N + 1, dtype=np.int64) ** 2
    s = np.sort((q[:, None] + q[None, :]).ravel())[:k]
    return (np.pi / side) ** 2 * s.astype(np.float64)


def square_neumann_spectrum(k: int, *, side: float = 1.0) -> FloatArray:
    """The first ``k`` eigenvalues of ``−Δ`` on a square with Neumann boundary conditions.

    Parameters
    ----------
    k : int
        How many, >= 0.
    side : float, default 1.0
        Side length, > 0.

    Returns
    -------
    (k,) ndarray of float64
        ``π² (m² + n²) / side²`` over ``m, n >= 0``, ascending, repeated by
        multiplicity (``(m, n)`` and ``(n, m)`` count separately):
        ``0, π², π², 2π², 4π², 4π², 5π², …`` on the unit square.

    Notes
    -----
    Eigenfunctions ``cos(mπx/s) cos(nπy/s)``.  Beyond the ``(m, n) ↔ (n, m)``
    symmetry there are accidental degeneracies (``0² + 5² = 3² + 4²``).

    Examples
    --------
    >>> np.round(square_neumann_spectrum(7) / np.pi**2, 12).tolist()
    [0.0, 1.0, 1.0, 2.0, 4.0, 4.0, 5.0]
    """
    return _square_spectrum(k, side, 0)


def square_dirichlet_spectrum(k: int, *, side: float = 1.0) -> FloatArray:
    """The first ``k`` eigenvalues of ``−Δ`` on a square with Dirichlet boundary conditions.

    Parameters
    ----------
    k : int
        How many, >= 0.
    side : float, default 1.0
        Side length, > 0.

    Returns
    -------
    (k,) ndarray of float64
        ``π² (m² + n²) / side²`` over ``m, n >= 1``, ascending, repeated by
        multiplicity: ``2π², 5π², 5π², 8π², 10π², 10π², …`` on the unit square.

    Notes
    -----
    Eigenfunctions ``sin(mπx/s) sin(nπy/s)``.

    Examples
    --------
    >>> np.round(square_dirichlet_spectrum(6) / np.pi**2, 12).tolist()
    [2.0, 5.0, 5.0, 8.0, 10.0, 10.0]
    """
    return _square_spectrum(k, side, 1)


# -- areas and curvatures ---------------------------------------------------------


def ellipsoid_area(a: float, b: float, c: float) -> float:
    """The exact surface area of the ellipsoid with semi-axes ``a, b, c``.

    Parameters
    ----------
    a, b, c : float
        Semi-axes, each > 0 (any order).

    Returns
    -------
    float
        The area.

    Notes
    -----
    Legendre's formula: with the semi-axes sorted ``a >= b >= c`` (not all
    equal), ``cos φ = c/a`` and ``k² = a²(b² − c²) / (b²(a² − c²))``,

    ``S = 2πc² + 2πab / sin φ · (E(φ, k) sin² φ + F(φ, k) cos² φ)``,

    with ``F`` and ``E`` the incomplete elliptic integrals of the first and
    second kind (:func:`scipy.special.ellipkinc`,
    :func:`scipy.special.ellipeinc`, parameter ``k²``).  A sphere gives
    ``4πa²``.

    References
    ----------
    .. [1] NIST Digital Library of Mathematical Functions, §19.33.2.
    .. [2] Wikipedia, "Ellipsoid", section "Surface area".

    Examples
    --------
    >>> round(ellipsoid_area(1.0, 1.0, 1.0) / np.pi, 12)
    4.0
    >>> round(ellipsoid_area(3.0, 2.0, 1.0), 6)
    48.882146
    """
    from scipy.special import ellipeinc, ellipkinc

    a, b, c = sorted((check_positive("a", a), check_positive("b", b), check_positive("c", c)), reverse=True)
    if a == c:
        return 4.0 * math.pi * a * a
    phi = math.acos(c / a)
    sin_phi = math.sqrt(1.0 - (c / a) ** 2)
    m = (a * a * (b * b - c * c)) / (b * b * (a * a - c * c))
    m = min(max(m, 0.0), 1.0)
    inner = float(ellipeinc(phi, m)) * sin_phi**2 + float(ellipkinc(phi, m)) * (1.0 - sin_phi**2)
    return 2.0 * math.pi * c * c + 2.0 * math.pi * a * b / sin_phi * inner


def sphere_curvature(radius: float = 1.0) -> tuple[float, float]:
    """Mean and Gaussian curvature of a sphere.

    Parameters
    ----------
    radius : float, default 1.0
        Radius, > 0.

    Returns
    -------
    H, K : float
        ``H = 1/radius`` (positive with the outward normal; ``H = (κ₁ + κ₂)/2``)
        and ``K = 1/radius²``.

    Examples
    --------
    >>> sphere_curvature(2.0)
    (0.5, 0.25)
    """
    radius = check_positive("radius", radius)
    return 1.0 / radius, 1.0 / radius**2


def ellipsoid_curvature(a: float, b: float, c: float, points: object) -> tuple[FloatArray, FloatArray]:
    """Mean and Gaussian curvature of the ellipsoid ``x²/a² + y²/b² + z²/c² = 1``.

    Parameters
    ----------
    a, b, c : float
        Semi-axes along x, y, z, each > 0.
    points : (k, 3) array_like of float
        Points; each is first moved along the ray from the centre onto the
        ellipsoid (mesh vertices, face centroids, …); the origin is an error.

    Returns
    -------
    H, K : (k,) ndarray of float64
        Mean curvature ``(κ₁ + κ₂)/2`` (positive everywhere, the outward
        normal convention) and Gaussian curvature ``κ₁ κ₂`` at each point.

    Notes
    -----
    With ``q = x²/a⁴ + y²/b⁴ + z²/c⁴`` (``|∇F|²/4`` for the implicit
    function ``F = x²/a² + y²/b² + z²/c² − 1``),

    * ``K = 1 / (a² b² c² q²)``,
    * ``H = (a² + b² + c² − x² − y² − z²) / (2 a² b² c² q^{3/2})``,

    the implicit-surface curvature formulas of Goldman (2005) evaluated for
    ``F``; on a sphere of radius R they give ``1/R`` and ``1/R²``.
    ``∫ K dA = 4π`` (Gauss–Bonnet).

    References
    ----------
    .. [1] R. Goldman, "Curvature formulas for implicit curves and
       surfaces", Computer Aided Geometric Design 22 (2005) 632–658.
    .. [2] E. W. Weisstein, "Ellipsoid", MathWorld.

    Examples
    --------
    >>> H, K = ellipsoid_curvature(2.0, 1.0, 1.0, [[2.0, 0.0, 0.0], [0.0, 0.0, 1.0]])
    >>> H.tolist(), K.tolist()
    ([2.0, 0.625], [4.0, 0.25])
    """
    axes = np.array([check_positive("a", a), check_positive("b", b), check_positive("c", c)])
    P = as_points(points)
    s = np.sqrt(((P / axes) ** 2).sum(axis=1))
    bad = np.flatnonzero(s == 0.0)
    if bad.size:
        raise OptionError(f"points: {describe_indices(bad)} rows are the centre, which has no ray")
    P = P / s[:, None]
    q = ((P / axes**2) ** 2).sum(axis=1)
    abc2 = float(np.prod(axes**2))
    K = 1.0 / (abc2 * q * q)
    H = (float(np.sum(axes**2)) - (P * P).sum(axis=1)) / (2.0 * abc2 * q**1.5)
    return H, K


def torus_curvature(R: float, r: float, points: object) -> tuple[FloatArray, FloatArray]:
    """Mean and Gaussian curvature of the ring torus of :func:`~spmorph.geometry.shapes.torus`.

    Parameters
    ----------
    R : float
        Distance from the z axis to the tube centre, > r.
    r : float
        Tube radius, > 0.
    points : (k, 3) array_like of float
        Points; only their tube angle ``v`` matters, taken from the nearest
        point of the core circle (a point on the core circle is an error).

    Returns
    -------
    H, K : (k,) ndarray of float64
        ``H = (R + 2r cos v) / (2r (R + r cos v))`` and
        ``K = cos v / (r (R + r cos v))``, with the outward normal.

    Notes
    -----
    The principal curvatures are ``1/r`` around the tube and
    ``cos v / (R + r cos v)`` around the z axis, with ``cos v = (ρ − R)/d``,
    ``ρ = √(x² + y²)`` and ``d`` the distance to the core circle.  ``K``
    is positive on the outer half (``cos v > 0``), negative on the inner
    half; ``∫ K dA = 0`` and ``∫ H dA = 2π² R``.

    References
    ----------
    .. [1] M. P. do Carmo, "Differential Geometry of Curves and Surfaces",
       Prentice-Hall (1976), §3-3.

    Examples
    --------
    >>> H, K = torus_curvature(2.0, 1.0, [[3.0, 0.0, 0.0], [1.0, 0.0, 0.0]])
    >>> np.round(H, 12).tolist(), np.round(K, 12).tolist()
    ([0.666666666667, 0.0], [0.333333333333, -1.0])
    """
    R = check_positive("R", R)
    r = check_positive("r", r)
    if not R > r:
        raise OptionError(f"a ring torus needs R > r; got R={R}, r={r}")
    P = as_points(points)
    w = np.hypot(P[:, 0], P[:, 1]) - R
    d = np.hypot(w, P[:, 2])
    bad = np.flatnonzero(d == 0.0)
    if bad.size:
        raise OptionError(
            f"points: {describe_indices(bad)} rows lie on the core circle, where v is undefined"
        )
    cos_v = w / d
    denom = R + r * cos_v
    return (R + 2.0 * r * cos_v) / (2.0 * r * denom), cos_v / (r * denom)


# -- projections onto the analytic surfaces ------------------------------------------


def sphere_projection(radius: float = 1.0) -> Callable[[object], FloatArray]:
    """The closest-point map onto the sphere of ``radius`` about the origin: ``x ↦ radius · x / |x|``.

    For :func:`~spmorph.geometry.shapes.icosphere`,
    :func:`~spmorph.geometry.shapes.latlon_sphere`,
    :func:`~spmorph.geometry.shapes.random_sphere` and
    :func:`~spmorph.geometry.shapes.fibonacci_sphere`; pass it as ``project=`` to the curved finite
    elements of ``spmorph.laplacian(mesh, "fem", ...)``.  The returned map
    raises :class:`~spmorph.errors.OptionError` for the origin.

    Parameters
    ----------
    radius : float, default 1.0
        The sphere's radius, > 0.

    Returns
    -------
    callable
        ``project(points)``: ``(k, 3)`` points to their ``(k, 3)`` closest
        points on the sphere.

    Examples
    --------
    >>> project = sphere_projection(2.0)
    >>> project([[3.0, 0.0, 4.0]]).tolist()
    [[1.2, 0.0, 1.6]]
    """
    radius = check_positive("radius", radius)

    def project_to_sphere(points: object) -> FloatArray:
        return radius * unit_directions(points)

    return project_to_sphere


def torus_projection(R: float = 1.0, r: float = 0.4) -> Callable[[object], FloatArray]:
    """The closest-point map onto the ring torus of :func:`~spmorph.geometry.shapes.torus`.

    Its tube has radius ``r`` about a circle of radius ``R``.  A point goes
    to ``c + r (x − c) / |x − c|`` with ``c`` the nearest point of the core
    circle ``R (x, y, 0) / ρ``; the map raises
    :class:`~spmorph.errors.OptionError` for points on the z axis or on the
    core circle, where it is undefined.

    Parameters
    ----------
    R : float, default 1.0
        Radius of the core circle, > ``r``.
    r : float, default 0.4
        Radius of the tube, > 0.

    Returns
    -------
    callable
        ``project(points)``: ``(k, 3)`` points to their ``(k, 3)`` closest
        points on the torus.

    Examples
    --------
    >>> project = torus_projection(2.0, 0.5)
    >>> np.round(project([[3.0, 0.0, 0.0], [0.0, 2.0, 1.0]]), 12).tolist()
    [[2.5, 0.0, 0.0], [0.0, 2.0, 0.5]]
    """
    R = check_positive("R", R)
    r = check_positive("r", r)
    if not R > r:
        raise OptionError(f"a ring torus needs R > r; got R={R}, r={r}")

    def project_to_torus(points: object) -> FloatArray:
        P = as_points(points)
        rho = np.hypot(P[:, 0], P[:, 1])
        bad = np.flatnonzero(rho == 0.0)
        if bad.size:
            raise OptionError(f"points: {describe_indices(bad)} rows lie on the z axis, "
                              "where the torus projection is undefined")
        core = np.column_stack([R * P[:, 0] / rho, R * P[:, 1] / rho, np.zeros(P.shape[0])])
        d = P - core
        dist = np.linalg.norm(d, axis=1)
        bad = np.flatnonzero(dist == 0.0)
        if bad.size:
            raise OptionError(f"points: {describe_indices(bad)} rows lie on the core circle, "
                              "where the torus projection is undefined")
        return core + (r / dist)[:, None] * d

    return project_to_torus


def ellipsoid_projection(a: float, b: float, c: float) -> Callable[[object], FloatArray]:
    """The closest-point map onto the ellipsoid ``x²/a² + y²/b² + z²/c² = 1``.

    For the ellipsoids of :func:`~spmorph.geometry.shapes.ellipsoid`.  The
    closest point of ``p`` is ``x_i = a_i² p_i / (a_i² + t)`` with ``t``
    the root above ``−min a_i²`` of ``Σ a_i² p_i² / (a_i² + t)² = 1``
    (found by Newton's method, safeguarded by bisection).  When ``p`` has a
    zero coordinate along the smallest axis and lies deep enough inside, that
    root is not the closest point: it is then on ``t = −min a_i²``, with the
    coordinate along the smallest axis positive (of the two mirror images).
    The map raises :class:`~spmorph.errors.OptionError` for the centre.

    Parameters
    ----------
    a, b, c : float
        The semi-axes along x, y and z, > 0.

    Returns
    -------
    callable
        ``project(points)``: ``(k, 3)`` points to their ``(k, 3)`` closest
        points on the ellipsoid.

    References
    ----------
    D. Eberly, "Distance from a point to an ellipse, an ellipsoid, or a
    hyperellipsoid", Geometric Tools, 2013.

    Examples
    --------
    >>> project = ellipsoid_projection(2.0, 1.0, 0.5)
    >>> np.round(project([[3.0, 0.0, 0.0], [0.0, 0.0, 0.1]]), 12).tolist()
    [[2.0, 0.0, 0.0], [0.0, 0.0, 0.5]]
    """
    axes2 = np.array([check_positive("a", a), check_positive("b", b), check_positive("c", c)]) ** 2
    j = int(np.argmin(axes2))

    def project_to_ellipsoid(points: object) -> FloatArray:
        P = as_points(points)
        bad = np.flatnonzero(~P.any(axis=1))
        if bad.size:
            raise OptionError(f"points: {describe_indices(bad)} rows are the centre, "
                              "which has no closest point")
        s2 = P * P * axes2
        lo = np.full(P.shape[0], -axes2[j])
        hi = math.sqrt(float(axes2.max())) * np.linalg.norm(P, axis=1)  # F(hi) <= 0 there
        t = np.zeros(P.shape[0])
        for _ in range(200):
            q = axes2 + t[:, None]
            f = np.sum(s2 / (q * q), axis=1) - 1.0
            lo = np.where(f > 0, t, lo)
            hi = np.where(f > 0, hi, t)
            newton = t + f / (2.0 * np.sum(s2 / (q * q * q), axis=1))
            inside = (newton > lo) & (newton < hi)
            t_new = np.where(inside, newton, 0.5 * (lo + hi))
            if np.all(np.abs(t_new - t) <= 1e-15 * np.maximum(np.abs(t_new), float(axes2.max()))):
                t = t_new
                break
            t = t_new
        x = P * axes2 / (axes2 + t[:, None])
        # a zero coordinate along the smallest axis: the root above −min a_i² may be a stationary
        # point in the coordinate plane only; the closest point is then off the plane, at t = −min a_i²
        others = axes2 > axes2[j]
        flat = (P[:, j] == 0.0) & np.all(P[:, ~others & (np.arange(3) != j)] == 0.0, axis=1)
        if np.any(flat):
            y = np.zeros_like(P)
            y[:, others] = P[:, others] * axes2[others] / (axes2[others] - axes2[j])
            rest = 1.0 - np.sum(y[:, others] ** 2 / axes2[others], axis=1)
            use = flat & (rest > 0.0)
            y[:, j] = np.sqrt(axes2[j] * np.maximum(rest, 0.0))
            x[use] = y[use]
        return x

    return project_to_ellipsoid
