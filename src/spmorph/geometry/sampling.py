"""Surface sampling: deformed spheres, area-uniform samples, ε-nets and vertex measures.

* :class:`DeformedSphere` — the star-shaped surface ``r(u) = 1 + ε Σ c_lm Y_lm(u)``
  over unit directions ``u``, with its exact area element and a
  triangulation at any resolution (:func:`~spmorph.geometry.shapes.harmonic_sphere`).
* :func:`sample_surface` — points uniform with respect to surface area on a
  :class:`DeformedSphere` (rejection from the enclosing sphere, Arvo 2001, or
  stratified) and :func:`sample_mesh` on any :class:`~spmorph.geometry.TriMesh`
  (area-weighted triangles, uniform barycentric coordinates).
* :func:`sphere_points` — uniform points on the unit sphere ``S^(d−1) ⊂ R^d``.
* :func:`epsilon_net` — ε-separated, ε-covering subsets (greedy farthest
  point, or greedy in random order through a KD-tree), achieved ε reported;
  :func:`epsilon_net_of_size` — the net of a given number of points, its ε
  measured.
* :func:`point_measure` — weights ``μ_i`` approximating the surface area
  carried by each point (Burago, Ivanov & Kurylev 2014): ``area/N``,
  Voronoi cells of the spherical triangulation, the cells of a triangulation
  of the directions' convex hull, or a local (tufted Delaunay) triangulation.

All randomness goes through an ``rng`` argument (``numpy.random.default_rng``).
"""

# ruff: noqa: E741 - l is the standard name of a spherical-harmonic degree

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from functools import cached_property
from typing import Literal

import numpy as np

from .._typing import FloatArray, IntArray, RngLike
from ..errors import ArrayShapeError, OptionError, check_choice, check_integer, check_positive
from . import shapes
from .arrays import unit_directions
from .curvature import mixed_areas
from .exact import check_degree_order, real_spherical_harmonic
from .measures import orient_faces_along
from .mesh import TriMesh

__all__ = [
    "DeformedSphere",
    "parse_coefficients",
    "sample_surface",
    "sample_mesh",
    "sphere_points",
    "EpsilonNet",
    "epsilon_net",
    "epsilon_net_of_size",
    "point_measure",
    "local_voronoi_areas",
    "SURFACE_SAMPLERS",
    "NET_METHODS",
    "MEASURES",
    "unit_ball_volume",
    "sphere_volume",
]

SurfaceSampler = Literal["rejection", "stratified"]
NetMethod = Literal["farthest", "greedy"]
Measure = Literal["uniform", "local", "spherical-voronoi", "hull", "tufted"]

#: Samplers of :func:`sample_surface`.
SURFACE_SAMPLERS: tuple[str, ...] = ("rejection", "stratified")
#: Methods of :func:`epsilon_net`.
NET_METHODS: tuple[str, ...] = ("farthest", "greedy")
#: Measures of :func:`point_measure`.
MEASURES: tuple[str, ...] = ("uniform", "local", "spherical-voronoi", "hull", "tufted")

#: Step of the central differences for the tangential gradient of r (error ~ h² ≈ 1e-10).
_DIFF_STEP = 1e-5
#: Rows × neighbours of :func:`_voronoi_cells` computed at once (about 50 MB of temporaries in R³).
_CELL_BLOCK = 1 << 19
#: Directions on which the radius is checked when Unsöld's bound does not settle star-shapedness.
_CHECK_LEVEL = 6


def unit_ball_volume(n: int) -> float:
    """``ν_n = π^(n/2) / Γ(n/2 + 1)``, the volume of the unit ball in ``R^n``.

    Parameters
    ----------
    n : int
        The dimension, >= 1.

    Returns
    -------
    float
        ``ν_n``.

    Examples
    --------
    >>> round(unit_ball_volume(2) / math.pi, 12), round(unit_ball_volume(3) / math.pi, 12)
    (1.0, 1.333333333333)
    """
    n = check_integer("n", n, minimum=1)
    return math.pi ** (n / 2) / math.gamma(n / 2 + 1)


def sphere_volume(n: int) -> float:
    """The ``n``-volume of the unit sphere ``S^n ⊂ R^(n+1)``: ``(n+1) ν_(n+1)``.

    Parameters
    ----------
    n : int
        The sphere's dimension, >= 1.

    Returns
    -------
    float
        ``(n+1) ν_(n+1)``.

    Examples
    --------
    >>> round(sphere_volume(2) / math.pi, 12), round(sphere_volume(3) / math.pi**2, 12)
    (4.0, 2.0)
    """
    n = check_integer("n", n, minimum=1)
    return (n + 1) * unit_ball_volume(n + 1)


def parse_coefficients(text: str) -> dict[tuple[int, int], float]:
    """Coefficients ``{(l, m): c}`` from text such as ``"2,1:0.1;3,-2:0.05"``.

    Parameters
    ----------
    text : str
        ``l,m:c`` terms separated by semicolons.

    Returns
    -------
    dict of (int, int) to float
        The coefficient of each ``(l, m)``.

    Raises
    ------
    OptionError
        A term that is not ``l,m:c``, or a degree and order that are not
        integers with ``|m| <= l``.

    Examples
    --------
    >>> parse_coefficients("2,1:0.1; 3,-2:0.05")
    {(2, 1): 0.1, (3, -2): 0.05}
    """
    out: dict[tuple[int, int], float] = {}
    for item in str(text).split(";"):
        item = item.strip()
        if not item:
            continue
        try:
            lm, c = item.split(":")
            l, m = (int(s) for s in lm.split(","))
            value = float(c)
        except ValueError:
            raise OptionError(f"coefficient {item!r} is not of the form 'l,m:c' (e.g. '2,1:0.1')") from None
        check_degree_order(l, m)
        if (l, m) in out:
            raise OptionError(f"coefficient ({l}, {m}) is given twice")
        out[(l, m)] = value
    return out


