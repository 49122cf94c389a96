"""Lagrange finite-element spaces on a triangle mesh: degrees of freedom and the element geometry.

Degrees of freedom (and, in the same way, the nodes of the element geometry)
are numbered deterministically:

* ``0 .. V−1``: the mesh vertices, in the mesh's order;
* then ``p − 1`` nodes per edge, edge by edge in the order of
  ``mesh.edge_topology.edges`` (each edge ``(i, j)`` with ``i < j``, sorted):
  node ``V + (p−1)·e + t`` sits at parameter ``(t + 1) / p`` from ``i``
  towards ``j``;
* then ``(p − 1)(p − 2)/2`` nodes per face, face by face (one, the centroid,
  for ``p = 3``), in the local order of :mod:`~spmorph.operators.fem.reference`.

``geometry="flat"`` places the nodes on the mesh's flat triangles (the
element map is affine).  ``geometry="curved"`` maps each reference triangle
by the Lagrange interpolant of nodes on the surface (isoparametric elements
for P1 and P2, quartic maps for P3, see :func:`geometry_order`; Dziuk 1988;
Demlow 2009): with ``project``, nodes placed by that map of points to the
surface, otherwise on curved PN triangles (Vlachos,
Peters, Boyd & Mitchell 2001) built from the mesh's vertex normals — a cubic
Bézier patch per triangle whose edge curves depend only on the edge's two
vertices and normals, so neighbouring triangles agree.
"""

from __future__ import annotations

import weakref
from collections.abc import Callable
from dataclasses import dataclass
from functools import cached_property
from typing import Any

import numpy as np

from ..._typing import FloatArray, IntArray
from ...errors import ArrayShapeError, DegenerateFaceError, OptionError, check_choice, describe_indices
from ...geometry import TriMesh
from ...geometry.curvature import vertex_normals
from ...geometry.validation import degenerate_faces
from ..cotan import DEGENERATE_RTOL
from .reference import lagrange_element

__all__ = ["GEOMETRIES", "Projection", "LagrangeSpace", "lagrange_space", "node_numbering", "node_positions",
           "pn_points", "fitted_normals", "geometry_order", "per_mesh"]

GEOMETRIES: tuple[str, ...] = ("curved", "flat")
#: A map of ``(k, 3)`` points to ``(k, 3)`` points on the surface (``spmorph.shapes`` has one per analytic surface).
Projection = Callable[[FloatArray], FloatArray]
#: The quadric fit of :func:`fitted_normals` is not trusted where the determinant of its scaled normal matrix is
#: below this fraction of ``(trace/5)⁵`` (which it reaches for a well-spread neighbourhood).
FIT_DETERMINANT = 1e-6
#: Vertices per block of the quadric fit's sums.
FIT_ROWS = 4096


_PER_MESH: weakref.WeakKeyDictionary[TriMesh, dict[object, Any]] = weakref.WeakKeyDictionary()


def per_mesh(mesh: TriMesh, key: object, build: Callable[[], Any]) -> Any:
    """``build()``, computed once per mesh and ``key`` and kept while the mesh lives (meshes are immutable).

    What depends only on the connectivity (numberings, sparse patterns) or
    on the mesh alone (vertex normals), as a ``TriMesh`` keeps its edges.
    """
    cache = _PER_MESH.setdefault(mesh, {})
    if key not in cache:
        cache[key] = build()
    return cache[key]


