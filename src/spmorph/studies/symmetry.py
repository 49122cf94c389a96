"""The symmetry study: symmetric face templates made asymmetric step by step, seen through their spectra.

Reproduces the second study of the SP-MORPH report: build a perfectly
symmetric template by averaging faces in correspondence with their mirror
images (the report averaged 100 scans), enlarge the left side by scaling its
distances to the mid-sagittal plane by ``p`` % (the report's Fig. 8;
:func:`spmorph.geometry.controlled_asymmetry`), and follow the first
non-zero eigenfunctions of the Laplace–Beltrami operator: the grid of the
report's Fig. 9 (``|u|^(1/4)`` with the nodal lines), on the template and on the
deformed faces, the eigenvalue shifts, the symmetry score of each
eigenfunction, the order swaps between near-degenerate eigenvalues, the
spectral asymmetry index and the classical per-vertex asymmetry beside it.

Every template is analysed: the given face with its mirror image, the face
averaged with generated variants of it (:func:`spmorph.geometry.face_variants`,
a stand-in for a cohort in correspondence), and the same two for spmorph's
generated face; the diffusion (heat-kernel) operator runs beside cotan on the
main template.  The report's claims are judged on every template
(:mod:`spmorph.studies.symmetry_claims`).
"""

from __future__ import annotations

import time
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from types import MappingProxyType
from typing import Literal, cast

import numpy as np

from .._typing import FloatArray, ProgressCallback
from ..applications.symmetry import (
    DEFAULT_K,
    GUARD,
    AsymmetryBaseline,
    ModeTracking,
    asymmetry_baseline,
    spectral_asymmetry_index,
    symmetry_scores,
    track_eigenfunctions,
    warn_unless_face_scan,
)
from ..errors import MeshError, OptionError, check_choice, check_integer, check_number
from ..geometry import TriMesh
from ..geometry.symmetry import (
    MirrorMap,
    Plane,
    controlled_asymmetry,
    face_variants,
    midsagittal_plane,
    mirror_correspondence,
    symmetric_resample,
    symmetric_template,
    synthetic_face,
)
from ..operators import SOLVABLE_METHODS, LaplaceOperator, laplacian
from ..spectral import Spectrum, eigs, match_eigenvectors, principal_angles
from . import symmetry_claims as sc
from .claims import Claim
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

__all__ = [
    "symmetry_study",
    "SymmetryConfig",
    "DEFAULT_LEVELS",
    "DEFAULT_VARIANTS",
    "SYNTHETIC_RESOLUTION",
    "STUDY_CORRESPONDENCES",
    "TemplateRun",
]

#: The report's asymmetry levels, percent.
DEFAULT_LEVELS: tuple[float, ...] = (0.0, 2.0, 6.0, 12.0, 20.0)
#: Generated faces averaged with a face into its main template.
DEFAULT_VARIANTS = 8
#: Resolution of spmorph's generated face among the templates (3,101 vertices with the eye holes).
SYNTHETIC_RESOLUTION = 32
#: How the study pairs a face's vertices with their mirror images: two methods of
#: :func:`~spmorph.geometry.mirror_correspondence`, or ``"resample"`` (a symmetric LSCM grid first).
STUDY_CORRESPONDENCES: tuple[str, ...] = ("closest", "lscm", "resample")


def _pct(p: float) -> str:
    return f"{p:g} %"


@dataclass(frozen=True, eq=False)
class TemplateRun:
    """One symmetric template and its analysis at every asymmetry level (one operator).

    Attributes
    ----------
    name : str
        The template's name in the tables (the face, and how many variants).
    n_faces : int
        Faces averaged (each with its mirror image).
    template : TriMesh
        The symmetric template.
    plane : Plane
        Its mid-sagittal plane, the normal towards +x.
    mirror : MirrorMap
        The template's left–right correspondence.
    meshes : tuple of TriMesh
        The template made asymmetric at each level.
    spectra : tuple of Spectrum
        Of each of ``meshes``.
    scores : tuple of (k,) ndarray
        Symmetry score of each eigenfunction at each level.
    indices : (levels,) ndarray
        Spectral asymmetry index at each level.
    subspace : (levels,) ndarray
        Distance of the first k eigenfunctions from the template's (mean sin² of the principal angles).
    baselines : tuple of AsymmetryBaseline
        Classical per-vertex asymmetry at each level.
    tracking : ModeTracking
        The eigenfunctions followed across the levels.
    seconds : (levels,) ndarray
        Time of each level.
    connectivity : str
        Whether the faces were mirrored or kept.
    """

    name: str
    n_faces: int
    template: TriMesh
    plane: Plane
    mirror: MirrorMap
    meshes: tuple[TriMesh, ...]
    spectra: tuple[Spectrum, ...]
    scores: tuple[FloatArray, ...]
    indices: FloatArray
    subspace: FloatArray
    baselines: tuple[AsymmetryBaseline, ...]
    tracking: ModeTracking
    seconds: FloatArray
    connectivity: str

    def eigenvalues(self, k: int) -> FloatArray:
        """The first ``k`` non-zero eigenvalues at each level.

        Parameters
        ----------
        k : int
            How many.

        Returns
        -------
        (levels, k) ndarray of float64
        """
        return np.array([s.eigenvalues[np.flatnonzero(s.nonzero)[:k]] for s in self.spectra])


