"""How the spectra of mesh Laplacians change under decimation and edge flips (Dyer, Zhang & Möller 2007).

:func:`robustness_study` builds, for each input mesh, three families of
meshes of the same surface: decimations by quadric error and by random
vertex removal (each resolution decimated directly from the input), and
successive random edge flips on the input's vertex set (the paper's flip
test by default: nearly coplanar faces, and a new edge that subtends no
large angle).  Beside them it builds a family of independent unit spheres
at several resolutions (icospheres, Fibonacci and random samplings) against
one fine reference sphere, as the paper's figure 2 compares independent
sphere meshes.  For each mesh and operator it computes the first ``k``
non-zero eigenvalues, normalized by ``1ᵀ M 1`` (the area; the vertex count
for Kirchhoff and sym-cot), and their relative errors against the
reference; it times the solves beside triangle-quality statistics; and it
goes past the paper by comparing eigenfunctions (transferred from the
reference mesh), eigenspaces (principal angles), order swaps and sign flips
(matching), and the spectral coefficients of the vertex coordinates.  An
ellipsoid family shows an eigenfunction order swap (the paper's figure 1).

Every claim of the paper that the run can test is restated in the claims
ledger with a literal threshold ("an order of magnitude" is a median ratio
of at least 10, "consistently" at least 90 % of the cases) and judged per
mesh and per decimation method, the groups that contradict it named.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable, Mapping, Sequence
from dataclasses import asdict, dataclass
from typing import cast

import numpy as np

from .._typing import FloatArray, ProgressCallback
from ..errors import ConvergenceError, MeshError, OptionError, check_choice, check_integer, check_number
from ..geometry import TriMesh, decimate, random_edge_flips, shapes
from ..geometry.edits import FLIP_CRITERIA
from ..operators import METHODS, LaplaceOperator, laplacian
from ..spectral import compare_eigenspaces, eigs, match_eigenvectors, transfer_matrix
from .claims import (
    CONSISTENTLY,
    LITTLE_IMPACT,
    ORDER_OF_MAGNITUDE,
    SIMILAR_FACTOR,
    Claim,
    judge_all,
    judge_fraction,
    judge_groups,
    not_testable,
    within_factor,
    within_relative,
)
from .results import (
    BarFigure,
    ContourFigure,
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

__all__ = [
    "OPERATORS",
    "FAMILIES",
    "SPHERE_KINDS",
    "DEFAULT_OPERATORS",
    "PAPER_OPERATORS",
    "RobustnessConfig",
    "operator_spec",
    "robustness_study",
    "contour_levels",
    "sphere_mesh",
    "error_ridges",
]

#: The named operators of Dyer et al. (plus mixed-cot): name -> (method, options) of
#: :func:`spmorph.laplacian`.
OPERATORS: Mapping[str, tuple[str, Mapping[str, object]]] = {
    "kirchhoff": ("kirchhoff", {}),
    "tutte": ("tutte", {}),
    "sym-cot": ("cotan", {"mass": "identity"}),
    "bary-cot": ("cotan", {"mass": "barycentric"}),
    "fem": ("cotan", {"mass": "fem"}),
    "mixed-cot": ("cotan", {"mass": "mixed"}),
}
DEFAULT_OPERATORS: tuple[str, ...] = tuple(OPERATORS)
#: The five operators Dyer et al. compared (mixed-cot is ours).
PAPER_OPERATORS: tuple[str, ...] = ("kirchhoff", "tutte", "sym-cot", "bary-cot", "fem")
#: The topological (connectivity-only) operators of the paper; the others use the embedding.
TOPOLOGICAL: tuple[str, ...] = ("kirchhoff", "tutte")
#: Mesh families of each input: decimation by quadric error, random vertex removal, and successive edge flips.
FAMILIES: tuple[str, ...] = ("quadric", "random", "flips")
#: Kinds of independent sphere meshes (:func:`sphere_mesh`).
SPHERE_KINDS: tuple[str, ...] = ("icosphere", "fibonacci", "random")
#: The sphere family's name in the tables (its reference mesh is its "input").
SPHERE_DATASET = "sphere"
SEED = "Dyer, Zhang & Möller 2007"
#: "generally" in the paper: in at least this share of the cases (weaker than "consistently").
GENERALLY = 0.75
#: A ridge (valley) of an error curve: an index whose error is above (below) both neighbours' by this factor.
RIDGE_FACTOR = SIMILAR_FACTOR
#: A jump between eigenspaces: a relative gap of the reference spectrum above this multiple of its median gap.
JUMP_FACTOR = 2.0
#: "low indices" of the paper's figure 4: the first ten.
LOW_INDICES = 10
#: One BLAS thread per solve: the study runs hundreds of small solves, whose vector work is memory-bound, and
#: BLAS threads spinning beside other processes made each 5-10x slower on the shared two-core machine.
_BLAS_THREADS = 1


def _sphere_family_default() -> tuple[tuple[str, int], ...]:
    return (("icosphere", 642), ("icosphere", 2562), ("icosphere", 10242),
            ("fibonacci", 1000), ("fibonacci", 4000), ("fibonacci", 16000),
            ("random", 1000), ("random", 4000), ("random", 16000))


@dataclass(frozen=True)
class RobustnessConfig:
    """What :func:`robustness_study` computes; :meth:`quick_config` runs in seconds."""

    operators: tuple[str, ...] = DEFAULT_OPERATORS
    """Names of :data:`OPERATORS`, or any registered method (with its default options)."""
    families: tuple[str, ...] = FAMILIES
    """Which of :data:`FAMILIES` each input mesh gets."""
    fractions: tuple[float, ...] = (0.8, 0.6, 0.45, 0.3, 0.2)
    """Decimation targets as fractions of the input's vertex count, each decimated from the input."""
    flip_fractions: tuple[float, ...] = (0.01, 0.03, 0.1, 0.2)
    """Edge-flip snapshots as fractions of the input's edge count, of one sequence of flips."""
    k: int = 50
    """Non-zero eigenvalues compared (``k + 1`` eigenpairs are computed)."""
    normal_threshold: float = 0.95
    """Flip an edge only if its faces' unit normals (and the new faces') have a dot product above this."""
    flip_criterion: str = "subtended"
    """The angle test of a flip (:data:`~spmorph.geometry.edits.FLIP_CRITERIA`): the paper's ``"subtended"``
    (the new edge subtends at most ``max_subtended_angle``) or ``"min-angle"`` (every new angle at least
    ``min_angle``)."""
    min_angle: float = 2.0
    max_subtended_angle: float = 150.0
    spheres: tuple[tuple[str, int], ...] = _sphere_family_default()
    """``(kind, vertices)`` of the independent unit spheres (:func:`sphere_mesh`); empty: no sphere family."""
    sphere_reference: tuple[str, int] = ("icosphere", 40962)
    """The fine sphere the family is measured against."""
    ellipsoid_axes: tuple[float, ...] = (1.59, 1.6, 1.61, 1.62, 1.63, 1.64, 1.65)
    """Major semi-axes of the ellipsoid family (others 0.5 and 0.7); empty: none."""
    ellipsoid_level: int = 4
    ellipsoid_operator: str = "bary-cot"
    render: bool = True
    """Include the rendered ellipsoid eigenfunctions (a :class:`MeshFigure`)."""
    seed: int = 0
    quick: bool = False

    @classmethod
    def quick_config(cls, seed: int = 0) -> RobustnessConfig:
        """Two decimation levels, two flip counts, k = 20, spheres of 162-1,000 vertices: seconds.

        Parameters
        ----------
        seed : int, optional
            Seed of the flips and the random spheres.

        Returns
        -------
        RobustnessConfig
            The quick configuration (``quick=True``).
        """
        return cls(fractions=(0.7, 0.4), flip_fractions=(0.02, 0.05), k=20,
                   spheres=(("icosphere", 162), ("icosphere", 642), ("fibonacci", 400), ("fibonacci", 1000),
                            ("random", 400), ("random", 1000)),
                   sphere_reference=("icosphere", 2562), ellipsoid_axes=(1.59, 1.62, 1.65), ellipsoid_level=3,
                   seed=seed, quick=True)


def operator_spec(name: str) -> tuple[str, dict[str, object]]:
    """``(method, options)`` for an operator name: one of :data:`OPERATORS` or any registered method.

    A registered method is used with its default options, so operators of
    other families (``spmorph operators``) enter the study by name.

    Parameters
    ----------
    name : str
        A name of :data:`OPERATORS` or a method of :func:`spmorph.laplacian`.

    Returns
    -------
    method : str
        The method to pass to :func:`spmorph.laplacian`.
    options : dict
        Its options.

    Raises
    ------
    OptionError
        An unknown name.
    """
    if name in OPERATORS:
        method, options = OPERATORS[name]
        return method, dict(options)
    check_choice("operator", name, tuple(OPERATORS) + tuple(m for m in METHODS if m not in OPERATORS))
    return name, {}


def contour_levels() -> tuple[float, ...]:
    """The paper's error contour levels: 0 to 0.1 every 0.01, on a linear colour scale.

    Returns
    -------
    tuple of float
        ``(0.0, 0.01, ..., 0.1)``.
    """
    return tuple(round(0.01 * i, 2) for i in range(11))


def sphere_mesh(kind: str, n: int, *, seed: int = 0) -> TriMesh:
    """A unit sphere of about ``n`` vertices: an icosphere (the level nearest ``n``), Fibonacci or random.

    The Fibonacci and random spheres are the convex hulls of exactly ``n``
    points (a spiral; independent uniform points seeded by ``seed`` and
    ``n``); the icosphere is the subdivision level whose ``10·4^L + 2``
    vertices lie nearest ``n`` on a log scale.

    Parameters
    ----------
    kind : {"icosphere", "fibonacci", "random"}
        One of :data:`SPHERE_KINDS`.
    n : int
        The vertex count aimed at, >= 12.
    seed : int, optional
        Seed of the random sphere (with ``n``).

    Returns
    -------
    TriMesh
        The sphere.

    Raises
    ------
    OptionError
        An unknown ``kind`` or an ``n`` below 12.

    Examples
    --------
    >>> [sphere_mesh(k, 2500).n_vertices for k in SPHERE_KINDS]
    [2562, 2500, 2500]
    """
    check_choice("sphere kind", kind, SPHERE_KINDS)
    n = check_integer("the sphere's vertex count n", n, minimum=12)
    if kind == "icosphere":
        return shapes.icosphere(max(0, min(8, round(math.log(max(n - 2, 10) / 10) / math.log(4)))))
    if kind == "fibonacci":
        return shapes.fibonacci_sphere(int(n))
    # one stream per (seed, size), so each sphere of the family is drawn independently
    return shapes.random_sphere(int(n), rng=np.random.default_rng((int(seed), int(n))))


