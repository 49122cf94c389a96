"""The descriptors themselves (re-exported by :mod:`spmorph.descriptors`)."""

from __future__ import annotations

import logging
from collections.abc import Mapping, Sequence
from typing import cast

import numpy as np

from .._typing import FloatArray
from ..errors import OptionError, check_choice, check_integer
from ..geometry import TriMesh
from ..operators import laplacian
from ..operators.base import LaplaceOperator
from ..spectral import Spectrum, eigs
from ..spectral.spectrum import Normalization

__all__ = [
    "compute_shape_dna",
    "shape_dna",
    "shape_dna_distance",
    "distance_matrix",
    "heat_kernel_signature",
    "wave_kernel_signature",
    "DISTANCES",
    "SHAPE_DNA_MASS",
]

DISTANCES: tuple[str, ...] = ("euclidean", "relative")
#: The mass matrix of Reuter's Shape-DNA (and lapy's): the consistent linear FEM mass.
SHAPE_DNA_MASS = "fem"

log = logging.getLogger(__name__)


def shape_dna(
    spectrum: Spectrum, k: int | None = None, *, normalization: Normalization = "area"
) -> FloatArray:
    """The Shape-DNA: the first ``k`` non-zero eigenvalues, normalized.

    Zero eigenvalues (one per connected component, within ``1e-8 · λ_max``)
    are dropped.  ``normalization="area"`` multiplies by ``1ᵀM1`` (the
    surface area), which makes the sequence invariant to scale.

    Reuter et al. discretize with linear finite elements: the cotan
    stiffness and the consistent FEM mass (``laplacian(mesh, mass="fem")``),
    as lapy does; :func:`compute_shape_dna` and ``spmorph shapedna`` use it
    by default.  The spectrum given here may come from any operator; with
    :func:`spmorph.laplacian`'s default mixed (Voronoi) mass the area-normalized
    λ₂₀ differed from the FEM one by 0.3–2.2 % on sample meshes of 2,930 to
    26,719 vertices and by 7.5–28 % on meshes of 160 to 600 vertices.

    References
    ----------
    M. Reuter, F.-E. Wolter and N. Peinecke, "Laplace–Beltrami spectra as
    'Shape-DNA' of surfaces and solids", Computer-Aided Design 38(4), 2006.

    Examples
    --------
    >>> import spmorph
    >>> spec = spmorph.eigs(spmorph.laplacian(spmorph.shapes.icosphere(3)), k=5)
    >>> np.round(shape_dna(spec) / (4 * np.pi), 1)   # ≈ l(l+1) on the unit sphere (coarse mesh)
    array([2. , 2. , 2. , 5.9])
    """
    nonzero = spectrum.normalized(normalization)[spectrum.nonzero]
    if k is not None:
        if not 1 <= k <= nonzero.size:
            raise OptionError(f"k must lie in 1..{nonzero.size} (non-zero eigenvalues available); got {k}")
        nonzero = nonzero[:k]
    return nonzero


def compute_shape_dna(
    mesh: TriMesh,
    k: int = 50,
    *,
    operator: str = "cotan",
    normalization: Normalization = "area",
    eigs_options: Mapping[str, object] | None = None,
    **operator_options: object,
) -> FloatArray:
    """Reuter's Shape-DNA of a mesh: its first ``k`` non-zero eigenvalues, normalized.

    The operator is ``laplacian(mesh, operator, **operator_options)``; for
    ``"cotan"`` the mass defaults to :data:`SHAPE_DNA_MASS` (the linear FEM
    mass of Reuter et al. and lapy), not :func:`spmorph.laplacian`'s mixed
    mass.  With the Neumann condition each connected component has a zero
    eigenvalue, so ``k`` plus the number of components pairs are computed
    (a note saying so is logged when there are several); ``eigs_options``
    go to :func:`spmorph.eigs` (e.g. ``{"time_limit": 60}``).

    References
    ----------
    M. Reuter, F.-E. Wolter and N. Peinecke, "Laplace–Beltrami spectra as
    'Shape-DNA' of surfaces and solids", Computer-Aided Design 38(4), 2006.

    Examples
    --------
    >>> import spmorph
    >>> dna = compute_shape_dna(spmorph.shapes.icosphere(3), k=3)
    >>> np.round(dna / (4 * np.pi), 1)   # ≈ l(l+1) = 2 on the unit sphere
    array([2., 2., 2.])
    """
    k = check_integer("k", k, minimum=1)
    options = dict(operator_options)
    if operator == "cotan":
        options.setdefault("mass", SHAPE_DNA_MASS)
    op = cast(LaplaceOperator, laplacian(mesh, operator, **options))  # eigs refuses an apply-only one
    zeros = mesh.n_components if op.dirichlet is None else 0
    if zeros > 1:
        log.info(
            "Shape-DNA: the mesh has %d connected components, so its first %d eigenvalues are zero; "
            "asking for k + %d = %d eigenpairs to get %d non-zero ones",
            zeros,
            zeros,
            zeros,
            k + zeros,
            k,
        )
    spectrum = eigs(op, k=min(k + zeros, op.n - 1), **dict(eigs_options or {}))  # type: ignore[arg-type]
    return shape_dna(spectrum, k, normalization=normalization)


