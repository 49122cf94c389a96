"""Mesh colour sharpening with a discrete Laplace–Beltrami operator (Afrose & Shen 2016).

Each colour channel ``c`` of a mesh is sharpened by subtracting its
Laplace–Beltrami operator, ``c ← c − s κ Δc`` (unsharp masking on the
surface), with any of the five discretizations of
:mod:`spmorph.operators.sharpening`.  The geometry is never touched.
Also here: the neighbour-averaging blur the paper sharpens back, the
measures the study reports (RMSE, PSNR, contrast across colour borders),
and images seen as grid meshes (:func:`image_mesh`, :func:`sharpen_image`),
where the mesh operators meet the image Laplacian of the paper's Eq. 2.
"""

from __future__ import annotations

import copy
from typing import Any, Literal

import numpy as np
import scipy.sparse as sp

from .._typing import FloatArray, IntArray
from ..errors import ArrayShapeError, MeshError, OptionError, check_choice, describe_indices
from ..geometry import TriMesh
from ..operators import DiscreteLaplacian, LaplaceOperator, laplacian
from ..operators.sharpening import SHARPENING_METHODS

__all__ = [
    "SHARPENING_METHODS",
    "ColorSpace",
    "sharpen",
    "sharpen_colors",
    "strength_scale",
    "self_weight",
    "blur_colors",
    "srgb_to_linear",
    "linear_to_srgb",
    "color_rmse",
    "psnr",
    "border_edges",
    "edge_contrast",
    "image_mesh",
    "sharpen_image",
]

ColorSpace = Literal["srgb", "linear"]
COLOR_SPACES: tuple[str, ...] = ("srgb", "linear")


def srgb_to_linear(c: FloatArray) -> FloatArray:
    """sRGB-encoded values in [0, 1] to linear light (IEC 61966-2-1).

    Parameters
    ----------
    c : array of float
        sRGB-encoded values in [0, 1], any shape.

    Returns
    -------
    ndarray of float64
        Linear-light values in [0, 1], of the same shape.

    Examples
    --------
    >>> srgb_to_linear(np.array([0.0, 0.5, 1.0])).round(4)
    array([0.   , 0.214, 1.   ])
    """
    c = np.asarray(c, dtype=np.float64)
    return np.where(c <= 0.04045, c / 12.92, ((np.maximum(c, 0.04045) + 0.055) / 1.055) ** 2.4)


def linear_to_srgb(x: FloatArray) -> FloatArray:
    """Linear light to sRGB encoding (the inverse of :func:`srgb_to_linear`; linear below 0.0031308).

    Parameters
    ----------
    x : array of float
        Linear-light values in [0, 1], any shape.

    Returns
    -------
    ndarray of float64
        sRGB-encoded values in [0, 1], of the same shape.

    Examples
    --------
    >>> bool(np.allclose(linear_to_srgb(srgb_to_linear(np.linspace(0, 1, 11))), np.linspace(0, 1, 11)))
    True
    """
    x = np.asarray(x, dtype=np.float64)
    return np.where(x <= 0.0031308, 12.92 * x, 1.055 * np.maximum(x, 0.0031308) ** (1 / 2.4) - 0.055)


def self_weight(operator: DiscreteLaplacian) -> FloatArray:
    """The diagonal of the matrix of ``−Δ``: how much a vertex's own value moves its Laplacian, ``(n,)``.

    ``L_ii / M_ii`` for a :class:`~spmorph.operators.LaplaceOperator` (with
    the lumped row sums of ``M`` when it is not diagonal), ``s_i Σ_j w_ij``
    for an :class:`~spmorph.operators.sharpening.ApplyOnlyOperator` (of the
    absolute form too: the weights its signed form would have).  Its mean
    is ``trace(−Δ) / n``, the operator's mean eigenvalue.

    Parameters
    ----------
    operator : LaplaceOperator or ApplyOnlyOperator
        A built operator on ``n`` vertices.

    Returns
    -------
    (n,) ndarray of float64
        The self-weight of each vertex (in the operator's units: inverse
        squared length for the methods that divide by an area).

    Raises
    ------
    OptionError
        When the operator has neither a stiffness and mass nor weights and
        scales.

    Examples
    --------
    >>> from spmorph import laplacian, shapes
    >>> op = laplacian(shapes.icosphere(2), "desbrun1")
    >>> bool(np.allclose(self_weight(op), 1.0))   # normalized weights
    True
    """
    if isinstance(operator, LaplaceOperator):
        M = operator.mass
        mass = M.diagonal() if M.nnz == operator.n else np.asarray(M.sum(axis=1)).ravel()
        return np.asarray(operator.stiffness.diagonal() / mass)
    weights = getattr(operator, "weights", None)
    scale = getattr(operator, "scale", None)
    if weights is None or scale is None:
        raise OptionError(f"the sharpening strength needs an operator with a stiffness and mass, or weights "
                          f"and scales; got {type(operator).__name__}")
    return np.asarray(scale) * np.asarray(weights.sum(axis=1)).ravel()


