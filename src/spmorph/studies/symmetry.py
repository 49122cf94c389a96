"""The symmetry study: a symmetric face template made asymmetric step by step, seen through its spectrum.

Reproduces the second study of the SP-MORPH report: build a perfectly
symmetric template (a face averaged with its mirror image), enlarge one side
by ``p`` % (:func:`spmorph.geometry.controlled_asymmetry`), and follow the
first non-zero eigenfunctions of the Laplace–Beltrami operator: the grid of
figure 9 (|u|^(1/4) with the nodal lines), the eigenvalue shifts, the
symmetry score of each eigenfunction, the order swaps between
near-degenerate eigenvalues, the spectral asymmetry index and the classical
per-vertex asymmetry beside it.
"""

from __future__ import annotations

import time
from collections.abc import Sequence

import numpy as np

from .._typing import ProgressCallback
from ..applications.symmetry import (
    DEFAULT_K,
    GUARD,
    asymmetry_baseline,
    spectral_asymmetry_index,
    symmetry_scores,
    track_eigenfunctions,
)
from ..errors import MeshError, OptionError
from ..geometry import TriMesh
from ..geometry.symmetry import (
    controlled_asymmetry,
    midsagittal_plane,
    mirror_correspondence,
    symmetric_resample,
    symmetric_template,
)
from ..operators import laplacian
from ..spectral import eigs
from .results import (
    BarFigure,
    LineFigure,
    MeshFigure,
    Series,
    StudyResult,
    Table,
    markdown_table,
    mode_label,
    subscript,
)

__all__ = ["symmetry_study", "DEFAULT_LEVELS"]

#: The report's asymmetry levels, percent.
DEFAULT_LEVELS: tuple[float, ...] = (0.0, 2.0, 6.0, 12.0, 20.0)


def _pct(p: float) -> str:
    return f"{p:g} %"