def fitted_normals(mesh: TriMesh) -> FloatArray:
    """Unit vertex normals from a least-squares quadric fit to each vertex's neighbours, ``(n, 3)``.

    In the frame of the angle-weighted normal ``n₀`` (Thürmer & Wüthrich
    1998) the neighbours' offsets ``(x, y, z)`` are fitted by
    ``z = a x² + b xy + c y² + d x + e y``; the normal is ``(−d, −e, 1)`` in
    that frame.  Second-order accurate on any sampling of a smooth surface,
    where area- or angle-weighted normals are only first-order on irregular
    meshes — on hulls of random sphere points it lifts curved P2 on the PN
    estimate from ``h^2.3`` to ``h^3.8`` (docs/fem.md).  Vertices with fewer
    than five neighbours, or whose scaled fit is close to singular (see
    :data:`FIT_DETERMINANT`), keep ``n₀``.

    References
    ----------
    F. Cazals and M. Pouget, "Estimating differential quantities using
    polynomial fitting of osculating jets", Computer Aided Geometric Design
    22(2), 121–146, 2005.  D. S. Meek and D. J. Walton, "On surface normal
    and Gaussian curvature approximations given data sampled from a smooth
    surface", Computer Aided Geometric Design 17(6), 521–543, 2000.

    Examples
    --------
    >>> from spmorph.geometry import shapes
    >>> sphere = shapes.random_sphere(2000, rng=0)
    >>> error = np.linalg.norm(np.cross(fitted_normals(sphere), sphere.vertices), axis=1)
    >>> bool(np.median(error) < 1e-3)   # the sphere's normal is its position
    True
    """
    P = np.asarray(mesh.vertices)
    n = P.shape[0]
    n0 = vertex_normals(mesh, "angle")
    # each vertex's neighbours are its row of the mesh's CSR pattern (the diagonal adds a zero offset)
    pattern = mesh.edge_topology.laplacian_pattern
    count = np.diff(pattern.indptr)
    rows = np.repeat(np.arange(n), count)
    helper = np.where(np.abs(n0[:, :1]) < 0.9, [[1.0, 0.0, 0.0]], [[0.0, 1.0, 0.0]])
    t1 = np.cross(n0, helper)
    t1 /= np.maximum(np.linalg.norm(t1, axis=1, keepdims=True), np.finfo(float).tiny)
    t2 = np.cross(n0, t1)
    d = P[pattern.indices] - P[rows]
    x, y, z = (np.einsum("ed,ed->e", d, t[rows]) for t in (t1, t2, n0))
    phi = (x * x, x * y, y * y, x, y)
    upper = np.triu_indices(5)
    # sums over each vertex's row of the pattern (contiguous; every row has its diagonal, so none is empty), a few
    # thousand rows at a time so that the 21 products stay in cache
    sums = np.empty((n, 21))
    indptr = pattern.indptr
    for lo in range(0, n, FIT_ROWS):
        hi = min(n, lo + FIT_ROWS)
        part = slice(indptr[lo], indptr[hi])
        terms = np.empty((21, part.stop - part.start))
        for row, (r, c) in enumerate(zip(*upper, strict=True)):
            np.multiply(phi[r][part], phi[c][part], out=terms[row])
        for r in range(5):
            np.multiply(phi[r][part], z[part], out=terms[15 + r])
        np.hypot(x[part], y[part], out=terms[20])
        sums[lo:hi] = np.add.reduceat(terms, indptr[lo:hi] - part.start, axis=1).T
    # in units of each vertex's mean neighbour distance s: monomial r scales as s^p_r, the slopes do not change
    s_v = np.maximum(sums[:, -1] / np.maximum(count - 1, 1), np.finfo(float).tiny)
    power = np.array([2, 2, 2, 1, 1])
    scale = s_v[:, None] ** np.arange(5)  # s^k for the degrees k = 0..4 that occur
    A = np.empty((n, 5, 5))
    A[:, upper[0], upper[1]] = sums[:, :15] / scale[:, power[upper[0]] + power[upper[1]]]
    A[:, upper[1], upper[0]] = A[:, upper[0], upper[1]]
    b = sums[:, 15:20] / scale[:, power + 1]
    out = n0.copy()
    use = np.flatnonzero(count - 1 >= 5)
    trace = np.einsum("vii->v", A[use])
    use = use[np.linalg.det(A[use]) > FIT_DETERMINANT * (trace / 5.0) ** 5]
    coef = np.linalg.solve(A[use], b[use][:, :, None])[:, :, 0]
    N = -coef[:, 3:4] * t1[use] - coef[:, 4:5] * t2[use] + n0[use]
    out[use] = N / np.maximum(np.linalg.norm(N, axis=1, keepdims=True), np.finfo(float).tiny)
    return out