def strength_scale(mesh: TriMesh, method: str, *, operator: DiscreteLaplacian | None = None,
                   **options: object) -> float:
    """The factor ``κ = 1 / d̄`` that makes a unit of sharpening strength the same change for every method.

    ``d̄`` is the mean over the vertices of :func:`self_weight`, the
    diagonal of ``−Δ``: how much a vertex's own value moves its Laplacian.
    It equals ``trace(−Δ) / n``, the mean eigenvalue of ``−Δ``, so
    ``κ (−Δ)`` has mean eigenvalue 1 whatever the discretization: on white
    noise (every frequency in equal measure) one unit of strength changes
    the values by the same expected amount ``E[fᵀ κ(−Δ) f] / E[fᵀ f] = 1``
    with every method.  For ``desbrun1``, whose weights are normalized
    (``d_i = 1``), ``κ = 1`` and the update
    ``c ← c + s (c − Σ_j w_ij c_j / Σ_j w_ij)`` is classic unsharp masking
    with amount ``s``.  ``κ`` scales as a squared length for the methods
    that divide by an area, so a strength means the same on a mesh scaled by
    any factor.

    Parameters
    ----------
    mesh : TriMesh
        The surface.
    method : str
        One of :data:`SHARPENING_METHODS`.
    operator : optional
        The operator built already for ``mesh`` with ``method`` and
        ``options`` (else it is built).
    **options
        Options of the operator.

    Returns
    -------
    float
        ``κ``, in the units of a squared length for the methods that divide
        by an area (dimensionless for the others).

    Raises
    ------
    OptionError
        When ``method`` is not a sharpening method.
    MeshError
        When the mean self-weight is not a positive finite number (a
        degenerate mesh).

    Examples
    --------
    >>> from spmorph import shapes
    >>> m = shapes.icosphere(3)
    >>> round(strength_scale(m, "desbrun1"), 6)
    1.0
    >>> big = m.transformed(scale=10.0)
    >>> bool(np.isclose(strength_scale(big, "meyer"), 100 * strength_scale(m, "meyer")))
    True
    """
    check_choice("sharpening method", method, SHARPENING_METHODS)
    op = operator if operator is not None else laplacian(mesh, method, **options)
    mean = float(np.mean(self_weight(op)))
    if not (np.isfinite(mean) and mean > 0):
        raise MeshError(f"{method}: the operator's mean self-weight is {mean!r}, so the strength cannot be "
                        "scaled; the mesh is degenerate (see spmorph.geometry.inspect)")
    return 1.0 / mean


def _mesh_colors(mesh: TriMesh) -> FloatArray:
    if not isinstance(mesh, TriMesh):
        raise TypeError(f"sharpen() needs a TriMesh; got {type(mesh).__name__}")
    if mesh.colors is None:
        raise MeshError(
            "the mesh has no per-vertex colours to sharpen; read a PLY with red/green/blue vertex "
            "properties, an OBJ with spmorph.read(path, texture_colors=True) (texture baked into vertex "
            "colours), or "
            "build it with TriMesh(vertices, faces, colors=...)"
        )
    return np.asarray(mesh.colors)


