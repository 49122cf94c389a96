"""How the sphere's eigenspaces split under a harmonic deformation, on the EAFIT study's own pipeline.

The study "auto-spaces of the Laplace–Beltrami operator" (EAFIT) deforms the
unit sphere to ``r = 1 + ε Σ c_lm Y_lm``, samples the surface uniformly with
respect to area (Arvo's rejection from the enclosing sphere), builds an
ε-net, joins its points closer than ``ρ`` into a proximity graph, and
studies the graph Laplacian of Burago, Ivanov & Kurylev (2014) on it.  This
module runs exactly that pipeline (the net's spacing is written ``δ`` here,
the paper's ε, so that ``ε`` stays the deformation amplitude):

1. **The pipeline** — area-uniform samples of the deformed surface (checked
   against the surface's own area distribution), an ε-net of the paper's
   1,000 and 10,000 points chosen from them (farthest-point sampling; its
   ``δ`` measured, its separation and covering checked on an independent
   sample), ``ρ = 4δ`` with Burago's weights and the local Voronoi measure,
   and the paper's check configuration ``ρ = 5δ`` with unweighted edges
   (Fujiwara 1995).  The proximity graph is drawn, its edges as lines on
   the surface.
2. **Convergence on the round sphere** against ``l(l+1)`` as the net grows
   and as ``ρ/δ`` varies, beside the cotan Laplacian of the hull of the same
   points.
3. **Splitting under deformation** — each ε gets its own samples and net, as
   the paper's pipeline does; the Burago eigenvalues beside the cotan
   eigenvalues of a fine triangulation of the same surface and first-order
   perturbation theory ``l(l+1)(1 − 2ε γ_k)``, drawn as ``λ − l(l+1)``
   against ε, one panel per cluster; principal angles to the degree-l
   harmonics and which ``Y_lm`` each split eigenvector resembles.
4. **The S³ question** the paper raises: an ε-net of ``S³ ⊂ R⁴``, its
   ``(l+1)²``-fold clusters ``l(l+2)``, and how they split when S³ is
   stretched along one axis (a deformation that keeps the symmetry of S²),
   with eigenfunctions drawn in the stereographic picture.

The paper's claims are restated in the claims ledger with literal tests.
Studies never print: progress goes to the optional ``progress`` callback.
"""

# ruff: noqa: E741 - l is the standard name of a spherical-harmonic degree

from __future__ import annotations

import math
import time
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from numbers import Real
from typing import cast

import numpy as np

from .._typing import FloatArray, ProgressCallback
from ..errors import OptionError
from ..geometry import DeformedSphere, PointCloud, TriMesh, sample_surface, shapes, sphere_points
from ..geometry.sampling import epsilon_net_of_size
from ..geometry.shapes import star_triangulation
from ..geometry.spheres import sphere_volume
from ..operators import LaplaceOperator, laplacian
from ..spectral import eigs, principal_angles
from .claims import SIMILAR_FACTOR, Claim, judge_all, not_testable
from .results import (
    BarFigure,
    FigureSpec,
    LineFigure,
    MeshFigure,
    Series,
    StepReporter,
    StudyResult,
    Table,
    markdown_table,
    mode_label,
    subscript,
)

__all__ = ["EigenspacesConfig", "eigenspaces_study", "cluster_resemblance", "first_order_splitting",
           "surface_net", "SurfaceNet", "stretched_s3_samples"]

#: The coefficients of the default deformation, ``"2,1:0.1;3,-2:0.05"``.
DEFAULT_COEFFICIENTS: Mapping[tuple[int, int], float] = {(2, 1): 0.1, (3, -2): 0.05}
SEED = "EAFIT study"
#: "very good approximations" of the Laplace-Beltrami eigenvalues: within this relative error.
VERY_GOOD = 0.05
#: Eigenvalues and eigenfunctions on the net points are interpolated onto a surface mesh from this many
#: neighbours.
_NEIGHBOURS = 4
#: One BLAS thread per solve: the solves are small and memory-bound, and spinning BLAS threads beside other
#: processes slowed them several times on the shared two-core machine.
_BLAS_THREADS = 1


@dataclass(frozen=True)
class EigenspacesConfig:
    """What :func:`eigenspaces_study` computes; :meth:`quick_config` runs in seconds."""

    coefficients: Mapping[tuple[int, int], float] = field(default_factory=lambda: dict(DEFAULT_COEFFICIENTS))
    """``{(l, m): c_lm}`` of ``r = 1 + ε Σ c_lm Y_lm``."""
    points: tuple[int, ...] = (1000, 10000)
    """Sizes of the ε-nets (the paper's figures: 1,000 and 10,000 points); the largest runs the splitting."""
    pool_factor: int = 10
    """Area-uniform samples drawn per net point, from which the net is chosen."""
    rho_factor: float = 4.0
    """``ρ = rho_factor · δ`` for Burago's weighted graph (δ the net's measured spacing)."""
    fujiwara_factor: float = 5.0
    """``ρ = fujiwara_factor · δ`` with unweighted edges: the setting of the Fujiwara theorem cited."""
    sizes: tuple[int, ...] = (1000, 2000, 5000, 10000)
    """Net sizes of the convergence sweep on the round sphere."""
    rho_factors: tuple[float, ...] = (2.0, 3.0, 4.0, 5.0, 6.0)
    """``ρ/δ`` of the radius sweep, at the largest size."""
    epsilons: tuple[float, ...] = (0.0, 0.25, 0.5, 0.75, 1.0)
    """Deformation amplitudes ε."""
    lmax: int = 3
    """Clusters l = 1 .. lmax are followed ((lmax+1)² eigenpairs)."""
    reference_level: int = 6
    """Icosphere level of the cotan reference triangulation of each deformed surface."""
    s3_points: int = 5000
    """Points of the ε-net of S³ (and of its stretched versions)."""
    s3_stretches: tuple[float, ...] = (1.0, 1.15, 1.3)
    """Semi-axes ``a`` of S³ stretched along x₄, ``(x₁, x₂, x₃, a x₄)``; 1 is the round S³."""
    s3_rho_factor: float = 3.0
    s3_lmax: int = 3
    seed: int = 0
    cell: int = 300
    """Pixel size of each rendered cell (the graph cells are twice as large)."""
    quick: bool = False

    @classmethod
    def quick_config(cls, coefficients: Mapping[tuple[int, int], float] | None = None,
                     seed: int = 0) -> EigenspacesConfig:
        """Nets of 300 and 1,000 points, three ε, l ≤ 2, an S³ net of 1,000 points: seconds.

        Parameters
        ----------
        coefficients : mapping of (l, m) to float, optional
            ``{(l, m): c_lm}`` of the deformation; default :data:`DEFAULT_COEFFICIENTS`.
        seed : int, optional
            Seed of the samples.

        Returns
        -------
        EigenspacesConfig
            The quick configuration (``quick=True``).
        """
        return cls(coefficients=dict(coefficients if coefficients is not None else DEFAULT_COEFFICIENTS),
                   points=(300, 1000), sizes=(300, 1000), rho_factors=(3.0, 4.0, 5.0),
                   epsilons=(0.0, 0.5, 1.0), lmax=2, reference_level=4, s3_points=1000,
                   s3_stretches=(1.0, 1.3), s3_lmax=2, seed=seed, cell=200, quick=True)


# -- the pipeline ---------------------------------------------------------------------------------------


@dataclass(frozen=True)
class SurfaceNet:
    """An ε-net of area-uniform samples of a surface, with what it achieves."""

    points: FloatArray
    """(N, d) the net's points."""
    delta: float
    """The net's spacing δ (the paper's ε): its covering radius of the samples it was chosen from."""
    separation: float
    """The smallest distance between two net points (>= δ)."""
    surface_covering: float
    """The largest distance from a fresh, independent area-uniform sample to the net."""
    pool_covering: float
    """The largest distance from that fresh sample to the pool of samples the net was chosen from."""
    seconds: float
    """Seconds to sample the pool and choose the net."""
    pool: FloatArray = field(repr=False, default_factory=lambda: np.zeros((0, 3)))
    """The area-uniform samples the net was chosen from (each within δ of a net point)."""


