"""Heat-kernel (mesh) Laplacians of Belkin, Sun & Wang (2008): ``heat`` and ``heat-voronoi``.

The operator of the paper,

``L_h f(p) = 1/(4π h²) Σ_t A(t)/3 Σ_{q ∈ V(t)} exp(−|p − q|²/(4h)) (f(q) − f(p))``,

is a weighted graph Laplacian once the sum over triangles is regrouped by
vertex: ``Σ_t A(t)/3 Σ_{q ∈ V(t)} g(q) = Σ_q A_q g(q)`` with ``A_q`` the
barycentric area of ``q`` (a third of the area of the triangles at ``q``).
So ``L_h f(p) = 1/(4π h²) Σ_q A_q k(p, q) (f(q) − f(p))`` and, multiplied by
``A_p``, it is symmetric: this module builds

* ``W_pq = A_p A_q exp(−d(p, q)²/(4h)) / (4π h²)`` for ``p ≠ q``,
* stiffness ``L = D − W`` with ``D_pp = Σ_q W_pq`` (symmetric, ``L·1 = 0``,
  positive semi-definite since every weight is positive),
* mass ``M = diag(A_p)``,

so that ``−M⁻¹ L f = L_h f`` exactly, with spmorph's sign: ``op.apply(f)``
approximates ``Δf`` (``2 − 6x²`` for ``x²`` on the unit sphere).
``heat-voronoi`` uses the mixed Voronoi area of Meyer et al. (2002) for
``A_p`` (in the weights and in the mass) instead of the barycentric one.

Pairs closer than ``cutoff · √h`` are found with a KD-tree
(:func:`spmorph.geometry.neighbors.radius_pairs`): time ``O(n log n + pairs)``
and memory ``O(pairs)``; no dense ``n × n`` array is ever formed.
"""

from __future__ import annotations

import logging
import math
from typing import Literal, get_args

import numpy as np
import scipy.sparse as sp

from .._optional import require
from .._typing import FloatArray, IntArray
from ..errors import OptionError, check_choice, check_positive, describe_indices
from ..geometry import TriMesh
from ..geometry.neighbors import radius_pairs
from ._registry import BOUNDARY, Option, dirichlet_vertices, register_operator
from .base import LaplaceOperator
from .cotan import mass_matrix_from_lengths

__all__ = [
    "HEAT_DISTANCES",
    "DEFAULT_CUTOFF",
    "DEFAULT_H_FACTOR",
    "DEFAULT_H_EXPONENT",
    "heat_operator_from_pairs",
    "default_h",
    "truncation_error",
    "heat_pairs",
    "heat_stiffness",
    "heat_laplacian",
    "heat_apply",
]

log = logging.getLogger(__name__)

HeatDistance = Literal["euclidean", "geodesic"]
HEAT_DISTANCES: tuple[str, ...] = get_args(HeatDistance)

#: Default neighbourhood radius in units of ``√h``: the kernel there is
#: ``exp(−c²/4) = 7.8e-7`` of its peak and the dropped share of the Laplacian,
#: ``(1 + c²/4) exp(−c²/4)``, is ``1.2e-5`` (see :func:`truncation_error`).
DEFAULT_CUTOFF = 7.5

#: The default rule ``h = C · ē^p · ℓ^(2 − p)`` (``ē`` the mean edge length, ``ℓ = √(area/4π)``
#: the radius of the sphere of the same area, so ``h`` scales as length²), ``C = 0.2``, ``p = 1``:
#: ``h = ē ℓ / 5``.  The accuracy study (docs/accuracy.md) fitted the optimal ``h`` of ``heat``
#: on unit spheres of 1,000 to 32,000 points as ``0.26 ē^1.03`` (random points) and
#: ``0.07 ē^0.81`` (Fibonacci points); ``h = 0.2 ē`` stays within 1.6x of the optimal
#: error on both.  ``p < 2``: the optimal ``h/ē²`` grows under refinement (from about 1–2 at
#: 1,000 points to 7–10 at 32,000), and at a fixed small ``h/ē²`` (0.25–1) the error grew
#: from 1,000 to 32,000 points, as the kernel's quadrature error does not shrink.
DEFAULT_H_FACTOR = 0.2
DEFAULT_H_EXPONENT = 1.0