def error_ridges(errors: FloatArray, factor: float = RIDGE_FACTOR) -> tuple[np.ndarray, np.ndarray]:
    """Ridge and valley indices (0-based) of an error curve: above / below both neighbours by ``factor``.

    The paper sees "ridges and valleys" in its error plots: eigenvalues far
    less or far more stable than their neighbours.  An interior index ``i``
    is a ridge when ``e_i >= factor · max(e_(i−1), e_(i+1))`` and a valley
    when ``factor · e_i <= min(e_(i−1), e_(i+1))``.

    Parameters
    ----------
    errors : (k,) ndarray
        The error of each eigenvalue, in index order.
    factor : float, optional
        How far a ridge (valley) stands above (below) both neighbours.

    Returns
    -------
    ridges, valleys : (r,) ndarray of int64
        Their indices, ascending.

    Examples
    --------
    >>> ridges, valleys = error_ridges(np.array([1.0, 3.0, 1.0, 0.2, 1.0]))
    >>> ridges.tolist(), valleys.tolist()
    ([1], [3])
    """
    e = np.asarray(errors, dtype=np.float64)
    if e.size < 3:
        return np.zeros(0, dtype=np.int64), np.zeros(0, dtype=np.int64)
    mid, left, right = e[1:-1], e[:-2], e[2:]
    ridges = np.flatnonzero(mid >= factor * np.maximum(left, right)) + 1
    valleys = np.flatnonzero(factor * mid <= np.minimum(left, right)) + 1
    return ridges.astype(np.int64), valleys.astype(np.int64)


def _jumps(reference: FloatArray) -> np.ndarray:
    """``(k,)`` bool: index i (0-based, of eigenvalues 1..k) is next to a jump between eigenspaces."""
    lam = np.asarray(reference, dtype=np.float64)
    gaps = lam[1:] / lam[:-1] - 1.0  # gap i: between eigenvalue i and i + 1
    median = float(np.median(gaps)) if gaps.size else 0.0
    big = gaps > max(JUMP_FACTOR * median, 1e-3)
    beside = np.zeros(lam.size, dtype=bool)
    beside[:-1] |= big
    beside[1:] |= big
    return beside


def _rank_correlation(a: Sequence[float] | np.ndarray, b: Sequence[float] | np.ndarray) -> float:
    """Spearman's rank correlation (NaN when either side is constant)."""
    from scipy.stats import rankdata

    ra, rb = rankdata(np.asarray(a, dtype=float)), rankdata(np.asarray(b, dtype=float))
    if ra.size < 2 or np.ptp(ra) == 0 or np.ptp(rb) == 0:
        return float("nan")
    return float(np.corrcoef(ra, rb)[0, 1])


# -- the meshes ------------------------------------------------------------------------------------


@dataclass
class _Variant:
    dataset: str
    family: str
    parameter: float  # kept fraction (decimation), number of flips, or vertex count (sphere family)
    mesh: TriMesh
    transfer: object | None  # sparse (n_variant, n_reference), or None for the identity


def _decimations(name: str, mesh: TriMesh, family: str, cfg: RobustnessConfig, gen: np.random.Generator,
                 notes: list[str]) -> list[_Variant]:
    out = []
    for frac in sorted((float(f) for f in cfg.fractions), reverse=True):
        target = max(4, int(round(frac * mesh.n_vertices)))
        if target <= cfg.k + 2:
            notes.append(f"{name}: {family} decimation to {target} vertices skipped "
                         f"(k = {cfg.k} needs more).")
            continue
        try:
            coarse = decimate(mesh, target, method=family, rng=gen)  # type: ignore[arg-type]
        except (ConvergenceError, ValueError) as exc:
            notes.append(f"{name}: {family} decimation to {target} vertices failed ({exc}).")
            continue
        out.append(_Variant(name, family, frac, coarse, transfer_matrix(mesh, coarse)))
    return out


def _flips(name: str, mesh: TriMesh, cfg: RobustnessConfig, gen: np.random.Generator,
           notes: list[str]) -> list[_Variant]:
    counts = sorted({max(1, int(round(float(f) * mesh.n_edges))) for f in cfg.flip_fractions})
    if not counts:
        return []
    options = {"normal_threshold": cfg.normal_threshold, "min_angle": cfg.min_angle,
               "criterion": cfg.flip_criterion, "max_subtended_angle": cfg.max_subtended_angle}
    try:
        meshes = random_edge_flips(mesh, counts[-1], rng=gen, snapshots=counts,
                                   **options)  # type: ignore[arg-type]
    except ConvergenceError as exc:
        possible = [c for c in counts if c <= exc.converged]
        notes.append(f"{name}: only {exc.converged} edge flips satisfy the constraints; flip counts above "
                     f"that ({[c for c in counts if c > exc.converged]}) were skipped.")
        if not possible:
            return []
        counts = possible
        try:
            meshes = random_edge_flips(mesh, counts[-1], rng=gen, snapshots=counts,
                                       **options)  # type: ignore[arg-type]
        except ConvergenceError:
            notes.append(f"{name}: a second sequence of {counts[-1]} flips failed too; no flip family.")
            return []
    if not isinstance(meshes, tuple):  # snapshots= makes random_edge_flips return one mesh per count
        raise TypeError(f"random_edge_flips returned {type(meshes).__name__}, expected a tuple of snapshots")
    snapshots = cast(tuple[TriMesh, ...], meshes)
    return [_Variant(name, "flips", float(c), m, None) for c, m in zip(counts, snapshots, strict=True)]


def _checked_items(meshes: Sequence[tuple[str, TriMesh]] | Mapping[str, TriMesh], k: int,
                   reserved: Sequence[str]) -> list[tuple[str, TriMesh]]:
    items = list(meshes.items()) if isinstance(meshes, Mapping) else [(str(n), m) for n, m in meshes]
    seen: dict[str, int] = dict.fromkeys(reserved, 1)  # distinct names: they key tables and figure files
    for i, (name, mesh) in enumerate(items):
        seen[name] = seen.get(name, 0) + 1
        if seen[name] > 1:
            items[i] = (f"{name}-{seen[name]}", mesh)
    for name, mesh in items:
        if mesh.n_components != 1:
            raise MeshError(f"mesh {name!r} has {mesh.n_components} connected components; the study compares "
                            "non-zero eigenvalues of one connected surface (split it, or drop unused "
                            "vertices with spmorph.geometry.clean)")
        if mesh.n_vertices <= k + 2:
            raise OptionError(f"mesh {name!r} has {mesh.n_vertices} vertices; k = {k} needs more than "
                              f"{k + 2}")
    return items


def _check_config(cfg: RobustnessConfig) -> list[str]:
    for fam in cfg.families:
        check_choice("family", fam, FAMILIES)
    ops = list(dict.fromkeys(cfg.operators))
    if not ops:
        raise OptionError("robustness_study needs at least one operator")
    for op in ops:
        operator_spec(op)
    check_integer("k", cfg.k, minimum=1)
    for f in cfg.fractions:
        check_number("decimation fraction", f, minimum=0.0, maximum=1.0, strict=True)
    check_choice("flip criterion", cfg.flip_criterion, FLIP_CRITERIA)
    for kind, n in (*cfg.spheres, *((cfg.sphere_reference,) if cfg.spheres else ())):
        check_choice("sphere kind", kind, SPHERE_KINDS)
        if int(n) <= cfg.k + 2:
            raise OptionError(f"sphere ({kind}, {n}): k = {cfg.k} needs more than {cfg.k + 2} vertices")
    return ops


# -- the solves ------------------------------------------------------------------------------------


@dataclass
class _Solve:
    values: FloatArray  # (k + 1,) normalized eigenvalues, the zero one first
    vectors: FloatArray  # (n, k + 1)
    mass: object
    build: float
    eigs: float


def _solve(mesh: TriMesh, name: str, k: int, rng: np.random.Generator) -> _Solve:
    method, options = operator_spec(name)
    start = time.perf_counter()
    op = cast(LaplaceOperator, laplacian(mesh, method, **options))  # eigs refuses an apply-only one
    built = time.perf_counter()
    spec = eigs(op, k + 1, rng=rng, blas_threads=_BLAS_THREADS)
    solved = time.perf_counter()
    return _Solve(spec.eigenvalues * op.total_mass, spec.eigenvectors, op.mass, built - start, solved - built)


def _coefficients(vectors: FloatArray, mass: object, mesh: TriMesh) -> FloatArray:
    X = np.asarray(mesh.vertices) - np.asarray(mesh.vertices).mean(axis=0)
    return vectors.T @ (mass @ X)  # type: ignore[operator]


def _quality(mesh: TriMesh) -> tuple:
    q = mesh.quality
    return (q.min_angle, q.max_angle, q.mean_aspect_ratio, q.max_aspect_ratio, q.n_obtuse,
            q.n_obtuse / max(mesh.n_faces, 1))


def _group_energies(coefficients: FloatArray, groups: list[np.ndarray]) -> FloatArray:
    return np.array([float(np.linalg.norm(coefficients[g])) for g in groups])


