"""Baking a texture image into per-vertex colours.

A vertex colour is the mean of bilinear texture samples at the UVs of the
vertex's incident face corners (each corner once).  This is how the
``*_vertex_colors.ply`` files of the sample data were made, and it
reproduces them exactly after rounding to 8 bits.
"""

from __future__ import annotations

import os
import warnings
from pathlib import Path

import numpy as np

from .._limits import format_bytes, max_bytes
from ..errors import ArrayShapeError, FormatError
from ._common import open_input

__all__ = ["load_texture", "sample_bilinear", "bake_texture_colors"]


def load_texture(path: str | os.PathLike[str]) -> np.ndarray:
    """Read an image as ``(H, W, C)`` float64 in [0, 1] (C = 3, or 4 when it has transparency).

    Parameters
    ----------
    path : str or path-like
        Any image Pillow reads (PNG, JPEG, TGA, BMP, TIFF, ...).

    Returns
    -------
    (H, W, 3) or (H, W, 4) ndarray of float64

    Raises
    ------
    MissingFileError, FilePermissionError
        The file is missing or unreadable (also a FileNotFoundError / PermissionError).
    FormatError
        If the file is not a regular file (a FIFO, a device), is not an image
        Pillow can decode, or its decoded pixels would need more memory than
        :func:`~spmorph.io.max_bytes`: the size in the image header is
        checked before anything is decoded.

    Examples
    --------
    >>> import tempfile
    >>> from PIL import Image
    >>> with tempfile.TemporaryDirectory() as tmp:
    ...     Image.new("RGB", (4, 2), (255, 0, 0)).save(Path(tmp) / "red.png")
    ...     img = load_texture(Path(tmp) / "red.png")
    >>> img.shape, img[0, 0].tolist()
    ((2, 4, 3), [1.0, 0.0, 0.0])
    """
    from PIL import Image, UnidentifiedImageError

    path = Path(path)
    with open_input(path, what="texture image") as fh:
        try:
            with warnings.catch_warnings():
                # Pillow's own pixel-count guard warns (or raises) inside open; the check below decides
                warnings.simplefilter("ignore", Image.DecompressionBombWarning)
                im = Image.open(fh)
        except Image.DecompressionBombError:
            raise FormatError(path, "texture image: too many pixels to decode (Pillow's limit)") from None
        except (UnidentifiedImageError, OSError, ValueError) as exc:
            raise FormatError(path, f"texture image cannot be decoded ({exc})") from None
        with im:
            width, height = im.size
            has_alpha = "A" in im.getbands() or "transparency" in im.info
            channels = 4 if has_alpha else 3
            # the file's decoded pixels and Pillow's RGB(A) copy (4 bytes a pixel each), then the float64
            # result
            need = width * height * (8 + 8 * channels)
            if need > max_bytes():
                raise FormatError(path, f"texture image of {width} x {height} pixels would need "
                                  f"{format_bytes(need)} of memory to decode, more than the limit of "
                                  f"{format_bytes(max_bytes())} (set SPMORPH_MAX_BYTES to raise it)")
            try:
                rgb = im.convert("RGBA" if has_alpha else "RGB")
                arr = np.asarray(rgb, dtype=np.float64)
                arr /= 255.0
            except (OSError, ValueError, SyntaxError) as exc:
                raise FormatError(path, f"texture image cannot be decoded ({exc})") from None
    return arr


