"""Discrete differential quantities at vertices (Meyer, Desbrun, Schröder & Barr 2002).

Vertex normals (area-weighted, angle-weighted and the mean-curvature normal),
mean curvature ``H = ½|Δx|`` with its sign from the normal, Gaussian
curvature by the angle deficit over the mixed area, and the principal
curvatures from ``H`` and ``K``.  Sign conventions as in
:mod:`spmorph.geometry.shapes`: with outward normals ``H = 1/R`` and
``K = 1/R²`` on a sphere of radius ``R``.

Boundary vertices
-----------------
The angle deficit ``2π − Σθ`` and the cotangent Laplacian of the positions
are not curvature estimates at a boundary vertex (on a flat disc they give
``(2π − Σθ)/A ≠ 0`` and a ``Δx`` along the co-normal): libigl's
``gaussian_curvature`` and the raw formulas return such values there.  Here
the ``boundary`` argument decides, explicitly:

* ``"extrapolate"`` (default): ``H`` and ``K`` at a boundary vertex are the
  mean of those of its interior neighbours (ring by ring inwards for
  vertices with none, such as the corners of a grid), so a flat patch gives
  ``0`` everywhere; a component with no interior vertex keeps the raw values.
* ``"deficit"``: the raw formulas, with the geodesic-curvature convention
  ``K = (π − Σθ)/A`` at boundary vertices (their turning angle), which makes
  discrete Gauss–Bonnet ``Σ K·A = 2πχ`` exact on meshes with boundary too;
  ``H`` is ``½|Δx|`` including the co-normal term.

:attr:`Curvatures.boundary` marks the boundary vertices either way.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal, get_args

import numpy as np
import scipy.sparse as sp

from .._typing import FloatArray
from ..errors import check_choice
from .arrays import scatter_sum
from .measures import corner_areas
from .mesh import TriMesh

__all__ = [
    "Curvatures",
    "CurvatureBoundary",
    "NormalWeighting",
    "mixed_areas",
    "vertex_normals",
    "mean_curvature_vectors",
    "mean_curvature",
    "gaussian_curvature",
    "principal_curvatures",
    "curvatures",
]

CurvatureBoundary = Literal["extrapolate", "deficit"]
NormalWeighting = Literal["area", "angle", "mean-curvature"]
_BOUNDARY: tuple[str, ...] = get_args(CurvatureBoundary)
_WEIGHTINGS: tuple[str, ...] = get_args(NormalWeighting)


def mixed_areas(mesh: TriMesh) -> FloatArray:
    """The mixed Voronoi area of each vertex (Meyer et al. 2002), ``(n,)``.

    Voronoi (circumcentric) shares ``(l_j² cot θ_j + l_k² cot θ_k)/8`` in a
    non-obtuse triangle; in an obtuse one, half its area to the obtuse corner
    and a quarter to each other one.  The shares sum to the mesh area.
    Degenerate (zero-area) faces contribute nothing.

    Parameters
    ----------
    mesh : TriMesh

    Returns
    -------
    (n,) ndarray of float64

    Examples
    --------
    >>> mesh = TriMesh([[0.0, 0, 0], [1, 0, 0], [0, 1, 0]], [[0, 1, 2]])
    >>> mixed_areas(mesh).tolist()
    [0.25, 0.125, 0.125]
    """
    F = np.asarray(mesh.faces)
    area = np.asarray(mesh.face_areas)
    sq = np.asarray(mesh.edge_lengths) ** 2
    cot = np.asarray(mesh.cotangents)
    with np.errstate(invalid="ignore"):
        corner = corner_areas(area, sq, cot, "mixed")
    corner = np.where(np.isfinite(corner) & (area[:, None] > 0), corner, 0.0)
    return scatter_sum(F, corner, mesh.n_vertices)


def _unit(v: FloatArray) -> FloatArray:
    norm = np.linalg.norm(v, axis=1, keepdims=True)
    return np.divide(v, norm, out=np.zeros_like(v), where=norm > 0)


def _scatter_vectors(F: np.ndarray, per_corner: FloatArray, n: int) -> FloatArray:
    """Sum ``(m, 3, 3)`` per-corner vectors onto the corner vertices, ``(n, 3)``."""
    idx = F.ravel()
    flat = per_corner.reshape(-1, 3)
    return np.stack([scatter_sum(idx, flat[:, k], n) for k in range(3)], axis=1)


def mean_curvature_vectors(mesh: TriMesh) -> FloatArray:
    """``(L x)_i / A_i = −Δx`` at each vertex, ``(n, 3)``: ``2H n`` (Meyer's ``K(x_i)``).

    ``L x`` is the cotangent Laplacian of the positions,
    ``Σ_j (cot α_ij + cot β_ij)/2 (x_i − x_j)``, assembled here from
    :attr:`TriMesh.cotangents` (so the geometry layer needs no operator), and
    ``A_i`` the :func:`mixed_areas`.  Vertices of zero area get zero.

    Parameters
    ----------
    mesh : TriMesh

    Returns
    -------
    (n, 3) ndarray of float64
    """
    F = np.asarray(mesh.faces)
    V = np.asarray(mesh.vertices)
    n = mesh.n_vertices
    cot = np.where(np.isfinite(mesh.cotangents), mesh.cotangents, 0.0)
    # corner c's cotangent weights the edge (a, b) opposite it: a = F[:, c+1], b = F[:, c+2]
    contrib = np.zeros((F.shape[0], 3, 3))
    for c in range(3):
        a, b = (c + 1) % 3, (c + 2) % 3
        d = 0.5 * cot[:, c, None] * (V[F[:, a]] - V[F[:, b]])
        contrib[:, a] += d
        contrib[:, b] -= d
    Lx = _scatter_vectors(F, contrib, n)
    A = mixed_areas(mesh)
    return np.divide(Lx, A[:, None], out=np.zeros_like(Lx), where=A[:, None] > 0)


def vertex_normals(mesh: TriMesh, weighting: NormalWeighting = "area") -> FloatArray:
    """Unit vertex normals, ``(n, 3)``.

    Parameters
    ----------
    mesh : TriMesh
    weighting : {"area", "angle", "mean-curvature"}
        ``"area"``: the sum of the incident face normals weighted by face
        area; ``"angle"``: weighted by the corner angle at the vertex (Thürmer
        & Wüthrich 1998, independent of how the faces around a vertex are
        split); ``"mean-curvature"``: the direction of ``(L x)_i`` (Meyer et
        al. 2002), turned to agree with the area-weighted normal, and the
        area-weighted normal where ``|Lx|`` vanishes (flat vertices) or at
        boundary vertices (where ``Lx`` has a co-normal part).

    Returns
    -------
    (n, 3) ndarray of float64
        Unit vectors (zero for a vertex with no face of positive area).

    References
    ----------
    G. Thürmer and C. A. Wüthrich, "Computing vertex normals from polygonal
    facets", Journal of Graphics Tools 3(1), 1998.
    M. Meyer, M. Desbrun, P. Schröder and A. H. Barr, "Discrete
    differential-geometry operators for triangulated 2-manifolds", 2002.

    Examples
    --------
    >>> from spmorph.geometry import shapes
    >>> mesh = shapes.icosphere(2)
    >>> N = vertex_normals(mesh, "angle")   # the unit sphere's normal is the position
    >>> bool(np.abs(N - mesh.vertices).max() < 0.01)
    True
    """
    check_choice("normal weighting", weighting, _WEIGHTINGS)
    F = np.asarray(mesh.faces)
    n = mesh.n_vertices
    if weighting == "angle":
        w = np.asarray(mesh.corner_angles)[:, :, None] * np.asarray(mesh.face_normals)[:, None, :]
        return _unit(_scatter_vectors(F, w, n))
    area_normals = _unit(
        _scatter_vectors(
            F,
            np.repeat(
                np.asarray(mesh.face_normals)[:, None, :] * np.asarray(mesh.face_areas)[:, None, None],
                3,
                axis=1,
            ),
            n,
        )
    )
    if weighting == "area":
        return area_normals
    Hn = mean_curvature_vectors(mesh)
    norm = np.linalg.norm(Hn, axis=1)
    scale = float(np.median(norm[norm > 0])) if np.any(norm > 0) else 0.0
    use = (norm > 1e-10 * max(scale, 1e-300)) & ~_boundary_mask(mesh)
    sign = np.sign(np.einsum("ij,ij->i", Hn, area_normals))
    sign[sign == 0] = 1.0
    out = area_normals.copy()
    out[use] = (Hn[use] / norm[use, None]) * sign[use, None]
    return out


def _boundary_mask(mesh: TriMesh) -> np.ndarray:
    mask = np.zeros(mesh.n_vertices, dtype=bool)
    mask[np.asarray(mesh.boundary_edges).ravel()] = True
    return mask


def _extrapolate(values: FloatArray, known: np.ndarray, mesh: TriMesh) -> FloatArray:
    """Fill the unknown vertices ring by ring with the mean of their known neighbours."""
    out = values.copy()
    known = known.copy()
    E = np.asarray(mesh.edges)
    n = mesh.n_vertices
    adj = sp.csr_array(
        (np.ones(2 * E.shape[0]), (np.r_[E[:, 0], E[:, 1]], np.r_[E[:, 1], E[:, 0]])), shape=(n, n)
    )
    while not known.all():
        k = known.astype(np.float64)
        count = adj @ k
        fill = ~known & (count > 0)
        if not fill.any():
            break  # components without interior vertices keep their raw values
        out[fill] = (adj @ np.where(known, out, 0.0))[fill] / count[fill]
        known = known | fill
    return out


def _angle_sums(mesh: TriMesh) -> FloatArray:
    return scatter_sum(mesh.faces, mesh.corner_angles, mesh.n_vertices)


@dataclass(frozen=True)
class Curvatures:
    """Per-vertex curvature estimates (Meyer et al. 2002), each ``(n,)`` unless stated."""

    mean: FloatArray
    """``H = ½|Δx|``, positive where the surface bends away from the normal (1/R on a sphere)."""
    gaussian: FloatArray
    """``K = (2π − Σθ) / A`` (angle deficit over the mixed area)."""
    k1: FloatArray
    """Larger principal curvature ``H + √max(H² − K, 0)``."""
    k2: FloatArray
    """Smaller principal curvature ``H − √max(H² − K, 0)``."""
    normals: FloatArray
    """(n, 3) mean-curvature normals (see :func:`vertex_normals`)."""
    areas: FloatArray
    """Mixed Voronoi areas ``A``; ``Σ gaussian · areas = 2πχ`` on a closed mesh."""
    boundary: np.ndarray
    """Boolean mask of the boundary vertices (where ``boundary=`` applied)."""


def curvatures(mesh: TriMesh, *, boundary: CurvatureBoundary = "extrapolate") -> Curvatures:
    """Mean, Gaussian and principal curvatures and mean-curvature normals at every vertex.

    Parameters
    ----------
    mesh : TriMesh
        Consistently oriented (outward normals for the sign of ``H``).
    boundary : {"extrapolate", "deficit"}
        What boundary vertices get (see the module notes): the mean of the
        interior neighbours' values, or the raw formulas with the
        geodesic-curvature convention ``K = (π − Σθ)/A``.

    Returns
    -------
    Curvatures

    Notes
    -----
    With ``L`` the cotangent stiffness and ``A`` the mixed areas,
    ``−Δx = (L x)/A = 2H n`` (Meyer's mean-curvature normal ``K(x_i)``), so
    ``H = ½ |(Lx)_i| / A_i`` with the sign of ``(Lx)_i · n_i`` for the
    area-weighted normal ``n_i``.  ``K_i = (2π − Σ_j θ_j) / A_i``; since
    ``Σ_i (2π − Σθ) = 2πχ`` for a closed mesh (discrete Gauss–Bonnet),
    ``Σ K_i A_i = 2πχ`` holds to rounding.  ``κ₁,₂ = H ± √(H² − K)``, the
    radicand clamped at zero (it is slightly negative on umbilic regions
    such as a sphere, where the two estimates disagree a little).  A vertex
    of zero mixed area gets ``H = K = 0``.

    References
    ----------
    M. Meyer, M. Desbrun, P. Schröder and A. H. Barr, "Discrete
    differential-geometry operators for triangulated 2-manifolds",
    Visualization and Mathematics III, 2003 (2002 preprint), §3–§5.

    Examples
    --------
    >>> from spmorph.geometry import shapes
    >>> c = curvatures(shapes.icosphere(5))
    >>> bool(abs(c.mean.mean() - 1) < 1e-3 and abs(c.gaussian.mean() - 1) < 1e-3)
    True
    >>> bool(abs((c.gaussian * c.areas).sum() - 4 * np.pi) < 1e-9)
    True
    """
    check_choice("boundary", boundary, _BOUNDARY)
    A = mixed_areas(mesh)
    Hn = mean_curvature_vectors(mesh)
    area_normals = vertex_normals(mesh, "area")
    sign = np.sign(np.einsum("ij,ij->i", Hn, area_normals))
    H = 0.5 * np.linalg.norm(Hn, axis=1) * np.where(sign == 0, 1.0, sign)
    on_boundary = _boundary_mask(mesh)
    full = np.where(on_boundary, np.pi, 2.0 * np.pi)
    deficit = full - _angle_sums(mesh)
    K = np.divide(deficit, A, out=np.zeros_like(A), where=A > 0)
    if boundary == "extrapolate" and on_boundary.any():
        H = _extrapolate(H, ~on_boundary, mesh)
        K = _extrapolate(K, ~on_boundary, mesh)
    root = np.sqrt(np.maximum(H * H - K, 0.0))
    return Curvatures(H, K, H + root, H - root, vertex_normals(mesh, "mean-curvature"), A, on_boundary)


def mean_curvature(mesh: TriMesh, *, boundary: CurvatureBoundary = "extrapolate") -> FloatArray:
    """``H = ½|Δx|`` with the sign from the normal, ``(n,)`` (see :func:`curvatures`).

    Parameters
    ----------
    mesh : TriMesh
    boundary : {"extrapolate", "deficit"}, optional
        At boundary vertices: copy from the interior neighbours, or use the
        boundary angle deficit (see :func:`curvatures`).

    Returns
    -------
    (n,) ndarray of float64
        Positive where the surface curves away from its normal (a sphere with
        outward normals has ``H = 1/r``).

    Examples
    --------
    >>> from spmorph.geometry import shapes
    >>> H = mean_curvature(shapes.icosphere(4, radius=2.0))
    >>> bool(np.allclose(H, 0.5, rtol=0.02))
    True
    """
    return curvatures(mesh, boundary=boundary).mean


def gaussian_curvature(mesh: TriMesh, *, boundary: CurvatureBoundary = "extrapolate") -> FloatArray:
    """``K = (2π − Σθ) / A_mixed``, ``(n,)`` (see :func:`curvatures` for the boundary).

    Parameters
    ----------
    mesh : TriMesh
    boundary : {"extrapolate", "deficit"}, optional
        At boundary vertices: copy from the interior neighbours, or use the
        boundary angle deficit (see :func:`curvatures`).

    Returns
    -------
    (n,) ndarray of float64

    Examples
    --------
    >>> from spmorph.geometry import shapes
    >>> K = gaussian_curvature(shapes.grid(4, 4))   # flat, boundary extrapolated
    >>> bool(np.abs(K).max() < 1e-12)
    True
    """
    return curvatures(mesh, boundary=boundary).gaussian


def principal_curvatures(
    mesh: TriMesh, *, boundary: CurvatureBoundary = "extrapolate"
) -> tuple[FloatArray, FloatArray]:
    """``(κ₁, κ₂) = H ± √max(H² − K, 0)``, each ``(n,)`` (see :func:`curvatures`).

    Parameters
    ----------
    mesh : TriMesh
    boundary : {"extrapolate", "deficit"}, optional
        At boundary vertices: copy from the interior neighbours, or use the
        boundary angle deficit (see :func:`curvatures`).

    Returns
    -------
    k1, k2 : (n,) ndarray of float64
        ``k1 >= k2``.

    Examples
    --------
    >>> from spmorph.geometry import shapes
    >>> k1, k2 = principal_curvatures(shapes.torus(1.0, 0.4, n_major=96, n_minor=48))
    >>> bool(abs(np.median(k1) - 1 / 0.4) < 0.1)
    True
    """
    c = curvatures(mesh, boundary=boundary)
    return c.k1, c.k2
