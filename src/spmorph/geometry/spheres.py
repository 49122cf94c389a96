"""Spheres: ball and sphere volumes, uniform points on ``S^(d−1)``, and deformed spheres.

* :class:`DeformedSphere` — the star-shaped surface ``r(u) = 1 + ε Σ c_lm Y_lm(u)``
  over unit directions ``u``, with its exact area element and a
  triangulation at any resolution (:func:`~spmorph.geometry.shapes.harmonic_sphere`);
  :func:`parse_coefficients` reads its coefficients from text.
* :func:`sphere_points` — uniform points on the unit sphere ``S^(d−1) ⊂ R^d``.
* :func:`unit_ball_volume`, :func:`sphere_volume` — ``ν_n`` and ``|S^n|``.

All randomness goes through an ``rng`` argument (``numpy.random.default_rng``).
"""

# ruff: noqa: E741 - l is the standard name of a spherical-harmonic degree

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from functools import cached_property

import numpy as np

from .._typing import FloatArray, RngLike
from ..errors import OptionError, check_integer
from . import shapes
from .arrays import unit_directions
from .exact import check_degree_order, real_spherical_harmonic
from .mesh import TriMesh

__all__ = [
    "DeformedSphere",
    "parse_coefficients",
    "sphere_points",
    "unit_ball_volume",
    "sphere_volume",
]

#: Step of the central differences for the tangential gradient of r (error ~ h² ≈ 1e-10).
_DIFF_STEP = 1e-5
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
