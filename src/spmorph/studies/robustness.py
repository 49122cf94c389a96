"""How the spectra of mesh Laplacians change under decimation and edge flips (Dyer, Zhang & Möller 2007).

:func:`robustness_study` builds, for each input mesh, three families of
meshes of the same surface: decimations by quadric error and by random
vertex removal (each resolution decimated directly from the input), and
successive random edge flips on the input's vertex set.  For each mesh and
operator it computes the first ``k`` non-zero eigenvalues, normalized by
``1ᵀ M 1`` (the area; the vertex count for Kirchhoff and sym-cot), and
their relative errors against the input mesh; it times the solves beside
triangle-quality statistics; and it goes past the paper by comparing
eigenfunctions (transferred from the input mesh), eigenspaces (principal
angles), order swaps and sign flips (matching), and the spectral
coefficients of the vertex coordinates.  An ellipsoid family shows an
eigenfunction order swap (the paper's figure 1).
"""

from __future__ import annotations

import math
import time
from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np

from .._typing import FloatArray, ProgressCallback, RngLike
from ..errors import ConvergenceError, MeshError, OptionError, check_choice
from ..geometry import TriMesh, decimate, random_edge_flips, shapes
from ..operators import METHODS, laplacian
from ..spectral import compare_eigenspaces, eigs, match_eigenvectors, transfer_matrix
from .results import (
    BarFigure,
    ContourFigure,
    LineFigure,
    MeshFigure,
    Series,
    StudyResult,
    Table,
    markdown_table,
    mode_label,
    subscript,
)

__all__ = ["OPERATORS", "FAMILIES", "DEFAULT_OPERATORS", "PAPER_OPERATORS", "operator_spec", "robustness_study", "contour_levels"]

#: The named operators of Dyer et al. (plus mixed-cot): name -> (method, options) of :func:`spmorph.laplacian`.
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
#: Mesh families: decimation by quadric error, random vertex removal, and successive edge flips.
FAMILIES: tuple[str, ...] = ("quadric", "random", "flips")


def operator_spec(name: str) -> tuple[str, dict[str, object]]:
    """``(method, options)`` for an operator name: one of :data:`OPERATORS` or any registered method.

    A registered method is used with its default options, so operators of
    other families (``spmorph operators``) enter the study by name.
    """
    if name in OPERATORS:
        method, options = OPERATORS[name]
        return method, dict(options)
    check_choice("operator", name, tuple(OPERATORS) + tuple(m for m in METHODS if m not in OPERATORS))
    return name, {}


def contour_levels() -> tuple[float, ...]:
    """The paper's error contour levels: 0 to 0.1 every 0.01, on a linear colour scale."""
    return tuple(round(0.01 * i, 2) for i in range(11))


@dataclass
class _Reference:
    """What the input mesh gave for one operator: the baseline of every comparison."""

    normalized: FloatArray  # (k + 1,) normalized eigenvalues, the zero one first
    vectors: FloatArray  # (n, k + 1)
    coefficients: FloatArray  # (k + 1, 3) spectral transform of the centred coordinates


@dataclass
class _Variant:
    dataset: str
    family: str
    parameter: float  # kept fraction of vertices (decimation) or number of flips
    mesh: TriMesh
    transfer: object | None  # sparse (n_variant, n_base) or None for the identity


def _coefficients(vectors: FloatArray, mass: object, mesh: TriMesh) -> FloatArray:
    X = np.asarray(mesh.vertices) - np.asarray(mesh.vertices).mean(axis=0)
    return vectors.T @ (mass @ X)


def _solve(mesh: TriMesh, name: str, k: int, rng: RngLike) -> tuple[FloatArray, FloatArray, object, float, float]:
    method, options = operator_spec(name)
    start = time.perf_counter()
    op = laplacian(mesh, method, **options)
    built = time.perf_counter()
    spec = eigs(op, k + 1, rng=rng)
    solved = time.perf_counter()
    return spec.eigenvalues * op.total_mass, spec.eigenvectors, op.mass, built - start, solved - built


def _relative_errors(values: FloatArray, reference: FloatArray) -> tuple[FloatArray, FloatArray]:
    """Signed and absolute relative errors of the non-zero eigenvalues (index 1..k)."""
    signed = (values[1:] - reference[1:]) / reference[1:]
    return signed, np.abs(signed)


def _group_energies(coefficients: FloatArray, groups: list[np.ndarray]) -> FloatArray:
    return np.array([float(np.linalg.norm(coefficients[g])) for g in groups])


def _decimation_targets(mesh: TriMesh, fractions: Sequence[float]) -> list[tuple[float, int]]:
    out = []
    for f in fractions:
        if not 0.0 < float(f) < 1.0:
            raise OptionError(f"decimation fractions must lie in (0, 1); got {f}")
        out.append((float(f), max(4, int(round(float(f) * mesh.n_vertices)))))
    return sorted(out, reverse=True)


