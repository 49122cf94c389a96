"""Text and colour bars for composed pictures (Pillow): titles, panel labels, captions.

Renders come from VTK, whose own fonts lack Greek letters (a "λ" in a VTK
title is drawn as nothing); every word on a composed picture is drawn here
instead, in DejaVu Sans from matplotlib's data, which has Greek, sub- and
superscript digits and the mathematical signs the labels use (φ₇, λ₇, ≈, ²).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from functools import lru_cache
from typing import TYPE_CHECKING

import numpy as np

from .._optional import require

if TYPE_CHECKING:
    from PIL import Image

__all__ = ["font", "text_width", "wrap", "text_block", "colorbar_image", "colorbar_ticks", "Scale"]

INK = (20, 20, 20)


@lru_cache(maxsize=32)
def font(size: int):  # noqa: ANN201 - a PIL FreeTypeFont
    """DejaVu Sans of ``size`` pixels from matplotlib's data (it has the Greek letters), else Pillow's own."""
    from PIL import ImageFont

    try:
        from matplotlib import font_manager

        return ImageFont.truetype(font_manager.findfont("DejaVu Sans", fallback_to_default=True), int(size))
    except (ImportError, OSError, ValueError):  # pragma: no cover - matplotlib ships DejaVu
        return ImageFont.load_default(size=int(size))


def text_width(text: str, size: int) -> float:
    """Pixels ``text`` takes at ``size``."""
    return float(font(size).getlength(text))


def wrap(text: str, size: int, width: float) -> list[str]:
    """``text`` broken into lines no wider than ``width`` pixels (at word boundaries; newlines kept)."""
    lines: list[str] = []
    for paragraph in str(text).split("\n"):
        words = paragraph.split(" ")
        line = ""
        for word in words:
            trial = word if not line else f"{line} {word}"
            if line and text_width(trial, size) > width:
                lines.append(line)
                line = word
            else:
                line = trial
        lines.append(line)
    return lines


def line_height(size: int) -> int:
    return int(round(size * 1.3))


def text_block(text: str, size: int, width: int, *, align: str = "center", max_lines: int | None = None,
               pad: int = 4, fill: tuple[int, int, int] = INK):  # noqa: ANN201 - a PIL Image
    """A white image ``width`` wide holding ``text`` wrapped to it, centred (or left-aligned)."""
    from PIL import Image, ImageDraw

    lines = wrap(text, size, max(1, width - 2 * pad))
    if max_lines is not None and len(lines) > max_lines:
        lines = lines[:max_lines]
        lines[-1] = lines[-1].rstrip() + " …"
    lh = line_height(size)
    image = Image.new("RGB", (int(width), lh * len(lines) + 2 * pad), "white")
    draw = ImageDraw.Draw(image)
    for i, line in enumerate(lines):
        y = pad + i * lh + lh // 2
        if align == "left":
            draw.text((pad, y), line, fill=fill, font=font(size), anchor="lm")
        else:
            draw.text((width // 2, y), line, fill=fill, font=font(size), anchor="mm")
    return image


@dataclass(frozen=True)
class Scale:
    """A colour scale: a matplotlib colormap name and the limits it spans."""

    colormap: str
    low: float
    high: float

    def colors(self, t: np.ndarray) -> np.ndarray:
        """RGB uint8 of the colormap at ``t`` in [0, 1]."""
        matplotlib = require("matplotlib", "viz", purpose="colour maps")
        rgba = matplotlib.colormaps[self.colormap](np.clip(t, 0.0, 1.0))
        return np.round(np.asarray(rgba)[..., :3] * 255).astype(np.uint8)


def colorbar_ticks(low: float, high: float, count: int = 5) -> list[tuple[float, str]]:
    """About ``count`` round values inside ``[low, high]`` with labels just precise enough to differ."""
    require("matplotlib", "viz", purpose="colour-bar ticks")
    from matplotlib.ticker import MaxNLocator

    ticks = [float(t) for t in MaxNLocator(nbins=count - 1, steps=[1, 2, 2.5, 5, 10]).tick_values(low, high)]
    span = high - low
    ticks = [t for t in ticks if low - 1e-9 * span <= t <= high + 1e-9 * span]
    if len(ticks) < 2:
        ticks = [low, high]
    for digits in range(2, 8):
        labels = [_number(t, digits, span) for t in ticks]
        if len(set(labels)) == len(labels):
            break
    return list(zip(ticks, labels, strict=True))


def _number(value: float, digits: int, span: float) -> str:
    if abs(value) < 1e-12 * max(span, 1e-300):
        return "0"
    return f"{value:.{digits}g}".replace("-", "−")


def colorbar_image(scale: Scale, label: str, *, length: int, size: int, vertical: bool = True,
                   thickness: int | None = None):  # noqa: ANN201 - a PIL Image
    """A labelled colour bar: a strip of the colormap, tick values and the quantity's name.

    Vertical (``length`` tall, low values at the bottom) beside a render or a
    grid, or horizontal (``length`` wide) under a column.  The label may wrap
    onto two lines; it is written along the strip.
    """
    from PIL import Image, ImageDraw

    ticks = colorbar_ticks(scale.low, scale.high)
    small = max(9, int(round(size * 0.85)))
    strip = thickness or max(10, size)
    margin = max(6, line_height(small) // 2 + 2)
    run = max(8, length - 2 * margin)
    span = (scale.high - scale.low) or 1.0
    gradient = scale.colors(np.linspace(0.0, 1.0, run))
    tick_len = max(3, strip // 3)
    draw_label = str(label).strip()
    label_lines = wrap(draw_label, size, run) if draw_label else []
    label_lines = label_lines[:2] if len(label_lines) <= 2 else [label_lines[0], " ".join(label_lines[1:])]
    label_depth = line_height(size) * len(label_lines)
    if vertical:
        tick_w = int(max(text_width(t, small) for _, t in ticks)) + 4
        width = 6 + strip + tick_len + 3 + tick_w + 6 + label_depth + 4
        image = Image.new("RGB", (width, length), "white")
        px = np.asarray(image).copy()
        x0 = 6
        px[margin : margin + run, x0 : x0 + strip] = gradient[::-1, None, :]
        image = Image.fromarray(px)
        draw = ImageDraw.Draw(image)
        draw.rectangle((x0 - 1, margin - 1, x0 + strip, margin + run), outline=(90, 90, 90))
        for value, text in ticks:
            y = margin + run - 1 - int(round((value - scale.low) / span * (run - 1)))
            draw.line((x0 + strip, y, x0 + strip + tick_len, y), fill=INK, width=1)
            draw.text((x0 + strip + tick_len + 3, y), text, fill=INK, font=font(small), anchor="lm")
        if label_lines:
            block = Image.new("RGB", (run, label_depth), "white")
            bd = ImageDraw.Draw(block)
            for i, line in enumerate(label_lines):
                bd.text((run // 2, i * line_height(size) + line_height(size) // 2), line, fill=INK,
                        font=font(size), anchor="mm")
            block = block.rotate(90, expand=True)
            image.paste(block, (width - label_depth - 4, margin))
        return image
    tick_h = line_height(small)
    height = 4 + strip + tick_len + tick_h + label_depth + 6
    image = Image.new("RGB", (length, height), "white")
    px = np.asarray(image).copy()
    y0 = 4
    px[y0 : y0 + strip, margin : margin + run] = gradient[None, :, :]
    image = Image.fromarray(px)
    draw = ImageDraw.Draw(image)
    draw.rectangle((margin - 1, y0 - 1, margin + run, y0 + strip), outline=(90, 90, 90))
    for value, text in ticks:
        x = margin + int(round((value - scale.low) / span * (run - 1)))
        draw.line((x, y0 + strip, x, y0 + strip + tick_len), fill=INK, width=1)
        draw.text((x, y0 + strip + tick_len + tick_h // 2), text, fill=INK, font=font(small), anchor="mm")
    for i, line in enumerate(label_lines):
        y = y0 + strip + tick_len + tick_h + i * line_height(size) + line_height(size) // 2
        draw.text((length // 2, y), line, fill=INK, font=font(size), anchor="mm")
    return image


def stack(images: Sequence[Image.Image | None], *, align: str = "left") -> Image.Image:
    """Images one under another on white (left-aligned or centred); None entries are left out."""
    from PIL import Image

    parts = [im for im in images if im is not None]
    width = max(im.width for im in parts)
    canvas = Image.new("RGB", (width, sum(im.height for im in parts)), "white")
    y = 0
    for im in parts:
        canvas.paste(im, ((width - im.width) // 2 if align == "center" else 0, y))
        y += im.height
    return canvas
