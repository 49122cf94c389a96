"""Per-face measures: edge lengths, areas, corner angles and cotangents.

Corner convention (used throughout spmorph): corner ``i`` of face ``f`` sits at
vertex ``faces[f, i]``; the edge *opposite* that corner joins
``faces[f, (i + 1) % 3]`` and ``faces[f, (i + 2) % 3]``, and
``lengths[f, i]`` is its length.  Every quantity is an ``(m, 3)`` array in this
corner order, so operators can be written once on edge lengths (intrinsic
geometry) and used from positions through a thin wrapper, as gpytoolbox does.
"""

from __future__ import annotations

import numpy as np

from .._typing import Faces, FloatArray, Vertices

__all__ = [
    "orient_faces_along",
    "DEGENERATE_RTOL",
    "degenerate_mask",
    "edge_vectors",
    "edge_lengths",
    "face_normals_unnormalized",
    "face_areas",
    "face_areas_from_lengths",
    "areas_and_longest",
    "corner_areas",
    "corner_angles",
    "corner_angles_from_lengths",
    "cotangents",
    "cotangents_from_lengths",
]


#: Relative area at or below which a triangle counts as degenerate: ``A <= DEGENERATE_RTOL · l_max²``.
#: Validation, mesh quality, the cotangent operators, finite elements and intrinsic triangulations all
#: use this one threshold, so that a face one of them calls degenerate is degenerate for all.
DEGENERATE_RTOL = 1e-12


def degenerate_mask(areas: FloatArray, longest: FloatArray, *, rtol: float = DEGENERATE_RTOL) -> np.ndarray:
    """Which faces are (numerically) of zero area: ``A <= rtol · l_max²``.

    Parameters
    ----------
    areas : (m,) array of float
        Face areas.
    longest : (m,) array of float
        The longest edge length of each face.
    rtol : float, optional
        The relative threshold; :data:`DEGENERATE_RTOL` by default.

    Returns
    -------
    (m,) ndarray of bool
        True for a degenerate face (a face repeating a vertex included: its area is 0).
    """
    return np.asarray(areas) <= rtol * np.asarray(longest) ** 2


def _corners(vertices: Vertices, faces: Faces) -> tuple[FloatArray, FloatArray, FloatArray]:
    V = np.asarray(vertices)
    return V[faces[:, 0]], V[faces[:, 1]], V[faces[:, 2]]


def _dot(a: FloatArray, b: FloatArray) -> FloatArray:
    return np.einsum("ij,ij->i", a, b)


def edge_vectors(vertices: Vertices, faces: Faces) -> FloatArray:
    """Vectors of the edges opposite each corner, ``(m, 3, 3)``.

    ``edge_vectors[f, i]`` points from ``faces[f, i+1]`` to ``faces[f, i+2]``.

    Parameters
    ----------
    vertices : (n, 3) array of float
        Vertex positions.
    faces : (m, 3) array of int
        Vertex indices per face.

    Returns
    -------
    (m, 3, 3) ndarray of float64
    """
    p0, p1, p2 = _corners(vertices, faces)
    return np.stack([p2 - p1, p0 - p2, p1 - p0], axis=1)


def edge_lengths(vertices: Vertices, faces: Faces) -> FloatArray:
    """Length of the edge opposite each corner, ``(m, 3)``.

    Parameters
    ----------
    vertices : (n, 3) array of float
        Vertex positions.
    faces : (m, 3) array of int
        Vertex indices per face.

    Returns
    -------
    (m, 3) ndarray of float64
    """
    p0, p1, p2 = _corners(vertices, faces)
    out = np.empty((faces.shape[0], 3))
    for c, e in enumerate((p2 - p1, p0 - p2, p1 - p0)):
        out[:, c] = np.sqrt(_dot(e, e))
    return out


def face_normals_unnormalized(vertices: Vertices, faces: Faces) -> FloatArray:
    """Cross products ``(p1 - p0) × (p2 - p0)``, ``(m, 3)``; their norm is twice the area.

    Parameters
    ----------
    vertices : (n, 3) array of float
        Vertex positions.
    faces : (m, 3) array of int
        Vertex indices per face.

    Returns
    -------
    (m, 3) ndarray of float64
    """
    p0, p1, p2 = _corners(vertices, faces)
    return np.cross(p1 - p0, p2 - p0)


def face_areas(vertices: Vertices, faces: Faces) -> FloatArray:
    """Triangle areas from positions, ``(m,)``.

    Parameters
    ----------
    vertices : (n, 3) array of float
        Vertex positions.
    faces : (m, 3) array of int
        Vertex indices per face.

    Returns
    -------
    (m,) ndarray of float64
    """
    N = face_normals_unnormalized(vertices, faces)
    return 0.5 * np.sqrt(_dot(N, N))