def sharpen_colors(
    mesh: TriMesh,
    colors: FloatArray | None = None,
    method: str = "desbrun2",
    *,
    strength: float = 0.5,
    iterations: int = 1,
    clamp: bool = True,
    space: ColorSpace = "srgb",
    normalize: bool = True,
    operator: DiscreteLaplacian | None = None,
    **options: Any,
) -> np.ndarray:
    """Sharpened per-vertex colours as an array (see :func:`sharpen` for the method).

    Parameters
    ----------
    mesh : TriMesh
        The surface (its own colours are used when ``colors`` is None).
    colors : (n, 3) or (n, 4) ndarray of uint8 or float, optional
        uint8 in 0..255 gives uint8 out (rounded, always clipped to
        0..255); floats in [0, 1] give float64 out.  A fourth (alpha)
        channel is passed through unchanged.
    method, strength, iterations, clamp, space, normalize
        As for :func:`sharpen`; with ``clamp=False`` float results may
        leave [0, 1].
    operator : optional
        An operator built already for ``mesh`` with ``method`` and
        ``options`` (anything with ``apply``), to sweep strengths without
        rebuilding it.
    **options
        Options of the operator, as for :func:`sharpen`.

    Returns
    -------
    (n, 3) or (n, 4) ndarray
        Same shape and kind (uint8 or float) as the input colours.

    Raises
    ------
    ArrayShapeError
        When the colours have the wrong shape or dtype, or float colours are
        not finite or leave [0, 1].
    OptionError
        An unknown method, space or option, a strength that is not finite or
        an iteration count that is not a non-negative integer.
    MeshError
        When ``colors`` is None and the mesh has none.

    Examples
    --------
    >>> from spmorph import shapes
    >>> m = shapes.icosphere(2)
    >>> c = np.full((m.n_vertices, 3), 200, dtype=np.uint8)
    >>> out = sharpen_colors(m, c, "meyer", strength=1.0)
    >>> out.dtype, bool((out == 200).all())       # a constant colour is unchanged
    (dtype('uint8'), True)
    """
    check_choice("sharpening method", method, SHARPENING_METHODS)
    check_choice("space", space, COLOR_SPACES)
    raw = _mesh_colors(mesh) if colors is None else np.asarray(colors)
    n = mesh.n_vertices
    if raw.ndim != 2 or raw.shape[0] != n or raw.shape[1] not in (3, 4):
        raise ArrayShapeError(f"colors must have shape ({n}, 3) or ({n}, 4); got {raw.shape}")
    as_uint8 = raw.dtype == np.uint8
    if as_uint8:
        c = raw.astype(np.float64) / 255.0
    elif np.issubdtype(raw.dtype, np.floating):
        c = np.array(raw, dtype=np.float64)
        bad = np.flatnonzero(~(np.isfinite(c) & (c >= 0.0) & (c <= 1.0)).all(axis=1))
        if bad.size:
            raise ArrayShapeError(f"float colours must be finite and lie in [0, 1]; {describe_indices(bad)} "
                                  "vertices do not", vertices=bad)
    else:
        raise ArrayShapeError(f"colors must be uint8 (0..255) or float in [0, 1]; got dtype {raw.dtype}")
    if not np.isfinite(strength):
        raise OptionError(f"strength must be a finite number; got {strength!r}")
    if int(iterations) != iterations or iterations < 0:
        raise OptionError(f"iterations must be a non-negative integer; got {iterations!r}")
    if strength == 0 or iterations == 0:
        return raw.copy()
    op = operator if operator is not None else laplacian(mesh, method, **options)
    step = float(strength) * (strength_scale(mesh, method, operator=op) if normalize else 1.0)
    rgb = c[:, :3]
    if space == "linear":
        rgb = srgb_to_linear(rgb)
    for _ in range(int(iterations)):
        rgb = rgb - step * op.apply(rgb)
        if clamp or as_uint8:
            np.clip(rgb, 0.0, 1.0, out=rgb)
    if space == "linear":
        rgb = linear_to_srgb(rgb)
        if clamp or as_uint8:
            np.clip(rgb, 0.0, 1.0, out=rgb)
    out = np.concatenate([rgb, c[:, 3:]], axis=1) if c.shape[1] == 4 else rgb
    if as_uint8:
        return np.rint(out * 255.0).astype(np.uint8)
    return np.ascontiguousarray(out)


