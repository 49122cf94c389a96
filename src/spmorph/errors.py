"""The spmorph exception hierarchy.

Every error the library raises on purpose derives from :class:`SpmorphError`,
so ``except spmorph.SpmorphError`` catches them all.  The leaf classes also
derive from the builtin exception a Python user would expect (``ValueError``
for bad input, ``RuntimeError`` for a solver that did not converge,
``ImportError`` for a missing extra), so generic handlers keep working.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Sequence
from numbers import Integral, Real

import numpy as np

__all__ = [
    "SpmorphError",
    "MeshError",
    "ArrayShapeError",
    "NonFiniteVertexError",
    "FaceIndexError",
    "RepeatedVertexFaceError",
    "DegenerateFaceError",
    "DuplicateFaceError",
    "NonManifoldEdgeError",
    "NonManifoldVertexError",
    "OrientationError",
    "UnreferencedVertexError",
    "FormatError",
    "MissingFileError",
    "FilePermissionError",
    "OptionError",
    "DataNotFoundError",
    "OutputExistsError",
    "ConvergenceError",
    "TimeLimitError",
    "ResourceLimitError",
    "MissingDependencyError",
    "SpmorphWarning",
    "NonManifoldWarning",
    "NotAFaceScanWarning",
    "describe_indices",
    "check_choice",
    "check_positive",
    "check_integer",
    "check_number",
    "check_rng",
]


def describe_indices(indices: Iterable[int] | np.ndarray, *, first: int = 5) -> str:
    """Format indices as ``"3 (0, 4, 9)"``: the count, then the first few."""
    idx = np.asarray(list(indices) if not isinstance(indices, np.ndarray) else indices).ravel()
    shown = ", ".join(str(int(i)) for i in idx[:first])
    more = ", ..." if idx.size > first else ""
    return f"{idx.size} ({shown}{more})"


class SpmorphError(Exception):
    """Root of every error spmorph raises on purpose."""


class MeshError(SpmorphError, ValueError):
    """A mesh (or point cloud) is not what the operation needs.

    Attributes
    ----------
    faces : (k,) ndarray of int64
        Indices of the offending faces (empty when the problem is not about faces).
    vertices : (j,) ndarray of int64
        Indices of the offending vertices.
    path : str or None
        The file the mesh came from, when known.
    """

    def __init__(
        self,
        message: str,
        *,
        faces: Sequence[int] | np.ndarray = (),
        vertices: Sequence[int] | np.ndarray = (),
        path: str | None = None,
    ) -> None:
        self.detail = message
        self.faces = np.asarray(faces, dtype=np.int64).ravel()
        self.vertices = np.asarray(vertices, dtype=np.int64).ravel()
        self.path = path
        super().__init__(f"{path}: {message}" if path else message)

    def with_path(self, path: str) -> MeshError:
        """The same error, its message prefixed with the file it came from."""
        err = type(self)(self.detail, faces=self.faces, vertices=self.vertices, path=str(path))
        err.__cause__ = self.__cause__
        return err


class ArrayShapeError(MeshError):
    """An array has the wrong shape or dtype (never silently transposed)."""


class NonFiniteVertexError(MeshError):
    """Vertex coordinates contain NaN or infinity, or are too large (or span too little) to compute with in float64."""


class FaceIndexError(MeshError):
    """A face refers to a vertex index that is negative or past the last vertex."""


class RepeatedVertexFaceError(MeshError):
    """A face uses the same vertex more than once."""


class DegenerateFaceError(MeshError):
    """A face has (numerically) zero area."""


class DuplicateFaceError(MeshError):
    """Two or more faces use the same three vertices."""


class NonManifoldEdgeError(MeshError):
    """An edge is shared by more than two faces."""


class NonManifoldVertexError(MeshError):
    """The faces around a vertex form more than one fan (a "bow-tie")."""


class OrientationError(MeshError):
    """Two faces sharing an edge traverse it in the same direction."""


class UnreferencedVertexError(MeshError):
    """A vertex is used by no face."""


class FormatError(SpmorphError, ValueError):
    """A file is malformed, truncated, or not in the format its name says.

    Attributes
    ----------
    path : str
        The file.
    line : int or None
        The 1-based line number for text formats, when known.
    """

    def __init__(self, path: str, message: str, *, line: int | None = None) -> None:
        self.path = str(path)
        self.line = line
        self.detail = message
        where = f"{self.path}, line {line}" if line is not None else self.path
        super().__init__(f"{where}: {message}")


class MissingFileError(FormatError, FileNotFoundError):
    """An input file (a mesh, a material library, a texture image) does not exist.

    Both a :class:`FormatError` (with its ``path``) and a
    :class:`FileNotFoundError`, so ``except FileNotFoundError`` and
    ``except OSError`` catch it as they would for ``open``.
    """


class FilePermissionError(FormatError, PermissionError):
    """An input file exists but may not be read; also a :class:`PermissionError`."""


class DataNotFoundError(SpmorphError, FileNotFoundError):
    """The sample data folder (``SPMORPH_DATA``), or a file in it, is absent."""


class OptionError(SpmorphError, ValueError):
    """An option has a value outside its closed vocabulary or valid range."""


class OutputExistsError(SpmorphError, FileExistsError):
    """An output file exists already (or is an input) and ``force`` was not given."""


class ConvergenceError(SpmorphError, RuntimeError):
    """An iterative solver stopped before it converged.

    Attributes
    ----------
    converged : int
        How many of the requested quantities (e.g. eigenpairs) did converge.
    """

    def __init__(self, message: str, *, converged: int = 0) -> None:
        self.converged = converged
        super().__init__(message)


class TimeLimitError(ConvergenceError):
    """A computation ran past the ``time_limit`` it was given."""


class ResourceLimitError(SpmorphError, MemoryError):
    """A structure would need more memory than the limit (``SPMORPH_MAX_BYTES``); nothing was allocated."""


class MissingDependencyError(SpmorphError, ImportError):
    """An optional dependency is not installed; the message names the extra."""


class SpmorphWarning(UserWarning):
    """Root of the warnings spmorph issues: a result was computed, but may not mean what the caller expects."""


class NonManifoldWarning(SpmorphWarning):
    """A cotangent-type operator was built on a mesh with non-manifold edges, where it is ill-defined."""


class NotAFaceScanWarning(SpmorphWarning):
    """A symmetry analysis ran on a mesh that is not an open face scan (closed, several components, genus > 0)."""


def check_positive(option: str, value: object) -> float:
    """Return ``value`` as a float if it is a finite number > 0, else raise :class:`OptionError`."""
    if isinstance(value, bool):
        raise OptionError(f"{option} must be a positive number; got {value!r}")
    try:
        v = float(value)  # type: ignore[arg-type]
    except (TypeError, ValueError):
        raise OptionError(f"{option} must be a positive number; got {value!r}") from None
    if not (math.isfinite(v) and v > 0.0):
        raise OptionError(f"{option} must be a finite number > 0; got {value!r}")
    return v


def check_choice(option: str, value: object, valid: Iterable[str]) -> str:
    """Return ``value`` if it is one of ``valid``, else raise :class:`OptionError` listing them."""
    valid = tuple(valid)
    if value not in valid:
        listed = ", ".join(repr(v) for v in valid)
        raise OptionError(f"unknown {option} {value!r}; valid values are {listed}")
    return value  # type: ignore[return-value]


def _wanted(what: str, minimum: float | None, maximum: float | None, *, strict: bool) -> str:
    """``"an integer in [1, 7]"``, ``"a finite number > 0"``: what a range check asks for, in words."""
    if minimum is not None and maximum is not None:
        lo, hi = ("(", ")") if strict else ("[", "]")
        return f"{what} in {lo}{minimum}, {maximum}{hi}"
    if minimum is not None:
        return f"{what} {'>' if strict else '>='} {minimum}"
    if maximum is not None:
        return f"{what} {'<' if strict else '<='} {maximum}"
    return what


def check_integer(option: str, value: object, *, minimum: int | None = None, maximum: int | None = None) -> int:
    """Return ``value`` as an ``int`` if it is an integer (not a bool) within ``[minimum, maximum]``.

    Raises
    ------
    OptionError
        Naming the option, the value and the valid range.

    Examples
    --------
    >>> check_integer("k", 5, minimum=1)
    5
    >>> check_integer("k", 0, minimum=1)
    Traceback (most recent call last):
    ...
    spmorph.errors.OptionError: k must be an integer >= 1; got 0
    """
    wanted = _wanted("an integer", minimum, maximum, strict=False)
    if isinstance(value, bool) or not isinstance(value, Integral):
        raise OptionError(f"{option} must be {wanted}; got {value!r}")
    v = int(value)
    if (minimum is not None and v < minimum) or (maximum is not None and v > maximum):
        raise OptionError(f"{option} must be {wanted}; got {v}")
    return v


def check_number(
    option: str,
    value: object,
    *,
    minimum: float | None = None,
    maximum: float | None = None,
    strict: bool = False,
) -> float:
    """Return ``value`` as a finite ``float`` within ``[minimum, maximum]`` (open bounds with ``strict``).

    Booleans, strings, NaN and infinities are refused.

    Raises
    ------
    OptionError
        Naming the option, the value and the valid range.

    Examples
    --------
    >>> check_number("tol", 1e-8, minimum=0)
    1e-08
    >>> check_number("sigma", float("nan"))
    Traceback (most recent call last):
    ...
    spmorph.errors.OptionError: sigma must be a finite number; got nan
    """
    wanted = _wanted("a finite number", minimum, maximum, strict=strict)
    if isinstance(value, bool) or not isinstance(value, Real):
        raise OptionError(f"{option} must be {wanted}; got {value!r}")
    v = float(value)
    if not math.isfinite(v):
        raise OptionError(f"{option} must be {wanted}; got {v}")
    if minimum is not None and (v < minimum or (strict and v == minimum)):
        raise OptionError(f"{option} must be {wanted}; got {v}")
    if maximum is not None and (v > maximum or (strict and v == maximum)):
        raise OptionError(f"{option} must be {wanted}; got {v}")
    return v


def check_rng(option: str, value: object) -> np.random.Generator:
    """A :class:`numpy.random.Generator` from a seed (a non-negative integer), a Generator, or None.

    Raises
    ------
    OptionError
        For anything else (a string, a float, a negative seed).

    Examples
    --------
    >>> bool(check_rng("rng", 0).integers(10) == check_rng("rng", 0).integers(10))
    True
    """
    if isinstance(value, np.random.Generator):
        return value
    if value is None or (isinstance(value, Integral) and not isinstance(value, bool) and int(value) >= 0):
        return np.random.default_rng(value)  # type: ignore[arg-type]
    if isinstance(value, np.random.SeedSequence | np.random.BitGenerator):
        return np.random.default_rng(value)
    raise OptionError(f"{option} must be a non-negative integer seed, a numpy Generator or None; got {value!r}")