def _tangent_frame(U: FloatArray) -> tuple[FloatArray, FloatArray]:
    """Two unit tangents at each unit vector, orthogonal to it and to each other."""
    a = np.where(np.abs(U[:, [2]]) < 0.9, np.array([[0.0, 0.0, 1.0]]), np.array([[1.0, 0.0, 0.0]]))
    t1 = np.cross(U, a)
    t1 /= np.linalg.norm(t1, axis=1, keepdims=True)
    return t1, np.cross(U, t1)


@dataclass(frozen=True)
class DeformedSphere:
    """The star-shaped surface ``{r(u) u : |u| = 1}`` with ``r = 1 + ε Σ c_lm Y_lm``.

    Parameters
    ----------
    coefficients : mapping of (int, int) to float
        ``{(l, m): c_lm}`` (real spherical harmonics of
        :func:`~spmorph.geometry.shapes.real_spherical_harmonic`); empty for
        the unit sphere.
    epsilon : float, default 1.0
        The deformation amplitude ε (any sign).

    Raises
    ------
    OptionError
        For malformed coefficients, or if ``r <= 0`` somewhere (not star-shaped).

    Notes
    -----
    Star-shapedness (``r > 0``) holds a priori when
    ``|ε| Σ |c_lm| √((2l+1)/4π) < 1`` (Unsöld's bound on ``|Y_lm|``);
    otherwise ``r`` is checked on the 40,962 directions of a level-6
    icosphere, as :func:`~spmorph.geometry.shapes.harmonic_sphere` does.
    The area element with respect to the solid angle is

    ``dA/dΩ = r √(r² + |∇_S r|²)``,

    with ``∇_S`` the gradient on the unit sphere (computed by central
    differences along two tangents, step 1e-5, error about 1e-10).

    Examples
    --------
    >>> s = DeformedSphere({(2, 0): 1.0}, epsilon=0.1)
    >>> round(float(s.radius([[0.0, 0.0, 1.0]])[0]), 6)   # 1 + 0.1·√(5/4π)
    1.063078
    >>> s.triangulate(2).n_vertices
    162
    """

    coefficients: Mapping[tuple[int, int], float]
    epsilon: float = 1.0

    def __post_init__(self) -> None:
        if not isinstance(self.coefficients, Mapping):
            raise OptionError("coefficients must be a mapping {(l, m): c}; "
                              f"got {type(self.coefficients).__name__}")
        terms: dict[tuple[int, int], float] = {}
        for key, value in self.coefficients.items():
            if not (isinstance(key, tuple) and len(key) == 2):
                raise OptionError(f"coefficient keys must be (l, m) pairs; got {key!r}")
            l, m = check_degree_order(*key)
            try:
                c = float(value)
            except (TypeError, ValueError):
                raise OptionError(f"coefficient {key} must be a real number; got {value!r}") from None
            if not math.isfinite(c):
                raise OptionError(f"coefficient {key} must be finite; got {value!r}")
            terms[(l, m)] = c
        try:
            eps = float(self.epsilon)
        except (TypeError, ValueError):
            raise OptionError(f"epsilon must be a real number; got {self.epsilon!r}") from None
        if not math.isfinite(eps):
            raise OptionError(f"epsilon must be finite; got {self.epsilon!r}")
        object.__setattr__(self, "coefficients", dict(terms))
        object.__setattr__(self, "epsilon", eps)
        if self._unsold_bound >= 1.0:
            U = np.asarray(shapes.icosphere(_CHECK_LEVEL).vertices)
            r = self._radius_unit(U)
            if r.min() <= 0.0:
                worst = int(np.argmin(r))
                raise OptionError(
                    f"the radius 1 + ε Σ c_lm Y_lm is {r[worst]:.3g} <= 0 at direction "
                    f"{np.round(U[worst], 4).tolist()}, so the surface is not star-shaped; "
                    "use a smaller epsilon"
                )

    @property
    def _unsold_bound(self) -> float:
        return abs(self.epsilon) * sum(abs(c) * math.sqrt((2 * l + 1) / (4 * math.pi))
                                       for (l, _), c in self.coefficients.items())

    @property
    def scaled_coefficients(self) -> dict[tuple[int, int], float]:
        """``{(l, m): ε c_lm}``, the coefficients of ``r − 1``."""
        return {k: self.epsilon * c for k, c in self.coefficients.items()}

    @property
    def degree(self) -> int:
        """The highest degree l present (0 for the sphere)."""
        return max((l for l, _ in self.coefficients), default=0)

    def _radius_unit(self, U: FloatArray) -> FloatArray:
        r = np.ones(U.shape[0])
        for (l, m), c in self.coefficients.items():
            if c != 0.0 and self.epsilon != 0.0:
                r += self.epsilon * c * real_spherical_harmonic(l, m, U)
        return r

    def radius(self, directions: object) -> FloatArray:
        """``r(u)`` at the directions of ``directions``.

        Parameters
        ----------
        directions : (k, 3) array_like of float
            Points; only their directions matter (the origin is an error).

        Returns
        -------
        (k,) ndarray of float64
        """
        return self._radius_unit(unit_directions(directions))

    def point(self, directions: object) -> FloatArray:
        """The surface points ``r(u) u``.

        Parameters
        ----------
        directions : (k, 3) array_like of float
            Points; only their directions matter (the origin is an error).

        Returns
        -------
        (k, 3) ndarray of float64
        """
        U = unit_directions(directions)
        return U * self._radius_unit(U)[:, None]

    def radius_gradient(self, directions: object) -> FloatArray:
        """``∇_S r`` on the unit sphere at each direction, tangent to it.

        Parameters
        ----------
        directions : (k, 3) array_like of float
            Points; only their directions matter (the origin is an error).

        Returns
        -------
        (k, 3) ndarray of float64
        """
        U = unit_directions(directions)
        t1, t2 = _tangent_frame(U)
        h = _DIFF_STEP
        g = np.zeros_like(U)
        for t in (t1, t2):
            plus = U * math.cos(h) + t * math.sin(h)
            minus = U * math.cos(h) - t * math.sin(h)
            g += ((self._radius_unit(plus) - self._radius_unit(minus)) / (2 * h))[:, None] * t
        return g

    def area_element(self, directions: object) -> FloatArray:
        """``dA/dΩ = r √(r² + |∇_S r|²)`` at each direction.

        Parameters
        ----------
        directions : (k, 3) array_like of float
            Points; only their directions matter (the origin is an error).

        Returns
        -------
        (k,) ndarray of float64
        """
        U = unit_directions(directions)
        r = self._radius_unit(U)
        g = self.radius_gradient(U)
        return r * np.sqrt(r * r + (g * g).sum(axis=1))

    @cached_property
    def area(self) -> float:
        """The surface area ``∫ dA/dΩ dΩ`` by Gauss–Legendre × trapezoid quadrature.

        With ``2L + 64`` nodes in ``cos θ`` and twice as many in ``φ`` (L the
        highest degree), spectrally accurate for this smooth integrand.
        """
        nz = 2 * self.degree + 64
        z, wz = np.polynomial.legendre.leggauss(nz)
        phi = 2 * np.pi * np.arange(2 * nz) / (2 * nz)
        s = np.sqrt(1 - z * z)
        U = np.stack([np.outer(s, np.cos(phi)), np.outer(s, np.sin(phi)),
                      np.repeat(z[:, None], phi.size, 1)], -1)
        g = self.area_element(U.reshape(-1, 3)).reshape(nz, phi.size)
        return float((wz[:, None] * g).sum() * (2 * np.pi / phi.size))

    def triangulate(self, level: int = 4) -> TriMesh:
        """An icosphere of ``level`` displaced to the surface (see ``shapes.harmonic_sphere``).

        Parameters
        ----------
        level : int, default 4
            The icosphere's subdivision level.

        Returns
        -------
        TriMesh
        """
        return shapes.harmonic_sphere(self.scaled_coefficients, level=level)

    def perturbation_matrix(self, l: int) -> FloatArray:
        """``G_mm' = Σ c_LM ∫ Y_LM Y_lm Y_lm' dΩ`` for ``m, m' = −l..l``, ((2l+1), (2l+1)).

        First-order perturbation theory: moving the unit sphere along its
        normal by ``ε f`` changes the metric conformally, ``g ↦ (1 + 2εf) g``
        at first order, and in two dimensions ``Δ_(e^(2φ) g) = e^(−2φ) Δ_g``.
        The degree-l eigenvalue ``l(l+1)`` therefore splits at first order
        into ``l(l+1) (1 − 2ε γ_k)``, ``γ_k`` the eigenvalues of this matrix
        (Gaunt integrals, here by exact Gauss–Legendre × trapezoid quadrature),
        and the split eigenvectors tend to the combinations of ``Y_lm`` given
        by its eigenvectors.  For ``f = Y_L0`` the matrix is diagonal, with
        equal entries for ``±m``: the cluster splits into ``l + 1`` levels
        by ``|m|``; for odd ``L`` it is zero (no first-order splitting).

        Parameters
        ----------
        l : int
            The degree of the eigenvalue cluster, >= 0.

        Returns
        -------
        (2l+1, 2l+1) ndarray of float64
            Symmetric; rows and columns ordered ``m = −l..l``.
        """
        l = check_integer("l", l, minimum=0)
        nz = (3 * max(l, self.degree)) // 2 + 8
        z, wz = np.polynomial.legendre.leggauss(nz)
        nphi = 3 * max(l, self.degree) + 8
        phi = 2 * np.pi * np.arange(nphi) / nphi
        s = np.sqrt(1 - z * z)
        U = np.stack([np.outer(s, np.cos(phi)), np.outer(s, np.sin(phi)), np.repeat(z[:, None], nphi, 1)], -1)
        U = U.reshape(-1, 3)
        w = np.repeat(wz, nphi) * (2 * np.pi / nphi)
        f = np.zeros(U.shape[0])
        for (L, M), c in self.coefficients.items():
            f += c * real_spherical_harmonic(L, M, U)
        Y = np.stack([real_spherical_harmonic(l, m, U) for m in range(-l, l + 1)], axis=1)
        return (Y * (w * f)[:, None]).T @ Y