def sharpen(
    mesh: TriMesh,
    method: str = "desbrun2",
    *,
    strength: float = 0.5,
    iterations: int = 1,
    clamp: bool = True,
    space: ColorSpace = "srgb",
    normalize: bool = True,
    **options: Any,
) -> TriMesh:
    """Sharpen a mesh's per-vertex colours with a discrete Laplace–Beltrami operator.

    Parameters
    ----------
    mesh : TriMesh
        A mesh with ``colors`` (``(n, 3)`` or ``(n, 4)``; from a PLY with
        vertex colours, or an OBJ read with ``texture_colors=True``).
    method : {"pinkall", "meyer", "mayer", "desbrun1", "desbrun2"}
        The discretization (:mod:`spmorph.operators.sharpening`).
    strength : float
        ``s`` in ``c ← c − s κ Δc``; 0 returns the colours unchanged,
        negative values blur.  With ``κ`` (``normalize``) one unit is the
        same amount of change for every method: ``desbrun1`` at ``s`` is
        plain unsharp masking, ``c + s (c − weighted mean of the 1-ring)``.
        0.5 to 1 sharpens visibly without artefacts on the sample scans;
        more than about 2 exaggerates the texture.
    iterations : int
        How many times the step is applied (the operator is built once;
        colours are clamped after each step).
    clamp : bool
        Clip the colours to [0, 1] after each step.  A :class:`TriMesh`
        holds colours in [0, 1] only, so ``clamp=False`` raises
        :class:`~spmorph.errors.OptionError` when the result leaves it
        (:func:`sharpen_colors` returns unclamped values).
    space : {"srgb", "linear"}
        Sharpen the stored (sRGB-encoded) values, or linear light (decoded
        before and encoded after).
    normalize : bool
        Multiply the step by ``κ = n / trace(−Δ)`` (:func:`strength_scale`:
        one over the operator's mean eigenvalue, so that ``κ (−Δ)`` has mean
        eigenvalue 1 for every method and at every scale of the mesh);
        False uses ``c ← c − s Δc`` literally.
    **options
        Options of the operator (``differences="absolute"`` for
        ``desbrun2``, ``degenerate=...``); see ``spmorph operators``.

    Returns
    -------
    TriMesh
        A new mesh with the sharpened colours; its ``vertices``, ``faces``
        and ``uvs`` are the input's arrays themselves (bit-identical, not
        copies), and it shares the input's cached geometry.  The alpha
        channel, if any, is unchanged.

    Raises
    ------
    MeshError
        The mesh has no colours (or the operator cannot be built on it).
    OptionError
        An unknown method, space or option; ``clamp=False`` with colours
        leaving [0, 1].

    Notes
    -----
    ``Δ`` has the analytic sign (``Δc = −M⁻¹ L c`` for the symmetric
    methods; negative at a local maximum of ``c``), so ``c − sΔc`` with
    ``s > 0`` raises maxima and lowers minima: it sharpens.  Afrose & Shen
    write the update ``g = f + c∇²f`` (their Eq. 3) with two signs of
    ``∇²``: their Eq. 6, which Pinkall's (Eq. 7) and Meyer's (Eq. 10)
    weights plug into, is ``(1/dᵢ) Σ wᵢⱼ (fᵢ − fⱼ)``, the opposite of ``Δ``,
    so their ``c`` is ``+s κ`` there; their Eqs. 13–15 (Mayer, Desbrun-1,
    Desbrun-2) are ``Σ w (fⱼ − fᵢ)``, the sign of ``Δ``, so ``c = −s κ``
    (``±s`` with ``normalize=False``).  A uint8 colour
    as ``round(255 c)`` by :func:`spmorph.write` (PLY); for uint8 arrays
    use :func:`sharpen_colors`.

    References
    ----------
    Z. Afrose and Y. Shen, "Mesh color sharpening", Advances in Engineering
    Software 91, 2016, pp. 36–43.

    Examples
    --------
    >>> import spmorph
    >>> m = spmorph.shapes.icosphere(3)
    >>> m = m.replace(colors=np.clip(0.5 + 0.4 * m.vertices, 0, 1))
    >>> out = spmorph.sharpen(m, method="meyer", strength=0.5)
    >>> out.vertices is m.vertices, out.faces is m.faces
    (True, True)
    >>> bool(np.ptp(out.colors) > np.ptp(m.colors))     # the contrast grew
    True
    """
    _mesh_colors(mesh)
    out = sharpen_colors(mesh, None, method, strength=strength, iterations=iterations, clamp=clamp,
                         space=space, normalize=normalize, **options)
    bad = np.flatnonzero(~((out >= 0.0) & (out <= 1.0)).all(axis=1))
    if bad.size:
        raise OptionError(
            f"clamp=False left the colours of {describe_indices(bad)} vertices outside [0, 1], which a "
            "TriMesh cannot hold; pass clamp=True, or use spmorph.applications.sharpen_colors for the "
            "unclamped values"
        )
    return _with_colors(mesh, out)