def surface_net(sampler: Callable[[int, np.random.Generator], FloatArray], size: int, *,
                pool_factor: int = 10, rng: np.random.Generator | int | None = None) -> SurfaceNet:
    """The paper's pipeline up to the graph: ``pool_factor · size`` area-uniform samples, then an ε-net.

    ``sampler(n, rng)`` draws ``n`` area-uniform points of the surface.  The
    net is the first ``size`` points of farthest-point sampling of the pool
    (:func:`~spmorph.geometry.sampling.epsilon_net_of_size`), so it is
    ``δ``-separated and covers the pool within ``δ``; a second, independent
    sample of the same size as the pool checks how well it covers the
    surface: within ``δ`` plus the pool's own spacing
    (``surface_covering <= delta + pool_covering``, by the triangle
    inequality).

    Parameters
    ----------
    sampler : callable
        ``sampler(n, rng) -> (n, d) ndarray`` of area-uniform points.
    size : int
        Points of the net.
    pool_factor : int, optional
        Samples drawn per net point.
    rng : numpy.random.Generator, int or None, optional
        The random generator or its seed.

    Returns
    -------
    SurfaceNet
        The net, its spacing, separation and coverings, and the seconds it took.

    Examples
    --------
    >>> net = surface_net(lambda n, g: sphere_points(n, rng=g), 200, rng=0)
    >>> net.points.shape, bool(net.separation >= net.delta)
    ((200, 3), True)
    """
    from scipy.spatial import cKDTree

    gen = np.random.default_rng(rng)
    if int(pool_factor) < 1:
        raise OptionError(f"pool_factor must be an integer >= 1; got {pool_factor!r}")
    start = time.perf_counter()
    pool = sampler(int(pool_factor) * int(size), gen)
    net = epsilon_net_of_size(pool, size, rng=gen)
    seconds = time.perf_counter() - start
    points = pool[net.indices]
    fresh = sampler(pool.shape[0], gen)
    surface = float(cKDTree(points).query(fresh)[0].max())
    pool_cover = float(cKDTree(pool).query(fresh)[0].max())
    return SurfaceNet(points, net.epsilon, net.separation, surface, pool_cover, seconds, pool)


def _deformed_sampler(surface: DeformedSphere) -> Callable[[int, np.random.Generator], FloatArray]:
    return lambda n, gen: sample_surface(surface, n, rng=gen)


def stretched_s3_samples(n: int, a: float, rng: np.random.Generator | int | None = None) -> FloatArray:
    """``n`` points uniform in volume on S³ stretched along x₄, ``{(x₁, x₂, x₃, a x₄) : |x| = 1}``.

    Uniform points ``x`` of S³ carried by ``A = diag(1, 1, 1, a)`` have the
    density of the volume element ``|det A| |A⁻ᵀ x| = a √(1 − x₄² + x₄²/a²)``
    of the image with respect to that of S³; rejection with the acceptance
    ``√(1 − x₄² + x₄²/a²)`` (its maximum ``a`` at ``x₄ = 0``) makes them
    uniform on the image (Arvo's rejection, as for the deformed spheres).

    Parameters
    ----------
    n : int
        Number of points.
    a : float
        The semi-axis along x₄, ``>= 1``.
    rng : numpy.random.Generator, int or None, optional
        The random generator or its seed.

    Returns
    -------
    (n, 4) ndarray
        The points.

    Raises
    ------
    OptionError
        An ``a`` below 1 or not finite.

    Examples
    --------
    >>> X = stretched_s3_samples(100, 1.3, rng=0)
    >>> X.shape, bool(np.allclose((X[:, :3] ** 2).sum(1) + (X[:, 3] / 1.3) ** 2, 1.0))
    ((100, 4), True)
    """
    a = float(a)
    if not (math.isfinite(a) and a >= 1.0):
        raise OptionError(f"the stretch a must be a number >= 1; got {a!r}")
    gen = np.random.default_rng(rng)
    out: list[FloatArray] = []
    have = 0
    while have < n:
        U = sphere_points(max(64, int(1.3 * (n - have)) + 16), 4, rng=gen)
        keep = gen.random(U.shape[0]) < np.sqrt(1.0 - U[:, 3] ** 2 + U[:, 3] ** 2 / (a * a))
        out.append(U[keep])
        have += int(keep.sum())
    X = np.concatenate(out)[:n]
    return X * np.array([1.0, 1.0, 1.0, a])


def _stretched_volume(a: float) -> float:
    """The 3-volume of S³ stretched by ``a`` along x₄, ``2π² a E[√(1 − x₄² + x₄²/a²)]`` (Gauss–Legendre).

    The density of x₄ on S³ is ``(2/π) √(1 − t²)``.
    """
    t, w = np.polynomial.legendre.leggauss(200)
    density = (2.0 / math.pi) * np.sqrt(1.0 - t * t)
    return float(sphere_volume(3) * a * np.sum(w * density * np.sqrt(1.0 - t * t + t * t / (a * a))))


def _burago(points: FloatArray, rho: float, *, dimension: int = 2, measure: str = "local",
            area: float | None = None) -> tuple[LaplaceOperator, float]:
    """The Burago operator on the points and the seconds its graph took (pairs, weights, assembly)."""
    start = time.perf_counter()
    cloud = PointCloud(points, dimension=points.shape[1])
    op = cast(LaplaceOperator, laplacian(cloud, "burago", rho=rho, dimension=dimension, measure=measure,
                                         area=area))
    return op, time.perf_counter() - start


def _parameter(op: LaplaceOperator, name: str, default: float | None = None) -> float:
    """The operator's numeric parameter ``name`` (``default`` where it has none)."""
    value = op.parameters.get(name, default)
    if isinstance(value, bool) or not isinstance(value, Real):
        raise OptionError(f"the operator has no numeric parameter {name!r}; got {value!r}")
    return float(value)


def _spectrum(op: LaplaceOperator, k: int) -> tuple[FloatArray, FloatArray]:
    spec = eigs(op, k, blas_threads=_BLAS_THREADS)
    return spec.eigenvalues, spec.eigenvectors


def _harmonic_label(l: int, m: int) -> str:
    """``"₂,₁"``: the subscript of ``Y_lm`` in a label."""
    return subscript(f"{l},{m}")


def _harmonics(l: int, directions: FloatArray) -> FloatArray:
    """``(n, 2l+1)``: ``Y_l,−l .. Y_l,l`` at unit directions."""
    return np.stack([shapes.real_spherical_harmonic(l, m, directions) for m in range(-l, l + 1)], axis=1)


def cluster_resemblance(vectors: FloatArray, harmonics: FloatArray, mass: object) -> FloatArray:
    """Shares ``|⟨φ_k, Y_m⟩|²`` of each eigenvector in an M-orthonormal basis of the harmonics, ``(k, 2l+1)``.

    The harmonics (columns, ``m = −l..l``) are M-orthonormalized by a
    symmetric (Löwdin) orthogonalization, which keeps each new basis vector
    closest to its ``Y_lm``; a row sums to ``cos²`` of the angle between the
    eigenvector and the span.

    Parameters
    ----------
    vectors : (n, k) ndarray
        M-orthonormal eigenvectors (columns).
    harmonics : (n, 2l + 1) ndarray
        ``Y_l,−l .. Y_l,l`` at the same points.
    mass : (n, n) sparse matrix or ndarray
        The mass matrix M of the inner product.

    Returns
    -------
    (k, 2l + 1) ndarray
        ``shares[i, j] = |⟨φ_i, Q_j⟩_M|²``.

    Examples
    --------
    >>> import scipy.sparse as sp
    >>> Y = np.eye(4)[:, :2]
    >>> np.round(cluster_resemblance(np.eye(4)[:, [1]], Y, sp.eye_array(4)), 6).tolist()
    [[0.0, 1.0]]
    """
    MY = mass @ harmonics  # type: ignore[operator]
    G = harmonics.T @ MY
    w, U = np.linalg.eigh(0.5 * (G + G.T))
    Q = harmonics @ (U @ np.diag(1 / np.sqrt(w)) @ U.T)
    C = vectors.T @ (mass @ Q)  # type: ignore[operator]
    return C * C


