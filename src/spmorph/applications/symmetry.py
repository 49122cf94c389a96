"""Facial symmetry in the spectral domain, beside the classical per-vertex asymmetry.

Given a face, its mirror correspondence (:func:`spmorph.geometry.mirror_correspondence`)
and a Laplace–Beltrami operator, this module measures

* a **symmetry score** per eigenfunction, the mass-weighted correlation of
  ``u`` with ``u ∘ mirror`` (+1 symmetric, −1 antisymmetric);
* the **spectral asymmetry index** (:func:`spectral_asymmetry_index`): how far
  the span of the first ``K`` non-zero eigenfunctions is from being mapped
  onto itself by the mirror;
* **order swaps** of near-degenerate eigenvalues across a sequence of shapes in
  correspondence (:func:`track_eigenfunctions`);
* the **classical baseline** (:func:`asymmetry_baseline`): per-vertex magnitude
  of the asymmetric component of the face against its mirrored, relabelled
  and Procrustes-aligned copy (Claes et al. 2011).

The method is meant for open face scans (a connected surface of genus 0
with a boundary, holes for the eyes and mouth allowed);
:func:`warn_unless_face_scan` warns on anything else (a sphere, a closed
animal), where a mid-sagittal plane and a left side still exist but the
spectral measures were never meant to be read.
"""

from __future__ import annotations

import time
import warnings
from dataclasses import dataclass
from typing import Any, Literal, cast

import numpy as np
import scipy.sparse as sp

from .._typing import FloatArray, IntArray
from ..errors import ArrayShapeError, NotAFaceScanWarning, OptionError, check_choice
from ..geometry import TriMesh
from ..geometry.symmetry import MirrorMap, Plane, midsagittal_plane, mirror_correspondence
from ..operators import LaplaceOperator, laplacian
from ..spectral import Spectrum, eigs, match_eigenvectors, principal_angles

__all__ = [
    "SymmetryAnalysis",
    "AsymmetryBaseline",
    "ModeTracking",
    "OrderSwap",
    "symmetry_scores",
    "spectral_asymmetry_index",
    "asymmetry_baseline",
    "track_eigenfunctions",
    "analyze_symmetry",
    "face_scan_problem",
    "warn_unless_face_scan",
    "DEFAULT_K",
]

#: Non-zero eigenfunctions in the index and the scores by default (the SP-MORPH report shows 14).
DEFAULT_K = 14
#: Extra eigenpairs computed beyond K, so a mode that moves past the K-th can still be matched.
GUARD = 4


def face_scan_problem(mesh: TriMesh) -> str | None:
    """Why ``mesh`` is not shaped like an open face scan, or ``None`` when it is.

    A face scan is one connected surface of genus 0 with at least one
    boundary loop (a disk, possibly with holes for the eyes and the mouth).

    Parameters
    ----------
    mesh : TriMesh
        The mesh to look at.

    Returns
    -------
    str or None
        What is wrong ("it is closed ...", "it has 3 components"), or None.

    Examples
    --------
    >>> from spmorph.geometry import shapes, synthetic_face
    >>> face_scan_problem(synthetic_face(8, holes=True)) is None
    True
    >>> face_scan_problem(shapes.icosphere(1))
    'it is closed (no boundary, genus 0)'
    """
    parts = []
    if mesh.n_components != 1:
        parts.append(f"it has {mesh.n_components} components")
    if mesh.n_boundary_loops == 0:
        genus = f", genus {mesh.genus}" if mesh.n_components == 1 else ""
        parts.append(f"it is closed (no boundary{genus})")
    elif mesh.n_components == 1 and mesh.genus != 0:
        parts.append(f"it has genus {mesh.genus}")
    return ", ".join(parts) if parts else None