def _with_colors(mesh: TriMesh, colors: np.ndarray) -> TriMesh:
    """``mesh`` with other colours, sharing its arrays and cached geometry (the caller checks the colours).

    ``TriMesh.replace`` would copy and re-check the vertices and faces, and
    drop the cached edges, lengths and areas; the geometry is the same.
    """
    c = np.ascontiguousarray(colors, dtype=np.float64)
    c.flags.writeable = False
    out = copy.copy(mesh)  # a new frozen instance with the same arrays and cached properties
    object.__setattr__(out, "colors", c)
    return out


def _averaging_matrix(mesh: TriMesh) -> sp.csr_array:
    """``(A + I)`` over the edge graph, rows divided by ``1 + degree``."""
    p = mesh.edge_topology.laplacian_pattern
    n = mesh.n_vertices
    counts = np.diff(p.indptr).astype(np.float64)  # 1 + degree
    data = np.repeat(1.0 / counts, np.diff(p.indptr))
    return sp.csr_array((data, p.indices, p.indptr), shape=(n, n))


def blur_colors(mesh: TriMesh, colors: FloatArray | None = None, *, iterations: int = 1) -> FloatArray:
    """Neighbour averaging: each colour becomes the mean of its own and its 1-ring neighbours' colours.

    This is the blur Afrose & Shen apply to a sharp colouring before
    sharpening it back.  Alpha, if present, is averaged too.

    Parameters
    ----------
    mesh : TriMesh
        The mesh whose edges say who is a neighbour.
    colors : (n, k) ndarray of float, optional
        The mesh's own colours by default.
    iterations : int, default 1
        Number of averaging passes.

    Returns
    -------
    (n, k) ndarray of float64
        The blurred values, clipped to the range of the input values.

    Raises
    ------
    ArrayShapeError
        When ``colors`` is not ``(n, k)``.
    MeshError
        When ``colors`` is None and the mesh has none.

    Examples
    --------
    >>> m = TriMesh([[0, 0, 0], [1, 0, 0], [0, 1, 0]], [[0, 1, 2]])
    >>> blur_colors(m, np.array([[1.0], [0.0], [0.0]])).ravel().round(3)
    array([0.333, 0.333, 0.333])
    """
    c = np.asarray(_mesh_colors(mesh) if colors is None else colors, dtype=np.float64)
    if c.ndim != 2 or c.shape[0] != mesh.n_vertices:
        raise ArrayShapeError(f"colors must have shape ({mesh.n_vertices}, k); got {c.shape}")
    A = _averaging_matrix(mesh)
    lo, hi = (float(c.min()), float(c.max())) if c.size else (0.0, 0.0)
    for _ in range(int(iterations)):
        c = np.clip(A @ c, lo, hi)  # means stay in the input's range (rounding could step past it)
    return np.asarray(c)


def color_rmse(a: FloatArray, b: FloatArray) -> float:
    """Root-mean-square difference over all vertices and channels (colours in [0, 1]).

    Parameters
    ----------
    a, b : (n, c) array of float
        The two colourings, of one shape.

    Returns
    -------
    float
        The RMSE, in the units of the colours (0 when equal).

    Raises
    ------
    ArrayShapeError
        When the shapes differ.

    Examples
    --------
    >>> color_rmse(np.zeros((2, 3)), np.full((2, 3), 0.5))
    0.5
    """
    a, b = np.asarray(a, dtype=np.float64), np.asarray(b, dtype=np.float64)
    if a.shape != b.shape:
        raise ArrayShapeError(f"colour arrays differ in shape: {a.shape} and {b.shape}")
    return float(np.sqrt(np.mean((a - b) ** 2)))


