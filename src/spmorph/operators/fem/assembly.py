"""Stiffness and mass of a Lagrange space by vectorized Gaussian quadrature, and their sparse assembly.

On each (possibly curved) triangle with element map ``x(ξ)`` and Jacobian
``J = ∂x/∂ξ`` (3 × 2), the surface gradient of a basis function is
``J G⁻¹ ∇̂φ`` with the metric ``G = JᵀJ``, so

    K_ab = ∫ ∇̂φ_aᵀ G⁻¹ ∇̂φ_b √det G dξ,    M_ab = ∫ φ_a φ_b √det G dξ

(Dziuk 1988).  Both are sums over quadrature points of per-point geometric
factors (three of ``G⁻¹ √det G`` and one ``√det G``) times per-point basis
products, i.e. one matrix product per matrix for all faces at once.  On flat
triangles the factors are constant and the rule of degree ``2p`` integrates
both matrices exactly; curved elements use the rule of degree ``2p`` too
(:data:`CURVED_RULE_EXTRA` more), which keeps the eigenvalue error at the
order of the elements (Banerjee & Osborn 1990 on quadrature in eigenvalue
problems).

The global matrices share one CSR pattern per mesh and order, built once
(:mod:`spmorph.operators.fem.pattern`) and kept while the mesh lives.
"""

from __future__ import annotations

from collections.abc import Iterator

import numpy as np
import scipy.sparse as sp

from ..._limits import check_allocation
from ..._typing import FloatArray, IntArray
from ...errors import DegenerateFaceError, MeshError
from ..cotan import DEGENERATE_RTOL
from .pattern import Pattern, build_pattern, pattern
from .reference import lagrange_element, triangle_rule
from .space import LagrangeSpace, check_areas, degenerate_error, per_mesh

__all__ = ["CURVED_RULE_EXTRA", "element_matrices", "element_matrices_and_folds", "folded_error", "assemble",
           "assembled_matrices_and_folds", "fem_matrices", "quadrature_degree", "local_pairs", "block_order"]

#: Extra degree of the quadrature on curved elements beyond the ``2p`` that is exact on flat ones.
CURVED_RULE_EXTRA = 0
#: Faces per block of the element computation (keeps the temporaries in cache).
BLOCK = 4096


def quadrature_degree(space: LagrangeSpace) -> int:
    """``2p`` (the mass of flat elements exactly), plus :data:`CURVED_RULE_EXTRA` on curved ones."""
    return 2 * space.order + (CURVED_RULE_EXTRA if space.geometry_order > 1 else 0)


def local_pairs(n: int) -> tuple[IntArray, IntArray]:
    """Rows and columns of all ``n²`` local pairs ``(a, b)``, row by row (the layout of the element matrices)."""
    a, b = np.divmod(np.arange(n * n, dtype=np.int64), n)
    return a, b


def block_order(n: int) -> IntArray:
    """The local pair ``a·n + b`` of each column of the element-matrix blocks.

    First the diagonal pairs ``(a, a)``, then the pairs ``(a, b)`` with
    ``a < b`` row by row, then the same pairs transposed, ``(b, a)``.  The
    products of :func:`_products` give the first ``n(n+1)/2`` columns; the
    last ``n(n−1)/2`` are copies of the strictly upper ones (so both
    triangles of an element matrix take one value: exactly symmetric).
    """
    d = np.arange(n, dtype=np.int64)
    a, b = np.triu_indices(n, 1)
    return np.concatenate([d * (n + 1), a * n + b, b * n + a])