def first_order_splitting(surface: DeformedSphere, l: int) -> tuple[FloatArray, FloatArray]:
    """First-order eigenvalues ``l(l+1)(1 − 2ε γ_k)`` (ascending) and their Y_lm shares (rows).

    ``γ_k`` and the eigenvectors are those of
    :meth:`~spmorph.geometry.DeformedSphere.perturbation_matrix` (the shares
    are the squared components in the basis ``Y_l,−l .. Y_l,l``).

    Parameters
    ----------
    surface : DeformedSphere
        The deformed sphere ``r = 1 + ε Σ c_lm Y_lm``.
    l : int
        The degree of the eigenspace that splits.

    Returns
    -------
    values : (2l + 1,) ndarray
        The first-order eigenvalues, ascending.
    shares : (2l + 1, 2l + 1) ndarray
        Row ``i``: the squared components of eigenvector ``i`` in ``Y_l,−l .. Y_l,l``.

    Examples
    --------
    >>> values, shares = first_order_splitting(DeformedSphere({(2, 0): 1.0}, epsilon=0.01), 1)
    >>> np.round(values, 4).tolist()      # m = 0 down by 4εγ, m = ±1 (twice) up by half as much
    [1.9899, 2.005, 2.005]
    """
    G = surface.perturbation_matrix(l)
    gamma, V = np.linalg.eigh(0.5 * (G + G.T))
    lam = l * (l + 1) * (1 - 2 * surface.epsilon * gamma)
    order = np.argsort(lam, kind="stable")
    return lam[order], (V[:, order] ** 2).T


def _interpolate(points: FloatArray, values: FloatArray, at: FloatArray) -> FloatArray:
    """Inverse-distance interpolation from the ``_NEIGHBOURS`` nearest points (to draw a field on the net)."""
    from scipy.spatial import cKDTree

    d, idx = cKDTree(points).query(at, k=_NEIGHBOURS)
    w = 1.0 / np.maximum(d, 1e-12)
    w /= w.sum(axis=1, keepdims=True)
    v = np.asarray(values)
    return np.einsum("nk,nk...->n...", w, v[idx])


def _graph_segments(surface: DeformedSphere, points: FloatArray, op: LaplaceOperator) -> FloatArray:
    """The proximity graph's edges as polylines on the surface: each chord cut up, carried radially onto it.

    A chord of length ρ dips ``ρ²/8`` below a unit sphere; it is cut into
    enough pieces that each dips less than 0.1 % of the radius, so the lines
    lie on the surface.
    """
    L = op.stiffness.tocoo()
    upper = L.row < L.col
    i, j = L.row[upper], L.col[upper]
    rho = _parameter(op, "rho")
    pieces = max(1, math.ceil(math.sqrt(rho * rho / 8.0 / 1e-3)))
    t = np.linspace(0.0, 1.0, pieces + 1)
    chords = (1 - t)[None, :, None] * points[i][:, None, :] + t[None, :, None] * points[j][:, None, :]
    on = surface.point(chords.reshape(-1, 3)).reshape(chords.shape)
    return np.stack([on[:, :-1], on[:, 1:]], axis=2).reshape(-1, 2, 3)


def _area_means(surface: DeformedSphere, terms: list[tuple[int, int]]) -> FloatArray:
    """``(1/A) ∫ Y_lm(u) dA`` for each ``(l, m)``: the mean an area-uniform sample of the surface has.

    Gauss–Legendre in ``cos θ`` times the trapezoid rule in φ (spectrally
    accurate for these smooth integrands), as for :attr:`DeformedSphere.area`.
    """
    nz = 2 * max([surface.degree, *(l for l, _ in terms)]) + 64
    z, wz = np.polynomial.legendre.leggauss(nz)
    phi = 2 * np.pi * np.arange(2 * nz) / (2 * nz)
    s = np.sqrt(1 - z * z)
    U = np.stack([np.outer(s, np.cos(phi)), np.outer(s, np.sin(phi)), np.repeat(z[:, None], phi.size, 1)], -1)
    U = U.reshape(-1, 3)
    w = np.repeat(wz, phi.size) * surface.area_element(U)
    return np.array([float(np.sum(w * shapes.real_spherical_harmonic(l, m, U)) / np.sum(w))
                     for l, m in terms])


# -- the study -----------------------------------------------------------------------------------------------


@dataclass
class _State:
    cfg: EigenspacesConfig
    k: int
    exact: FloatArray
    degree_of: np.ndarray
    tables: list[Table] = field(default_factory=list)
    figures: list[FigureSpec] = field(default_factory=list)
    claims: list[Claim] = field(default_factory=list)
    sections: list[str] = field(default_factory=list)


def eigenspaces_study(config: EigenspacesConfig | None = None, *,
                      progress: ProgressCallback | None = None) -> StudyResult:
    """Run the eigenspaces study (see the module docstring).

    Parameters
    ----------
    config : EigenspacesConfig, optional
        Default :class:`EigenspacesConfig` (nets of 1,000 and 10,000 points;
        about two minutes on two cores); ``EigenspacesConfig.quick_config()``
        runs in seconds.
    progress : callable, optional
        ``progress(done, total, message)``.

    Returns
    -------
    StudyResult
        Tables ``nets`` (each ε-net's δ, separation and coverings),
        ``uniformity`` (the samples against the area distribution),
        ``graphs`` (degrees and construction time), ``convergence_n``,
        ``convergence_rho``, ``fujiwara``, ``splitting``, ``first_order``,
        ``angles``, ``resemblance``, ``s3``, ``s3_clusters``; the claims
        ledger; figures; a Markdown report.

    References
    ----------
    D. Burago, S. Ivanov and Y. Kurylev, "A graph discretization of the
    Laplace–Beltrami operator", Journal of Spectral Theory 4 (2014) 675–714.
    K. Fujiwara, "Eigenvalues of Laplacians on a closed Riemannian manifold
    and its nets", Proc. AMS 123 (1995) 2585–2594.
    J. Arvo, "Stratified sampling of 2-manifolds", SIGGRAPH 2001 course notes.

    Examples
    --------
    >>> cfg = EigenspacesConfig(points=(200, 400), sizes=(200, 400), rho_factors=(4.0,), epsilons=(0.0, 1.0),
    ...                         lmax=1, reference_level=2, s3_points=300, s3_stretches=(1.0,), s3_lmax=1,
    ...                         cell=120, quick=True)
    >>> result = eigenspaces_study(cfg)
    >>> sorted(t.name for t in result.tables)[:3]
    ['angles', 'convergence_n', 'convergence_rho']
    """
    cfg = config if config is not None else EigenspacesConfig()
    if cfg.lmax < 1 or cfg.s3_lmax < 1:
        raise OptionError(f"lmax and s3_lmax must be >= 1; got {cfg.lmax}, {cfg.s3_lmax}")
    if min(cfg.points) < 100 or min(cfg.sizes) < 100 or cfg.s3_points < 100:
        raise OptionError("the study needs at least 100 points per net")
    if cfg.rho_factor <= 1 or cfg.fujiwara_factor <= 1 or cfg.s3_rho_factor <= 1:
        raise OptionError("ρ must be a multiple > 1 of the net's spacing δ (the graph would have no edges)")
    DeformedSphere(cfg.coefficients, epsilon=max(cfg.epsilons, key=abs))  # star-shaped at the largest ε?
    k = (cfg.lmax + 1) ** 2
    st = _State(cfg, k, shapes.sphere_spectrum(k)[1:],
                np.repeat(np.arange(1, cfg.lmax + 1), [2 * l + 1 for l in range(1, cfg.lmax + 1)]))
    total = (2 * len(cfg.points) + len(cfg.sizes) + len(cfg.rho_factors) + len(cfg.epsilons)
             + len(cfg.s3_stretches) + 1)
    tick = StepReporter(total, progress)

    gen = np.random.default_rng(cfg.seed)
    graphs = _pipeline(st, gen, tick)
    _convergence(st, gen, tick)
    _splitting(st, gen, tick)
    _s3(st, gen, tick)
    st.figures[0:0] = graphs
    tick("figures")
    coeff_text = "; ".join(f"({l},{m}): {c:g}" for (l, m), c in cfg.coefficients.items())
    report = "\n\n".join([
        "# Eigenspaces of deformed spheres on the EAFIT pipeline (ε-nets, Burago graph Laplacian)",
        f"Surface r = 1 + ε Σ c_lm Y_lm with c = {{{coeff_text}}}; ε ∈ {list(cfg.epsilons)}; ε-nets of "
        f"{', '.join(str(n) for n in cfg.points)} points, each chosen by farthest-point sampling from "
        f"{cfg.pool_factor}× as many area-uniform samples of the surface; their spacing is written δ (the "
        f"paper's ε). Burago's weighted graph at ρ = {cfg.rho_factor:g}δ with the local Voronoi measure; the "
        f"paper's check configuration ρ = {cfg.fujiwara_factor:g}δ with unweighted edges; clusters l = "
        f"1..{cfg.lmax}; seed {cfg.seed}." + (" **Quick configuration** (small nets: expect errors of "
                                              "several per cent)." if cfg.quick else ""),
        *st.sections,
        "Tables: `claims.csv`, " + ", ".join(f"`{t.name}.csv`" for t in st.tables) + ".",
    ])
    params = {"coefficients": {f"{l},{m}": c for (l, m), c in cfg.coefficients.items()},
              "points": list(cfg.points), "pool_factor": cfg.pool_factor, "rho_factor": cfg.rho_factor,
              "fujiwara_factor": cfg.fujiwara_factor, "sizes": list(cfg.sizes),
              "rho_factors": list(cfg.rho_factors), "epsilons": list(cfg.epsilons), "lmax": cfg.lmax,
              "reference_level": cfg.reference_level, "s3_points": cfg.s3_points,
              "s3_stretches": list(cfg.s3_stretches), "s3_rho_factor": cfg.s3_rho_factor,
              "s3_lmax": cfg.s3_lmax, "seed": cfg.seed, "quick": cfg.quick}
    return StudyResult("eigenspaces", tuple(st.tables), tuple(st.figures), report, params,
                       claims=tuple(st.claims))


