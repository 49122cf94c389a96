"""How the sphere's eigenspaces split under a harmonic deformation, seen through point-cloud Laplacians.

The study "auto-spaces of the Laplace–Beltrami operator" deforms the unit
sphere to ``r = 1 + ε Σ c_lm Y_lm``, samples it, builds the graph Laplacian
of Burago, Ivanov & Kurylev (2014) on the points and follows the eigenvalue
clusters ``l(l+1)`` (``2l + 1``-fold on the sphere) as ``ε`` grows.  This
module computes:

1. **Convergence on the round sphere** — the Burago eigenvalues against
   ``l(l+1)`` as the number of uniform random points ``N`` grows (at the
   default ``ρ``) and as ``ρ`` varies (at the largest ``N``), beside the
   cotan Laplacian of the triangulation of the same points (their convex
   hull, the spherical Delaunay triangulation).
2. **Splitting under deformation** — for each ``ε``: the Burago eigenvalues
   of the deformed points (the same random directions for every ``ε``,
   mapped radially onto the surface, with the local Voronoi measure, so
   the curves show the deformation rather than fresh sampling noise), the
   cotan eigenvalues of a fine triangulation of the same surface as a
   reference, and the first-order prediction ``l(l+1)(1 − 2ε γ_k)`` with
   ``γ_k`` the eigenvalues of the Gaunt matrix
   (:meth:`~spmorph.geometry.DeformedSphere.perturbation_matrix`).
3. **Eigenspaces** — the principal angles between each computed cluster
   and the span of the degree-l harmonics ``Y_lm`` (at the points'
   directions, in the mass inner product), and which ``Y_lm`` each split
   eigenvector resembles (the largest share of its projection).
4. **Pictures** — the sample coloured by its measure and by its graph
   degree (with the triangulation drawn for small N), the degree
   distribution, and eigenfunctions rendered on the surface for the
   smallest and largest ``ε``.

Studies never print: progress goes to the optional ``progress`` callback.
"""

# ruff: noqa: E741 - l is the standard name of a spherical-harmonic degree

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field

import numpy as np

from .._typing import FloatArray, ProgressCallback
from ..errors import OptionError
from ..geometry import DeformedSphere, PointCloud, TriMesh, local_voronoi_areas, shapes, sphere_points
from ..geometry.shapes import star_triangulation
from ..operators import laplacian
from ..operators.pointcloud import default_radius
from ..spectral import eigs, principal_angles
from .results import BarFigure, LineFigure, MeshFigure, Series, StudyResult, Table, markdown_table, mode_label

__all__ = ["EigenspacesConfig", "eigenspaces_study", "cluster_resemblance", "first_order_splitting"]

#: The coefficients of the issue's example, ``"2,1:0.1;3,-2:0.05"``.
DEFAULT_COEFFICIENTS: Mapping[tuple[int, int], float] = {(2, 1): 0.1, (3, -2): 0.05}


@dataclass(frozen=True)
class EigenspacesConfig:
    """What :func:`eigenspaces_study` computes; :meth:`quick_config` runs in seconds."""

    coefficients: Mapping[tuple[int, int], float] = field(default_factory=lambda: dict(DEFAULT_COEFFICIENTS))
    """``{(l, m): c_lm}`` of ``r = 1 + ε Σ c_lm Y_lm``."""
    points: int = 20000
    """Points of the deformation sweep (and the largest N of the convergence sweep)."""
    sizes: tuple[int, ...] = (1250, 2500, 5000, 10000, 20000)
    """N of the convergence sweep on the round sphere."""
    rho_factors: tuple[float, ...] = (0.5, 0.7, 1.0, 1.4, 2.0)
    """ρ as multiples of the default radius, at the largest N."""
    epsilons: tuple[float, ...] = (0.0, 0.25, 0.5, 0.75, 1.0)
    """Deformation amplitudes ε."""
    lmax: int = 3
    """Clusters l = 1 .. lmax are followed ((lmax+1)² eigenpairs)."""
    reference_level: int = 6
    """Icosphere level of the cotan reference triangulation of each deformed surface."""
    graph_points: int = 1500
    """Points of the small sample whose triangulation and degrees are drawn."""
    seed: int = 0
    cell: int = 260
    """Pixel size of each rendered cell."""
    quick: bool = False

    @classmethod
    def quick_config(cls, coefficients: Mapping[tuple[int, int], float] | None = None, seed: int = 0) -> EigenspacesConfig:
        """Small samples (≤ 2,000 points), three ε, l ≤ 2: seconds, for trying it out and for tests."""
        return cls(coefficients=dict(coefficients if coefficients is not None else DEFAULT_COEFFICIENTS),
                   points=2000, sizes=(500, 1000, 2000), rho_factors=(0.7, 1.0, 1.4), epsilons=(0.0, 0.5, 1.0),
                   lmax=2, reference_level=4, graph_points=400, seed=seed, cell=160, quick=True)