def _eigenvector_row(var: _Variant, op: str, ref: _Solve, ref_mesh: TriMesh,
                     sol: _Solve) -> dict[str, object]:
    """The input's eigenfunctions carried onto the variant, against the variant's own."""
    ref_vec = ref.vectors if var.transfer is None else var.transfer @ ref.vectors  # type: ignore[operator]
    cmp = compare_eigenspaces(ref_vec[:, 1:], sol.vectors[:, 1:], ref.values[1:], mass=sol.mass)
    full = [a for a, c in zip(cmp.angles, cmp.complete, strict=True) if c]
    angles = np.degrees(np.concatenate(full)) if full else np.zeros(1)
    maxima = np.degrees(cmp.max_angles[cmp.complete]) if cmp.complete.any() else np.zeros(1)
    match = match_eigenvectors(ref_vec[:, 1:], sol.vectors[:, 1:], mass=sol.mass, eigenvalues=ref.values[1:])
    ref_coeffs = _coefficients(ref.vectors, ref.mass, ref_mesh)[1:]
    coeffs = _coefficients(sol.vectors, sol.mass, var.mesh)[1:]
    groups = [g for g, c in zip(cmp.groups, cmp.complete, strict=True) if c] or cmp.groups
    e_ref, e_var = _group_energies(ref_coeffs, groups), _group_energies(coeffs, groups)
    aligned = coeffs[match.permutation] * match.signs[:, None]  # reference order and signs
    singles = [g for g in groups if g.size == 1]
    if singles:
        idx = np.concatenate(singles)
        coef_err = float(np.linalg.norm(aligned[idx] - ref_coeffs[idx])
                         / max(float(np.linalg.norm(ref_coeffs[idx])), 1e-300))
    else:
        coef_err = float("nan")
    return {"dataset": var.dataset, "family": var.family, "parameter": var.parameter,
            "n_vertices": var.mesh.n_vertices, "operator": op,
            "n_eigenspaces": len(groups), "mean_angle_deg": float(angles.mean()),
            "max_angle_deg": float(maxima.max()), "median_space_max_angle_deg": float(np.median(maxima)),
            "n_swaps": match.n_swaps, "n_sign_flips": match.n_sign_flips,
            "mean_overlap": float(match.overlaps.mean()),
            "energy_error": float(np.linalg.norm(e_var - e_ref) / max(float(np.linalg.norm(e_ref)), 1e-300)),
            "coefficient_error": coef_err}


@dataclass
class _Run:
    """Everything solved: per (dataset, family, parameter, operator) the eigenvalues and their errors."""

    k: int
    ops: list[str]
    inputs: dict[str, TriMesh]
    variants: list[_Variant]
    references: dict[tuple[str, str], _Solve]
    values: dict[tuple[str, str, float, str], FloatArray]  # (k,) normalized eigenvalues 1..k
    errors: dict[tuple[str, str, float, str], FloatArray]  # (k,) |λ̃/λ − 1|
    signed: dict[tuple[str, str, float, str], FloatArray]  # (k,) λ̃/λ − 1
    n_vertices: dict[tuple[str, str, float], int]
    timing_rows: list[tuple]
    vector_rows: list[dict[str, object]]

    def levels(self, dataset: str, family: str) -> list[float]:
        """A family's parameters in the order of its meshes' vertex counts (coarse first) or flip counts."""
        ps = {p for (d, f, p) in self.n_vertices if d == dataset and f == family}
        key = (lambda p: p) if family == "flips" else (lambda p: self.n_vertices[(dataset, family, p)])
        return sorted(ps, key=key)

    def groups(self, *, flips: bool) -> list[tuple[str, str]]:
        """(dataset, family) of the sampling-density families (``flips=False``) or of the flip families."""
        seen = dict.fromkeys((d, f)
                             for (d, f, _p) in self.n_vertices if (f == "flips") == flips and f != "input")
        return list(seen)

    def mean_error(self, dataset: str, family: str, p: float, op: str) -> float:
        return float(np.mean(self.errors[(dataset, family, p, op)]))


def _solve_all(items: list[tuple[str, TriMesh]], variants: list[_Variant], ops: list[str], k: int,
               gen: np.random.Generator, tick: Callable[[str], None]) -> _Run:
    run = _Run(k, ops, dict(items), variants, {}, {}, {}, {}, {}, [], [])
    for name, mesh in items:
        run.n_vertices[(name, "input", 1.0)] = mesh.n_vertices
        for op in ops:
            sol = _solve(mesh, op, k, gen)
            run.references[(name, op)] = sol
            run.values[(name, "input", 1.0, op)] = sol.values[1:]
            run.timing_rows.append((name, "input", 1.0, mesh.n_vertices, mesh.n_faces, op, sol.build,
                                    sol.eigs, sol.build + sol.eigs, *_quality(mesh)))
            tick(f"{name}: {op} on the reference mesh ({mesh.n_vertices} vertices)")
    for var in variants:
        run.n_vertices[(var.dataset, var.family, var.parameter)] = var.mesh.n_vertices
        for op in ops:
            ref = run.references[(var.dataset, op)]
            sol = _solve(var.mesh, op, k, gen)
            key = (var.dataset, var.family, var.parameter, op)
            run.values[key] = sol.values[1:]
            run.signed[key] = sol.values[1:] / ref.values[1:] - 1.0
            run.errors[key] = np.abs(run.signed[key])
            run.timing_rows.append((var.dataset, var.family, var.parameter, var.mesh.n_vertices,
                                    var.mesh.n_faces, op, sol.build, sol.eigs, sol.build + sol.eigs,
                                    *_quality(var.mesh)))
            run.vector_rows.append(_eigenvector_row(var, op, ref, run.inputs[var.dataset], sol))
            tick(f"{var.dataset}: {op} on {var.family} {var.parameter:g} ({var.mesh.n_vertices} vertices)")
    return run


# -- the study -------------------------------------------------------------------------------------


def robustness_study(
    meshes: Sequence[tuple[str, TriMesh]] | Mapping[str, TriMesh],
    config: RobustnessConfig | None = None,
    *,
    progress: ProgressCallback | None = None,
) -> StudyResult:
    """Eigenvalue and eigenfunction robustness of mesh Laplacians under decimation and edge flips.

    Parameters
    ----------
    meshes : sequence of (name, TriMesh) or mapping
        The input meshes, each closed or with boundary, manifold and oriented;
        each is the reference ("finest", "unflipped") of its families.  May
        be empty when the configuration has a sphere family.
    config : RobustnessConfig, optional
        Default :class:`RobustnessConfig`; ``RobustnessConfig.quick_config()``
        runs in seconds.
    progress : callable, optional
        ``progress(done, total, message)`` after each eigensolve.

    Returns
    -------
    StudyResult
        Tables ``eigenvalues`` (one row per mesh, operator and index),
        ``errors`` (summaries per mesh and operator), ``timings`` (seconds
        and triangle quality per mesh and operator), ``timing_table`` (the
        paper's figure 6: seconds per operator on each reference mesh),
        ``ridges`` (error ridges and valleys by index against the
        reference spectrum's jumps), ``eigenvectors`` (principal angles,
        swaps, sign flips, coefficient errors), ``ellipsoid`` and
        ``ellipsoid_matching``; the claims ledger; figures (staircases and
        error contours of every family of every mesh, averages, edge-flip
        errors, ridges, timings, eigenfunction robustness, the ellipsoid
        swap); and a Markdown report.

    Notes
    -----
    The relative error of eigenvalue ``i`` is ``|λ̃_i − λ_i| / λ_i`` with
    both normalized by ``1ᵀ M 1`` of their own mesh, ``i = 1..k`` (the zero
    eigenvalue left out), against the input mesh (the fine reference sphere
    for the sphere family).  Eigenfunctions of the reference are carried to
    another mesh by evaluating them at the closest point on the reference
    surface of each of its vertices (:func:`spmorph.spectral.transfer_matrix`);
    flipped meshes share the input's vertices, so there the transfer is the
    identity.  Eigenspaces are index groups of near-degenerate reference
    eigenvalues (relative gap below 1 %); principal angles are measured in
    the variant's mass inner product; the last group, which may continue
    past ``k``, is left out of the angle summaries.

    References
    ----------
    R. Dyer, H. Zhang and T. Möller, "An investigation of the spectral
    robustness of mesh Laplacians", Computers & Graphics 2007 (technical
    report SFU-CMPT TR 2006-17).

    Examples
    --------
    >>> from spmorph.geometry import shapes
    >>> cfg = RobustnessConfig(operators=("kirchhoff", "bary-cot"), families=("flips",),
    ...                        flip_fractions=(0.05,), k=8, spheres=(), ellipsoid_axes=())
    >>> result = robustness_study([("sphere", shapes.icosphere(2))], cfg)
    >>> sorted(set(result.table("errors").columns["operator"]))
    ['bary-cot', 'kirchhoff']
    """
    cfg = config if config is not None else RobustnessConfig()
    ops = _check_config(cfg)
    k = int(cfg.k)
    items = _checked_items(meshes, k, (SPHERE_DATASET,) if cfg.spheres else ())
    if not items and not cfg.spheres:
        raise OptionError("robustness_study needs at least one mesh, or a sphere family (config.spheres)")
    gen = np.random.default_rng(cfg.seed)
    notes: list[str] = []

    variants: list[_Variant] = []
    for name, mesh in items:
        for fam in cfg.families:
            variants += _flips(name, mesh, cfg, gen, notes) if fam == "flips" else \
                _decimations(name, mesh, fam, cfg, gen, notes)
    if cfg.spheres:
        reference = sphere_mesh(*cfg.sphere_reference, seed=cfg.seed)
        items.append((SPHERE_DATASET, reference))
        for kind, n in sorted(cfg.spheres, key=lambda s: (SPHERE_KINDS.index(s[0]), s[1])):
            m = sphere_mesh(kind, int(n), seed=cfg.seed)
            variants.append(_Variant(SPHERE_DATASET, kind, float(m.n_vertices), m,
                                     transfer_matrix(reference, m)))

    n_ellipsoids = len(cfg.ellipsoid_axes)
    total = len(items) * len(ops) + len(variants) * len(ops) + n_ellipsoids
    tick = StepReporter(total, progress)

    run = _solve_all(items, variants, ops, k, gen, tick)
    ellipsoid = _ellipsoids(cfg, k, gen, tick)
    tables = _tables(run, ellipsoid)
    figures = _figures(run, cfg, ellipsoid)
    claims = _claims(run, ellipsoid)
    report = _report(run, cfg, figures, notes, ellipsoid)
    parameters = {"meshes": {n: {"vertices": m.n_vertices, "faces": m.n_faces} for n, m in items},
                  **{key: (list(v) if isinstance(v, tuple) else v) for key, v in asdict(cfg).items()}}
    parameters["operators"] = ops
    return StudyResult("robustness", tuple(tables), tuple(figures), report, parameters, claims=tuple(claims))


# -- ellipsoids (the paper's figure 1) ---------------------------------------------------------------


@dataclass
class _Ellipsoids:
    axes: list[float]
    rows: list[tuple]
    match_rows: list[tuple]
    swaps: list[tuple[int, int]]
    figures: list[FigureSpec]
    text: str


