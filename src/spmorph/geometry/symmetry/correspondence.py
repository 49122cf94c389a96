"""Left–right correspondence of a face's vertices: the :class:`MirrorMap` and how it is made.

* :func:`mirror_correspondence` pairs each vertex with its mirror image
  across the mid-sagittal plane: a given dense correspondence, mirrored
  closest points, or barycentric interpolation through a least-squares
  conformal map.
* :func:`symmetric_resample` resamples a face on a grid that is symmetric in
  its LSCM parameter domain, so that the samples come in exact mirror pairs.
"""

from __future__ import annotations

import logging
from dataclasses import dataclass
from typing import Literal

import numpy as np
import numpy.typing as npt
import scipy.sparse as sp

from ..._typing import FloatArray, IntArray
from ...errors import ArrayShapeError, OptionError, check_choice, describe_indices
from ..mesh import TriMesh
from .parameterization import Parameterization, lscm, midline_pins
from .planes import Plane, fit_reflection, midsagittal_plane

__all__ = ["MirrorMap", "CORRESPONDENCES", "mirror_correspondence", "symmetric_resample"]

log = logging.getLogger(__name__)

Correspondence = Literal["dense", "closest", "lscm"]
#: The methods of :func:`mirror_correspondence`.
CORRESPONDENCES: tuple[str, ...] = ("dense", "closest", "lscm")


@dataclass(frozen=True, eq=False)
class MirrorMap:
    """The left–right correspondence of a mesh's vertices: ``f ∘ mirror ≈ matrix @ f``.

    Attributes
    ----------
    matrix : (n, n) scipy.sparse.csr_array
        Row ``i`` holds the interpolation weights (summing to 1) of the point
        homologous to vertex ``i`` on the other side; a permutation matrix for
        a vertex-to-vertex correspondence.
    partner : (n,) ndarray of int64
        The vertex nearest to that point (the largest weight of the row).
    method : {"dense", "closest", "lscm"}
    distance : (n,) ndarray of float64
        Distance between the mirrored vertex and the point it was matched to
        (0 for an exact dense correspondence of a symmetric mesh).

    Examples
    --------
    >>> from spmorph.geometry.symmetry import synthetic_face
    >>> face = synthetic_face(8)
    >>> m = mirror_correspondence(face, Plane([1.0, 0, 0], 0.0))
    >>> m.is_involution, bool(np.allclose(m.apply(face.vertices[:, 0]), -face.vertices[:, 0]))
    (True, True)
    """

    matrix: sp.csr_array
    partner: IntArray
    method: str
    distance: FloatArray

    @property
    def n(self) -> int:
        """The number of vertices."""
        return int(self.partner.shape[0])

    @property
    def is_permutation(self) -> bool:
        """Every vertex is matched to one vertex (weights 0 or 1)."""
        return bool(self.matrix.nnz == self.n and np.allclose(self.matrix.data, 1.0))

    @property
    def is_involution(self) -> bool:
        """A permutation that is its own inverse (the mirror of the mirror is the vertex itself)."""
        return self.is_permutation and bool(np.all(self.partner[self.partner] == np.arange(self.n)))

    def apply(self, values: FloatArray) -> FloatArray:
        """``f ∘ mirror``: the values at the mirror images of the vertices.

        Parameters
        ----------
        values : (n,) or (n, d) array_like of float
            One value (or row) per vertex.

        Returns
        -------
        (n,) or (n, d) ndarray of float64
            ``matrix @ values``.

        Raises
        ------
        ArrayShapeError
            When ``values`` does not have one row per vertex.
        """
        f = np.asarray(values, dtype=np.float64)
        if f.shape[0] != self.n:
            raise ArrayShapeError(f"values must have {self.n} rows (one per vertex); got shape {f.shape}")
        return self.matrix @ f


def _permutation_map(partner: IntArray, method: str, distance: FloatArray) -> MirrorMap:
    n = partner.shape[0]
    P = sp.csr_array((np.ones(n), (np.arange(n), partner)), shape=(n, n))
    for a in (partner, distance):
        a.flags.writeable = False
    return MirrorMap(P, partner, method, distance)


