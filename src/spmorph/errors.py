"""The spmorph exception hierarchy.

Every error the library raises on purpose derives from :class:`SpmorphError`,
so ``except spmorph.SpmorphError`` catches them all.  The leaf classes also
derive from the builtin exception a Python user would expect (``ValueError``
for bad input, ``RuntimeError`` for a solver that did not converge,
``ImportError`` for a missing extra), so generic handlers keep working.
"""

from __future__ import annotations

import math as _math
import os as _os
from collections.abc import Iterable as _Iterable
from collections.abc import Sequence as _Sequence
from numbers import Integral as _Integral
from numbers import Real as _Real

import numpy as _np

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


def describe_indices(indices: _Iterable[int] | _np.ndarray, *, first: int = 5) -> str:
    """Format indices as ``"3 (0, 4, 9)"``: the count, then the first few.

    Parameters
    ----------
    indices : iterable of int or ndarray
        The offending faces, vertices or rows (any shape; flattened).
    first : int, optional
        How many to show before ``...``.

    Returns
    -------
    str
        For an error message.

    Examples
    --------
    >>> describe_indices([0, 4, 9, 10, 11, 12], first=3)
    '6 (0, 4, 9, ...)'
    """
    idx = _np.asarray(list(indices) if not isinstance(indices, _np.ndarray) else indices).ravel()
    shown = ", ".join(str(int(i)) for i in idx[:first])
    more = ", ..." if idx.size > first else ""
    return f"{idx.size} ({shown}{more})"


class SpmorphError(Exception):
    """Root of every error spmorph raises on purpose."""


class MeshError(SpmorphError, ValueError):
    """A mesh (or point cloud) is not what the operation needs.

    Parameters
    ----------
    message : str
        What is wrong, in one line.
    faces, vertices : sequence of int, optional
        The offending elements.
    path : str or path-like, optional
        The file the mesh came from; it prefixes the message.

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
        faces: _Sequence[int] | _np.ndarray = (),
        vertices: _Sequence[int] | _np.ndarray = (),
        path: str | _os.PathLike[str] | None = None,
    ) -> None:
        self.detail = message
        self.faces = _np.asarray(faces, dtype=_np.int64).ravel()
        self.vertices = _np.asarray(vertices, dtype=_np.int64).ravel()
        self.path = None if path is None else str(path)
        super().__init__(f"{path}: {message}" if path else message)

    def with_path(self, path: str | _os.PathLike[str]) -> MeshError:
        """The same error, its message prefixed with the file it came from.

        Parameters
        ----------
        path : str or path-like
            The file the mesh was read from.

        Returns
        -------
        MeshError
            A new error of the same class with the same indices and cause.
        """
        err = type(self)(self.detail, faces=self.faces, vertices=self.vertices, path=str(path))
        err.__cause__ = self.__cause__
        return err


class ArrayShapeError(MeshError):
    """An array has the wrong shape or dtype (never silently transposed)."""


class NonFiniteVertexError(MeshError):
    """Vertex coordinates contain NaN or infinity, or are too large (or span too little) for float64."""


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

    Parameters
    ----------
    path : str or path-like
        The file.
    message : str
        What is wrong, in one line.
    line : int, optional
        The 1-based line of a text format.

    Attributes
    ----------
    path : str
        The file.
    line : int or None
        The 1-based line number for text formats, when known.
    """

    def __init__(self, path: str | _os.PathLike[str], message: str, *, line: int | None = None) -> None:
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

    Parameters
    ----------
    message : str
    converged : int, optional
        How many of the requested quantities did converge.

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
    """Root of spmorph's warnings: a result was computed, but may not mean what the caller expects."""


class NonManifoldWarning(SpmorphWarning):
    """A cotangent-type operator was built on a mesh with non-manifold edges, where it is ill-defined."""


class NotAFaceScanWarning(SpmorphWarning):
    """A symmetry analysis ran on a mesh that is not an open face scan (closed, components, genus > 0)."""