def _ellipsoids(cfg: RobustnessConfig, k: int, gen: np.random.Generator,
                tick: Callable[[str], None]) -> _Ellipsoids | None:
    if not cfg.ellipsoid_axes:
        return None
    axes = sorted(float(a) for a in cfg.ellipsoid_axes)
    ke = min(20, k)
    op_name = cfg.ellipsoid_operator
    spectra = {}
    rows = []
    for a in axes:
        mesh = shapes.ellipsoid(a, 0.5, 0.7, level=cfg.ellipsoid_level)
        sol = _solve(mesh, op_name, ke, gen)
        spectra[a] = (mesh, sol)
        rows += [(a, op_name, i, float(sol.values[i])) for i in range(1, ke + 1)]
        tick(f"ellipsoid {a:g}, 0.5, 0.7: {op_name}")
    (m0, s0), (m1, s1) = spectra[axes[0]], spectra[axes[-1]]
    # the same icosphere connectivity: the transfer is the identity (vertex i on both)
    match = match_eigenvectors(s0.vectors[:, 1:], s1.vectors[:, 1:], mass=s1.mass, eigenvalues=s0.values[1:])
    match_rows = [(i + 1, int(match.permutation[i]) + 1, float(match.overlaps[i]), bool(match.swapped[i]),
                   float(match.signs[i])) for i in range(ke)]
    swaps = [(i + 1, j + 1) for i, j in match.swaps()]
    first_shown = max(1, min(ke - 7, swaps[0][0] - 3)) if swaps else 1
    series = tuple(Series(f"λ{subscript(i)}", np.array(axes),
                          np.array([spectra[a][1].values[i] for a in axes]))
                   for i in range(first_shown, min(ke, first_shown + 7) + 1))
    figures: list[FigureSpec] = [LineFigure(
        "ellipsoid_eigenvalues", f"Ellipsoid (a, 0.5, 0.7), {op_name}: normalized eigenvalues",
        "major semi-axis a (length)", "λ · area (dimensionless)", series,
        caption=f"Eigenvalues {first_shown} to {min(ke, first_shown + 7)} of the ellipsoid family against "
                "its major semi-axis (the other two fixed), each scaled by the area: curves that cross mark "
                "eigenfunctions that change order as the shape changes.",
        tables=("ellipsoid",))]
    if swaps:
        i, j = swaps[0]
        if cfg.render:
            figures.append(MeshFigure(
                "ellipsoid_swap", f"Eigenfunctions {i} and {j} swap between a = {axes[0]:g} and {axes[-1]:g}",
                (m0, m1), ((s0.vectors[:, i], s0.vectors[:, j]), (s1.vectors[:, i], s1.vectors[:, j])),
                row_titles=(f"a = {axes[0]:g}", f"a = {axes[-1]:g}"),
                cell_titles=tuple((mode_label(i, float(s.values[i]), digits=3),
                                   mode_label(j, float(s.values[j]), digits=3)) for s in (s0, s1)),
                render_options={"colormap": "coolwarm"}, normalize=True,
                colorbar_label="φ / max|φ| in each panel",
                caption=f"Eigenfunctions {i} and {j} of the shortest (top) and the longest (bottom) "
                        "ellipsoid of the family, on the same vertices: the pattern of the left column at "
                        "the top is the pattern of the right column at the bottom, so the two changed order "
                        "(each panel scaled to its own largest |φ|; the labels give the area-normalized "
                        "eigenvalues).",
                tables=("ellipsoid_matching",)))
        text = (f"Matching the first {ke} eigenfunctions of a = {axes[0]:g} to those of a = {axes[-1]:g} "
                f"(same vertices, so no transfer) finds the order swaps {swaps}: eigenfunction {i} of "
                f"the first ellipsoid is eigenfunction {match.permutation[i - 1] + 1} of the second "
                f"(overlap {match.overlaps[i - 1]:.3f}).")
    else:
        text = (f"Matching the first {ke} eigenfunctions of a = {axes[0]:g} to those of a = {axes[-1]:g} "
                "finds no order swap at this resolution.")
    return _Ellipsoids(axes, rows, match_rows, swaps, figures, text)


# -- tables ------------------------------------------------------------------------------------------


def _ridge_rows(run: _Run) -> list[tuple]:
    rows = []
    for d, f in run.groups(flips=False) + run.groups(flips=True):
        for op in run.ops:
            mean = np.mean([run.errors[(d, f, p, op)] for p in run.levels(d, f)], axis=0)
            ridges, valleys = error_ridges(mean)
            beside = _jumps(run.references[(d, op)].values[1:])
            for kind, idx in (("ridge", ridges), ("valley", valleys)):
                rows += [(d, f, op, kind, int(i) + 1, float(mean[i]), bool(beside[i])) for i in idx]
    return rows


def _timing_table(run: _Run) -> Table:
    """The paper's figure 6: seconds per operator (rows) on each reference mesh (columns)."""
    refs = [(r[0], r[3]) for r in run.timing_rows if r[1] == "input"]
    names = list(dict.fromkeys(n for n, _ in refs))
    size = dict(refs)
    cols: dict[str, list[object]] = {"operator": list(run.ops)}
    for name in names:
        cols[f"{name} ({size[name]} vertices)"] = [
            next(r[8] for r in run.timing_rows if r[0] == name and r[1] == "input" and r[5] == op)
            for op in run.ops]
    return Table("timing_table", cols,
                 f"Seconds to assemble each operator and compute {run.k + 1} eigenpairs on "
                                      "each reference mesh, laid out as the paper's figure 6.")


def _tables(run: _Run, ellipsoid: _Ellipsoids | None) -> list[Table]:
    header_v = ("dataset", "family", "parameter", "n_vertices", "operator")
    eig_rows, error_rows = [], []
    for (d, f, p, op), lam in run.values.items():
        ref = run.references[(d, op)].values[1:]
        err = run.errors.get((d, f, p, op), np.zeros(run.k))
        sgn = run.signed.get((d, f, p, op), np.zeros(run.k))
        nv = run.n_vertices[(d, f, p)]
        eig_rows += [(d, f, p, nv, op, i + 1, float(lam[i]), float(ref[i]), float(err[i]), float(sgn[i]))
                     for i in range(run.k)]
        if f != "input":
            low = min(LOW_INDICES, run.k)
            error_rows.append((d, f, p, nv, op, float(err.mean()), float(err.max()), float(err[:low].mean()),
                               float(err[-low:].mean()), float(np.mean(sgn > 0))))
    tables = [
        Table.from_rows("eigenvalues", header_v + ("index", "eigenvalue", "reference", "relative_error",
                                                   "signed_error"), eig_rows,
                        "One normalized eigenvalue (λ·1ᵀM1) of one mesh and operator, with the reference "
                        "mesh's."),
        Table.from_rows("errors",
                        header_v + ("mean_error", "max_error", "mean_error_first10", "mean_error_last10",
                                    "fraction_above"), error_rows,
                        "Relative eigenvalue errors of one mesh and operator against its reference (indices "
                        "1..k)."),
        Table.from_rows("timings", ("dataset", "family", "parameter", "n_vertices", "n_faces", "operator",
                                    "build_seconds", "eigs_seconds", "seconds", "min_angle", "max_angle",
                                    "mean_aspect_ratio", "max_aspect_ratio", "n_obtuse", "obtuse_fraction"),
                        run.timing_rows, f"Seconds to assemble and to compute {run.k + 1} eigenpairs, "
                                         "with the mesh's triangle quality (angles in degrees)."),
        _timing_table(run),
        Table.from_rows("ridges", ("dataset", "family", "operator", "kind", "index", "mean_error",
                                   "beside_eigenspace_jump"), _ridge_rows(run),
                        f"Indices whose error (mean over the family's meshes) stands {RIDGE_FACTOR:g}x above "
                        "(ridge) or below (valley) both neighbours', and whether the reference spectrum "
                        f"jumps to a new eigenspace beside it (a relative gap above {JUMP_FACTOR:g}x the "
                        "median gap)."),
        Table.from_rows("eigenvectors",
                        header_v + tuple(run.vector_rows[0].keys())[5:] if run.vector_rows else header_v,
                        [tuple(r.values()) for r in run.vector_rows],
                        "Eigenfunction robustness of one mesh and operator against its reference."),
    ]
    if ellipsoid is not None:
        tables.append(Table.from_rows("ellipsoid", ("a", "operator", "index", "eigenvalue"), ellipsoid.rows,
                                      "Normalized eigenvalues of the ellipsoid (a, 0.5, 0.7)."))
        tables.append(Table.from_rows("ellipsoid_matching",
                                      ("index", "matched_index", "overlap", "swapped", "sign"),
                                      ellipsoid.match_rows,
                                      "Eigenfunction i of the first ellipsoid matched in the last."))
    return tables


# -- figures -----------------------------------------------------------------------------------------


def _slug(*parts: str) -> str:
    return "_".join(str(p).replace(" ", "-") for p in parts)


def _family_words(dataset: str, family: str) -> str:
    if dataset == SPHERE_DATASET:
        return f"independent {family} spheres"
    return "edge flips" if family == "flips" else f"{family} decimation"


def _title(dataset: str, family: str) -> str:
    if dataset == SPHERE_DATASET:
        return f"Independent {family} spheres"
    return f"{dataset}, {_family_words(dataset, family)}"


def _staircases(run: _Run) -> list[FigureSpec]:
    figures: list[FigureSpec] = []
    for d, f in run.groups(flips=False):
        series = []
        for op in run.ops:
            curves = [(run.n_vertices[(d, "input", 1.0)], run.values[(d, "input", 1.0, op)], "reference")] + \
                     [(run.n_vertices[(d, f, p)], run.values[(d, f, p, op)], "") for p in run.levels(d, f)]
            for nv, lam, tag in sorted(curves, key=lambda c: c[0]):
                series.append(Series(f"{nv} vertices" + (f" ({tag})" if tag else ""),
                                     np.arange(1, run.k + 1, dtype=float), lam, marker="",
                                     drawstyle="steps-mid", panel=op))
        ref_words = "the reference sphere" if d == SPHERE_DATASET else "the input mesh"
        figures.append(LineFigure(
            f"staircase_{_slug(d, f)}", f"{_title(d, f)}: eigenvalue staircases",
            "eigenvalue index", "normalized eigenvalue λ · 1ᵀM1 (dimensionless)", tuple(series),
            caption=f"The first {run.k} non-zero eigenvalues of each operator (one panel each) on "
                    f"{ref_words} and the meshes of the {_family_words(d, f)}, scaled by each mesh's total "
                    "mass and drawn as staircases, one per mesh (the paper's figure 2, left): a robust "
                    "operator's staircases lie on top of each other; where a coarser mesh's leave the "
                    "reference's, its spectrum changed.",
            tables=("eigenvalues",)))
    return figures


