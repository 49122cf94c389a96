"""Flattening a disk-like mesh to the plane: least-squares conformal maps and the pins that fix them.

* :func:`lscm` is Lévy et al.'s least-squares conformal map with two pinned
  vertices, or Mullen et al.'s free-boundary spectral variant; it returns a
  :class:`Parameterization` that says how good the flattening is.
* :func:`midline_pins` chooses the two pins of a face: where its
  mid-sagittal plane crosses the outer boundary.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, Literal

import numpy as np
import scipy.sparse as sp

from ..._typing import FloatArray, IntArray
from ...errors import ConvergenceError, MeshError, OptionError, check_choice, describe_indices
from ..mesh import TriMesh

if TYPE_CHECKING:
    from .planes import Plane

__all__ = ["Parameterization", "lscm", "midline_pins"]


@dataclass(frozen=True, eq=False)
class Parameterization:
    """A flattening of a mesh: per-vertex ``uv`` and how good it is.

    Attributes
    ----------
    uv : (n, 2) ndarray of float64
        The image of each vertex.
    pins : (2,) ndarray of int64
        The pinned vertices (empty for the spectral variant, which has none).
    flipped : (f,) ndarray of int64
        Faces whose image has non-positive signed area (empty for a locally
        bijective map).
    conformal_energy : float
        ``E_LSCM / area(uv)``: 0 for an exactly conformal (similarity on a
        plane) map.
    angle_distortion : float
        Largest ``|angle in uv − angle on the mesh|`` over all corners, radians.
    """

    uv: FloatArray
    pins: IntArray
    flipped: IntArray
    conformal_energy: float
    angle_distortion: float

    @property
    def is_bijective(self) -> bool:
        """No flipped triangles (local injectivity; overlaps of distant parts are not checked)."""
        return self.flipped.size == 0


def _local_frames(lengths: FloatArray) -> tuple[FloatArray, FloatArray]:
    """Each triangle laid out in its plane, corner 0 at the origin, corner 1 on +x: (m, 3, 2) and areas."""
    l0, l1, l2 = lengths[:, 0], lengths[:, 1], lengths[:, 2]  # opposite corners 0, 1, 2
    # corner 1 at (l2, 0); corner 2 at distance l1 from corner 0 and l0 from corner 1
    x2 = (l1**2 + l2**2 - l0**2) / (2.0 * l2)
    y2 = np.sqrt(np.clip(l1**2 - x2**2, 0.0, None))
    P = np.zeros((lengths.shape[0], 3, 2))
    P[:, 1, 0] = l2
    P[:, 2, 0], P[:, 2, 1] = x2, y2
    return P, 0.5 * l2 * y2


def _signed_areas(uv: FloatArray, faces: IntArray) -> FloatArray:
    a, b, c = uv[faces[:, 0]], uv[faces[:, 1]], uv[faces[:, 2]]
    return 0.5 * ((b[:, 0] - a[:, 0]) * (c[:, 1] - a[:, 1]) - (c[:, 0] - a[:, 0]) * (b[:, 1] - a[:, 1]))


def _angles_2d(uv: FloatArray, faces: IntArray) -> FloatArray:
    T = uv[faces]
    out = np.empty(faces.shape)
    for c in range(3):
        e1, e2 = T[:, (c + 1) % 3] - T[:, c], T[:, (c + 2) % 3] - T[:, c]
        cross = e1[:, 0] * e2[:, 1] - e1[:, 1] * e2[:, 0]
        out[:, c] = np.arctan2(np.abs(cross), np.einsum("ij,ij->i", e1, e2))
    return out


def lscm(
    mesh: TriMesh,
    *,
    variant: Literal["pinned", "spectral"] = "pinned",
    pins: tuple[int, int] | None = None,
    pin_uv: FloatArray | None = None,
) -> Parameterization:
    """Least-squares conformal map of a disk-like mesh (holes allowed) to the plane.

    Parameters
    ----------
    mesh : TriMesh
        Connected, with at least one boundary loop; degenerate triangles are
        an error.
    variant : {"pinned", "spectral"}
        ``"pinned"``: Lévy et al.'s LSCM with two pinned vertices.
        ``"spectral"``: the free-boundary variant without pins (Mullen et al.
        2008): the minimizer of the same energy subject to ``Σ_boundary |U|² = 1``
        and ``U`` orthogonal on the boundary to the translations, i.e. the
        first non-trivial solution of ``AᵀA x = λ B x`` with ``B`` the
        boundary indicator (shift-invert Lanczos); rescaled to the mesh's area
        and centred at the origin.  It does not depend on a choice of pins.
    pins : (int, int), optional
        Two vertices whose images are fixed (they fix the similarity the
        energy is blind to); default the two farthest-apart vertices of the
        longest boundary loop.  The rest of the boundary is free (natural
        boundary conditions), so the map is the conformal one with the least
        distortion, not one onto a prescribed disk.
    pin_uv : (2, 2) ndarray, optional
        Their images; default ``(0, 0)`` and ``(d, 0)`` with ``d`` their
        distance on the mesh, so that ``uv`` has about the mesh's scale.

    Returns
    -------
    Parameterization
        With the flipped triangles (check ``is_bijective``) and the angle distortion.

    Notes
    -----
    With each triangle laid out isometrically in its own plane (corners
    ``p_j``, edges ``e_j = p_{j+2} − p_{j+1}`` as complex numbers) and the
    unknowns ``U_j = u_j + i v_j``, the Cauchy–Riemann residual of the linear
    map on the triangle is ``Σ_j e_j U_j / (2 A)``, and the energy
    ``E = Σ_T |Σ_j e_j U_j|² / (4 A_T)`` (Lévy et al. 2002, eq. 6; it equals the
    Dirichlet energy minus the image area, Hormann, Lévy & Sheffer 2007).
    Its real form is a sparse ``(2m, 2n)`` least-squares system; the two pins
    move to the right-hand side and the normal equations are solved with
    SciPy's sparse LU (COLAMD ordering).

    Raises
    ------
    MeshError
        For a closed mesh, degenerate triangles, or more than one component.

    References
    ----------
    B. Lévy, S. Petitjean, N. Ray and J. Maillot, "Least squares conformal
    maps for automatic texture atlas generation", ACM SIGGRAPH 2002 (ACM TOG
    21(3)).
    P. Mullen, Y. Tong, P. Alliez and M. Desbrun, "Spectral conformal
    parameterization", Computer Graphics Forum 27(5) (SGP), 2008.
    K. Hormann, B. Lévy and A. Sheffer, "Mesh parameterization: theory and
    practice", SIGGRAPH 2007 course notes.

    Examples
    --------
    >>> from spmorph.geometry.shapes import grid
    >>> flat = grid(4, 4)                      # a flat square: the map is a similarity
    >>> p = lscm(flat)
    >>> p.is_bijective, p.angle_distortion < 1e-8
    (True, True)
    """
    from scipy.sparse.linalg import spsolve

    F = np.asarray(mesh.faces)
    n, m = mesh.n_vertices, mesh.n_faces
    if m == 0 or not mesh.boundary_loops:
        raise MeshError("LSCM needs a disk-like mesh with a boundary; this one is closed or empty")
    if mesh.n_components != 1:
        raise MeshError(f"LSCM needs a connected mesh; this one has {mesh.n_components} components "
                        "(unreferenced vertices count; spmorph.geometry.clean drops them)")
    P, area = _local_frames(np.asarray(mesh.edge_lengths))
    bad = np.flatnonzero(~(area > 1e-14 * max(float(area.max()), 1e-300)))
    if bad.size:
        raise MeshError(f"LSCM needs non-degenerate triangles; {describe_indices(bad)} faces have no area",
                        faces=bad)
    E = np.empty_like(P)  # (m, 3, 2): the edge opposite each corner, counter-clockwise
    for j in range(3):
        E[:, j] = P[:, (j + 2) % 3] - P[:, (j + 1) % 3]
    scale = 1.0 / np.sqrt(4.0 * area)
    er, ei = E[..., 0] * scale[:, None], E[..., 1] * scale[:, None]  # (m, 3)
    rows_re = np.repeat(np.arange(m), 3)
    rows_im = rows_re + m
    cols_u, cols_v = F.ravel(), F.ravel() + n
    # real row: Σ er u − ei v; imaginary row: Σ ei u + er v
    A = sp.csr_array(
        (np.concatenate([er.ravel(), -ei.ravel(), ei.ravel(), er.ravel()]),
         (np.concatenate([rows_re, rows_re, rows_im, rows_im]),
          np.concatenate([cols_u, cols_v, cols_u, cols_v]))),
        shape=(2 * m, 2 * n),
    )
    check_choice("variant", variant, ("pinned", "spectral"))
    if variant == "spectral":
        return _finish_parameterization(mesh, _spectral_uv(mesh, A), np.zeros(0, dtype=np.int64), A)
    if pins is None:
        pins = _farthest_boundary_pair(mesh)
    pins_arr = np.asarray(pins, dtype=np.int64)
    if pins_arr.shape != (2,) or pins_arr[0] == pins_arr[1] or pins_arr.min() < 0 or pins_arr.max() >= n:
        raise OptionError(f"pins must be two distinct vertex indices in 0..{n - 1}; got {pins!r}")
    if pin_uv is None:
        d = float(np.linalg.norm(mesh.vertices[pins_arr[1]] - mesh.vertices[pins_arr[0]]))
        pin_uv = np.array([[0.0, 0.0], [d, 0.0]])
    pin_uv = np.asarray(pin_uv, dtype=np.float64)
    if pin_uv.shape != (2, 2) or np.allclose(pin_uv[0], pin_uv[1]):
        raise OptionError("pin_uv must be two distinct points, shape (2, 2)")
    fixed = np.concatenate([pins_arr, pins_arr + n])
    fixed_values = np.concatenate([pin_uv[:, 0], pin_uv[:, 1]])
    free = np.setdiff1d(np.arange(2 * n), fixed)
    A = sp.csc_array(A)
    Af, Ap = A[:, free], A[:, fixed]
    rhs = -(Af.T @ (Ap @ fixed_values))
    x = np.empty(2 * n)
    x[fixed] = fixed_values
    x[free] = spsolve(sp.csc_matrix(Af.T @ Af), rhs, permc_spec="COLAMD")
    return _finish_parameterization(mesh, np.column_stack([x[:n], x[n:]]), pins_arr, A)


def _finish_parameterization(
    mesh: TriMesh, uv: FloatArray, pins: IntArray, A: sp.sparray
) -> Parameterization:
    F = np.asarray(mesh.faces)
    uv = np.ascontiguousarray(uv, dtype=np.float64)
    energy = float(np.sum((A @ np.concatenate([uv[:, 0], uv[:, 1]])) ** 2))
    signed = _signed_areas(uv, F)
    flipped = np.flatnonzero(signed <= 0)
    distortion = float(np.max(np.abs(_angles_2d(uv, F) - np.asarray(mesh.corner_angles))))
    for a in (uv, pins, flipped):
        a.flags.writeable = False
    return Parameterization(uv, pins, flipped, energy / max(float(np.abs(signed).sum()), 1e-300), distortion)


def _spectral_uv(mesh: TriMesh, A: sp.sparray) -> FloatArray:
    """Mullen et al.'s free-boundary conformal map: the Fiedler pair of ``(AᵀA, B)``."""
    from scipy.sparse.linalg import ArpackNoConvergence, eigsh

    n = mesh.n_vertices
    boundary = np.zeros(n)
    boundary[np.concatenate(mesh.boundary_loops)] = 1.0
    B = sp.diags_array(np.concatenate([boundary, boundary])).tocsc()
    K = sp.csc_matrix(A.T @ A)
    scale = float(K.diagonal().mean())
    # eigenvalues: 0 twice (translations), then pairs (U and iU, a quarter turn);
    # take the first after the zeros
    rng = np.random.default_rng(0)
    try:
        lam, X = eigsh(K, k=4, M=sp.csc_matrix(B), sigma=-1e-6 * scale, which="LM",
                       v0=rng.uniform(-1, 1, 2 * n), tol=1e-10)
    except ArpackNoConvergence as exc:
        raise ConvergenceError("the spectral conformal map did not converge; use variant='pinned'",
                               converged=len(exc.eigenvalues)) from None
    order = np.argsort(lam)
    lam, X = lam[order], X[:, order]
    x = X[:, int(np.flatnonzero(lam > 1e-8 * max(abs(lam[-1]), 1e-300))[0])]
    uv = np.column_stack([x[:n], x[n:]])
    uv -= uv.mean(axis=0)
    area = float(_signed_areas(uv, np.asarray(mesh.faces)).sum())
    if area < 0:  # pragma: no cover - the energy penalizes orientation reversal, so this does not happen
        uv[:, 1] = -uv[:, 1]
        area = -area
    return uv * np.sqrt(mesh.area / area)