def _pipeline(st: _State, gen: np.random.Generator, tick: Callable[[str], None]) -> list[MeshFigure]:
    """Sampling, nets and graphs at the paper's sizes, on the round and the most deformed surface."""
    cfg = st.cfg
    eps_max = max(cfg.epsilons, key=abs)
    net_rows, graph_rows, uni_rows = [], [], []
    drawings: list[tuple[float, TriMesh, list[dict[str, object]]]] = []
    degrees_big: np.ndarray | None = None
    graph_seconds: dict[int, float] = {}
    for eps in (0.0, eps_max):
        surface = DeformedSphere(cfg.coefficients, epsilon=eps)
        draw_on = surface.triangulate(5 if not cfg.quick else 4)
        columns: list[dict[str, object]] = []
        drawings.append((eps, draw_on, columns))
        for N in cfg.points:
            net = surface_net(_deformed_sampler(surface), N, pool_factor=cfg.pool_factor, rng=gen)
            op, seconds = _burago(net.points, cfg.rho_factor * net.delta)
            if eps == 0.0:
                graph_seconds[N] = seconds
            degree = np.diff(op.stiffness.indptr) - 1
            net_rows.append((eps, N, net.delta, net.separation, net.surface_covering, net.pool_covering,
                             net.seconds))
            graph_rows.append((eps, N, _parameter(op, "rho"), float(degree.mean()), int(degree.min()),
                               int(degree.max()), seconds))
            if N == max(cfg.points):
                degrees_big = degree
            columns.append({"segments": _graph_segments(surface, net.points, op),
                            "line_width": 0.9 if N <= 2000 else 0.35})
            tick(f"ε = {eps:g}: net and graph of {N} points")
        if eps == eps_max:
            pool = sample_surface(surface, cfg.pool_factor * max(cfg.points), rng=gen)
            # uniform directions: not area-uniform
            naive = surface.point(sphere_points(pool.shape[0], rng=gen))
            terms = sorted(cfg.coefficients) or [(1, 0)]
            exact_means = _area_means(surface, terms)
            means: dict[str, FloatArray] = {"the surface's area (exact)": exact_means}
            for name, X in (("area-uniform samples (rejection)", pool),
                            ("uniform directions, carried radially", naive)):
                U = X / np.linalg.norm(X, axis=1, keepdims=True)
                Y = np.stack([shapes.real_spherical_harmonic(l, m, U) for l, m in terms], axis=1)
                means[name] = Y.mean(axis=0)
                zscore = (Y.mean(axis=0) - exact_means) / (Y.std(axis=0) / math.sqrt(X.shape[0]))
                uni_rows += [(eps, name, X.shape[0], f"Y{l},{m}", float(Y[:, j].mean()),
                              float(exact_means[j]), float(zscore[j])) for j, (l, m) in enumerate(terms)]
            uni_bars = BarFigure(
                "sampling_uniformity", f"Area-uniform sampling of the deformed surface (ε = {eps_max:g})",
                tuple(f"Y{_harmonic_label(l, m)}" for l, m in terms),
                {k: [float(v) for v in vals] for k, vals in means.items()},
                ylabel="mean of Y_lm(x/|x|) over the samples (dimensionless)",
                xlabel="the deformation's own harmonics",
                caption="The mean of each harmonic of the deformation over the samples of the most deformed "
                        "surface, beside its mean under the surface's area (quadrature): area-uniform "
                        "samples (Arvo's rejection) have the area's means; uniform directions carried "
                        "radially onto the surface have means near 0 (the sphere's). z-scores are in "
                        "uniformity.csv.",
                tables=("uniformity",))
    nets = Table.from_rows("nets",
                           ("epsilon", "n_points", "delta", "separation", "surface_covering", "pool_covering",
                            "seconds"), net_rows,
                           "one ε-net per deformation and size: its spacing δ (covering radius of its pool "
                           "of samples), the smallest distance between its points, the largest distance from "
                           "a fresh area-uniform sample to it and to the pool, and the seconds to sample and "
                           "choose it")
    graphs = Table.from_rows("graphs",
                             ("epsilon", "n_points", "rho", "mean_degree", "min_degree", "max_degree",
                              "seconds"), graph_rows,
                             f"the Burago proximity graph of each net (ρ = {cfg.rho_factor:g}δ): degrees and "
                             "the seconds to find its pairs, weigh them and assemble the operator")
    uniformity = Table.from_rows("uniformity",
                                 ("epsilon", "sample", "n", "harmonic", "sample_mean", "area_mean",
                                  "z_score"), uni_rows,
                                 "the mean of each of the deformation's harmonics Y_lm over the samples "
                                 "against its mean under the surface's area, and the z-score of the "
                                 "difference (an area-uniform sample has |z| below about 3)")
    st.tables += [nets, graphs, uniformity]
    if degrees_big is not None:
        counts = np.bincount(degrees_big)
        nz = np.flatnonzero(counts)
        lo, hi = int(nz[0]), int(nz[-1])
        bins = np.linspace(lo, hi + 1, min(16, hi - lo + 1) + 1)
        hist, _ = np.histogram(degrees_big, bins=bins)
        st.figures.append(BarFigure(
            "degree_histogram", f"Burago graph degrees ({max(cfg.points)} points, ε = {eps_max:g})",
            tuple(f"{int(a)}–{int(b) - 1}" for a, b in zip(bins[:-1], bins[1:], strict=True)),
            {"points": [float(c) for c in hist]}, ylabel="points",
            xlabel=f"degree (neighbours within ρ = {cfg.rho_factor:g}δ)",
            caption="How many net points have each number of neighbours within the graph radius, on the most "
                    "deformed surface: every point has far fewer than N − 1 neighbours (the graph is not "
                    "complete) and the degrees differ from point to point.",
            tables=("graphs",)))
    st.figures.append(uni_bars)
    # the paper's claims about its pipeline
    claim = "The sampling is uniform with respect to area on the deformed surface, whatever its deformation."
    test = ("the mean of each of the deformation's harmonics over the samples equals its mean under the "
            "surface's area within 3 standard errors (|z| < 3)")
    good = [r for r in uni_rows if r[1].startswith("area-uniform")]
    bad = [r for r in uni_rows if r[1].startswith("uniform directions")]
    st.claims.append(judge_all(SEED, "Sec. 3.2 and Sec. 4 (Figs. 3, 6)", claim, test,
                               {r[3]: abs(r[6]) < 3 for r in good},
                               measured=f"{good[0][2]} samples at ε = {eps_max:g}: z = "
                                        + ", ".join(f"{r[6]:+.2f} ({r[3]})" for r in good)
                                        + "; uniform directions carried radially: z = "
                                        + ", ".join(f"{r[6]:+.1f}" for r in bad)))
    claim = "The graph is built on an ε-net of the surface: ε-separated, and covering the surface within ε."
    test = ("per net: the smallest distance between points is ≥ δ, and a fresh area-uniform sample lies "
            "within δ + (the pool's own spacing) of the net")
    st.claims.append(judge_all(SEED, "Sec. 3.3, the construction", claim, test, {
        f"{r[1]} points, ε = {r[0]:g}": r[3] >= r[2] and r[4] <= r[2] + r[5] for r in net_rows},
        measured="; ".join(f"{r[1]} points, ε = {r[0]:g}: δ {r[2]:.4f}, separation {r[3]:.4f}, fresh sample "
                           f"within {r[4]:.4f} (pool spacing {r[5]:.4f})" for r in net_rows)))
    claim = "The proximity graph is not complete: its nodes have different degrees."
    test = "per graph: the largest degree is below N − 1 and the degrees are not all equal"
    st.claims.append(judge_all(SEED, "Sec. 4, after Figs. 5 and 8", claim, test, {
        f"{r[1]} points, ε = {r[0]:g}": r[5] < r[1] - 1 and r[4] < r[5] for r in graph_rows},
        measured="; ".join(f"{r[1]} points, ε = {r[0]:g}: degree {r[4]}–{r[5]} (mean {r[3]:.1f})"
                           for r in graph_rows)))
    claim = ("Building the distance matrix, adjacency matrix and graph takes time exponential in the number "
             "of points.")
    test = ("the graph's construction time grows more than a hundredfold from the smallest net to one ten "
            "times larger")
    sizes = sorted(graph_seconds)
    if len(sizes) >= 2 and sizes[-1] >= 10 * sizes[0]:
        a, b = sizes[0], sizes[-1]
        ratio = graph_seconds[b] / max(graph_seconds[a], 1e-9)
        st.claims.append(judge_all(SEED, "Sec. 5, third paragraph", claim, test,
                                   {f"{a} → {b} points": ratio > 100},
                                   measured=f"{graph_seconds[a]:.3g} s → {graph_seconds[b]:.3g} s "
                                            f"({ratio:.1f}x for {b / a:g}x the points; KD-tree neighbour "
                                            "search, not a distance matrix)"))
    else:
        st.claims.append(not_testable(SEED, "Sec. 5, third paragraph", claim, test,
                                      "the run has no pair of net sizes ten times apart"))
    names = [f"{N} points" for N in cfg.points]
    st.sections += [
        "## The pipeline: samples, ε-nets, the proximity graph",
        "Area-uniform samples by rejection (Arvo 2001); the ε-net chosen from them by farthest-point "
        "sampling (its δ is the measured covering radius of the pool, and every two net points are at least "
        f"δ apart); the graph joins net points closer than ρ = {cfg.rho_factor:g}δ, with Burago's weights "
        "2(n+2)/(ν_n ρ^(n+2)) μ_i μ_j and the local Voronoi measure μ.",
        markdown_table(nets.header, nets.rows()), markdown_table(graphs.header, graphs.rows()),
        markdown_table(uniformity.header, uniformity.rows()),
        "![](graph.png)", "![](graph_deformed.png)", "![](sampling_uniformity.png)",
        "![](degree_histogram.png)"]
    figures = []
    for eps, mesh, columns in drawings:
        plain = np.full((mesh.n_vertices, 3), 0.95)
        figures.append(MeshFigure(
            "graph" if eps == 0.0 else "graph_deformed",
            f"The proximity graphs (ρ = {cfg.rho_factor:g}δ) of ε-nets of the "
            f"{'round sphere' if eps == 0 else f'deformed sphere (ε = {eps:g})'}",
            (mesh,), ((plain,) * len(columns),), col_titles=tuple(names), column_options=tuple(columns),
            cell_size=(2 * cfg.cell, 2 * cfg.cell),
            caption=f"Each net's proximity graph drawn on the {'round' if eps == 0 else 'deformed'} surface: "
                    "every edge joins two net points closer than ρ and is drawn as a line carried onto the "
                    f"surface (the paper's figures 4-5 and 7-8, nets of {' and '.join(names)}). The surface "
                    "is drawn plain: the lines are the graph itself, not a triangulation; every point has "
                    "its own number of neighbours.",
            render_options={"line_color": "#1f3d7a"}, tables=("graphs", "nets")))
    return figures