def _flip_variants(name: str, mesh: TriMesh, flip_fractions: Sequence[float], rng: RngLike,
                   normal_threshold: float, min_angle: float, notes: list[str]) -> list[_Variant]:
    counts = sorted({max(1, int(round(float(f) * mesh.n_edges))) for f in flip_fractions})
    if not counts:
        return []
    try:
        meshes = random_edge_flips(mesh, counts[-1], rng=rng, normal_threshold=normal_threshold,
                                   min_angle=min_angle, snapshots=counts)
    except ConvergenceError as exc:
        possible = [c for c in counts if c <= exc.converged]
        notes.append(f"{name}: only {exc.converged} edge flips satisfy the constraints; "
                     f"flip counts above that ({[c for c in counts if c > exc.converged]}) were skipped.")
        if not possible:
            return []
        counts = possible
        try:
            meshes = random_edge_flips(mesh, counts[-1], rng=rng, normal_threshold=normal_threshold,
                                       min_angle=min_angle, snapshots=counts)
        except ConvergenceError:
            notes.append(f"{name}: a second sequence of {counts[-1]} flips failed too; no flip family.")
            return []
    if not isinstance(meshes, tuple):  # snapshots= makes random_edge_flips return one mesh per count
        raise TypeError(f"random_edge_flips returned {type(meshes).__name__}, expected a tuple of snapshots")
    return [_Variant(name, "flips", float(c), m, None) for c, m in zip(counts, meshes, strict=True)]


def _mean_by(rows: list[dict[str, object]], keys: Sequence[str], value: str) -> dict[tuple, float]:
    acc: dict[tuple, list[float]] = {}
    for r in rows:
        acc.setdefault(tuple(r[k] for k in keys), []).append(float(r[value]))  # type: ignore[arg-type]
    return {k: float(np.mean(v)) for k, v in acc.items()}