def sphere_points(n: int, dimension: int = 3, *, rng: RngLike = None) -> FloatArray:
    """``n`` independent uniform random points on the unit sphere ``S^(d−1) ⊂ R^d``.

    Normalized standard Gaussian vectors (Muller 1959).

    Parameters
    ----------
    n : int
        How many, >= 1.
    dimension : int, default 3
        The ambient dimension ``d``, >= 1.
    rng : int, numpy.random.Generator or None, optional
        The random source.

    Returns
    -------
    (n, d) ndarray of float64
        Unit vectors.

    Examples
    --------
    >>> X = sphere_points(5, 4, rng=0)
    >>> X.shape, bool(np.allclose(np.linalg.norm(X, axis=1), 1.0))
    ((5, 4), True)
    """
    n = check_integer("n", n, minimum=1)
    d = check_integer("dimension", dimension, minimum=1)
    X = np.random.default_rng(rng).standard_normal((n, d))
    return X / np.linalg.norm(X, axis=1, keepdims=True)


def _as_generator(rng: RngLike) -> np.random.Generator:
    return rng if isinstance(rng, np.random.Generator) else np.random.default_rng(rng)


def _rejection(surface: DeformedSphere, n: int, gen: np.random.Generator) -> FloatArray:
    U0 = np.asarray(shapes.icosphere(5).vertices)
    bound = 1.25 * float(surface.area_element(U0).max())
    while True:
        out: list[FloatArray] = []
        have = 0
        exceeded = False
        while have < n:
            k = int(1.2 * (n - have) * bound / max(surface.area / (4 * np.pi), 1e-300)) + 16
            U = sphere_points(k, 3, rng=gen)
            g = surface.area_element(U)
            if g.max() > bound:
                exceeded = True
                break
            keep = gen.random(k) * bound < g
            out.append(U[keep])
            have += int(keep.sum())
        if not exceeded:
            return surface.point(np.concatenate(out)[:n])
        bound = 2.0 * float(g.max())  # the bound was not one: start again with a true one