def _worst(lam: FloatArray, exact: FloatArray) -> float:
    return float(np.abs(lam / exact - 1.0).max())


def _convergence(st: _State, gen: np.random.Generator, tick: Callable[[str], None]) -> None:
    cfg, k, exact = st.cfg, st.k, st.exact
    sphere = DeformedSphere({}, epsilon=0.0)
    rows: list[tuple[object, ...]] = []
    worst: dict[str, list[float]] = {"burago": [], "unweighted": [], "cotan (hull)": []}
    nets: dict[int, SurfaceNet] = {}
    for N in cfg.sizes:
        net = surface_net(_deformed_sampler(sphere), N, pool_factor=cfg.pool_factor, rng=gen)
        nets[N] = net
        ops = {"burago": _burago(net.points, cfg.rho_factor * net.delta)[0],
               "unweighted": _burago(net.points, cfg.fujiwara_factor * net.delta, measure="uniform",
                                     area=4 * np.pi)[0],
               "cotan (hull)": cast(LaplaceOperator, laplacian(star_triangulation(net.points), "cotan"))}
        for name, op in ops.items():
            lam = _spectrum(op, k)[0][1:]
            worst[name].append(_worst(lam, exact))
            for l in range(1, cfg.lmax + 1):
                e = lam[st.degree_of == l] / exact[st.degree_of == l] - 1.0
                rows.append((N, name, net.delta, _parameter(op, "rho", float("nan")), l,
                             float(lam[st.degree_of == l].mean()), float(l * (l + 1)), float(np.abs(e).max()),
                             float(e.mean())))
        tick(f"round sphere, net of {N} points")
    conv_n = Table.from_rows("convergence_n",
                             ("n_points", "operator", "delta", "rho", "l", "mean_eigenvalue", "exact",
                              "worst_rel_error", "mean_rel_error"), rows,
                             "one row per net size, operator and degree l on the round unit sphere: Burago "
                             f"(ρ = {cfg.rho_factor:g}δ, local measure), unweighted edges (ρ = "
                             f"{cfg.fujiwara_factor:g}δ) and cotan on the hull of the same net")
    big = nets[max(cfg.sizes)]
    rho_rows = []
    for f in cfg.rho_factors:
        for name, kwargs in (("burago", {}), ("unweighted", {"measure": "uniform", "area": 4 * np.pi})):
            op = _burago(big.points, f * big.delta, **kwargs)[0]  # type: ignore[arg-type]
            lam = _spectrum(op, k)[0][1:]
            pairs = int(_parameter(op, "pairs"))
            rho_rows.append((max(cfg.sizes), name, f, f * big.delta, pairs * 2 / max(cfg.sizes),
                             _worst(lam, exact), float((lam / exact - 1).mean())))
        tick(f"round sphere, ρ = {f:g}δ")
    conv_rho = Table.from_rows("convergence_rho",
                               ("n_points", "operator", "rho_over_delta", "rho", "mean_degree",
                                "worst_rel_error", "mean_rel_error"), rho_rows,
                               f"one row per ρ/δ and weighting on the net of {max(cfg.sizes)} points (δ = "
                               f"{big.delta:.4g})")
    fuji_rows = []
    for N in cfg.points:
        net = nets.get(N) or surface_net(_deformed_sampler(sphere), N, pool_factor=cfg.pool_factor, rng=gen)
        unweighted = _burago(net.points, cfg.fujiwara_factor * net.delta, measure="uniform",
                             area=4 * np.pi)[0]
        lam = _spectrum(unweighted, k)[0][1:]
        fuji_rows += [(N, i + 1, int(st.degree_of[i]), float(lam[i]), float(exact[i]),
                       float(lam[i] / exact[i])) for i in range(k - 1)]
    fujiwara = Table.from_rows("fujiwara", ("n_points", "index", "l", "eigenvalue", "exact", "ratio"),
                               fuji_rows,
                               f"the unweighted graph Laplacian of ε-nets at ρ = {cfg.fujiwara_factor:g}δ, "
                               "normalized (the Burago constant with a uniform measure): eigenvalue over "
                               "l(l+1)")
    st.tables += [conv_n, conv_rho, fujiwara]
    label = f"max over l ≤ {cfg.lmax} of |λ / l(l+1) − 1| (dimensionless)"
    st.figures += [
        LineFigure("convergence_n", f"Round sphere: worst relative eigenvalue error for l ≤ {cfg.lmax}",
                   "net points N", label,
                   tuple(Series(n, np.asarray(cfg.sizes, float), np.asarray(v)) for n, v in worst.items()),
                   logx=True, logy=True,
                   caption="The largest relative error of the first clusters' eigenvalues against l(l+1) on "
                           "ε-nets of the round unit sphere, against the net's size: Burago's weighted "
                           f"graph (ρ = {cfg.rho_factor:g}δ), the unweighted graph of the paper's check (ρ = "
                           f"{cfg.fujiwara_factor:g}δ) and the cotan Laplacian of the hull of the same "
                           "points.",
                   tables=("convergence_n",)),
        LineFigure("convergence_rho", f"Round sphere, {max(cfg.sizes)} points: error against ρ/δ",
                   "ρ / δ (dimensionless)", label,
                   tuple(Series(name, np.array([r[2] for r in rho_rows if r[1] == name]),
                                np.array([r[5] for r in rho_rows if r[1] == name]))
                         for name in ("burago", "unweighted")),
                   logy=True,
                   caption="The same worst error on one net as the graph radius ρ changes in multiples of "
                           "the net's spacing δ: too small a ρ leaves each point a few neighbours in a "
                           "lattice-like net (their shells make the sums uneven), too large a ρ smooths the "
                           "spectrum (an O(ρ²) bias).",
                   tables=("convergence_rho",)),
        LineFigure("fujiwara", f"Unweighted ε-net graphs (ρ = {cfg.fujiwara_factor:g}δ): eigenvalue ratios",
                   "eigenvalue index", "λ_k(graph) / λ_k(sphere) (dimensionless)",
                   tuple(Series(f"{N} points", np.arange(1, k, dtype=float),
                                np.array([r[5] for r in fuji_rows if r[0] == N])) for N in cfg.points),
                   caption="Fujiwara's theorem, which the paper cites: on an ε-separated ε-net with ρ = 5ε "
                           "the normalized unweighted graph Laplacian's eigenvalues lie within a constant "
                           "factor C of the manifold's, C depending only on the dimension. One curve per net "
                           "size: bounded ratios whose band does not widen as the net grows.",
                   tables=("fujiwara",)),
    ]
    # claims
    bur = {N: w for N, w in zip(cfg.sizes, worst["burago"], strict=True)}
    unw = {N: w for N, w in zip(cfg.sizes, worst["unweighted"], strict=True)}
    small, large = min(cfg.sizes), max(cfg.sizes)
    claim = ("The spectrum of the weighted graph Laplacian is a very good approximation of the "
             "Laplace-Beltrami spectrum.")
    test = (f"on the round sphere: every eigenvalue up to l = {cfg.lmax} within {VERY_GOOD:.0%} of l(l+1) at "
            f"{large} points, and the worst error smaller at {large} than at {small} points")
    st.claims.append(judge_all(SEED, "Sec. 3.3 (after Burago, Ivanov & Kurylev)", claim, test,
                               {f"within {VERY_GOOD:.0%} at {large}": bur[large] <= VERY_GOOD,
                                f"{small} → {large} points": bur[large] < bur[small]},
                               measured="worst error " + ", ".join(f"{N}: {w:.2%}" for N, w in bur.items())))
    claim = "The approximation needs the net much finer than the graph radius (ε ≪ ρ)."
    test = (f"at {large} points: the worst error at the smallest ρ/δ swept exceeds the smallest worst error "
            "of the sweep")
    b = [r for r in rho_rows if r[1] == "burago"]
    lowest = min(b, key=lambda r: r[5])
    st.claims.append(judge_all(SEED, "Sec. 3.3, the motivation of the weights", claim, test,
                               {f"ρ = {b[0][2]:g}δ": b[0][5] > lowest[5]},
                               measured=", ".join(f"ρ = {r[2]:g}δ: {r[5]:.2%}" for r in b)))
    claim = ("On an ε-separated ε-net with ρ = 5ε, the normalized unweighted graph Laplacian's eigenvalues "
             "lie within a constant factor C of the manifold's, C depending only on the dimension "
             "(Fujiwara).")
    test = (f"the largest factor max(r, 1/r) of the ratios r = λ_k(graph)/l(l+1) at {max(cfg.points)} points "
            f"is within the factor {SIMILAR_FACTOR:g} of that at {min(cfg.points)} points (bounded as the "
            "net grows)")
    C = {N: max(max(r[5], 1 / r[5]) for r in fuji_rows if r[0] == N) for N in cfg.points}
    st.claims.append(judge_all(SEED, "Sec. 3.3 (Fujiwara 1995) and Sec. 5", claim, test,
                               {"C bounded": C[max(cfg.points)] <= SIMILAR_FACTOR * C[min(cfg.points)]},
                               measured=", ".join(f"C = {c:.3f} at {N} points" for N, c in C.items())))
    claim = ("Choosing edge weights (and vertex measures) matters for the quality of the approximation "
             "(proposed as future work).")
    test = (f"at every net size of the sweep, Burago's weighted graph (ρ = {cfg.rho_factor:g}δ) has a "
            "smaller worst error than the unweighted one")
    st.claims.append(judge_all(SEED, "Sec. 5, first paragraph", claim, test,
                               {f"{N} points": bur[N] < unw[N] for N in cfg.sizes},
                               measured=", ".join(f"{N}: {bur[N]:.2%} vs {unw[N]:.2%}" for N in cfg.sizes)))
    st.sections += [
        "## Convergence on the round sphere",
        markdown_table(("N", "burago worst", "unweighted worst", "cotan (hull) worst"),
                       [(n, a, b, c) for n, a, b, c in zip(cfg.sizes, worst["burago"], worst["unweighted"],
                                                           worst["cotan (hull)"], strict=True)]),
        "![](convergence_n.png)",
        f"Against ρ/δ at N = {large} (δ = {big.delta:.4g}):",
        markdown_table(("operator", "ρ/δ", "mean degree", "worst"),
                       [(r[1], r[2], r[4], r[5]) for r in rho_rows]),
        "![](convergence_rho.png)",
        "Fujiwara's bound (unweighted edges, ρ = 5δ): " + ", ".join(f"C = {c:.3f} at {N} points"
                                                                    for N, c in C.items()) + ".",
        "![](fujiwara.png)",
    ]