def _oriented(plane: Plane) -> Plane:
    """The plane with its normal towards +x: side 1 is the subject's left (a face looking along +z, +y up)."""
    if plane.normal[0] >= 0:
        return plane
    return Plane(-plane.normal, -plane.offset, residual=plane.residual, iterations=plane.iterations)


def _template(faces: Sequence[TriMesh], correspondence: Literal["closest", "lscm"],
              given: tuple[Plane, MirrorMap] | None = None) -> tuple[TriMesh, Plane, MirrorMap, str]:
    """The symmetric template of faces in correspondence (the first one's labelling), plane and mirror map.

    ``given``: the plane and mirror map of the first face when they are known (a symmetric resampling).
    """
    if given is not None:
        plane, mirror = given
    else:
        plane = _oriented(midsagittal_plane(faces[0]))
        mirror = mirror_correspondence(faces[0], plane, method=correspondence)
    try:
        template = symmetric_template(list(faces), mirror, plane, connectivity="mirror")
        connectivity = "mirrored"
    except (OptionError, MeshError):
        template = symmetric_template(list(faces), mirror, plane, connectivity="keep")
        connectivity = "kept (the mirror map is not a vertex involution)"
    if mirror.is_involution:
        template_mirror = mirror_correspondence(template, plane, method="dense", partner=mirror.partner)
    else:
        template_mirror = mirror_correspondence(template, plane, method="closest")
    return template, plane, template_mirror, connectivity


def _eigenspace_distance(spec: Spectrum, reference: Spectrum, k: int) -> float:
    """Mean sin² of the principal angles between the first k non-zero eigenfunctions of two shapes.

    The shapes are in correspondence (one vertex labelling), so the eigenfunctions compare vertex by vertex.
    """
    a = spec.eigenvectors[:, np.flatnonzero(spec.nonzero)[:k]]
    b = reference.eigenvectors[:, np.flatnonzero(reference.nonzero)[:k]]
    return float(np.mean(np.sin(principal_angles(a, b, mass=spec.mass)) ** 2))


def _analyse(name: str, n_faces: int, template: TriMesh, plane: Plane, mirror: MirrorMap, connectivity: str,
             levels: Sequence[float], k: int, operator: str, options: Mapping[str, object],
             side: Literal[1, -1], band: float | None) -> TemplateRun:
    s = side * plane.signed_distance(template.vertices)
    transition = None if band is None else band * float(s.max(initial=0.0))
    n_eigs = min(template.n_vertices - 1, k + template.n_components + GUARD)
    meshes: list[TriMesh] = []
    spectra: list[Spectrum] = []
    scores: list[FloatArray] = []
    baselines: list[AsymmetryBaseline] = []
    indices: list[float] = []
    seconds: list[float] = []
    subspace: list[float] = []
    for p in levels:
        t0 = time.perf_counter()
        mesh = controlled_asymmetry(template, plane, p, side=side, transition=transition)
        # SymmetryConfig admits solvable methods only, whose operators are LaplaceOperators
        spec = eigs(cast(LaplaceOperator, laplacian(mesh, operator, **options)), k=n_eigs)
        scores.append(symmetry_scores(spec, mirror, k=k))
        indices.append(spectral_asymmetry_index(spec, mirror, k=k))
        baselines.append(asymmetry_baseline(mesh, mirror, plane))
        subspace.append(_eigenspace_distance(spec, spectra[0] if spectra else spec, k))
        seconds.append(time.perf_counter() - t0)
        meshes.append(mesh)
        spectra.append(spec)
    return TemplateRun(name, n_faces, template, plane, mirror, tuple(meshes), tuple(spectra), tuple(scores),
                       np.array(indices), np.array(subspace), tuple(baselines),
                       track_eigenfunctions(spectra, k=k), np.array(seconds), connectivity)


