"""Mesh colour sharpening with five Laplace–Beltrami discretizations (Afrose & Shen 2016), measured.

Four experiments, each on the paper's own procedure:

* **Blurred, then sharpened back** (the paper's figure 8): a sharp colouring
  (a red/blue checkered cube, generated; Spot's piecewise-constant patches)
  is blurred by neighbour averaging and sharpened back by each method over a
  sweep of strengths; RMSE and PSNR to the sharp original and the contrast
  across its colour borders are measured before and after.
* **Texture to vertex colours** (figure 7): the texture of Spot and of the
  ogre is baked into vertex colours on the mesh and on its midpoint
  subdivisions (several resolutions of one surface); the colours are
  compared with the texture itself at random points of the surface, before
  and after sharpening: how much detail the conversion loses, and how much
  of it sharpening restores.
* **An image seen as a grid mesh** (figures 1-2): the five operators
  sharpen an image through :func:`~spmorph.applications.sharpening.sharpen_image`,
  beside the paper's image Laplacian (Eq. 3 with the mask of figure 1(a))
  and Pillow's standard unsharp mask.
* **Time** per method and mesh (the paper's Table 1).

Every strength sweep extends itself past its end while the best strength
sits at an end, and says so.  Real meshes without a ground truth (the ogre
and Bob with baked colours) are rendered before and after, in close-ups.
The paper's claims are restated in the claims ledger with literal tests.
"""

from __future__ import annotations

import time
from collections.abc import Callable, Mapping, Sequence
from dataclasses import asdict, dataclass, field
from functools import partial
from typing import Any, cast

import numpy as np

from .._typing import FloatArray, ProgressCallback
from ..applications.sharpening import (
    ColorSpace,
    blur_colors,
    border_edges,
    color_rmse,
    edge_contrast,
    psnr,
    sharpen,
    sharpen_colors,
    sharpen_image,
)
from ..errors import DataNotFoundError, MeshError, OptionError
from ..geometry import TriMesh, vertex_normals
from ..geometry.sampling import sample_mesh
from ..operators import DiscreteLaplacian, LaplaceOperator, laplacian
from ..operators.sharpening import SHARPENING_METHODS
from .claims import SIMILAR_FACTOR, Claim, judge_all, judge_groups, not_testable
from .results import (
    FigureSpec,
    LineFigure,
    MeshFigure,
    Series,
    StepReporter,
    StudyResult,
    Table,
    markdown_table,
)

__all__ = ["checkered_cube", "SharpeningConfig", "sharpening_study", "VARIANTS", "strength_sweep",
           "StrengthSweep", "subdivide_textured"]

#: The compared variants: the five methods, Meyer with the paper's printed pure Voronoi area, and the paper's
#: printed ``|f_j − f_i|`` form of Desbrun-2.
VARIANTS: tuple[tuple[str, str, dict[str, str]], ...] = (
    *((m, m, {}) for m in SHARPENING_METHODS),
    ("meyer-voronoi", "meyer", {"area": "voronoi"}),
    ("desbrun2-absolute", "desbrun2", {"differences": "absolute"}),
)
SEED = "Afrose & Shen 2016"
#: The paper's Table 1 (milliseconds, MeshLab): method -> (Coca-Cola can, cube, butterfly, reindeer, doll).
PAPER_TABLE_1: dict[str, tuple[int, ...]] = {
    "pinkall": (125, 2463, 55, 2621, 2902), "meyer": (171, 4341, 46, 4151, 5070),
    "mayer": (156, 4136, 62, 3947, 4806), "desbrun1": (156, 4141, 63, 3588, 4383),
    "desbrun2": (171, 4056, 47, 3963, 4851)}
#: A change in one colour channel smaller than one 8-bit level does not count as a change.
_LEVEL = 1.0 / 255.0
#: "restores part of the detail": the RMSE to the texture falls by at least this share (the paper shows a
#: visible
#: recovery; a smaller change cannot be seen in a render).
RESTORED = 0.01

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
    points: list[np.ndarray] = []
    tris: list[np.ndarray] = []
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
    """The initial sweep of strengths s (``c ← c − s κ Δc``); it grows while the best sits at an end."""
    max_extensions: int = 8
    """How many steps a sweep may add past its ends (each one more step of the sweep's own ratio)."""
    cube_n: int = 24
    cube_squares: int = 4
    blur_iterations: int = 1
    border_threshold: float = 0.25
    space: ColorSpace = "srgb"
    timing_repeats: int = 5
    cell_size: tuple[int, int] = (420, 420)
    """Pixel size of each before/after render (close-ups; at least 400 to judge detail)."""
    texture_models: tuple[tuple[str, int], ...] = (("spot", 2), ("ogre", 1))
    """``(dataset, subdivisions)``: textured sample meshes baked at 0..subdivisions midpoint subdivisions."""
    texture_samples: int = 200_000
    """Random surface points where baked and sharpened colours are compared with the texture."""
    image: str = "ogre"
    """The image of the grid-mesh experiment: a sample dataset's texture, or ``"synthetic"``."""
    image_size: int = 256
    """Side in pixels the image is resized to."""
    image_strength: float = 1.0
    """The strength s of the five operators on the image (Pillow's unsharp mask gets percent = 100 s)."""
    unsharp_radius: float = 1.0
    """Radius (pixels) of Pillow's unsharp mask."""
    seed: int = 0
    quick: bool = False

    @classmethod
    def quick_config(cls, seed: int = 0) -> SharpeningConfig:
        """A small cube, five strengths, one subdivision of Spot, a 96-pixel image: seconds.

        Parameters
        ----------
        seed : int, optional
            Seed of the samples.

        Returns
        -------
        SharpeningConfig
            The quick configuration (``quick=True``).
        """
        return cls(strengths=(0.01, 0.05, 0.2, 1.0, 4.0), max_extensions=3, cube_n=12, timing_repeats=1,
                   texture_models=(("spot", 1),), texture_samples=20_000, image_size=96, seed=seed,
                   quick=True)


# -- strength sweeps ---------------------------------------------------------------------------------


@dataclass(frozen=True)
class StrengthSweep:
    """A sweep of strengths with the value at each (lower is better) and how it was extended."""

    strengths: tuple[float, ...]
    values: tuple[float, ...]
    added_below: int
    added_above: int
    at_edge: bool
    """True when the best strength still sits at an end after every allowed extension."""

    @property
    def best(self) -> int:
        """The index of the smallest value."""
        return int(np.argmin(self.values))

    @property
    def best_strength(self) -> float:
        """The strength of the smallest value."""
        return self.strengths[self.best]

    @property
    def best_value(self) -> float:
        """The smallest value."""
        return self.values[self.best]

    def note(self, what: str) -> str:
        """A sentence on the extension, or "" when the sweep was not extended.

        Parameters
        ----------
        what : str
            What was swept, the sentence's subject (``"pinkall on the spot"``).

        Returns
        -------
        str
            The sentence, or "".
        """
        if not (self.added_below or self.added_above):
            return ""
        parts = [f"{n} step{'s' * (n > 1)} {side}" for n, side in ((self.added_below, "below"),
                                                                   (self.added_above, "above")) if n]
        tail = (f"; the best strength ({self.best_strength:.3g}) is still at the end" if self.at_edge else
                f"; the best strength is now inside it ({self.best_strength:.3g})")
        span = f"{self.strengths[0]:.3g}–{self.strengths[-1]:.3g}"
        return f"{what}: the sweep was extended by {' and '.join(parts)} to {span}{tail}."