def _farthest_boundary_pair(mesh: TriMesh) -> tuple[int, int]:
    loop = max(mesh.boundary_loops, key=len)
    V = np.asarray(mesh.vertices)
    a = int(loop[np.argmax(np.linalg.norm(V[loop] - V[loop[0]], axis=1))])
    b = int(loop[np.argmax(np.linalg.norm(V[loop] - V[a], axis=1))])
    return a, b


def midline_pins(mesh: TriMesh, plane: Plane) -> tuple[int, int]:
    """The two pins of a face's LSCM: where its midline crosses the outer boundary.

    Of the vertices of the longest boundary loop next to a crossing of the
    plane (the one of each crossing edge nearer to the plane), the two
    farthest apart: the top and the bottom of a face.  When the plane does
    not cross the loop twice, the two farthest-apart vertices of the loop.

    Parameters
    ----------
    mesh : TriMesh
        A mesh with a boundary (a disk-like face).
    plane : Plane
        Its mid-sagittal plane.

    Returns
    -------
    (int, int)
        Two distinct vertex indices, for ``lscm(mesh, pins=...)``.

    Raises
    ------
    MeshError
        For a closed mesh.

    Examples
    --------
    >>> from spmorph.geometry.symmetry import Plane, synthetic_face
    >>> face = synthetic_face(8)
    >>> a, b = midline_pins(face, Plane([1.0, 0, 0], 0.0))   # on the midline x = 0, chin and brow
    >>> x, y = face.vertices[[a, b], 0], face.vertices[[a, b], 1]
    >>> bool(np.all(x == 0)), bool(y[0] == -y[1])
    (True, True)
    """
    loops = mesh.boundary_loops
    if not loops:
        raise MeshError("LSCM needs a mesh with a boundary (a disk-like face); this one is closed")
    loop = max(loops, key=len)
    s = plane.signed_distance(np.asarray(mesh.vertices)[loop])
    change = np.flatnonzero(np.sign(s) != np.sign(np.roll(s, -1)))
    after = (change + 1) % len(loop)
    cands = [int(loop[i if abs(s[i]) <= abs(s[j]) else j]) for i, j in zip(change, after, strict=True)]
    if len(cands) < 2:  # the midline does not cross this loop: pin its two farthest vertices
        cands = [int(v) for v in loop]
    P = np.asarray(mesh.vertices)[cands]
    D = np.linalg.norm(P[:, None] - P[None], axis=-1)
    i, j = np.unravel_index(np.argmax(D), D.shape)
    return cands[i], cands[j]