@dataclass(frozen=True)
class SymmetryConfig:
    """What :func:`symmetry_study` computes; :meth:`quick_config` runs in seconds.

    Every field is checked on construction (and by :func:`dataclasses.replace`),
    with an :class:`~spmorph.errors.OptionError` naming the field.
    """

    levels: tuple[float, ...] = DEFAULT_LEVELS
    """Asymmetry levels ``p`` in percent; the first must be 0 (the template itself), and shifts are
    relative to it; each above −100."""
    k: int = DEFAULT_K
    """Non-zero eigenfunctions shown, scored and in the index."""
    operator: str = "cotan"
    """The Laplace–Beltrami discretization of the study (one of
    :data:`~spmorph.operators.SOLVABLE_METHODS`); cotan gets the mixed mass unless
    ``operator_options`` says otherwise."""
    operator_options: Mapping[str, object] = field(default_factory=dict)
    """Options of ``operator`` (as for :func:`~spmorph.operators.laplacian`)."""
    compare_operator: str | None = "heat"
    """A second operator run on the smallest template, at the first and the last level, for the
    report's "diffusion is not too different" (default ``"heat"``, its default h); ``None`` skips it."""
    correspondence: str = "closest"
    """How the face's vertices are paired with their mirror images (:data:`STUDY_CORRESPONDENCES`);
    ``"resample"`` first resamples the face on a grid that is symmetric in its LSCM parameter domain
    (:func:`~spmorph.geometry.symmetric_resample`)."""
    side: Literal[1, -1] = 1
    """Which side grows: 1 is the side the mid-sagittal plane's normal points to, oriented towards +x
    (the subject's left)."""
    band: float | None = None
    """Width of a smooth transition band across the midline as a fraction in (0, 1] of the largest
    distance to the plane on the growing side; ``None``: plain scaling, as the report."""
    variants: int = DEFAULT_VARIANTS
    """Generated variants of the face (and of the generated face) averaged into the main templates;
    0 uses the faces alone."""
    synthetic: bool = True
    """Also analyse spmorph's generated face (:func:`~spmorph.geometry.synthetic_face` with eye holes,
    at ``synthetic_resolution``) and its variants."""
    synthetic_resolution: int = SYNTHETIC_RESOLUTION
    seed: int = 0
    """Seeds the variants."""
    camera: str = "front"
    """Camera of the eigenfunction grids."""
    cell_size: tuple[int, int] = (220, 220)
    """Pixel size of each cell of the eigenfunction grids."""
    quick: bool = False

    def __post_init__(self) -> None:
        levels = tuple(check_number("levels", p, minimum=-100.0, strict=True) for p in self.levels)
        if not levels:
            raise OptionError("levels: give at least one asymmetry level")
        if levels[0] != 0.0:
            raise OptionError(f"levels: the first must be 0 (the symmetric template); got {list(levels)}")
        object.__setattr__(self, "levels", levels)
        check_integer("k", self.k, minimum=1)
        check_choice("operator", self.operator, SOLVABLE_METHODS)
        object.__setattr__(self, "operator_options", MappingProxyType(dict(self.operator_options)))
        if self.compare_operator is not None:
            check_choice("compare_operator", self.compare_operator, SOLVABLE_METHODS)
        check_choice("correspondence", self.correspondence, STUDY_CORRESPONDENCES)
        if isinstance(self.side, bool) or self.side not in (1, -1):
            raise OptionError(f"side must be 1 or -1; got {self.side!r}")
        if self.band is not None and check_number("band", self.band, minimum=0.0, maximum=1.0) == 0.0:
            raise OptionError("band must be a fraction in (0, 1] of the largest plane distance, "
                              "or None; got 0")
        check_integer("variants", self.variants, minimum=0)
        if not isinstance(self.synthetic, bool):
            raise OptionError(f"synthetic must be True or False; got {self.synthetic!r}")
        check_integer("synthetic_resolution", self.synthetic_resolution, minimum=2)
        check_integer("seed", self.seed, minimum=0)
        if len(self.cell_size) != 2:
            raise OptionError(f"cell_size must be (width, height) in pixels; got {self.cell_size!r}")
        object.__setattr__(self, "cell_size", tuple(check_integer("cell_size", v, minimum=1)
                                                    for v in self.cell_size))

    @classmethod
    def quick_config(cls, seed: int = 0) -> SymmetryConfig:
        """Three levels (0, 6, 20 %), k = 6, two variants, a small generated face, small cells: seconds.

        Parameters
        ----------
        seed : int
            Seeds the variants.

        Returns
        -------
        SymmetryConfig
        """
        return cls(levels=(0.0, 6.0, 20.0), k=6, variants=2, synthetic_resolution=10, seed=seed,
                   cell_size=(120, 120), quick=True)


