"""The memory limit shared by every layer: estimate before allocating, refuse with a clear message.

One rule for every large structure spmorph builds (parse buffers, neighbour
pairs, dense matrices, canvases, texture images): compute the bytes it will
need, and refuse with :class:`~spmorph.errors.ResourceLimitError` (or, in a
reader, a :class:`~spmorph.errors.FormatError` naming the file) when that is
more than :func:`max_bytes`.
"""

from __future__ import annotations

import os

from .errors import OptionError, ResourceLimitError

__all__ = ["DEFAULT_MAX_BYTES", "max_bytes", "format_bytes", "check_allocation"]

# : The default memory limit (4 GiB) of any single structure spmorph allocates; ``SPMORPH_MAX_BYTES``
# overrides it.
DEFAULT_MAX_BYTES = 4 * 2**30


def max_bytes() -> int:
    """The memory limit in bytes: ``$SPMORPH_MAX_BYTES`` if set, else :data:`DEFAULT_MAX_BYTES`.

    Read at every call, so that a process (or a test) can change it.

    Raises
    ------
    OptionError
        If ``SPMORPH_MAX_BYTES`` is not a positive integer (``1e9``-style floats are accepted).

    Examples
    --------
    >>> max_bytes() >= 1
    True
    """
    text = os.environ.get("SPMORPH_MAX_BYTES", "").strip()
    if not text:
        return DEFAULT_MAX_BYTES
    try:
        value = int(float(text)) if any(c in text for c in ".eE") else int(text)
    except (ValueError, OverflowError):
        value = 0
    if value < 1:
        raise OptionError(f"SPMORPH_MAX_BYTES must be a positive number of bytes; got {text!r}")
    return value


def format_bytes(n: float) -> str:
    """``n`` bytes as a short human-readable size (binary units).

    Examples
    --------
    >>> format_bytes(512), format_bytes(3 * 2**30), format_bytes(2.4e13)
    ('512 B', '3.0 GiB', '21.8 TiB')
    """
    for unit in ("B", "KiB", "MiB", "GiB", "TiB", "PiB"):
        if abs(n) < 1024 or unit == "PiB":
            return f"{int(n)} B" if unit == "B" else f"{n:.1f} {unit}"
        n /= 1024
    raise AssertionError("unreachable")  # pragma: no cover


def check_allocation(what: str, nbytes: float, *, hint: str = "") -> None:
    """Refuse to allocate ``nbytes`` for ``what`` when that exceeds :func:`max_bytes`.

    ``what`` names the structure in the message ("the neighbour pairs of
    heat with h=0.5 (3.1e9 pairs)"); ``hint`` says how to need less.

    Raises
    ------
    ResourceLimitError
        With the structure, the estimated size and the limit.

    Examples
    --------
    >>> check_allocation("a small array", 1024)
    >>> check_allocation("a huge array", 2.0**80)  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    spmorph.errors.ResourceLimitError: a huge array would need 1073741824.0 PiB of memory, more than ...
    """
    limit = max_bytes()
    if nbytes <= limit:
        return
    tail = f"; {hint}" if hint else ""
    raise ResourceLimitError(
        f"{what} would need {format_bytes(nbytes)} of memory, more than the limit of "
        f"{format_bytes(limit)} (set SPMORPH_MAX_BYTES to raise it){tail}"
    )