def default_h(
    mesh: TriMesh, *, factor: float = DEFAULT_H_FACTOR, exponent: float = DEFAULT_H_EXPONENT
) -> float:
    """The default diffusion parameter ``h = factor · ē^exponent · ℓ^(2 − exponent)``.

    ``ē`` is the mean edge length and ``ℓ = √(A / 4π)`` the radius of the
    sphere with the mesh's area ``A`` (1 for a unit sphere), which makes
    ``h`` scale as a squared length.

    Parameters
    ----------
    mesh : TriMesh
    factor, exponent : float, optional

    Returns
    -------
    float

    Examples
    --------
    >>> import spmorph
    >>> mesh = spmorph.shapes.icosphere(3)
    >>> e = mesh.unique_edge_lengths.mean()
    >>> ell = np.sqrt(mesh.area / (4 * np.pi))
    >>> bool(np.isclose(default_h(mesh),
    ...                 DEFAULT_H_FACTOR * e**DEFAULT_H_EXPONENT * ell ** (2 - DEFAULT_H_EXPONENT)))
    True
    >>> bool(np.isclose(default_h(mesh.transformed(scale=3.0)), 9 * default_h(mesh)))
    True
    """
    e = np.asarray(mesh.unique_edge_lengths)
    if e.size == 0 or mesh.area <= 0:
        raise OptionError(
            "the heat Laplacian needs a mesh with edges and area (to set h from the mean edge length)"
        )
    ell = math.sqrt(mesh.area / (4.0 * math.pi))
    return float(factor) * float(e.mean()) ** float(exponent) * ell ** (2.0 - float(exponent))


def truncation_error(cutoff: float) -> tuple[float, float]:
    """Kernel value at the cutoff radius and the dropped share of the Laplacian, for ``cutoff = c``.

    Returns ``(exp(−c²/4), (1 + c²/4) exp(−c²/4))``.  The first is
    ``k(r)/k(0)`` at ``r = c√h``; the second is, for the planar Gaussian,
    ``∫_{|y| > c√h} |y|² k dy / ∫ |y|² k dy``: the relative error the cutoff
    adds to ``L_h f`` for a smooth ``f`` (whose second-order term is what the
    operator measures; the odd first-order term cancels by symmetry).

    Parameters
    ----------
    cutoff : float
        The cutoff radius in units of ``√h``.

    Returns
    -------
    kernel, share : float

    Examples
    --------
    >>> [float(f"{v:.2g}") for v in truncation_error(7.5)]
    [7.8e-07, 1.2e-05]
    """
    c2 = float(cutoff) ** 2 / 4.0
    return math.exp(-c2), (1.0 + c2) * math.exp(-c2)




def _geodesic_pairs(mesh: TriMesh, i: IntArray, j: IntArray) -> FloatArray:
    """Geodesic distances of the pairs ``(i, j)`` by the heat method (potpourri3d), averaged both ways."""
    pp3d = require("potpourri3d", "geodesic", purpose="geodesic distances in the heat Laplacian")
    V, F = np.asarray(mesh.vertices), np.asarray(mesh.faces)
    solver = pp3d.MeshHeatMethodDistanceSolver(V, F)
    n = mesh.n_vertices
    # pairs grouped by their first and by their second vertex, so each source's solve fills its slice
    by_i = np.argsort(i, kind="stable")
    by_j = np.argsort(j, kind="stable")
    start_i = np.searchsorted(i[by_i], np.arange(n + 1))
    start_j = np.searchsorted(j[by_j], np.arange(n + 1))
    from_i = np.empty(i.size)
    from_j = np.empty(i.size)
    for p in range(n):
        a, b = start_i[p], start_i[p + 1]
        c, d = start_j[p], start_j[p + 1]
        if a == b and c == d:
            continue
        dist = np.asarray(solver.compute_distance(p), dtype=np.float64)
        sel = by_i[a:b]
        from_i[sel] = dist[j[sel]]
        sel = by_j[c:d]
        from_j[sel] = dist[i[sel]]
    return 0.5 * (from_i + from_j)