def mirror_correspondence(
    mesh: TriMesh,
    plane: Plane | None = None,
    *,
    method: Correspondence = "closest",
    partner: IntArray | None = None,
    parameterization: Parameterization | None = None,
) -> MirrorMap:
    """Pair each vertex of a face with its mirror image across the mid-sagittal plane.

    Parameters
    ----------
    mesh : TriMesh
        The face.
    plane : Plane, optional
        The mid-sagittal plane; estimated by :func:`midsagittal_plane` if omitted.
    method : {"dense", "closest", "lscm"}
        ``"dense"``: the mesh comes in dense correspondence and ``partner``
        gives the mirror vertex of each vertex (e.g. the labelling of a
        template that all scans share).  ``"closest"``: the vertex closest
        to each mirrored vertex.  ``"lscm"``: flatten the face with
        :func:`lscm` (pinned on the midline), fit the reflection of the
        parameter domain that best matches the closest-point pairs
        (:func:`fit_reflection` in 2-D), and interpolate barycentrically at
        each vertex's reflected parameter point (smooth, sub-vertex
        correspondence, as in the resampling of homologous symmetric samples).
    partner : (n,) int ndarray, optional
        For ``"dense"``.
    parameterization : Parameterization, optional
        For ``"lscm"``: reuse a flattening.

    Returns
    -------
    MirrorMap
        Of the method asked for.

    Raises
    ------
    OptionError
        For ``"dense"`` without ``partner``, or ``partner`` out of range.
    MeshError
        For ``"lscm"`` on a mesh LSCM cannot flatten (closed, degenerate,
        several components).

    Notes
    -----
    LSCM is not guaranteed to be bijective: around vertices with a large
    angle excess (the MediaPipe face's mouth corners: 415°) a few triangles
    can flip; ``"lscm"`` then logs a warning and the correspondence is
    unreliable next to them only.

    Examples
    --------
    >>> from spmorph.geometry.symmetry import synthetic_face
    >>> face = synthetic_face(8)
    >>> bool(mirror_correspondence(face, method="lscm").distance.max() < 1e-6)
    True
    """
    check_choice("correspondence", method, CORRESPONDENCES)
    V = np.asarray(mesh.vertices)
    n = V.shape[0]
    if method == "dense":
        if partner is None:
            raise OptionError("correspondence 'dense' needs partner= (the mirror vertex of each vertex)")
        p = np.asarray(partner)
        if p.shape != (n,) or not np.issubdtype(p.dtype, np.integer) or p.min() < 0 or p.max() >= n:
            raise OptionError(f"partner must be ({n},) vertex indices in 0..{n - 1}; got shape {p.shape}")
        plane = plane if plane is not None else Plane(*fit_reflection(V, V[p]))
        dist = np.linalg.norm(plane.reflect(V) - V[p], axis=1)
        return _permutation_map(np.array(p, dtype=np.int64), "dense", dist)
    from scipy.spatial import cKDTree

    plane = plane if plane is not None else midsagittal_plane(mesh)
    mirrored = plane.reflect(V)
    dist, idx = cKDTree(V).query(mirrored)
    if method == "closest":
        return _permutation_map(np.asarray(idx, dtype=np.int64), "closest", np.asarray(dist))
    param = parameterization if parameterization is not None else lscm(mesh, pins=midline_pins(mesh, plane))
    if param.flipped.size:
        log.warning("the LSCM flattening has %s flipped triangles; "
                    "the correspondence is unreliable near them",
                    describe_indices(param.flipped))
    uv = param.uv
    n2, d2 = fit_reflection(uv, uv[idx])
    target = uv - 2.0 * np.outer(uv @ n2 - d2, n2)
    faces, bary, _ = _locate(uv, np.asarray(mesh.faces), target)
    F = np.asarray(mesh.faces)[faces]
    rows = np.repeat(np.arange(n), 3)
    P = sp.csr_array((bary.ravel(), (rows, F.ravel())), shape=(n, n))
    P.sum_duplicates()
    P.eliminate_zeros()
    best = F[np.arange(n), np.argmax(bary, axis=1)]
    distance = np.linalg.norm(P @ V - mirrored, axis=1)
    for a in (best, distance):
        a.flags.writeable = False
    return MirrorMap(P, best, "lscm", distance)