def shape_dna_distance(a: FloatArray, b: FloatArray, *, metric: str = "euclidean") -> float:
    """Distance between two Shape-DNA sequences (truncated to the shorter one).

    ``"euclidean"``: ``‖a − b‖₂``; ``"relative"``: ``‖(a − b) / (a + b)‖₂``,
    which weighs every eigenvalue alike instead of letting the largest dominate.
    """
    check_choice("metric", metric, DISTANCES)
    a, b = np.asarray(a, dtype=np.float64), np.asarray(b, dtype=np.float64)
    k = min(a.size, b.size)
    d = a[:k] - b[:k]
    if metric == "relative":
        d = d / (a[:k] + b[:k])
    return float(np.linalg.norm(d))


def distance_matrix(dnas: Sequence[FloatArray], *, metric: str = "euclidean") -> FloatArray:
    """Symmetric matrix of pairwise Shape-DNA distances (as :func:`shape_dna_distance`)."""
    check_choice("metric", metric, DISTANCES)
    n = len(dnas)
    if n and len({np.size(a) for a in dnas}) == 1:  # one length (a cohort): vectorized, no pair loop
        from scipy.spatial.distance import pdist, squareform

        X = np.asarray([np.asarray(a, dtype=np.float64) for a in dnas])
        if metric == "euclidean":
            return squareform(pdist(X))
        return squareform(pdist(X, lambda a, b: float(np.linalg.norm((a - b) / (a + b)))))
    D = np.zeros((n, n))
    for i in range(n):
        for j in range(i + 1, n):
            D[i, j] = D[j, i] = shape_dna_distance(dnas[i], dnas[j], metric=metric)
    return D


def _nonzero(spectrum: Spectrum) -> tuple[FloatArray, FloatArray]:
    keep = spectrum.nonzero
    if keep.sum() < 2:
        raise OptionError("kernel signatures need at least two non-zero eigenvalues")
    return spectrum.eigenvalues[keep], spectrum.vertex_values()[:, keep]


def heat_kernel_signature(
    spectrum: Spectrum, times: FloatArray | None = None, *, n_times: int = 100
) -> FloatArray:
    """Heat kernel signature ``HKS(x, t) = Σ_i exp(−λ_i t) φ_i(x)²`` at the mesh vertices, ``(n, T)``.

    The constant mode is included (it adds ``1/area`` at every point).
    Default times: ``n_times`` values log-spaced from ``4 ln 10 / λ_max`` to
    ``4 ln 10 / λ_1`` (Sun et al.).

    References
    ----------
    J. Sun, M. Ovsjanikov and L. Guibas, "A concise and provably informative
    multi-scale signature based on heat diffusion", SGP 2009.
    """
    lam_nz, _ = _nonzero(spectrum)
    if times is None:
        times = np.geomspace(4 * np.log(10) / lam_nz[-1], 4 * np.log(10) / lam_nz[0], n_times)
    t = np.asarray(times, dtype=np.float64)
    lam = np.maximum(spectrum.eigenvalues, 0.0)
    return (spectrum.vertex_values() ** 2) @ np.exp(-np.outer(lam, t))


def wave_kernel_signature(
    spectrum: Spectrum,
    energies: FloatArray | None = None,
    *,
    n_energies: int = 100,
    sigma: float | None = None,
) -> FloatArray:
    """Wave kernel signature at the mesh vertices, ``(n, E)``.

    ``WKS(x, e) = Σ_i φ_i(x)² w_e(λ_i) / Σ_i w_e(λ_i)``.

    The weight of eigenvalue ``λ`` at log-energy ``e`` is
    ``w_e(λ) = exp(−(e − log λ)² / (2σ²))``: a Gaussian of standard
    deviation ``σ`` in ``log λ``, the weight Aubry et al. and pyFM use.  By
    default ``n_energies`` values of ``e`` evenly spaced in
    ``[log λ_1, log λ_max]`` (shrunk by 2σ at both ends) and
    ``σ = 7 × spacing``, as Aubry et al.  Zero eigenvalues are left out.

    References
    ----------
    M. Aubry, U. Schlickewei and D. Cremers, "The wave kernel signature: a
    quantum mechanical approach to shape analysis", ICCV Workshops 2011.
    """
    lam, phi = _nonzero(spectrum)
    log_lam = np.log(lam)
    if energies is None:
        lo, hi = log_lam[0], log_lam[-1]
        step = (hi - lo) / n_energies
        sig = 7 * step if sigma is None else float(sigma)
        e = np.linspace(lo + 2 * sig, hi - 2 * sig, n_energies)
    else:
        e = np.asarray(energies, dtype=np.float64)
        sig = 7 * (log_lam[-1] - log_lam[0]) / max(e.size, 1) if sigma is None else float(sigma)
    weights = np.exp(-((e[None, :] - log_lam[:, None]) ** 2) / (2 * sig**2))  # (k, E)
    return (phi**2) @ weights / weights.sum(axis=0)