def warn_unless_face_scan(mesh: TriMesh, name: str = "the mesh", *, stacklevel: int = 2) -> bool:
    """Warn when ``mesh`` is not an open face scan (:func:`face_scan_problem`); return whether it is.

    The symmetry measures need a bilateral surface with a boundary, such as
    a face; on a closed or non-disk mesh (a sphere, Spot the cow) they are
    still computed, but the method was not meant for them.

    Parameters
    ----------
    mesh : TriMesh
        The mesh to look at.
    name : str
        How the warning names it (a file name).
    stacklevel : int
        Of the warning, counted from the caller of this function.

    Returns
    -------
    bool
        Whether the mesh is shaped like an open face scan.

    Warns
    -----
    NotAFaceScanWarning
        When it is not.
    """
    problem = face_scan_problem(mesh)
    if problem is None:
        return True
    warnings.warn(f"{name}: the symmetry analysis is meant for open face scans (one connected surface of "
                  f"genus 0 with a boundary); {problem}, so its scores and index may not mean what they mean "
                  "on a face",
                  NotAFaceScanWarning, stacklevel=stacklevel + 1)
    return False


def _nonzero_modes(spectrum: Spectrum, k: int | None) -> tuple[IntArray, FloatArray]:
    idx = np.flatnonzero(spectrum.nonzero)
    if k is not None:
        if k < 1:
            raise OptionError(f"k must be at least 1; got {k}")
        if idx.size < k:
            raise OptionError(f"the spectrum has {idx.size} non-zero eigenpairs; k = {k} needs more "
                              "(compute more eigenpairs)")
        idx = idx[:k]
    return idx, spectrum.eigenvectors[:, idx]


def _mass(spectrum: Spectrum) -> sp.csr_array:
    if spectrum.mass is None:
        raise OptionError("this Spectrum has no mass matrix; symmetry measures need M")
    return spectrum.mass


def _check_mirror(spectrum: Spectrum, mirror: MirrorMap) -> None:
    if mirror.n != spectrum.n:
        raise ArrayShapeError(f"the mirror map has {mirror.n} vertices but the spectrum {spectrum.n}")


def symmetry_scores(spectrum: Spectrum, mirror: MirrorMap, *, k: int | None = DEFAULT_K) -> FloatArray:
    """Correlation of each non-zero eigenfunction with its mirror image.

    ``s_i = ⟨u, Pu⟩_M / (‖u‖_M ‖Pu‖_M)`` with ``P`` the mirror map and
    ``⟨a, b⟩_M = aᵀ M b``.  On an exactly symmetric mesh (the mirror an
    involution that preserves the mesh), an eigenfunction of a simple
    eigenvalue is even or odd, so ``s_i = ±1``; asymmetry mixes even and odd
    modes and pulls the scores towards 0.

    Parameters
    ----------
    spectrum : Spectrum
        With its mass matrix.
    mirror : MirrorMap
        The left–right correspondence of the spectrum's vertices.
    k : int or None
        The first ``k`` non-zero eigenfunctions (all of them if None).

    Returns
    -------
    (k,) ndarray of float64 in [−1, 1]

    Examples
    --------
    >>> import spmorph
    >>> from spmorph.geometry import synthetic_face, mirror_correspondence, Plane
    >>> face = synthetic_face(10)
    >>> spec = spmorph.eigs(spmorph.laplacian(face), k=6)
    >>> s = symmetry_scores(spec, mirror_correspondence(face, Plane([1.0, 0, 0], 0.0)), k=5)
    >>> bool(np.allclose(np.abs(s), 1.0))
    True
    """
    _check_mirror(spectrum, mirror)
    M = _mass(spectrum)
    _, U = _nonzero_modes(spectrum, k)
    PU = mirror.matrix @ U
    num = np.einsum("ij,ij->j", U, M @ PU)
    den = np.sqrt(np.einsum("ij,ij->j", U, M @ U) * np.einsum("ij,ij->j", PU, M @ PU))
    return np.clip(num / np.maximum(den, np.finfo(float).tiny), -1.0, 1.0)