def heat_pairs(
    mesh: TriMesh, h: float, *, cutoff: float = DEFAULT_CUTOFF, distance: HeatDistance = "euclidean",
) -> tuple[IntArray, IntArray, FloatArray]:
    """The vertex pairs ``p < q`` closer than ``cutoff · √h`` and their distances.

    ``d(p, q)`` is Euclidean (KD-tree) or
    geodesic (heat method, Crane et al. 2013, through potpourri3d: one solve
    per vertex, so ``O(n²)`` time; meant for meshes up to some 10⁴ vertices).
    Geodesic pairs are searched among the Euclidean ones (a geodesic is never
    shorter than the chord).

    Parameters
    ----------
    mesh : TriMesh
    h : float
    cutoff : float, optional
    distance : {"euclidean", "geodesic"}, optional

    Returns
    -------
    p, q : (k,) ndarray of int64
    distance : (k,) ndarray of float64
    """
    check_choice("distance", distance, HEAT_DISTANCES)
    radius = cutoff * math.sqrt(h)
    i, j, d = radius_pairs(
        np.asarray(mesh.vertices),
        radius,
        what=f"the neighbour pairs of the heat Laplacian with h={h:.3g} and cutoff={cutoff:g}",
        hint="pass a smaller h or cutoff",
    )
    if distance == "geodesic":
        d = _geodesic_pairs(mesh, i, j)
        keep = d < radius
        i, j, d = i[keep], j[keep], d[keep]
    return i, j, d


def heat_stiffness(i: IntArray, j: IntArray, w: FloatArray, n: int) -> sp.csr_array:
    """``L = D − W`` from the upper-triangle pairs ``(i, j)`` and weights ``w``: symmetric, rows sum to 0.

    Parameters
    ----------
    i, j : (p,) array of int
        The pairs, ``i < j``.
    w : (p,) array of float
        Their weights.
    n : int

    Returns
    -------
    (n, n) scipy.sparse.csr_array

    Examples
    --------
    >>> heat_stiffness(np.array([0, 1]), np.array([1, 2]), np.array([2.0, 3.0]), 3).toarray()
    array([[ 2., -2.,  0.],
           [-2.,  5., -3.],
           [ 0., -3.,  3.]])
    """
    diag = np.bincount(i, weights=w, minlength=n) + np.bincount(j, weights=w, minlength=n)
    rows = np.concatenate([i, j, np.arange(n, dtype=np.int64)])
    cols = np.concatenate([j, i, np.arange(n, dtype=np.int64)])
    data = np.concatenate([-w, -w, diag])
    L = sp.csr_array(sp.coo_array((data, (rows, cols)), shape=(n, n)))
    L.sort_indices()
    return L