def _stratified(surface: DeformedSphere, n: int, gen: np.random.Generator) -> FloatArray:
    nz = max(1, int(math.sqrt(n / 2)))
    nphi = 2 * nz
    # cells of equal solid angle: z in [z_k, z_k+1], phi in [p_j, p_j+1]
    zb = np.linspace(-1.0, 1.0, nz + 1)
    pb = np.linspace(0.0, 2 * np.pi, nphi + 1)
    sub = 4  # sub-grid per cell side, for the cell areas and area-element bounds
    zs = zb[:-1, None] + (np.arange(sub) + 0.5)[None, :] / sub * (zb[1] - zb[0])
    ps = pb[:-1, None] + (np.arange(sub) + 0.5)[None, :] / sub * (pb[1] - pb[0])
    Z = np.broadcast_to(zs[:, None, :, None], (nz, nphi, sub, sub))
    P = np.broadcast_to(ps[None, :, None, :], (nz, nphi, sub, sub))
    S = np.sqrt(1 - Z * Z)
    U = np.stack([S * np.cos(P), S * np.sin(P), Z], -1).reshape(-1, 3)
    g = surface.area_element(U).reshape(nz * nphi, sub * sub)
    cell_area = g.mean(axis=1)
    cell_bound = 1.25 * g.max(axis=1)
    # systematic allocation: point k goes to the cell holding (k + U)/n of the cumulative area
    cdf = np.cumsum(cell_area)
    cdf /= cdf[-1]
    cells = np.minimum(np.searchsorted(cdf, (np.arange(n) + gen.random()) / n, side="right"), nz * nphi - 1)
    result = np.empty((n, 3))
    todo = np.arange(n)
    for _ in range(200):
        c = cells[todo]
        iz, ip = c // nphi, c % nphi
        z = zb[iz] + gen.random(todo.size) * (zb[1] - zb[0])
        p = pb[ip] + gen.random(todo.size) * (pb[1] - pb[0])
        s = np.sqrt(np.maximum(1 - z * z, 0.0))
        Ut = np.stack([s * np.cos(p), s * np.sin(p), z], -1)
        gt = surface.area_element(Ut)
        if (gt > cell_bound[c]).any():
            return _stratified_restart(surface, n, gen)
        keep = gen.random(todo.size) * cell_bound[c] < gt
        result[todo[keep]] = surface.point(Ut[keep])
        todo = todo[~keep]
        if todo.size == 0:
            return result
    raise RuntimeError("stratified sampling did not finish in 200 rejection rounds")  # pragma: no cover


def _stratified_restart(surface: DeformedSphere, n: int, gen: np.random.Generator) -> FloatArray:
    # An area-element bound from the cell sub-grid failed; fall back to global rejection (still exact).
    return _rejection(surface, n, gen)


def sample_surface(
    surface: DeformedSphere, n: int, *, method: SurfaceSampler = "rejection", rng: RngLike = None
) -> FloatArray:
    """``n`` points on a deformed sphere, uniform with respect to its surface area.

    Parameters
    ----------
    surface : DeformedSphere
    n : int
        Number of points, >= 1.
    method : {"rejection", "stratified"}
        ``"rejection"``: directions uniform on the unit sphere (the enclosing
        parametrization), accepted with probability ``(dA/dΩ)/B`` for a bound
        ``B >= max dA/dΩ`` (Arvo 2001); independent samples.  ``"stratified"``:
        the ``(cos θ, φ)`` rectangle cut into about ``n`` cells of equal solid
        angle; points assigned to cells by systematic sampling of the
        cumulative cell areas (so counts are proportional to area within one
        point), then placed in their cell by rejection; lower variance of
        area fractions, samples not independent.
    rng : int, Generator or None

    Returns
    -------
    (n, 3) ndarray of float64
        Points on the surface.

    Notes
    -----
    The bound ``B`` is 1.25 × the largest area element seen on a level-5
    icosphere (per cell on a 4 × 4 sub-grid for ``"stratified"``); if a
    proposal ever exceeds it, rejection restarts with a larger bound and the
    stratified sampler falls back to plain rejection, so the density stays
    exactly uniform.

    References
    ----------
    .. [1] J. Arvo, "Stratified sampling of 2-manifolds", SIGGRAPH 2001
       course notes "State of the art in Monte Carlo ray tracing for
       realistic image synthesis".

    Examples
    --------
    >>> X = sample_surface(DeformedSphere({(2, 0): 0.2}), 100, rng=0)
    >>> X.shape
    (100, 3)
    """
    if not isinstance(surface, DeformedSphere):
        raise OptionError(f"surface must be a DeformedSphere; got {type(surface).__name__} "
                          "(use sample_mesh for a TriMesh)")
    n = check_integer("n", n, minimum=1)
    check_choice("method", method, SURFACE_SAMPLERS)
    gen = _as_generator(rng)
    return _rejection(surface, n, gen) if method == "rejection" else _stratified(surface, n, gen)