def _harmonics(l: int, directions: FloatArray) -> FloatArray:
    """``(n, 2l+1)``: ``Y_l,−l .. Y_l,l`` at unit directions."""
    return np.stack([shapes.real_spherical_harmonic(l, m, directions) for m in range(-l, l + 1)], axis=1)


def cluster_resemblance(vectors: FloatArray, harmonics: FloatArray, mass: object) -> FloatArray:
    """Shares ``|⟨φ_k, Y_m⟩|²`` of each eigenvector in an M-orthonormal basis of the harmonics, ``(k, 2l+1)``.

    The harmonics (columns, ``m = −l..l``) are M-orthonormalized by a
    symmetric (Löwdin) orthogonalization, which keeps each new basis vector
    closest to its ``Y_lm``; a row sums to ``cos²`` of the angle between the
    eigenvector and the span.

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


def _rel(values: FloatArray, exact: FloatArray) -> FloatArray:
    return values / exact - 1.0


def eigenspaces_study(config: EigenspacesConfig | None = None, *, progress: ProgressCallback | None = None) -> StudyResult:
    """Run the eigenspaces study (see the module docstring).

    Parameters
    ----------
    config : EigenspacesConfig, optional
        Default :class:`EigenspacesConfig` (20,000 points; a few minutes on
        two cores); ``EigenspacesConfig.quick_config()`` runs in seconds.
    progress : callable, optional
        ``progress(done, total, message)``.

    Returns
    -------
    StudyResult
        Tables ``convergence_n``, ``convergence_rho``, ``splitting``,
        ``first_order``, ``angles``, ``resemblance``, ``degrees``; figures
        (``sampling``, ``graph``, ``degree_histogram``, ``convergence_n``,
        ``convergence_rho``, ``splitting``, ``angles``, ``eigenfunctions``);
        a Markdown report.

    References
    ----------
    D. Burago, S. Ivanov and Y. Kurylev, "A graph discretization of the
    Laplace–Beltrami operator", Journal of Spectral Theory 4 (2014) 675–714.
    J. Arvo, "Stratified sampling of 2-manifolds", SIGGRAPH 2001 course notes.

    Examples
    --------
    >>> cfg = EigenspacesConfig(points=300, sizes=(300,), rho_factors=(1.0,), epsilons=(0.0, 1.0), lmax=1,
    ...                         reference_level=2, graph_points=200, quick=True)
    >>> result = eigenspaces_study(cfg)
    >>> sorted(t.name for t in result.tables)[:3]
    ['angles', 'convergence_n', 'convergence_rho']
    """
    cfg = config if config is not None else EigenspacesConfig()
    if cfg.lmax < 1:
        raise OptionError(f"lmax must be >= 1; got {cfg.lmax}")
    if cfg.points < 100 or any(n < 100 for n in cfg.sizes):
        raise OptionError("the study needs at least 100 points per sample")
    DeformedSphere(cfg.coefficients, epsilon=max(cfg.epsilons, key=abs))  # star-shaped at the largest ε?
    k = (cfg.lmax + 1) ** 2
    exact = shapes.sphere_spectrum(k)[1:]
    degree_of = np.repeat(np.arange(1, cfg.lmax + 1), [2 * l + 1 for l in range(1, cfg.lmax + 1)])
    total = len(cfg.sizes) + len(cfg.rho_factors) + len(cfg.epsilons) + 2
    step = 0

    def tick(message: str) -> None:
        nonlocal step
        step += 1
        if progress is not None:
            progress(step, total, message)

    rng = np.random.default_rng(cfg.seed)
    # -- 1. convergence on the round sphere -----------------------------------------------------
    conv_rows: list[tuple[object, ...]] = []
    worst: dict[str, list[float]] = {"burago": [], "cotan (hull)": []}
    samples: dict[int, FloatArray] = {}
    for N in cfg.sizes:
        X = sphere_points(N, rng=rng)
        samples[N] = X
        op = laplacian(PointCloud(X), "burago")
        lam_b = eigs(op, k).eigenvalues[1:]
        lam_c = eigs(laplacian(star_triangulation(X), "cotan"), k).eigenvalues[1:]
        for name, lam in (("burago", lam_b), ("cotan (hull)", lam_c)):
            err = _rel(lam, exact)
            worst[name].append(float(np.abs(err).max()))
            for l in range(1, cfg.lmax + 1):
                e = err[degree_of == l]
                conv_rows.append((N, name, float(op.parameters["rho"]), l, float(lam[degree_of == l].mean()),
                                  float(l * (l + 1)), float(np.abs(e).max()), float(e.mean())))
        tick(f"round sphere, N = {N}")
    conv_n = Table.from_rows("convergence_n", ("n_points", "operator", "rho", "l", "mean_eigenvalue", "exact",
                                               "worst_rel_error", "mean_rel_error"), conv_rows,
                             "one row per sample size, operator and degree l: Burago (default rho, local Voronoi "
                             "measure) and cotan on the hull of the same uniform random points")
    Nmax = max(cfg.sizes)
    X = samples[Nmax]
    mu = local_voronoi_areas(X)
    rho0 = default_radius(X, 2, area=float(mu.sum()))
    rho_rows: list[tuple[object, ...]] = []
    rho_worst: list[float] = []
    for f in cfg.rho_factors:
        op = laplacian(PointCloud(X), "burago", rho=f * rho0, measure=mu)
        err = _rel(eigs(op, k).eigenvalues[1:], exact)
        rho_worst.append(float(np.abs(err).max()))
        rho_rows.append((Nmax, f, f * rho0, int(op.parameters["pairs"]) * 2 / Nmax, float(np.abs(err).max()),
                         float(err.mean())))
        tick(f"round sphere, rho = {f:g} × default")
    conv_rho = Table.from_rows("convergence_rho", ("n_points", "rho_factor", "rho", "mean_degree", "worst_rel_error",
                                                   "mean_rel_error"), rho_rows,
                               f"one row per rho (multiples of the default {rho0:.4g}) at N = {Nmax}")

    # -- 2./3. splitting under deformation ------------------------------------------------------
    U = sphere_points(cfg.points, rng=np.random.default_rng(cfg.seed + 1))  # the same directions for every ε
    Ys = {l: _harmonics(l, U) for l in range(1, cfg.lmax + 1)}
    split_rows: list[tuple[object, ...]] = []
    fo_rows: list[tuple[object, ...]] = []
    angle_rows: list[tuple[object, ...]] = []
    res_rows: list[tuple[object, ...]] = []
    eigen_meshes: list[TriMesh] = []
    eigen_fields: list[tuple[FloatArray, ...]] = []
    eigen_rows: list[str] = []
    eigen_titles: list[tuple[str, ...]] = []
    show = [1, 2, 3] + ([4, 5, 6, 7, 8] if cfg.lmax >= 2 else [])
    show = [i for i in show if i < k][: (4 if cfg.quick else 8)]
    for eps in cfg.epsilons:
        surface = DeformedSphere(cfg.coefficients, epsilon=eps)
        P = surface.point(U)
        op = laplacian(PointCloud(P), "burago")
        spec = eigs(op, k)
        lam_b = spec.eigenvalues[1:]
        Phi = spec.eigenvectors[:, 1:]
        lam_r = eigs(laplacian(surface.triangulate(cfg.reference_level), "cotan"), k).eigenvalues[1:]
        for idx in range(k - 1):
            l = int(degree_of[idx])
            split_rows.append((eps, "burago", l, idx + 1, float(lam_b[idx])))
            split_rows.append((eps, f"cotan (icosphere {cfg.reference_level})", l, idx + 1, float(lam_r[idx])))
        for l in range(1, cfg.lmax + 1):
            sel = np.flatnonzero(degree_of == l)
            pred, pred_share = first_order_splitting(surface, l)
            for j, i in enumerate(sel):
                split_rows.append((eps, "first order", l, int(i) + 1, float(pred[j])))
                fo_rows.append((eps, l, j, float(pred[j]), float(lam_r[i]), float(lam_b[i]),
                                int(np.argmax(pred_share[j])) - l))
            ang = np.degrees(principal_angles(Phi[:, sel], Ys[l], mass=op.mass))
            angle_rows.append((eps, l, float(ang.max()), float(ang.mean())))
            share = cluster_resemblance(Phi[:, sel], Ys[l], op.mass)
            for j, i in enumerate(sel):
                best = int(np.argmax(share[j]))
                res_rows.append((eps, l, int(i) + 1, float(lam_b[i]), best - l, float(share[j, best]),
                                 float(share[j].sum()), " ".join(f"{s:.2f}" for s in share[j])))
        if eps in (min(cfg.epsilons), max(cfg.epsilons)):
            eigen_meshes.append(star_triangulation(P))
            eigen_fields.append(tuple(spec.eigenvectors[:, i] for i in show))
            eigen_rows.append(f"ε = {eps:g}")
            eigen_titles.append(tuple(mode_label(i, float(spec.eigenvalues[i]), digits=3) for i in show))
        tick(f"deformation ε = {eps:g}")

    splitting = Table.from_rows("splitting", ("epsilon", "operator", "l", "index", "eigenvalue"), split_rows,
                                "one row per ε, operator and eigenvalue index (1 = first non-zero)")
    first_order = Table.from_rows("first_order", ("epsilon", "l", "level", "first_order", "cotan_reference",
                                                  "burago", "dominant_m"), fo_rows,
                                  "first-order prediction l(l+1)(1 − 2εγ) beside the computed eigenvalues; "
                                  "dominant_m: the Y_lm with the largest share of the predicted eigenvector")
    angles = Table.from_rows("angles", ("epsilon", "l", "max_angle_deg", "mean_angle_deg"), angle_rows,
                             "principal angles between each Burago cluster and span{Y_lm : m = −l..l} (M inner product)")
    resemblance = Table.from_rows("resemblance", ("epsilon", "l", "index", "eigenvalue", "best_m", "best_share",
                                                  "in_span", "shares_m_from_-l"), res_rows,
                                  "which Y_lm each split Burago eigenvector resembles: squared projections on the "
                                  "M-orthonormalized Y_l,-l..Y_l,l")

    # -- 4. the sample and its graph -----------------------------------------------------------------
    small = sphere_points(cfg.graph_points, rng=np.random.default_rng(cfg.seed + 2))
    surface_max = DeformedSphere(cfg.coefficients, epsilon=max(cfg.epsilons, key=abs))
    small = surface_max.point(small)
    small_mesh = star_triangulation(small)
    op_small = laplacian(PointCloud(small), "burago")
    L_small = op_small.stiffness
    degree = np.diff(L_small.indptr) - 1.0
    mu_small = op_small.mass.diagonal()
    X_big = surface_max.point(U)
    big_mesh = star_triangulation(X_big)
    op_big = laplacian(PointCloud(X_big), "burago")
    deg_big = np.diff(op_big.stiffness.indptr) - 1
    counts = np.bincount(deg_big)
    nonzero = np.flatnonzero(counts)
    lo, hi = int(nonzero[0]), int(nonzero[-1])
    bins = np.linspace(lo, hi + 1, min(16, hi - lo + 1) + 1)
    hist, _ = np.histogram(deg_big, bins=bins)
    degrees = Table.from_rows("degrees", ("degree_from", "degree_to", "points"),
                              [(float(a), float(b), int(c)) for a, b, c in zip(bins[:-1], bins[1:], hist, strict=True)],
                              f"degree distribution of the Burago graph of {cfg.points} points at ε = {surface_max.epsilon:g}")
    tick("sample and graph")

    error_label = "max over l of |λ / l(l+1) − 1| (dimensionless)"
    figures = [
        MeshFigure("sampling", f"Samples of the deformed sphere (ε = {surface_max.epsilon:g}): measure and degree",
                   (small_mesh, big_mesh),
                   ((mu_small / mu_small.mean(), degree.astype(float)),
                    (op_big.mass.diagonal() / op_big.mass.diagonal().mean(), deg_big.astype(float))),
                   row_titles=(f"{cfg.graph_points} points", f"{cfg.points} points"),
                   col_titles=("measure μ (local Voronoi)", "Burago graph degree"), cell_size=(cfg.cell, cfg.cell),
                   render_options={"colormap": "viridis"}, colorbar="columns",
                   colorbar_label=("μᵢ / mean μ (dimensionless)", "neighbours within ρ"),
                   caption="The sample points drawn through the triangulation that the convex hull of their "
                           "directions induces (one row per sample size). Left: each point's measure μᵢ relative to "
                           "the mean (1 = an even share of the area); right: how many points lie within the graph "
                           "radius ρ. Even colours mean an even sample.",
                   tables=("degrees",)),
        MeshFigure("graph", f"{cfg.graph_points} points: triangulation edges and graph degree", (small_mesh,),
                   ((degree.astype(float),),), cell_size=(2 * cfg.cell, 2 * cfg.cell),
                   render_options={"colormap": "viridis", "wireframe": True},
                   colorbar_label="graph degree (neighbours within ρ)",
                   caption="Edges of the hull-induced triangulation (the Delaunay neighbours) over the Burago graph "
                           f"degree; the ε-graph joins each point to its {float(degree.mean()):.0f} neighbours within "
                           "ρ on average, far more than its Delaunay neighbours.",
                   tables=("degrees",)),
        BarFigure("degree_histogram", f"Burago graph degrees ({cfg.points} points)",
                  tuple(f"{int(a)}–{int(b) - 1}" for a, b in zip(bins[:-1], bins[1:], strict=True)),
                  {"points": [float(c) for c in hist]}, ylabel="points", xlabel="degree (neighbours within ρ)",
                  caption="How many sample points have each number of neighbours within the graph radius ρ, at the "
                          "largest deformation: a narrow peak means the graph treats the points alike.",
                  tables=("degrees",)),
        LineFigure("convergence_n", f"Round sphere: worst relative eigenvalue error for l ≤ {cfg.lmax}",
                   "points N", error_label,
                   tuple(Series(name, np.asarray(cfg.sizes, float), np.asarray(v)) for name, v in worst.items()),
                   logx=True, logy=True,
                   caption="The largest relative error of the first clusters' eigenvalues against l(l+1) on the "
                           "round unit sphere, against the number of sample points (more points to the right), "
                           "for the Burago graph Laplacian and the cotan Laplacian of the same points.",
                   tables=("convergence_n",)),
        LineFigure("convergence_rho", f"Round sphere, N = {Nmax}: error against the graph radius ρ",
                   "graph radius ρ (unit sphere)", error_label,
                   (Series("burago", np.asarray(cfg.rho_factors) * rho0, np.asarray(rho_worst)),), logx=True,
                   logy=True,
                   caption="The same worst relative eigenvalue error for the Burago graph Laplacian on one sample "
                           "as the radius ρ of its neighbourhoods changes: too small a ρ is noisy, too large a ρ "
                           "smooths the spectrum away.",
                   tables=("convergence_rho",)),
    ]
    eps_axis = np.asarray(cfg.epsilons, float)
    methods = (("burago", "Burago graph Laplacian", "o"),
               (f"cotan (icosphere {cfg.reference_level})", f"cotan reference (icosphere {cfg.reference_level})", ""),
               ("first order", "first-order perturbation theory", ""))
    series = [Series(label, eps_axis, splitting.where(operator=operator, index=idx + 1).column("eigenvalue"),
                     marker=marker)
              for operator, label, marker in methods for idx in range(k - 1)]
    figures.append(LineFigure(
        "splitting", "Eigenvalue clusters split as the deformation ε grows", "deformation amplitude ε (dimensionless)",
        "eigenvalue λ (unit sphere: l(l+1) at ε = 0)", tuple(series),
        caption="Each curve follows one eigenvalue (index 1 = first non-zero) as ε grows; the 2l + 1 eigenvalues "
                "of the cluster l(l+1) fan out. One colour per method: the Burago graph Laplacian of the sample "
                "(markers), the cotan Laplacian of a fine icosphere mesh of the same surface, and first-order "
                "perturbation theory.",
        tables=("splitting", "first_order")))
    figures.append(LineFigure(
        "angles", "Largest principal angle between each cluster and span{Y_lm}",
        "deformation amplitude ε (dimensionless)", "largest principal angle (degrees)",
        tuple(Series(f"l = {l}", eps_axis, angles.where(l=l).column("max_angle_deg")) for l in range(1, cfg.lmax + 1)),
        caption="How far the eigenvectors of each Burago cluster turn away from the span of the degree-l spherical "
                "harmonics as ε grows (0° = inside the span; M inner product).",
        tables=("angles",)))
    figures.append(MeshFigure(
        "eigenfunctions", "Burago eigenfunctions on the round and the most deformed surface", tuple(eigen_meshes),
        tuple(eigen_fields), row_titles=tuple(eigen_rows), cell_titles=tuple(eigen_titles),
        cell_size=(cfg.cell, cfg.cell), normalize=True, colorbar_label="φ / max|φ| in each panel",
        caption="Eigenfunctions of the Burago graph Laplacian drawn on the sample's triangulation, one row per ε "
                "(each panel scaled to its own largest |φ|, red positive, blue negative). Within a degenerate "
                "cluster the solver's basis is arbitrary, so compare spans (the angles figure) rather than single "
                "panels.",
        tables=("resemblance",)))
    tick("figures")

    # -- report ------------------------------------------------------------------------------------
    coeff_text = "; ".join(f"({l},{m}): {c:g}" for (l, m), c in cfg.coefficients.items())
    i_max = len(cfg.epsilons) - 1
    fo_last = [r for r in fo_rows if r[0] == cfg.epsilons[i_max]]
    report = "\n\n".join([
        "# Eigenspaces of deformed spheres (Burago graph Laplacian)",
        f"Surface r = 1 + ε Σ c_lm Y_lm with c = {{{coeff_text}}}; ε ∈ {list(cfg.epsilons)}; "
        f"{cfg.points} points; clusters l = 1..{cfg.lmax}; seed {cfg.seed}."
        + (" **Quick configuration** (small samples: expect errors of several per cent)." if cfg.quick else ""),
        "## Convergence on the round sphere",
        "Burago with its defaults (local Voronoi measure, ρ ≈ 0.1·(20000/N)^(1/3) on the unit sphere) beside the cotan Laplacian "
        "of the convex hull of the same points:",
        markdown_table(("N", "burago worst", "cotan (hull) worst"),
                       [(n, a, b) for n, a, b in zip(cfg.sizes, worst["burago"], worst["cotan (hull)"], strict=True)]),
        "![](convergence_n.png)",
        f"Against ρ at N = {Nmax} (default ρ = {rho0:.4g}); small ρ: too few neighbours (noise), "
        "large ρ: the O(ρ²) bias:",
        markdown_table(("ρ", "mean degree", "worst"), [(r[2], r[3], r[4]) for r in rho_rows]),
        "![](convergence_rho.png)",
        "## Splitting",
        "First order: a normal displacement εf of the unit sphere changes the metric conformally, g ↦ (1 + 2εf) g, "
        "and Δ_{e^{2φ}g} = e^{−2φ}Δ_g in two dimensions, so the cluster l(l+1) splits into l(l+1)(1 − 2εγ_k), "
        "γ_k the eigenvalues of G_mm' = Σ c_LM ∫ Y_LM Y_lm Y_lm' dΩ. For f = Y_L0 the matrix is diagonal with equal "
        "entries for ±m (l + 1 levels by |m|); for odd L it vanishes (no first-order splitting).",
        "![](splitting.png)",
        f"At ε = {cfg.epsilons[i_max]:g}:",
        markdown_table(("l", "level", "first order", "cotan reference", "burago", "dominant m"),
                       [r[1:] for r in fo_last]),
        "## Eigenspaces",
        "Largest principal angle (degrees) between each Burago cluster and span{Y_lm}:",
        markdown_table(("ε", "l", "max angle", "mean angle"), angle_rows),
        "Which Y_lm each split eigenvector resembles (largest share of its projection; `resemblance.csv` has all):",
        markdown_table(("ε", "l", "index", "λ", "best m", "share", "in span"),
                       [r[:7] for r in res_rows if r[0] == cfg.epsilons[i_max]]),
        "![](angles.png)",
        "## Sample, graph and eigenfunctions",
        "![](sampling.png)", "![](graph.png)", "![](degree_histogram.png)", "![](eigenfunctions.png)",
        "Tables: " + ", ".join(f"`{t}.csv`" for t in ("convergence_n", "convergence_rho", "splitting", "first_order",
                                                        "angles", "resemblance", "degrees")) + ".",
    ])
    params = {"coefficients": {f"{l},{m}": c for (l, m), c in cfg.coefficients.items()}, "points": cfg.points,
              "sizes": list(cfg.sizes), "rho_factors": list(cfg.rho_factors), "epsilons": list(cfg.epsilons),
              "lmax": cfg.lmax, "reference_level": cfg.reference_level, "seed": cfg.seed, "quick": cfg.quick,
              "default_rho_at_largest_n": rho0}
    return StudyResult("eigenspaces", (conv_n, conv_rho, splitting, first_order, angles, resemblance, degrees),
                       tuple(figures), report, params)
