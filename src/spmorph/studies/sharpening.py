"""Mesh colour sharpening with five Laplace–Beltrami discretizations (Afrose & Shen 2016), measured.

Synthetic cases have a ground truth: a sharp colouring (a red/blue checkered
cube, generated, as in the paper's figure 8; Spot's piecewise-constant
patches) is blurred by neighbour averaging (the paper's blur) and sharpened
back by each method over a sweep of strengths; RMSE and PSNR to the sharp
original and the contrast across its colour borders are measured before and
after, and the best strength per method is the one with the lowest RMSE.
Real meshes (the ogre and Bob) have none: they are rendered before and after
each method side by side (the layout of the paper's figure 9), at the best
strength found on Spot.  The time per method per mesh (operator assembly
and all three channels) is compared with the paper's Table 1.
"""

from __future__ import annotations

import time
from collections.abc import Sequence
from dataclasses import asdict, dataclass
from functools import partial

import numpy as np

from .._typing import FloatArray, ProgressCallback
from ..applications.sharpening import (
    blur_colors,
    border_edges,
    color_rmse,
    edge_contrast,
    psnr,
    sharpen,
    sharpen_colors,
)
from ..errors import DataNotFoundError, OptionError
from ..geometry import TriMesh
from ..operators import laplacian
from ..operators.sharpening import SHARPENING_METHODS
from .results import LineFigure, MeshFigure, Series, StudyResult, Table, markdown_table

__all__ = ["checkered_cube", "SharpeningConfig", "sharpening_study", "VARIANTS"]

#: The compared variants: the five methods and the paper's printed |f_j − f_i| form of Desbrun-2.
VARIANTS: tuple[tuple[str, str, dict[str, str]], ...] = (
    *((m, m, {}) for m in SHARPENING_METHODS),
    ("desbrun2-absolute", "desbrun2", {"differences": "absolute"}),
)

#: The paper's Table 1: MeshLab, about 30,000-vertex meshes, seconds.
PAPER_SECONDS = (2.6, 5.1)

RED, BLUE = (1.0, 0.0, 0.0), (0.0, 0.0, 1.0)