def sample_mesh(
    mesh: TriMesh, n: int, *, rng: RngLike = None, barycentric: bool = False
) -> tuple[FloatArray, IntArray] | tuple[FloatArray, IntArray, FloatArray]:
    """``n`` points uniform with respect to area on a triangle mesh.

    Triangles are drawn with probability proportional to their area, and a
    point in the triangle by uniform barycentric coordinates
    ``(1 − √s, √s (1 − t), √s t)`` with ``s, t`` uniform on ``[0, 1]``.

    Parameters
    ----------
    mesh : TriMesh
        The surface.
    n : int
        How many points, >= 1.
    rng : int, numpy.random.Generator or None, optional
        The random source.
    barycentric : bool, default False
        Also return each point's barycentric coordinates.

    Returns
    -------
    points : (n, 3) ndarray of float64
    faces : (n,) ndarray of int64
        The triangle each point lies in.
    weights : (n, 3) ndarray of float64
        Only with ``barycentric=True``: the point's barycentric coordinates
        in its triangle (corner order of ``mesh.faces``), to interpolate
        per-vertex or per-corner data (colours, texture coordinates) there.

    References
    ----------
    .. [1] G. Turk, "Generating random points in triangles", Graphics Gems
       (1990) 24–28.

    Examples
    --------
    >>> X, f = sample_mesh(shapes.icosphere(1), 10, rng=0)
    >>> X.shape, f.shape
    ((10, 3), (10,))
    """
    if not isinstance(mesh, TriMesh):
        raise OptionError(f"mesh must be a TriMesh; got {type(mesh).__name__}")
    n = check_integer("n", n, minimum=1)
    areas = np.asarray(mesh.face_areas)
    if mesh.n_faces == 0 or not areas.sum() > 0:
        raise OptionError("the mesh has no area to sample from")
    gen = _as_generator(rng)
    cdf = np.cumsum(areas)
    f = np.minimum(np.searchsorted(cdf, gen.random(n) * cdf[-1], side="right"), mesh.n_faces - 1)
    f = f.astype(np.int64)
    s = np.sqrt(gen.random(n))
    t = gen.random(n)
    V, F = np.asarray(mesh.vertices), np.asarray(mesh.faces)
    W = np.stack([1 - s, s * (1 - t), s * t], axis=1)
    P = np.einsum("nc,ncd->nd", W, V[F[f]])
    return (P, f, W) if barycentric else (P, f)


@dataclass(frozen=True)
class EpsilonNet:
    """An ε-net: indices into the input points and the ε it achieves."""

    indices: IntArray
    """(k,) int64 indices of the chosen points, in the order chosen."""
    epsilon: float
    """The requested ε."""
    separation: float
    """The smallest distance between two chosen points (>= ε for an ε-separated net)."""
    covering: float
    """The largest distance from an input point to its nearest chosen point (<= ε: ε-covering)."""


def _points_array(points: object) -> FloatArray:
    X = np.asarray(points, dtype=np.float64)
    if X.ndim != 2 or X.shape[0] == 0:
        raise ArrayShapeError(f"points must be a non-empty (n, d) array; got shape {X.shape}")
    if not np.isfinite(X).all():
        raise ArrayShapeError("points have NaN or infinite coordinates")
    return np.ascontiguousarray(X)


def epsilon_net(
    points: object, epsilon: float, *, method: NetMethod = "farthest", rng: RngLike = None
) -> EpsilonNet:
    """An ε-separated subset of ``points`` that covers them within ε.

    Parameters
    ----------
    points : (n, d) array_like of float
    epsilon : float
        The target ε > 0.
    method : {"farthest", "greedy"}
        ``"farthest"``: greedy farthest-point sampling (Gonzalez 1985) from
        point 0 (or a random one with ``rng``), stopping when the farthest
        remaining point is closer than ε; ``O(n k)`` for ``k`` chosen points.
        ``"greedy"``: points visited in random order, each kept unless a kept
        point lies within ε — computed by rounds over the KD-tree graph of
        pairs closer than ε (a point is kept when it precedes all its
        undecided neighbours), ``O(n log n + pairs)``.
    rng : int, Generator or None

    Returns
    -------
    EpsilonNet
        With ``separation >= ε`` and ``covering < ε`` (both measured).

    References
    ----------
    .. [1] T. F. Gonzalez, "Clustering to minimize the maximum intercluster
       distance", Theoretical Computer Science 38 (1985) 293–306.
    .. [2] G. E. Blelloch, J. T. Fineman and J. Shun, "Greedy sequential
       maximal independent set and matching are parallel on average", SPAA 2012.

    Examples
    --------
    >>> X = sphere_points(2000, rng=0)
    >>> net = epsilon_net(X, 0.3)
    >>> bool(net.separation >= 0.3 and net.covering < 0.3)
    True
    """
    from scipy.spatial import cKDTree

    from .neighbors import radius_pairs

    X = _points_array(points)
    eps = check_positive("epsilon", epsilon)
    check_choice("method", method, NET_METHODS)
    n = X.shape[0]
    gen = _as_generator(rng)
    if method == "farthest":
        start = 0 if rng is None else int(gen.integers(n))
        chosen = [start]
        dist = np.linalg.norm(X - X[start], axis=1)
        while True:
            far = int(np.argmax(dist))
            if dist[far] < eps:
                break
            chosen.append(far)
            np.minimum(dist, np.linalg.norm(X - X[far], axis=1), out=dist)
        idx = np.asarray(chosen, dtype=np.int64)
    else:
        i, j, _ = radius_pairs(X, eps)
        priority = gen.permutation(n)
        state = np.zeros(n, dtype=np.int8)  # 0 undecided, 1 kept, 2 dropped
        while True:
            undecided = state == 0
            if not undecided.any():
                break
            live = undecided[i] & undecided[j]
            # a point is kept when no undecided neighbour has a smaller priority
            beaten = np.zeros(n, dtype=bool)
            a, b = i[live], j[live]
            beaten[np.where(priority[a] < priority[b], b, a)] = True
            new = undecided & ~beaten
            state[new] = 1
            kept_i, kept_j = state[i] == 1, state[j] == 1
            drop = np.zeros(n, dtype=bool)
            drop[j[kept_i]] = True
            drop[i[kept_j]] = True
            state[drop & (state == 0)] = 2
        idx = np.flatnonzero(state == 1).astype(np.int64)
        idx = idx[np.argsort(priority[idx])]
    tree = cKDTree(X[idx])
    covering = float(tree.query(X)[0].max())
    separation = float(tree.query(X[idx], k=2)[0][:, 1].min()) if idx.size > 1 else math.inf
    return EpsilonNet(idx, eps, separation, covering)