def psnr(a: FloatArray, b: FloatArray) -> float:
    """Peak signal-to-noise ratio in dB for colours in [0, 1]: ``20 log10(1 / RMSE)`` (inf when equal).

    Parameters
    ----------
    a, b : (n, c) array of float
        The two colourings, of one shape, in [0, 1] (peak 1).

    Returns
    -------
    float
        The PSNR in decibels; ``inf`` when the colourings are equal.

    Raises
    ------
    ArrayShapeError
        When the shapes differ.

    Examples
    --------
    >>> round(psnr(np.zeros((2, 3)), np.full((2, 3), 0.1)), 6)
    20.0
    """
    e = color_rmse(a, b)
    return float("inf") if e == 0 else float(-20.0 * np.log10(e))


def border_edges(mesh: TriMesh, colors: FloatArray, threshold: float = 0.25) -> IntArray:
    """The edges across a colour border: ``‖cᵢ − cⱼ‖ > threshold`` (RGB distance), as edge indices.

    Parameters
    ----------
    mesh : TriMesh
        The mesh whose edges (:attr:`TriMesh.edges`) are tested.
    colors : (n, 3) or (n, 4) array of float
        Colours in [0, 1] per vertex; alpha is ignored.
    threshold : float, default 0.25
        The Euclidean RGB distance an edge must exceed.

    Returns
    -------
    (b,) ndarray of int
        Indices into ``mesh.edges``, ascending.

    Examples
    --------
    >>> m = TriMesh([[0, 0, 0], [1, 0, 0], [0, 1, 0]], [[0, 1, 2]])
    >>> border_edges(m, np.array([[1.0, 0, 0], [1, 0, 0], [0, 0, 1]])).tolist()  # edges (0,2), (1,2)
    [1, 2]
    """
    e = np.asarray(mesh.edges)
    c = np.asarray(colors, dtype=np.float64)[:, :3]
    return np.flatnonzero(np.linalg.norm(c[e[:, 0]] - c[e[:, 1]], axis=1) > threshold)


def edge_contrast(mesh: TriMesh, colors: FloatArray, edges: IntArray) -> float:
    """The mean RGB distance ``‖cᵢ − cⱼ‖`` over the given edges (e.g. :func:`border_edges` of the original).

    Parameters
    ----------
    mesh : TriMesh
        The mesh whose edges are indexed.
    colors : (n, 3) or (n, 4) array of float
        Colours per vertex; alpha is ignored.
    edges : (e,) array of int
        Indices into ``mesh.edges``.

    Returns
    -------
    float
        The mean distance, in the units of the colours; NaN for no edges.

    Examples
    --------
    >>> m = TriMesh([[0, 0, 0], [1, 0, 0], [0, 1, 0]], [[0, 1, 2]])
    >>> edge_contrast(m, np.array([[1.0, 0, 0], [1, 0, 0], [0, 0, 0]]), np.array([1, 2]))
    1.0
    """
    e = np.asarray(mesh.edges)[np.asarray(edges, dtype=np.int64)]
    if e.shape[0] == 0:
        return float("nan")
    c = np.asarray(colors, dtype=np.float64)[:, :3]
    return float(np.mean(np.linalg.norm(c[e[:, 0]] - c[e[:, 1]], axis=1)))


def _image_array(image: object) -> tuple[np.ndarray, bool]:
    """``(H, W, C)`` pixels (C = 3 or 4; grey as three equal channels) and whether the input was grey."""
    a = np.asarray(image)
    if a.ndim == 2:
        return np.repeat(a[:, :, None], 3, axis=2), True
    if a.ndim != 3 or a.shape[2] not in (3, 4):
        raise ArrayShapeError(f"an image must have shape (H, W) or (H, W, 3|4); got {a.shape}")
    return a, False