def symmetry_study(
    face: TriMesh,
    config: SymmetryConfig | None = None,
    *,
    face_name: str = "face",
    progress: ProgressCallback | None = None,
) -> StudyResult:
    """Run the symmetry study on a face and the templates built around it.

    Parameters
    ----------
    face : TriMesh
        A face (an open surface, roughly symmetric, looking along +z with +y
        up, as the sample faces); a closed or non-disk mesh gets a warning
        (:func:`~spmorph.applications.symmetry.warn_unless_face_scan`).
    config : SymmetryConfig, optional
        Default :class:`SymmetryConfig` (the report's levels, k = 14, eight
        variants, heat beside cotan); ``SymmetryConfig.quick_config()`` runs
        in seconds.
    face_name : str
        For the report.
    progress : callable, optional
        ``progress(done, total, message)``.

    Returns
    -------
    StudyResult
        Tables ``templates``, ``summary``, ``eigenvalues``, ``scores``,
        ``tracking``, ``swaps`` and (with ``compare_operator``)
        ``operators``; figures ``eigenfunctions`` (the report's Fig. 9 on the
        template), ``eigenfunctions_deformed`` (on the deformed faces),
        ``displacement`` (Fig. 8), ``eigenvalue_shifts``,
        ``asymmetry_index``, ``baseline``, ``scores`` and ``operators``; the
        claims ledger; a Markdown report.

    Examples
    --------
    >>> from spmorph.geometry import synthetic_face
    >>> cfg = SymmetryConfig(levels=(0, 10), k=4, variants=0, synthetic=False, compare_operator=None)
    >>> r = symmetry_study(synthetic_face(8), cfg)
    >>> bool(r.table("summary").column("spectral_asymmetry_index")[0] < 1e-12)
    True
    """
    cfg = config if config is not None else SymmetryConfig()
    levels, k, operator, side, band = list(cfg.levels), cfg.k, cfg.operator, cfg.side, cfg.band
    compare_operator, correspondence, variants = cfg.compare_operator, cfg.correspondence, cfg.variants
    warn_unless_face_scan(face, face_name, stacklevel=2)
    start = time.perf_counter()
    options = dict(cfg.operator_options)
    if operator == "cotan":
        options.setdefault("mass", "mixed")

    # -- the templates ------------------------------------------------------------------------------
    given: tuple[Plane, MirrorMap] | None = None
    if correspondence == "resample":
        plane = _oriented(midsagittal_plane(face))
        face, mirror = symmetric_resample(face, plane)
        given = (plane, mirror)  # the resampled vertices come in exact mirror pairs: keep that map
        face_name = f"{face_name}, resampled on a symmetric LSCM grid ({face.n_vertices} vertices)"
    sources: list[tuple[str, tuple[TriMesh, ...], tuple[Plane, MirrorMap] | None]] = []
    bases = [(face_name, face, given)]
    if cfg.synthetic:
        resolution = cfg.synthetic_resolution
        generated = synthetic_face(resolution, holes=True)
        bases.append((f"synthetic_face({resolution}, holes=True)", generated, None))
    for i, (name, base, known) in enumerate(bases):
        if variants:
            family = (base, *face_variants(base, variants, rng=cfg.seed))
            sources.append((f"{name} + {variants} variants", family, known))
        if i == 0 or not variants:  # the generated face is exactly symmetric already: its family is the test
            sources.append((name, (base,), known))
    total = len(sources) + (1 if compare_operator else 0) + 1
    tick = StepReporter(total, progress)

    # "resample" applies to the given face (its plane and grid involution come in `known`); spmorph's
    # generated face is symmetric as a mesh already, so its mirrored closest points are its exact involution
    method: Literal["closest", "lscm"] = "lscm" if correspondence == "lscm" else "closest"
    runs: list[TemplateRun] = []
    for name, faces, known in sources:
        template, plane, mirror, connectivity = _template(faces, method, known)
        runs.append(_analyse(name, len(faces), template, plane, mirror, connectivity, levels, k, operator,
                             options, side, band))
        tick(f"{name}: {template.n_vertices} vertices, {len(levels)} levels, index at {_pct(levels[-1])} "
             f"{runs[-1].indices[-1]:.3e}")
    main = runs[0]
    compare = None
    if compare_operator:
        # on the smallest template: the heat operator's neighbourhoods make it the expensive solve
        # at the symmetric template and the largest asymmetry only (its solves cost several of cotan's)
        smallest = min(runs, key=lambda r: r.template.n_vertices)
        compare = _analyse(smallest.name, smallest.n_faces, smallest.template, smallest.plane,
                           smallest.mirror, smallest.connectivity, _ends(levels), k, compare_operator, {},
                           side, band)
        tick(f"{smallest.name}: {compare_operator} beside {operator}")

    tables = _tables(runs, compare, levels, k, operator, compare_operator)
    figures = _figures(runs, compare, levels, k, operator, compare_operator, cfg.camera, cfg.cell_size)
    claims = _claims(runs, compare, levels, k, side)
    tick("claims ledger")
    report = _report(runs, compare, levels, k, operator, options, compare_operator, correspondence, side,
                     band, tables, time.perf_counter() - start)
    params = {"face": face_name, "n_vertices": main.template.n_vertices, "levels": levels, "k": k,
              "operator": operator, "operator_options": options, "compare_operator": compare_operator,
              "correspondence": correspondence, "side": side, "band": band, "variants": variants,
              "synthetic": cfg.synthetic, "synthetic_resolution": cfg.synthetic_resolution, "seed": cfg.seed,
              "templates": [r.name for r in runs]}
    return StudyResult("symmetry", tables, figures, report, params, claims)


def _ends(levels: Sequence[float]) -> list[float]:
    """The first and the last asymmetry level (the one level when there is only one)."""
    return [levels[0], levels[-1]] if len(levels) > 1 else [levels[0]]


def _swaps(run: TemplateRun, levels: Sequence[float]) -> list[tuple[float, int, int]]:
    return [(levels[s.level], s.first + 1, s.second + 1) for s in run.tracking.swaps]