def epsilon_net_of_size(points: object, size: int, *, rng: RngLike = None) -> EpsilonNet:
    """The first ``size`` points of greedy farthest-point sampling: an ε-net of ``size`` points, ε measured.

    Farthest-point sampling (Gonzalez 1985) adds, one at a time, the input
    point farthest from those chosen.  After ``size`` points the largest
    distance from an input point to the chosen ones is the covering radius
    ``ε``, and every two chosen points are at least as far apart as the
    distance at which the last one was added, which is ``>= ε``: the subset
    is an ε-separated ε-net of the input with ``ε`` as reported.  Distances
    are updated through a KD-tree, only within the current covering radius
    of the newly chosen point (no other distance can shrink), so the cost is
    about ``O(n log n · log size)`` rather than the ``O(n · size)`` of
    :func:`epsilon_net`'s ``"farthest"``.

    Parameters
    ----------
    points : (n, d) array_like of float
    size : int
        Points of the net, ``1 <= size <= n``.
    rng : int, Generator or None
        Picks the first point (point 0 when None).

    Returns
    -------
    EpsilonNet
        ``epsilon`` = ``covering`` (the measured covering radius of the
        input) and ``separation >= epsilon``.

    Examples
    --------
    >>> X = sphere_points(5000, rng=0)
    >>> net = epsilon_net_of_size(X, 300)
    >>> net.indices.size, bool(net.separation >= net.epsilon == net.covering)
    (300, True)
    """
    from scipy.spatial import cKDTree

    X = _points_array(points)
    n = X.shape[0]
    size = check_integer("size", size, minimum=1, maximum=n)
    gen = _as_generator(rng)
    start = 0 if rng is None else int(gen.integers(n))
    tree = cKDTree(X)
    dist = np.linalg.norm(X - X[start], axis=1)
    chosen = np.empty(size, dtype=np.int64)
    chosen[0] = start
    for k in range(1, size):
        far = int(np.argmax(dist))
        chosen[k] = far
        near = np.asarray(tree.query_ball_point(X[far], float(dist[far])), dtype=np.int64)
        if near.size:
            np.minimum.at(dist, near, np.linalg.norm(X[near] - X[far], axis=1))
        dist[far] = 0.0
    covering = float(dist.max())
    separation = float(cKDTree(X[chosen]).query(X[chosen], k=2)[0][:, 1].min()) if size > 1 else math.inf
    return EpsilonNet(chosen, covering, separation, covering)


def point_measure(
    points: object,
    kind: Measure = "local",
    *,
    area: float | None = None,
    surface: DeformedSphere | None = None,
) -> FloatArray:
    """Weights ``μ_i`` that approximate the surface area carried by each point.

    Parameters
    ----------
    points : (n, d) array_like of float
    kind : {"uniform", "local", "spherical-voronoi", "hull", "tufted"}
        ``"uniform"``: ``area / n`` (needs ``area``; right in expectation for
        uniform samples, but blind to the local density fluctuations of a
        random sample).  ``"local"`` (default): the Voronoi cell of each point
        among its nearest neighbours in its PCA tangent plane
        (:func:`local_voronoi_areas`); needs no global structure, any ambient
        dimension, intrinsic dimension 2.  ``"spherical-voronoi"``: the areas
        of the Voronoi cells of the directions ``x/|x|`` on the unit sphere
        (:class:`scipy.spatial.SphericalVoronoi`), multiplied by the area
        element of ``surface`` if given (3-D only).  ``"hull"``: the mixed
        Voronoi areas (:func:`~spmorph.geometry.mixed_areas`) of the triangulation that the
        convex hull of the directions induces on the points themselves — a
        valid triangulation of a star-shaped surface sampled densely enough
        (3-D only).  ``"tufted"``: the lumped (barycentric) mass of
        robust-laplacian's tufted intrinsic Delaunay triangulation of each
        point's neighbourhood (Sharp & Crane 2020; 3-D only, needs
        robust-laplacian).
    area : float, optional
        Total area, for ``"uniform"``.
    surface : DeformedSphere, optional
        For ``"spherical-voronoi"`` on a deformed sphere.

    Returns
    -------
    (n,) ndarray of float64
        Positive weights.

    References
    ----------
    .. [1] D. Burago, S. Ivanov and Y. Kurylev, "A graph discretization of the
       Laplace–Beltrami operator", Journal of Spectral Theory 4 (2014) 675–714.
    .. [2] N. Sharp and K. Crane, "A Laplacian for nonmanifold triangle
       meshes", Computer Graphics Forum 39(5) (2020) (SGP).

    Examples
    --------
    >>> X = sphere_points(500, rng=0)
    >>> mu = point_measure(X, "spherical-voronoi")
    >>> round(float(mu.sum() / np.pi), 6)
    4.0
    """
    X = _points_array(points)
    check_choice("kind", kind, MEASURES)
    n, d = X.shape
    if kind == "uniform":
        if area is None:
            raise OptionError("measure 'uniform' needs the total area (area=...)")
        return np.full(n, check_positive("area", area) / n)
    if kind == "local":
        return local_voronoi_areas(X)
    if d != 3:
        raise OptionError(f"measure {kind!r} needs points in R³; these are in R^{d} "
                          "(use 'uniform' or 'local')")
    if kind == "tufted":
        from .._optional import require

        rl = require("robust_laplacian", "pointcloud", purpose="the 'tufted' point measure")
        _, M = rl.point_cloud_laplacian(X)
        return np.asarray(M.diagonal(), dtype=np.float64)
    U = unit_directions(X)
    if kind == "spherical-voronoi":
        from scipy.spatial import SphericalVoronoi

        try:
            mu = SphericalVoronoi(U).calculate_areas()
        except ValueError as exc:  # duplicate directions, typically
            raise OptionError(f"spherical Voronoi cells of these directions failed: {exc}") from None
        if surface is not None:
            mu = mu * surface.area_element(U)
        return np.asarray(mu, dtype=np.float64)
    from scipy.spatial import ConvexHull

    hull = ConvexHull(U)
    F = orient_faces_along(U, hull.simplices.astype(np.int64), hull.equations[:, :3])
    mu = mixed_areas(TriMesh(X, F))
    if (mu <= 0).any():
        raise OptionError("some points are not vertices of the directions' hull (duplicates?); "
                          "cannot use 'hull'")
    return mu