def heat_laplacian(
    mesh: TriMesh, *, h: float | None = None, cutoff: float = DEFAULT_CUTOFF,
    distance: HeatDistance = "euclidean", areas: Literal["barycentric", "mixed"] = "barycentric",
    boundary: str = "neumann",
) -> LaplaceOperator:
    """The heat-kernel Laplacian of Belkin, Sun & Wang (2008) as a symmetric stiffness and a diagonal mass.

    Parameters
    ----------
    mesh : TriMesh
    h : float, optional
        The diffusion parameter (the kernel is ``exp(−d²/(4h))``, of width
        ``√(2h)``); default :func:`default_h`, ``h = 0.2 ē ℓ`` with ``ē``
        the mean edge length and ``ℓ = √(area/4π)`` (1 on a unit sphere).
    cutoff : float, default :data:`DEFAULT_CUTOFF` (7.5)
        Neighbourhood radius ``r = cutoff · √h``; the kernel at ``r`` is
        ``exp(−cutoff²/4)`` of its peak, the relative truncation error of
        ``L_h f`` about ``(1 + cutoff²/4) exp(−cutoff²/4)`` (``1.2e-5`` at 7.5;
        :func:`truncation_error`).  A vertex has about
        ``π cutoff² h / a`` neighbours, ``a`` the area per vertex.
    distance : {"euclidean", "geodesic"}
        ``d(p, q)`` in the kernel; ``"geodesic"`` needs ``potpourri3d``
        (``pip install "spmorph[geodesic]"``) and costs one heat-method solve
        per vertex.
    areas : {"barycentric", "mixed"}
        ``A_p``: a third of the incident triangle areas (``heat``, the paper's
        operator) or the mixed Voronoi area of Meyer et al. (``heat-voronoi``).
    boundary : {"neumann", "dirichlet"}
        ``"dirichlet"`` holds the boundary vertices at zero.

    Returns
    -------
    LaplaceOperator
        ``L = D − W``, ``W_pq = A_p A_q exp(−d(p,q)²/(4h)) / (4π h²)``,
        ``M = diag(A_p)``; ``op.apply(f) = −M⁻¹ L f`` equals the paper's
        ``L_h f`` (which approximates ``Δf``, negative semi-definite).

    Notes
    -----
    Regrouping the paper's sum over triangles by vertex gives
    ``L_h f(p) = 1/(4πh²) Σ_q A_q e^{−|p−q|²/4h} (f(q) − f(p))`` with ``A_q``
    the barycentric area; multiplying row ``p`` by ``A_p`` makes it symmetric
    (``A_p A_q`` is), which is the stiffness here.  ``L`` is a graph Laplacian
    with positive weights, so it is symmetric positive semi-definite with
    ``L·1 = 0`` for any ``h``; unlike cotan it has no negative weights, and
    its error has a bias that grows with ``h`` and a quadrature error that
    grows as ``h`` shrinks below the mesh spacing.  libigl has no such
    operator; its ``cotmatrix`` sign is ``−L``.

    References
    ----------
    M. Belkin, J. Sun and Y. Wang, "Discrete Laplace operator on meshed
    surfaces", Proc. 24th Symposium on Computational Geometry (SoCG), 2008.
    M. Meyer, M. Desbrun, P. Schröder and A. H. Barr, "Discrete
    differential-geometry operators for triangulated 2-manifolds", 2002
    (mixed area, for ``heat-voronoi``).
    K. Crane, C. Weischedel and M. Wardetzky, "Geodesics in heat", ACM
    Transactions on Graphics 32(5), 2013 (the heat method, for geodesics).

    Examples
    --------
    >>> import spmorph
    >>> mesh = spmorph.shapes.icosphere(4)
    >>> op = spmorph.laplacian(mesh, "heat")
    >>> L, M = op
    >>> bool(abs(L - L.T).max() == 0 and abs(L @ np.ones(mesh.n_vertices)).max() < 1e-9)
    True
    >>> x = mesh.vertices[:, 0]
    >>> err = op.apply(x**2) - (2 - 6 * x**2)
    >>> bool(np.linalg.norm(err) / np.linalg.norm(2 - 6 * x**2) < 0.05)
    True
    """
    check_choice("areas", areas, ("barycentric", "mixed"))
    check_choice("distance", distance, HEAT_DISTANCES)
    h_value = default_h(mesh) if h is None else check_positive("h", h)
    c = check_positive("cutoff", cutoff)
    dirichlet = dirichlet_vertices(mesh, boundary)
    n = mesh.n_vertices
    M = mass_matrix_from_lengths(np.asarray(mesh.faces), np.asarray(mesh.edge_lengths), n, areas,
                                 topology=mesh.edge_topology)
    i, j, d = heat_pairs(mesh, h_value, cutoff=c, distance=distance)  # type: ignore[arg-type]
    log.debug(
        "heat Laplacian: n=%d, h=%.3g, radius=%.3g, %d pairs", n, h_value, c * math.sqrt(h_value), i.size
    )
    op = heat_operator_from_pairs(
        M,
        i,
        j,
        d,
        h_value,
        cutoff=c,
        areas=areas,
        parameters={"distance": distance, "boundary": boundary},
        dirichlet=dirichlet,
    )
    _refuse_uncoupled(mesh, op, i, j, h_value, c, h is None)
    return op


def _refuse_uncoupled(mesh: TriMesh, op: LaplaceOperator, i: IntArray, j: IntArray, h: float, cutoff: float,
                      default: bool) -> None:
    """Refuse a heat operator that couples a vertex to no other: zero there, it has a false eigenvalue 0.

    That happens when ``cutoff · √h`` is below the mesh spacing at a vertex
    (no neighbour in range), or when ``h`` is so large that every weight
    ``A_p A_q / h²`` underflows.
    """
    lonely = np.flatnonzero(op.stiffness.diagonal() <= 0)
    if lonely.size == 0:
        return
    n = mesh.n_vertices
    no_pair = lonely[(np.bincount(i, minlength=n) + np.bincount(j, minlength=n))[lonely] == 0]
    where = f"h={h:.3g}, cutoff={cutoff:g}" + (" (the default h)" if default else "")
    suggestion = f"the default h for this mesh is {default_h(mesh):.3g}" if not default else "pass a larger h"
    if no_pair.size:
        raise OptionError(
            f"the heat Laplacian with {where} couples {describe_indices(no_pair)} vertices to no other "
            "vertex: "
            f"none lies within cutoff*sqrt(h) = {cutoff * math.sqrt(h):.3g} of them (the mean edge length is "
            f"{float(np.mean(mesh.unique_edge_lengths)):.3g}), so the operator is zero there; pass a larger "
            "h or "
            f"cutoff ({suggestion})"
        )
    raise OptionError(
        f"the heat Laplacian with {where} gives {describe_indices(lonely)} vertices weights that underflow "
        "to zero "
        "(A_p A_q / h^2 below floating-point range), so the operator is zero there; pass a smaller h "
        f"({suggestion})"
    )