def check_positive(option: str, value: object) -> float:
    """Return ``value`` as a float if it is a finite number > 0, else raise :class:`OptionError`.

    Unlike :func:`check_number` this accepts what ``float`` converts (a
    numeric string such as ``"0.5"``), for values typed on a command line.

    Parameters
    ----------
    option : str
        The option's name, for the message.
    value : object
        The value given.

    Returns
    -------
    float
        ``float(value)``.

    Raises
    ------
    OptionError
        For a bool, a value ``float`` cannot convert, NaN, an infinity or a
        number <= 0.
    """
    if isinstance(value, bool):
        raise OptionError(f"{option} must be a positive number; got {value!r}")
    try:
        v = float(value)  # type: ignore[arg-type]
    except (TypeError, ValueError):
        raise OptionError(f"{option} must be a positive number; got {value!r}") from None
    if not (_math.isfinite(v) and v > 0.0):
        raise OptionError(f"{option} must be a finite number > 0; got {value!r}")
    return v


def check_choice(option: str, value: object, valid: _Iterable[str]) -> str:
    """Return ``value`` if it is one of ``valid``, else raise :class:`OptionError` listing them.

    Parameters
    ----------
    option : str
        The option's name, for the message.
    value : object
        The value given.
    valid : iterable of str
        The vocabulary.

    Returns
    -------
    str
        ``value``.

    Raises
    ------
    OptionError
        Naming the value and every valid one.

    Examples
    --------
    >>> check_choice("mass", "fem", ("fem", "lumped"))
    'fem'
    """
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


def check_integer(
    option: str, value: object, *, minimum: int | None = None, maximum: int | None = None
) -> int:
    """Return ``value`` as an ``int`` if it is an integer (not a bool) within ``[minimum, maximum]``.

    Parameters
    ----------
    option : str
        The option's name, for the message.
    value : object
        The value given: a Python or numpy integer.
    minimum, maximum : int or None, optional
        Inclusive bounds; None for none.

    Returns
    -------
    int
        ``int(value)``.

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
    if isinstance(value, bool) or not isinstance(value, _Integral):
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

    Parameters
    ----------
    option : str
        The option's name, for the message.
    value : object
        The value given: a Python or numpy real number.
    minimum, maximum : float or None, optional
        Bounds; None for none.
    strict : bool, optional
        Exclude the bounds themselves.

    Returns
    -------
    float
        ``float(value)``.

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
    if isinstance(value, bool) or not isinstance(value, _Real):
        raise OptionError(f"{option} must be {wanted}; got {value!r}")
    v = float(value)
    if not _math.isfinite(v):
        raise OptionError(f"{option} must be {wanted}; got {v}")
    if minimum is not None and (v < minimum or (strict and v == minimum)):
        raise OptionError(f"{option} must be {wanted}; got {v}")
    if maximum is not None and (v > maximum or (strict and v == maximum)):
        raise OptionError(f"{option} must be {wanted}; got {v}")
    return v


def check_rng(option: str, value: object) -> _np.random.Generator:
    """A :class:`numpy.random.Generator` from a seed (a non-negative integer), a Generator, or None.

    Parameters
    ----------
    option : str
        The option's name, for the message.
    value : int, numpy.random.Generator, SeedSequence, BitGenerator or None
        A seed, a generator (returned as it is) or None (fresh entropy).

    Returns
    -------
    numpy.random.Generator

    Raises
    ------
    OptionError
        For anything else (a string, a float, a negative seed).

    Examples
    --------
    >>> bool(check_rng("rng", 0).integers(10) == check_rng("rng", 0).integers(10))
    True
    """
    if isinstance(value, _np.random.Generator):
        return value
    if value is None or (isinstance(value, _Integral) and not isinstance(value, bool) and int(value) >= 0):
        return _np.random.default_rng(value)  # type: ignore[arg-type]
    if isinstance(value, _np.random.SeedSequence | _np.random.BitGenerator):
        return _np.random.default_rng(value)
    raise OptionError(
        f"{option} must be a non-negative integer seed, a numpy Generator or None; got {value!r}"
    )
