"""Generated faces: an exactly symmetric face-like surface, and families of individual faces.

* :func:`synthetic_face` is a generated, exactly mirror-symmetric face-like
  disk surface for tests and for studies without the sample data.
* :func:`face_variants` makes a family of individual, asymmetric faces in
  dense correspondence with a face (a stand-in for a cohort of scans).
"""

from __future__ import annotations

import numpy as np

from ..._typing import RngLike
from ...errors import OptionError, check_integer, check_number, check_rng
from ..mesh import TriMesh

__all__ = ["synthetic_face", "face_variants"]


def face_variants(
    face: TriMesh,
    n: int,
    *,
    amplitude: float = 0.02,
    bumps: int = 12,
    width: float = 0.2,
    rng: RngLike = 0,
) -> tuple[TriMesh, ...]:
    """``n`` individual faces in correspondence with ``face``: smooth, random, asymmetric deformations of it.

    Each variant moves every vertex by ``Σ_j a_j exp(−|x − c_j|² / (2σ²))``:
    ``bumps`` Gaussian displacement fields centred at random vertices
    ``c_j``, with random directions ``a_j`` of length up to ``amplitude · D``
    and ``σ = width · D``, where ``D`` is the diagonal of the face's bounding
    box, then stretches the face by random factors ``1 ± amplitude`` along
    its principal axes.  The centres are drawn independently on both sides,
    so each variant is asymmetric as a real face is, while the family shares
    ``face``'s vertices and triangles (a stand-in for a cohort of scans put in
    dense correspondence, for :func:`symmetric_template`).

    Parameters
    ----------
    face : TriMesh
        The face the family is made of.
    n : int
        Number of variants, ``>= 1``.
    amplitude : float
        Largest displacement of one bump as a fraction of ``D``, in (0, 0.2].
    bumps : int
        Displacement fields per variant, ``>= 1``.
    width : float
        ``σ / D``, in (0, 1].
    rng : int, Generator or None
        Seed or generator of the bumps and stretches.

    Returns
    -------
    tuple of TriMesh
        ``n`` meshes with ``face``'s faces and vertex labelling.

    Raises
    ------
    OptionError
        For a parameter out of its range.

    Examples
    --------
    >>> face = synthetic_face(8)
    >>> faces = face_variants(face, 3, rng=1)
    >>> len(faces), faces[0].n_vertices == face.n_vertices
    (3, True)
    >>> bool(np.array_equal(faces[0].faces, face.faces))
    True
    """
    n = check_integer("n", n, minimum=1)
    bumps = check_integer("bumps", bumps, minimum=1)
    amplitude = check_number("amplitude", amplitude, minimum=0.0, maximum=0.2)
    width = check_number("width", width, minimum=0.0, maximum=1.0)
    if amplitude <= 0.0 or width <= 0.0:
        raise OptionError(f"amplitude and width must be positive; got {amplitude} and {width}")
    gen = check_rng("rng", rng)
    V = np.asarray(face.vertices)
    centre = V.mean(axis=0)
    _, _, axes = np.linalg.svd(V - centre, full_matrices=False)
    D = float(np.linalg.norm(V.max(axis=0) - V.min(axis=0)))
    sigma = width * D
    out = []
    for _ in range(n):
        centres = V[gen.integers(0, V.shape[0], bumps)]
        directions = gen.normal(size=(bumps, 3))
        directions *= (amplitude * D * gen.uniform(0.0, 1.0, bumps)
                       / np.linalg.norm(directions, axis=1))[:, None]
        d2 = ((V[:, None, :] - centres[None, :, :]) ** 2).sum(axis=2)
        moved = V + np.exp(-d2 / (2.0 * sigma * sigma)) @ directions
        stretch = 1.0 + amplitude * gen.uniform(-1.0, 1.0, 3)
        moved = centre + ((moved - centre) @ axes.T * stretch) @ axes
        out.append(face.replace(vertices=moved))
    return tuple(out)