def spectral_asymmetry_index(
    spectrum: Spectrum, mirror: MirrorMap, *, k: int = DEFAULT_K, degenerate_rtol: float = 1e-6
) -> float:
    """The spectral asymmetry index: ``(1/K) Σ sin² θ_i`` over the principal angles ``θ_i``.

    ``θ_1 … θ_K`` are the principal angles, in the mass inner product,
    between ``span{φ_1, …, φ_K}`` (the first ``K`` non-zero eigenfunctions)
    and its mirror image ``span{Pφ_1, …, Pφ_K}``.  Equivalently it is the
    mean M-energy of the mirrored eigenfunctions outside the eigenspace,
    ``‖(I − Π_K) P Φ_K‖²_M / K`` for M-orthonormal ``PΦ_K``.

    Parameters
    ----------
    spectrum : Spectrum
        At least ``K`` non-zero eigenpairs (a few more when the ``K``-th
        eigenvalue is degenerate), with the mass matrix.
    mirror : MirrorMap
        The left–right correspondence of the spectrum's vertices.
    k : int
        ``K`` (default 14, the report's figure).
    degenerate_rtol : float
        ``K`` is extended to the end of an eigenspace it would cut (eigenvalues
        equal within this relative tolerance), since only whole eigenspaces are
        mirror-invariant.

    Returns
    -------
    float in [0, 1]

    Notes
    -----
    Why this definition: on an exactly symmetric mesh every eigenspace is
    mapped onto itself by the mirror, so the index is 0 (to round-off).  It
    does not look at single eigenfunctions: asymmetry mixes an even and an
    odd mode whose eigenvalues are close, and when their eigenvalues cross
    (the report's 9↔10 and 11↔12 swaps) a per-mode parity measure such as
    ``1 − |s_i|`` rises and falls again, while the span of the pair stays
    nearly invariant.  What the index measures is the leakage of the
    low-frequency eigenspace to higher modes under the mirror, which grows
    smoothly with the size ``p`` of the asymmetry (about as ``p²`` for small
    ``p`` on the sample faces; ``docs/symmetry.md`` has the numbers).
    Eigenvalue shifts alone cannot serve: a face and its mirror image have
    identical spectra, so the spectrum of one scan carries no reference.

    Examples
    --------
    >>> import spmorph
    >>> from spmorph.geometry import synthetic_face, mirror_correspondence, controlled_asymmetry, Plane
    >>> face, plane = synthetic_face(10), Plane([1.0, 0, 0], 0.0)
    >>> mirror = mirror_correspondence(face, plane)
    >>> def index(mesh):
    ...     return spectral_asymmetry_index(spmorph.eigs(spmorph.laplacian(mesh), k=12), mirror, k=8)
    >>> bool(index(face) < 1e-12 < index(controlled_asymmetry(face, plane, 10)))
    True
    """
    _check_mirror(spectrum, mirror)
    M = _mass(spectrum)
    idx = np.flatnonzero(spectrum.nonzero)
    if idx.size < k:
        raise OptionError(f"the spectrum has {idx.size} non-zero eigenpairs; k = {k} needs more")
    lam = spectrum.eigenvalues[idx]
    K = int(k)
    while K < idx.size and abs(lam[K] - lam[K - 1]) <= degenerate_rtol * abs(lam[K - 1]):
        K += 1
    if K == idx.size and K > k:
        raise OptionError(f"the {k}-th eigenvalue is degenerate up to the last computed pair; "
                          "compute more eigenpairs")
    U = spectrum.eigenvectors[:, idx[:K]]
    theta = principal_angles(U, mirror.matrix @ U, mass=M)
    return float(np.mean(np.sin(theta) ** 2))


# -- the classical baseline ---------------------------------------------------------------------------
@dataclass(frozen=True, eq=False)
class AsymmetryBaseline:
    """Per-vertex asymmetry of a face against its mirror image (Claes et al. 2011).

    Attributes
    ----------
    per_vertex : (n,) ndarray of float64
        ``|x_i − y_i| / 2``: the magnitude of the asymmetric component, with
        ``y`` the mirrored, relabelled and Procrustes-aligned copy.
    rms : float
        Area-weighted root mean square of ``per_vertex`` (barycentric vertex areas).
    mean, max : float
    """

    per_vertex: FloatArray
    rms: float
    mean: float
    max: float