def geometry_order(order: int, geometry: str) -> int:
    """Degree of the element map: 1 for flat geometry; for curved, the order (isoparametric), 4 for order 3.

    A degree-``k`` interpolant of the surface has a geometric error of
    ``O(h^(k+1))`` in the bilinear forms (Demlow 2009), which for cubic
    elements caps the eigenvalue error at ``O(h⁴)`` instead of the ``O(h⁶)``
    of the elements themselves; even degrees gain an order in the integrals
    (their interpolation errors cancel over each element, as Simpson's rule
    does), so quartic maps restore ``O(h⁶)``.  Measured on the unit sphere
    (first 8 non-zero eigenvalues, icosphere levels 2 to 3): P3 with cubic
    maps converges as ``h^3.98``, with quartic maps as ``h^5.98`` (docs/fem.md).
    """
    if geometry == "flat":
        return 1
    return 4 if order == 3 else order


def node_numbering(mesh: TriMesh, q: int) -> tuple[IntArray, int]:
    """``(face_nodes (m, n_q), n_nodes)``: the global index of each local node of the degree-``q`` lattice.

    The numbering is the one of the module docstring; ``face_nodes[f]``
    follows the local node order of :func:`~spmorph.operators.fem.reference.local_lattice`.

    Examples
    --------
    >>> from spmorph.geometry import shapes
    >>> nodes, n = node_numbering(shapes.unit_square(1), 2)   # 4 vertices, then the 5 edges' midpoints
    >>> n, nodes[0].tolist()
    (9, [0, 1, 3, 7, 6, 4])
    """
    F = np.asarray(mesh.faces)
    V, m = mesh.n_vertices, F.shape[0]
    topo = mesh.edge_topology
    E = topo.edges.shape[0]
    k = q - 1
    n_int = (q - 1) * (q - 2) // 2
    cols = [F]
    for c in range(3):
        a, b = F[:, (c + 1) % 3], F[:, (c + 2) % 3]
        base = V + k * topo.face_edges[:, c]
        forward = a < b
        for j in range(1, q):  # at j/q from corner c+1 towards corner c+2
            cols.append((base + np.where(forward, j - 1, q - 1 - j))[:, None])
    if n_int:
        cols.append(V + k * E + n_int * np.arange(m, dtype=np.int64)[:, None] + np.arange(n_int, dtype=np.int64))
    return np.ascontiguousarray(np.concatenate(cols, axis=1)), V + k * E + n_int * m


def _edge_control_point(Pi: FloatArray, Pj: FloatArray, Ni: FloatArray) -> FloatArray:
    """The PN edge control point near ``P_i`` towards ``P_j``: ``(2 P_i + P_j − ((P_j − P_i)·N_i) N_i) / 3``."""
    w = np.einsum("fd,fd->f", Pj - Pi, Ni)
    return (2.0 * Pi + Pj - w[:, None] * Ni) / 3.0


def _bezier_control_points(P: FloatArray, N: FloatArray) -> tuple[FloatArray, FloatArray]:
    """Edge control points ``b[:, i, j]`` (near corner i towards j) and the centre ``b111`` of PN triangles."""
    m = P.shape[0]
    b = np.zeros((m, 3, 3, 3))
    for i in range(3):
        for j in range(3):
            if i != j:
                b[:, i, j] = _edge_control_point(P[:, i], P[:, j], N[:, i])
    E = sum(b[:, i, j] for i in range(3) for j in range(3) if i != j) / 6.0
    centre = E + (E - P.mean(axis=1)) / 2.0
    return b, centre


