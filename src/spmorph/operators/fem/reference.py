"""The reference triangle: symmetric Gaussian quadrature and Lagrange elements of any order.

The reference triangle is ``{(ξ, η): ξ, η ≥ 0, ξ + η ≤ 1}`` with barycentric
coordinates ``λ₀ = 1 − ξ − η``, ``λ₁ = ξ``, ``λ₂ = η``.  Local nodes of the
order-``p`` element (the points ``(i, j, k) / p`` with ``i + j + k = p``) come
in this order: the three corners, then ``p − 1`` nodes on each edge — edge
``c`` is the one opposite corner ``c``, running from corner ``c + 1`` to
corner ``c + 2`` — then the interior nodes, lexicographically.  The same
order numbers the global degrees of freedom (:mod:`spmorph.operators.fem.space`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cache

import numpy as np

from ..._typing import FloatArray
from ...errors import OptionError

__all__ = [
    "TriangleRule",
    "triangle_rule",
    "RULE_DEGREES",
    "LagrangeElement",
    "lagrange_element",
    "local_lattice",
]


@dataclass(frozen=True)
class TriangleRule:
    """A quadrature rule on the reference triangle: ``∫ f ≈ Σ_q w_q f(ξ_q)``, weights summing to 1/2."""

    degree: int
    """Every polynomial of this total degree is integrated exactly."""
    points: FloatArray
    """(Q, 2) reference coordinates ``(ξ, η)``."""
    weights: FloatArray
    """(Q,) weights, summing to the reference area 1/2."""


# Symmetric rules of Dunavant, in orbits of barycentric points with a weight per orbit (weights
# normalized to sum to 1): ("centroid", w), ("s21", a, w) for the 3 permutations of (a, a, 1 − 2a),
# ("s111", a, b, w) for the 6 permutations of (a, b, 1 − a − b).  Tested for exactness to round-off.
_DUNAVANT: dict[int, tuple[tuple[str | float, ...], ...]] = {
    2: (("s21", 1.0 / 6.0, 1.0 / 3.0),),
    4: (("s21", 0.445948490915965, 0.223381589678011), ("s21", 0.091576213509771, 0.109951743655322)),
    5: (("centroid", 0.225), ("s21", (6.0 - math.sqrt(15.0)) / 21.0, (155.0 - math.sqrt(15.0)) / 1200.0),
        ("s21", (6.0 + math.sqrt(15.0)) / 21.0, (155.0 + math.sqrt(15.0)) / 1200.0)),
    6: (("s21", 0.249286745170910, 0.116786275726379), ("s21", 0.063089014491502, 0.050844906370207),
        ("s111", 0.053145049844817, 0.310352451033784, 0.082851075618374)),
    8: (("centroid", 0.144315607677787), ("s21", 0.459292588292723, 0.095091634267285),
        ("s21", 0.170569307751760, 0.103217370534718), ("s21", 0.050547228317031, 0.032458497623198),
        ("s111", 0.008394777409958, 0.263112829634638, 0.027230314174435)),
}
#: The degrees :func:`triangle_rule` has a rule for (a request is rounded up to the next one).
RULE_DEGREES: tuple[int, ...] = tuple(sorted(_DUNAVANT))


@cache
def triangle_rule(degree: int) -> TriangleRule:
    """The symmetric Gauss rule exact for total degree ``degree`` (rounded up to one of :data:`RULE_DEGREES`).

    Points and weights: 3, 6, 7, 12 and 16 points for degrees 2, 4, 5, 6 and 8.

    References
    ----------
    D. A. Dunavant, "High degree efficient symmetrical Gaussian quadrature
    rules for the triangle", International Journal for Numerical Methods in
    Engineering 21(6), 1129–1148, 1985.

    Examples
    --------
    >>> rule = triangle_rule(4)
    >>> rule.points.shape, round(float(rule.weights.sum()), 15)
    ((6, 2), 0.5)
    """
    usable = [d for d in RULE_DEGREES if d >= degree]
    if not usable:
        raise OptionError(
            f"no triangle quadrature rule of degree {degree}; the highest is {RULE_DEGREES[-1]}"
        )
    d = usable[0]
    bary: list[tuple[float, float, float]] = []
    weights: list[float] = []
    for kind, *orbit in _DUNAVANT[d]:
        values = [float(v) for v in orbit]
        if kind == "centroid":
            pts = [(1 / 3, 1 / 3, 1 / 3)]
        elif kind == "s21":
            a = values[0]
            pts = [(a, a, 1 - 2 * a), (a, 1 - 2 * a, a), (1 - 2 * a, a, a)]
        else:
            a, b = values[0], values[1]
            c = 1 - a - b
            pts = [(a, b, c), (a, c, b), (b, a, c), (b, c, a), (c, a, b), (c, b, a)]
        bary += pts
        weights += [values[-1]] * len(pts)
    B = np.array(bary)
    return TriangleRule(d, np.ascontiguousarray(B[:, 1:]), 0.5 * np.array(weights))


def local_lattice(p: int) -> tuple[tuple[int, int, int], ...]:
    """The barycentric lattice indices ``(i, j, k)`` (``i + j + k = p``) of the local nodes, in local order.

    Interior nodes come in decreasing lexicographic order of ``(i, j, k)``.

    Parameters
    ----------
    p : int
        The degree.

    Returns
    -------
    tuple of (int, int, int)
        ``(p + 1)(p + 2)/2`` indices.

    Examples
    --------
    >>> local_lattice(3)  # doctest: +NORMALIZE_WHITESPACE
    ((3, 0, 0), (0, 3, 0), (0, 0, 3), (0, 2, 1), (0, 1, 2), (1, 0, 2), (2, 0, 1), (2, 1, 0), (1, 2, 0),
     (1, 1, 1))
    """
    corners = [(p, 0, 0), (0, p, 0), (0, 0, p)]
    edges = []
    for c in range(3):
        a, b = (c + 1) % 3, (c + 2) % 3
        for j in range(1, p):
            node = [0, 0, 0]
            node[a], node[b] = p - j, j
            edges.append(tuple(node))
    interior = sorted(((i, j, p - i - j) for i in range(1, p - 1) for j in range(1, p - i)), reverse=True)
    return tuple(corners + edges + interior)  # type: ignore[arg-type]


@dataclass(frozen=True)
class LagrangeElement:
    """The nodal Lagrange basis of order ``order`` on the reference triangle."""

    order: int
    nodes: FloatArray
    """(n, 3) barycentric coordinates of the local nodes (see the module docstring for their order)."""
    coefficients: FloatArray
    """(n, n): basis function ``a`` is ``Σ_m coefficients[m, a] ξ^{e_m} η^{f_m}`` over :attr:`exponents`."""
    exponents: tuple[tuple[int, int], ...]
    """The monomials ``ξ^e η^f`` with ``e + f ≤ order``."""

    @property
    def size(self) -> int:
        """Number of nodes (basis functions) of the element."""
        return int(self.nodes.shape[0])

    @property
    def n_edge(self) -> int:
        """Nodes inside each edge."""
        return self.order - 1

    @property
    def n_interior(self) -> int:
        """Nodes inside the triangle."""
        return (self.order - 1) * (self.order - 2) // 2

    def values(self, points: FloatArray) -> FloatArray:
        """(Q, n) basis values at reference points ``(Q, 2)``.

        Parameters
        ----------
        points : (Q, 2) array of float
            Reference coordinates ``(ξ, η)``.

        Returns
        -------
        (Q, n) ndarray of float64
        """
        P = np.asarray(points, dtype=np.float64)
        mono = np.stack([P[:, 0] ** e * P[:, 1] ** f for e, f in self.exponents], axis=1)
        return mono @ self.coefficients

    def gradients(self, points: FloatArray) -> FloatArray:
        """(Q, n, 2) reference gradients ``(∂/∂ξ, ∂/∂η)`` of the basis at ``(Q, 2)`` points.

        Parameters
        ----------
        points : (Q, 2) array of float
            Reference coordinates ``(ξ, η)``.

        Returns
        -------
        (Q, n, 2) ndarray of float64
        """
        P = np.asarray(points, dtype=np.float64)
        x, y = P[:, 0], P[:, 1]
        dx = np.stack([e * x ** max(e - 1, 0) * y**f for e, f in self.exponents], axis=1)
        dy = np.stack([f * x**e * y ** max(f - 1, 0) for e, f in self.exponents], axis=1)
        return np.stack([dx @ self.coefficients, dy @ self.coefficients], axis=2)


@cache
def lagrange_element(order: int) -> LagrangeElement:
    """The Lagrange element of ``order`` 1 to 6: nodes, and its basis from the Vandermonde matrix.

    Examples
    --------
    >>> e = lagrange_element(2)
    >>> e.size, e.nodes[3].tolist()          # corners, then the midpoint of the edge opposite corner 0
    (6, [0.0, 0.5, 0.5])
    >>> bool(np.allclose(e.values(e.nodes[:, 1:]), np.eye(6)))   # nodal: φ_a(x_b) = δ_ab
    True
    """
    if not 1 <= order <= 6:
        raise OptionError(f"Lagrange elements of order 1..6 are available; got {order}")
    lattice = np.array(local_lattice(order), dtype=np.float64) / order
    exponents = tuple((e, f) for total in range(order + 1) for e in range(total, -1, -1) for f in [total - e])
    x, y = lattice[:, 1], lattice[:, 2]
    vandermonde = np.stack([x**e * y**f for e, f in exponents], axis=1)
    coefficients = np.linalg.solve(vandermonde, np.eye(len(exponents))).astype(np.float64, copy=False)
    return LagrangeElement(order, lattice, coefficients, exponents)