def _contours(run: _Run) -> list[FigureSpec]:
    figures: list[FigureSpec] = []
    for flips in (False, True):
        for d, f in run.groups(flips=flips):
            levels = run.levels(d, f)
            if len(levels) < 2:
                continue
            ys = np.array(levels if flips else [run.n_vertices[(d, f, p)] for p in levels], dtype=float)
            if not np.all(np.diff(ys) > 0):
                continue
            for op in run.ops:
                Z = np.array([run.errors[(d, f, p, op)] for p in levels])
                reference = ("the reference sphere" if d == SPHERE_DATASET
                             else "the unflipped mesh" if flips else "the input mesh")
                figures.append(ContourFigure(
                    f"contour_{_slug(d, f, op)}", f"{_title(d, f)}: {op} relative eigenvalue error",
                    np.arange(1, run.k + 1, dtype=float), ys, Z, levels=contour_levels(),
                    xlabel="eigenvalue index",
                    ylabel="number of edge flips" if flips else "vertices of the mesh",
                    colorbar_label="relative error |λ/λ_reference − 1| (dimensionless)", yscale="linear",
                    scale="linear",
                    caption=f"Relative error of each normalized eigenvalue of {op} on the meshes of the "
                            f"{_family_words(d, f)} against {reference}, over eigenvalue index (x) and "
                            f"{'the number of flips' if flips else 'the vertex count'} (y), in the paper's "
                            "format (figures 2, 3 and 5: levels 0 to 0.1 every 0.01, contour lines at "
                            "each): dark is close to the reference; errors above 0.1 take the top colour.",
                    tables=("eigenvalues",)))
    return figures


def _averages(run: _Run, cfg: RobustnessConfig) -> list[FigureSpec]:
    figures: list[FigureSpec] = []
    for fam in [f for f in cfg.families if f != "flips"]:
        groups = [(d, f) for d, f in run.groups(flips=False) if f == fam and d != SPHERE_DATASET]
        if not groups:
            continue
        fracs = sorted({p for d, f in groups for p in run.levels(d, f)})
        series, by_index = [], []
        for op in run.ops:
            ys = [np.mean([run.mean_error(d, f, p, op) for d, f in groups if p in run.levels(d, f)])
                  for p in fracs]
            series.append(Series(op, np.array(fracs), np.array(ys)))
            curves = [run.errors[(d, f, p, op)] for d, f in groups for p in run.levels(d, f)]
            by_index.append(Series(op, np.arange(1, run.k + 1, dtype=float), np.mean(curves, axis=0),
                                   marker=""))
        figures.append(LineFigure(
            f"average_errors_{fam}",
            f"{fam} decimation: mean relative error, averaged over {len(groups)} meshes",
            "fraction of vertices kept (dimensionless)", "mean relative eigenvalue error, indices 1..k",
            tuple(series), logy=True,
            caption="Each operator's relative eigenvalue error against the input mesh, averaged over the "
                    f"first {run.k} eigenvalues and over the meshes, against how many vertices the {fam} "
                    "decimation kept (the paper's figure 4): lower curves are more robust.",
            tables=("errors",)))
        figures.append(LineFigure(
            f"average_errors_by_index_{fam}", f"{fam} decimation: relative error by index, mean over meshes "
            "and resolutions", "eigenvalue index", "relative eigenvalue error (dimensionless)",
            tuple(by_index),
            logy=True,
            caption=f"Each operator's relative eigenvalue error after {fam} decimation, averaged over meshes "
                    "and decimation levels, by eigenvalue index: the paper notes Kirchhoff's errors are "
                    "often largest at the lowest indices.",
            tables=("eigenvalues",)))
    flip_groups = run.groups(flips=True)
    if flip_groups:
        series = []
        for op in run.ops:
            pts: dict[float, list[float]] = {}
            for d, f in flip_groups:
                for p in run.levels(d, f):
                    pts.setdefault(100.0 * p / run.inputs[d].n_edges, []).append(run.mean_error(d, f, p, op))
            xs = sorted(pts)
            series.append(Series(op, np.array(xs), np.array([np.mean(pts[x]) for x in xs])))
        figures.append(LineFigure(
            "flip_errors", "Edge flips: mean relative eigenvalue error", "edges flipped (% of all edges)",
            "mean relative eigenvalue error, indices 1..k", tuple(series), logy=True,
            caption=f"Each operator's relative eigenvalue error (first {run.k}, averaged over the meshes) "
                    "after flipping a share of the edges at random on the same vertices: an operator that "
                    "depends only on the geometry, not on the connectivity, stays low.",
            tables=("errors",)))
        compare = [op for op in ("bary-cot", "kirchhoff") if op in run.ops]
        by_index = []
        for d, f in flip_groups:
            most = run.levels(d, f)[-1]
            for op in compare:
                by_index.append(Series(f"{op} ({int(most)} flips)", np.arange(1, run.k + 1, dtype=float),
                                       run.errors[(d, f, most, op)], marker="", panel=d,
                                       linestyle="-" if op == "bary-cot" else "--"))
        if by_index:
            figures.append(LineFigure(
                "flip_errors_by_index", "Edge flips: bary-cot vs Kirchhoff by index", "eigenvalue index",
                "relative eigenvalue error (dimensionless)", tuple(by_index), logy=True,
                caption="Relative error of each eigenvalue after the most edge flips, for the geometric "
                        "bary-cot operator (solid) and the combinatorial Kirchhoff graph Laplacian (dashed), "
                        "one panel per mesh: the paper reports an order of magnitude between them (its "
                        "figure 5).",
                tables=("eigenvalues",)))
    return figures


def _ridge_figure(run: _Run) -> list[FigureSpec]:
    if "kirchhoff" not in run.ops:
        return []
    series = []
    for d, f in run.groups(flips=False):
        mean = np.mean([run.errors[(d, f, p, "kirchhoff")] for p in run.levels(d, f)], axis=0)
        beside = _jumps(run.references[(d, "kirchhoff")].values[1:])
        ridges, _ = error_ridges(mean)
        idx = np.arange(1, run.k + 1, dtype=float)
        panel = _title(d, f)
        series.append(Series("Kirchhoff mean error", idx, mean, marker="", panel=panel))
        series.append(Series("next to a jump between eigenspaces", idx[beside], mean[beside], marker="o",
                             linestyle="none", panel=panel))
        if ridges.size:
            series.append(Series("ridge", idx[ridges], mean[ridges], marker="^", linestyle="none",
                                 panel=panel))
    return [LineFigure(
        "kirchhoff_ridges", "Kirchhoff's error ridges against the reference spectrum's eigenspace jumps",
        "eigenvalue index", "relative error, mean over the family (dimensionless)", tuple(series), logy=True,
        caption="Kirchhoff's relative error by index, averaged over each family's meshes (one panel per "
                f"mesh and family). Triangles mark ridges (an error {RIDGE_FACTOR:g}x above both "
                "neighbours'); circles mark indices beside a jump of the reference spectrum to a new "
                f"eigenspace (a relative gap above {JUMP_FACTOR:g}x the median). The paper saw the sphere's "
                "ridges line up with such jumps.",
        tables=("ridges",))]


def _figures(run: _Run, cfg: RobustnessConfig, ellipsoid: _Ellipsoids | None) -> list[FigureSpec]:
    figures = _staircases(run) + _contours(run) + _averages(run, cfg) + _ridge_figure(run)
    refs = [r for r in run.timing_rows if r[1] == "input"]
    names = list(dict.fromkeys(r[0] for r in refs))
    figures.append(BarFigure(
        "timings", f"Seconds for {run.k + 1} eigenpairs on the reference meshes", tuple(run.ops),
        {name: [next(r[8] for r in refs if r[0] == name and r[5] == op) for op in run.ops] for name in names},
        ylabel="seconds (assembly + eigensolver)", xlabel="operator", logy=True,
        caption=f"Wall-clock seconds to assemble each operator and compute {run.k + 1} eigenpairs on each "
                "reference mesh (one colour per mesh; the paper's figure 6 as bars), on the machine that ran "
                "the study.",
        tables=("timing_table", "timings")))
    def label(row: Mapping[str, object]) -> str:
        return f"{row['family']}-spheres" if row["dataset"] == SPHERE_DATASET else str(row["family"])

    for fam in dict.fromkeys(label(r) for r in run.vector_rows):
        rows = [r for r in run.vector_rows if label(r) == fam]
        for metric, what in (("median_space_max_angle_deg",
                              "median over eigenspaces of the largest angle (°)"),
                             ("energy_error",
                              "relative error of the coordinates' eigenspace energies (dimensionless)")):
            series = []
            for op in run.ops:
                acc: dict[float, list[float]] = {}
                for r in rows:
                    if r["operator"] == op:
                        acc.setdefault(cast(float, r["parameter"]),
                                       []).append(float(r[metric]))  # type: ignore[arg-type]
                xs = sorted(acc)
                if xs:
                    series.append(Series(op, np.array(xs), np.array([np.mean(acc[x]) for x in xs])))
            if series:
                spheres = fam.endswith("-spheres")
                xlabel = {"flips": "number of edges flipped"}.get(
                    fam, "vertices of the sphere" if spheres else "fraction of vertices kept (dimensionless)")
                words = f"independent {fam[:-8]} spheres" if spheres else _family_words("", fam)
                figures.append(LineFigure(
                    f"eigenvectors_{metric.split('_')[0]}_{fam}", f"{words}: {what}", xlabel, what,
                    tuple(series),
                    logy=metric == "energy_error", logx=spheres,
                    caption=f"Eigenfunction robustness in the family of {words}: the {what}, averaged over "
                            "the meshes, against the reference mesh's eigenfunctions; lower is more robust.",
                    tables=("eigenvectors",)))
    if ellipsoid is not None:
        figures += ellipsoid.figures
    return figures


# -- the claims ledger ---------------------------------------------------------------------------------


def _name(d: str, f: str) -> str:
    return f"{f} spheres" if d == SPHERE_DATASET else f"{d} ({f})"


def _per_group(where: str, claim: str, test: str, groups: Mapping[str, Claim], measured: str = "") -> Claim:
    return judge_groups(SEED, where, claim, test, groups, measured=measured)


def _missing(where: str, claim: str, test: str, ops: Sequence[str], run: _Run) -> Claim | None:
    absent = [o for o in ops if o not in run.ops]
    if absent:
        return not_testable(SEED, where, claim, test, f"the run has no {', '.join(absent)} operator")
    return None