def _kabsch(X: FloatArray, Y: FloatArray, w: FloatArray) -> FloatArray:
    """``Y`` moved by the proper rigid motion that best fits it to ``X`` (weights ``w``)."""
    w = w / w.sum()
    cx, cy = w @ X, w @ Y
    H = ((Y - cy) * w[:, None]).T @ (X - cx)
    U, _, Vt = np.linalg.svd(H)
    D = np.diag([1.0, 1.0, np.sign(np.linalg.det(Vt.T @ U.T)) or 1.0])
    R = Vt.T @ D @ U.T
    return (Y - cy) @ R.T + cx


def asymmetry_baseline(
    mesh: TriMesh, mirror: MirrorMap, plane: Plane, *, align: bool = True
) -> AsymmetryBaseline:
    """The classical per-vertex asymmetry magnitude (Claes et al. 2011).

    The face is reflected in ``plane``, relabelled through the mirror
    correspondence (``y_i = S(x_{mirror(i)})``, interpolated for a
    barycentric map), and aligned to the original by an area-weighted
    Procrustes fit (rotation and translation; ``align=False`` skips it and
    trusts the plane).  The symmetric component is ``(x + y)/2`` and the
    asymmetric one ``(x − y)/2``; its magnitude per vertex is returned with
    area-weighted summaries.

    Parameters
    ----------
    mesh : TriMesh
        The face.
    mirror : MirrorMap
        Its left–right correspondence.
    plane : Plane
        Its mid-sagittal plane.
    align : bool
        Fit the mirrored copy to the face by a rigid motion first.

    Returns
    -------
    AsymmetryBaseline
        The per-vertex magnitudes and their RMS, mean and largest value.

    Raises
    ------
    ArrayShapeError
        When the mirror map and the mesh differ in vertex count.

    References
    ----------
    P. Claes, M. Walters, D. Vandermeulen and J. G. Clement, "Spatially-dense
    3D facial asymmetry assessment in both typical and disordered growth",
    Journal of Anatomy 219(4), 444–455, 2011.

    Examples
    --------
    >>> from spmorph.geometry import synthetic_face, mirror_correspondence, controlled_asymmetry, Plane
    >>> face, plane = synthetic_face(8), Plane([1.0, 0, 0], 0.0)
    >>> m = mirror_correspondence(face, plane)
    >>> asymmetry_baseline(face, m, plane).max < 1e-12
    True
    """
    if mirror.n != mesh.n_vertices:
        raise ArrayShapeError(f"the mirror map has {mirror.n} vertices but the mesh {mesh.n_vertices}")
    X = np.asarray(mesh.vertices)
    Y = plane.reflect(mirror.apply(X))
    corner_areas = np.repeat(mesh.face_areas / 3.0, 3)
    area = np.bincount(np.asarray(mesh.faces).ravel(), corner_areas, mesh.n_vertices).astype(np.float64)
    if align:
        Y = _kabsch(X, Y, area + 1e-300)
    a = 0.5 * np.linalg.norm(X - Y, axis=1)
    a.flags.writeable = False
    total = float(area.sum())
    return AsymmetryBaseline(a, float(np.sqrt(area @ a**2 / total)), float(area @ a / total), float(a.max()))


# -- matching across shapes ----------------------------------------------------------------------------
@dataclass(frozen=True)
class OrderSwap:
    """Between ``level - 1`` and ``level``, the modes at positions ``first`` and ``second`` changed places."""

    level: int
    first: int
    second: int


