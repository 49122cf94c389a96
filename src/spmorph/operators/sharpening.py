"""The five Laplace–Beltrami discretizations compared for mesh colour sharpening.

Afrose & Shen (2016) sharpen per-vertex colours with five discretizations of
the Laplace–Beltrami operator on the 1-ring of each vertex.  All five are
written here on the ``(m, 3)`` per-face quantities of
:mod:`spmorph.operators.cotan` (corner convention of
:mod:`spmorph.geometry.measures`: ``lengths[f, c]`` is the edge opposite
corner ``c``) and assembled without any Python loop over vertices or faces.

======== ============================================================== ======================================
method   ``Δf(vᵢ)`` (analytic sign: negative at a local maximum)        returns
======== ============================================================== ======================================
pinkall  ``½ Σⱼ (cot αᵢⱼ + cot βᵢⱼ)(fⱼ − fᵢ)``                          ``LaplaceOperator``, ``M = I``
meyer    ``1/(2 A_mixed(i)) Σⱼ (cot αᵢⱼ + cot βᵢⱼ)(fⱼ − fᵢ)``           ``LaplaceOperator``, ``M`` mixed
mayer    ``1/A₁(i) Σⱼ (|v_a − vⱼ| + |v_b − vⱼ|)/(2|vᵢ − vⱼ|)(fⱼ − fᵢ)`` :class:`ApplyOnlyOperator`
desbrun1 ``Σⱼ (cot αᵢⱼ + cot βᵢⱼ)(fⱼ − fᵢ) / Σⱼ (cot αᵢⱼ + cot βᵢⱼ)``   ``LaplaceOperator``, ``M = diag L``
desbrun2 ``3/A₁(i) Σⱼ ½(cot αᵢⱼ + cot βᵢⱼ)(fⱼ − fᵢ)``                   ``LaplaceOperator``, ``M`` barycentric
======== ============================================================== ======================================

``αᵢⱼ, βᵢⱼ`` are the angles opposite edge ``ij``; ``v_a, v_b`` the vertices
opposite it (one of them on a boundary edge); ``A₁(i)`` is the area of the
1-ring (all faces around ``vᵢ``).  The symmetric ones are
``Δf = −M⁻¹ L f`` with the cotangent stiffness ``L`` (docs/conventions.md).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from functools import cached_property
from types import MappingProxyType
from typing import Literal

import numpy as np
import scipy.sparse as sp

from .._typing import DegeneratePolicy, Faces, FloatArray
from ..errors import ArrayShapeError, MeshError, describe_indices
from ..geometry import TriMesh
from ..geometry.topology import EdgeTopology
from ._assembly import diagonal
from ._registry import DEGENERATE, Option, register_operator
from .base import LaplaceOperator
from .cotan import FaceTerms, _mass, _stiffness, face_terms, prepare_lengths

__all__ = [
    "SHARPENING_METHODS",
    "AREA_NORMALIZED",
    "Differences",
    "MEYER_AREAS",
    "ApplyOnlyOperator",
    "mayer_weights",
    "one_ring_areas",
]

#: The five discretizations of Afrose & Shen (2016), in the paper's order.
SHARPENING_METHODS: tuple[str, ...] = ("pinkall", "meyer", "mayer", "desbrun1", "desbrun2")
#: Whether a method divides by an area (so ``Δf`` has units 1/length²) or is dimensionless.
AREA_NORMALIZED: Mapping[str, bool] = MappingProxyType(
    {"pinkall": False, "meyer": True, "mayer": True, "desbrun1": False, "desbrun2": True}
)
Differences = Literal["signed", "absolute"]
DIFFERENCES: tuple[str, ...] = ("signed", "absolute")
MeyerArea = Literal["mixed", "voronoi"]
#: The vertex areas of the ``meyer`` method: the mixed area (default) or the paper's pure Voronoi area.
MEYER_AREAS: tuple[str, ...] = ("mixed", "voronoi")



@dataclass(frozen=True, eq=False)
class ApplyOnlyOperator:
    """A 1-ring Laplacian with no ``(L, M)`` form: it exposes :meth:`apply` only.

    ``Δf(vᵢ) = sᵢ Σⱼ wᵢⱼ (fⱼ − fᵢ)`` (``linear=True``) or
    ``sᵢ Σⱼ wᵢⱼ |fⱼ − fᵢ|`` (``linear=False``), with per-vertex scale ``sᵢ``
    (one over an area) and weights ``wᵢⱼ`` (Mayer's are positive; the
    cotangent weights of the absolute form are negative across an edge
    whose two opposite angles sum to more than π).

    Parameters
    ----------
    weights : (n, n) csr_array
        ``wᵢⱼ`` in row ``i`` (zero diagonal); not symmetric in general.
    scale : (n,) ndarray of float64
        ``sᵢ``.
    name : str
        The method name (``"mayer"`` or ``"desbrun2"``).
    parameters : mapping
        The options it was built with.
    linear : bool
        False for the absolute-difference form, which is not linear in ``f``.
    reason : str
        Why there is no ``LaplaceOperator`` for it.
    area : float
        The surface area of the mesh it was built on (NaN if not given).

    Notes
    -----
    A symmetric pencil ``L φ = λ M φ`` needs ``M⁻¹ L`` with ``L`` symmetric;
    Mayer's weights ``wᵢⱼ ≠ wⱼᵢ`` (they use the link edges at ``vⱼ``) and
    the printed Desbrun-2 form ``Σ w |fⱼ − fᵢ|`` is not linear, so neither has
    a stiffness/mass pair, a spectrum, or ``L, M = op``.
    """

    weights: sp.csr_array
    scale: FloatArray
    name: str
    parameters: Mapping[str, object] = field(default_factory=dict)
    linear: bool = True
    reason: str = ""
    area: float = float("nan")

    def __post_init__(self) -> None:
        W = sp.csr_array(self.weights, dtype=np.float64)
        n = W.shape[0]
        s = np.asarray(self.scale, dtype=np.float64)
        if W.shape != (n, n) or s.shape != (n,):
            raise ArrayShapeError(f"weights must be (n, n) and scale (n,); got {W.shape} and {s.shape}")
        object.__setattr__(self, "weights", W)
        object.__setattr__(self, "scale", s)
        object.__setattr__(self, "parameters", MappingProxyType(dict(self.parameters)))

    def __repr__(self) -> str:
        params = ", ".join(f"{k}={v!r}" for k, v in self.parameters.items())
        extra = ", " + params if params else ""
        return f"ApplyOnlyOperator({self.name!r}, n={self.n}{extra}, linear={self.linear})"

    @property
    def n(self) -> int:
        """Number of vertices."""
        return int(self.weights.shape[0])

    @cached_property
    def _rows(self) -> np.ndarray:
        return np.repeat(np.arange(self.n, dtype=np.int64), np.diff(self.weights.indptr))

    @cached_property
    def _row_sums(self) -> np.ndarray:
        return np.asarray(self.weights.sum(axis=1)).ravel()

    def apply(self, f: FloatArray) -> FloatArray:
        """``Δf`` for ``f`` of shape ``(n,)`` or ``(n, k)`` (each column separately).

        Parameters
        ----------
        f : (n,) or (n, k) array_like of float
            Values at the vertices, one column per field.

        Returns
        -------
        (n,) or (n, k) ndarray of float64
            The operator applied to each column.

        Raises
        ------
        ArrayShapeError
            ``f`` does not have one row per vertex.
        """
        f = np.asarray(f, dtype=np.float64)
        if f.ndim not in (1, 2) or f.shape[0] != self.n:
            raise ArrayShapeError(f"f must have {self.n} rows (one per vertex); got shape {f.shape}")
        s = self.scale if f.ndim == 1 else self.scale[:, None]
        if self.linear:
            rs = self._row_sums if f.ndim == 1 else self._row_sums[:, None]
            return s * (self.weights @ f - rs * f)
        W = self.weights
        d = np.abs(f[W.indices] - f[self._rows])
        d *= W.data if f.ndim == 1 else W.data[:, None]
        out = np.zeros_like(f)
        _row_reduce(W.indptr, d, out)
        return s * out


def _row_reduce(indptr: np.ndarray, values: np.ndarray, out: np.ndarray) -> None:
    """``out[i] = Σ values[indptr[i]:indptr[i+1]]`` (rows may be empty)."""
    nonempty = np.flatnonzero(np.diff(indptr) > 0)
    if nonempty.size:
        out[nonempty] = np.add.reduceat(values, indptr[nonempty], axis=0)


def _terms(mesh: TriMesh, degenerate: DegeneratePolicy) -> tuple[Faces, FaceTerms]:
    faces = np.asarray(mesh.faces)
    lengths = prepare_lengths(np.asarray(mesh.edge_lengths), degenerate)
    return faces, face_terms(lengths, degenerate=degenerate, faces=faces)


def one_ring_areas(faces: Faces, areas: FloatArray, n: int) -> FloatArray:
    """``A₁(i)``: the summed area of the faces around each vertex (three times the barycentric area).

    Parameters
    ----------
    faces : (m, 3) ndarray of int
        Triangles.
    areas : (m,) ndarray of float
        Their areas.
    n : int
        The number of vertices.

    Returns
    -------
    (n,) ndarray of float64
    """
    return np.bincount(faces.ravel(), weights=np.repeat(areas, 3), minlength=n).astype(np.float64, copy=False)


def _positive_scale(area: FloatArray, what: str) -> FloatArray:
    bad = np.flatnonzero(area <= 0)
    if bad.size:
        raise MeshError(
            f"{describe_indices(bad)} vertices have no {what} (they are in no face), so the operator divides "
            "by zero there; drop unreferenced vertices with spmorph.geometry.clean(mesh)",
            vertices=bad,
        )
    return 1.0 / area


def mayer_weights(faces: Faces, lengths: FloatArray, topology: EdgeTopology) -> sp.csr_array:
    """Mayer's 1-ring weights ``wᵢⱼ = (|v_a − vⱼ| + |v_b − vⱼ|) / (2 |vᵢ − vⱼ|)`` as an ``(n, n)`` CSR array.

    Each face ``(i, j, k)`` adds half its link edge ``|vⱼ − v_k|`` (the edge
    opposite ``i``) to each end: ``|vⱼ − v_k| / (2 |vᵢ − vⱼ|)`` to ``wᵢⱼ`` and
    ``|vⱼ − v_k| / (2 |vᵢ − v_k|)`` to ``wᵢₖ``.  Row ``i`` holds ``wᵢⱼ``; the
    diagonal is stored as zero.  Not symmetric.

    Parameters
    ----------
    faces : (m, 3) ndarray of int64
    lengths : (m, 3) ndarray of float64
        Length of the edge opposite each corner; all must be positive.
    topology : EdgeTopology
        The mesh's edges (``TriMesh.edge_topology``).

    Returns
    -------
    (n, n) scipy.sparse.csr_array
        ``wᵢⱼ`` in row ``i``, a zero diagonal.

    References
    ----------
    U. F. Mayer, "Numerical solutions for the surface diffusion flow in three
    space dimensions", Computational and Applied Mathematics 20(3), 2001;
    as written by G. Xu, "Discrete Laplace–Beltrami operators and their
    convergence", CAGD 21, 2004.

    Examples
    --------
    >>> from spmorph.geometry.topology import edge_topology
    >>> F = np.array([[0, 1, 2]])
    >>> W = mayer_weights(F, np.array([[5.0, 4.0, 3.0]]), edge_topology(F, 3))
    >>> W.toarray()   # row 0: half the link edge 5 over the spokes 3 (to 1) and 4 (to 2)
    array([[0.        , 0.83333333, 0.625     ],
           [0.66666667, 0.        , 0.4       ],
           [0.375     , 0.3       , 0.        ]])
    """
    L = np.asarray(lengths, dtype=np.float64)
    bad = np.flatnonzero((L <= 0).any(axis=1))
    if bad.size:
        raise MeshError(
            f"{describe_indices(bad)} faces have a zero-length edge, so Mayer's weights (which divide by "
            "the edge length) are infinite; merge the duplicate vertices with spmorph.geometry.clean(mesh) "
            "or pass degenerate='mollify'",
            faces=bad,
            vertices=np.unique(faces[bad]),
        )
    n, e = topology.n_vertices, topology.edges.shape[0]
    fe = topology.face_edges
    # corner c at vertex i = faces[:, c]; c1, c2 the next corners.  The spoke i–c1 is the edge
    # opposite c2, the spoke i–c2 the edge opposite c1; the link edge is opposite c itself.
    tails, edge_ids, values = [], [], []
    for c in range(3):
        c1, c2 = (c + 1) % 3, (c + 2) % 3
        half_link = 0.5 * L[:, c]
        tails += [faces[:, c], faces[:, c]]
        edge_ids += [fe[:, c2], fe[:, c1]]
        values += [half_link / L[:, c2], half_link / L[:, c1]]
    tail = np.concatenate(tails)
    eid = np.concatenate(edge_ids)
    # direction 0: from the edge's lower vertex to its higher one
    backward = (tail != topology.edges[eid, 0]).astype(np.int64)
    w = np.bincount(2 * eid + backward, weights=np.concatenate(values), minlength=2 * e).reshape(e, 2)
    p = topology.laplacian_pattern  # row lo holds lo→hi at p.upper, row hi holds hi→lo at p.lower
    w[p.loops] = 0.0  # a loop edge (a face repeating a vertex) weighs f_i - f_i = 0
    data = np.zeros(p.indices.size)
    data[p.upper] = w[:, 0]
    data[p.lower] = w[:, 1]
    W = sp.csr_array((data, p.indices, p.indptr), shape=(n, n))
    W.has_sorted_indices = True
    return W


def _cot_weights(mesh: TriMesh, terms: FaceTerms) -> sp.csr_array:
    """The symmetric weights ``½(cot α + cot β)`` as a CSR array with zero diagonal (the absolute form)."""
    L = _stiffness(np.asarray(mesh.faces), terms, mesh.n_vertices, mesh.edge_topology)
    W = -L
    W.data[mesh.edge_topology.laplacian_pattern.diagonal] = 0.0
    return W


@register_operator(
    "pinkall",
    summary="cotangent weights with constant mass M = I (sharpening variant)",
    reference="Pinkall & Polthier 1993; compared for colour sharpening by Afrose & Shen 2016",
    options=(DEGENERATE,),
    manifold=True,
)
def _pinkall(mesh: TriMesh, *, degenerate: DegeneratePolicy) -> LaplaceOperator:
    """Pinkall & Polthier: ``Δf(vᵢ) = ½ Σⱼ (cot αᵢⱼ + cot βᵢⱼ)(fⱼ − fᵢ)``, i.e. ``L`` with ``M = I``.

    No area: ``Δf`` is dimensionless (it does not converge to the smooth
    Laplace–Beltrami operator under refinement; it is its integral over a
    vertex cell).

    References
    ----------
    U. Pinkall and K. Polthier, "Computing discrete minimal surfaces and
    their conjugates", Experimental Mathematics 2(1), 1993.
    Z. Afrose and Y. Shen, "Mesh color sharpening", Advances in Engineering
    Software 91, 2016.

    Examples
    --------
    >>> import spmorph
    >>> op = spmorph.laplacian(spmorph.shapes.icosphere(2), "pinkall")
    >>> op.total_mass == op.n
    True
    """
    faces, terms = _terms(mesh, degenerate)
    L = _stiffness(faces, terms, mesh.n_vertices, mesh.edge_topology)
    return LaplaceOperator(L, diagonal(np.ones(mesh.n_vertices)), "pinkall", {"degenerate": degenerate})


@register_operator(
    "meyer",
    summary="cotangent weights over the mixed Voronoi area (sharpening variant); area=voronoi gives the "
    "paper's printed pure Voronoi area",
    reference="Meyer, Desbrun, Schröder & Barr 2002; Afrose & Shen 2016",
    options=(Option.choice("area", MEYER_AREAS, "mixed", "voronoi: the pure circumcentric area "
                           "(1/8) Σ (cot α + cot β)|vᵢ − vⱼ|² as Afrose & Shen print it (Eq. 9); it fails "
                           "where obtuse triangles leave a vertex no positive area"), DEGENERATE),
    manifold=True,
)
def _meyer(mesh: TriMesh, *, area: MeyerArea, degenerate: DegeneratePolicy) -> LaplaceOperator:
    """Meyer et al.: ``Δf(vᵢ) = 1/(2 A(i)) Σⱼ (cot αᵢⱼ + cot βᵢⱼ)(fⱼ − fᵢ)``.

    ``area="mixed"`` (the default) is the same operator as
    ``spmorph.laplacian(mesh, "cotan", mass="mixed")``: Voronoi cells for
    non-obtuse triangles; an obtuse triangle gives half its area to the
    obtuse vertex and a quarter to each other one.  ``area="voronoi"`` is
    the area Afrose & Shen print (their Eq. 9),
    ``A(i) = (1/8) Σⱼ (cot αᵢⱼ + cot βᵢⱼ) |vᵢ − vⱼ|²``, the circumcentric
    cell.  The mixed area stays the default because the circumcentric one
    is not a partition of the surface where triangles are obtuse: an obtuse
    triangle's circumcentre lies outside it, so its corners get areas that
    do not add up to its own and can be negative, and a vertex among obtuse
    triangles can end with no positive area at all (a :class:`MeshError`
    here).  Meyer et al. introduced the mixed area for exactly this reason,
    and the paper itself notes that its formula fails on obtuse triangles.
    On meshes without obtuse triangles the two coincide.

    References
    ----------
    M. Meyer, M. Desbrun, P. Schröder and A. H. Barr, "Discrete
    differential-geometry operators for triangulated 2-manifolds",
    Visualization and Mathematics III, 2003 (2002 preprint).
    Z. Afrose and Y. Shen, "Mesh color sharpening", 2016.

    Examples
    --------
    >>> import spmorph
    >>> op = spmorph.laplacian(spmorph.shapes.icosphere(3), "meyer")
    >>> bool(abs(op.total_mass - spmorph.shapes.icosphere(3).area) < 1e-12)
    True
    """
    faces, terms = _terms(mesh, degenerate)
    n, topo = mesh.n_vertices, mesh.edge_topology
    L = _stiffness(faces, terms, n, topo)
    return LaplaceOperator(L, _mass(faces, terms, n, area, topo), "meyer",
                           {"area": area, "degenerate": degenerate})


@register_operator(
    "desbrun1",
    summary="normalized cotangent weights: M = diag(L), weights summing to one (sharpening variant)",
    reference="Desbrun, Meyer, Schröder & Barr 1999; Afrose & Shen 2016",
    options=(DEGENERATE,),
    manifold=True,
)
def _desbrun1(mesh: TriMesh, *, degenerate: DegeneratePolicy) -> LaplaceOperator:
    """Desbrun et al., normalized: ``Δf(vᵢ) = Σⱼ (cot αᵢⱼ + cot βᵢⱼ)(fⱼ − fᵢ) / Σⱼ (cot αᵢⱼ + cot βᵢⱼ)``.

    The cotangent stiffness ``L`` with the mass ``M = diag(L)`` (as the Tutte
    Laplacian is ``D − A`` with ``M = D``): ``−M⁻¹ L f`` is the normalized
    form.  ``M`` is positive on every vertex of a non-degenerate face,
    because each face adds ``½(cot β + cot γ) = sin α / (2 sin β sin γ) > 0``
    to the vertex at its angle ``α``.  ``Δf`` is dimensionless, and
    ``1ᵀ M 1`` is not an area.

    References
    ----------
    M. Desbrun, M. Meyer, P. Schröder and A. H. Barr, "Implicit fairing of
    irregular meshes using diffusion and curvature flow", SIGGRAPH 1999
    (the normalized curvature-flow weights).
    Z. Afrose and Y. Shen, "Mesh color sharpening", 2016.

    Examples
    --------
    >>> import spmorph
    >>> L, M = spmorph.laplacian(spmorph.shapes.icosphere(2), "desbrun1")
    >>> bool(np.allclose(M.diagonal(), L.diagonal()))
    True
    """
    faces, terms = _terms(mesh, degenerate)
    L = _stiffness(faces, terms, mesh.n_vertices, mesh.edge_topology)
    d = L.diagonal()
    bad = np.flatnonzero(d <= 0)
    if bad.size:
        raise MeshError(
            f"{describe_indices(bad)} vertices have no positive cotangent weight sum (they are in no face), "
            "so the normalized weights divide by zero; drop them with spmorph.geometry.clean(mesh)",
            vertices=bad,
        )
    return LaplaceOperator(L, diagonal(d), "desbrun1", {"degenerate": degenerate})


@register_operator(
    "desbrun2",
    summary="cotangent weights times 3 over the 1-ring area (barycentric mass); differences=absolute "
    "gives the paper's printed |f_j - f_i| form (apply only)",
    reference="Desbrun, Meyer, Schröder & Barr 1999, as written by Xu 2004; Afrose & Shen 2016",
    options=(Option.choice("differences", DIFFERENCES, "signed", "absolute: the paper's printed "
                           "|f_j - f_i| form (not linear; apply only)"), DEGENERATE),
    manifold=True,
)
def _desbrun2(
    mesh: TriMesh, *, differences: Differences, degenerate: DegeneratePolicy
) -> LaplaceOperator | ApplyOnlyOperator:
    """Desbrun et al., area form: ``Δf(vᵢ) = 3/A₁(i) Σⱼ ½(cot αᵢⱼ + cot βᵢⱼ)(fⱼ − fᵢ)``.

    ``A₁(i)`` is the area of the 1-ring, so ``A₁/3`` is the barycentric
    area: ``differences="signed"`` (the default) is the cotangent stiffness
    with the barycentric mass, a :class:`LaplaceOperator`.

    ``differences="absolute"`` is the formula as Afrose & Shen print it,
    ``3/A₁(i) Σⱼ ½(cot αᵢⱼ + cot βᵢⱼ) |fⱼ − fᵢ|``: it is not linear, is
    non-negative wherever the weights are (so it cannot tell a peak from a
    valley, and ``c − sΔc`` darkens both sides of a colour border instead
    of sharpening it), and is no discretization of the Laplace–Beltrami
    operator; presumably a typesetting slip, kept so that the printed form
    can be compared.  It returns an :class:`ApplyOnlyOperator`.

    References
    ----------
    M. Desbrun, M. Meyer, P. Schröder and A. H. Barr, "Implicit fairing of
    irregular meshes using diffusion and curvature flow", SIGGRAPH 1999.
    G. Xu, "Discrete Laplace–Beltrami operators and their convergence",
    Computer Aided Geometric Design 21, 2004 (this form, with ``3/A``).
    Z. Afrose and Y. Shen, "Mesh color sharpening", 2016.

    Examples
    --------
    >>> import spmorph
    >>> mesh = spmorph.shapes.icosphere(2)
    >>> a = spmorph.laplacian(mesh, "desbrun2").apply(mesh.vertices[:, 0] ** 2)
    >>> b = spmorph.laplacian(mesh, "cotan", mass="barycentric").apply(mesh.vertices[:, 0] ** 2)
    >>> bool(np.allclose(a, b))
    True
    """
    faces, terms = _terms(mesh, degenerate)
    n, topo = mesh.n_vertices, mesh.edge_topology
    params = {"differences": differences, "degenerate": degenerate}
    if differences == "signed":
        L = _stiffness(faces, terms, n, topo)
        return LaplaceOperator(L, _mass(faces, terms, n, "barycentric", topo), "desbrun2", params)
    scale = 3.0 * _positive_scale(one_ring_areas(faces, terms.areas, n), "1-ring area")
    return ApplyOnlyOperator(
        _cot_weights(mesh, terms), scale, "desbrun2", params, linear=False,
        reason="the printed form sums weighted absolute differences |f_j - f_i|, which is not linear in f",
        area=float(terms.areas.sum()),
    )


@register_operator(
    "mayer",
    summary="Green's formula on the 1-ring with edge-length weights over the 1-ring area "
    "(not symmetric; apply only)",
    reference="Mayer 2001, as written by Xu 2004; Afrose & Shen 2016",
    options=(DEGENERATE,),
    manifold=True,
    solvable=False,
)
def _mayer(mesh: TriMesh, *, degenerate: DegeneratePolicy) -> ApplyOnlyOperator:
    """Mayer: ``Δf(vᵢ) = 1/A₁(i) Σⱼ (|v_a − vⱼ| + |v_b − vⱼ|) / (2|vᵢ − vⱼ|) (fⱼ − fᵢ)``.

    Green's formula on the 1-ring: the flux through the link polygon is
    the directional difference ``(fⱼ − fᵢ)/|vᵢ − vⱼ|`` times the half link
    edges at ``vⱼ`` (see :func:`mayer_weights`), divided by the 1-ring area
    ``A₁(i)``.  The weights are not symmetric, so this is an
    :class:`ApplyOnlyOperator`.  With this normalization it is not
    consistent: on a flat equilateral grid it gives ``Δx² = 2/√3`` instead
    of 2 (the cotangent forms give 2).

    References
    ----------
    U. F. Mayer, "Numerical solutions for the surface diffusion flow in three
    space dimensions", Computational and Applied Mathematics 20(3), 2001.
    G. Xu, "Discrete Laplace–Beltrami operators and their convergence", 2004.
    Z. Afrose and Y. Shen, "Mesh color sharpening", 2016.

    Examples
    --------
    >>> import spmorph
    >>> op = spmorph.laplacian(spmorph.shapes.icosphere(2), "mayer")
    >>> bool(np.allclose(op.apply(np.ones(op.n)), 0.0))
    True
    """
    faces, terms = _terms(mesh, degenerate)
    n = mesh.n_vertices
    W = mayer_weights(faces, terms.lengths, mesh.edge_topology)
    scale = _positive_scale(one_ring_areas(faces, terms.areas, n), "1-ring area")
    return ApplyOnlyOperator(
        W, scale, "mayer", {"degenerate": degenerate}, linear=True,
        reason="Mayer's weights w_ij use the link edges at v_j, so w_ij != w_ji: "
        "no symmetric stiffness exists",
        area=float(terms.areas.sum()),
    )