def strength_sweep(evaluate: Callable[[float], float], strengths: Sequence[float], *,
                   max_extensions: int = 8) -> StrengthSweep:
    """``evaluate`` over ``strengths``, extended past an end while the lowest value sits there.

    Each extension adds one strength beyond the end that holds the minimum,
    a step of the sweep's own geometric ratio (its mean ratio), so a
    log-spaced sweep stays log-spaced; it stops when the minimum is inside,
    or after ``max_extensions`` steps (then ``at_edge`` is True).

    Parameters
    ----------
    evaluate : callable
        ``evaluate(strength) -> float``, the value to minimize (an error).
    strengths : sequence of float
        The strengths to start with, positive.
    max_extensions : int, optional
        Strengths that may be added past the ends.

    Returns
    -------
    StrengthSweep
        The strengths (ascending), their values and how the sweep was extended.

    Raises
    ------
    OptionError
        No strengths, or one that is not positive.

    Examples
    --------
    >>> sweep = strength_sweep(lambda s: (np.log10(s) - 2.0) ** 2, [0.1, 1.0, 10.0])
    >>> sweep.best_strength, sweep.added_above, sweep.at_edge
    (100.0, 2, False)
    """
    s = sorted(float(x) for x in strengths)
    if not s or s[0] <= 0:
        raise OptionError(f"strengths must be positive numbers; got {list(strengths)}")
    values = [float(evaluate(x)) for x in s]
    ratio = (s[-1] / s[0]) ** (1.0 / (len(s) - 1)) if len(s) > 1 and s[-1] > s[0] else 2.0
    below = above = 0
    while below + above < max_extensions and len(s) > 1:
        i = int(np.argmin(values))
        if 0 < i < len(s) - 1:
            break
        if i == 0:
            s.insert(0, s[0] / ratio)
            values.insert(0, float(evaluate(s[0])))
            below += 1
        else:
            s.append(s[-1] * ratio)
            values.append(float(evaluate(s[-1])))
            above += 1
    i = int(np.argmin(values))
    return StrengthSweep(tuple(s), tuple(values), below, above, len(s) > 1 and i in (0, len(s) - 1))


# -- textured meshes at several resolutions -------------------------------------------------------------


def subdivide_textured(vertices: FloatArray, faces: np.ndarray, corner_uvs: FloatArray
                       ) -> tuple[FloatArray, np.ndarray, FloatArray]:
    """One midpoint (1-to-4) subdivision of a mesh with per-corner texture coordinates.

    A new vertex at the middle of every edge; each face ``(a, b, c)`` becomes
    ``(a, ab, ca)``, ``(ab, b, bc)``, ``(ca, bc, c)`` and ``(ab, bc, ca)``,
    and each new corner's texture coordinate is the mean of the face's two
    corner coordinates it lies between (per face, so UV seams stay seams).
    The surface is the same (flat triangles split in their planes).

    Parameters
    ----------
    vertices : (n, 3) ndarray
        The vertex positions.
    faces : (m, 3) ndarray of int
        The triangles.
    corner_uvs : (m, 3, 2) ndarray
        The texture coordinates of each face's corners.

    Returns
    -------
    vertices : (n + e, 3) ndarray
        The old vertices, then one per edge (``e`` edges).
    faces : (4m, 3) ndarray of int
        Four triangles per old one.
    corner_uvs : (4m, 3, 2) ndarray
        Their corners' texture coordinates.

    Examples
    --------
    >>> V = np.array([[0.0, 0, 0], [1, 0, 0], [0, 1, 0]])
    >>> uv = np.array([[[0.0, 0], [1, 0], [0, 1]]])
    >>> V2, F2, uv2 = subdivide_textured(V, np.array([[0, 1, 2]]), uv)
    >>> V2.shape, F2.shape, uv2[3].tolist()
    ((6, 3), (4, 3), [[0.5, 0.0], [0.5, 0.5], [0.0, 0.5]])
    """
    V = np.asarray(vertices, dtype=np.float64)
    F = np.asarray(faces, dtype=np.int64)
    UV = np.asarray(corner_uvs, dtype=np.float64)
    n = V.shape[0]
    pairs = np.stack([F[:, [0, 1]], F[:, [1, 2]], F[:, [2, 0]]], axis=1)  # (m, 3, 2): edges ab, bc, ca
    keys = np.sort(pairs, axis=2)
    unique, inverse = np.unique(keys.reshape(-1, 2), axis=0, return_inverse=True)
    mid = n + inverse.reshape(-1, 3)
    V2 = np.vstack([V, 0.5 * (V[unique[:, 0]] + V[unique[:, 1]])])
    a, b, c = F[:, 0], F[:, 1], F[:, 2]
    ab, bc, ca = mid[:, 0], mid[:, 1], mid[:, 2]
    F2 = np.concatenate([np.stack(t, axis=1) for t in ((a, ab, ca), (ab, b, bc), (ca, bc, c), (ab, bc, ca))])
    ua, ub, uc = UV[:, 0], UV[:, 1], UV[:, 2]
    uab, ubc, uca = 0.5 * (ua + ub), 0.5 * (ub + uc), 0.5 * (uc + ua)
    UV2 = np.concatenate([np.stack(t, axis=1) for t in ((ua, uab, uca), (uab, ub, ubc), (uca, ubc, uc),
                                                         (uab, ubc, uca))])
    return V2, F2, UV2


@dataclass
class _Textured:
    """One resolution of a textured model: the mesh with baked colours and the texture at surface samples."""

    model: str
    level: int
    mesh: TriMesh
    faces: np.ndarray  # (S,) face of each sample
    weights: FloatArray  # (S, 3) barycentric
    truth: FloatArray  # (S, 3) texture colour at each sample

    def rmse(self, colours: FloatArray) -> float:
        F = np.asarray(self.mesh.faces)[self.faces]
        at = np.einsum("sc,scd->sd", self.weights, np.asarray(colours)[F])
        return float(np.sqrt(np.mean((at - self.truth) ** 2)))

    def contrast(self, colours: FloatArray) -> float:
        """The colours' spread over the surface relative to the texture's (1 = all of its variation)."""
        F = np.asarray(self.mesh.faces)[self.faces]
        at = np.einsum("sc,scd->sd", self.weights, np.asarray(colours)[F])
        return float(np.mean(at.std(axis=0)) / max(float(np.mean(self.truth.std(axis=0))), 1e-300))


def _textured_levels(model: str, levels: int, samples: int, gen: np.random.Generator) -> list[_Textured]:
    from ..io import datasets, parse_obj
    from ..io.texture import bake_texture_colors, load_texture, sample_bilinear

    info = datasets.info(model)
    if not info.texture:
        raise OptionError(f"sample mesh {model!r} has no texture; textured ones: spot, ogre, bob")
    path = datasets.path(model)
    obj = parse_obj(path, path.read_bytes())
    if not (obj.corner_uv >= 0).all():
        raise MeshError(f"{path.name}: some face corners have no texture coordinate; the study needs all of "
                        "them")
    image = load_texture(path.parent / info.texture)[:, :, :3]
    V, F, UV = obj.vertices, obj.faces, obj.uv_table[obj.corner_uv]
    out = []
    for level in range(levels + 1):
        if level:
            V, F, UV = subdivide_textured(V, F, UV)
        colours = bake_texture_colors(image, F, UV, V.shape[0])
        mesh = TriMesh(V, F, colors=colours)
        # barycentric=True adds the sample weights to the (points, faces) pair
        _, faces, weights = cast(tuple[FloatArray, np.ndarray, FloatArray],
                                 sample_mesh(mesh, samples, rng=gen, barycentric=True))
        uv = np.einsum("sc,scd->sd", weights, UV[faces])
        out.append(_Textured(model, level, mesh, faces, weights, sample_bilinear(image, uv)))
    return out


# -- images ------------------------------------------------------------------------------------------------


def _synthetic_image(size: int) -> FloatArray:
    """A test image with sharp and smooth detail: squares, a disk, rings and a gradient (RGB in [0, 1])."""
    y, x = np.mgrid[0:size, 0:size] / max(size - 1, 1)
    r = np.hypot(x - 0.65, y - 0.35)
    img = np.stack([0.2 + 0.6 * x, 0.3 + 0.4 * y, 0.5 + 0.3 * np.sin(18 * r)], axis=2)
    img[(x < 0.4) & (y > 0.55)] = (0.9, 0.8, 0.2)
    img[(np.hypot(x - 0.2, y - 0.25) < 0.12)] = (0.1, 0.2, 0.6)
    checker = ((np.floor(x * 12) + np.floor(y * 12)) % 2 == 0) & (x > 0.55) & (y > 0.6)
    img[checker] = (0.95, 0.95, 0.95)
    return np.clip(img, 0.0, 1.0)