# -- a generated symmetric face ------------------------------------------------------------------------
def synthetic_face(resolution: int = 48, *, holes: bool = False) -> TriMesh:
    """A face-like, exactly mirror-symmetric disk surface (mirror plane ``x = 0``).

    A height field over the ellipse ``x²/0.8² + y² ≤ 1`` sampled on a square
    grid of ``2·resolution + 1`` columns: a dome ``0.6 √(1 − r²)`` with a nose
    ridge, two brow bumps, two cheek bumps and an upper lip.  The grid's
    diagonals are mirrored across the middle column, so the triangulation
    (not only the point set) is symmetric: vertex ``(i, j)`` mirrors to
    ``(2·resolution − i, j)``.  ``holes=True`` leaves out two eye openings.

    Parameters
    ----------
    resolution : int
        Grid columns on each side of the midline, ``>= 2``.
    holes : bool
        Leave out two eye openings (three boundary loops instead of one).

    Returns
    -------
    TriMesh
        A disk-like face looking along +z with +y up; mirror plane ``x = 0``.

    Raises
    ------
    OptionError
        For a resolution below 2.

    Examples
    --------
    >>> face = synthetic_face(8)
    >>> face.n_boundary_loops, face.euler_characteristic
    (1, 1)
    """
    r = check_integer("resolution", resolution, minimum=2)
    steps = np.arange(-r, r + 1) / r  # exactly antisymmetric, unlike linspace
    xs, ys = 0.8 * steps, steps
    X, Y = np.meshgrid(xs, ys, indexing="ij")  # (2r+1, 2r+1), mirror i -> 2r - i
    inside = (X / 0.8) ** 2 + Y**2 <= 1.0 + 1e-12
    if holes:
        inside &= ((np.abs(X) - 0.32) / 0.16) ** 2 + ((Y - 0.3) / 0.08) ** 2 > 1.0  # |x|: mirror-exact
    R2 = np.clip((X / 0.8) ** 2 + Y**2, 0.0, 1.0)

    def bump(cx: float, cy: float, sx: float, sy: float, h: float) -> np.ndarray:
        """Gaussian bumps at (±cx, cy) (one bump for cx = 0), written in |x| so they mirror exactly."""
        return h * np.exp(-(((np.abs(X) - cx) / sx) ** 2) - ((Y - cy) / sy) ** 2)

    Z = (0.6 * np.sqrt(1.0 - 0.85 * R2) + bump(0, 0.0, 0.09, 0.35, 0.25) + bump(0, -0.2, 0.12, 0.1, 0.08)
         + bump(0.3, 0.45, 0.2, 0.08, 0.06)
         + bump(0.4, -0.15, 0.18, 0.18, 0.05)
         + bump(0, -0.5, 0.2, 0.05, 0.05))
    index = -np.ones(X.shape, dtype=np.int64)
    index[inside] = np.arange(int(inside.sum()))
    V = np.column_stack([X[inside], Y[inside], Z[inside]])
    a, b = index[:-1, :-1], index[1:, :-1]
    c, d = index[1:, 1:], index[:-1, 1:]
    left = (np.arange(2 * r)[:, None] < r) * np.ones((1, 2 * r), dtype=bool)
    cells = (a >= 0) & (b >= 0) & (c >= 0) & (d >= 0)
    # diagonal a–c on the left half, b–d on the right half: the mirror of one is the other
    t1 = np.where(left[..., None], np.stack([a, b, c], -1), np.stack([a, b, d], -1))[cells]
    t2 = np.where(left[..., None], np.stack([a, c, d], -1), np.stack([b, c, d], -1))[cells]
    F = np.concatenate([t1, t2])
    used = np.zeros(V.shape[0], dtype=bool)
    used[F.ravel()] = True
    if not used.all():  # grid points of the rim that no whole cell reaches
        remap = -np.ones(V.shape[0], dtype=np.int64)
        remap[used] = np.arange(int(used.sum()))
        V, F = V[used], remap[F]
    return TriMesh(V, F)