def _judge_levels(run: _Run, where: str, claim: str, test: str, ops: Sequence[str],
                  groups: list[tuple[str, str]], ok: Callable[[str, str, float], bool], *,
                  share: float | None = None) -> Claim:
    """A claim judged on every level (resolution or flip count) of each family, then over the families.

    ``share`` None: it must hold at every level of a family (``judge_all``);
    else at that share of them (``judge_fraction``).  Flip families are
    named by their mesh alone.
    """
    miss = _missing(where, claim, test, ops, run)
    if miss is not None or not groups:
        return miss or not_testable(SEED, where, claim, test, "no family of this run tests it")
    per, counts = {}, []
    for d, f in groups:
        cases = {(f"{int(p)} flips" if f == "flips" else f"{run.n_vertices[(d, f, p)]} vertices"): ok(d, f, p)
                 for p in run.levels(d, f)}
        name = d if f == "flips" else _name(d, f)
        per[name] = (judge_all(SEED, where, claim, test, cases) if share is None else
                     judge_fraction(SEED, where, claim, test, cases, threshold=share))
        counts.append(f"{name} {sum(cases.values())}/{len(cases)}")
    what = "flip counts" if groups[0][1] == "flips" else "resolutions"
    return _per_group(where, claim, test, per, f"{what} where it holds: " + ", ".join(counts))