def heat_operator_from_pairs(
    mass: sp.csr_array, i: IntArray, j: IntArray, distances: FloatArray, h: float, *,
    cutoff: float = DEFAULT_CUTOFF, areas: str = "barycentric", parameters: dict[str, object] | None = None,
    dirichlet: IntArray | None = None,
) -> LaplaceOperator:
    """The heat Laplacian from precomputed pairs ``i < j`` and distances (those ``>= cutoff·√h`` dropped).

    Lets one neighbour search at the largest radius serve several ``h``
    (the accuracy study does this); ``mass`` is the diagonal ``diag(A_p)``.

    Parameters
    ----------
    mass : (n, n) scipy.sparse.csr_array
        The diagonal vertex areas ``A_p``.
    i, j : (p,) array of int
        The pairs, ``i < j``.
    distances : (p,) array of float
    h : float
        The diffusion parameter, > 0.
    cutoff : float, optional
        Pairs at or beyond ``cutoff · √h`` are dropped.
    areas : {"barycentric", "mixed"}, optional
        Which areas ``mass`` holds, for the operator's parameters.
    parameters : dict, optional
        More entries for the operator's parameters.
    dirichlet : (b,) array of int, optional
        Vertices held at zero.

    Returns
    -------
    LaplaceOperator
    """
    keep = distances < cutoff * math.sqrt(h)
    if not keep.all():
        i, j, distances = i[keep], j[keep], distances[keep]
    A = mass.diagonal() / h  # A_p A_q / h² as (A_p/h)(A_q/h): no overflow or underflow at any scale
    z = distances / (2.0 * math.sqrt(h))
    w = A[i] * A[j] * np.exp(-(z * z)) / (4.0 * math.pi)
    L = heat_stiffness(i, j, w, A.size)
    name = "heat" if areas == "barycentric" else "heat-voronoi"
    params = {"h": float(h), "cutoff": float(cutoff), **(parameters or {})}
    return LaplaceOperator(L, mass, name, params, dirichlet=dirichlet)


_OPTIONS = (
    Option.number(
        "h",
        None,
        "the diffusion parameter: the kernel is exp(-d^2/4h), of width sqrt(2h)",
        minimum=0.0,
        strict=True,
        examples=(0.005, 0.05),
        default_doc=f"default_h: {DEFAULT_H_FACTOR:g} * e^{DEFAULT_H_EXPONENT:g} * "
                    f"l^{2 - DEFAULT_H_EXPONENT:g} "
        "with e the mean edge length and l = sqrt(area/4 pi)",
    ),
    Option.number(
        "cutoff",
        DEFAULT_CUTOFF,
        "neighbour radius in units of sqrt(h); the kernel there is exp(-cutoff^2/4) of its peak",
        minimum=0.0,
        strict=True,
        examples=(3.0, 10.0),
    ),
    Option.choice(
        "distance",
        HEAT_DISTANCES,
        "euclidean",
        "d(p, q) in the kernel; geodesic: the heat method through potpourri3d (one solve per vertex)",
    ),
    BOUNDARY,
)


@register_operator(
    "heat",
    summary="heat-kernel mesh Laplacian, barycentric vertex areas",
    reference="Belkin, Sun & Wang 2008, Discrete Laplace operator on meshed surfaces",
    options=_OPTIONS,
)
def _heat(
    mesh: TriMesh, *, h: float | None, cutoff: float, distance: HeatDistance, boundary: str
) -> LaplaceOperator:
    return heat_laplacian(mesh, h=h, cutoff=cutoff, distance=distance, areas="barycentric", boundary=boundary)


@register_operator(
    "heat-voronoi",
    summary="heat-kernel mesh Laplacian, mixed Voronoi vertex areas",
    reference="Belkin, Sun & Wang 2008; mixed areas of Meyer, Desbrun, Schröder & Barr 2002",
    options=_OPTIONS,
)
def _heat_voronoi(mesh: TriMesh, *, h: float | None, cutoff: float, distance: HeatDistance,
                  boundary: str) -> LaplaceOperator:
    return heat_laplacian(mesh, h=h, cutoff=cutoff, distance=distance, areas="mixed", boundary=boundary)