@dataclass(frozen=True, eq=False)
class ModeTracking:
    """Eigenfunctions followed across shapes in correspondence.

    Attributes
    ----------
    order : (levels, k) ndarray of int64
        ``order[l, i]``: the position (among the non-zero modes, from 0) at
        shape ``l`` of the mode that is mode ``i`` of shape 0.
    signs : (levels, k) ndarray of float64
        ``±1`` aligning that mode's sign with shape 0's.
    overlaps : (levels, k) ndarray of float64
        ``|⟨φ_i^(l−1), φ^(l)⟩_M|`` of each step's match (1 at level 0).
    swaps : tuple of OrderSwap
        Pairs of positions that changed places between consecutive shapes.
    """

    order: IntArray
    signs: FloatArray
    overlaps: FloatArray
    swaps: tuple[OrderSwap, ...]


def track_eigenfunctions(spectra: list[Spectrum], *, k: int = DEFAULT_K) -> ModeTracking:
    """Follow the first ``k`` non-zero eigenfunctions through a sequence of shapes in correspondence.

    Consecutive shapes are matched (mode ``i`` of one to the mode of the
    next with the largest ``|⟨·,·⟩_M|``, an optimal one-to-one assignment over
    all computed non-zero modes of the next, by
    :func:`spmorph.spectral.match_eigenvectors`), so order swaps between
    near-degenerate eigenvalues and sign flips are both recovered.  The
    shapes must share their vertices (e.g. the asymmetry levels of one
    template).

    Parameters
    ----------
    spectra : list of Spectrum
        One per shape, each with at least ``k`` non-zero eigenpairs and its
        mass matrix.
    k : int
        How many eigenfunctions of the first shape are followed.

    Returns
    -------
    ModeTracking
        Where each mode went at each shape, its sign, the overlaps and the
        order swaps.

    Raises
    ------
    OptionError
        For no spectra, or too few eigenpairs.
    ArrayShapeError
        For spectra of different vertex counts.

    Examples
    --------
    >>> import spmorph
    >>> spec = spmorph.eigs(spmorph.laplacian(spmorph.geometry.synthetic_face(8)), k=8)
    >>> phi = spec.eigenvectors[:, [0, 1, 2, 4, 3, 5, 6, 7]] * [1, 1, 1, -1, 1, 1, 1, 1]
    >>> swapped = spmorph.spectral.Spectrum(spec.eigenvalues, phi, spec.mass)
    >>> t = track_eigenfunctions([spec, swapped], k=6)
    >>> t.order[1].tolist(), t.swaps
    ([0, 1, 3, 2, 4, 5], (OrderSwap(level=1, first=2, second=3),))
    """
    if not spectra:
        raise OptionError("give at least one spectrum")
    n = spectra[0].n
    if any(s.n != n for s in spectra):
        raise ArrayShapeError("the spectra must share one vertex count (shapes in correspondence)")
    _, prev = _nonzero_modes(spectra[0], k)
    levels = len(spectra)
    order = np.tile(np.arange(k), (levels, 1))
    signs = np.ones((levels, k))
    overlaps = np.ones((levels, k))
    swaps: list[OrderSwap] = []
    prev_pos = np.arange(k)
    for lvl in range(1, levels):
        _, B = _nonzero_modes(spectra[lvl], None)
        match = match_eigenvectors(prev, B, mass=_mass(spectra[lvl]))
        o, sg, ov = match.permutation, match.signs, match.overlaps
        order[lvl], overlaps[lvl] = o, ov
        signs[lvl] = signs[lvl - 1] * sg
        moved = {int(a): int(b) for a, b in zip(prev_pos, o, strict=True) if a != b}
        for a, b in sorted(moved.items()):
            if a < b and moved.get(b) == a:
                swaps.append(OrderSwap(lvl, a, b))
        prev = B[:, o] * sg
        prev_pos = o
    for array in (order, signs, overlaps):
        array.flags.writeable = False
    return ModeTracking(order, signs, overlaps, tuple(swaps))