def _density_claims(run: _Run) -> list[Claim]:
    out: list[Claim] = []
    groups = run.groups(flips=False)
    spheres = [(d, f) for d, f in groups if d in (SPHERE_DATASET, "icosphere")]
    general = [(d, f) for d, f in groups if (d, f) not in spheres]

    def mean(d: str, f: str, p: float, op: str) -> float:
        return run.mean_error(d, f, p, op)

    def each_level(where: str, claim: str, test: str, ops: Sequence[str], which: list[tuple[str, str]],
                   ok: Callable[[str, str, float], bool], *, share: float | None = None) -> None:
        out.append(_judge_levels(run, where, claim, test, ops, which, ok, share=share))

    each_level("Sec. 5.1, first paragraph",
               "Under decimation the Tutte operator's eigenvalue errors can barely be told from Kirchhoff's.",
               f"per mesh and method: at every resolution the two mean errors lie within {LITTLE_IMPACT:.0%} "
               "of each other", ("tutte", "kirchhoff"), groups,
               lambda d, f, p: within_relative(mean(d, f, p, "tutte"), mean(d, f, p, "kirchhoff")))
    for op, where in (("fem", "Sec. 5.1, Fig. 2 text (bottom row)"),
                      ("bary-cot", "Sec. 5.1, Fig. 2 text (third row)")):
        claim = (f"On the sphere, {op}'s error grows as the mesh gets coarser and as the eigenvalue index "
                 "grows "
                 + ("(the cleanest error plot)." if op == "fem" else "(the same trend may be claimed)."))
        test = ("per sphere family: the mean error rises at every step to a coarser mesh, and the rank "
                "correlation of error with index is at least 0.5 on every mesh")
        miss = _missing(where, claim, test, (op,), run)
        if miss is not None or not spheres:
            out.append(miss or not_testable(SEED, where, claim, test, "the run has no sphere"))
            continue
        per, texts = {}, []
        for d, f in spheres:
            lv = run.levels(d, f)  # coarse first
            rho = {p: _rank_correlation(np.arange(run.k), run.errors[(d, f, p, op)]) for p in lv}
            cases = {f"{run.n_vertices[(d, f, p)]} vertices, index trend": rho[p] >= 0.5 for p in lv}
            cases |= {f"{run.n_vertices[(d, f, a)]} vs {run.n_vertices[(d, f, b)]} vertices":
                      mean(d, f, a, op) > mean(d, f, b, op) for a, b in zip(lv[:-1], lv[1:], strict=True)}
            per[_name(d, f)] = judge_all(SEED, where, claim, test, cases)
            texts.append(f"{_name(d, f)}: mean error {', '.join(f'{mean(d, f, p, op):.3g}' for p in lv)} "
                         f"(coarse to fine), smallest index correlation {min(rho.values()):.2f}")
        out.append(_per_group(where, claim, test, per, "; ".join(texts)))

    where = "Sec. 5.1, Fig. 2 text (second row)"
    claim = ("sym-cot's error pattern resembles Kirchhoff's more than that of the other discrete "
             "differential operators.")
    test = ("per mesh and method: the correlation of sym-cot's log error matrix (resolution x index) with "
            "Kirchhoff's exceeds its correlation with bary-cot's and with fem's")
    miss = _missing(where, claim, test, ("sym-cot", "kirchhoff", "bary-cot", "fem"), run)
    if miss is not None:
        out.append(miss)
    else:
        def corr(d: str, f: str, a: str, b: str) -> float:
            za = np.log(np.concatenate([run.errors[(d, f, p, a)] for p in run.levels(d, f)]) + 1e-12)
            zb = np.log(np.concatenate([run.errors[(d, f, p, b)] for p in run.levels(d, f)]) + 1e-12)
            return float(np.corrcoef(za, zb)[0, 1])
        cases = {_name(d, f): corr(d, f, "sym-cot", "kirchhoff") > max(corr(d, f, "sym-cot", "bary-cot"),
                                                                       corr(d, f, "sym-cot", "fem"))
                 for d, f in groups}
        text = "; ".join(f"{_name(d, f)}: r(Kirchhoff) {corr(d, f, 'sym-cot', 'kirchhoff'):.2f}, r(bary-cot) "
                         f"{corr(d, f, 'sym-cot', 'bary-cot'):.2f}, r(fem) {corr(d, f, 'sym-cot', 'fem'):.2f}"
                         for d, f in groups)
        out.append(judge_all(SEED, where, claim, test, cases, measured=text))

    each_level("Sec. 5.1, Fig. 3 text",
               "fem never clearly outperforms bary-cot on any model (the converse happens often).",
               f"per mesh and method: at no resolution is fem's mean error below bary-cot's by more than the "
               f"factor {SIMILAR_FACTOR:g}", ("fem", "bary-cot"), groups,
               lambda d, f, p: mean(d, f, p, "fem") * SIMILAR_FACTOR >= mean(d, f, p, "bary-cot"))
    where = "Sec. 5.1, Fig. 3 text"
    claim = ("On general meshes (not from an analytic surface) fem's error at coarse resolutions is much "
             "worse than bary-cot's.")
    test = ("per mesh and method: at the coarsest resolution fem's mean error is at least "
            f"{SIMILAR_FACTOR:g}x bary-cot's")
    miss = _missing(where, claim, test, ("fem", "bary-cot"), run)
    if miss is not None or not general:
        out.append(miss or not_testable(SEED, where, claim, test, "the run has no mesh besides spheres"))
    else:
        cases = {_name(d, f): (mean(d, f, run.levels(d, f)[0], "fem")
                               >= SIMILAR_FACTOR * mean(d, f, run.levels(d, f)[0], "bary-cot"))
                 for d, f in general}
        text = "; ".join(f"{_name(d, f)}: fem {mean(d, f, run.levels(d, f)[0], 'fem'):.3g} vs bary-cot "
                         f"{mean(d, f, run.levels(d, f)[0], 'bary-cot'):.3g}" for d, f in general)
        out.append(judge_all(SEED, where, claim, test, cases, measured=text))

    for op, side, sign in (("fem", "above", 1.0), ("bary-cot", "below", -1.0)):
        where = "Sec. 5.1, the paragraph after Fig. 3"
        claim = (f"The eigenvalues of {op} on coarser meshes lie consistently {side} the finest mesh's"
                 + (" (as Rayleigh-Ritz theory predicts)." if op == "fem" else "."))
        test = (f"per mesh and method: λ_coarse − λ_fine has sign {'+' if sign > 0 else '−'} in ≥ "
                f"{CONSISTENTLY:.0%} of (resolution, index)")
        miss = _missing(where, claim, test, (op,), run)
        if miss is not None:
            out.append(miss)
            continue
        per, shares = {}, []
        for d, f in groups:
            cases = {f"{run.n_vertices[(d, f, p)]} vertices, λ{subscript(i + 1)}": bool(sign * s > 0)
                     for p in run.levels(d, f) for i, s in enumerate(run.signed[(d, f, p, op)])}
            per[_name(d, f)] = judge_fraction(SEED, where, claim, test, cases)
            shares.append(f"{_name(d, f)} {np.mean(list(cases.values())):.0%}")
        out.append(_per_group(where, claim, test, per, f"share {side}: " + ", ".join(shares)))

    each_level("Sec. 5.1, the paragraph before Fig. 4",
               "sym-cot and fem generally perform worse than bary-cot.",
               "per mesh and method: bary-cot's mean error is below both sym-cot's and fem's at ≥ "
               f"{GENERALLY:.0%} of the resolutions", ("bary-cot", "sym-cot", "fem"), groups,
               lambda d, f, p: mean(d, f, p, "bary-cot") < min(mean(d, f, p, "sym-cot"),
                                                               mean(d, f, p, "fem")),
               share=GENERALLY)
    each_level("Sec. 5.1, Fig. 4 text",
               "bary-cot clearly performs better than Kirchhoff under decimation.",
               f"per mesh and method: bary-cot's mean error is below Kirchhoff's at ≥ {CONSISTENTLY:.0%} of "
               "the resolutions",
               ("bary-cot", "kirchhoff"), groups,
               lambda d, f, p: mean(d, f, p, "bary-cot") < mean(d, f, p, "kirchhoff"), share=CONSISTENTLY)
    each_level("Sec. 6, first paragraph",
               "The geometric operators generally outperform the topological ones under changes of sampling "
               "density.",
               "per mesh and method: bary-cot's and fem's mean errors are both below Kirchhoff's and "
               f"Tutte's at ≥ {GENERALLY:.0%} of the resolutions", ("bary-cot", "fem", "kirchhoff", "tutte"),
               groups, lambda d, f, p: max(mean(d, f, p, "bary-cot"), mean(d, f, p, "fem")) <
               min(mean(d, f, p, "kirchhoff"), mean(d, f, p, "tutte")), share=GENERALLY)

    low = min(LOW_INDICES, run.k // 2)
    for op, where, claim in (
            ("kirchhoff", "Sec. 5.1, after Fig. 4",
             "Kirchhoff's errors are often largest at the low indices."),
            ("bary-cot", "Sec. 5.1, after Fig. 4",
             "Largest errors at the low indices are much less prevalent for bary-cot than for Kirchhoff.")):
        test = (f"per mesh and method: Kirchhoff's mean error at indices 1–{low} exceeds its mean at the "
                "others on more than half of the resolutions" if op == "kirchhoff" else
                f"per mesh and method: bary-cot has fewer resolutions than Kirchhoff where indices 1–{low} "
                "have the larger mean error")
        miss = _missing(where, claim, test, ("kirchhoff", "bary-cot") if op == "bary-cot" else ("kirchhoff",),
                        run)
        if miss is not None:
            out.append(miss)
            continue

        def low_share(d: str, f: str, o: str) -> float:
            return float(np.mean([run.errors[(d, f, p, o)][:low].mean()
                                  > run.errors[(d, f, p, o)][low:].mean() for p in run.levels(d, f)]))
        if op == "kirchhoff":
            cases = {_name(d, f): low_share(d, f, "kirchhoff") > 0.5 for d, f in groups}
        else:
            cases = {_name(d, f): low_share(d, f, "bary-cot") < low_share(d, f, "kirchhoff")
                     for d, f in groups}
        text = "; ".join(f"{_name(d, f)}: Kirchhoff {low_share(d, f, 'kirchhoff'):.0%}"
                         + (f", bary-cot {low_share(d, f, 'bary-cot'):.0%}" if "bary-cot" in run.ops else "")
                         for d, f in groups)
        out.append(judge_all(SEED, where, claim, test, cases, measured=f"share of resolutions: {text}"))
    out += _ridge_claims(run, spheres, general)
    return out


def _ridge_claims(run: _Run, spheres: list[tuple[str, str]], general: list[tuple[str, str]]) -> list[Claim]:
    out: list[Claim] = []
    where = "Sec. 5.1, the paragraph on ridges and valleys"
    claim = ("On the sphere, the ridges of Kirchhoff's error line up with the jumps between successive "
             "eigenspaces.")
    test = (f"per sphere family: ≥ {CONSISTENTLY:.0%} of the ridges of Kirchhoff's mean error (an index "
            f"{RIDGE_FACTOR:g}x above both neighbours) sit beside a jump of the reference spectrum (a "
            f"relative gap above {JUMP_FACTOR:g}x the median gap)")
    miss = _missing(where, claim, test, ("kirchhoff",), run)

    def aligned(d: str, f: str) -> tuple[dict[str, bool], float]:
        mean = np.mean([run.errors[(d, f, p, "kirchhoff")] for p in run.levels(d, f)], axis=0)
        ridges, _ = error_ridges(mean)
        beside = _jumps(run.references[(d, "kirchhoff")].values[1:])
        return {f"ridge at λ{subscript(int(i) + 1)}": bool(beside[i]) for i in ridges}, float(beside.mean())

    if miss is not None or not spheres:
        out.append(miss or not_testable(SEED, where, claim, test, "the run has no sphere"))
    else:
        per, texts = {}, []
        for d, f in spheres:
            cases, chance = aligned(d, f)
            per[_name(d, f)] = judge_fraction(SEED, where, claim, test, cases)
            texts.append(f"{_name(d, f)}: {sum(cases.values())} of {len(cases)} ridges beside a jump (chance "
                         f"{chance:.0%})" if cases else f"{_name(d, f)}: no ridge")
        out.append(_per_group(where, claim, test, per, "; ".join(texts)))
    claim = "The alignment of ridges with eigenspace jumps is not a general trend on other meshes."
    test = (f"per non-sphere mesh and method: fewer than {CONSISTENTLY:.0%} of Kirchhoff's ridges sit beside "
            "a jump of the reference spectrum")
    if miss is not None or not general:
        out.append(miss or not_testable(SEED, where, claim, test, "the run has no mesh besides spheres"))
    else:
        cases, texts = {}, []
        for d, f in general:
            c, chance = aligned(d, f)
            share = float(np.mean(list(c.values()))) if c else float("nan")
            cases[_name(d, f)] = bool(c) and share < CONSISTENTLY
            texts.append(f"{_name(d, f)}: {share:.0%} of {len(c)} ridges (chance {chance:.0%})" if c else
                         f"{_name(d, f)}: no ridge")
        out.append(judge_all(SEED, where, claim, test, cases, measured="; ".join(texts)))
    where = "Sec. 5.1 (ridges and valleys) and Sec. 6"
    claim = ("Some eigenvalues are much more (or much less) stable than their neighbours, so ridges and "
             "valleys appear in the error plots of both Kirchhoff and bary-cot, with both decimation "
             "methods.")
    test = ("per mesh and method: each operator's mean error by index has at least one valley "
            f"({RIDGE_FACTOR:g}x below both neighbours)")
    miss = _missing(where, claim, test, ("kirchhoff", "bary-cot"), run)
    if miss is not None:
        out.append(miss)
    else:
        per = {}
        for d, f in spheres + general:
            cases = {}
            for op in ("kirchhoff", "bary-cot"):
                mean = np.mean([run.errors[(d, f, p, op)] for p in run.levels(d, f)], axis=0)
                cases[op] = error_ridges(mean)[1].size > 0
            per[_name(d, f)] = judge_all(SEED, where, claim, test, cases)
        out.append(_per_group(where, claim, test, per))
    return out


def _flip_claims(run: _Run) -> list[Claim]:
    out: list[Claim] = []
    groups = run.groups(flips=True)

    def ratio(d: str, p: float, a: str, b: str) -> float:
        return run.mean_error(d, "flips", p, a) / max(run.mean_error(d, "flips", p, b), 1e-300)

    def per_mesh(where: str, claim: str, test: str, ops: Sequence[str],
                 ok: Callable[[str, float], bool]) -> None:
        out.append(_judge_levels(run, where, claim, test, ops, groups, lambda d, f, p: ok(d, p),
                                 share=CONSISTENTLY))

    per_mesh("Sec. 5.2, first paragraph",
             "Under edge flips bary-cot consistently and significantly outperforms Kirchhoff.",
             f"per mesh: Kirchhoff's mean error is at least {SIMILAR_FACTOR:g}x bary-cot's at ≥ "
             f"{CONSISTENTLY:.0%} of the flip counts", ("kirchhoff", "bary-cot"),
             lambda d, p: ratio(d, p, "kirchhoff", "bary-cot") >= SIMILAR_FACTOR)
    where = "Sec. 5.2 and Fig. 5 caption"
    claim = "Under edge flips Kirchhoff's errors are an order of magnitude larger than bary-cot's."
    test = ("per mesh: the median over flip counts of Kirchhoff's / bary-cot's mean error is ≥ "
            f"{ORDER_OF_MAGNITUDE:g}")
    miss = _missing(where, claim, test, ("kirchhoff", "bary-cot"), run)
    if miss is not None or not groups:
        out.append(miss or not_testable(SEED, where, claim, test, "the run has no edge-flip family"))
    else:
        med = {d: float(np.median([ratio(d, p, "kirchhoff", "bary-cot") for p in run.levels(d, f)]))
               for d, f in groups}
        rng = {d: [ratio(d, p, "kirchhoff", "bary-cot") for p in run.levels(d, f)] for d, f in groups}
        out.append(judge_all(SEED, where, claim, test, {d: m >= ORDER_OF_MAGNITUDE for d, m in med.items()},
                             measured="; ".join(f"{d}: median {m:.1f} (range "
                                                f"{min(rng[d]):.1f}–{max(rng[d]):.1f})"
                                                for d, m in med.items())))
    per_mesh("Sec. 5.2, first paragraph",
             "fem and sym-cot do well under edge flips, but bary-cot consistently outperforms them.",
             f"per mesh: bary-cot's mean error is below fem's and sym-cot's at ≥ {CONSISTENTLY:.0%} of the "
             "flip counts", ("bary-cot", "fem", "sym-cot"),
             lambda d, p: run.mean_error(d, "flips", p,
                                         "bary-cot") < min(run.mean_error(d, "flips", p, "fem"),
                                                            run.mean_error(d, "flips", p, "sym-cot")))
    geometric = [o for o in ("sym-cot", "bary-cot", "fem") if o in run.ops]
    topological = [o for o in TOPOLOGICAL if o in run.ops]
    per_mesh("Sec. 6, first paragraph",
             "The topological operators are much more sensitive to connectivity changes than the geometric "
             "ones.",
             f"per mesh: every topological operator's mean error is at least {SIMILAR_FACTOR:g}x every "
             f"geometric one's (sym-cot, bary-cot, fem) at ≥ {CONSISTENTLY:.0%} of the flip counts",
             ("kirchhoff", "tutte", "bary-cot"), lambda d,
             p: min(run.mean_error(d, "flips", p, o) for o in topological) >=
             SIMILAR_FACTOR * max(run.mean_error(d, "flips", p, o) for o in geometric))
    return out


def _general_claims(run: _Run, ellipsoid: _Ellipsoids | None) -> list[Claim]:
    out: list[Claim] = []
    groups = run.groups(flips=False) + run.groups(flips=True)
    where = "Sec. 3.1.1, the paragraph on Voronoi cells"
    claim = ("Voronoi cells in place of barycentre cells make no noticeable difference to the spectral "
             "robustness.")
    test = ("per mesh and family: mixed-cot's and bary-cot's mean errors within the factor "
            f"{SIMILAR_FACTOR:g} at every resolution and flip count")
    miss = _missing(where, claim, test, ("mixed-cot", "bary-cot"), run)
    if miss is not None:
        out.append(miss)
    else:
        per = {_name(d, f): judge_all(SEED, where, claim, test, {
            f"{p:g}": within_factor(run.mean_error(d, f, p, "mixed-cot"), run.mean_error(d, f, p, "bary-cot"))
            for p in run.levels(d, f)}) for d, f in groups}
        out.append(_per_group(where, claim, test, per))
    where = "Sec. 6, second paragraph"
    claim = ("Of the three geometric operators bary-cot is the least sensitive to sampling density and "
             "connectivity.")
    test = ("per mesh and family: bary-cot's mean error over the family's meshes is the lowest of sym-cot, "
            "bary-cot and fem")
    miss = _missing(where, claim, test, ("sym-cot", "bary-cot", "fem"), run)
    if miss is not None:
        out.append(miss)
    else:
        def avg(d: str, f: str, o: str) -> float:
            return float(np.mean([run.mean_error(d, f, p, o) for p in run.levels(d, f)]))
        cases = {_name(d, f): avg(d, f, "bary-cot") < min(avg(d, f, "sym-cot"), avg(d, f, "fem"))
                 for d, f in groups}
        best = {_name(d, f): min(("sym-cot", "bary-cot", "fem"), key=lambda o: avg(d, f, o))
                for d, f in groups}
        out.append(judge_all(SEED, where, claim, test, cases,
                             measured="lowest: " + ", ".join(f"{g} {o}" for g, o in best.items())))
    where = "Sec. 3.2, Fig. 1 caption"
    claim = ("Two nearly identical ellipsoids (major axis 1.59 vs 1.65, others 0.5 and 0.7) have the same "
             "eigenfunctions 3 and 4 (or 4 and 5) in swapped order.")
    test = "matching the eigenfunctions of a = 1.59 to a = 1.65 swaps a pair among indices 3–5"
    if ellipsoid is None:
        out.append(not_testable(SEED, where, claim, test, "the run has no ellipsoid family"))
    else:
        hit = [s for s in ellipsoid.swaps if 3 <= min(s) and max(s) <= 5]
        out.append(judge_all(SEED, where, claim, test, {"a = 1.59 vs 1.65": bool(hit)},
                             measured=f"swaps found: {ellipsoid.swaps or 'none'} ({ellipsoid.axes[0]:g} vs "
                                      f"{ellipsoid.axes[-1]:g})"))
    out += _timing_claims(run)
    return out


def _timing_claims(run: _Run) -> list[Claim]:
    out: list[Claim] = []
    refs = [r for r in run.timing_rows if r[1] == "input"]
    names = list(dict.fromkeys(r[0] for r in refs))
    paper = [o for o in PAPER_OPERATORS if o in run.ops]

    def seconds(name: str, op: str) -> float:
        return float(next(r[8] for r in refs if r[0] == name and r[5] == op))

    where = "Sec. 5.3, Fig. 6 table"
    claim = ("fem takes the longest of the five operators and the topological ones the shortest, on every "
             "mesh.")
    test = ("per reference mesh: fem's seconds are the largest of the paper's five and Kirchhoff's or "
            "Tutte's the smallest")
    miss = _missing(where, claim, test, PAPER_OPERATORS, run)
    if miss is not None:
        out.append(miss)
    else:
        cases = {n: (max(paper, key=lambda o: seconds(n, o)) == "fem"
                     and min(paper, key=lambda o: seconds(n, o)) in TOPOLOGICAL)
                 for n in names}
        text = "; ".join(f"{n}: " + ", ".join(f"{o} {seconds(n, o):.2f} s" for o in paper) for n in names)
        out.append(judge_all(SEED, where, claim, test, cases, measured=text))
    where = "Sec. 5.3, second paragraph"
    claim = "For the topological operators the mesh size is the main factor in the solve time."
    test = ("per topological operator: the rank correlation of the eigensolver's seconds with the vertex "
            "count over every mesh solved is ≥ 0.9")
    ops = [o for o in TOPOLOGICAL if o in run.ops]
    if not ops:
        out.append(not_testable(SEED, where, claim, test, "the run has no topological operator"))
    else:
        corr = {o: _rank_correlation([r[3] for r in run.timing_rows if r[5] == o],
                                     [r[7] for r in run.timing_rows if r[5] == o]) for o in ops}
        out.append(judge_all(SEED, where, claim, test, {o: c >= 0.9 for o, c in corr.items()},
                             measured=", ".join(f"{o}: {c:.2f}" for o, c in corr.items())))
    claim = ("For the cotangent operators the shape of the triangles matters much more than for the "
             "topological ones.")
    test = ("per cotangent operator: the rank correlation of the eigensolver's seconds per vertex with the "
            "largest triangle aspect ratio over every mesh solved is ≥ 0.5 and above every topological "
            "operator's")
    cot = [o for o in ("sym-cot", "bary-cot", "fem") if o in run.ops]
    if not cot or not ops:
        out.append(not_testable(SEED, where, claim, test, "the run lacks a cotangent or a topological "
                                                          "operator"))
    else:
        def shape(o: str) -> float:
            rows = [r for r in run.timing_rows if r[5] == o]
            return _rank_correlation([r[12] for r in rows], [r[7] / r[3] for r in rows])
        top = max(shape(o) for o in ops)
        out.append(judge_all(SEED, where, claim, test, {o: shape(o) >= 0.5 and shape(o) > top for o in cot},
                             measured=", ".join(f"{o}: {shape(o):.2f}" for o in cot + ops)))
    return out


def _claims(run: _Run, ellipsoid: _Ellipsoids | None) -> list[Claim]:
    return _density_claims(run) + _flip_claims(run) + _general_claims(run, ellipsoid)


# -- the report ------------------------------------------------------------------------------------


def _report(run: _Run, cfg: RobustnessConfig, figures: Sequence[object], notes: list[str],
            ellipsoid: _Ellipsoids | None) -> str:
    names = [f.name for f in figures]  # type: ignore[attr-defined]
    flip_test = (f"the new edge subtends at most {cfg.max_subtended_angle:g}° at either end of the old one "
                 "(the paper's test)" if cfg.flip_criterion == "subtended" else "new angles ≥ "
                 f"{cfg.min_angle:g}°")
    lines = ["# Spectral robustness of mesh Laplacians", "",
             "A rerun of R. Dyer, H. Zhang and T. Möller, *An investigation of the spectral robustness of "
             "mesh Laplacians* (Computers & Graphics 2007), and more: eigenfunctions, eigenspaces and "
             "coefficients.", "",
             "Meshes: " + ", ".join(f"{n} ({m.n_vertices} vertices, {m.n_faces} faces)"
                                    for n, m in run.inputs.items())
             + ".",
             f"Operators: {', '.join(run.ops)}. Families: {', '.join(cfg.families)}"
             + (f"; a sphere family of {len(cfg.spheres)} independent spheres against a "
                f"{cfg.sphere_reference[0]} of {run.inputs[SPHERE_DATASET].n_vertices} vertices"
                if SPHERE_DATASET in run.inputs else "")
             + f". First k = {run.k} non-zero eigenvalues, normalized by 1ᵀM1 (area; vertex count for "
               "kirchhoff and sym-cot; degree sum for tutte), relative error against the reference mesh. "
               f"Edge flips: normal dot product > {cfg.normal_threshold}, {flip_test}, each vertex pair "
               "flipped or created once.", ""]
    lines += ["## Eigenvalues", ""]
    lines += [f"![{n}]({n}.png)" for n in names if n.startswith(("staircase_", "contour_", "average_errors"))]
    lines += ["",
              "Contour levels are 0 … 0.1 every 0.01 on a linear colour scale (the paper's); errors above "
              "0.1 take the colour above the last level.", ""]
    summary: dict[tuple[str, str], list[float]] = {}
    for (d, f, p, op) in run.errors:
        summary.setdefault((f if d != SPHERE_DATASET else f"{f} spheres", op),
                           []).append(run.mean_error(d, f, p, op))
    lines += [markdown_table(("family", "operator", "mean relative error (all meshes, levels)"),
                             [(f, o, float(np.mean(v))) for (f, o), v in sorted(summary.items())]), ""]
    if "kirchhoff_ridges" in names:
        lines += ["## Ridges and eigenspace jumps", "", "![kirchhoff_ridges](kirchhoff_ridges.png)", ""]
    if "flip_errors" in names:
        lines += ["## Edge flips", "", "![flip_errors](flip_errors.png)", ""]
        if "flip_errors_by_index" in names:
            lines += ["![flip_errors_by_index](flip_errors_by_index.png)", ""]
    table = _timing_table(run)
    lines += ["## Timings and triangle quality", "",
              f"Seconds to assemble each operator and compute {run.k + 1} eigenpairs with `spmorph.eigs` "
              "(shift-invert Lanczos on a sparse Cholesky factorization), in the layout of the paper's "
              "figure 6. The paper reports 19 s to 11 hours for 50 eigenvalues on 6,000-20,000 vertices with "
              "ARPACK++ on a 2.8 GHz Xeon (hand 6,191: Kirchhoff 27.6 s, bary-cot 65.9 s, fem 101.5 s; "
              "sphere 20,000: 237.6, 404.0 and 1,590 s; fish 6,000: 24.0, 20,675 and 39,634 s).", "",
              markdown_table(table.header, table.rows(), floats=".3g"), "", "![timings](timings.png)", ""]
    rows = [(r[0], r[1], f"{r[2]:g}" if r[1] != "flips" else f"{int(r[2])} flips", r[3], r[5], r[8], r[9],
             r[12]) for r in run.timing_rows]
    slow = sorted(rows, key=lambda r: -r[5])[:8]
    lines += ["Slowest solves:", "",
              markdown_table(("dataset", "family", "parameter", "vertices", "operator", "seconds",
                              "min angle (°)", "max aspect ratio"), slow), ""]
    lines += ["## Eigenfunctions (beyond the paper)", "",
              "Reference eigenfunctions are carried to each mesh (identity after flips; closest point on the "
              "reference surface with barycentric interpolation otherwise) and compared with that mesh's "
              "own: principal angles between eigenspaces (groups of eigenvalues within 1 %), a Hungarian "
              "matching that counts order swaps (a match outside the eigenspace) and sign flips, and the "
              "relative error of the coordinates' spectral coefficients (eigenspace energies ‖X̂_g‖, "
              "basis-free).", ""]
    lines += [f"![{n}]({n}.png)" for n in names if n.startswith("eigenvectors_")]
    vsum: dict[tuple[str, str], list[dict]] = {}
    for r in run.vector_rows:
        vsum.setdefault((str(r["family"]), str(r["operator"])), []).append(r)
    lines += ["",
              markdown_table(("family", "operator", "median largest angle (°)", "swaps per mesh", "energy "
                              "error"),
                             [(f, o, float(np.mean([x["median_space_max_angle_deg"] for x in v])),
                               float(np.mean([x["n_swaps"] for x in v])),
                               float(np.mean([x["energy_error"] for x in v]))) for (f, o),
                              v in sorted(vsum.items())]),
              ""]
    if ellipsoid is not None:
        lines += ["## Ellipsoids: an order swap", "", ellipsoid.text, "",
                  "![ellipsoid_eigenvalues](ellipsoid_eigenvalues.png)"]
        if "ellipsoid_swap" in names:
            lines.append("![ellipsoid_swap](ellipsoid_swap.png)")
        lines.append("")
    if notes:
        lines += ["## Notes", ""] + [f"- {n}" for n in notes] + [""]
    lines += ["Tables: `claims.csv`, `eigenvalues.csv`, `errors.csv`, `timings.csv`, `timing_table.csv`, "
              "`ridges.csv`, `eigenvectors.csv`"
              + (", `ellipsoid.csv`, `ellipsoid_matching.csv`" if ellipsoid is not None else "") + "."]
    return "\n".join(lines)