def _tables(runs: list[TemplateRun], compare: TemplateRun | None, levels: Sequence[float], k: int,
            operator: str, compare_operator: str | None) -> tuple[Table, ...]:
    main = runs[0]
    templates = Table.from_rows(
        "templates",
        ["template", "faces_averaged", "n_vertices", "connectivity", "plane_residual", "symmetry_residual",
         "index_at_0", f"index_at_{levels[-1]:g}", "swaps"],
        [(r.name, r.n_faces, r.template.n_vertices, r.connectivity, r.plane.residual, _symmetry_residual(r),
          float(r.indices[0]), float(r.indices[-1]),
          "; ".join(f"φ{a}↔φ{b} at {p:g} %" for p, a, b in _swaps(r, levels)) or "none") for r in runs],
        "one row per symmetric template: how many faces were averaged (each with its mirror image), its "
        "size, how symmetric it is (largest |S(P V) − V| over its bounding-box diagonal), its spectral "
        "asymmetry index at the first and last level, and the order swaps detected",
    )
    summary = Table.from_rows(
        "summary",
        ["template", "level_percent", "spectral_asymmetry_index", "eigenspace_distance", "baseline_rms",
         "baseline_mean", "baseline_max", "seconds"],
        [(r.name, p, float(r.indices[i]), float(r.subspace[i]), r.baselines[i].rms, r.baselines[i].mean,
          r.baselines[i].max, float(r.seconds[i])) for r in runs for i, p in enumerate(levels)],
        "one row per template and asymmetry level: the spectral asymmetry index (mean sin² of the principal "
        "angles between the first K eigenfunctions and their mirror images), the distance of the first K "
        "eigenfunctions from the template's (mean sin² of the principal angles), and the classical "
        "per-vertex asymmetry (Claes et al. 2011), in mesh units",
    )
    lam = main.eigenvalues(k)
    lam_all = [s.eigenvalues[np.flatnonzero(s.nonzero)] for s in main.spectra]
    matched = np.array([lam_all[li][main.tracking.order[li]] for li in range(len(levels))])
    eig_rows = []
    for li, p in enumerate(levels):
        for i in range(k):
            eig_rows.append((p, i + 1, float(lam[li, i]), float(lam[li, i] / lam[0, i] - 1.0),
                             int(main.tracking.order[li, i]) + 1, float(matched[li, i] / lam[0, i] - 1.0)))
    eigenvalues = Table.from_rows(
        "eigenvalues",
        ["level_percent", "index", "eigenvalue", "relative_shift", "matched_index", "matched_relative_shift"],
        eig_rows,
        f"main template ({main.name}): eigenvalue `index` (1 = first non-zero) at each level; "
        "relative_shift against the same index at level 0; matched_* follow the eigenfunction that is mode "
        "`index` at level 0",
    )
    score_table = Table.from_rows(
        "scores", ["level_percent", "index", "score"],
        [(p, i + 1, float(main.scores[li][i])) for li, p in enumerate(levels) for i in range(k)],
        f"main template ({main.name}): symmetry score of eigenfunction `index`, the M-weighted correlation "
        "of u with u ∘ mirror (+1 symmetric, −1 antisymmetric)",
    )
    track_table = Table.from_rows(
        "tracking", ["template", "level_percent", "reference_index", "index", "sign", "overlap"],
        [(r.name, p, i + 1, int(r.tracking.order[li, i]) + 1, int(r.tracking.signs[li, i]),
          float(r.tracking.overlaps[li, i])) for r in runs for li, p in enumerate(levels) for i in range(k)],
        "where mode `reference_index` of level 0 is at each level of each template (|M-overlap| with the "
        "previous level's match)",
    )
    swap_rows = []
    for r in runs:
        for s in r.tracking.swaps:
            gap, median = _gaps(r, s.level, s.first, s.second, k)
            swap_rows.append((r.name, levels[s.level], s.first + 1, s.second + 1, gap, median))
    swap_table = Table.from_rows(
        "swaps", ["template", "level_percent", "first", "second", "relative_gap_before", "median_gap_before"],
        swap_rows,
        "pairs of eigenfunctions that changed places between the previous level and this one, with the "
        "relative gap of their eigenvalues at the previous level and the median relative gap of consecutive "
        "eigenvalues there",
    )
    out = [templates, summary, eigenvalues, score_table, track_table, swap_table]
    if compare is not None:
        base = _compared(runs, compare)
        lc, lh = base.eigenvalues(k)[0], compare.eigenvalues(k)[0]
        ov = _best_overlaps(base.spectra[0], compare.spectra[0], k)
        rows: list[tuple[str, int | str, float | str, float, float]] = []
        rows += [("eigenvalue", i + 1, "", float(lc[i]), float(lh[i])) for i in range(k)]
        rows += [("eigenfunction overlap", i + 1, "", 1.0, float(ov[i])) for i in range(k)]
        ends = [0, len(levels) - 1] if len(levels) > 1 else [0]
        rows += [("spectral asymmetry index", "", levels[li], float(base.indices[li]),
                  float(compare.indices[j])) for j, li in enumerate(ends)]
        out.append(Table.from_rows(
            "operators", ["quantity", "index", "level_percent", operator, str(compare_operator)], rows,
            f"template {base.name}: {operator} beside {compare_operator} (its default h): the first K "
            f"non-zero eigenvalues, the largest |M-overlap| of each {operator} eigenfunction with a "
            f"{compare_operator} one, and the spectral asymmetry index at each level"))
    return tuple(out)


def _compared(runs: list[TemplateRun], compare: TemplateRun) -> TemplateRun:
    """The run of the study's operator on the template the second operator ran on."""
    return next(r for r in runs if r.name == compare.name)