def checkered_cube(n: int = 24, squares: int = 4, colors: Sequence[Sequence[float]] = (RED, BLUE)) -> TriMesh:
    """The surface of the unit cube, ``n × n`` quads per side split in two, coloured as a checkerboard.

    Vertex ``(i, j, k)/n`` gets ``colors[(qᵢ + qⱼ + q_k) mod 2]`` with
    ``q = min(⌊squares · i / n⌋, squares − 1)``, so each side shows
    ``squares × squares`` squares and neighbouring sides continue the pattern.

    Parameters
    ----------
    n : int
        Subdivisions per cube edge (``6 n² + 2`` vertices).
    squares : int
        Squares per cube edge.
    colors : two RGB triples in [0, 1]
        Red and blue by default, as in Afrose & Shen's figure 8.

    Returns
    -------
    TriMesh
        Closed, outward-oriented, with colours.

    Examples
    --------
    >>> cube = checkered_cube(4, 2)
    >>> cube.n_vertices, cube.is_closed, bool(abs(cube.area - 6.0) < 1e-12)
    (98, True, True)
    """
    if n < 1 or squares < 1 or squares > n:
        raise OptionError(f"checkered_cube needs 1 <= squares <= n; got n={n}, squares={squares}")
    u, v = np.meshgrid(np.arange(n + 1), np.arange(n + 1), indexing="ij")
    quad = np.stack([u[:-1, :-1], v[:-1, :-1]], -1).reshape(-1, 2)
    corners = np.array([[0, 0], [1, 0], [1, 1], [0, 1]])
    points, tris = [], []
    for axis in range(3):
        for side in (0, n):
            # (b, c) with e_b × e_c pointing out of the cube
            b, c = ((axis + 1) % 3, (axis + 2) % 3) if side == n else ((axis + 2) % 3, (axis + 1) % 3)
            q = quad[:, None, :] + corners[None]  # (cells, 4, 2)
            p = np.zeros(q.shape[:2] + (3,), dtype=np.int64)
            p[..., axis], p[..., b], p[..., c] = side, q[..., 0], q[..., 1]
            base = sum(x.shape[0] for x in points)
            points.append(p.reshape(-1, 3))
            ids = base + np.arange(p.shape[0] * 4).reshape(-1, 4)
            # alternate the diagonals (a union-jack-like pattern), so the blur has no preferred direction
            even = ((quad[:, 0] + quad[:, 1]) % 2 == 0)[:, None]
            tris.append(np.concatenate([np.where(even, ids[:, [0, 1, 2]], ids[:, [0, 1, 3]]),
                                        np.where(even, ids[:, [0, 2, 3]], ids[:, [1, 2, 3]])]))
    lattice = np.concatenate(points)
    key = (lattice[:, 0] * (n + 1) + lattice[:, 1]) * (n + 1) + lattice[:, 2]
    _, first, inverse = np.unique(key, return_index=True, return_inverse=True)
    lattice = lattice[first]
    faces = inverse.ravel()[np.concatenate(tris)]
    parity = np.minimum(squares * lattice // n, squares - 1).sum(axis=1) % 2
    palette = np.asarray(colors, dtype=np.float64)
    return TriMesh(lattice / n, faces, colors=palette[parity])


@dataclass(frozen=True)
class SharpeningConfig:
    """What :func:`sharpening_study` measures (see ``spmorph study sharpening --help``)."""

    strengths: tuple[float, ...] = tuple(float(s) for s in np.geomspace(0.005, 10.0, 23))
    cube_n: int = 24
    cube_squares: int = 4
    blur_iterations: int = 1
    border_threshold: float = 0.25
    space: str = "srgb"
    timing_repeats: int = 5
    cell_size: tuple[int, int] = (420, 420)
    """Pixel size of each before/after render."""
    quick: bool = False


def _slug(name: str) -> str:
    return name.replace(" ", "_")


def _camera(name: str, mesh: TriMesh) -> object:
    """A view per mesh: the cube from a corner (three sides), else the renderer's view of the shape."""
    if name == "checkered cube":
        return {"direction": (2.4, 1.8, 2.8), "view_up": (0.0, 1.0, 0.0)}
    return "auto"


def _panels(fields: Sequence[FloatArray], titles: Sequence[str], per_row: int
            ) -> tuple[tuple[tuple[FloatArray | None, ...], ...], tuple[tuple[str | None, ...], ...]]:
    """Before/after renders in rows of ``per_row`` large panels, each with its label above it."""
    rows = [tuple(fields[i : i + per_row]) for i in range(0, len(fields), per_row)]
    names = [tuple(titles[i : i + per_row]) for i in range(0, len(titles), per_row)]
    return tuple(r + (None,) * (per_row - len(r)) for r in rows), tuple(n + (None,) * (per_row - len(n)) for n in names)


def _load(name: str) -> TriMesh:
    from ..io import datasets

    return datasets.load(name)


def _sharpen_fresh(mesh: TriMesh, method: str, options: dict[str, str]) -> None:
    fresh = TriMesh(mesh.vertices, mesh.faces, colors=mesh.colors)  # nothing cached: assembly from scratch
    sharpen(fresh, method, strength=0.1, **options)


def _timed(fn, repeats: int) -> float:  # noqa: ANN001
    best = []
    for _ in range(max(1, repeats)):
        t = time.perf_counter()
        fn()
        best.append(time.perf_counter() - t)
    return float(np.median(best))


def sharpening_study(
    config: SharpeningConfig = SharpeningConfig(),
    *,
    synthetic: Sequence[tuple[str, TriMesh]] | None = None,
    real: Sequence[tuple[str, TriMesh]] | None = None,
    progress: ProgressCallback | None = None,
) -> StudyResult:
    """Run the colour-sharpening study.

    Parameters
    ----------
    config : SharpeningConfig
    synthetic : sequence of (name, TriMesh with sharp colours), optional
        Default: the checkered cube and, when the sample data are present,
        Spot (``spot_colors``).
    real : sequence of (name, TriMesh with colours), optional
        Default: ``ogre_colors`` and ``bob_colors`` when present.
    progress : callable, optional
        ``progress(done, total, message)``.

    Returns
    -------
    StudyResult
        Tables ``sweep`` (every method × strength × synthetic mesh), ``best``
        (best strength per method and mesh, before/after), ``winners``,
        ``timing``; figures ``rmse_<mesh>`` and ``renders_<mesh>`` (one per
        mesh, spaces as ``_``); a Markdown report.

    References
    ----------
    Z. Afrose and Y. Shen, "Mesh color sharpening", Advances in Engineering
    Software 91, 2016, pp. 36–43.

    Examples
    --------
    >>> cfg = SharpeningConfig(strengths=(0.1, 0.3), cube_n=6, cube_squares=2, timing_repeats=1, quick=True)
    >>> res = sharpening_study(cfg, synthetic=[("cube", checkered_cube(6, 2))], real=[])
    >>> sorted(set(res.table("best").column("method").tolist()))[:2]
    ['desbrun1', 'desbrun2']
    """
    skipped: list[str] = []
    if synthetic is None:
        synthetic = [("checkered cube", checkered_cube(config.cube_n, config.cube_squares))]
        try:
            synthetic.append(("spot", _load("spot_colors")))
        except DataNotFoundError as exc:
            skipped.append(f"Spot (spot_vertex_colors.ply) skipped: {exc}")
    if real is None:
        real = []
        for name, ds in (("ogre", "ogre_colors"), ("bob", "bob_colors")):
            try:
                real.append((name, _load(ds)))
            except DataNotFoundError as exc:
                skipped.append(f"{name} skipped: {exc}")
    for name, mesh in [*synthetic, *real]:
        if mesh.colors is None:
            raise OptionError(f"study mesh {name!r} has no vertex colours")
    strengths = tuple(float(s) for s in config.strengths)
    total = len(synthetic) * len(VARIANTS) + len(real) * len(SHARPENING_METHODS) + len(VARIANTS)
    done = 0

    def tick(message: str) -> None:
        nonlocal done
        done += 1
        if progress is not None:
            progress(done, total, message)

    sweep_rows: list[tuple] = []
    best_rows: list[tuple] = []
    figures: list = []
    best_strength: dict[tuple[str, str], float] = {}
    synth_fields = []
    for mesh_name, mesh in synthetic:
        original = np.asarray(mesh.colors)[:, :3]
        blurred = blur_colors(mesh, original, iterations=config.blur_iterations)
        blurred_mesh = mesh.replace(colors=blurred)
        borders = border_edges(mesh, original, config.border_threshold)
        c0 = edge_contrast(mesh, original, borders)
        before = (color_rmse(blurred, original), psnr(blurred, original), edge_contrast(mesh, blurred, borders))
        series = [Series("blurred (no sharpening)", np.array(strengths), np.full(len(strengths), before[0]),
                         marker="", linestyle="--")]
        row_fields = [original, blurred]
        for label, method, options in VARIANTS:
            op = laplacian(blurred_mesh, method, **options)
            rmses = []
            outs = {}
            for s in strengths:
                out = sharpen_colors(blurred_mesh, blurred, method, strength=s, operator=op, space=config.space)
                e, p, k = color_rmse(out, original), psnr(out, original), edge_contrast(mesh, out, borders)
                sweep_rows.append((mesh_name, label, s, e, p, k, k / c0))
                rmses.append(e)
                outs[s] = out
            i = int(np.argmin(rmses))
            s_best = strengths[i]
            best_strength[(mesh_name, label)] = s_best
            out = outs[s_best]
            after = (rmses[i], psnr(out, original), edge_contrast(mesh, out, borders))
            best_rows.append((mesh_name, label, s_best, before[0], after[0], before[1], after[1],
                              before[2] / c0, after[2] / c0, after[0] < before[0]))
            series.append(Series(label, np.array(strengths), np.array(rmses)))
            if label in SHARPENING_METHODS:
                row_fields.append(out)
            tick(f"{mesh_name}: {label}")
        figures.append(LineFigure(
            f"rmse_{_slug(mesh_name)}", f"Blurred {mesh_name} sharpened back: RMSE to the original",
            "strength s (dimensionless, c ← c − s κ Δc, κ = n / trace(−Δ))", f"colour RMSE ({config.space} values in [0, 1])",
            tuple(series), logx=True,
            caption=f"The {mesh_name} ({mesh.n_vertices} vertices) blurred by neighbour averaging, then sharpened "
                    "back by each method over a sweep of strengths: the RMS colour difference to the sharp "
                    "original (lower is better). The flat dashed line is the blurred colours before sharpening; "
                    "a curve below it undid part of the blur, and its minimum is the method's best strength.",
            tables=("sweep", "best")))
        synth_fields.append(tuple(row_fields))
    for (mesh_name, mesh), row in zip(synthetic, synth_fields, strict=True):
        cells, labels = _panels(row, ("original", "blurred", *(f"{m}, s = {best_strength[(mesh_name, m)]:.3g}"
                                                                for m in SHARPENING_METHODS)), 4)
        figures.append(MeshFigure(
            f"renders_{_slug(mesh_name)}", f"{mesh_name}: original, blurred, each method at its best strength",
            (mesh,), cells, cell_titles=labels, cell_size=config.cell_size,
            render_options={"camera": _camera(mesh_name, mesh)},
            caption=f"The {mesh_name}'s own vertex colours: the sharp original, the blurred input and each "
                    "method's result at the strength s that best undid the blur (lowest RMSE). Sharper borders "
                    "between the colour patches, without halos, mean a better method.",
            tables=("best",)))

    # real meshes: the strength that best undid the blur on Spot (else on the first synthetic mesh)
    ref = "spot" if any(n == "spot" for n, _ in synthetic) else synthetic[0][0]
    real_strength = {m: best_strength[(ref, m)] for m in SHARPENING_METHODS}
    real_fields = []
    for mesh_name, mesh in real:
        row = [np.asarray(mesh.colors)[:, :3]]
        for method in SHARPENING_METHODS:
            row.append(np.asarray(sharpen(mesh, method, strength=real_strength[method], space=config.space).colors)[:, :3])
            tick(f"{mesh_name}: {method}")
        real_fields.append(tuple(row))
    for (mesh_name, mesh), row in zip(real, real_fields, strict=True):
        cells, labels = _panels(row, ("original", *(f"{m}, s = {real_strength[m]:.3g}" for m in SHARPENING_METHODS)),
                                3)
        figures.append(MeshFigure(
            f"renders_{_slug(mesh_name)}", f"{mesh_name} before and after sharpening (strength per method: best on "
            f"{ref})", (mesh,), cells, cell_titles=labels, cell_size=config.cell_size,
            render_options={"camera": _camera(mesh_name, mesh)},
            caption=f"The {mesh_name}'s vertex colours ({mesh.n_vertices} vertices) as read, then sharpened by each "
                    f"method at the strength that best undid a blur on {ref} (no ground truth exists here): look "
                    "for crisper detail and for halos or speckle where a method over-sharpens.",
            tables=("best",)))

    timing_rows = []
    all_meshes = [*synthetic, *real]
    for label, method, options in VARIANTS:
        for mesh_name, mesh in all_meshes:
            seconds = _timed(partial(_sharpen_fresh, mesh, method, options), config.timing_repeats)
            timing_rows.append((label, mesh_name, mesh.n_vertices, seconds * 1e3))
        tick(f"timing {label}")

    sweep = Table.from_rows("sweep", ("mesh", "method", "strength", "rmse", "psnr_db", "border_contrast",
                                      "border_contrast_ratio"), sweep_rows,
                            "one row per synthetic mesh, method and strength: the blurred colours sharpened back, "
                            "compared with the sharp original")
    best = Table.from_rows("best", ("mesh", "method", "best_strength", "rmse_before", "rmse_after", "psnr_before_db",
                                    "psnr_after_db", "contrast_ratio_before", "contrast_ratio_after", "improved"),
                           best_rows, "per synthetic mesh and method: the strength with the lowest RMSE, and the "
                           "measures before (blurred) and after sharpening; contrast ratio 1 is the original's")
    winners_rows = []
    for mesh_name, _ in synthetic:
        rows = [r for r in best_rows if r[0] == mesh_name and r[1] in SHARPENING_METHODS]
        by_rmse = min(rows, key=lambda r: r[4])
        by_contrast = min(rows, key=lambda r: abs(r[8] - 1.0))
        winners_rows.append((mesh_name, by_rmse[1], by_rmse[4], by_rmse[6], by_contrast[1], by_contrast[8]))
    winners = Table.from_rows("winners", ("mesh", "best_by_rmse", "rmse", "psnr_db", "best_by_contrast",
                                          "contrast_ratio"), winners_rows,
                              "per synthetic mesh: the method with the lowest RMSE at its best strength, and the one "
                              "whose border contrast there comes closest to the original's")
    timing = Table.from_rows("timing", ("method", "mesh", "n_vertices", "milliseconds"),
                             timing_rows, "median wall time of spmorph.sharpen on a fresh TriMesh (operator "
                             "assembly from positions and three channels, one iteration)")
    report = _report(config, synthetic, real, best, winners, timing, real_strength, ref, skipped)
    params = {**asdict(config), "skipped": skipped, "synthetic": [n for n, _ in synthetic],
              "real": [n for n, _ in real]}
    return StudyResult("sharpening", (sweep, best, winners, timing), tuple(figures), report, params)


def _absolute_sentence(best: Table, strengths: Sequence[float]) -> str:
    rows = [r for r in best.rows() if r[1] == "desbrun2-absolute"]
    if not rows:
        return ""
    smallest = all(r[2] == min(strengths) for r in rows)
    gain = ", ".join(f"{r[0]}: RMSE {r[3]:.4g} → {r[4]:.4g}" for r in rows)
    return (" The printed Desbrun-2 form (|f_j − f_i|, row desbrun2-absolute) is non-negative, so c − sΔc lowers "
            "every channel on both sides of a border rather than steepening it"
            + (" — its best strength is the smallest swept" if smallest else "") + f" ({gain}).")


def _weighting_sentence(best: Table) -> str:
    """Whether the dimensionless weightings beat the area-normalized ones, per mesh, as measured."""
    out = []
    for mesh in dict.fromkeys(best.column("mesh").tolist()):
        rmse = {r[1]: r[4] for r in best.rows() if r[0] == mesh}
        plain = min(rmse["pinkall"], rmse["desbrun1"])
        area = min(rmse["meyer"], rmse["mayer"], rmse["desbrun2"])
        out.append(f"{mesh}: {'the dimensionless weightings (pinkall, desbrun1)' if plain < area else 'the area-normalized ones (meyer, mayer, desbrun2)'} "
                   f"do better (best RMSE {min(plain, area):.4g} vs {max(plain, area):.4g})")
    return ("The blur is a uniform (graph) average; " + "; ".join(out) + ".") if out else ""


def _report(config, synthetic, real, best, winners, timing, real_strength, ref, skipped) -> str:  # noqa: ANN001
    fmt = {"floats": ".4g"}
    lines = [
        "# Mesh colour sharpening: five Laplace–Beltrami discretizations",
        "",
        "Reproduces Afrose & Shen, \"Mesh color sharpening\" (Advances in Engineering Software 91, 2016) with "
        "spmorph: each colour channel c is updated as c ← c − s·κ·Δc (Δ in the analytic sign, negative at a "
        "maximum; κ = n / trace(−Δ), one over the operator's mean eigenvalue, so that one unit of s is the same "
        "amount of change with every method, and plain unsharp masking with desbrun1, whose κ is 1). The "
        "paper's g = f + c∇²f (its Eq. 3) is the same update with c = +s·κ for its Eq. 6 (Pinkall, Meyer: "
        "differences f_i − f_j) and c = −s·κ for its Eqs. 13–15 (Mayer, Desbrun-1, Desbrun-2: f_j − f_i).",
        "",
        "## Synthetic meshes: blurred, then sharpened back",
        "",
        f"The sharp colours are blurred by {config.blur_iterations} pass(es) of neighbour averaging (each vertex "
        "takes the mean of itself and its 1-ring). Border edges are those whose endpoint colours differ by more than "
        f"{config.border_threshold} (RGB distance) in the original; the contrast ratio is their mean colour jump "
        "relative to the original's (1 = as sharp as the original). Strengths swept: "
        + ", ".join(f"{s:.3g}" for s in config.strengths) + f"; colour space: {config.space}.",
        "",
        markdown_table(best.header, best.rows(), **fmt),
        "",
        markdown_table(winners.header, winners.rows(), **fmt),
        "",
    ]
    for name, _ in synthetic:
        lines.append(f"![RMSE vs strength, {name}](rmse_{_slug(name)}.png)")
    lines.append("")
    for name, _ in synthetic:
        lines.append(f"![{name}: original, blurred, sharpened](renders_{_slug(name)}.png)")
    lines.append("")
    improved = [r for r in best.rows() if r[1] in SHARPENING_METHODS]
    all_improve = all(r[9] for r in improved)
    lines.append(
        ("Every method lowers the RMSE below the blurred colours' at its best strength."
         if all_improve else
         "Not every method lowers the RMSE at any swept strength: "
         + ", ".join(f"{r[1]} on {r[0]}" for r in improved if not r[9]) + ".")
        + _absolute_sentence(best, config.strengths))
    lines += ["", "## Real meshes", ""]
    if real:
        lines += [
            f"No ground truth: before/after renders per method (the paper's figure 9 layout), each method at the "
            f"strength that best undid the blur on {ref}: "
            + ", ".join(f"{m} {s:.3g}" for m, s in real_strength.items()) + ".",
            "",
            *(f"![{name} before and after](renders_{_slug(name)}.png)" for name, _ in real),
        ]
    else:
        lines.append("None (the sample data folder is absent).")
    paper_lo, paper_hi = PAPER_SECONDS
    lines += [
        "",
        "## Time",
        "",
        "Median wall time of `spmorph.sharpen` on a freshly constructed mesh (edges, lengths, areas and the "
        f"operator assembled from positions; three channels; one iteration); repeats: {config.timing_repeats}. "
        f"The paper's MeshLab plug-in took {paper_lo}–{paper_hi} s on meshes of about 30,000 vertices (Table 1). "
        "Timings depend on the machine and its load.",
        "",
        markdown_table(timing.header, timing.rows(), floats=".3g"),
        "",
        "## Compared with the paper's conclusions",
        "",
    ]
    win = {r[0]: r[1] for r in winners.rows()}
    lines.append(
        "Afrose & Shen judge visually that Desbrun-2 is best overall and Meyer best on the doll. Here, by RMSE to "
        "the sharp original at each method's best strength: "
        + "; ".join(f"{m}: {w}" for m, w in win.items()) + ". "
        + ("This agrees with Desbrun-2 best overall." if set(win.values()) == {"desbrun2"} else
           "This does not single out Desbrun-2.")
        + " meyer and desbrun2 differ only in the vertex area (mixed Voronoi cell vs. a third of the 1-ring), so "
        "they nearly coincide where few triangles are obtuse. " + _weighting_sentence(best)
        + " The doll is not available, so 'Meyer best on the doll' cannot be checked; on the real meshes only the "
        "renders can be compared.")
    if skipped:
        lines += ["", "## Skipped", ""] + [f"- {s}" for s in skipped]
    return "\n".join(lines) + "\n"