def symmetric_resample(
    mesh: TriMesh,
    plane: Plane | None = None,
    *,
    spacing: float | None = None,
    parameterization: Parameterization | None = None,
) -> tuple[TriMesh, MirrorMap]:
    """Resample a face on a grid that is symmetric in the LSCM parameter domain (homologous samples).

    The face is flattened by :func:`lscm` pinned at the two points where the
    midline crosses its outer boundary; the reflection of the parameter
    domain that best maps the mirrored closest-point pairs onto each other
    is fitted (:func:`fit_reflection` in 2-D); a square grid with one column
    on that axis and the others in mirrored pairs is laid over the domain,
    and a grid point is kept when it and its mirror image both fall inside
    the flattened face.  Each kept point is placed on the face by barycentric
    interpolation, and grid cells whose four corners are kept become two
    triangles, split along mirrored diagonals on the two sides.  The
    result's triangulation is exactly symmetric under the returned
    involution ``(row, column) ↔ (row, −column)``, so that
    :func:`symmetric_template` gives a mesh symmetric in geometry *and*
    connectivity, whatever the scan's own triangulation.

    Parameters
    ----------
    mesh : TriMesh
        A disk-like face (holes allowed).
    plane : Plane, optional
        Default :func:`midsagittal_plane`.
    spacing : float, optional
        Grid spacing in the parameter domain (which LSCM keeps at about the
        mesh's scale); default the mean edge length of the flattened mesh.
    parameterization : Parameterization, optional
        Reuse a flattening.

    Returns
    -------
    mesh : TriMesh
        The resampled face, with ``uvs`` the grid coordinates (distance to the
        mirror axis, position along it).
    mirror : MirrorMap
        The grid involution (method ``"dense"``); its ``distance`` is the
        scan's own asymmetry at each sample plus the asymmetry of the
        flattening itself, which an asymmetric triangulation introduces (13 %
        of the mean edge length at most on a symmetric shape whose
        triangulation was scrambled by 200 random edge flips).

    Raises
    ------
    OptionError
        For a spacing that is not positive or leaves no whole grid cell.
    MeshError
        For a mesh LSCM cannot flatten (closed, degenerate, several components).

    Examples
    --------
    >>> from spmorph.geometry.symmetry import synthetic_face
    >>> face = synthetic_face(12)
    >>> grid_face, mirror = symmetric_resample(face)
    >>> mirror.is_involution, bool(mirror.distance.max() < 1e-6)
    (True, True)
    """
    from scipy.spatial import cKDTree

    plane = plane if plane is not None else midsagittal_plane(mesh)
    V, F = np.asarray(mesh.vertices), np.asarray(mesh.faces)
    param = parameterization if parameterization is not None else lscm(mesh, pins=midline_pins(mesh, plane))
    if param.flipped.size:
        log.warning("the LSCM flattening has %s flipped triangles; samples near them may be misplaced",
                    describe_indices(param.flipped))
    uv = param.uv
    _, idx = cKDTree(V).query(plane.reflect(V))
    n2, d2 = fit_reflection(uv, uv[idx])
    t2 = np.array([-n2[1], n2[0]])
    a, b = uv @ n2 - d2, uv @ t2
    if spacing is not None:
        h = float(spacing)
    else:
        h = float(np.mean(np.linalg.norm(uv[mesh.edges[:, 0]] - uv[mesh.edges[:, 1]], axis=1)))
    if not h > 0:
        raise OptionError(f"spacing must be positive; got {spacing}")
    J = int(np.ceil(np.abs(a).max() / h))
    cols = np.arange(-J, J + 1)
    rows = np.arange(int(np.floor(b.min() / h)), int(np.ceil(b.max() / h)) + 1)
    A_, B_ = np.meshgrid(cols * h, rows * h, indexing="ij")  # (columns, rows)
    queries = (d2 + A_.ravel())[:, None] * n2 + B_.ravel()[:, None] * t2
    faces, bary, inside = _locate(uv, F, queries)
    inside = inside.reshape(A_.shape)
    keep = inside & inside[::-1]  # the point and its mirror image (column −j) both on the face
    positions = np.einsum("qk,qkd->qd", bary, V[F[faces]]).reshape(*A_.shape, 3)
    index = -np.ones(A_.shape, dtype=np.int64)
    index[keep] = np.arange(int(keep.sum()))
    c00, c10, c11, c01 = index[:-1, :-1], index[1:, :-1], index[1:, 1:], index[:-1, 1:]
    cells = (c00 >= 0) & (c10 >= 0) & (c11 >= 0) & (c01 >= 0)
    right = (cols[:-1] >= 0)[:, None] * np.ones((1, rows.size - 1), dtype=bool)
    # diagonal c00–c11 on the right, c10–c01 on the left: the mirror of one is the other
    t1 = np.where(right[..., None], np.stack([c00, c10, c11], -1), np.stack([c00, c10, c01], -1))[cells]
    t2_ = np.where(right[..., None], np.stack([c00, c11, c01], -1), np.stack([c10, c11, c01], -1))[cells]
    G = np.concatenate([t1, t2_])
    if G.shape[0] == 0:
        raise OptionError(f"spacing {h:.3g} leaves no whole grid cell on the face; choose a smaller one")
    partner = index[::-1][keep]  # column j ↔ column −j, same row
    P = positions[keep]
    grid_uv = np.column_stack([A_[keep], B_[keep]])
    used = np.zeros(P.shape[0], dtype=bool)
    used[G.ravel()] = True
    remap = -np.ones(P.shape[0], dtype=np.int64)
    remap[used] = np.arange(int(used.sum()))  # the mirror of a used point is used, by symmetry of the cells
    out = TriMesh(P[used], remap[G], uvs=grid_uv[used])
    partner = remap[partner[used]]
    dist = np.linalg.norm(plane.reflect(out.vertices) - out.vertices[partner], axis=1)
    return out, _permutation_map(np.ascontiguousarray(partner), "dense", dist)