def _symmetry_residual(run: TemplateRun) -> float:
    V = np.asarray(run.template.vertices)
    size = float(np.linalg.norm(V.max(axis=0) - V.min(axis=0)))
    return float(np.abs(run.plane.reflect(run.mirror.apply(V)) - V).max()) / size


def _gaps(run: TemplateRun, level: int, first: int, second: int, k: int) -> tuple[float, float]:
    """The relative eigenvalue gap of a swapping pair before the swap, and the median gap there."""
    lam = run.eigenvalues(k + 1)[level - 1]
    rel = np.diff(lam) / lam[:-1]
    return float((lam[second] - lam[first]) / lam[first]), float(np.median(rel[:k - 1]))


def _best_overlaps(a: Spectrum, b: Spectrum, k: int) -> FloatArray:
    """For each of the first k non-zero eigenfunctions of ``a``, its largest |M-overlap| with one of ``b``."""
    A = a.eigenvectors[:, np.flatnonzero(a.nonzero)[:k]]
    B = b.eigenvectors[:, np.flatnonzero(b.nonzero)]
    return np.asarray(match_eigenvectors(A, B, mass=a.mass).overlaps, dtype=float)


def _quarter_root_symmetry(run: TemplateRun, k: int) -> float:
    spec = run.spectra[0]
    U = np.abs(spec.eigenvectors[:, np.flatnonzero(spec.nonzero)[:k]]) ** 0.25
    PU = run.mirror.apply(U)
    U, PU = U - U.mean(axis=0), PU - PU.mean(axis=0)
    norms = np.sqrt(np.einsum("ij,ij->j", U, U) * np.einsum("ij,ij->j", PU, PU))
    corr = np.einsum("ij,ij->j", U, PU) / norms
    return float(corr.min())


def _scaling_error(run: TemplateRun, side: int, percent: float) -> tuple[float, float]:
    """How exactly the last level scales the growing side.

    The largest relative deviation of the left plane distances from ``1 + p/100`` times the template's,
    and the largest move of a vertex on the other side.
    """
    V0, V1 = np.asarray(run.template.vertices), np.asarray(run.meshes[-1].vertices)
    s0, s1 = (side * run.plane.signed_distance(V) for V in (V0, V1))
    left = s0 > 0
    deviation = float("nan")
    if left.any():
        deviation = float(np.abs(s1[left] / s0[left] - (1.0 + percent / 100.0)).max())
    right = float(np.abs(V1[~left] - V0[~left]).max()) if (~left).any() else 0.0
    return deviation, right


def _claims(runs: list[TemplateRun], compare: TemplateRun | None, levels: Sequence[float], k: int,
            side: int) -> tuple[Claim, ...]:
    claims: list[Claim] = []
    swaps = {r.name: _swaps(r, levels) for r in runs}
    claims.append(sc.swap_found(9, 10, swaps, k))
    claims.append(sc.swap_found(11, 12, swaps, k))
    close = {}
    for r in runs:
        for s in r.tracking.swaps:
            close[f"{r.name}: φ{s.first + 1}↔φ{s.second + 1} at {_pct(levels[s.level])}"] = _gaps(
                r, s.level, s.first, s.second, k)
    claims.append(sc.swaps_between_close_eigenvalues(close))
    if len(levels) >= 2:
        claims.append(sc.progressive_change({r.name: r.indices for r in runs},
                                            {r.name: r.subspace for r in runs}, levels))
    if compare is not None:
        base = _compared(runs, compare)
        at_last: dict[str, tuple[float, float]] = {}
        if len(levels) > 1:
            at_last[_pct(levels[-1])] = (float(base.indices[-1]), float(compare.indices[-1]))
        claims.append(sc.diffusion_close_to_cotan(
            {base.name: (base.eigenvalues(k)[0], compare.eigenvalues(k)[0])},
            {base.name: at_last},
            {base.name: _best_overlaps(base.spectra[0], compare.spectra[0], k)}))
    claims.append(sc.quarter_root_symmetric({r.name: _quarter_root_symmetry(r, k) for r in runs}))
    claims.append(sc.template_symmetric({r.name: _symmetry_residual(r) for r in runs},
                                        {r.name: float(r.indices[0]) for r in runs}))
    if levels[-1] > 0:
        errors = {r.name: _scaling_error(r, side, levels[-1]) for r in runs}
        claims.append(sc.plain_scaling_exact(errors, levels[-1]))
    return tuple(claims)