def _splitting(st: _State, gen: np.random.Generator, tick: Callable[[str], None]) -> None:
    cfg, k = st.cfg, st.k
    N = max(cfg.points)
    split_rows, fo_rows, angle_rows, res_rows = [], [], [], []
    eigen_meshes, eigen_fields, eigen_rows, eigen_titles = [], [], [], []
    show = [1, 2, 3] + ([4, 5, 6, 7, 8] if cfg.lmax >= 2 else [])
    show = [i for i in show if i < k][: (4 if cfg.quick else 8)]
    spreads: dict[tuple[float, int], float] = {}
    correlations: dict[int, float] = {}
    for eps in cfg.epsilons:
        surface = DeformedSphere(cfg.coefficients, epsilon=eps)
        net = surface_net(_deformed_sampler(surface), N, pool_factor=cfg.pool_factor, rng=gen)
        op = _burago(net.points, cfg.rho_factor * net.delta)[0]
        values, vectors = _spectrum(op, k)
        lam_b, Phi = values[1:], vectors[:, 1:]
        reference = cast(LaplaceOperator, laplacian(surface.triangulate(cfg.reference_level), "cotan"))
        lam_r = _spectrum(reference, k)[0][1:]
        U = net.points / np.linalg.norm(net.points, axis=1, keepdims=True)
        for idx in range(k - 1):
            l = int(st.degree_of[idx])
            split_rows.append((eps, "burago", l, idx + 1, float(lam_b[idx])))
            split_rows.append((eps, f"cotan (icosphere {cfg.reference_level})", l, idx + 1,
                               float(lam_r[idx])))
        for l in range(1, cfg.lmax + 1):
            sel = np.flatnonzero(st.degree_of == l)
            pred, pred_share = first_order_splitting(surface, l)
            spreads[(eps, l)] = float(np.ptp(lam_b[sel]))
            for j, i in enumerate(sel):
                split_rows.append((eps, "first order", l, int(i) + 1, float(pred[j])))
                fo_rows.append((eps, l, j, float(pred[j]), float(lam_r[i]), float(lam_b[i]),
                                int(np.argmax(pred_share[j])) - l))
            Y = _harmonics(l, U)
            ang = np.degrees(principal_angles(Phi[:, sel], Y, mass=op.mass))
            angle_rows.append((eps, l, float(ang.max()), float(ang.mean())))
            share = cluster_resemblance(Phi[:, sel], Y, op.mass)
            for j, i in enumerate(sel):
                best = int(np.argmax(share[j]))
                res_rows.append((eps, l, int(i) + 1, float(lam_b[i]), best - l, float(share[j, best]),
                                 float(share[j].sum()), " ".join(f"{s:.2f}" for s in share[j])))
            if eps == max(cfg.epsilons, key=abs) and eps != 0:
                a, b = lam_b[sel] - l * (l + 1), pred - l * (l + 1)
                correlations[l] = (float(np.corrcoef(a, b)[0, 1]) if np.ptp(a) > 0 and np.ptp(b) > 0
                                   else float("nan"))
        if eps in (min(cfg.epsilons), max(cfg.epsilons, key=abs)):
            mesh = surface.triangulate(5 if not cfg.quick else 4)
            fields = _interpolate(net.points, vectors[:, show], np.asarray(mesh.vertices))
            eigen_meshes.append(mesh)
            eigen_fields.append(tuple(fields[:, j] for j in range(len(show))))
            eigen_rows.append(f"ε = {eps:g}")
            eigen_titles.append(tuple(mode_label(i, float(values[i]), digits=3) for i in show))
        tick(f"deformation ε = {eps:g}")
    splitting = Table.from_rows("splitting", ("epsilon", "operator", "l", "index", "eigenvalue"), split_rows,
                                "one row per ε, operator and eigenvalue index (1 = first non-zero); each ε "
                                f"has its own samples and net of {N} points")
    first_order = Table.from_rows("first_order",
                                  ("epsilon", "l", "level", "first_order", "cotan_reference", "burago",
                                   "dominant_m"), fo_rows,
                                  "first-order prediction l(l+1)(1 − 2εγ) beside the computed eigenvalues; "
                                  "dominant_m: the Y_lm with the largest share of the predicted eigenvector")
    angles = Table.from_rows("angles", ("epsilon", "l", "max_angle_deg", "mean_angle_deg"), angle_rows,
                             "principal angles between each Burago cluster and span{Y_lm : m = −l..l} at the "
                             "net points' directions (M inner product)")
    resemblance = Table.from_rows("resemblance",
                                  ("epsilon", "l", "index", "eigenvalue", "best_m", "best_share",
                                   "in_span", "shares_m_from_-l"), res_rows,
                                  "which Y_lm each split Burago eigenvector resembles: squared projections "
                                  "on the M-orthonormalized Y_l,-l..Y_l,l")
    st.tables += [splitting, first_order, angles, resemblance]
    eps_axis = np.asarray(cfg.epsilons, float)
    methods = (("burago", "Burago graph Laplacian (ε-net)", "o"),
               (f"cotan (icosphere {cfg.reference_level})",
                f"cotan reference (icosphere {cfg.reference_level})", ""),
               ("first order", "first-order perturbation theory", ""))
    series = [Series(label, eps_axis, splitting.where(operator=operator, index=idx + 1).column("eigenvalue")
                     - st.degree_of[idx] * (st.degree_of[idx] + 1), marker=marker,
                     panel=f"l = {st.degree_of[idx]}: λ − {st.degree_of[idx] * (st.degree_of[idx] + 1)}")
              for operator, label, marker in methods for idx in range(k - 1)]
    st.figures.append(LineFigure(
        "splitting",
        "Eigenvalue clusters split as the deformation ε grows: λ − l(l+1), one panel per cluster",
        "deformation amplitude ε (dimensionless)", "λ − l(l+1) (unit sphere: 0 at ε = 0)", tuple(series),
        caption="Each curve follows one eigenvalue of the cluster l(l+1) (2l + 1 of them per panel) as ε "
                "grows, shifted by l(l+1) so that the splitting shows: the Burago graph Laplacian of an "
                f"ε-net of {N} points of each surface (markers; new samples for every ε), the cotan "
                "Laplacian of a fine icosphere mesh of the same surface, and first-order perturbation "
                "theory, one colour each.",
        tables=("splitting", "first_order")))
    st.figures.append(LineFigure(
        "angles", "Largest principal angle between each cluster and span{Y_lm}",
        "deformation amplitude ε (dimensionless)", "largest principal angle (degrees)",
        tuple(Series(f"l = {l}", eps_axis, angles.where(l=l).column("max_angle_deg"))
              for l in range(1, cfg.lmax + 1)),
        caption="How far the eigenvectors of each Burago cluster turn away from the span of the degree-l "
                "spherical harmonics as ε grows (0° = inside the span; M inner product; a fresh net for "
                "every ε).",
        tables=("angles",)))
    st.figures.append(MeshFigure(
        "eigenfunctions", "Burago eigenfunctions on the round and the most deformed surface",
        tuple(eigen_meshes),
        tuple(eigen_fields), row_titles=tuple(eigen_rows), cell_titles=tuple(eigen_titles),
        cell_size=(cfg.cell, cfg.cell), normalize=True, colorbar_label="φ / max|φ| in each panel",
        caption=f"Eigenfunctions of the Burago graph Laplacian of the {N}-point net, carried from the net's "
                "points onto a triangulation of the surface by inverse-distance weights of the "
                f"{_NEIGHBOURS} nearest points, one row per ε (each panel scaled to its own largest |φ|). "
                "Within a degenerate cluster the solver's basis is arbitrary, so compare spans (the angles "
                "figure) rather than single panels.",
        tables=("resemblance",)))
    eps_max = max(cfg.epsilons, key=abs)
    claim = ("Small harmonic deformations of the sphere split the eigenspaces of its Laplacian (what the "
             "study sets out to analyze).")
    test = ("per cluster l: on the Burago graph the cluster's spread at the largest ε is at least twice its "
            "spread on the round sphere (the sampling noise), and its shifts correlate with first-order "
            "theory's (r ≥ 0.9)")
    if eps_max == 0 or 0.0 not in cfg.epsilons:
        st.claims.append(not_testable(SEED, "Sec. 1 and Sec. 3.2", claim, test, "the run has no round and "
                                      "deformed pair"))
    else:
        st.claims.append(judge_all(SEED, "Sec. 1 and Sec. 3.2", claim, test, {
            f"l = {l}": (spreads[(eps_max, l)] >= 2 * spreads[(0.0, l)]
                         and correlations.get(l, float("nan")) >= 0.9)
            for l in range(1, cfg.lmax + 1)},
            measured="; ".join(f"l = {l}: spread {spreads[(0.0, l)]:.3g} → {spreads[(eps_max, l)]:.3g}, r = "
                               f"{correlations.get(l, float('nan')):.2f}" for l in range(1, cfg.lmax + 1))))
    fo_last = [r for r in fo_rows if r[0] == eps_max]
    st.sections += [
        "## Splitting",
        "First order: a normal displacement εf of the unit sphere changes the metric conformally, g ↦ (1 + "
        "2εf) g, and Δ_{e^{2φ}g} = e^{−2φ}Δ_g in two dimensions, so the cluster l(l+1) splits into l(l+1)(1 "
        "− 2εγ_k), γ_k the eigenvalues of G_mm' = Σ c_LM ∫ Y_LM Y_lm Y_lm' dΩ. Every ε has its own samples "
        "and net, as the paper's pipeline does, so the Burago curves carry the sampling noise of one net "
        "each.",
        "![](splitting.png)",
        f"At ε = {eps_max:g}:",
        markdown_table(("l", "level", "first order", "cotan reference", "burago", "dominant m"),
                       [r[1:] for r in fo_last]),
        "## Eigenspaces",
        "Largest principal angle (degrees) between each Burago cluster and span{Y_lm}:",
        markdown_table(("ε", "l", "max angle", "mean angle"), angle_rows),
        "Which Y_lm each split eigenvector resembles (largest share of its projection; `resemblance.csv` has "
        "all):",
        markdown_table(("ε", "l", "index", "λ", "best m", "share", "in span"),
                       [r[:7] for r in res_rows if r[0] == eps_max]),
        "![](angles.png)", "![](eigenfunctions.png)",
    ]