def _sorted_columns(lengths: FloatArray) -> tuple[FloatArray, FloatArray, FloatArray]:
    """Per row, the largest, middle and smallest value, selected exactly (no arithmetic)."""
    L = np.asarray(lengths, dtype=np.float64)
    x, y, z = L[:, 0], L[:, 1], L[:, 2]
    a = np.maximum(np.maximum(x, y), z)
    c = np.minimum(np.minimum(x, y), z)
    x_mid = ((x <= y) & (x >= z)) | ((x >= y) & (x <= z))
    y_mid = ((y <= x) & (y >= z)) | ((y >= x) & (y <= z))
    b = np.where(x_mid, x, np.where(y_mid, y, z))
    return a, b, c


def face_areas_from_lengths(lengths: FloatArray) -> FloatArray:
    """Triangle areas from edge lengths by Kahan's stable form of Heron's formula.

    Lengths that violate the triangle inequality give area 0 (not NaN).

    Parameters
    ----------
    lengths : (m, 3) array of float
        The length of the edge opposite each corner.

    Returns
    -------
    (m,) ndarray of float64

    Notes
    -----
    With ``a >= b >= c``,
    ``A = ¼ √((a + (b + c)) (c − (a − b)) (c + (a − b)) (a + (b − c)))``
    (W. Kahan, "Miscalculating area and angles of a needle-like triangle", 2014).

    Examples
    --------
    >>> float(face_areas_from_lengths(np.array([[3.0, 4.0, 5.0]]))[0])
    6.0
    """
    return areas_and_longest(lengths)[0]


def areas_and_longest(lengths: FloatArray) -> tuple[FloatArray, FloatArray]:
    """Kahan areas (see :func:`face_areas_from_lengths`) and the longest edge of each face.

    Parameters
    ----------
    lengths : (m, 3) array of float
        The length of the edge opposite each corner.

    Returns
    -------
    areas : (m,) ndarray of float64
    longest : (m,) ndarray of float64
    """
    a, b, c = _sorted_columns(lengths)
    q = (a + (b + c)) * (c - (a - b)) * (c + (a - b)) * (a + (b - c))
    return 0.25 * np.sqrt(np.maximum(q, 0.0)), a


def corner_angles(vertices: Vertices, faces: Faces) -> FloatArray:
    """Interior angle at each corner in radians, ``(m, 3)``, from positions.

    Uses ``atan2(|u × v|, u · v)`` (accurate for needles and near-flat
    angles); ``|u × v|`` is twice the face area at every corner.

    Parameters
    ----------
    vertices : (n, 3) array of float
        Vertex positions.
    faces : (m, 3) array of int
        Vertex indices per face.

    Returns
    -------
    (m, 3) ndarray of float64
        Radians; the three of a face sum to π.
    """
    p0, p1, p2 = _corners(vertices, faces)
    e = (p2 - p1, p0 - p2, p1 - p0)
    N = np.cross(e[2], -e[1])
    twice_area = np.sqrt(_dot(N, N))
    out = np.empty((faces.shape[0], 3))
    for c in range(3):
        out[:, c] = np.arctan2(twice_area, -_dot(e[(c + 1) % 3], e[(c + 2) % 3]))
    return out


def corner_angles_from_lengths(lengths: FloatArray) -> FloatArray:
    """Interior angles from edge lengths by the law of cosines, ``(m, 3)``.

    Parameters
    ----------
    lengths : (m, 3) array of float
        The length of the edge opposite each corner.

    Returns
    -------
    (m, 3) ndarray of float64
        Radians.
    """
    L = np.asarray(lengths, dtype=np.float64)
    sq = L * L
    four_area = 4.0 * face_areas_from_lengths(L)
    # atan2(4A, b² + c² − a²) is the angle opposite a, stable unlike arccos.
    return np.arctan2(four_area[:, None], sq.sum(axis=1, keepdims=True) - 2.0 * sq)


def cotangents(vertices: Vertices, faces: Faces) -> FloatArray:
    """Cotangent of the angle at each corner, ``(m, 3)``, from positions.

    ``cot = (u · v) / |u × v|``; a degenerate corner gives ``±inf`` (or NaN
    for a zero-length edge): operators apply their ``degenerate`` policy first.

    Parameters
    ----------
    vertices : (n, 3) array of float
        Vertex positions.
    faces : (m, 3) array of int
        Vertex indices per face.

    Returns
    -------
    (m, 3) ndarray of float64
    """
    p0, p1, p2 = _corners(vertices, faces)
    e = (p2 - p1, p0 - p2, p1 - p0)
    N = np.cross(e[2], -e[1])
    twice_area = np.sqrt(_dot(N, N))
    out = np.empty((faces.shape[0], 3))
    with np.errstate(divide="ignore", invalid="ignore"):
        for c in range(3):
            out[:, c] = -_dot(e[(c + 1) % 3], e[(c + 2) % 3]) / twice_area
    return out