def _figures(runs: list[TemplateRun], compare: TemplateRun | None, levels: Sequence[float], k: int,
             operator: str, compare_operator: str | None, camera: str,
             cell_size: tuple[int, int]) -> tuple[FigureSpec, ...]:
    main = runs[0]
    nz = [np.flatnonzero(s.nonzero) for s in main.spectra]
    display = {"display": "quarter-root", "nodal": True, "line_color": "darkblue", "camera": camera}
    quarter_root = "|φ / max|φ||^(1/4) in each panel"
    grid = MeshFigure(
        "eigenfunctions",
        f"First {k} non-zero eigenfunctions against asymmetry, on the template ({main.name})",
        (main.template,),
        tuple(tuple(main.spectra[li].eigenvectors[:, nz[li][i]] for li in range(len(levels)))
              for i in range(k)),
        row_titles=tuple(mode_label(i + 1) for i in range(k)), col_titles=tuple(_pct(p) for p in levels),
        cell_size=cell_size, normalize=True, colorbar_label=quarter_root, render_options=display,
        caption="The report's Fig. 9: the display |u|^(1/4) (it flattens the field away from zero so the "
        "nodal lines, in dark blue, stand out, and a mode and its negative look alike); rows are "
        "eigenfunction indices, columns asymmetry levels. Every column is drawn on the symmetric template "
        "(the fields are per vertex, and the vertices correspond), so a change along a row is the "
        "eigenfunction changing, not the shape.",
        tables=("tracking",))
    deformed = MeshFigure(
        "eigenfunctions_deformed", f"First {k} non-zero eigenfunctions on the deformed faces ({main.name})",
        tuple(main.meshes),
        tuple(tuple(main.spectra[li].eigenvectors[:, nz[li][i]] for i in range(k))
              for li in range(len(levels))),
        row_titles=tuple(_pct(p) for p in levels), col_titles=tuple(mode_label(i + 1) for i in range(k)),
        cell_size=(cell_size[0] * 3 // 4, cell_size[1] * 3 // 4), normalize=True,
        colorbar_label=quarter_root, render_options=display,
        caption="The same eigenfunctions as in eigenfunctions.png, each drawn on the face it belongs to: one "
        "row per asymmetry level (the left side, on the right of the picture, widened by p %), one column "
        "per eigenfunction index, |u|^(1/4) with the nodal lines in dark blue.",
        tables=("tracking",))
    moved = np.linalg.norm(np.asarray(main.meshes[-1].vertices) - np.asarray(main.template.vertices), axis=1)
    displacement = MeshFigure(
        "displacement", f"The template made asymmetric by {_pct(levels[-1])} (the report's Fig. 8)",
        (main.meshes[-1],), ((moved,),),
        col_titles=(f"{main.name}, left side widened by {_pct(levels[-1])}",),
        cell_size=(cell_size[0] * 2, cell_size[1] * 2),
        render_options={"camera": camera, "colormap": "viridis"},
        colorbar_label="displacement from the template (mesh units)",
        caption="The symmetric template with the distances of its left-side points (the subject's left, on "
        f"the right of the picture) to the mid-sagittal plane scaled by {1 + levels[-1] / 100:g}; the colour "
        "is how far each vertex moved, zero on the right side and growing linearly with the distance from "
        "the plane on the left.", tables=("summary",))
    x = np.array(levels)
    lam = main.eigenvalues(k)
    lam_all = [s.eigenvalues[i] for s, i in zip(main.spectra, nz, strict=True)]
    matched = np.array([lam_all[li][main.tracking.order[li]] for li in range(len(levels))])
    per_panel = 7

    def panel(i: int) -> str:
        """Seven curves a panel beyond eight: 'λ₁–λ₇', 'λ₈–λ₁₄', ..."""
        if k <= 8:
            return ""
        first = per_panel * (i // per_panel) + 1
        return f"λ{subscript(first)}–λ{subscript(min(k, first + per_panel - 1))}"

    shifts = LineFigure(
        "eigenvalue_shifts", f"Eigenvalue shifts against asymmetry ({main.name})", "asymmetry p (%)",
        "λᵢ(p) / λᵢ(0) − 1 (%)",
        tuple(Series(f"λ{subscript(i + 1)}", x, 100.0 * (matched[:, i] / lam[0, i] - 1.0), panel=panel(i))
              for i in range(k)),
        caption="How far each eigenvalue moves from its symmetric value as one side of the face grows by p "
        "%; each curve follows one eigenfunction across levels (matched by M-overlap, so a swap of order "
        "does not break a curve).", tables=("eigenvalues", "tracking"))
    series = [Series(f"{r.name}, {operator}", x, r.indices) for r in runs]
    squares = "."
    if compare is not None:
        series.append(Series(f"{compare.name}, {compare_operator}", np.array(_ends(levels)), compare.indices,
                             linestyle="", marker="s"))
        squares = f"; squares: {compare_operator} at the symmetric template and the largest asymmetry."
    index_fig = LineFigure(
        "asymmetry_index", "Spectral asymmetry index against asymmetry", "asymmetry p (%)",
        f"spectral asymmetry index, K = {k} (dimensionless)", tuple(series),
        caption=f"The spectral asymmetry index over the first {k} eigenfunctions at each asymmetry level of "
                "every template: 0 (to round-off) for the perfectly symmetric template, growing with the "
                "asymmetry" + squares,
        tables=("summary",))
    base_fig = LineFigure(
        "baseline", "Classical per-vertex asymmetry (Claes et al. 2011)", "asymmetry p (%)",
        "distance to the mirrored face (mesh units)",
        (Series("RMS", x, np.array([b.rms for b in main.baselines])),
         Series("max", x, np.array([b.max for b in main.baselines]))),
        caption="The classical measure beside the spectral one on the main template: the area-weighted RMS "
                "and the largest distance between each vertex and its mirror image's partner, at each "
                "asymmetry level.",
        tables=("summary",))
    score_fig = BarFigure(
        "scores", "Symmetry score per eigenfunction", tuple(mode_label(i + 1) for i in range(k)),
        {_pct(p): [float(v) for v in main.scores[li]] for li, p in enumerate(levels)},
        ylabel="corr(u, u ∘ mirror) (dimensionless, −1 to 1)", xlabel="eigenfunction",
        caption="How symmetric each eigenfunction of the main template is at each asymmetry level (one "
                "colour per level): +1 symmetric, −1 antisymmetric about the mid-sagittal plane; bars "
                "shrinking towards 0 mean the asymmetry mixes the two kinds.", tables=("scores",))
    figs: list[FigureSpec] = [grid, deformed, displacement, shifts, index_fig, base_fig, score_fig]
    if compare is not None:
        i = np.arange(1, k + 1, dtype=float)
        base = _compared(runs, compare)
        figs.append(LineFigure(
            "operators", f"Eigenvalues of the template, {operator} and {compare_operator} ({base.name})",
            "eigenvalue index i (non-zero modes)", "λᵢ (1 / mesh unit²)",
            (Series(operator, i, base.eigenvalues(k)[0]),
             Series(f"{compare_operator} (default h)", i, compare.eigenvalues(k)[0], linestyle="--")),
            caption=f"The first {k} non-zero eigenvalues of the symmetric template with the cotangent and "
                    "the heat-kernel (diffusion) Laplacian: the report found the two 'not too different'; "
                    "the ledger's test is a factor 1.5.", tables=("operators",)))
    return tuple(figs)


def _report(runs: list[TemplateRun], compare: TemplateRun | None, levels: Sequence[float], k: int,
            operator: str, options: Mapping[str, object], compare_operator: str | None, correspondence: str,
            side: int, band: float | None, tables: Sequence[Table], seconds: float) -> str:
    main = runs[0]
    swaps_text = ", ".join(f"φ{a}↔φ{b} at {p:g} %" for p, a, b in _swaps(main, levels)) or "none"
    if band is None:
        deformation = "plain scaling of the left side's distances to the plane (the report's Fig. 8)"
    else:
        deformation = (f"a smooth transition band {band:g} × the largest plane distance wide across the "
                       "midline")
    beside = f", and `{compare_operator}` (its default h) beside it on {compare.name}" if compare else ""
    template_header = ["template", "faces averaged", "vertices", "triangulation", "symmetry residual",
                       f"index at {_pct(levels[-1])}", "swaps"]
    measures = [(_pct(p), float(main.indices[i]), float(main.subspace[i]), main.baselines[i].rms,
                 main.baselines[i].max, float(main.seconds[i])) for i, p in enumerate(levels)]
    scores = [(f"φ{i + 1}", *(float(main.scores[li][i]) for li in range(len(levels)))) for i in range(k)]
    lines = [
        f"# Symmetry study: {main.name}", "",
        "Templates: each face (or face family in dense correspondence) averaged with its mirror image across "
        f"the estimated mid-sagittal plane; correspondence `{correspondence}`. Asymmetry: side {side} (the "
        f"subject's left, +x) enlarged by p % with {deformation}. Operator `{operator}` {dict(options)}"
        + beside
        + f". K = {k} non-zero eigenfunctions. The data folder holds one real face (the ICT neutral face), "
        "so the report's average of 100 scans is stood in for by the face averaged with generated variants "
        "of it (`face_variants`: smooth random asymmetric deformations, in correspondence by construction).",
        "",
        "## Templates", "",
        markdown_table(template_header,
                       [(r[0], r[1], r[2], r[3], r[5], r[7], r[8]) for r in tables[0].rows()]),
        "",
        "## Asymmetry measures (main template)", "",
        markdown_table(["p (%)", "spectral index", "eigenspace distance", "baseline RMS", "baseline max",
                        "seconds"], measures),
        "", "![index](asymmetry_index.png) ![baseline](baseline.png)", "",
        "## The asymmetric face (the report's Fig. 8)\n\n![displacement](displacement.png)", "",
        "## Eigenfunctions (the report's Fig. 9)\n\n![eigenfunctions](eigenfunctions.png)\n\n"
        "![on the deformed faces](eigenfunctions_deformed.png)", "",
        f"## Order swaps\n\nMain template: {swaps_text}. Every template: the table above and `swaps.csv` "
        "(with the eigenvalue gaps before each swap), `tracking.csv`.", "",
        "## Eigenvalues and scores (main template)\n\n![shifts](eigenvalue_shifts.png) "
        "![scores](scores.png)\n\n"
        + markdown_table(["index", *(_pct(p) for p in levels)], scores, floats=".3f"), ""]
    if compare is not None:
        t = tables[-1]
        lines += [f"## {operator} and {compare_operator} ({compare.name})", "",
                  markdown_table(t.header, t.rows(), floats=".4g"), "", "![operators](operators.png)", ""]
    lines += [f"Tables: {', '.join(f'`{t.name}.csv`' for t in tables)}. Total time {seconds:.1f} s "
              "(without the figures).", ""]
    return "\n".join(lines)