# -- one call -----------------------------------------------------------------------------------------
@dataclass(frozen=True, eq=False)
class SymmetryAnalysis:
    """Spectral and classical symmetry measures of one face.

    Attributes
    ----------
    spectrum : Spectrum
    plane : Plane
    mirror : MirrorMap
    scores : (k,) ndarray
        :func:`symmetry_scores` of the first ``k`` non-zero eigenfunctions.
    index : float
        :func:`spectral_asymmetry_index`.
    baseline : AsymmetryBaseline
    k : int
    seconds : float
        Wall time of the whole analysis.
    """

    spectrum: Spectrum
    plane: Plane
    mirror: MirrorMap
    scores: FloatArray
    index: float
    baseline: AsymmetryBaseline
    k: int
    seconds: float


def analyze_symmetry(
    mesh: TriMesh,
    *,
    plane: Plane | None = None,
    mirror: MirrorMap | None = None,
    correspondence: str = "closest",
    operator: str = "cotan",
    k: int = DEFAULT_K,
    operator_options: dict[str, Any] | None = None,
    rng: int = 0,
    time_limit: float | None = None,
    name: str = "the mesh",
) -> SymmetryAnalysis:
    """Plane, correspondence, eigenpairs, scores, spectral index and baseline of a face.

    Parameters
    ----------
    mesh : TriMesh
        The face.
    plane : Plane, optional
        Default :func:`~spmorph.geometry.midsagittal_plane`.
    mirror : MirrorMap, optional
        Default :func:`~spmorph.geometry.mirror_correspondence` with ``correspondence``.
    correspondence : {"closest", "lscm"}
        When ``mirror`` is not given (``"dense"`` needs the partner array:
        build the map yourself).
    operator : str
        A method of :func:`spmorph.laplacian`: ``"cotan"`` (mixed mass by
        default) or ``"heat"`` where registered, or any other.
    k : int
        Non-zero eigenfunctions in the scores and the index.
    operator_options : dict, optional
        Options of the operator (e.g. ``{"mass": "fem"}``).
    rng : int
        Seeds the eigensolver.
    time_limit : float, optional
        Seconds the eigensolve may take (:func:`spmorph.eigs`).
    name : str
        How the warning for a mesh that is not an open face scan names it
        (:func:`warn_unless_face_scan`).

    Returns
    -------
    SymmetryAnalysis
        The plane, the correspondence, the spectrum and every measure.

    Raises
    ------
    OptionError
        For ``"dense"`` without ``mirror``, an unknown correspondence, or an
        operator without a spectrum (apply-only).

    Warns
    -----
    NotAFaceScanWarning
        When the mesh is closed, has several components or a genus above 0.

    Examples
    --------
    >>> from spmorph.geometry import synthetic_face
    >>> a = analyze_symmetry(synthetic_face(10), k=6)
    >>> a.index < 1e-12, bool(np.allclose(np.abs(a.scores), 1))
    (True, True)
    """
    start = time.perf_counter()
    warn_unless_face_scan(mesh, name, stacklevel=2)
    plane = plane if plane is not None else midsagittal_plane(mesh)
    if mirror is None:
        if correspondence == "dense":
            raise OptionError("correspondence 'dense' needs the partner array; pass "
                              "mirror=mirror_correspondence(..., method='dense', partner=...)")
        method = cast(Literal["closest", "lscm"], check_choice("correspondence", correspondence,
                                                                ("closest", "lscm")))
        mirror = mirror_correspondence(mesh, plane, method=method)
    options = dict(operator_options or {})
    if operator == "cotan":
        options.setdefault("mass", "mixed")
    # an apply-only operator has no spectrum: eigs refuses it with a one-line OptionError
    op = cast(LaplaceOperator, laplacian(mesh, operator, **options))
    spectrum = eigs(op, k=min(mesh.n_vertices - 1, k + mesh.n_components + GUARD), rng=rng,
                    time_limit=time_limit)
    scores = symmetry_scores(spectrum, mirror, k=k)
    index = spectral_asymmetry_index(spectrum, mirror, k=k)
    baseline = asymmetry_baseline(mesh, mirror, plane)
    return SymmetryAnalysis(spectrum, plane, mirror, scores, index, baseline, k, time.perf_counter() - start)