def heat_apply(
    mesh: TriMesh, f: FloatArray, h_values: FloatArray | list[float], *, areas: FloatArray,
    cutoff: float = DEFAULT_CUTOFF, chunk_pairs: int = 4_000_000,
) -> FloatArray:
    """``L_h f`` for several ``h`` and vertex areas at once, without assembling a matrix.

    Computes the paper's ``L_h f(p) = 1/(4πh²) Σ_q A_q exp(−|p−q|²/4h) (f(q) − f(p))``
    (which equals ``−M⁻¹ L f`` of :func:`heat_laplacian` with the same
    areas) as ``(K(A∘f) − f ∘ K A) / (4πh²)`` with ``K`` the truncated kernel.
    One KD-tree search at the largest radius serves every ``h`` and every
    set of areas, in blocks of rows of about ``chunk_pairs`` pairs, so memory
    stays ``O(n + chunk_pairs)`` however large the neighbourhoods (the
    accuracy study sweeps ``h`` up to thousands of neighbours this way).

    Parameters
    ----------
    mesh : TriMesh
    f : (n,) or (n, k) ndarray of float64
    h_values : sequence of float
        Diffusion parameters, each > 0.
    areas : (n,) or (n, a) ndarray of float64
        ``A_q``: barycentric (``heat``) or mixed (``heat-voronoi``) vertex
        areas; several as columns.
    cutoff : float
        Neighbourhood radius in units of ``√h``, as in :func:`heat_laplacian`.
    chunk_pairs : int, optional
        About how many pairs each block of rows holds.

    Returns
    -------
    (len(h_values), a, n, k) ndarray of float64
        ``a = 1`` for one set of areas, ``k = 1`` for a vector ``f``.

    Examples
    --------
    >>> import spmorph
    >>> mesh = spmorph.shapes.icosphere(3)
    >>> op = spmorph.laplacian(mesh, "heat", h=0.02)
    >>> x2 = mesh.vertices[:, 0] ** 2
    >>> out = heat_apply(mesh, x2, [0.01, 0.02], areas=op.mass.diagonal())
    >>> out.shape, bool(np.allclose(out[1, 0, :, 0], op.apply(x2)))
    ((2, 1, 642, 1), True)
    """
    from scipy.spatial import cKDTree

    hs = np.array([check_positive("h", v) for v in np.atleast_1d(np.asarray(h_values, dtype=np.float64))])
    c = check_positive("cutoff", cutoff)
    V = np.asarray(mesh.vertices)
    n = V.shape[0]
    F = np.asarray(f, dtype=np.float64).reshape(n, -1)
    A = np.asarray(areas, dtype=np.float64).reshape(n, -1)
    na, nf = A.shape[1], F.shape[1]
    # the columns K is applied to: A∘f_1 .. A∘f_k, A, for each set of areas
    G = np.concatenate([np.concatenate([A[:, [a]] * F, A[:, [a]]], axis=1) for a in range(na)], axis=1)
    radius = c * math.sqrt(float(hs.max()))
    tree = cKDTree(V)
    KG = np.zeros((hs.size, n, G.shape[1]))
    per_row = max(1.0, math.pi * radius * radius / max(float(mesh.area) / n, 1e-300))
    step = max(1, int(chunk_pairs / per_row))
    for start in range(0, n, step):
        stop = min(n, start + step)
        recs = cKDTree(V[start:stop]).sparse_distance_matrix(
            tree, np.nextafter(radius, 0.0), output_type="ndarray"
        )
        p = recs["i"].astype(np.int64)
        q = recs["j"].astype(np.int64)
        d2 = recs["v"] ** 2
        for k, h in enumerate(hs):
            sel = np.flatnonzero(d2 < c * c * h)
            ps, qs = p[sel], q[sel]
            w = np.exp(d2[sel] * (-0.25 / h))
            Gq = G[qs]
            for col in range(G.shape[1]):
                KG[k, start:stop, col] = np.bincount(ps, weights=w * Gq[:, col], minlength=stop - start)
    out = np.empty((hs.size, na, n, nf))
    for a in range(na):
        block = KG[:, :, a * (nf + 1):(a + 1) * (nf + 1)]
        out[:, a] = block[:, :, :nf] - F[None] * block[:, :, nf:]
    return out / (4.0 * math.pi * hs * hs)[:, None, None, None]