def _study_image(cfg: SharpeningConfig) -> tuple[str, FloatArray]:
    from PIL import Image

    if cfg.image != "synthetic":
        from ..io import datasets
        from ..io.texture import load_texture

        try:
            info = datasets.info(cfg.image)
            if info.texture:
                pixels = load_texture(datasets.path(cfg.image).parent / info.texture)[:, :, :3]
                im = Image.fromarray(np.rint(pixels * 255).astype(np.uint8))
                im = im.resize((cfg.image_size, cfg.image_size), Image.Resampling.LANCZOS)
                return f"{cfg.image} texture", np.asarray(im, dtype=np.float64) / 255.0
        except DataNotFoundError:
            pass
    return "synthetic image", _synthetic_image(cfg.image_size)


def _unsharp_mask(image: FloatArray, radius: float, strength: float) -> FloatArray:
    """Pillow's ``ImageFilter.UnsharpMask`` (threshold 0, percent = 100 s) on the 8-bit image, in [0, 1]."""
    from PIL import Image, ImageFilter

    im = Image.fromarray(np.rint(np.asarray(image) * 255).astype(np.uint8))
    out = im.filter(ImageFilter.UnsharpMask(radius=radius, percent=int(round(100 * strength)), threshold=0))
    return np.asarray(out, dtype=np.float64) / 255.0


def _image_laplacian_sharpening(image: FloatArray) -> FloatArray:
    """The paper's Eq. 3 with its Fig. 1(a) mask: ``g = f − ∇²f``, ``∇²f`` the four-neighbour Laplacian."""
    from scipy.ndimage import convolve

    mask = np.array([[0.0, 1.0, 0.0], [1.0, -4.0, 1.0], [0.0, 1.0, 0.0]])
    f = np.asarray(image, dtype=np.float64)
    lap = np.stack([convolve(f[:, :, c], mask, mode="nearest") for c in range(f.shape[2])], axis=2)
    return f - lap


def _gradient_energy(image: FloatArray) -> float:
    """Mean magnitude of the image gradient (central differences, per channel): a measure of sharpness."""
    gy, gx = np.gradient(np.asarray(image, dtype=np.float64), axis=(0, 1))
    return float(np.mean(np.hypot(gx, gy)))


def _agreement(change: FloatArray, reference: FloatArray) -> tuple[float, float, int]:
    """(share of equal signs where both change by more than one 8-bit level, correlation, pixels compared)."""
    a, b = np.asarray(change).ravel(), np.asarray(reference).ravel()
    both = (np.abs(a) > _LEVEL) & (np.abs(b) > _LEVEL)
    share = float(np.mean(np.sign(a[both]) == np.sign(b[both]))) if both.any() else float("nan")
    corr = float(np.corrcoef(a, b)[0, 1]) if a.std() > 0 and b.std() > 0 else float("nan")
    return share, corr, int(both.sum())


# -- rendering helpers -----------------------------------------------------------------------------------


def _slug(name: str) -> str:
    return name.replace(" ", "_")


def _closeup(mesh: TriMesh, colours: FloatArray, zoom: float = 0.45) -> dict[str, tuple[float, float, float]]:
    """A close-up camera on the most detailed part of the colours: the crop where sharpening can be judged.

    The focus is the vertex whose neighbourhood has the most colour change
    (the summed colour jumps of its edges, averaged twice over the 1-ring);
    the camera looks at it along its normal from ``zoom`` times the mesh's
    diagonal, with +y up.
    """
    E = np.asarray(mesh.edges)
    c = np.asarray(colours)[:, :3]
    jump = np.linalg.norm(c[E[:, 0]] - c[E[:, 1]], axis=1)
    detail: FloatArray = (np.bincount(E[:, 0], jump, mesh.n_vertices)
                          + np.bincount(E[:, 1], jump, mesh.n_vertices)).astype(np.float64)
    detail = blur_colors(mesh, detail[:, None], iterations=2)[:, 0]
    focus = int(np.argmax(detail))
    V = np.asarray(mesh.vertices)
    normal = vertex_normals(mesh)[focus]
    diagonal = float(np.linalg.norm(V.max(axis=0) - V.min(axis=0)))
    up = np.array([0.0, 1.0, 0.0])
    if abs(float(normal @ up)) > 0.95:
        up = np.array([0.0, 0.0, -1.0])
    point = V[focus]
    return {"position": tuple(point + zoom * diagonal * normal), "focal_point": tuple(point),
            "view_up": tuple(up)}


def _cube_camera() -> dict[str, tuple[float, float, float]]:
    """The cube from a corner, close enough that the border squares fill the view."""
    return {"position": (1.75, 1.55, 1.85), "focal_point": (0.78, 0.7, 0.8), "view_up": (0.0, 1.0, 0.0)}


def _panels(fields: Sequence[FloatArray], titles: Sequence[str], per_row: int
            ) -> tuple[tuple[tuple[FloatArray | None, ...], ...], tuple[tuple[str | None, ...], ...]]:
    """Before/after renders in rows of ``per_row`` large panels, each with its label above it."""
    rows = [tuple(fields[i : i + per_row]) for i in range(0, len(fields), per_row)]
    names = [tuple(titles[i : i + per_row]) for i in range(0, len(titles), per_row)]
    return tuple(r + (None,) * (per_row - len(r)) for r in rows), tuple(n + (None,) * (per_row - len(n))
                                                                        for n in names)


def _load(name: str) -> TriMesh:
    from ..io import datasets

    return datasets.load(name)


def _sharpen_fresh(mesh: TriMesh, method: str, options: Mapping[str, Any]) -> None:
    fresh = TriMesh(mesh.vertices, mesh.faces, colors=mesh.colors)  # nothing cached: assembly from scratch
    sharpen(fresh, method, strength=0.1, **options)


def _timed(fn: Callable[[], object], repeats: int) -> float:
    runs = []
    for _ in range(max(1, repeats)):
        t = time.perf_counter()
        fn()
        runs.append(time.perf_counter() - t)
    return float(np.median(runs))


# -- the study ----------------------------------------------------------------------------------------------