def _locate(
    uv: FloatArray, faces: IntArray, queries: FloatArray, k: int = 12
) -> tuple[IntArray, FloatArray, npt.NDArray[np.bool_]]:
    """The triangle containing each query point in the plane, its barycentric coordinates, whether inside.

    Candidates are the ``k`` triangles with the nearest centroids; a point
    outside every candidate (beyond the boundary or in a hole) takes the
    candidate where it is least outside, with its barycentric coordinates
    clipped to the triangle (the nearest point of the domain, roughly).
    """
    from scipy.spatial import cKDTree

    T = uv[faces]  # (m, 3, 2)
    k = min(k, faces.shape[0])
    _, cand = cKDTree(T.mean(axis=1)).query(queries, k=k)
    cand = cand.reshape(queries.shape[0], k)
    a, b, c = T[cand, 0], T[cand, 1], T[cand, 2]  # (q, k, 2)
    v0, v1, v2 = b - a, c - a, queries[:, None, :] - a
    den = v0[..., 0] * v1[..., 1] - v1[..., 0] * v0[..., 1]
    den = np.where(np.abs(den) > 0, den, np.finfo(float).tiny)
    beta = (v2[..., 0] * v1[..., 1] - v1[..., 0] * v2[..., 1]) / den
    gamma = (v0[..., 0] * v2[..., 1] - v2[..., 0] * v0[..., 1]) / den
    bary = np.stack([1.0 - beta - gamma, beta, gamma], axis=-1)  # (q, k, 3)
    best = np.argmax(bary.min(axis=-1), axis=1)
    rows = np.arange(queries.shape[0])
    inside = bary[rows, best].min(axis=1) >= -1e-9
    w = np.clip(bary[rows, best], 0.0, None)
    w /= w.sum(axis=1, keepdims=True)
    return cand[rows, best], w, inside