def pn_points(P: FloatArray, N: FloatArray, bary: FloatArray) -> FloatArray:
    """Points of the PN triangles of corners ``P (m, 3, 3)`` and unit normals ``N (m, 3, 3)`` at barycentrics ``(k, 3)``.

    The surface estimate of curved elements without a projection uses the
    vertex normals of :func:`fitted_normals`.

    The cubic Bézier triangle of Vlachos et al.: corner control points at
    the vertices, each edge control point ``(2 P_i + P_j − w_ij N_i) / 3``
    with ``w_ij = (P_j − P_i)·N_i`` (a third of the edge, projected on the
    tangent plane at ``P_i``), and the centre ``E + (E − V)/2`` from the mean
    ``E`` of the six edge points and ``V`` of the corners.  Returns ``(m, k, 3)``.

    References
    ----------
    A. Vlachos, J. Peters, C. Boyd and J. L. Mitchell, "Curved PN
    triangles", Proceedings of the 2001 Symposium on Interactive 3D
    Graphics, 159–166.

    Examples
    --------
    >>> P = np.array([[[1.0, 0, 0], [0, 1, 0], [0, 0, 1]]])   # an octant of the unit sphere, exact normals
    >>> x = pn_points(P, P, np.array([[0.5, 0.5, 0.0]]))
    >>> round(float(np.linalg.norm(x)), 4)   # cos(π/4)(1 + sin²(π/4)/2); the flat midpoint is at 0.7071
    0.8839
    """
    b, centre = _bezier_control_points(P, N)
    u = np.asarray(bary, dtype=np.float64)
    out = np.einsum("k,fd->fkd", u[:, 0] ** 3, P[:, 0]) + np.einsum("k,fd->fkd", u[:, 1] ** 3, P[:, 1])
    out += np.einsum("k,fd->fkd", u[:, 2] ** 3, P[:, 2])
    for i in range(3):
        for j in range(3):
            if i != j:
                out += np.einsum("k,fd->fkd", 3.0 * u[:, i] ** 2 * u[:, j], b[:, i, j])
    out += np.einsum("k,fd->fkd", 6.0 * u[:, 0] * u[:, 1] * u[:, 2], centre)
    return out


def _checked_projection(project: Projection, points: FloatArray) -> FloatArray:
    try:
        out = np.asarray(project(points), dtype=np.float64)
    except (TypeError, ValueError) as exc:
        raise OptionError(f"project failed on {points.shape[0]} node positions: {exc}") from None
    if out.shape != points.shape:
        raise OptionError(f"project must map (k, 3) points to (k, 3) points; it returned shape {out.shape} "
                          f"for {points.shape}")
    bad = np.flatnonzero(~np.isfinite(out).all(axis=1))
    if bad.size:
        raise OptionError(f"project returned NaN or infinite coordinates for {describe_indices(bad)} node positions")
    return out


def node_positions(mesh: TriMesh, q: int, geometry: str = "flat", project: Projection | None = None, *,
                   flat_faces: IntArray | None = None) -> FloatArray:
    """``(n_nodes, 3)``: the nodes of the degree-``q`` lattice (numbered as :func:`node_numbering`) on the geometry.

    Vertices stay where they are; edge and face nodes lie on the flat
    triangles (``"flat"``), or for ``"curved"`` are mapped onto the surface
    by ``project``, or lie on the PN triangles of the vertex normals
    (:func:`pn_points`, whose edge curves depend on the edge alone, so each
    edge node is computed once for both of its faces).  ``flat_faces`` keep
    the PN estimate's nodes on their edges and inside them flat.
    """
    V = np.asarray(mesh.vertices)
    F = np.asarray(mesh.faces)
    edges = mesh.edge_topology.edges
    t = np.arange(1, q, dtype=np.float64) / q  # from the first (smaller) vertex of each edge
    element = lagrange_element(q)
    interior = element.nodes[3 + 3 * (q - 1):]
    A, B = V[edges[:, 0]], V[edges[:, 1]]
    if geometry == "curved" and project is None and q > 1:
        normals = per_mesh(mesh, "fitted normals", lambda: fitted_normals(mesh))
        Na, Nb = normals[edges[:, 0]], normals[edges[:, 1]]
        # the cubic Bézier edge curve of the PN triangles (pn_points on an edge), from the edge alone
        ab, ba = _edge_control_point(A, B, Na), _edge_control_point(B, A, Nb)
        s = 1.0 - t
        on_edges = (np.multiply.outer(s**3, A) + np.multiply.outer(3 * s * s * t, ab)
                    + np.multiply.outer(3 * s * t * t, ba) + np.multiply.outer(t**3, B)).transpose(1, 0, 2)
        inside = pn_points(V[F], normals[F], interior) if interior.size else np.empty((0, 3))
        if flat_faces is not None and flat_faces.size:
            e = np.unique(mesh.edge_topology.face_edges[flat_faces])
            on_edges[e] = A[e, None, :] * (1.0 - t)[None, :, None] + B[e, None, :] * t[None, :, None]
            if interior.size:
                inside[flat_faces] = np.einsum("kc,fcd->fkd", interior, V[F[flat_faces]])
    else:
        on_edges = A[:, None, :] * (1.0 - t)[None, :, None] + B[:, None, :] * t[None, :, None]
        inside = np.einsum("kc,fcd->fkd", interior, V[F]) if interior.size else np.empty((0, 3))
    nodes = np.concatenate([V, on_edges.reshape(-1, 3), inside.reshape(-1, 3)])
    if geometry == "curved" and project is not None and q > 1:
        nodes[V.shape[0]:] = _checked_projection(project, nodes[V.shape[0]:])
    return nodes