def local_voronoi_areas(points: object, *, neighbors: int = 16) -> FloatArray:
    """The area of each point's Voronoi cell among its neighbours, in its tangent plane, (n,).

    For each point ``x_i``: its ``neighbors`` nearest points (KD-tree), the
    plane of the two leading principal directions of their offsets
    ``x_j − x_i`` (the tangent plane of a surface, in any ambient dimension),
    the offsets projected to it as ``q_j``, and the area of the cell
    ``{p : p·q_j <= |q_j|²/2 for all j}`` — the Voronoi cell of ``x_i`` in
    the plane.  The cell is the polar polygon of the convex hull of the points
    ``a_j = 2 q_j / |q_j|²``: its vertices are the intersections of the
    bisectors of consecutive hull points.  The hulls come from Graham's scan
    about the point itself, run for a block of points at once (array
    operations over the block, one step per neighbour).  A neighbour that
    coincides with the point has no bisector and cuts nothing.

    Parameters
    ----------
    points : (n, d) array_like of float
        The sample, ``d >= 2``.
    neighbors : int, default 16
        How many nearest points bound each cell, >= 3.

    Returns
    -------
    (n,) ndarray of float64
        Positive areas; ``Σ μ_i`` approximates the surface area (error
        ``O(h²)`` from projecting a curved surface onto tangent planes, ``h`` the
        spacing).  Where the neighbours do not surround a point (a boundary,
        a hole), the cell is unbounded and the point gets the mean area of
        its certified neighbours; so does a point whose cell is not certified by
        its neighbours (a cell vertex farther than half the distance to the
        farthest neighbour, where a point outside the neighbourhood could
        still cut the cell).

    Notes
    -----
    For a uniform random sample this measure tracks the sample's local
    density, which ``area/n`` does not: on the unit sphere with 20,000
    random points the Burago eigenvalues ``l(l+1)``, ``l <= 3``, are within
    2 % with it and 15 % low with ``area/n``.

    References
    ----------
    .. [1] F. Aurenhammer, "Voronoi diagrams — a survey of a fundamental
       geometric data structure", ACM Computing Surveys 23 (1991) 345–405.
    .. [2] R. L. Graham, "An efficient algorithm for determining the convex
       hull of a finite planar set", Information Processing Letters 1 (1972)
       132–133.

    Examples
    --------
    >>> g = np.stack(np.meshgrid(np.arange(8.0), np.arange(8.0)), -1).reshape(-1, 2)
    >>> mu = local_voronoi_areas(g + 1e-9 * np.arange(64)[:, None])   # a unit grid in the plane
    >>> bool(np.allclose(mu[(g[:, 0] % 7 > 0) & (g[:, 1] % 7 > 0)], 1.0))
    True
    """
    from scipy.spatial import cKDTree

    X = _points_array(points)
    n, d = X.shape
    if d < 2:
        raise OptionError("local Voronoi areas need points in at least two dimensions")
    k = check_integer("neighbors", neighbors, minimum=3)
    if n < 4:
        raise OptionError(f"local Voronoi areas need at least 4 points; got {n}")
    tree = cKDTree(X)
    area = np.full(n, np.nan)
    todo = np.arange(n)
    while todo.size:
        kk = min(k, n - 1)
        a, ok = _voronoi_cells(X, tree, todo, kk)
        area[todo[ok]] = a[ok]
        todo = todo[~ok]
        if kk == n - 1 or k >= 4 * neighbors * 4:
            break
        k *= 3  # the few uncertified cells again, with more neighbours
    if todo.size:
        bounded = np.isfinite(area)
        _, nb = tree.query(X[todo], k=min(neighbors, n - 1) + 1)
        good = bounded[nb]
        fallback = np.where(good, np.nan_to_num(area[nb]), 0.0).sum(axis=1) / np.maximum(good.sum(axis=1), 1)
        fallback[good.sum(axis=1) == 0] = np.nan
        area[todo] = fallback
        if not (np.isfinite(area).all() and (area > 0).all()):
            raise OptionError("local Voronoi areas: some points have no bounded cell "
                              "and no neighbour with one")
    return area