@dataclass
class _State:
    """What the experiments measured, for the tables, the figures, the ledger and the report."""

    cfg: SharpeningConfig
    skipped: list[str] = field(default_factory=list)
    notes: list[str] = field(default_factory=list)
    sweep_rows: list[tuple] = field(default_factory=list)
    best_rows: list[tuple] = field(default_factory=list)
    texture_rows: list[tuple] = field(default_factory=list)
    image_rows: list[tuple] = field(default_factory=list)
    timing_rows: list[tuple] = field(default_factory=list)
    geometry_kept: dict[str, bool] = field(default_factory=dict)
    # mesh -> (built, obtuse, max rel diff)
    voronoi: dict[str, tuple[bool, float, float]] = field(default_factory=dict)
    figures: list[FigureSpec] = field(default_factory=list)
    best_strength: dict[tuple[str, str], float] = field(default_factory=dict)
    image_name: str = ""
    image_exact: float = float("nan")
    image_sharpness: tuple[float, float] = (float("nan"), float("nan"))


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
        ``texture`` (figure 7: colours against the texture per model,
        resolution and method), ``image`` (figures 1-2: the operators on an
        image against the unsharp mask), ``timing``; the claims ledger;
        figures (RMSE against strength, close-up renders before and after,
        the image panels); a Markdown report.

    References
    ----------
    Z. Afrose and Y. Shen, "Mesh color sharpening", Advances in Engineering
    Software 91, 2016, pp. 36–43.

    Examples
    --------
    >>> cfg = SharpeningConfig(strengths=(0.1, 0.3), cube_n=6, cube_squares=2, timing_repeats=1,
    ...                        texture_models=(), image="synthetic", image_size=24, quick=True)
    >>> res = sharpening_study(cfg, synthetic=[("cube", checkered_cube(6, 2))], real=[])
    >>> sorted(set(res.table("best").column("method").tolist()))[:2]
    ['desbrun1', 'desbrun2']
    """
    cfg = config
    if not cfg.strengths or min(cfg.strengths) <= 0:
        raise OptionError(f"strengths must be positive numbers; got {list(cfg.strengths)}")
    st = _State(cfg)
    if synthetic is None:
        synthetic = [("checkered cube", checkered_cube(cfg.cube_n, cfg.cube_squares))]
        try:
            synthetic.append(("spot", _load("spot_colors")))
        except DataNotFoundError as exc:
            st.skipped.append(f"Spot (spot_vertex_colors.ply) skipped: {exc}")
    if real is None:
        real = []
        for name, ds in (("ogre", "ogre_colors"), ("bob", "bob_colors")):
            try:
                real.append((name, _load(ds)))
            except DataNotFoundError as exc:
                st.skipped.append(f"{name} skipped: {exc}")
    for name, mesh in [*synthetic, *real]:
        if mesh.colors is None:
            raise OptionError(f"study mesh {name!r} has no vertex colours")
    gen = np.random.default_rng(cfg.seed)
    textured: list[list[_Textured]] = []
    for model, levels in cfg.texture_models:
        try:
            textured.append(_textured_levels(model, int(levels), cfg.texture_samples, gen))
        except DataNotFoundError as exc:
            st.skipped.append(f"{model} (texture experiment) skipped: {exc}")
    total = (len(synthetic) * len(VARIANTS) + sum(len(t) for t in textured) * len(SHARPENING_METHODS)
             + len(real) + 1 + len(VARIANTS))
    tick = StepReporter(total, progress)

    for mesh_name, mesh in synthetic:
        _blurred_experiment(st, mesh_name, mesh, tick)
    for textured_levels in textured:
        _texture_experiment(st, textured_levels, tick)
    ref = "spot" if any(n == "spot" for n, _ in synthetic) else synthetic[0][0]
    for mesh_name, mesh in real:
        _real_renders(st, mesh_name, mesh, ref)
        tick(f"{mesh_name}: renders")
    _image_experiment(st)
    tick("image")
    names = {n for n, _ in [*synthetic, *real]}  # a textured model is timed unless its baked twin is there
    all_meshes = [*synthetic, *real,
                  *((lv[0].model, lv[0].mesh) for lv in textured if lv[0].model not in names)]
    for label, method, options in VARIANTS:
        for mesh_name, mesh in all_meshes:
            try:
                seconds = _timed(partial(_sharpen_fresh, mesh, method, options), cfg.timing_repeats)
            except MeshError:
                continue  # the pure Voronoi area fails on this mesh (reported with the Voronoi claim)
            st.timing_rows.append((label, mesh_name, mesh.n_vertices, seconds * 1e3))
        tick(f"timing {label}")
    for mesh_name, mesh in all_meshes:
        out = sharpen(mesh, "desbrun2", strength=0.5)
        st.geometry_kept[mesh_name] = bool(np.array_equal(out.vertices, mesh.vertices)
                                           and np.array_equal(out.faces, mesh.faces))
        _voronoi_check(st, mesh_name, mesh)

    tables = _tables(st, synthetic)
    claims = _claims(st, synthetic, textured)
    report = _report(st, synthetic, real, textured, tables, ref)
    params = {**{k: (list(v) if isinstance(v, tuple) else v) for k, v in asdict(cfg).items()},
              "skipped": st.skipped, "synthetic": [n for n, _ in synthetic], "real": [n for n, _ in real]}
    return StudyResult("sharpening", tuple(tables), tuple(st.figures), report, params, claims=tuple(claims))


def _voronoi_check(st: _State, name: str, mesh: TriMesh) -> None:
    """Whether the paper's pure Voronoi area builds on ``mesh``, and how it compares.

    Records its share of obtuse triangles and how far the Voronoi area is from the mixed area (largest
    relative difference per vertex).
    """
    obtuse = mesh.quality.n_obtuse / max(mesh.n_faces, 1)
    try:
        a = cast(LaplaceOperator, laplacian(mesh, "meyer", area="voronoi")).mass.diagonal()
    except MeshError:
        st.voronoi[name] = (False, obtuse, float("nan"))
        return
    b = cast(LaplaceOperator, laplacian(mesh, "meyer")).mass.diagonal()
    st.voronoi[name] = (True, obtuse, float(np.max(np.abs(a - b) / b)))


def _variant_op(mesh: TriMesh, label: str, method: str, options: dict[str, str],
                st: _State) -> DiscreteLaplacian | None:
    try:
        return laplacian(mesh, method, **options)
    except MeshError as exc:
        st.notes.append(f"{label} cannot be built on {mesh.n_vertices}-vertex mesh: "
                        f"{str(exc).split(';')[0]}.")
        return None


def _blurred_experiment(st: _State, mesh_name: str, mesh: TriMesh, tick: Callable[[str], None]) -> None:
    cfg = st.cfg
    original = np.asarray(mesh.colors)[:, :3]
    blurred = blur_colors(mesh, original, iterations=cfg.blur_iterations)
    blurred_mesh = mesh.replace(colors=blurred)
    borders = border_edges(mesh, original, cfg.border_threshold)
    c0 = edge_contrast(mesh, original, borders)
    before = (color_rmse(blurred, original), psnr(blurred, original), edge_contrast(mesh, blurred, borders))
    curves = []
    fields = {"original": original, "blurred": blurred}
    for label, method, options in VARIANTS:
        op = _variant_op(blurred_mesh, label, method, options, st)
        if op is None:
            tick(f"{mesh_name}: {label} (not built)")
            continue

        def result(s: float, op: DiscreteLaplacian = op, method: str = method) -> FloatArray:
            return sharpen_colors(blurred_mesh, blurred, method, strength=s, operator=op, space=cfg.space)

        def rmse(s: float, result: Callable[[float], FloatArray] = result) -> float:
            return color_rmse(result(s), original)

        sweep = strength_sweep(rmse, cfg.strengths, max_extensions=cfg.max_extensions)
        note = sweep.note(f"{label} on the {mesh_name}")
        if note:
            st.notes.append(note)
        for s in sweep.strengths:
            out = result(s)
            k = edge_contrast(mesh, out, borders)
            st.sweep_rows.append((mesh_name, label, s, color_rmse(out, original), psnr(out, original), k,
                                  k / c0))
        out = result(sweep.best_strength)
        st.best_strength[(mesh_name, label)] = sweep.best_strength
        after = (sweep.best_value, psnr(out, original), edge_contrast(mesh, out, borders))
        st.best_rows.append((mesh_name, label, sweep.best_strength, before[0], after[0], before[1], after[1],
                             before[2] / c0, after[2] / c0, after[0] < before[0], sweep.at_edge))
        curves.append(Series(label, np.array(sweep.strengths), np.array(sweep.values)))
        if label in SHARPENING_METHODS:
            fields[f"{label}, s = {sweep.best_strength:.3g}"] = out
        tick(f"{mesh_name}: {label}")
    lo = min(min(c.x) for c in curves)
    hi = max(max(c.x) for c in curves)
    curves.insert(0, Series("blurred (no sharpening)", np.array([lo, hi]), np.full(2, before[0]), marker="",
                            linestyle="--"))
    st.figures.append(LineFigure(
        f"rmse_{_slug(mesh_name)}", f"Blurred {mesh_name} sharpened back: RMSE to the original",
        "strength s (dimensionless, c ← c − s κ Δc, κ = n / trace(−Δ))",
        f"colour RMSE ({cfg.space} values in [0, 1])",
        tuple(curves), logx=True,
        caption=f"The {mesh_name} ({mesh.n_vertices} vertices) blurred by neighbour averaging, then "
                "sharpened back by each method over a sweep of strengths (extended past its ends while the "
                "best sat there): the RMS colour difference to the sharp original (lower is better). The "
                "flat dashed line is the blurred colours; a curve below it undid part of the blur, and its "
                "minimum is the best strength.",
        tables=("sweep", "best")))
    camera = _cube_camera() if mesh_name == "checkered cube" else _closeup(mesh, original)
    cells, labels = _panels(list(fields.values()), list(fields), 4)
    st.figures.append(MeshFigure(
        f"renders_{_slug(mesh_name)}",
        f"{mesh_name} (close-up): original, blurred, each method at its best strength",
        (mesh,), cells, cell_titles=labels, cell_size=cfg.cell_size, render_options={"camera": camera},
        caption=f"A close-up of the {mesh_name}'s own vertex colours where they change most: the sharp "
                "original, the blurred input and each method's result at the strength that best undid the "
                "blur (lowest RMSE). Crisper borders between the colour patches, without halos, mean a "
                "better method.",
        tables=("best",)))


def _texture_experiment(st: _State, levels: list[_Textured], tick: Callable[[str], None]) -> None:
    cfg = st.cfg
    model = levels[0].model
    curves: list[Series] = []
    rows_fields: list[tuple[FloatArray, ...]] = []
    row_titles: list[str] = []
    cell_titles: list[tuple[str, ...]] = []
    camera = _closeup(levels[-1].mesh, np.asarray(levels[-1].mesh.colors))
    for lv in levels:
        baked = np.asarray(lv.mesh.colors)[:, :3]
        rmse0, contrast0 = lv.rmse(baked), lv.contrast(baked)
        panel = f"{lv.mesh.n_vertices} vertices"
        first = len(curves)
        row, titles = [baked], ["baked from the texture"]
        for method in SHARPENING_METHODS:
            op = laplacian(lv.mesh, method)

            def result(s: float, op: DiscreteLaplacian = op, method: str = method, lv: _Textured = lv,
                       baked: FloatArray = baked) -> FloatArray:
                return sharpen_colors(lv.mesh, baked, method, strength=s, operator=op, space=cfg.space)

            def rmse(s: float, result: Callable[[float], FloatArray] = result, lv: _Textured = lv) -> float:
                return lv.rmse(result(s))

            sweep = strength_sweep(rmse, cfg.strengths, max_extensions=cfg.max_extensions)
            note = sweep.note(f"{method} on {model} at {lv.mesh.n_vertices} vertices")
            if note:
                st.notes.append(note)
            out = result(sweep.best_strength)
            st.texture_rows.append((model, lv.level, lv.mesh.n_vertices, method, sweep.best_strength, rmse0,
                                    sweep.best_value, contrast0, lv.contrast(out), sweep.best_value < rmse0,
                                    sweep.at_edge))
            curves.append(Series(method, np.array(sweep.strengths), np.array(sweep.values), panel=panel))
            row.append(out)
            titles.append(f"{method}, s = {sweep.best_strength:.3g}")
            tick(f"{model} ({lv.mesh.n_vertices} vertices): {method}")
        span = np.array([min(c.x.min() for c in curves[first:]), max(c.x.max() for c in curves[first:])])
        curves.insert(first,
                      Series("baked (no sharpening)", span, np.full(2, rmse0), marker="", linestyle="--",
                             panel=panel))
        rows_fields.append(tuple(row))
        row_titles.append(f"{lv.mesh.n_vertices} vertices")
        cell_titles.append(tuple(titles))
    st.figures.append(LineFigure(
        f"texture_rmse_{model}",
        f"{model}: vertex colours baked from the texture, sharpened, against the texture",
        "strength s (dimensionless, c ← c − s κ Δc)",
        "RMSE to the texture over the surface (values in [0, 1])",
        tuple(curves), logx=True,
        caption=f"The {model}'s texture baked into vertex colours on the mesh and its midpoint subdivisions "
                f"(one panel per resolution), compared with the texture itself at {cfg.texture_samples} "
                "random points of the surface (the colours interpolated linearly over each triangle), before "
                "(dashed) and after sharpening by each method: a curve below the dashed line restored some "
                "of the texture's detail.",
        tables=("texture",)))
    st.figures.append(MeshFigure(
        f"texture_renders_{model}", f"{model} (close-up): baked vertex colours at each resolution, sharpened",
        tuple(lv.mesh for lv in levels), tuple(rows_fields), row_titles=tuple(row_titles),
        cell_titles=tuple(cell_titles), cell_size=st.cfg.cell_size, render_options={"camera": camera},
        caption=f"A close-up of the {model} where its texture has the most detail: the colours baked into "
                "the vertices (left) at each resolution (rows), and each method's result at the strength "
                "closest to the texture. Coarser meshes lose detail between the vertices; sharpening "
                "restores contrast.",
        tables=("texture",)))


def _real_renders(st: _State, mesh_name: str, mesh: TriMesh, ref: str) -> None:
    cfg = st.cfg
    strength = {m: st.best_strength[(ref, m)] for m in SHARPENING_METHODS}
    colours = np.asarray(mesh.colors)[:, :3]
    row = [colours] + [np.asarray(sharpen(mesh, m, strength=strength[m], space=cfg.space).colors)[:, :3]
                       for m in SHARPENING_METHODS]
    cells, labels = _panels(row, ("original", *(f"{m}, s = {strength[m]:.3g}" for m in SHARPENING_METHODS)),
                            3)
    st.figures.append(MeshFigure(
        f"renders_{_slug(mesh_name)}",
        f"{mesh_name} (close-up) before and after sharpening (strength per method: "
        f"best on {ref})", (mesh,), cells, cell_titles=labels, cell_size=cfg.cell_size,
        render_options={"camera": _closeup(mesh, colours)},
        caption=f"A close-up of the {mesh_name}'s vertex colours ({mesh.n_vertices} vertices) where they "
                "change most, as read, then sharpened by each method at the strength that best undid a blur "
                f"on {ref} (no ground truth exists here): look for crisper detail and for halos or speckle.",
        tables=("best",)))


def _image_experiment(st: _State) -> None:
    cfg = st.cfg
    name, image = _study_image(cfg)
    st.image_name = name
    s = cfg.image_strength
    unsharp = _unsharp_mask(image, cfg.unsharp_radius, s)
    paper = np.clip(_image_laplacian_sharpening(image), 0.0, 1.0)
    # the premise: on the grid, Pinkall's update with c = −1 (no normalization) is Eq. 3 with the Fig. 1(a)
    # mask
    literal = sharpen_image(image, "pinkall", strength=1.0, normalize=False, clamp=False)
    exact = _image_laplacian_sharpening(image)
    st.image_exact = float(np.abs(literal[1:-1, 1:-1] - exact[1:-1, 1:-1]).max())
    g0 = _gradient_energy(image)
    st.image_sharpness = (g0, _gradient_energy(paper))
    panels, titles = [image, unsharp, paper], ["original", f"Pillow unsharp mask ({round(100 * s)} %)",
                                               "Eq. 3, Fig. 1(a) mask"]
    for method in SHARPENING_METHODS:
        out = sharpen_image(image, method, strength=s, space=cfg.space)
        share, corr, count = _agreement(out - image, unsharp - image)
        st.image_rows.append((name, method, s, _gradient_energy(out) / g0, share, corr, count))
        panels.append(out)
        titles.append(f"{method}, s = {s:g}")
    share, corr, count = _agreement(paper - image, unsharp - image)
    st.image_rows.append((name, "Eq. 3, Fig. 1(a) mask", float("nan"), _gradient_energy(paper) / g0, share,
                          corr, count))
    st.image_rows.append((name, "Pillow unsharp mask", s, _gradient_energy(unsharp) / g0, 1.0, 1.0, count))
    from ..applications.sharpening import image_mesh

    mesh = image_mesh(image)
    flat = [np.asarray(p)[::-1].reshape(mesh.n_vertices, 3) for p in panels]
    cells, labels = _panels(flat, titles, 4)
    h = cfg.image_size - 1
    camera = {"position": (h / 2, h / 2, 1.9 * h), "focal_point": (h / 2, h / 2, 0.0),
              "view_up": (0.0, 1.0, 0.0)}
    st.figures.append(MeshFigure(
        "image_sharpening", f"The {name} as a grid mesh: the five operators beside an unsharp mask",
        (mesh,), cells, cell_titles=labels, cell_size=cfg.cell_size, render_options={"camera": camera},
        caption=f"The {name} ({cfg.image_size} x {cfg.image_size} pixels) seen as a mesh with one vertex per "
                f"pixel (the paper's figures 1-2): the original, Pillow's standard unsharp mask (radius "
                f"{cfg.unsharp_radius:g} pixel), the paper's image Laplacian sharpening g = f − ∇²f, and "
                f"each mesh operator at strength {s:g}. On this grid the cotangent forms reduce to the "
                "four-neighbour image Laplacian; Mayer's weights also reach the diagonal neighbours.",
        tables=("image",)))


# -- tables, claims, report ------------------------------------------------------------------------------


def _tables(st: _State, synthetic: Sequence[tuple[str, TriMesh]]) -> list[Table]:
    sweep = Table.from_rows("sweep", ("mesh", "method", "strength", "rmse", "psnr_db", "border_contrast",
                                      "border_contrast_ratio"), st.sweep_rows,
                            "one row per synthetic mesh, method and strength: the blurred colours sharpened "
                            "back, compared with the sharp original")
    best = Table.from_rows("best",
                           ("mesh", "method", "best_strength", "rmse_before", "rmse_after", "psnr_before_db",
                            "psnr_after_db", "contrast_ratio_before", "contrast_ratio_after", "improved",
                            "best_at_sweep_end"),
                           st.best_rows,
                           "per synthetic mesh and method: the strength with the lowest RMSE, and the "
                           "measures before (blurred) and after sharpening; contrast ratio 1 is the "
                           "original's")
    winners_rows = []
    for mesh_name, _ in synthetic:
        rows = [r for r in st.best_rows if r[0] == mesh_name and r[1] in SHARPENING_METHODS]
        by_rmse = min(rows, key=lambda r: r[4])
        by_contrast = min(rows, key=lambda r: abs(r[8] - 1.0))
        winners_rows.append((mesh_name, by_rmse[1], by_rmse[4], by_rmse[6], by_contrast[1], by_contrast[8]))
    winners = Table.from_rows("winners", ("mesh", "best_by_rmse", "rmse", "psnr_db", "best_by_contrast",
                                          "contrast_ratio"), winners_rows,
                              "per synthetic mesh: the method with the lowest RMSE at its best strength, and "
                              "the one whose border contrast there comes closest to the original's")
    texture = Table.from_rows("texture", ("model", "subdivisions", "n_vertices", "method", "best_strength",
                                          "rmse_baked", "rmse_sharpened", "contrast_baked",
                                          "contrast_sharpened", "improved", "best_at_sweep_end"),
                              st.texture_rows,
                              "per textured model, resolution and method: RMS difference to the texture at "
                              "random surface points of the baked vertex colours and of the best sharpened "
                              "ones, and the colours' spread relative to the texture's (1 = all of its "
                              "variation)")
    image = Table.from_rows("image", ("image", "method", "strength", "sharpness_ratio", "sign_agreement",
                                      "change_correlation", "pixels_compared"), st.image_rows,
                            "per operator on the image seen as a grid mesh: mean gradient magnitude relative "
                            "to the original's, the share of pixel channels whose change has the sign of "
                            "Pillow's unsharp mask's (where both change by more than one 8-bit level), and "
                            "the correlation of the two changes")
    timing = Table.from_rows("timing", ("method", "mesh", "n_vertices", "milliseconds"), st.timing_rows,
                             "median wall time of spmorph.sharpen on a fresh TriMesh (operator assembly from "
                             "positions and three channels, one iteration)")
    return [sweep, best, winners, texture, image, timing]


def _best(st: _State, mesh: str) -> dict[str, tuple[float, float]]:
    """Method -> (RMSE before, RMSE after at the best strength) on a blurred synthetic mesh."""
    return {r[1]: (r[3], r[4]) for r in st.best_rows if r[0] == mesh}


def _claims(st: _State, synthetic: Sequence[tuple[str, TriMesh]],
            textured: list[list[_Textured]]) -> list[Claim]:
    out: list[Claim] = []
    five = SHARPENING_METHODS
    cube = "checkered cube" if any(n == "checkered cube" for n, _ in synthetic) else None
    where = "Sec. 5, Fig. 8 text"
    claim = "All five discretizations sharpen the blurred checkered cube."
    test = ("per method: at its best strength the RMSE to the sharp cube falls and the contrast across the "
            "squares' borders rises")
    if cube is None:
        out += [not_testable(SEED, where, claim, test, "the run has no checkered cube")]
    else:
        rows = {r[1]: r for r in st.best_rows if r[0] == cube and r[1] in five}
        out.append(judge_all(SEED, where, claim, test,
                             {m: r[4] < r[3] and r[8] > r[7] for m, r in rows.items()},
                             measured="RMSE " + ", ".join(f"{m} {r[3]:.3g} → {r[4]:.3g}"
                                                          for m, r in rows.items())))
        b = _best(st, cube)
        claim = "Meyer and Desbrun-2 sharpen the cube better than Pinkall, Mayer and Desbrun-1."
        test = "each of meyer and desbrun2 reaches a lower best RMSE than each of pinkall, mayer and desbrun1"
        cases = {f"{a} < {o}": b[a][1] < b[o][1] for a in ("meyer", "desbrun2")
                 for o in ("pinkall", "mayer", "desbrun1")}
        out.append(judge_all(SEED, where, claim, test, cases,
                             measured="best RMSE: " + ", ".join(f"{m} {b[m][1]:.4g}" for m in five)))
        where = "Sec. 3.4, Eq. 15"
        claim = "Desbrun-2 as printed (absolute differences |f_j − f_i|) sharpens."
        test = ("on the blurred cube the printed form's best RMSE is below the blurred colours' by at least "
                "1 %")
        if "desbrun2-absolute" in b:
            before, after = b["desbrun2-absolute"]
            out.append(judge_all(SEED, where, claim, test, {"cube": after < 0.99 * before},
                                 measured=f"RMSE {before:.4g} → {after:.4g} at s = "
                                          f"{st.best_strength[(cube, 'desbrun2-absolute')]:.3g}"))
    out += _texture_claims(st, textured)
    out += _general_claims(st, synthetic, textured)
    return out


def _texture_claims(st: _State, textured: list[list[_Textured]]) -> list[Claim]:
    out: list[Claim] = []
    where = "Sec. 5, Fig. 7 text"
    rows = st.texture_rows
    models = list(dict.fromkeys(r[0] for r in rows))
    missing = "the textured sample meshes are absent" if not models else ""

    def one(claim: str, test: str, build: Callable[[str], Claim]) -> None:
        if missing:
            out.append(not_testable(SEED, where, claim, test, missing))
        else:
            out.append(judge_groups(SEED, where, claim, test, {m: build(m) for m in models}))

    def levels(m: str) -> list[tuple]:
        seen: dict[int, tuple] = {}  # by level
        for r in rows:
            if r[0] == m:
                seen.setdefault(r[2], r)
        return [seen[k] for k in sorted(seen)]

    claim = ("Converting a texture to vertex colours distorts the colours: detail is lost, the more so on "
             "coarser meshes.")
    test = ("per model: the baked colours differ from the texture (RMSE > 0, less spread than the texture) "
            "and the RMSE falls at every step to a finer mesh")
    one(claim, test, lambda m: judge_all(SEED, where, claim, test, {
        **{f"{r[2]} vertices lose detail": r[5] > 0 and r[7] < 1 for r in levels(m)},
        **{f"{a[2]} → {b[2]} vertices": b[5] < a[5]
           for a, b in zip(levels(m)[:-1], levels(m)[1:], strict=True)}},
        measured=", ".join(f"{r[2]} vertices RMSE {r[5]:.4g}, spread {r[7]:.2f}" for r in levels(m))))
    claim = "Sharpening the converted colours restores part of the texture's detail, with every method."
    test = ("per model: at every resolution each method's best strength brings the colours closer to the "
            f"texture, the RMSE falling by at least {RESTORED:.0%}")
    one(claim, test, lambda m: judge_all(SEED, where, claim, test, {
        f"{r[2]} vertices, {r[3]}": r[6] <= (1 - RESTORED) * r[5] for r in rows if r[0] == m},
        measured=", ".join(f"{r[2]} v {r[3]} {r[5]:.4g} → {r[6]:.4g} (spread {r[7]:.3f} → {r[8]:.3f})"
                           for r in rows if r[0] == m)))

    def gains(m: str, n: int) -> dict[str, float]:
        return {r[3]: r[5] - r[6] for r in rows if r[0] == m and r[2] == n}

    def per_resolution(claim: str, test: str,
                       ok: Callable[[dict[str, float], dict[str, float]], bool]) -> None:
        def build(m: str) -> Claim:
            cases = {}
            for r in levels(m):
                g = gains(m, r[2])
                after = {x[3]: x[6] for x in rows if x[0] == m and x[2] == r[2]}
                cases[f"{r[2]} vertices"] = ok(g, after)
            return judge_all(SEED, where, claim, test, cases)
        one(claim, test, build)

    per_resolution("Pinkall, Meyer, Mayer and Desbrun-1 perform similarly on the converted colours.",
                   "per model and resolution: the four methods' RMSE reductions lie within the factor "
                   f"{SIMILAR_FACTOR:g}",
                   lambda g, a: min(g[m] for m in ("pinkall", "meyer", "mayer", "desbrun1")) > 0 and
                   max(g[m] for m in ("pinkall", "meyer", "mayer", "desbrun1")) <=
                   SIMILAR_FACTOR * min(g[m] for m in ("pinkall", "meyer", "mayer", "desbrun1")))
    per_resolution("Mayer recovers the texture better than Pinkall, Meyer and Desbrun-1.",
                   "per model and resolution: mayer's best RMSE is below pinkall's, meyer's and desbrun1's",
                   lambda g, a: a["mayer"] < min(a["pinkall"], a["meyer"], a["desbrun1"]))
    per_resolution("Desbrun-2 recovers the texture best of the five.",
                   "per model and resolution: desbrun2's best RMSE is the lowest of the five",
                   lambda g, a: a["desbrun2"] <= min(a.values()))
    out.append(not_testable(SEED, where, "The Desbrun-2 result looks even better than the original textured "
                                         "model.",
                            "a visual judgement: no measure of 'better than the original' exists",
                            "a visual judgement; the texture is the ground truth here, and no result can be "
                            "closer to it than the texture itself"))
    return out


def _general_claims(st: _State, synthetic: Sequence[tuple[str, TriMesh]],
                    textured: list[list[_Textured]]) -> list[Claim]:
    out: list[Claim] = []
    five = SHARPENING_METHODS
    where = "Sec. 5, last paragraph; Sec. 6"
    claim = "Desbrun-2 does well on every model."
    test = ("per model with a ground truth (blurred meshes, textured models at each resolution): desbrun2's "
            f"RMSE reduction is at least 1/{SIMILAR_FACTOR:g} of the best method's")
    cases, texts = {}, []
    for mesh_name, _ in synthetic:
        b = _best(st, mesh_name)
        g = {m: b[m][0] - b[m][1] for m in five}
        cases[mesh_name] = g["desbrun2"] * SIMILAR_FACTOR >= max(g.values())
        texts.append(f"{mesh_name}: desbrun2 {g['desbrun2']:.3g} of best {max(g.values()):.3g}")
    for r0 in {(r[0], r[2]) for r in st.texture_rows}:
        g = {r[3]: r[5] - r[6] for r in st.texture_rows if (r[0], r[2]) == r0}
        key = f"{r0[0]} ({r0[1]} vertices)"
        cases[key] = g["desbrun2"] * SIMILAR_FACTOR >= max(g.values())
        texts.append(f"{key}: desbrun2 {g['desbrun2']:.3g} of best {max(g.values()):.3g}")
    out.append(judge_all(SEED, where, claim, test, dict(sorted(cases.items())), measured="RMSE reductions: "
                         + "; ".join(sorted(texts))))
    where = "Sec. 5, Table 1"
    meshes = list(dict.fromkeys(r[1] for r in st.timing_rows))

    def ms(mesh: str) -> dict[str, float]:
        return {r[0]: r[3] for r in st.timing_rows if r[1] == mesh and r[0] in five}

    claim = ("Pinkall is the fastest of the five and Meyer the slowest (every model of Table 1 but the "
             "24-vertex butterfly).")
    test = "per mesh: pinkall has the smallest median time and meyer the largest"
    def extremes(mesh: str) -> tuple[str, str]:
        times = ms(mesh)
        return min(times, key=lambda o: times[o]), max(times, key=lambda o: times[o])

    out.append(judge_all(SEED, where, claim, test,
                         {m: extremes(m) == ("pinkall", "meyer") for m in meshes},
                         measured="; ".join(f"{m}: fastest {extremes(m)[0]}, slowest {extremes(m)[1]}"
                                            for m in meshes)))
    claim = ("The five methods take times within a factor 2 of each other (Table 1: 1.4-1.8 between fastest "
             "and slowest).")
    test = "per mesh: the slowest method's median time is at most twice the fastest's"
    out.append(judge_all(SEED, where, claim, test,
                         {m: max(ms(m).values()) <= 2 * min(ms(m).values()) for m in meshes},
                         measured="; ".join(f"{m}: {max(ms(m).values()) / min(ms(m).values()):.2f}x"
                                            for m in meshes)))
    where = "Abstract; Sec. 6, last sentence"
    claim = "Colour sharpening changes only the vertex colours, never the geometry."
    test = "per mesh: after sharpening, the vertex positions and faces are bit-identical to the input's"
    out.append(judge_all(SEED, where, claim, test, st.geometry_kept))
    where = "Sec. 3.2, after Eq. 10"
    claim = "The pure Voronoi area of Eq. 9 does not hold where triangles are obtuse."
    test = ("per mesh: where it has obtuse triangles the Eq. 9 area either leaves a vertex without positive "
            "area or differs from the mixed area by more than 1 %; without obtuse triangles the two agree")
    cases = {m: ((not built or diff > 0.01) if obtuse > 0 else (built and diff < 1e-9))
             for m, (built, obtuse, diff) in st.voronoi.items()}
    out.append(judge_all(SEED, where, claim, test, cases, measured="; ".join(
        f"{m}: {obtuse:.0%} obtuse, " + ("no positive area somewhere" if not built else "largest difference "
                                         f"{diff:.1%}")
        for m, (built, obtuse, diff) in st.voronoi.items())))
    out += _image_claims(st)
    for where, claim, reason in (
            ("Sec. 5, Fig. 9 text",
             "Desbrun-1 gives the most vivid butterfly cube (veins on the leaf, crisp wings).",
             "the butterfly cube model is not available, and the judgement is visual"),
            ("Sec. 5, Fig. 9 text",
             "Meyer removes the red and black contamination of the doll almost perfectly; "
             "Pinkall leaves a little.", "the scanned doll is not available, and the judgement is visual"),
            ("Sec. 5, Fig. 9 text", "Every method makes the dark, fuzzy reindeer scan visibly sharper.",
             "the reindeer scan is not available; the ogre and Bob renders show the same kind of result "
             "without a ground truth")):
        out.append(not_testable(SEED, where, claim, "a visual judgement on a model of the paper", reason))
    return out


def _image_claims(st: _State) -> list[Claim]:
    out: list[Claim] = []
    where = "Sec. 2, Eqs. 2-3 and Fig. 2"
    claim = "Sharpening an image with its Laplacian (g = f − ∇²f, the mask of Fig. 1(a)) makes it sharper."
    test = "the mean gradient magnitude of the sharpened image exceeds the original's"
    g0, g1 = st.image_sharpness
    out.append(judge_all(SEED, where, claim, test, {st.image_name: g1 > g0},
                         measured=f"mean gradient magnitude {g0:.4g} → {g1:.4g}"))
    where = "Sec. 1 (last paragraphs) and Secs. 2-3"
    claim = "Laplace–Beltrami colour sharpening extends the image Laplacian sharpening of Eq. 2-3 to meshes."
    test = ("on the image seen as a grid mesh, Pinkall's update with c = −1 equals Eq. 3 with the Fig. 1(a) "
            "mask at every interior pixel, to 1e-12")
    out.append(judge_all(SEED, where, claim, test, {st.image_name: st.image_exact <= 1e-12},
                         measured=f"largest difference at interior pixels {st.image_exact:.2g}"))
    where = "Sec. 1, the paragraph on image sharpening"
    claim = ("A sharpening filter darkens the dark side of an edge and brightens the bright side, as a "
             "standard unsharp mask does.")
    test = ("per mesh operator on the image: the change has the sign of Pillow's unsharp mask's at ≥ 90 % of "
            "the pixel channels where both change by more than one 8-bit level")
    rows = [r for r in st.image_rows if r[1] in SHARPENING_METHODS]
    out.append(judge_all(SEED, where, claim, test, {r[1]: r[4] >= 0.9 for r in rows},
                         measured="; ".join(f"{r[1]}: {r[4]:.1%} of {r[6]} (correlation {r[5]:.2f})"
                                            for r in rows)))
    return out


def _report(st: _State, synthetic, real, textured, tables: list[Table], ref: str) -> str:  # noqa: ANN001
    cfg = st.cfg
    fmt = {"floats": ".4g"}
    by = {t.name: t for t in tables}
    lines = [
        "# Mesh colour sharpening: five Laplace–Beltrami discretizations",
        "",
        "Reproduces Afrose & Shen, \"Mesh color sharpening\" (Advances in Engineering Software 91, 2016) "
        "with spmorph: each colour channel c is updated as c ← c − s·κ·Δc (Δ in the analytic sign, negative "
        "at a maximum; κ = n / trace(−Δ), one over the operator's mean eigenvalue, so that one unit of s is "
        "the same amount of change with every method, and plain unsharp masking with desbrun1, whose κ is "
        "1). The paper's g = f + c∇²f (its Eq. 3) is the same update with c = +s·κ for its Eq. 6 (Pinkall, "
        "Meyer: differences f_i − f_j) and c = −s·κ for its Eqs. 13–15 (Mayer, Desbrun-1, Desbrun-2: f_j − "
        "f_i). meyer-voronoi is Meyer with the pure Voronoi area the paper prints (its Eq. 9); "
        "desbrun2-absolute is Desbrun-2 with the |f_j − f_i| the paper prints (its Eq. 15).",
        "",
        "## Synthetic meshes: blurred, then sharpened back (the paper's figure 8)",
        "",
        f"The sharp colours are blurred by {cfg.blur_iterations} pass(es) of neighbour averaging (each "
        "vertex takes the mean of itself and its 1-ring). Border edges are those whose endpoint colours "
        f"differ by more than {cfg.border_threshold} (RGB distance) in the original; the contrast ratio is "
        "their mean colour jump relative to the original's (1 = as sharp as the original). Initial "
        "strengths: "
        + ", ".join(f"{s:.3g}" for s in cfg.strengths) + " (extended past an end while the best sat there, "
                                                         "at most "
        f"{cfg.max_extensions} steps); colour space: {cfg.space}.",
        "",
        markdown_table(by["best"].header, by["best"].rows(), **fmt),
        "",
        markdown_table(by["winners"].header, by["winners"].rows(), **fmt),
        "",
        *(f"![RMSE vs strength, {name}](rmse_{_slug(name)}.png)" for name, _ in synthetic),
        "",
        *(f"![{name}: original, blurred, sharpened](renders_{_slug(name)}.png)" for name, _ in synthetic),
        "",
        "## Texture to vertex colours (the paper's figure 7)",
        "",
    ]
    if textured:
        lines += [
            "Each model's texture is baked into vertex colours (the mean of bilinear texture samples at each "
            "vertex's corner UVs) on the mesh and its midpoint subdivisions, and the colours, interpolated "
            f"linearly over each triangle, are compared with the texture at {cfg.texture_samples} random "
            "points of the surface (uniform in area). 'spread' is the colours' standard deviation over the "
            "surface relative to the texture's.",
            "",
            markdown_table(by["texture"].header, by["texture"].rows(), **fmt),
            "",
            *(f"![{lv[0].model}: RMSE to the texture](texture_rmse_{lv[0].model}.png)" for lv in textured),
            "",
            *(f"![{lv[0].model}: close-ups](texture_renders_{lv[0].model}.png)" for lv in textured),
            "",
        ]
    else:
        lines += ["Not run (the textured sample meshes are absent).", ""]
    lines += [
        "## An image seen as a grid mesh (the paper's figures 1-2)",
        "",
        f"The {st.image_name} ({cfg.image_size} x {cfg.image_size} pixels) as a mesh with one vertex per "
        "pixel (`spmorph.applications.sharpening.sharpen_image`), each operator at strength "
        f"{cfg.image_strength:g}, beside Pillow's `ImageFilter.UnsharpMask` (radius {cfg.unsharp_radius:g}, "
        f"percent {round(100 * cfg.image_strength)}, threshold 0) and the paper's Eq. 3 with the mask of its "
        "figure 1(a). On the grid the cotangent weight of a diagonal edge is zero and that of a row or "
        "column edge one, so Pinkall with c = −1 is that mask exactly (largest difference at interior "
        f"pixels: {st.image_exact:.2g}).",
        "",
        markdown_table(by["image"].header, by["image"].rows(), **fmt),
        "",
        "![image sharpening](image_sharpening.png)",
        "",
        "## Real meshes",
        "",
    ]
    if real:
        lines += ["No ground truth: close-ups before and after each method (the paper's figure 9 layout), "
                  f"each method at the strength that best undid the blur on {ref}.", "",
                  *(f"![{name} before and after](renders_{_slug(name)}.png)" for name, _ in real), ""]
    else:
        lines += ["None (the sample data folder is absent).", ""]
    lines += [
        "## Time (the paper's Table 1)",
        "",
        "Median wall time of `spmorph.sharpen` on a freshly constructed mesh (edges, lengths, areas and the "
        f"operator assembled from positions; three channels; one iteration); repeats: {cfg.timing_repeats}. "
        "The paper's MeshLab plug-in took (milliseconds; Coca-Cola can, cube, butterfly, reindeer, doll): "
        + "; ".join(f"{m} {', '.join(str(v) for v in t)}" for m, t in PAPER_TABLE_1.items())
        + ". Timings depend on the machine and its load.",
        "",
        markdown_table(by["timing"].header, by["timing"].rows(), floats=".3g"),
        "",
    ]
    if st.notes:
        lines += ["## Notes", "", *(f"- {n}" for n in st.notes), ""]
    if st.skipped:
        lines += ["## Skipped", "", *(f"- {s}" for s in st.skipped), ""]
    lines.append("Tables: `claims.csv`, " + ", ".join(f"`{t.name}.csv`" for t in tables) + ".")
    return "\n".join(lines) + "\n"