def robustness_study(
    meshes: Sequence[tuple[str, TriMesh]] | Mapping[str, TriMesh],
    *,
    operators: Sequence[str] = DEFAULT_OPERATORS,
    families: Sequence[str] = FAMILIES,
    fractions: Sequence[float] = (0.8, 0.6, 0.45, 0.3, 0.2),
    flip_fractions: Sequence[float] = (0.01, 0.03, 0.1, 0.2),
    k: int = 50,
    normal_threshold: float = 0.95,
    min_angle: float = 2.0,
    ellipsoid_axes: Sequence[float] = (1.59, 1.6, 1.61, 1.62, 1.63, 1.64, 1.65),
    ellipsoid_level: int = 4,
    ellipsoid_operator: str = "bary-cot",
    render: bool = True,
    rng: RngLike = 0,
    progress: ProgressCallback | None = None,
) -> StudyResult:
    """Eigenvalue and eigenfunction robustness of mesh Laplacians under decimation and edge flips.

    Parameters
    ----------
    meshes : sequence of (name, TriMesh) or mapping
        The input meshes, each closed or with boundary, manifold and oriented;
        each is the reference ("finest", "unflipped") of its families.
    operators : sequence of str
        Names from :data:`OPERATORS` (``kirchhoff``, ``tutte``, ``sym-cot``,
        ``bary-cot``, ``fem``, ``mixed-cot``) or any method of
        :func:`spmorph.laplacian` (with its default options).
    families : sequence of {"quadric", "random", "flips"}
    fractions : sequence of float
        Decimation targets as fractions of the input's vertex count, each
        decimated from the input (:func:`spmorph.geometry.decimate`).
    flip_fractions : sequence of float
        Edge-flip snapshots as fractions of the input's edge count, of one
        sequence of flips (:func:`spmorph.geometry.random_edge_flips`, with
        ``normal_threshold`` and ``min_angle``).
    k : int, default 50
        Non-zero eigenvalues compared (``k + 1`` eigenpairs are computed).
    ellipsoid_axes : sequence of float
        Major semi-axes of the ellipsoid family (other semi-axes 0.5 and 0.7,
        icosphere level ``ellipsoid_level``); its first and last members are
        matched to show order swaps.  Empty: no ellipsoid family.
    ellipsoid_operator : str
    render : bool
        Include the rendered ellipsoid eigenfunctions (a :class:`MeshFigure`).
    rng : int or Generator
        Seeds decimation, flips and the eigensolver (reproducible).
    progress : callable, optional
        ``progress(done, total, message)`` after each eigensolve.

    Returns
    -------
    StudyResult
        Tables ``eigenvalues`` (one row per mesh, operator and index),
        ``errors`` (summaries per mesh and operator), ``timings`` (seconds
        and triangle quality per mesh and operator), ``eigenvectors``
        (principal angles, swaps, sign flips, coefficient errors),
        ``claims`` (the paper's claims and our measurements), ``ellipsoid``
        and ``ellipsoid_matching``; figures (staircases, error contours,
        averages, edge-flip errors, timings, eigenfunction robustness, the
        ellipsoid swap); and a Markdown report.

    Notes
    -----
    The relative error of eigenvalue ``i`` is ``|λ̃_i − λ_i| / λ_i`` with
    both normalized by ``1ᵀ M 1`` of their own mesh, ``i = 1..k`` (the zero
    eigenvalue left out).  Eigenfunctions of the input mesh are carried to a
    decimated mesh by evaluating them at the closest point on the input
    surface of each coarse vertex (:func:`spmorph.spectral.transfer_matrix`:
    SciPy KD-tree on face centroids and exact point-triangle projection);
    flipped meshes share the input's vertices, so there the transfer is the
    identity.  Eigenspaces are index groups of near-degenerate input
    eigenvalues (relative gap below 1 %); principal angles are measured in
    the variant's mass inner product; the last group, which may continue
    past ``k``, is left out of the angle summaries.  The coefficient error
    compares the spectral transform ``Φᵀ M X`` of the centred vertex
    coordinates through the eigenspace energies ``‖X̂_g‖`` (basis-free).

    References
    ----------
    R. Dyer, H. Zhang and T. Möller, "An investigation of the spectral
    robustness of mesh Laplacians", Computers & Graphics 2007 (technical
    report SFU-CMPT TR 2006-17).

    Examples
    --------
    >>> from spmorph.geometry import shapes
    >>> result = robustness_study([("sphere", shapes.icosphere(2))], operators=("kirchhoff", "bary-cot"),
    ...                           families=("flips",), flip_fractions=(0.05,), k=8, ellipsoid_axes=())
    >>> errors = result.table("errors")
    >>> sorted(set(errors.columns["operator"]))
    ['bary-cot', 'kirchhoff']
    """
    items = list(meshes.items()) if isinstance(meshes, Mapping) else [(str(n), m) for n, m in meshes]
    if not items:
        raise OptionError("robustness_study needs at least one mesh")
    seen: dict[str, int] = {}
    for i, (name, mesh) in enumerate(items):  # distinct names: they key tables and figure files
        seen[name] = seen.get(name, 0) + 1
        if seen[name] > 1:
            items[i] = (f"{name}-{seen[name]}", mesh)
    for fam in families:
        check_choice("family", fam, FAMILIES)
    ops = list(dict.fromkeys(operators))
    if not ops:
        raise OptionError("robustness_study needs at least one operator")
    for op in ops:
        operator_spec(op)
    k = int(k)
    if k < 1:
        raise OptionError(f"k must be >= 1; got {k}")
    gen = np.random.default_rng(rng)
    notes: list[str] = []

    # -- the mesh families ---------------------------------------------------
    variants: list[_Variant] = []
    for name, mesh in items:
        if mesh.n_components != 1:
            raise MeshError(f"mesh {name!r} has {mesh.n_components} connected components; the study compares "
                            "non-zero eigenvalues of one connected surface (split it, or drop unused vertices "
                            "with spmorph.geometry.clean)")
        if mesh.n_vertices <= k + 2:
            raise OptionError(f"mesh {name!r} has {mesh.n_vertices} vertices; k = {k} needs more than {k + 2}")
        for fam in families:
            if fam == "flips":
                variants += _flip_variants(name, mesh, flip_fractions, gen, normal_threshold, min_angle, notes)
                continue
            for frac, target in _decimation_targets(mesh, fractions):
                if target <= k + 2:
                    notes.append(f"{name}: {fam} decimation to {target} vertices skipped (k = {k} needs more).")
                    continue
                try:
                    coarse = decimate(mesh, target, method=fam, rng=gen)  # type: ignore[arg-type]
                except (ConvergenceError, ValueError) as exc:
                    notes.append(f"{name}: {fam} decimation to {target} vertices failed ({exc}).")
                    continue
                variants.append(_Variant(name, fam, frac, coarse, transfer_matrix(mesh, coarse)))

    total = len(items) * len(ops) + len(variants) * len(ops) + (len(ellipsoid_axes) if ellipsoid_axes else 0)
    done = 0

    def tick(message: str) -> None:
        nonlocal done
        done += 1
        if progress is not None:
            progress(done, total, message)

    # -- solves ----------------------------------------------------------------
    eig_rows: list[tuple] = []
    error_rows: list[dict[str, object]] = []
    timing_rows: list[tuple] = []
    vector_rows: list[dict[str, object]] = []
    references: dict[tuple[str, str], _Reference] = {}
    staircase: dict[tuple[str, str, str], list[tuple[int, FloatArray]]] = {}

    def quality(mesh: TriMesh) -> tuple:
        q = mesh.quality
        return (q.min_angle, q.max_angle, q.mean_aspect_ratio, q.max_aspect_ratio, q.n_obtuse,
                q.n_obtuse / max(mesh.n_faces, 1))

    for name, mesh in items:
        for op in ops:
            lam, vec, mass, t_build, t_eigs = _solve(mesh, op, k, gen)
            references[(name, op)] = _Reference(lam, vec, _coefficients(vec, mass, mesh))
            timing_rows.append((name, "input", 1.0, mesh.n_vertices, mesh.n_faces, op, t_build, t_eigs,
                                t_build + t_eigs, *quality(mesh)))
            for i in range(1, k + 1):
                eig_rows.append((name, "input", 1.0, mesh.n_vertices, op, i, float(lam[i]), float(lam[i]), 0.0, 0.0))
            for fam in families:
                if fam != "flips":
                    staircase.setdefault((name, fam, op), []).append((mesh.n_vertices, lam[1:]))
            tick(f"{name}: {op} on the input mesh ({mesh.n_vertices} vertices)")

    for var in variants:
        for op in ops:
            ref = references[(var.dataset, op)]
            lam, vec, mass, t_build, t_eigs = _solve(var.mesh, op, k, gen)
            signed, err = _relative_errors(lam, ref.normalized)
            timing_rows.append((var.dataset, var.family, var.parameter, var.mesh.n_vertices, var.mesh.n_faces, op,
                                t_build, t_eigs, t_build + t_eigs, *quality(var.mesh)))
            for i in range(1, k + 1):
                eig_rows.append((var.dataset, var.family, var.parameter, var.mesh.n_vertices, op, i, float(lam[i]),
                                 float(ref.normalized[i]), float(err[i - 1]), float(signed[i - 1])))
            low, high = err[: min(10, k)], err[-min(10, k):]
            error_rows.append({"dataset": var.dataset, "family": var.family, "parameter": var.parameter,
                               "n_vertices": var.mesh.n_vertices, "operator": op,
                               "mean_error": float(err.mean()), "max_error": float(err.max()),
                               "mean_error_first10": float(low.mean()), "mean_error_last10": float(high.mean()),
                               "fraction_above": float(np.mean(signed > 0))})
            if var.family != "flips":
                staircase[(var.dataset, var.family, op)].append((var.mesh.n_vertices, lam[1:]))
            # eigenfunctions: the input's, carried onto this mesh, against this mesh's own
            ref_vec = ref.vectors if var.transfer is None else var.transfer @ ref.vectors  # type: ignore[operator]
            cmp = compare_eigenspaces(ref_vec[:, 1:], vec[:, 1:], ref.normalized[1:], mass=mass)
            full = [a for a, c in zip(cmp.angles, cmp.complete, strict=True) if c]
            angles = np.degrees(np.concatenate(full)) if full else np.zeros(1)
            maxima = np.degrees(cmp.max_angles[cmp.complete]) if cmp.complete.any() else np.zeros(1)
            match = match_eigenvectors(ref_vec[:, 1:], vec[:, 1:], mass=mass, eigenvalues=ref.normalized[1:])
            coeffs = _coefficients(vec, mass, var.mesh)[1:]
            groups = [g for g, c in zip(cmp.groups, cmp.complete, strict=True) if c] or cmp.groups
            e_ref, e_var = _group_energies(ref.coefficients[1:], groups), _group_energies(coeffs, groups)
            aligned = coeffs[match.permutation] * match.signs[:, None]  # reference order and signs
            singles = np.concatenate([g for g in groups if g.size == 1]) if any(g.size == 1 for g in groups) else None
            if singles is not None:
                num = np.linalg.norm(aligned[singles] - ref.coefficients[1:][singles])
                coef_err = float(num / max(np.linalg.norm(ref.coefficients[1:][singles]), 1e-300))
            else:
                coef_err = float("nan")
            vector_rows.append({
                "dataset": var.dataset, "family": var.family, "parameter": var.parameter,
                "n_vertices": var.mesh.n_vertices, "operator": op,
                "n_eigenspaces": len(groups), "mean_angle_deg": float(angles.mean()),
                "max_angle_deg": float(maxima.max()), "median_space_max_angle_deg": float(np.median(maxima)),
                "n_swaps": match.n_swaps, "n_sign_flips": match.n_sign_flips,
                "mean_overlap": float(match.overlaps.mean()),
                "energy_error": float(np.linalg.norm(e_var - e_ref) / max(np.linalg.norm(e_ref), 1e-300)),
                "coefficient_error": coef_err,
            })
            tick(f"{var.dataset}: {op} on {var.family} {var.parameter:g} ({var.mesh.n_vertices} vertices)")

    # -- ellipsoids ----------------------------------------------------------------
    ell_rows: list[tuple] = []
    ell_match_rows: list[tuple] = []
    ell_figures: list[object] = []
    ell_text = ""
    if ellipsoid_axes:
        axes = sorted(float(a) for a in ellipsoid_axes)
        ke = min(20, k)
        spectra = {}
        for a in axes:
            mesh = shapes.ellipsoid(a, 0.5, 0.7, level=ellipsoid_level)
            lam, vec, mass, _, _ = _solve(mesh, ellipsoid_operator, ke, gen)
            spectra[a] = (mesh, lam, vec, mass)
            ell_rows += [(a, ellipsoid_operator, i, float(lam[i])) for i in range(1, ke + 1)]
            tick(f"ellipsoid {a:g}, 0.5, 0.7: {ellipsoid_operator}")
        (m0, l0, v0, _), (m1, _, v1, M1) = spectra[axes[0]], spectra[axes[-1]]
        # same icosphere connectivity: the transfer is the identity (vertex i on both)
        match = match_eigenvectors(v0[:, 1:], v1[:, 1:], mass=M1, eigenvalues=l0[1:])
        for i in range(ke):
            ell_match_rows.append((i + 1, int(match.permutation[i]) + 1, float(match.overlaps[i]),
                                   bool(match.swapped[i]), float(match.signs[i])))
        swaps = [(i + 1, j + 1) for i, j in match.swaps()]
        # eight eigenvalues (all one axes can tell apart), around the first swap if there is one
        first_shown = max(1, min(ke - 7, swaps[0][0] - 3)) if swaps else 1
        series = tuple(Series(f"λ{subscript(i)}", np.array(axes), np.array([spectra[a][1][i] for a in axes]))
                       for i in range(first_shown, min(ke, first_shown + 7) + 1))
        ell_figures.append(LineFigure(
            "ellipsoid_eigenvalues", f"Ellipsoid (a, 0.5, 0.7), {ellipsoid_operator}: normalized eigenvalues",
            "major semi-axis a (length)", "λ · area (dimensionless)", series,
            caption=f"Eigenvalues {first_shown} to {min(ke, first_shown + 7)} of the ellipsoid family against its "
                    "major semi-axis (the other two fixed), each scaled by the area: curves that cross mark "
                    "eigenfunctions that change order as the shape changes.",
            tables=("ellipsoid",)))
        if swaps:
            i, j = swaps[0]
            if render:
                ell_figures.append(MeshFigure(
                    "ellipsoid_swap", f"Eigenfunctions {i} and {j} swap between a = {axes[0]:g} and {axes[-1]:g}",
                    (m0, m1), ((v0[:, i], v0[:, j]), (v1[:, i], v1[:, j])),
                    row_titles=(f"a = {axes[0]:g}", f"a = {axes[-1]:g}"),
                    cell_titles=tuple((mode_label(i, float(sp[1][i]), digits=3), mode_label(j, float(sp[1][j]), digits=3))
                                      for sp in (spectra[axes[0]], spectra[axes[-1]])),
                    render_options={"colormap": "coolwarm"}, normalize=True,
                    colorbar_label="φ / max|φ| in each panel",
                    caption=f"Eigenfunctions {i} and {j} of the shortest (top) and the longest (bottom) ellipsoid of "
                            "the family, on the same vertices: the pattern of the left column at the top is the "
                            "pattern of the right column at the bottom, so the two changed order (each panel scaled "
                            "to its own largest |φ|; the labels give the area-normalized eigenvalues).",
                    tables=("ellipsoid_matching",)))
            ell_text = (f"Matching the first {ke} eigenfunctions of a = {axes[0]:g} to those of a = {axes[-1]:g} "
                        f"(same vertices, so no transfer) finds the order swaps {swaps}: eigenfunction {i} of "
                        f"the first ellipsoid is eigenfunction {match.permutation[i - 1] + 1} of the second "
                        f"(overlap {match.overlaps[i - 1]:.3f}).")
        else:
            ell_text = (f"Matching the first {ke} eigenfunctions of a = {axes[0]:g} to those of a = {axes[-1]:g} "
                        "finds no order swap at this resolution.")

    # -- tables ---------------------------------------------------------------------
    header_v = ("dataset", "family", "parameter", "n_vertices", "operator")
    tables = [
        Table.from_rows("eigenvalues", header_v + ("index", "eigenvalue", "reference", "relative_error",
                                                   "signed_error"), eig_rows,
                        "One normalized eigenvalue (λ·1ᵀM1) of one mesh and operator, with the input mesh's."),
        Table.from_rows("errors", header_v + ("mean_error", "max_error", "mean_error_first10", "mean_error_last10",
                                              "fraction_above"),
                        [tuple(r.values()) for r in error_rows],
                        "Relative eigenvalue errors of one mesh and operator against the input mesh (indices 1..k)."),
        Table.from_rows("timings", ("dataset", "family", "parameter", "n_vertices", "n_faces", "operator",
                                    "build_seconds", "eigs_seconds", "seconds", "min_angle", "max_angle",
                                    "mean_aspect_ratio", "max_aspect_ratio", "n_obtuse", "obtuse_fraction"),
                        timing_rows, f"Seconds to assemble and to compute {k + 1} eigenpairs, "
                                     "with the mesh's triangle quality (angles in degrees)."),
        Table.from_rows("eigenvectors", header_v + tuple(vector_rows[0].keys())[5:] if vector_rows else header_v,
                        [tuple(r.values()) for r in vector_rows],
                        "Eigenfunction robustness of one mesh and operator against the input mesh."),
    ]
    if ell_rows:
        tables.append(Table.from_rows("ellipsoid", ("a", "operator", "index", "eigenvalue"), ell_rows,
                                      "Normalized eigenvalues of the ellipsoid (a, 0.5, 0.7)."))
        tables.append(Table.from_rows("ellipsoid_matching", ("index", "matched_index", "overlap", "swapped", "sign"),
                                      ell_match_rows, "Eigenfunction i of the first ellipsoid matched in the last."))

    # -- figures ----------------------------------------------------------------------
    figures: list[object] = []
    names = [n for n, _ in items]
    first = names[0]
    decimation = [f for f in families if f != "flips"]
    for fam in decimation:
        for op in ops:
            curves = sorted(staircase.get((first, fam, op), []))
            if len(curves) >= 2:
                figures.append(LineFigure(
                    f"staircase_{first}_{fam}_{op}", f"{first}, {fam} decimation: {op} eigenvalues",
                    "eigenvalue index", "normalized eigenvalue λ · 1ᵀM1 (dimensionless)",
                    tuple(Series(f"{nv} vertices", np.arange(1, k + 1), lam, marker="", drawstyle="steps-mid")
                          for nv, lam in curves),
                    caption=f"The first {k} non-zero eigenvalues of the {op} operator on {first} and its {fam} "
                            "decimations, each scaled by its mesh's total mass, as staircases (one step per "
                            "eigenvalue): where the curves of the coarser meshes leave the input's, decimation has "
                            "changed the spectrum.",
                    tables=("eigenvalues",)))
        for dataset, op in ((d, o) for d in names for o in ops):
            rows = sorted({(int(r["n_vertices"]), r["parameter"]) for r in error_rows  # type: ignore[call-overload]
                           if r["dataset"] == dataset and r["family"] == fam and r["operator"] == op})
            if len(rows) >= 2:
                Z = np.array([[e for (d, f, p, nv, o, i, lam, ref, e, s) in eig_rows
                               if d == dataset and f == fam and p == par and o == op] for _, par in rows])
                nvs = np.array([nv for nv, _ in rows], dtype=float)
                if np.all(np.diff(nvs) > 0):
                    figures.append(ContourFigure(
                        f"contour_{dataset}_{fam}_{op}", f"{dataset}, {fam} decimation: {op} relative error",
                        np.arange(1, k + 1, dtype=float), nvs, Z, levels=contour_levels(),
                        xlabel="eigenvalue index", ylabel="vertices of the decimated mesh",
                        colorbar_label="relative error |λ/λ_input − 1| (dimensionless)",
                        yscale="linear", scale="linear",
                        caption=f"Relative error of each normalized eigenvalue of {op} on the {fam} decimations of "
                                f"{dataset} against the input mesh, over eigenvalue index (x) and the decimated "
                                "mesh's vertex count (y), on the paper's fixed levels 0 to 0.1: dark is close to "
                                "the input, and errors above 0.1 take the top colour.",
                        tables=("eigenvalues",)))
        avg = _mean_by([r for r in error_rows if r["family"] == fam], ("operator", "parameter"), "mean_error")
        if avg:
            figures.append(LineFigure(
                f"average_errors_{fam}", f"{fam} decimation: mean relative error, averaged over {len(names)} meshes",
                "fraction of vertices kept (dimensionless)", "mean relative eigenvalue error, indices 1..k",
                tuple(Series(op, np.array(sorted(p for (o, p) in avg if o == op)),
                             np.array([avg[(op, p)] for p in sorted(p for (o, p) in avg if o == op)]))
                      for op in ops if any(o == op for o, _ in avg)), logy=True,
                caption=f"Each operator's relative eigenvalue error against the input mesh, averaged over the first "
                        f"{k} eigenvalues and over the meshes, against how many vertices the {fam} decimation "
                        "kept (1 = the input): lower curves are more robust.",
                tables=("errors",)))
            by_index = {}
            for op in ops:
                sel = [e for (d, f, p, nv, o, i, lam, ref, e, s) in eig_rows if f == fam and o == op]
                if sel:
                    by_index[op] = np.asarray(sel).reshape(-1, k).mean(axis=0)
            figures.append(LineFigure(
                f"average_errors_by_index_{fam}", f"{fam} decimation: relative error by index, mean over meshes "
                "and resolutions", "eigenvalue index", "relative eigenvalue error (dimensionless)",
                tuple(Series(op, np.arange(1, k + 1), v, marker="") for op, v in by_index.items()), logy=True,
                caption=f"Each operator's relative eigenvalue error after {fam} decimation, averaged over meshes "
                        "and decimation levels, by eigenvalue index: higher eigenvalues (finer patterns) suffer "
                        "more from coarsening.",
                tables=("eigenvalues",)))
    if "flips" in families:
        flips_avg: dict[str, list[tuple[float, float]]] = {}
        for op in ops:
            pts = {}
            for name, mesh in items:
                for r in error_rows:
                    if r["family"] == "flips" and r["operator"] == op and r["dataset"] == name:
                        pts.setdefault(float(r["parameter"]) / mesh.n_edges * 100, []).append(float(r["mean_error"]))  # type: ignore[arg-type]
            flips_avg[op] = sorted((p, float(np.mean(v))) for p, v in pts.items())
        if any(flips_avg.values()):
            figures.append(LineFigure(
                "flip_errors", "Edge flips: mean relative eigenvalue error", "edges flipped (% of all edges)",
                "mean relative eigenvalue error, indices 1..k",
                tuple(Series(op, np.array([p for p, _ in v]), np.array([e for _, e in v]))
                      for op, v in flips_avg.items() if v), logy=True,
                caption=f"Each operator's relative eigenvalue error (first {k}, averaged over the meshes) after "
                        "flipping a share of the edges at random on the same vertices: an operator that depends "
                        "only on the geometry, not on the connectivity, stays low.",
                tables=("errors",)))
        compare_ops = [op for op in ("bary-cot", "kirchhoff") if op in ops]
        series = []
        for name, _ in items:
            most = max((r["parameter"] for r in error_rows if r["family"] == "flips" and r["dataset"] == name),
                       default=None)
            if most is None:
                continue
            for op in compare_ops:
                e = [e for (d, f, p, nv, o, i, lam, ref, e, s) in eig_rows
                     if d == name and f == "flips" and p == most and o == op]
                series.append(Series(f"{name}, {op} ({int(most)} flips)", np.arange(1, k + 1), np.asarray(e),
                                     marker="", linestyle="-" if op == "bary-cot" else "--"))
        if series:
            figures.append(LineFigure(
                "flip_errors_by_index", "Edge flips: bary-cot vs Kirchhoff by index", "eigenvalue index",
                "relative eigenvalue error (dimensionless)", tuple(series), logy=True,
                caption="Relative error of each eigenvalue after the most edge flips, for the geometric bary-cot "
                        "operator (solid) and the combinatorial Kirchhoff graph Laplacian (dashed), per mesh.",
                tables=("eigenvalues",)))
    inputs_t = [r for r in timing_rows if r[1] == "input"]
    figures.append(BarFigure("timings", f"Seconds for {k + 1} eigenpairs on the input meshes", tuple(ops),
                             {name: [next(r[8] for r in inputs_t if r[0] == name and r[5] == op) for op in ops]
                              for name in names}, ylabel="seconds (assembly + eigensolver)", xlabel="operator",
                             caption=f"Wall-clock seconds to assemble each operator and compute {k + 1} eigenpairs "
                                     "on each input mesh (one colour per mesh), on the machine that ran the study.",
                             tables=("timings",)))
    for fam in families:
        for metric, label in (("median_space_max_angle_deg", "median over eigenspaces of the largest angle (°)"),
                              ("energy_error", "relative error of the coordinates' eigenspace energies (dimensionless)")):
            avg = _mean_by([r for r in vector_rows if r["family"] == fam], ("operator", "parameter"), metric)
            if avg:
                xs = {op: sorted(p for (o, p) in avg if o == op) for op in ops}
                figures.append(LineFigure(
                    f"eigenvectors_{metric.split('_')[0]}_{fam}", f"{fam}: {label}",
                    "fraction of vertices kept (dimensionless)" if fam != "flips" else "number of edges flipped", label,
                    tuple(Series(op, np.array(xs[op]), np.array([avg[(op, p)] for p in xs[op]]))
                          for op in ops if xs[op]), logy=metric == "energy_error",
                    caption=f"Eigenfunction robustness under {fam}: the {label}, averaged over the meshes, "
                            "against the input mesh's eigenfunctions; lower is more robust.",
                    tables=("eigenvectors",)))
    figures += ell_figures

    # -- the paper's claims ---------------------------------------------------------------
    claims = _claims(error_rows, eig_rows, ops, families)
    tables.append(Table.from_rows("claims", ("claim", "measurement", "agrees"), claims,
                                  "A claim of Dyer et al. (2007) and what this run measured."))
    report = _report(items, ops, families, k, tables, figures, claims, notes, ell_text, vector_rows, timing_rows,
                     normal_threshold, min_angle)
    parameters = {"meshes": {n: {"vertices": m.n_vertices, "faces": m.n_faces} for n, m in items},
                  "operators": ops, "families": list(families), "fractions": list(fractions),
                  "flip_fractions": list(flip_fractions), "k": k, "normal_threshold": normal_threshold,
                  "min_angle": min_angle, "ellipsoid_axes": list(ellipsoid_axes), "ellipsoid_level": ellipsoid_level,
                  "ellipsoid_operator": ellipsoid_operator, "rng": rng if isinstance(rng, int) else None}
    return StudyResult("robustness", tuple(tables), tuple(figures), report, parameters)  # type: ignore[arg-type]