def _cut_sizes(values: FloatArray, pieces: int) -> list[int]:
    """Sizes of the groups of sorted ``values`` cut at their ``pieces − 1`` largest relative gaps."""
    v = np.sort(np.asarray(values, dtype=np.float64))
    if pieces <= 1 or v.size < 2:
        return [int(v.size)]
    gaps = v[1:] / v[:-1] - 1.0
    cuts = np.sort(np.argsort(gaps)[-(pieces - 1):]) + 1
    return [int(s) for s in np.diff(np.concatenate([[0], cuts, [v.size]]))]


def _s3(st: _State, gen: np.random.Generator, tick: Callable[[str], None]) -> None:
    cfg = st.cfg
    L = cfg.s3_lmax
    k3 = sum((l + 1) ** 2 for l in range(L + 1))
    degree_of = np.concatenate([[l] * (l + 1) ** 2 for l in range(1, L + 1)])
    exact = np.array([l * (l + 2) for l in degree_of], dtype=float)
    rows, cluster_rows = [], []
    spectra: dict[float, tuple[SurfaceNet, FloatArray, FloatArray]] = {}
    for a in cfg.s3_stretches:

        def sampler(n: int, g: np.random.Generator, a: float = a) -> FloatArray:
            return stretched_s3_samples(n, a, rng=g)

        net = surface_net(sampler, cfg.s3_points, pool_factor=cfg.pool_factor, rng=gen)
        op = _burago(net.points, cfg.s3_rho_factor * net.delta, dimension=3, measure="uniform",
                     area=_stretched_volume(a))[0]
        values, vectors = _spectrum(op, k3)
        spectra[a] = (net, values, vectors)
        lam = values[1:]
        rows += [(a, i + 1, int(degree_of[i]), float(lam[i]), float(exact[i])) for i in range(k3 - 1)]
        tick(f"S³ stretched by {a:g}: net of {cfg.s3_points} points")
    s3 = Table.from_rows("s3", ("stretch", "index", "l", "eigenvalue", "s3_eigenvalue"), rows,
                         f"Burago (n = 3, ρ = {cfg.s3_rho_factor:g}δ, uniform measure) on an ε-net of "
                         f"{cfg.s3_points} points of S³ stretched along x₄ by a: eigenvalue beside l(l+2) of "
                         "the round S³")
    # the round S³: (l+1)²-fold clusters
    round_a = min(cfg.s3_stretches)
    lam0 = spectra[round_a][1][1:]
    sizes0 = _cut_sizes(lam0, L)
    means = {l: float(lam0[degree_of == l].mean()) for l in range(1, L + 1)}
    for a in cfg.s3_stretches:
        lam = spectra[a][1][1:]
        for l in range(1, L + 1):
            sel = lam[degree_of == l]
            expected = str((l + 1) ** 2) if a == 1.0 else " ".join(str(2 * j + 1) for j in range(l + 1))
            cluster_rows.append((a, l, (l + 1) ** 2, " ".join(str(s) for s in _cut_sizes(sel, l + 1)),
                                 expected, float(sel.min()), float(sel.max())))
    clusters = Table.from_rows("s3_clusters",
                               ("stretch", "l", "multiplicity", "level_sizes", "expected_sizes",
                                "lowest", "highest"), cluster_rows,
                               "each S³ cluster l (multiplicity (l+1)²) cut at its l largest gaps: the sizes "
                               "of the levels it split into, beside what is expected: one level on the round "
                               "S³ (a = 1, where the cuts only show noise), the multiplicities 1, 3, ..., "
                               "2l+1 that a deformation keeping the symmetry of S² allows otherwise")
    st.tables += [s3, clusters]
    st.figures.append(LineFigure(
        "s3_splitting", "S³ stretched along x₄: λ − l(l+2), one panel per cluster",
        "stretch a (semi-axis along x₄)",
        "λ − l(l+2) (round S³: 0)",
        tuple(Series("Burago graph Laplacian (ε-net of S³)", np.asarray(cfg.s3_stretches, float),
                     np.array([spectra[a][1][1 + i] for a in cfg.s3_stretches]) - exact[i], marker="o",
                     panel=f"l = {degree_of[i]}: (l+1)² = {(degree_of[i] + 1) ** 2}") for i in range(k3 - 1)),
        caption=f"The eigenvalues of the Burago graph Laplacian on ε-nets of {cfg.s3_points} points of S³ ⊂ "
                "R⁴ stretched along one axis, minus l(l+2): each (l+1)²-fold cluster of the round S³ fans "
                "out into levels as the stretch grows; a stretch that keeps the rotations of the first three "
                "axes allows multiplicities 1, 3, ..., 2l+1, those of S².",
        tables=("s3", "s3_clusters")))
    # the stereographic picture: spheres |y| = R of R³ are the images of the 2-spheres x₄ = (R² − 1)/(R² + 1)
    # of S³
    a_max = max(cfg.s3_stretches)
    net, values, vectors = spectra[a_max]
    show = [i for i in (1, 2, 5, 6) if i < k3]
    radii = (0.6, 1.0, 1.6)
    ball = shapes.icosphere(4 if not cfg.quick else 3)
    meshes, fields = [], []
    for R in radii:
        y = np.asarray(ball.vertices) * R
        r2 = (y * y).sum(axis=1, keepdims=True)
        x = np.hstack([2 * y, r2 - 1]) / (r2 + 1)  # on the round S³
        x[:, 3] *= a_max  # the same point of the stretched one
        # each eigenfunction on one scale for all three spheres: its largest |φ| on the net
        f = _interpolate(net.points, vectors[:, show], x) / np.abs(vectors[:, show]).max(axis=0)
        meshes.append(TriMesh(y, ball.faces))
        fields.append(tuple(f[:, j] for j in range(len(show))))
    st.figures.append(MeshFigure(
        "s3_stereographic", f"Eigenfunctions of S³ (stretched by {a_max:g}) in the stereographic picture",
        tuple(meshes), tuple(fields), row_titles=tuple(f"|y| = {R:g}" for R in radii),
        cell_titles=tuple(tuple(mode_label(i, float(values[i]), digits=3) for i in show) for _ in radii),
        cell_size=(cfg.cell, cfg.cell), colorbar="columns",
        colorbar_label=tuple(f"φ{subscript(i)} / max|φ{subscript(i)}| on the net" for i in show),
        caption="Stereographic projection from the pole (0, 0, 0, 1) carries S³ onto R³, and the 2-sphere x₄ "
                "= (R² − 1)/(R² + 1) of S³ onto the sphere |y| = R (rows). Each column shows one "
                "eigenfunction of the graph Laplacian of the S³ net on the three spheres (inverse-distance "
                "weights of its nearest net points), on one colour scale per column: a singlet (a function "
                "of x₄) is constant on each sphere and changes from row to row, a triplet member looks like "
                "one of S²'s l = 1 functions.",
        tables=("s3",)))
    claim = ("The graph discretization still approximates the spectrum in higher dimension: on S³ the "
             "eigenvalues l(l+2) with their multiplicities (l+1)².")
    test = (f"on the net of the round S³: the {L - 1} largest gaps of the first {k3 - 1} non-zero "
            "eigenvalues cut them into clusters of sizes "
            f"{', '.join(str((l + 1) ** 2) for l in range(1, L + 1))}, and each cluster's mean lies within "
            "10 % of l(l+2)")
    cases = {"multiplicities": sizes0 == [(l + 1) ** 2 for l in range(1, L + 1)]}
    cases |= {f"l = {l}": abs(means[l] / (l * (l + 2)) - 1) <= 0.10 for l in range(1, L + 1)}
    st.claims.append(judge_all(SEED, "Sec. 2 (after Burago et al.): graphs where triangulations fail in "
                                     "higher dimensions", claim, test, cases,
                               measured=f"cluster sizes {sizes0}; means " + ", ".join(
                                   f"l = {l}: {means[l]:.3g} (exact {l * (l + 2)})"
                                   for l in range(1, L + 1))))
    claim = ("The eigenvalues on S³ correspond to those on S² (the conjecture the paper's S³ question leads "
             "to): tested as, under a deformation keeping the symmetry of S², each S³ cluster splits into "
             "S²'s multiplicities 1, 3, ..., 2l+1.")
    test = (f"at the largest stretch (a = {a_max:g}): cutting each cluster l at its l largest gaps gives "
            "levels of sizes 1, 3, ..., 2l+1 (in some order)")
    if a_max == round_a:
        st.claims.append(not_testable(SEED, "Sec. 1, the conjecture on S³ and S²", claim, test,
                                      "the run has no stretched S³"))
    else:
        got = {r[1]: r[3] for r in cluster_rows if r[0] == a_max}
        st.claims.append(judge_all(SEED, "Sec. 1, the conjecture on S³ and S²", claim, test, {
            f"l = {l}": sorted(int(s) for s in got[l].split()) == [2 * j + 1 for j in range(l + 1)]
            for l in range(1, L + 1)}, measured="; ".join(f"l = {l}: levels of {got[l]}"
                                                          for l in range(1, L + 1))))
    st.sections += [
        "## The S³ question",
        f"An ε-net of {cfg.s3_points} points of S³ ⊂ R⁴ (and of S³ stretched along x₄ by a), Burago's graph "
        f"Laplacian with n = 3 at ρ = {cfg.s3_rho_factor:g}δ and the uniform measure. The round S³ has "
        "eigenvalues l(l+2) of multiplicity (l+1)²; the degree-l harmonics of R⁴ restricted to the rotations "
        "of the first three axes decompose into the degree-j harmonics of S², j = 0..l, so a stretch along "
        "x₄ can split the cluster into levels of multiplicities 1, 3, ..., 2l+1 at most.",
        markdown_table(clusters.header, clusters.rows()),
        "![](s3_splitting.png)", "![](s3_stereographic.png)",
    ]
