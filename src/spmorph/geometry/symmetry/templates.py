"""Symmetric templates and controlled asymmetry of faces.

* :func:`symmetric_template` averages a face (or a set in correspondence)
  with its mirror image; :func:`symmetrize_faces` gives it a triangulation
  that the mirror maps onto itself.
* :func:`controlled_asymmetry` enlarges one side of a face by ``p`` %
  (optionally smoothed over a band, :func:`asymmetry_profile`).
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Literal

import numpy as np

from ..._typing import FloatArray, IntArray
from ...errors import ArrayShapeError, MeshError, OptionError, check_choice
from ..mesh import TriMesh
from .correspondence import MirrorMap
from .planes import Plane

__all__ = ["symmetrize_faces", "symmetric_template", "asymmetry_profile", "controlled_asymmetry"]


def symmetrize_faces(faces: IntArray, partner: IntArray, side: FloatArray) -> IntArray:
    """A triangulation that the vertex involution ``partner`` maps onto itself.

    Keeps the faces with no vertex on the negative side (``side < 0``), adds
    their mirror images (orientation reversed, since a reflection reverses
    it), and keeps the faces straddling the midline whose mirror image is
    also a face.  Midline vertices (``partner[i] == i``) have ``side == 0``.

    Parameters
    ----------
    faces : (m, 3) array_like of int
        The triangulation.
    partner : (n,) array_like of int
        The mirror vertex of each vertex (an involution).
    side : (n,) array_like of float
        Which side of the plane each vertex is on (e.g. its signed distance).

    Returns
    -------
    (m, 3) ndarray of int64
        As many faces as ``faces``; mapped onto themselves by ``partner``.

    Raises
    ------
    MeshError
        When the result has a different number of faces (the midline runs
        through triangles rather than along edges, so no symmetric
        triangulation on these vertices is this simple).
    """
    F = np.asarray(faces, dtype=np.int64)
    s = np.sign(np.where(np.asarray(partner) == np.arange(len(partner)), 0.0, side))[F]
    keep = F[(s >= 0).all(axis=1) & (s > 0).any(axis=1)]
    mirrored = np.asarray(partner)[keep][:, ::-1]
    straddle = F[(s > 0).any(axis=1) & (s < 0).any(axis=1)]
    on_line = F[(s == 0).all(axis=1)]
    key = {tuple(sorted(f)) for f in F.tolist()}
    if straddle.size:
        straddle = straddle[[tuple(sorted(f)) in key for f in np.asarray(partner)[straddle].tolist()]]
    out = np.concatenate([keep, mirrored, straddle, on_line])
    if out.shape[0] != F.shape[0]:
        raise MeshError(f"could not make the triangulation symmetric ({out.shape[0]} faces from "
                        f"{F.shape[0]}): the midline does not run along edges; "
                        "keep the faces with connectivity='keep'")
    return out


def symmetric_template(
    meshes: TriMesh | Sequence[TriMesh],
    mirror: MirrorMap,
    plane: Plane,
    *,
    connectivity: Literal["mirror", "keep"] = "mirror",
) -> TriMesh:
    """The average of a face (or of faces in correspondence) and its mirror image.

    ``V_sym = (V̄ + S(P V̄)) / 2`` with ``V̄`` the mean shape, ``S`` the
    reflection in ``plane`` and ``P`` the mirror correspondence.  For a
    vertex involution the result is exactly symmetric: ``S(V_sym) = P V_sym``,
    and midline vertices lie on the plane.

    Parameters
    ----------
    meshes : TriMesh or sequence of TriMesh
        One face, or several in dense correspondence (same vertex count and
        faces; the first one's faces are used).
    mirror : MirrorMap
        The left–right correspondence of their vertices (of the first mesh).
    plane : Plane
        The mid-sagittal plane.
    connectivity : {"mirror", "keep"}
        ``"mirror"`` (for an involution): replace the faces by a triangulation
        the mirror maps onto itself (:func:`symmetrize_faces`), so that the
        template is symmetric as a mesh, not only as a point set; ``"keep"``:
        the faces of the first mesh.

    Returns
    -------
    TriMesh
        The template, with the vertex labelling of the first mesh.

    Raises
    ------
    ArrayShapeError
        When the meshes and the mirror map differ in vertex count.
    OptionError
        For no mesh, or ``"mirror"`` with a map that is not a vertex involution.
    MeshError
        For ``"mirror"`` when no symmetric triangulation of these vertices is
        found (:func:`symmetrize_faces`).

    Examples
    --------
    >>> from spmorph.geometry.symmetry import mirror_correspondence, synthetic_face
    >>> face = synthetic_face(8)
    >>> bent = controlled_asymmetry(face, Plane([1.0, 0, 0], 0.0), 20)
    >>> m = mirror_correspondence(face, Plane([1.0, 0, 0], 0.0))
    >>> t = symmetric_template(bent, m, Plane([1.0, 0, 0], 0.0))
    >>> bool(np.allclose(t.vertices[m.partner] * [-1, 1, 1], t.vertices))
    True
    """
    check_choice("connectivity", connectivity, ("mirror", "keep"))
    group = [meshes] if isinstance(meshes, TriMesh) else list(meshes)
    if not group:
        raise OptionError("give at least one mesh")
    n = group[0].n_vertices
    bad = [i for i, g in enumerate(group) if g.n_vertices != n]
    if bad or mirror.n != n:
        raise ArrayShapeError(f"the meshes and the mirror map must share one vertex count {n} "
                              "(dense correspondence)")
    mean = np.mean([np.asarray(g.vertices) for g in group], axis=0)
    V = 0.5 * (mean + plane.reflect(mirror.apply(mean)))
    faces = np.asarray(group[0].faces)
    if connectivity == "mirror":
        if not mirror.is_involution:
            raise OptionError("connectivity='mirror' needs a vertex involution as the mirror map "
                              "(a dense or closest-point map of a symmetric vertex set); "
                              "use connectivity='keep'")
        faces = symmetrize_faces(faces, mirror.partner, plane.signed_distance(V))
    return TriMesh(V, faces)


def asymmetry_profile(s: FloatArray, width: float) -> FloatArray:
    """The transition ``h(s / width)`` of :func:`controlled_asymmetry`: 0 for s ≤ 0, 1 for s ≥ width.

    ``h(t) = 6t⁵ − 15t⁴ + 10t³`` on ``[0, 1]`` (Perlin's smootherstep; C²).

    Parameters
    ----------
    s : array_like of float
        Signed distances to the plane on the growing side.
    width : float
        The width ``w`` of the band, ``> 0``.

    Returns
    -------
    ndarray of float64
        ``h(s / width)``, of the shape of ``s``.

    References
    ----------
    K. Perlin, "Improving noise", ACM SIGGRAPH 2002 (ACM TOG 21(3)).

    Examples
    --------
    >>> asymmetry_profile(np.array([-1.0, 0.0, 0.5, 1.0, 2.0]), 1.0)
    array([0. , 0. , 0.5, 1. , 1. ])
    """
    t = np.clip(np.asarray(s, dtype=np.float64) / width, 0.0, 1.0)
    return t**3 * (t * (6.0 * t - 15.0) + 10.0)


def controlled_asymmetry(
    mesh: TriMesh,
    plane: Plane,
    percent: float,
    *,
    side: Literal[1, -1] = 1,
    transition: float | None = None,
) -> TriMesh:
    """Enlarge one side of a face: scale the distance to the mid-sagittal plane by ``1 + p/100``.

    With ``s = side · (n · x − offset)`` the signed distance on the chosen
    side, each vertex with ``s > 0`` moves along the normal to distance
    ``s (1 + p/100)`` and every other vertex stays where it is: the plain
    scaling of the SP-MORPH report (its Fig. 8: the left side's distances to
    the mid-sagittal plane grow by ``p`` %).  The displacement is continuous
    across the plane, with a kink there (its derivative jumps from 0 to
    ``p/100``).

    With ``transition = w`` the kink is smoothed over a band: each vertex
    moves to ``x + side · (p/100) · s · h(s / w) · n`` where ``h`` is
    :func:`asymmetry_profile` (0 on the other side, rising smoothly to 1 at
    distance ``w``), so distances beyond ``w`` still grow by exactly ``p`` %,
    the new distance ``s (1 + p/100 · h(s/w))`` grows monotonically with
    ``s`` (no fold-over) and the displacement is C² across the midline.

    Parameters
    ----------
    mesh : TriMesh
        The face (usually a symmetric template).
    plane : Plane
        Its mid-sagittal plane.
    percent : float
        ``p``, e.g. 2, 6, 12, 20 (negative shrinks; above −100).
    side : {1, -1}
        Which half-space grows: ``1`` where ``n · x > offset``.
    transition : float, optional
        ``w`` in mesh units, ``> 0``; default none (plain scaling).

    Returns
    -------
    TriMesh
        ``mesh`` with moved vertices (same faces and labelling).

    Raises
    ------
    OptionError
        For a bad ``side``, ``percent`` or ``transition``.

    Examples
    --------
    >>> from spmorph.geometry.symmetry import synthetic_face
    >>> face = synthetic_face(8)
    >>> wide = controlled_asymmetry(face, Plane([1.0, 0, 0], 0.0), 20)
    >>> round(float(wide.vertices[:, 0].max() / face.vertices[:, 0].max()), 6)
    1.2
    >>> still = face.vertices[:, 0] <= 0
    >>> bool(np.array_equal(wide.vertices[still], face.vertices[still]))
    True
    """
    if side not in (1, -1):
        raise OptionError(f"side must be 1 or -1; got {side!r}")
    if not np.isfinite(percent) or percent <= -100:
        raise OptionError(f"percent must be finite and above -100; got {percent}")
    V = np.asarray(mesh.vertices)
    s = side * plane.signed_distance(V)
    if transition is None:
        profile = (s > 0).astype(np.float64)
    elif not (np.isfinite(transition) and transition > 0):
        raise OptionError(f"transition must be a positive width in mesh units (or None for plain scaling); "
                          f"got {transition}")
    else:
        profile = asymmetry_profile(s, transition)
    shift = (percent / 100.0) * s * profile
    return mesh.replace(vertices=V + side * np.outer(shift, plane.normal))


