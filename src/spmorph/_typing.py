"""Type aliases shared across spmorph."""

from __future__ import annotations

from collections.abc import Callable  # noqa: F401  (used in a string alias)
from typing import Literal, TypeAlias, get_args

import numpy as np
import numpy.typing as npt

__all__ = [
    "Vertices",
    "Faces",
    "FloatArray",
    "IntArray",
    "RngLike",
    "DegeneratePolicy",
    "DEGENERATE_POLICIES",
    "ProgressCallback",
]

Vertices: TypeAlias = npt.NDArray[np.float64]
"""(n, 3) float64 vertex positions."""
Faces: TypeAlias = npt.NDArray[np.int64]
"""(m, 3) int64 vertex indices, counter-clockwise seen from outside."""
FloatArray: TypeAlias = npt.NDArray[np.float64]
IntArray: TypeAlias = npt.NDArray[np.int64]
RngLike: TypeAlias = "int | np.random.Generator | None"
DegeneratePolicy: TypeAlias = Literal["raise", "clamp", "mollify"]
#: The values of :data:`DegeneratePolicy`, for run-time checks.
DEGENERATE_POLICIES: tuple[str, ...] = get_args(DegeneratePolicy)

ProgressCallback: TypeAlias = "Callable[[int, int, str], None]"
"""``progress(done, total, message)``: how long work reports how far it has got (the CLI prints it)."""