def cotangents_from_lengths(lengths: FloatArray) -> FloatArray:
    """Cotangents from edge lengths: ``cot αᵢ = (lⱼ² + lₖ² − lᵢ²) / (4A)``, ``(m, 3)``.

    Parameters
    ----------
    lengths : (m, 3) array of float
        The length of the edge opposite each corner.

    Returns
    -------
    (m, 3) ndarray of float64
        ``±inf`` or NaN where the area is 0.
    """
    L = np.asarray(lengths, dtype=np.float64)
    sq = L * L
    area = face_areas_from_lengths(L)
    num = sq.sum(axis=1, keepdims=True) - 2.0 * sq
    with np.errstate(divide="ignore", invalid="ignore"):
        return num / (4.0 * area[:, None])


def corner_areas(areas: FloatArray, squared: FloatArray, cot: FloatArray, kind: str = "mixed") -> FloatArray:
    """Each corner's share of its face's area, ``(m, 3)`` (corner convention of this module).

    ``kind="barycentric"``: a third each.  ``"voronoi"``: the circumcentric
    share ``(l_{c+1}² cot θ_{c+1} + l_{c+2}² cot θ_{c+2}) / 8`` (negative at
    an obtuse corner's neighbours).  ``"mixed"`` (Meyer, Desbrun, Schröder &
    Barr 2002): Voronoi in a non-obtuse triangle; in an obtuse one, half the
    area to the obtuse corner and a quarter to each other one.

    Parameters
    ----------
    areas : (m,) ndarray
    squared : (m, 3) ndarray
        Squared edge lengths, ``squared[f, c]`` opposite corner ``c``.
    cot : (m, 3) ndarray
        Cotangents of the corner angles.
    kind : {"barycentric", "voronoi", "mixed"}, optional

    Returns
    -------
    (m, 3) ndarray of float64
        The three shares of a face sum to its area.

    Examples
    --------
    >>> a, sq, ct = np.array([0.5]), np.array([[2.0, 1.0, 1.0]]), np.array([[0.0, 1.0, 1.0]])
    >>> corner_areas(a, sq, ct, "mixed").tolist()   # right angle at corner 0: Voronoi shares
    [[0.25, 0.125, 0.125]]
    """
    if kind == "barycentric":
        return np.repeat(areas[:, None] / 3.0, 3, axis=1)
    t = squared * cot
    corner = np.empty_like(t)
    corner[:, 0] = t[:, 1] + t[:, 2]
    corner[:, 1] = t[:, 2] + t[:, 0]
    corner[:, 2] = t[:, 0] + t[:, 1]
    corner *= 0.125
    if kind == "mixed":
        # corner c is obtuse when l_c² > l_{c+1}² + l_{c+2}² (i.e. its cotangent is negative)
        obtuse_corner = cot < 0.0
        obtuse = np.flatnonzero(obtuse_corner.any(axis=1))
        corner[obtuse] = np.where(obtuse_corner[obtuse], 0.5, 0.25) * areas[obtuse, None]
    return corner


def orient_faces_along(vertices: Vertices, faces: Faces, normals: FloatArray) -> Faces:
    """Faces reordered so that each one's normal ``(p1 − p0) × (p2 − p0)`` agrees with a given direction.

    Parameters
    ----------
    vertices : (n, 3) ndarray of float
        Vertex positions.
    faces : (m, 3) ndarray of int
        Triangles.
    normals : (m, 3) ndarray of float
        A direction per face (an outward normal, a hull facet's normal).

    Returns
    -------
    (m, 3) ndarray of int
        A copy of ``faces`` with columns 1 and 2 swapped where the face's
        normal points against ``normals``.

    Examples
    --------
    >>> V = np.array([[0.0, 0, 0], [1, 0, 0], [0, 1, 0]])
    >>> orient_faces_along(V, np.array([[0, 1, 2]]), np.array([[0.0, 0, -1]])).tolist()
    [[0, 2, 1]]
    """
    p0 = vertices[faces[:, 0]]
    cross = np.cross(vertices[faces[:, 1]] - p0, vertices[faces[:, 2]] - p0)
    flip = np.einsum("ij,ij->i", cross, normals) < 0.0
    out = faces.copy()
    out[flip, 1], out[flip, 2] = faces[flip, 2], faces[flip, 1]
    return out