def _voronoi_cells(X: FloatArray, tree: object, which: IntArray, k: int) -> tuple[FloatArray, np.ndarray]:
    """Tangent-plane Voronoi areas of the points ``which`` among ``k`` neighbours, and which are certified."""
    areas, certified = np.empty(which.size), np.empty(which.size, dtype=bool)
    rows = max(_CELL_BLOCK // k, 1)
    for block in range(0, which.size, rows):  # rows are independent: bound the (rows, k, d) temporaries
        part = slice(block, block + rows)
        areas[part], certified[part] = _voronoi_block(X, tree, which[part], k)
    return areas, certified


def _voronoi_block(X: FloatArray, tree: object, which: IntArray, k: int) -> tuple[FloatArray, np.ndarray]:
    """:func:`_voronoi_cells` for one block of rows."""
    n = which.size
    _, nb = tree.query(X[which], k=k + 1)  # type: ignore[attr-defined]
    Q = X[nb[:, 1:]] - X[which][:, None, :]  # (n, k, d)
    if X.shape[1] == 2:
        q = Q
    else:  # the two leading principal directions of the offsets span the tangent plane
        _, vecs = np.linalg.eigh(np.matmul(Q.transpose(0, 2, 1), Q))
        q = np.matmul(Q, vecs[:, :, [-1, -2]])
    r2 = (q * q).sum(axis=2)
    a = 2.0 * q / np.maximum(r2, np.finfo(float).tiny)[:, :, None]
    ang = np.arctan2(a[:, :, 1], a[:, :, 0])
    order = np.argsort(ang, axis=1)
    a = np.take_along_axis(a, order[:, :, None], axis=1)
    ang = np.take_along_axis(ang, order, axis=1)
    rows = np.arange(n)[:, None]
    alive, nxt = _polar_hull(a)
    gap = np.where(alive, (ang[rows, nxt] - ang) % (2 * np.pi), 0.0)
    ok = (alive.sum(axis=1) >= 3) & (gap.max(axis=1) < np.pi)
    # the cell vertex between slot j and its next alive slot: p·a_j = 1 = p·a_next
    aj, an = a, a[rows, nxt]
    det = _cross(aj, an)
    safe = np.where(np.abs(det) > 0, det, 1.0)
    v = np.stack([(an[..., 1] - aj[..., 1]) / safe, (aj[..., 0] - an[..., 0]) / safe], axis=-1)
    area = 0.5 * np.where(alive, _cross(v, v[rows, nxt]), 0.0).sum(axis=1)
    # certified: every cell vertex v within half the distance R to the farthest neighbour, so that no
    # point beyond the neighbours (|y| >= R) can lie closer to v than the point itself
    # (|y − v| >= R − |v| >= |v|)
    reach = np.sqrt(np.where(alive, (v * v).sum(axis=2), 0.0).max(axis=1))
    ok &= np.isfinite(area) & (area > 0) & (reach <= 0.5 * np.sqrt(r2.max(axis=1)))
    return area, ok


def _cross(u: np.ndarray, v: np.ndarray) -> np.ndarray:
    return u[..., 0] * v[..., 1] - u[..., 1] * v[..., 0]


def _polar_hull(a: FloatArray) -> tuple[np.ndarray, IntArray]:
    """The convex hull of each row's points ``a`` (``(n, k, 2)``, in ascending angle about the origin).

    Graham's scan about an interior point, for all rows at once: each row
    starts from its point farthest from the origin (a hull vertex) and keeps a
    stack of the points that turn strictly left.  Returns ``alive`` ``(n, k)``
    (the hull's vertices) and ``nxt`` ``(n, k)``, the slot of the next hull
    vertex counter-clockwise (a slot's own index where it is not a vertex).
    Where the origin is not inside the hull (an unbounded cell) the result is
    a star-shaped polygon, which the caller refuses by its angular gap.

    References
    ----------
    R. L. Graham, "An efficient algorithm for determining the convex hull of
    a finite planar set", Information Processing Letters 1 (1972) 132–133.
    """
    n, k = a.shape[:2]
    rows = np.arange(n)
    start = np.argmax((a * a).sum(axis=2), axis=1)
    slot = (start[:, None] + np.arange(k)) % k  # the row's points from its start, in angular order
    b = np.take_along_axis(a, slot[:, :, None], axis=1)
    bx, by = b[:, :, 0].ravel(), b[:, :, 1].ravel()  # flat: row r's point i at r k + i
    base = rows * k
    stack = np.zeros(n * k, dtype=np.int64)  # row r's stack at r k, r k + 1, ...: points of b
    stack[base + 1] = 1
    top = np.ones(n, dtype=np.int64)
    for j in range(2, k + 1):  # j = k closes the polygon at the start
        jj = j % k
        live = rows
        while live.size:  # pop the stack's top while it does not turn strictly left towards point j
            live = live[top[live] >= 1]
            at = base[live] + top[live]
            cur, prev, new = base[live] + stack[at], base[live] + stack[at - 1], base[live] + jj
            cx, cy = bx[cur], by[cur]
            turn = (cx - bx[prev]) * (by[new] - cy) - (cy - by[prev]) * (bx[new] - cx)
            live = live[turn <= 0.0]
            top[live] -= 1
        if jj:
            top += 1
            stack[base + top] = jj
    stack = stack.reshape(n, k)
    size = top + 1
    position = np.arange(k)
    on_hull = position[None, :] < size[:, None]
    hull = np.take_along_axis(slot, stack, axis=1)  # the hull's vertices as sorted slots, in order
    following = np.take_along_axis(hull, np.where(position + 1 < size[:, None], position + 1, 0), axis=1)
    alive = np.zeros((n, k), dtype=bool)
    nxt = np.broadcast_to(np.arange(k), (n, k)).copy()
    r, c = np.nonzero(on_hull)
    alive[r, hull[r, c]] = True
    nxt[r, hull[r, c]] = following[r, c]
    return alive, nxt