@dataclass(frozen=True, eq=False)
class LagrangeSpace:
    """The order-``order`` Lagrange space on a mesh, with the element geometry.

    Attributes
    ----------
    face_dofs : (m, n) ndarray of int64
        The global degree of freedom of each local node (numbering in the module docstring).
    geometry_nodes : (m, n_g) ndarray of int64
        Each face's nodes of the element map, numbered as :func:`node_numbering`
        of degree :attr:`geometry_order` (``face_dofs`` when it equals the order).
    geometry_positions : (N_g, 3) ndarray of float64
        Where those nodes are.
    """

    mesh: TriMesh
    order: int
    geometry: str
    geometry_order: int
    face_dofs: IntArray
    n_dofs: int
    geometry_nodes: IntArray
    geometry_positions: FloatArray
    projected: bool
    flat_faces: IntArray
    """Faces kept flat on the PN estimate (where it would fold them over); usually none."""

    @property
    def n_vertices(self) -> int:
        return self.mesh.n_vertices

    @cached_property
    def dof_positions(self) -> FloatArray:
        """``(n_dofs, 3)``: where each degree of freedom sits on the element geometry."""
        if self.geometry_order == self.order:
            return self.geometry_positions
        out = np.empty((self.n_dofs, 3))
        at = lagrange_element(self.order).nodes
        values = lagrange_element(self.geometry_order).values(at[:, 1:])
        X = np.einsum("ka,fad->fkd", values, self.geometry_positions[self.geometry_nodes])
        out[self.face_dofs.ravel()] = X.reshape(-1, 3)
        out[: self.n_vertices] = np.asarray(self.mesh.vertices)  # exactly the mesh's vertices
        return out

    @cached_property
    def boundary_dofs(self) -> IntArray:
        """The degrees of freedom on the mesh boundary: its vertices and the nodes of its boundary edges."""
        topo = self.mesh.edge_topology
        edges = np.flatnonzero(topo.edge_face_counts == 1)
        k = self.order - 1
        nodes = (self.n_vertices + k * edges[:, None] + np.arange(k)).ravel()
        out = np.unique(np.concatenate([topo.edges[edges].ravel(), nodes]))
        out.flags.writeable = False
        return out


def _zero_area_faces(mesh: TriMesh) -> IntArray:
    """Faces with ``A <= DEGENERATE_RTOL · l_max²``, as validation and the cotangent operator count them."""
    return degenerate_faces(mesh, rtol=DEGENERATE_RTOL)


def degenerate_error(mesh: TriMesh, bad: IntArray, what: str, *, curved: bool) -> DegenerateFaceError:
    """A :class:`~spmorph.errors.DegenerateFaceError` naming the faces and their vertices."""
    F = np.asarray(mesh.faces)
    return DegenerateFaceError(
        f"{describe_indices(bad)} faces {what}, so the element matrices are undefined; drop them with "
        "spmorph.geometry.clean(mesh, degenerate='drop')" + (" or use geometry='flat'" if curved else ""),
        faces=bad, vertices=np.unique(F[bad]),
    )