def _products(p: int, points: FloatArray, weights: FloatArray, constant: bool) -> tuple[FloatArray, FloatArray]:
    """Basis products at the quadrature points, weights folded in, on the pairs ``a <= b``.

    Returns ``(3Q, P)`` for the stiffness and ``(Q, P)`` for the mass, on
    the ``P = n(n+1)/2`` pairs in the order of :func:`block_order`.  The
    stiffness rows come in three blocks of ``Q``, for the entries ``11``,
    ``12`` (both off-diagonal ones) and ``22`` of ``G⁻¹``.  For flat
    elements (``constant``) the geometric factors do not vary, so the
    products are summed over the points first (``Q = 1``).
    """
    element = lagrange_element(p)
    n = element.size
    N = element.values(points)  # (Q, n)
    D = element.gradients(points)  # (Q, n, 2)
    ra, rb = np.divmod(block_order(n)[: n * (n + 1) // 2], n)
    w = weights[:, None]
    b11 = w * D[:, ra, 0] * D[:, rb, 0]
    b12 = w * (D[:, ra, 0] * D[:, rb, 1] + D[:, ra, 1] * D[:, rb, 0])
    b22 = w * D[:, ra, 1] * D[:, rb, 1]
    bm = w * N[:, ra] * N[:, rb]
    if constant:
        b11, b12, b22, bm = (x.sum(axis=0, keepdims=True) for x in (b11, b12, b22, bm))
    return np.ascontiguousarray(np.concatenate([b11, b12, b22])), np.ascontiguousarray(bm)


def element_matrices(space: LagrangeSpace) -> tuple[FloatArray, FloatArray]:
    """``(K, M)``, each ``(m, n²)``: every face's element matrices, row by row (see :func:`local_pairs`).

    Raises
    ------
    DegenerateFaceError
        For faces of zero area (``A <= 1e-12 · l_max²``, as the cotangent
        operator) or, on curved geometry, a vanishing or reversed area element
        at a quadrature point (a folded element: the mesh is too coarse for
        the surface's curvature).
    """
    K, M, folded = element_matrices_and_folds(space)
    if folded.size:
        raise folded_error(space, folded)
    return K, M


def folded_error(space: LagrangeSpace, faces: IntArray) -> DegenerateFaceError:
    """The error for elements that fold over on the curved geometry."""
    return degenerate_error(space.mesh, faces, "fold over on the curved geometry (the area element vanishes or "
                            "turns against the face normal)", curved=True)


def element_matrices_and_folds(space: LagrangeSpace) -> tuple[FloatArray, FloatArray, IntArray]:
    """As :func:`element_matrices`, with the faces that fold over returned instead of raised (their rows meaningless)."""
    m = space.mesh.n_faces
    n = space.face_dofs.shape[1]
    K = np.empty((m, n * n))
    M = np.empty((m, n * n))
    expand = np.argsort(block_order(n))  # the block column of each pair a·n + b
    blocks, folded = _element_blocks(space)
    for lo, hi, k_block, m_block in blocks:
        K[lo:hi] = np.take(k_block, expand, axis=1)
        M[lo:hi] = np.take(m_block, expand, axis=1)
    return K, M, _faces(folded)


def _faces(parts: list[IntArray]) -> IntArray:
    return np.concatenate(parts) if parts else np.empty(0, dtype=np.int64)


def _element_blocks(space: LagrangeSpace) -> tuple[Iterator[tuple[int, int, FloatArray, FloatArray]], list[IntArray]]:
    """The element matrices block by block, and the list the folded faces go into.

    The blocks are ``(lo, hi, K, M)`` with ``K`` and ``M`` of shape
    ``(hi − lo, n²)``, their columns in the order of :func:`block_order`
    (buffers reused between blocks: consume each before the next); the
    folded faces of each block are appended to the list as it is computed.
    """
    mesh = space.mesh
    n_loc = space.face_dofs.shape[1]
    # the element matrices, the pattern's positions and the assembled data: about four (m, n²) arrays
    check_allocation(f"the P{space.order} element matrices of {mesh.n_faces} faces", 4.0 * mesh.n_faces * n_loc**2 * 8,
                     hint="use a lower order or a coarser mesh")
    check_areas(mesh)
    folded: list[IntArray] = []
    return _blocks(space, folded), folded


def _blocks(space: LagrangeSpace, folded: list[IntArray]) -> Iterator[tuple[int, int, FloatArray, FloatArray]]:
    from threadpoolctl import threadpool_limits

    mesh = space.mesh
    constant = space.geometry_order == 1
    rule = triangle_rule(quadrature_degree(space))
    stiff, mass = _products(space.order, rule.points, rule.weights, constant)
    points = rule.points[:1] if constant else rule.points
    q = points.shape[0]
    dg = np.ascontiguousarray(lagrange_element(space.geometry_order).gradients(points).transpose(2, 1, 0))  # (2, n_g, Q)
    m = mesh.n_faces
    n = space.face_dofs.shape[1]
    pairs = stiff.shape[1]
    coords = np.ascontiguousarray(space.geometry_positions.T)  # (3, N_g)
    normals = np.ascontiguousarray(np.asarray(mesh.face_normals).T)
    size = min(m, BLOCK)
    k_out = np.empty((size, n * n))
    m_out = np.empty((size, n * n))
    factors_out = np.empty((size, 3 * q))
    # the products are small and memory-bound: BLAS threads only contend (as in spmorph.eigs)
    with threadpool_limits(1, user_api="blas"):
        for lo in range(0, m, BLOCK):
            hi = min(m, lo + BLOCK)
            X = coords[:, space.geometry_nodes[lo:hi]]  # (3, b, n_g)
            J = np.matmul(X[:, None], dg[None])  # (3, 2, b, Q): component d of ∂x/∂ξ and ∂x/∂η
            J0, J1 = J[:, 0], J[:, 1]
            g11 = np.einsum("dbq,dbq->bq", J0, J0)
            g12 = np.einsum("dbq,dbq->bq", J0, J1)
            g22 = np.einsum("dbq,dbq->bq", J1, J1)
            det = g11 * g22
            det -= g12 * g12
            root = np.sqrt(np.maximum(det, 0.0))  # √det G, the area element
            if not constant:  # (∂ξx × ∂ηx) · n must stay positive: else the element folds over
                (x0, y0, z0), (x1, y1, z1), f = J0, J1, normals[:, lo:hi, None]
                orient = (y0 * z1 - z0 * y1) * f[0]
                orient += (z0 * x1 - x0 * z1) * f[1]
                orient += (x0 * y1 - y0 * x1) * f[2]
                fold = np.flatnonzero((orient <= DEGENERATE_RTOL * root).any(axis=1))
                if fold.size:
                    folded.append(lo + fold)
            inv = 1.0 / root
            factors = factors_out[: hi - lo]  # G⁻¹ √det G = adj(G) / √det G
            np.multiply(g22, inv, out=factors[:, :q])
            np.multiply(g12, -inv, out=factors[:, q:2 * q])
            np.multiply(g11, inv, out=factors[:, 2 * q:])
            if not (np.isfinite(factors).all() and np.isfinite(root).all()):
                raise MeshError("the element matrices are not finite: the mesh or the projected geometry has "
                                f"non-finite coordinates near faces {lo}..{hi - 1}")
            Kb, Mb = k_out[: hi - lo], m_out[: hi - lo]
            np.matmul(factors, stiff, out=Kb[:, :pairs])
            np.matmul(root, mass, out=Mb[:, :pairs])
            Kb[:, pairs:] = Kb[:, n:pairs]  # the lower triangle: the same values as the upper
            Mb[:, pairs:] = Mb[:, n:pairs]
            yield lo, hi, Kb, Mb


def _scatter_positions(space: LagrangeSpace) -> Pattern:
    """The CSR pattern with each face's positions in the order of :func:`block_order`, kept while the mesh lives."""
    def build() -> Pattern:
        p = build_pattern(space)
        return Pattern(p.indptr, p.indices, np.ascontiguousarray(p.positions[:, block_order(space.face_dofs.shape[1])]))

    return per_mesh(space.mesh, ("pattern in block order", space.order), build)


def assembled_matrices_and_folds(space: LagrangeSpace) -> tuple[sp.csr_array, sp.csr_array, IntArray]:
    """The stiffness and mass of ``space`` and the faces that fold over (where they do, the matrices are meaningless).

    Each block of element matrices is scatter-added into the data of the
    shared CSR pattern while it is in cache, face by face: the same sums,
    in the same order, as :func:`assemble` of :func:`element_matrices_and_folds`,
    without the ``(m, n²)`` arrays.
    """
    p = _scatter_positions(space)
    blocks, folded = _element_blocks(space)
    K, M = np.zeros(p.indices.size), np.zeros(p.indices.size)
    for lo, hi, k_block, m_block in blocks:
        at = p.positions[lo:hi].ravel()
        np.add.at(K, at, k_block.ravel())
        np.add.at(M, at, m_block.ravel())
    return _csr(p, K), _csr(p, M), _faces(folded)


def assemble(space: LagrangeSpace, local: FloatArray) -> sp.csr_array:
    """The global matrix from element matrices ``(m, n²)`` (of :func:`element_matrices`).

    One scatter-add of every face's matrix into the data of the shared CSR
    pattern (:func:`spmorph.operators.fem.pattern.pattern`), face by face so
    that each face's entries land close together.
    """
    p = pattern(space)
    return _csr(p, np.bincount(p.positions.ravel(), weights=local.ravel(), minlength=p.indices.size))


def _csr(p: Pattern, data: FloatArray) -> sp.csr_array:
    n = p.indptr.size - 1
    A = sp.csr_array((data, p.indices, p.indptr), shape=(n, n))
    A.has_sorted_indices = True
    A.has_canonical_format = True
    return A


def fem_matrices(space: LagrangeSpace) -> tuple[sp.csr_array, sp.csr_array]:
    """The stiffness and mass matrices of ``space``."""
    K, M, folded = assembled_matrices_and_folds(space)
    if folded.size:
        raise folded_error(space, folded)
    return K, M





#: Rounds of flattening folded elements of the PN estimate before giving up.
FLATTENING_ROUNDS = 4


def fem_matrices_flattening_folds(space: LagrangeSpace) -> tuple[sp.csr_array, sp.csr_array, LagrangeSpace]:
    """Stiffness and mass on the PN estimate, with the elements it would fold kept flat.

    Where the estimated surface folds an element over (a crease, a sliver
    triangle, a poorly estimated normal), that face's edge and interior
    nodes go back to the flat triangle — its neighbours then share a
    straight edge with it — and the matrices are recomputed, for at most
    :data:`FLATTENING_ROUNDS` rounds.  Returns the matrices and the space
    used (its ``flat_faces`` lists the faces kept flat).
    """
    from .space import lagrange_space

    K, M, folded = assembled_matrices_and_folds(space)
    flat = space.flat_faces
    for _ in range(FLATTENING_ROUNDS):
        if not folded.size:
            break
        flat = np.union1d(flat, folded)
        space = lagrange_space(space.mesh, space.order, geometry=space.geometry, flat_faces=flat)
        K, M, folded = assembled_matrices_and_folds(space)
    if folded.size:
        raise folded_error(space, folded)
    return K, M, space