def sample_bilinear(image: np.ndarray, uv: np.ndarray) -> np.ndarray:
    """Bilinear samples of ``image`` at texture coordinates ``uv``.

    Parameters
    ----------
    image : (H, W, C) ndarray
        Row 0 is the top of the image.
    uv : (k, 2) ndarray of float
        Texture coordinates; u to the right, v up, the image spanning
        [0, 1]², clamped to it (no wrapping).

    Returns
    -------
    (k, C) ndarray of float64

    Notes
    -----
    The pixel position is ``x = u (W − 1)``, ``y = (1 − v)(H − 1)``: pixel
    centres at the ends of the unit square, v flipped because image rows run
    downwards.

    Examples
    --------
    >>> img = np.array([[[0.0], [1.0]], [[2.0], [3.0]]])   # 2x2, one channel
    >>> sample_bilinear(img, np.array([[0.5, 0.5], [0.0, 1.0], [1.0, 0.0]])).ravel().tolist()
    [1.5, 0.0, 3.0]
    """
    image = np.asarray(image, dtype=np.float64)
    uv = np.asarray(uv, dtype=np.float64)
    if image.ndim != 3:
        raise ArrayShapeError(f"image must have shape (H, W, C); got {image.shape}")
    if uv.ndim != 2 or uv.shape[1] != 2:
        raise ArrayShapeError(f"uv must have shape (k, 2); got {uv.shape}")
    H, W = image.shape[:2]
    x = np.clip(uv[:, 0], 0.0, 1.0) * (W - 1)
    y = (1.0 - np.clip(uv[:, 1], 0.0, 1.0)) * (H - 1)
    x0 = np.floor(x).astype(np.int64)
    y0 = np.floor(y).astype(np.int64)
    x1 = np.minimum(x0 + 1, W - 1)
    y1 = np.minimum(y0 + 1, H - 1)
    fx = (x - x0)[:, None]
    fy = (y - y0)[:, None]
    top = image[y0, x0] * (1 - fx) + image[y0, x1] * fx
    bottom = image[y1, x0] * (1 - fx) + image[y1, x1] * fx
    return top * (1 - fy) + bottom * fy


def bake_texture_colors(
    image: np.ndarray | str | os.PathLike[str],
    faces: np.ndarray,
    corner_uvs: np.ndarray,
    n_vertices: int,
) -> np.ndarray:
    """Per-vertex colours: the mean of bilinear texture samples at each vertex's face-corner UVs.

    Parameters
    ----------
    image : (H, W, C) ndarray of float in [0, 1], or a path
        The texture (a path is read with :func:`load_texture`).
    faces : (m, 3) ndarray of int
        Vertex index of each face corner.
    corner_uvs : (m, 3, 2) ndarray of float
        Texture coordinate of each face corner; rows with NaN (corners
        without a coordinate) are left out of the means.
    n_vertices : int
        Number of vertices.

    Returns
    -------
    (n, C) ndarray of float64
        Colours in [0, 1]; 0 for a vertex with no textured corner.

    Examples
    --------
    >>> img = np.zeros((2, 2, 3)); img[0, 1] = 1.0          # top-right pixel white
    >>> F = np.array([[0, 1, 2]])
    >>> uv = np.array([[[0.0, 0.0], [1.0, 1.0], [1.0, 0.5]]])
    >>> bake_texture_colors(img, F, uv, 3)[:, 0].tolist()
    [0.0, 1.0, 0.5]
    """
    if not isinstance(image, np.ndarray):
        image = load_texture(image)
    F = np.asarray(faces, dtype=np.int64)
    uv = np.asarray(corner_uvs, dtype=np.float64)
    if F.ndim != 2 or F.shape[1] != 3:
        raise ArrayShapeError(f"faces must have shape (m, 3); got {F.shape}")
    if uv.shape != F.shape + (2,):
        raise ArrayShapeError(f"corner_uvs must have shape {F.shape + (2,)}; got {uv.shape}")
    F = F.ravel()
    uv = uv.reshape(-1, 2)
    ok = np.isfinite(uv).all(axis=1)
    F, uv = F[ok], uv[ok]
    samples = sample_bilinear(image, uv)
    count = np.bincount(F, minlength=n_vertices).astype(np.float64)
    out = np.zeros((n_vertices, samples.shape[1]))
    for c in range(samples.shape[1]):
        out[:, c] = np.bincount(F, weights=samples[:, c], minlength=n_vertices)
    np.divide(out, count[:, None], out=out, where=count[:, None] > 0)
    return np.clip(out, 0.0, 1.0)