def check_areas(mesh: TriMesh) -> None:
    """Raise :class:`~spmorph.errors.DegenerateFaceError` for faces of zero area (found once per mesh)."""
    bad = per_mesh(mesh, "zero-area faces", lambda: _zero_area_faces(mesh))
    if bad.size:  # flat elements cannot help here: the triangle itself has no area
        raise degenerate_error(mesh, bad, "have zero area", curved=False)


def _read_only(a: FloatArray) -> FloatArray:
    a.flags.writeable = False
    return a


def lagrange_space(mesh: TriMesh, order: int = 2, *, geometry: str = "curved",
                   project: Projection | None = None, map_degree: int | None = None,
                   flat_faces: IntArray | None = None) -> LagrangeSpace:
    """The Lagrange space of ``order`` (1..3) on ``mesh``, with flat or curved element geometry.

    Parameters
    ----------
    mesh : TriMesh
    order : int
        Polynomial degree on each triangle: 1 (linear), 2 or 3.
    geometry : {"curved", "flat"}
        Flat: the mesh's own triangles.  Curved: the degree-``order``
        interpolant of the surface through nodes placed by ``project`` or,
        without it, on the PN-triangle estimate (module docstring).
    project : callable, optional
        ``(k, 3)`` points to ``(k, 3)`` points on the surface; for analytic
        surfaces ``spmorph.shapes`` gives it (e.g. ``shapes.sphere_projection()``).
    map_degree : int, optional
        The degree (1..4) of the curved element maps instead of
        :func:`geometry_order`'s, for studies (``3`` with ``order=3``: the
        isoparametric P3 whose eigenvalues converge as ``h⁴`` only).
    flat_faces : (j,) array of int, optional
        Faces whose edges and interior keep flat nodes on the PN estimate
        (where it would fold an element over; see
        :func:`spmorph.operators.fem.fem_operator`).

    Examples
    --------
    >>> from spmorph.geometry import shapes
    >>> space = lagrange_space(shapes.icosphere(1), 2, project=shapes.sphere_projection())
    >>> space.n_dofs, space.face_dofs.shape                 # 42 vertices + 120 edges
    (162, (80, 6))
    >>> bool(np.allclose(np.linalg.norm(space.dof_positions, axis=1), 1.0))
    True
    """
    if isinstance(order, bool) or not isinstance(order, int | np.integer) or not 1 <= int(order) <= 3:
        raise OptionError(f"order must be 1, 2 or 3; got {order!r}")
    order = int(order)
    check_choice("geometry", geometry, GEOMETRIES)
    if project is not None and not callable(project):
        raise OptionError(f"project must be a callable mapping (k, 3) points to the surface; got {type(project).__name__}")
    if mesh.n_faces == 0:
        raise ArrayShapeError("a finite-element space needs a mesh with at least one face")
    face_dofs, n = per_mesh(mesh, ("numbering", order), lambda: node_numbering(mesh, order))
    g = geometry_order(order, geometry)
    if map_degree is not None and geometry == "curved":
        if isinstance(map_degree, bool) or not isinstance(map_degree, int | np.integer) or not 1 <= map_degree <= 4:
            raise OptionError(f"map_degree must be an integer in 1..4; got {map_degree!r}")
        g = int(map_degree)
    geometry_nodes = face_dofs if g == order else per_mesh(mesh, ("numbering", g), lambda: node_numbering(mesh, g))[0]
    flat = np.empty(0, dtype=np.int64) if flat_faces is None else np.asarray(flat_faces, dtype=np.int64)
    check_areas(mesh)  # first: the curved geometry's normals are undefined on zero-area faces
    if project is None and not flat.size:  # the mesh alone decides them: kept with the mesh, read-only
        positions = per_mesh(mesh, ("nodes", g, geometry), lambda: _read_only(node_positions(mesh, g, geometry)))
    else:
        positions = node_positions(mesh, g, geometry, project, flat_faces=flat)
    return LagrangeSpace(mesh, order, geometry, g, face_dofs, n, geometry_nodes, positions, project is not None and g > 1,
                         flat)