def image_mesh(image: object) -> TriMesh:
    """An image as a flat grid mesh: one vertex per pixel, unit spacing, coloured by the pixel.

    Pixel ``(r, c)`` of an ``H × W`` image is vertex ``(H − 1 − r) W + c`` at
    ``(c, H − 1 − r, 0)`` (rows run down the image, y up the mesh), and each
    square of four pixels is cut along the same diagonal
    (:func:`spmorph.geometry.shapes.grid`).  On these right isosceles
    triangles the cotangent weight of a diagonal edge is zero and that of a
    row or column edge is one, so the cotangent Laplacians are the image
    Laplacian of Afrose & Shen's Eq. 2 (the four-neighbour mask of their
    Fig. 1(a)) at every interior pixel.

    Parameters
    ----------
    image : (H, W) or (H, W, 3|4) array_like
        uint8 in 0..255 or floats in [0, 1]; ``H, W >= 2``.

    Returns
    -------
    TriMesh
        ``H W`` vertices with colours in [0, 1] (grey repeated in three channels).

    Raises
    ------
    ArrayShapeError
        When the image has the wrong shape or dtype, is smaller than 2 × 2,
        or has float values that are not finite or leave [0, 1].

    Examples
    --------
    >>> m = image_mesh(np.array([[0, 255], [255, 0]], dtype=np.uint8))
    >>> m.n_vertices, m.colors[:, 0].tolist()  # bottom row first: pixels (1, 0), (1, 1), (0, 0), (0, 1)
    (4, [1.0, 0.0, 0.0, 1.0])
    """
    from ..geometry import shapes

    pixels, _ = _image_array(image)
    h, w = pixels.shape[:2]
    if h < 2 or w < 2:
        raise ArrayShapeError(f"an image needs at least 2 x 2 pixels to make a grid mesh; got {h} x {w}")
    if pixels.dtype == np.uint8:
        colours = pixels.astype(np.float64) / 255.0
    elif np.issubdtype(pixels.dtype, np.floating):
        colours = np.asarray(pixels, dtype=np.float64)
        if not (np.isfinite(colours).all() and colours.min() >= 0.0 and colours.max() <= 1.0):
            raise ArrayShapeError("float images must be finite and lie in [0, 1]")
    else:
        raise ArrayShapeError(f"images must be uint8 (0..255) or float in [0, 1]; got dtype "
                              f"{pixels.dtype}")
    grid = shapes.grid(w - 1, h - 1, width=float(w - 1), height=float(h - 1))
    return TriMesh(grid.vertices, grid.faces, colors=colours[::-1].reshape(h * w, -1))


def sharpen_image(
    image: object,
    method: str = "desbrun2",
    *,
    strength: float = 0.5,
    iterations: int = 1,
    clamp: bool = True,
    space: ColorSpace = "srgb",
    normalize: bool = True,
    **options: Any,
) -> np.ndarray:
    """Sharpen an image with a mesh Laplace–Beltrami operator, on the image as a grid (:func:`image_mesh`).

    The image is sharpened exactly as a mesh's vertex colours are
    (:func:`sharpen_colors`: ``c ← c − s κ Δc``); on this grid the
    cotangent methods are the four-neighbour image Laplacian in the
    interior, so ``method="pinkall"`` with ``normalize=False`` and
    ``strength=1`` is Afrose & Shen's Eq. 3 with the mask of their Fig. 1(a)
    (``g = f − ∇²f``) there.  Along the border the mesh has fewer
    neighbours, which acts as a mirror (a zero normal derivative) rather
    than as a padding of the image.

    Parameters
    ----------
    image : (H, W) or (H, W, 3|4) array_like
        uint8 or floats in [0, 1].
    method, strength, iterations, clamp, space, normalize
        As for :func:`sharpen`.
    **options
        Options of the operator, as for :func:`sharpen`.

    Returns
    -------
    ndarray
        Same shape and kind (uint8 or float64) as ``image``.

    Raises
    ------
    ArrayShapeError, OptionError
        As :func:`image_mesh` and :func:`sharpen_colors`.

    Examples
    --------
    >>> step = np.where(np.arange(8) < 4, 0.25, 0.75)[None, :].repeat(6, axis=0)
    >>> out = sharpen_image(step, "meyer", strength=0.5)
    >>> bool(out[:, 3].max() < 0.25 and out[:, 4].min() > 0.75)  # the dark side darker, the bright brighter
    True
    """
    pixels, grey = _image_array(image)
    mesh = image_mesh(pixels)
    raw = pixels[::-1].reshape(mesh.n_vertices, -1)
    out = sharpen_colors(mesh, raw, method, strength=strength, iterations=iterations, clamp=clamp,
                         space=space, normalize=normalize, **options)
    result = out.reshape(pixels.shape)[::-1]
    return np.ascontiguousarray(result[:, :, 0] if grey else result)