def _claims(error_rows: list[dict[str, object]], eig_rows: list[tuple], ops: list[str],
            families: Sequence[str]) -> list[tuple[str, str, str]]:
    out: list[tuple[str, str, str]] = []
    dec = [r for r in error_rows if r["family"] != "flips"]
    if dec:
        mean = _mean_by(dec, ("operator",), "mean_error")
        ranking = sorted(mean, key=mean.get)  # type: ignore[arg-type]
        paper = [o for o in ranking if o[0] in PAPER_OPERATORS]
        text = ", ".join(f"{o[0]} {mean[o]:.2e}" for o in ranking)
        verdict = ("n/a (bary-cot not run)" if "bary-cot" not in ops
                   else ("yes" if paper and paper[0][0] == "bary-cot" else "no"))
        if verdict == "yes" and ranking[0][0] != "bary-cot":
            verdict = f"yes among the paper's five ({ranking[0][0]}, not in the paper, is lower still)"
        out.append(("bary-cot is the most robust of the five under decimation", f"mean relative error over meshes, "
                    f"resolutions and indices: {text}", verdict))
    if "kirchhoff" in ops and dec:
        kd = [r for r in dec if r["operator"] == "kirchhoff"]
        lo = float(np.mean([r["mean_error_first10"] for r in kd]))  # type: ignore[misc]
        hi = float(np.mean([r["mean_error_last10"] for r in kd]))  # type: ignore[misc]
        others = [r for r in dec if r["operator"] != "kirchhoff"]
        lo_o = float(np.mean([r["mean_error_first10"] for r in others])) if others else float("nan")  # type: ignore[misc]
        out.append(("Kirchhoff's errors are largest at low indices",
                    f"Kirchhoff mean error at indices 1-10: {lo:.2e}, at the last 10: {hi:.2e} "
                    f"(other operators at 1-10: {lo_o:.2e})", "yes" if lo > hi else "no"))
    for op, side, word in (("fem", "above", 1), ("bary-cot", "below", -1)):
        if op in ops and dec:
            s = np.array([r[9] for r in eig_rows if r[1] not in ("flips", "input") and r[4] == op])
            frac = float(np.mean(s > 0)) if word > 0 else float(np.mean(s < 0))
            out.append((f"{op} eigenvalues of decimated meshes lie {side} the fine-mesh ones",
                        f"{frac:.0%} of (mesh, resolution, index) lie {side}", "yes" if frac > 0.5 else "no"))
    flips = [r for r in error_rows if r["family"] == "flips"]
    if flips and "kirchhoff" in ops and "bary-cot" in ops:
        mean = _mean_by(flips, ("dataset", "parameter", "operator"), "mean_error")
        ratios = [mean[(d, p, "kirchhoff")] / mean[(d, p, "bary-cot")] for (d, p, o) in mean if o == "kirchhoff"
                  and mean.get((d, p, "bary-cot"), 0) > 0]
        if ratios:
            med = float(np.median(ratios))
            out.append(("under edge flips, Kirchhoff's errors are an order of magnitude above bary-cot's",
                        f"Kirchhoff / bary-cot mean error ratio: median {med:.1f} (range {min(ratios):.1f}-"
                        f"{max(ratios):.1f}) over meshes and flip counts",
                        "yes" if round(math.log10(med)) >= 1 else "no"))
    return out


