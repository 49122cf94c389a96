"""Immutable geometry: :class:`TriMesh` and :class:`PointCloud`."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from functools import cached_property
from typing import Any

import numpy as np
import scipy.sparse as sp

from .._typing import Faces, FloatArray, IntArray, Vertices
from ..errors import (
    ArrayShapeError,
    FaceIndexError,
    NonFiniteVertexError,
    OptionError,
    check_integer,
    describe_indices,
)
from . import measures, topology
from .arrays import as_array, as_points, readonly

__all__ = ["TriMesh", "PointCloud", "MeshQuality", "COORDINATE_LIMIT"]

#: The largest coordinate magnitude a :class:`TriMesh` or :class:`PointCloud` holds, and the inverse of the
#: smallest non-zero extent: every computation then stays in float64 range, up to the fourth power of a length
#: (Heron's formula, products of two areas) with a margin of 1e7 (the range is about 1e±308).
COORDINATE_LIMIT = 1e75


def _check_coordinate_range(name: str, a: FloatArray) -> None:
    """Refuse points beyond :data:`COORDINATE_LIMIT`, or spanning less than its inverse (but not nothing)."""
    if a.size == 0:
        return
    big = np.abs(a).max(axis=1)
    bad = np.flatnonzero(big >= COORDINATE_LIMIT)
    if bad.size:
        raise NonFiniteVertexError(
            f"{name}: {describe_indices(bad)} rows have coordinates of magnitude {float(big.max()):.3g} >= "
            f"{COORDINATE_LIMIT:.0e}, whose fourth powers (squared areas) overflow float64; rescale them",
            vertices=bad,
        )
    extent = float((a.max(axis=0) - a.min(axis=0)).max())
    if 0.0 < extent < 1.0 / COORDINATE_LIMIT:
        raise NonFiniteVertexError(
            f"{name} span only {extent:.3g} (less than {1.0 / COORDINATE_LIMIT:.0e}), so the fourth powers "
            "of their "
            "distances (squared areas) underflow float64; rescale them"
        )


def _as_faces(values: object, n_vertices: int) -> Faces:
    a = as_array("faces", values)
    if a.size == 0 and a.ndim <= 2:
        a = a.reshape(0, 3)
    if a.ndim != 2 or a.shape[1] != 3:
        raise ArrayShapeError(
            f"faces must have shape (m, 3) (triangles); got {a.shape}"
            + (" (transposed?)" if a.ndim == 2 and a.shape[0] == 3 else "")
        )
    if not np.issubdtype(a.dtype, np.integer):
        if (np.issubdtype(a.dtype, np.floating) and np.all(np.isfinite(a)) and np.all(a == np.round(a))
                and np.all(np.abs(a) < 2.0**62)):
            a = a.astype(np.int64)
        else:
            raise ArrayShapeError(f"faces must hold integer vertex indices; got dtype {a.dtype}")
    a = np.array(a, dtype=np.int64, order="C", copy=True)
    if a.size == 0 or (a.min() >= 0 and a.max() < n_vertices):
        return readonly(a)
    bad = np.flatnonzero(((a < 0) | (a >= n_vertices)).any(axis=1))
    if bad.size:
        raise FaceIndexError(
            f"{describe_indices(bad)} faces refer to vertex indices outside 0..{n_vertices - 1}"
            f" (first: face {bad[0]} = {a[bad[0]].tolist()})",
            faces=bad,
        )
    return readonly(a)


# : how far float colours may stray outside [0, 1] and be clipped (averages of colours in [0, 1] do, by
# rounding)
_COLOR_TOLERANCE = 1e-9


def _as_colors(values: object, n: int) -> FloatArray:
    a = as_array("colors", values)
    if a.ndim != 2 or a.shape[0] != n or a.shape[1] not in (3, 4):
        raise ArrayShapeError(f"colors must have shape ({n}, 3) or ({n}, 4); got {a.shape}")
    if np.issubdtype(a.dtype, np.integer):
        if a.min(initial=0) < 0 or a.max(initial=0) > 255:
            raise ArrayShapeError("integer colors must lie in 0..255")
        a = a.astype(np.float64) / 255.0
    a = np.array(a, dtype=np.float64, order="C", copy=True)
    tol = _COLOR_TOLERANCE
    bad = np.flatnonzero(~(np.isfinite(a) & (a >= -tol) & (a <= 1.0 + tol)).all(axis=1))
    if bad.size:
        raise ArrayShapeError(
            f"float colors must be finite and lie in [0, 1] (within {tol:g}); {describe_indices(bad)} "
            "vertices "
            "do not",
            vertices=bad,
        )
    np.clip(a, 0.0, 1.0, out=a)
    return readonly(a)


@dataclass(frozen=True)
class MeshQuality:
    """Triangle quality statistics of a mesh (angles in degrees).

    ``aspect_ratio`` of a triangle is ``l_max (a + b + c) / (4 √3 A)``: 1 for
    an equilateral triangle, growing without bound for needles and caps.
    """

    min_angle: float
    max_angle: float
    min_aspect_ratio: float
    mean_aspect_ratio: float
    max_aspect_ratio: float
    min_edge_length: float
    mean_edge_length: float
    max_edge_length: float
    n_obtuse: int
    n_degenerate: int


@dataclass(frozen=True, eq=False)
class TriMesh:
    """A triangle mesh: immutable arrays and cached derived quantities.

    Parameters
    ----------
    vertices : (n, 3) array_like of float
        Vertex positions; stored as read-only C-contiguous float64.
    faces : (m, 3) array_like of int
        Vertex indices of each triangle (counter-clockwise seen from outside
        for an outward normal); stored as read-only int64.
    colors : (n, 3) or (n, 4) array_like, optional
        Per-vertex RGB(A): floats in [0, 1], or integers in 0..255 (divided
        by 255).  Stored as float64 in [0, 1]; floats up to
        1e-9 outside the interval, as averages
        of colours produce, are clipped to it, larger excursions refused.
    uvs : (n, 2) array_like of float, optional
        Per-vertex texture coordinates.

    Notes
    -----
    The constructor checks only what is cheap: shapes, dtypes, finite
    coordinates within ``±COORDINATE_LIMIT`` (1e75, so that no computation
    overflows) and face indices in range.  Manifoldness, orientation,
    duplicates and degenerate faces are checked by
    :func:`spmorph.geometry.validate` and reported by
    :func:`spmorph.geometry.inspect`.

    Examples
    --------
    >>> mesh = TriMesh([[0, 0, 0], [1, 0, 0], [0, 1, 0]], [[0, 1, 2]])
    >>> mesh.n_vertices, mesh.n_faces, float(mesh.area)
    (3, 1, 0.5)
    """

    vertices: Vertices
    faces: Faces
    colors: FloatArray | None = None
    uvs: FloatArray | None = None

    def __post_init__(self) -> None:
        V = as_points(self.vertices, "vertices")
        _check_coordinate_range("vertices", V)
        object.__setattr__(self, "vertices", V)
        object.__setattr__(self, "faces", _as_faces(self.faces, V.shape[0]))
        if self.colors is not None:
            object.__setattr__(self, "colors", _as_colors(self.colors, V.shape[0]))
        if self.uvs is not None:
            uv = as_points(self.uvs, "uvs", columns=2)
            if uv.shape[0] != V.shape[0]:
                raise ArrayShapeError(f"uvs must have shape ({V.shape[0]}, 2); got {uv.shape}")
            object.__setattr__(self, "uvs", uv)

    def __repr__(self) -> str:
        extra = (", colors" if self.colors is not None else "") + (", uvs" if self.uvs is not None else "")
        return f"TriMesh(n_vertices={self.n_vertices}, n_faces={self.n_faces}{extra})"

    # -- construction -------------------------------------------------------
    def replace(self, **changes: object) -> TriMesh:
        """A new mesh with some fields replaced (checked like a new mesh).

        Vertex attributes that no longer fit (``colors``/``uvs`` when the
        vertex count changes) must be replaced too.

        Parameters
        ----------
        **changes
            New values for ``vertices``, ``faces``, ``colors`` or ``uvs``.

        Returns
        -------
        TriMesh

        Raises
        ------
        MeshError
            As the constructor, for the new values.
        """
        fields: dict[str, Any] = {"vertices": self.vertices, "faces": self.faces, "colors": self.colors,
                                  "uvs": self.uvs}
        fields.update(changes)
        return TriMesh(**fields)

    # -- other libraries ---------------------------------------------------------
    def _colors_uint8(self) -> np.ndarray | None:
        return None if self.colors is None else np.rint(np.asarray(self.colors) * 255.0).astype(np.uint8)

    def to_trimesh(self) -> Any:
        """A :class:`trimesh.Trimesh` with the same vertices (in order, ``process=False``) and faces.

        Colours become its vertex colours (uint8); texture coordinates, when
        there are no colours, its ``TextureVisuals`` UVs.  Needs trimesh
        (``pip install "spmorph[interop]"``).

        Returns
        -------
        trimesh.Trimesh
        """
        from .._optional import require

        trimesh = require("trimesh", "interop", purpose="TriMesh.to_trimesh")
        kwargs: dict[str, Any] = {}
        if self.colors is not None:
            kwargs["vertex_colors"] = self._colors_uint8()
        elif self.uvs is not None:
            kwargs["visual"] = trimesh.visual.TextureVisuals(uv=np.array(self.uvs))
        return trimesh.Trimesh(np.array(self.vertices), np.array(self.faces), process=False, **kwargs)

    def to_pyvista(self, fields: Mapping[str, object] | None = None) -> Any:
        """A :class:`pyvista.PolyData` of the triangles, with colours and fields as point data.

        Parameters
        ----------
        fields : mapping of str to (n,) or (n, k) arrays, optional
            Vertex functions (eigenvectors, curvatures, ...) stored as point
            data under their names.

        Returns
        -------
        pyvista.PolyData

        Notes
        -----
        Colours are the uint8 ``"RGB"``/``"RGBA"`` point array (shown as
        colours by ``plot(rgb=True)`` and read as colours by VTK),
        texture coordinates the active texture coordinates.  Needs PyVista
        (``pip install "spmorph[viz]"``).
        """
        from .._optional import require

        pv = require("pyvista", "viz", purpose="TriMesh.to_pyvista")
        poly = pv.PolyData.from_regular_faces(np.array(self.vertices), np.array(self.faces))
        if self.colors is not None:
            poly.point_data["RGB" if self.colors.shape[1] == 3 else "RGBA"] = self._colors_uint8()
        if self.uvs is not None:
            poly.active_texture_coordinates = np.array(self.uvs)
        for name, values in (fields or {}).items():
            a = np.asarray(values)
            if a.shape[:1] != (self.n_vertices,):
                raise ArrayShapeError(f"field {name!r} must have {self.n_vertices} rows (one per vertex); "
                                      f"got shape {a.shape}")
            poly.point_data[str(name)] = a
        return poly

    def to_lapy(self) -> Any:
        """A :class:`lapy.TriaMesh` of the same vertices and faces (lapy keeps no colours).

        Needs lapy (``pip install "spmorph[interop]"``).

        Returns
        -------
        lapy.TriaMesh
        """
        from .._optional import require

        lapy = require("lapy", "interop", purpose="TriMesh.to_lapy")
        return lapy.TriaMesh(np.array(self.vertices), np.array(self.faces))

    def transformed(
        self, matrix: np.ndarray | None = None, *, translate: object = 0.0, scale: float = 1.0
    ) -> TriMesh:
        """A new mesh with vertices ``scale * vertices @ matrix.T + translate``.

        Parameters
        ----------
        matrix : (3, 3) array of float, optional
            A linear map (a rotation, a reflection); the identity by default.
        translate : (3,) array of float or float, optional
            Added after the map and the scale.
        scale : float, optional
            A uniform factor.

        Returns
        -------
        TriMesh
            The same faces, colours and UVs.
        """
        V = np.asarray(self.vertices)
        if matrix is not None:
            V = V @ np.asarray(matrix, dtype=np.float64).T
        return self.replace(vertices=scale * V + np.asarray(translate, dtype=np.float64))

    # -- counts ---------------------------------------------------------------
    @property
    def n_vertices(self) -> int:
        """Number of vertices."""
        return int(self.vertices.shape[0])

    @property
    def n_faces(self) -> int:
        """Number of faces."""
        return int(self.faces.shape[0])

    @property
    def n_edges(self) -> int:
        """Number of edges."""
        return int(self.edges.shape[0])

    # -- measures -------------------------------------------------------------
    @cached_property
    def edge_lengths(self) -> FloatArray:
        """(m, 3) length of the edge opposite each corner (gathered from :attr:`unique_edge_lengths`)."""
        return readonly(self.unique_edge_lengths[self.face_edges])

    @cached_property
    def unique_edge_lengths(self) -> FloatArray:
        """(e,) length of each edge of :attr:`edges`."""
        E, V = self.edges, self.vertices
        d = V[E[:, 1]] - V[E[:, 0]]
        return readonly(np.sqrt(np.einsum("ij,ij->i", d, d)))

    @cached_property
    def face_normals(self) -> FloatArray:
        """(m, 3) unit normals (zero for degenerate faces)."""
        N = measures.face_normals_unnormalized(self.vertices, self.faces)
        norm = np.linalg.norm(N, axis=1, keepdims=True)
        return readonly(np.divide(N, norm, out=np.zeros_like(N), where=norm > 0))

    @cached_property
    def face_areas(self) -> FloatArray:
        """(m,) triangle areas."""
        return readonly(measures.face_areas(self.vertices, self.faces))

    @cached_property
    def area(self) -> float:
        """Total surface area."""
        return float(self.face_areas.sum())

    @cached_property
    def corner_angles(self) -> FloatArray:
        """(m, 3) interior angle at each corner, radians."""
        return readonly(measures.corner_angles(self.vertices, self.faces))

    @cached_property
    def cotangents(self) -> FloatArray:
        """(m, 3) cotangent of each corner angle (±inf at degenerate corners)."""
        return readonly(measures.cotangents(self.vertices, self.faces))

    @cached_property
    def bounding_box(self) -> FloatArray:
        """(2, 3) minimum and maximum corner of the axis-aligned bounding box."""
        if self.n_vertices == 0:
            return readonly(np.zeros((2, 3)))
        return readonly(np.stack([self.vertices.min(axis=0), self.vertices.max(axis=0)]))

    # -- topology -------------------------------------------------------------
    @cached_property
    def edge_topology(self) -> topology.EdgeTopology:
        """Unique edges, the edge opposite each corner and the face count of each edge."""
        topo = topology.edge_topology(self.faces, self.n_vertices)
        for a in (topo.edges, topo.face_edges, topo.edge_face_counts):
            a.flags.writeable = False
        return topo

    @property
    def edges(self) -> IntArray:
        """(e, 2) unique undirected edges ``(i, j)``, ``i < j``."""
        return self.edge_topology.edges

    @property
    def face_edges(self) -> IntArray:
        """(m, 3) index into :attr:`edges` of the edge opposite each corner."""
        return self.edge_topology.face_edges

    @property
    def edge_face_counts(self) -> IntArray:
        """(e,) number of faces on each edge (1: boundary, 2: manifold interior)."""
        return self.edge_topology.edge_face_counts

    @cached_property
    def vertex_faces(self) -> sp.csr_array:
        """(n, m) sparse incidence of vertices and faces; row ``v`` lists the faces at ``v``."""
        return topology.vertex_face_adjacency(self.faces, self.n_vertices)

    @cached_property
    def boundary_edges(self) -> IntArray:
        """(b, 2) edges used by exactly one face."""
        return readonly(self.edges[self.edge_face_counts == 1])

    @cached_property
    def boundary_loops(self) -> list[IntArray]:
        """Boundary loops, each the vertex sequence in face orientation."""
        return topology.boundary_loops(self.faces, self.edge_topology)

    @cached_property
    def n_boundary_loops(self) -> int:
        """Number of boundary loops (components of the boundary edge graph)."""
        b = self.boundary_edges
        if b.size == 0:
            return 0
        used, relabel = np.unique(b, return_inverse=True)
        count, _ = topology.connected_component_labels(relabel.reshape(b.shape), used.size)
        return count

    @cached_property
    def _components(self) -> tuple[int, IntArray]:
        return topology.connected_component_labels(self.edges, self.n_vertices)

    @property
    def n_components(self) -> int:
        """Connected components of the edge graph (an unused vertex counts as one)."""
        return self._components[0]

    @property
    def component_labels(self) -> IntArray:
        """(n,) component index of each vertex."""
        return readonly(self._components[1])

    @cached_property
    def euler_characteristic(self) -> int:
        """χ = V − E + F."""
        return self.n_vertices - self.n_edges + self.n_faces

    @cached_property
    def genus(self) -> int:
        """Total genus, from ``χ = Σ_c (2 − 2 g_c − b_c)``, for a manifold mesh.

        Equals ``(2 C − χ − B) / 2`` with C components and B boundary loops.
        """
        return (2 * self.n_components - self.euler_characteristic - self.n_boundary_loops) // 2

    @cached_property
    def is_closed(self) -> bool:
        """True when every edge has exactly two faces."""
        return bool(self.n_faces > 0 and np.all(self.edge_face_counts == 2))

    @cached_property
    def quality(self) -> MeshQuality:
        """Angle, aspect-ratio and edge-length statistics, counts of obtuse and degenerate faces."""
        L = self.edge_lengths
        if self.n_faces == 0:
            nan = float("nan")
            return MeshQuality(nan, nan, nan, nan, nan, nan, nan, nan, 0, 0)
        ang = np.degrees(self.corner_angles)
        A = self.face_areas
        with np.errstate(divide="ignore", invalid="ignore"):
            aspect = L.max(axis=1) * L.sum(axis=1) / (4.0 * np.sqrt(3.0) * A)
        aspect = np.where(A > 0, aspect, np.inf)
        edge_len = self.unique_edge_lengths
        return MeshQuality(
            min_angle=float(ang.min()),
            max_angle=float(ang.max()),
            min_aspect_ratio=float(aspect.min()),
            mean_aspect_ratio=float(np.mean(aspect[np.isfinite(aspect)]))
            if np.isfinite(aspect).any()
            else float("inf"),
            max_aspect_ratio=float(aspect.max()),
            min_edge_length=float(edge_len.min()),
            mean_edge_length=float(edge_len.mean()),
            max_edge_length=float(edge_len.max()),
            n_obtuse=int(np.count_nonzero(ang.max(axis=1) > 90.0)),
            n_degenerate=int(np.count_nonzero(measures.degenerate_mask(A, L.max(axis=1)))),
        )


@dataclass(frozen=True, eq=False)
class PointCloud:
    """A set of points in R³, or in ``R^d`` for any ``d >= 1`` (optionally with normals and colours).

    Parameters
    ----------
    points : (n, d) array_like of float
        Positions; stored as read-only C-contiguous float64.
    normals : (n, d) array_like of float, optional
    colors : (n, 3) or (n, 4) array_like, optional
        As for :class:`TriMesh`.
    dimension : int, default 3
        The ambient dimension ``d >= 1`` the points must have.  It is 3
        unless said otherwise, so that a transposed or 2-column array is
        caught rather than taken for a cloud in another space; say
        ``dimension=4`` for points on ``S³ ⊂ R⁴``.

    Examples
    --------
    >>> cloud = PointCloud(np.eye(3))
    >>> cloud.n_points
    3
    >>> PointCloud(np.eye(4), dimension=4).dimension
    4
    """

    points: FloatArray
    normals: FloatArray | None = None
    colors: FloatArray | None = None
    dimension: int = 3

    def __post_init__(self) -> None:
        try:  # the dimension is the points' shape, so a bad one is a shape error
            d = check_integer("dimension", self.dimension, minimum=1)
        except OptionError as exc:
            raise ArrayShapeError(str(exc)) from None
        object.__setattr__(self, "dimension", d)
        P = as_points(self.points, "points", columns=d)
        _check_coordinate_range("points", P)
        object.__setattr__(self, "points", P)
        if self.normals is not None:
            N = as_points(self.normals, "normals", columns=d)
            if N.shape[0] != P.shape[0]:
                raise ArrayShapeError(f"normals must have shape ({P.shape[0]}, {d}); got {N.shape}")
            object.__setattr__(self, "normals", N)
        if self.colors is not None:
            object.__setattr__(self, "colors", _as_colors(self.colors, P.shape[0]))

    def __repr__(self) -> str:
        dim = "" if self.dimension == 3 else f", dimension={self.dimension}"
        return f"PointCloud(n_points={self.n_points}{dim})"

    @property
    def n_points(self) -> int:
        """Number of points."""
        return int(self.points.shape[0])

    @cached_property
    def kdtree(self):  # noqa: ANN201 - scipy type
        """A :class:`scipy.spatial.cKDTree` over the points, built once."""
        from scipy.spatial import cKDTree

        return cKDTree(self.points)

    @classmethod
    def from_mesh(cls, mesh: TriMesh) -> PointCloud:
        """The vertices of a mesh as a point cloud (colours kept).

        Parameters
        ----------
        mesh : TriMesh

        Returns
        -------
        PointCloud
            ``(n, 3)`` points, with the mesh's colours.
        """
        return cls(mesh.vertices, colors=mesh.colors)