def symmetry_study(
    face: TriMesh,
    *,
    face_name: str = "face",
    levels: Sequence[float] = DEFAULT_LEVELS,
    k: int = DEFAULT_K,
    operator: str = "cotan",
    operator_options: dict[str, object] | None = None,
    correspondence: str = "closest",
    side: int = 1,
    transition: float | None = None,
    camera: str = "front",
    cell_size: tuple[int, int] = (220, 220),
    progress: ProgressCallback | None = None,
) -> StudyResult:
    """Run the symmetry study on one face.

    Parameters
    ----------
    face : TriMesh
        A face (disk-like, roughly symmetric); its template is
        ``(face + mirror(face)) / 2`` under the ``correspondence``.
    face_name : str
        For the report.
    levels : sequence of float
        Asymmetry levels ``p`` in percent; the first should be 0 (the
        template itself), and shifts are relative to the first.
    k : int
        Non-zero eigenfunctions shown, scored and in the index.
    operator, operator_options
        The Laplace–Beltrami discretization (default cotangent with the mixed
        mass; ``"heat"`` where registered).
    correspondence : {"closest", "lscm", "resample"}
        How the face's vertices are paired with their mirror images to build
        the template; ``"resample"`` first resamples the face on a grid that
        is symmetric in its LSCM parameter domain
        (:func:`~spmorph.geometry.symmetric_resample`, the report's
        homologous symmetric samples), so that the template is symmetric in
        its triangulation whatever the scan's.
    side, transition
        Of :func:`~spmorph.geometry.controlled_asymmetry`.
    camera, cell_size
        Of the eigenfunction grid.
    progress : callable, optional
        ``progress(done, total, message)``.

    Returns
    -------
    StudyResult
        Tables ``summary``, ``eigenvalues``, ``scores``, ``tracking``,
        ``swaps``; figures ``eigenfunctions`` (figure 9), ``eigenvalue_shifts``,
        ``asymmetry_index``, ``baseline``, ``scores``; a Markdown report.

    Examples
    --------
    >>> from spmorph.geometry import synthetic_face
    >>> r = symmetry_study(synthetic_face(8), levels=(0, 10), k=4)
    >>> bool(r.table("summary").column("spectral_asymmetry_index")[0] < 1e-12)
    True
    """
    levels = [float(p) for p in levels]
    if not levels:
        raise OptionError("give at least one asymmetry level")
    if levels[0] != 0.0:
        raise OptionError(f"the first level must be 0 (the symmetric template); got {levels}")
    start = time.perf_counter()
    total = 2 + len(levels)
    step = 0

    def tick(message: str) -> None:
        nonlocal step
        step += 1
        if progress is not None:
            progress(step, total, message)

    # -- the symmetric template ---------------------------------------------------------------------
    plane = midsagittal_plane(face)
    if correspondence == "resample":
        face, mirror = symmetric_resample(face, plane)
        face_name = f"{face_name}, resampled on a symmetric LSCM grid ({face.n_vertices} vertices)"
    else:
        mirror = mirror_correspondence(face, plane, method=correspondence)  # type: ignore[arg-type]
    try:
        template = symmetric_template(face, mirror, plane, connectivity="mirror")
        connectivity = "mirrored"
    except (OptionError, MeshError):
        template = symmetric_template(face, mirror, plane, connectivity="keep")
        connectivity = "kept (the mirror map is not a vertex involution)"
    if mirror.is_involution:
        template_mirror = mirror_correspondence(template, plane, method="dense", partner=mirror.partner)
    else:
        template_mirror = mirror_correspondence(template, plane, method="closest")
    tick(f"template of {face_name}: {template.n_vertices} vertices, plane residual {plane.residual:.2e}")

    # -- each asymmetry level -------------------------------------------------------------------------
    options = dict(operator_options or {})
    if operator == "cotan":
        options.setdefault("mass", "mixed")
    n_eigs = min(template.n_vertices - 1, k + template.n_components + GUARD)
    meshes, spectra, scores, indices, baselines, seconds = [], [], [], [], [], []
    for p in levels:
        t0 = time.perf_counter()
        mesh = controlled_asymmetry(template, plane, p, side=side, transition=transition)  # type: ignore[arg-type]
        spec = eigs(laplacian(mesh, operator, **options), k=n_eigs)
        scores.append(symmetry_scores(spec, template_mirror, k=k))
        indices.append(spectral_asymmetry_index(spec, template_mirror, k=k))
        baselines.append(asymmetry_baseline(mesh, template_mirror, plane))
        seconds.append(time.perf_counter() - t0)
        meshes.append(mesh)
        spectra.append(spec)
        tick(f"asymmetry {_pct(p)}: index {indices[-1]:.3e}")
    tracking = track_eigenfunctions(spectra, k=k)
    tick("matched eigenfunctions across levels")

    # -- tables ---------------------------------------------------------------------------------------
    nz = [np.flatnonzero(s.nonzero) for s in spectra]
    lam = np.array([s.eigenvalues[i[:k]] for s, i in zip(spectra, nz, strict=True)])  # (levels, k)
    lam_all = [s.eigenvalues[i] for s, i in zip(spectra, nz, strict=True)]
    matched = np.array([lam_all[li][tracking.order[li]] for li in range(len(levels))])
    summary = Table.from_rows(
        "summary",
        ["level_percent", "spectral_asymmetry_index", "baseline_rms", "baseline_mean", "baseline_max", "seconds"],
        [(p, indices[i], baselines[i].rms, baselines[i].mean, baselines[i].max, seconds[i]) for i, p in enumerate(levels)],
        "one row per asymmetry level: the spectral asymmetry index (mean sin² of the principal angles between the "
        "first K eigenfunctions and their mirror images) and the classical per-vertex asymmetry (Claes et al. 2011), "
        "in mesh units",
    )
    eig_rows = []
    for li, p in enumerate(levels):
        for i in range(k):
            eig_rows.append((p, i + 1, float(lam[li, i]), float(lam[li, i] / lam[0, i] - 1.0),
                             int(tracking.order[li, i]) + 1, float(matched[li, i] / lam[0, i] - 1.0)))
    eigenvalues = Table.from_rows(
        "eigenvalues",
        ["level_percent", "index", "eigenvalue", "relative_shift", "matched_index", "matched_relative_shift"],
        eig_rows,
        "eigenvalue `index` (1 = first non-zero) at each level; relative_shift against the same index at level 0; "
        "matched_* follow the eigenfunction that is mode `index` at level 0",
    )
    score_table = Table.from_rows(
        "scores", ["level_percent", "index", "score"],
        [(p, i + 1, float(scores[li][i])) for li, p in enumerate(levels) for i in range(k)],
        "symmetry score of eigenfunction `index`: the M-weighted correlation of u with u ∘ mirror (+1 symmetric, "
        "−1 antisymmetric)",
    )
    track_table = Table.from_rows(
        "tracking", ["level_percent", "reference_index", "index", "sign", "overlap"],
        [(p, i + 1, int(tracking.order[li, i]) + 1, int(tracking.signs[li, i]), float(tracking.overlaps[li, i]))
         for li, p in enumerate(levels) for i in range(k)],
        "where mode `reference_index` of level 0 is at each level (|M-overlap| with the previous level's match)",
    )
    swap_table = Table.from_rows(
        "swaps", ["level_percent", "first", "second"],
        [(levels[s.level], s.first + 1, s.second + 1) for s in tracking.swaps],
        "pairs of eigenfunctions that changed places between the previous level and this one",
    )

    # -- figures --------------------------------------------------------------------------------------
    fields = tuple(
        tuple(spectra[li].eigenvectors[:, nz[li][i]] for li in range(len(levels))) for i in range(k)
    )
    grid = MeshFigure(
        "eigenfunctions", f"First {k} non-zero eigenfunctions against asymmetry ({face_name})",
        (template,), fields,
        row_titles=tuple(mode_label(i + 1) for i in range(k)), col_titles=tuple(_pct(p) for p in levels),
        cell_size=cell_size, normalize=True, colorbar_label="|φ / max|φ||^(1/4) in each panel",
        render_options={"display": "quarter-root", "nodal": True, "line_color": "darkblue", "camera": camera},
        caption="The display |u|^(1/4) (the report's figure 9: it flattens the field away from zero so the nodal "
        "lines, in dark blue, stand out, and a mode and its negative look alike); rows are eigenfunction indices, "
        "columns asymmetry levels. Every column is drawn on the symmetric template (the fields are per vertex, "
        "and the vertices correspond), so a change along a row is the eigenfunction changing, not the shape.",
        tables=("tracking",),
    )
    x = np.array(levels)
    per_panel = 7
    shifts = LineFigure(
        "eigenvalue_shifts", "Eigenvalue shifts against asymmetry", "asymmetry p (%)",
        "λᵢ(p) / λᵢ(0) − 1 (%)",
        tuple(Series(f"λ{subscript(i + 1)}", x, 100.0 * (matched[:, i] / lam[0, i] - 1.0),
                     panel="" if k <= 8 else f"λ{subscript(per_panel * (i // per_panel) + 1)}–"
                                             f"λ{subscript(min(k, per_panel * (i // per_panel + 1)))}")
              for i in range(k)),
        caption="How far each eigenvalue moves from its symmetric value as one side of the face grows by p %; "
        "each curve follows one eigenfunction across levels (matched by M-overlap, so a swap of order does not "
        "break a curve).",
        tables=("eigenvalues", "tracking"),
    )
    index_fig = LineFigure("asymmetry_index", "Spectral asymmetry index against asymmetry", "asymmetry p (%)",
                           f"spectral asymmetry index, K = {k} (dimensionless)",
                           (Series("spectral index", x, np.array(indices)),),
                           caption=f"The spectral asymmetry index over the first {k} eigenfunctions at each "
                                   "asymmetry level: 0 for a perfectly symmetric face, growing with the asymmetry.",
                           tables=("summary",))
    base_fig = LineFigure("baseline", "Classical per-vertex asymmetry (Claes et al. 2011)", "asymmetry p (%)",
                          "distance to the mirrored face (mesh units)",
                          (Series("RMS", x, np.array([b.rms for b in baselines])),
                           Series("max", x, np.array([b.max for b in baselines]))),
                          caption="The classical measure beside the spectral one: the area-weighted RMS and the "
                                  "largest distance between each vertex and its mirror image's partner, at each "
                                  "asymmetry level.",
                          tables=("summary",))
    score_fig = BarFigure("scores", "Symmetry score per eigenfunction", tuple(mode_label(i + 1) for i in range(k)),
                          {_pct(p): [float(v) for v in scores[li]] for li, p in enumerate(levels)},
                          ylabel="corr(u, u ∘ mirror) (dimensionless, −1 to 1)", xlabel="eigenfunction",
                          caption="How symmetric each eigenfunction is at each asymmetry level (one colour per "
                                  "level): +1 symmetric, −1 antisymmetric about the mid-sagittal plane; bars "
                                  "shrinking towards 0 mean the asymmetry mixes the two kinds.",
                          tables=("scores",))

    # -- report ---------------------------------------------------------------------------------------
    swaps_text = ", ".join(f"φ{s.first + 1}↔φ{s.second + 1} at {_pct(levels[s.level])}" for s in tracking.swaps) or "none"
    monotone = bool(np.all(np.diff(indices) > 0))
    report = "\n\n".join([
        f"# Symmetry study: {face_name}",
        f"Template: {face_name} ({face.n_vertices} vertices) averaged with its mirror image across the estimated "
        f"mid-sagittal plane (normal {np.round(plane.normal, 4).tolist()}, offset {plane.offset:.4g}, trimmed RMS "
        f"residual {plane.residual:.3g}); correspondence `{correspondence}`; faces {connectivity}. "
        f"Operator `{operator}` {options}; side {side} enlarged by p % with a smootherstep transition "
        f"across the midline.",
        "## Asymmetry measures\n\n" + markdown_table(
            ["p (%)", "spectral index", "baseline RMS", "baseline max", "seconds"],
            [(_pct(p), indices[i], baselines[i].rms, baselines[i].max, seconds[i]) for i, p in enumerate(levels)],
        ) + f"\n\nThe spectral index {'increases strictly' if monotone else 'does NOT increase strictly'} with p. "
        "![index](asymmetry_index.png) ![baseline](baseline.png)",
        f"## Eigenfunctions (figure 9)\n\n![eigenfunctions](eigenfunctions.png)\n\n{grid.caption}",
        f"## Order swaps\n\nDetected by matching eigenfunctions across consecutive levels: {swaps_text} "
        "(`swaps.csv`, `tracking.csv`).",
        "## Eigenvalues and scores\n\n![shifts](eigenvalue_shifts.png) ![scores](scores.png)\n\n" + markdown_table(
            ["index", *(_pct(p) for p in levels)],
            [(f"φ{i + 1}", *(float(scores[li][i]) for li in range(len(levels)))) for i in range(k)],
            floats=".3f",
        ),
        f"Tables: `summary.csv`, `eigenvalues.csv`, `scores.csv`, `tracking.csv`, `swaps.csv`. "
        f"Total time {time.perf_counter() - start:.1f} s (without the figures).",
    ])
    params = {"face": face_name, "n_vertices": template.n_vertices, "levels": levels, "k": k, "operator": operator,
              "operator_options": options, "correspondence": correspondence, "side": side, "transition": transition}
    return StudyResult("symmetry", (summary, eigenvalues, score_table, track_table, swap_table),
                       (grid, shifts, index_fig, base_fig, score_fig), report, params)