def _report(items, ops, families, k, tables, figures, claims, notes, ell_text, vector_rows, timing_rows,  # noqa: ANN001, ANN202
            normal_threshold, min_angle):
    fig_names = {f.name for f in figures}  # type: ignore[attr-defined]
    lines = ["# Spectral robustness of mesh Laplacians", "",
             "A rerun of R. Dyer, H. Zhang and T. Möller, *An investigation of the spectral robustness of mesh "
             "Laplacians* (Computers & Graphics 2007), and more: eigenfunctions, eigenspaces and coefficients.", "",
             "Meshes: " + ", ".join(f"{n} ({m.n_vertices} vertices, {m.n_faces} faces)" for n, m in items) + ".",
             f"Operators: {', '.join(ops)}. Families: {', '.join(families)}. First k = {k} non-zero eigenvalues, "
             "normalized by 1ᵀM1 (area; vertex count for kirchhoff and sym-cot; degree sum for tutte), relative error against the input "
             f"mesh. Edge flips: normal dot product > {normal_threshold}, new angles ≥ {min_angle}°, each vertex "
             "pair flipped or created once.", ""]
    lines += ["## The paper's claims", "", markdown_table(("claim", "our measurement", "agrees"), claims), ""]
    lines += ["## Eigenvalues", ""]
    for name in sorted(fig_names):
        if name.startswith(("staircase_", "contour_", "average_errors")):
            lines.append(f"![{name}]({name}.png)")
    lines += ["", "Contour levels are 0 … 0.1 every 0.01 on a linear colour scale (the paper's); errors above "
              "0.1 take the colour above the last level.", ""]
    err = tables[1]
    summary = {}
    for r in err.rows():
        summary.setdefault((r[1], r[4]), []).append(r[5])
    lines += [markdown_table(("family", "operator", "mean relative error (all meshes, levels)"),
                             [(f, o, float(np.mean(v))) for (f, o), v in sorted(summary.items())]), ""]
    if "flips" in families:
        lines += ["## Edge flips", "", "![flip_errors](flip_errors.png)", ""]
        if "flip_errors_by_index" in fig_names:
            lines += ["![flip_errors_by_index](flip_errors_by_index.png)", ""]
    lines += ["## Timings and triangle quality", "",
              f"Seconds to assemble each operator and compute {k + 1} eigenpairs with `spmorph.eigs` "
              "(shift-invert Lanczos on a sparse Cholesky factorization); the paper reports 20 s to 11 hours "
              "for 6,000-20,000 vertices, slowest for cotan operators on meshes with thin triangles.", "",
              "![timings](timings.png)", ""]
    rows = [(r[0], r[1], f"{r[2]:g}" if r[1] != "flips" else f"{int(r[2])} flips", r[3], r[5], r[8], r[9], r[12])
            for r in timing_rows]
    slow = sorted(rows, key=lambda r: -r[5])[:8]
    lines += ["Slowest solves:", "", markdown_table(("dataset", "family", "parameter", "vertices", "operator",
                                                      "seconds", "min angle (°)", "max aspect ratio"), slow), ""]
    lines += ["## Eigenfunctions (beyond the paper)", "",
              "Input-mesh eigenfunctions are carried to each mesh (identity after flips; closest point on the "
              "input surface with barycentric interpolation after decimation) and compared with that mesh's own: "
              "principal angles between eigenspaces (groups of eigenvalues within 1 %), a Hungarian matching "
              "that counts order swaps (a match outside the eigenspace) and sign flips, and the relative error "
              "of the coordinates' spectral coefficients (eigenspace energies ‖X̂_g‖, basis-free).", ""]
    for name in sorted(fig_names):
        if name.startswith("eigenvectors_"):
            lines.append(f"![{name}]({name}.png)")
    vsum: dict[tuple[str, str], list[dict]] = {}
    for r in vector_rows:
        vsum.setdefault((r["family"], r["operator"]), []).append(r)
    lines += ["", markdown_table(("family", "operator", "median largest angle (°)", "swaps per mesh",
                                  "energy error"),
                                 [(f, o, float(np.mean([x["median_space_max_angle_deg"] for x in v])),
                                   float(np.mean([x["n_swaps"] for x in v])),
                                   float(np.mean([x["energy_error"] for x in v]))) for (f, o), v in sorted(vsum.items())]),
              ""]
    if ell_text:
        lines += ["## Ellipsoids: an order swap", "", ell_text, "", "![ellipsoid_eigenvalues](ellipsoid_eigenvalues.png)"]
        if "ellipsoid_swap" in fig_names:
            lines.append("![ellipsoid_swap](ellipsoid_swap.png)")
        lines.append("")
    if notes:
        lines += ["## Notes", ""] + [f"- {n}" for n in notes] + [""]
    lines += ["Tables: " + ", ".join(f"`{t.name}.csv`" for t in tables) + "."]
    return "\n".join(lines)
