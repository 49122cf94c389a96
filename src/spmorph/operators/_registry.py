"""The table of discretizations behind :func:`spmorph.laplacian`: operators and their options as data.

Each family module registers its builders with :func:`register_operator`,
declaring every keyword option as an :class:`Option` record (its kind,
vocabulary or range, default and meaning).  The registry checks the method
name, the geometry type, the option names and every value (type,
finiteness, range, vocabulary) before a builder runs, fills in the defaults
(so a builder always receives every option it declared, and declares no
default itself), and checks the operator that comes back (finite entries, a
stiffness that is not all zero).  ``spmorph operators``, the option list in
:func:`spmorph.laplacian`'s docstring and the command line's
``--option NAME=VALUE`` parsing (:func:`parse_option`) are all generated
from the records.

A new discretization is one module that registers its builder::

    @register_operator(
        "my-method", summary="...", reference="Author 2020, Title",
        options=(Option.choice("mass", ("fem", "lumped"), "fem", "mass matrix"), BOUNDARY),
        manifold=True,   # defined on edge-manifold meshes only: warn on edges of 3+ faces
    )
    def _my_method(mesh: TriMesh, *, mass: str, boundary: str) -> LaplaceOperator:
        ...

imported once in :mod:`spmorph.operators` (the ``from . import ...`` line).
Numeric options give ``examples`` (representative values on a shape of unit
size), at which the registry-driven tests build the operator.
"""

from __future__ import annotations

import inspect
import re
import textwrap
import warnings
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from numbers import Integral, Real
from typing import Literal, get_args

import numpy as np
import scipy.sparse as sp

from .._typing import DEGENERATE_POLICIES, IntArray
from ..errors import (
    MeshError,
    NonManifoldWarning,
    OptionError,
    check_choice,
    check_integer,
    check_number,
    describe_indices,
)
from ..geometry import PointCloud, TriMesh
from .base import DiscreteLaplacian, LaplaceOperator

__all__ = [
    "Option",
    "OptionKind",
    "OPTION_KINDS",
    "OperatorInfo",
    "register_operator",
    "build",
    "registered",
    "operator_info",
    "option",
    "option_names",
    "parse_option",
    "options_doc",
    "BOUNDARY",
    "DEGENERATE",
    "dirichlet_vertices",
]

OptionKind = Literal["choice", "bool", "int", "float", "weights", "callable"]
#: The kinds of value an :class:`Option` can take.
OPTION_KINDS: tuple[str, ...] = get_args(OptionKind)

_TRUE = ("true", "yes", "on", "1")
_FALSE = ("false", "no", "off", "0")


@dataclass(frozen=True)
class Option:
    """One keyword option of an operator: what values it takes, its default and what it means.

    Build one with :meth:`choice`, :meth:`flag`, :meth:`integer`,
    :meth:`number`, :meth:`weights` or :meth:`function`.

    Attributes
    ----------
    name : str
        The keyword.
    kind : {"choice", "bool", "int", "float", "weights", "callable"}
        ``choice``: one of ``choices``; ``bool``: True or False; ``int``: an
        integer in ``[minimum, maximum]``; ``float``: a finite number in
        ``[minimum, maximum]`` (open bounds when ``strict``); ``weights``:
        one of ``choices`` or a ``(n,)`` array of finite positive weights,
        one per vertex or point; ``callable``: a Python function (given from
        Python only, never on the command line).
    default : object
        The value used when the option is not given.  ``None`` means "from
        the geometry" (``default_doc`` says how); ``None`` is then accepted
        as a value too.
    doc : str
        One line: what the option does.
    choices : tuple of str
        The vocabulary of ``choice`` and ``weights`` options.
    minimum, maximum : float or None
        The range of ``int`` and ``float`` options (None: unbounded).
    strict : bool
        ``float`` only: the bounds themselves are excluded.
    default_doc : str
        What a ``None`` default means (e.g. "0.2 ē ℓ from the mesh").
    geometry : tuple of type
        The geometry types the option applies to; empty for every type the
        operator takes.  Giving it for another type is an
        :class:`~spmorph.errors.OptionError`.
    examples : tuple
        Representative values of a numeric option on a shape of unit size
        (the registry-driven tests build every operator at each of them).
    """

    name: str
    kind: OptionKind
    default: object
    doc: str
    choices: tuple[str, ...] = ()
    minimum: float | None = None
    maximum: float | None = None
    strict: bool = False
    default_doc: str = ""
    geometry: tuple[type, ...] = ()
    examples: tuple[object, ...] = ()

    def __post_init__(self) -> None:
        check_choice("option kind", self.kind, OPTION_KINDS)
        if self.kind in ("choice", "weights") and not self.choices:
            raise ValueError(f"option {self.name!r}: a {self.kind} option needs choices")
        if self.default is None and not self.default_doc:
            raise ValueError(f"option {self.name!r}: a None default needs default_doc (what it means)")
        for value in ((self.default,) if self.default is not None else ()) + tuple(self.examples):
            self.check(value)  # a record whose own default or examples fail its check is a bug

    # -- constructors ---------------------------------------------------------------
    @classmethod
    def choice(cls, name: str, choices: Sequence[str], default: str, doc: str, **more: object) -> Option:
        """An option that is one of ``choices``."""
        return cls(name, "choice", default, doc, choices=tuple(choices), **more)  # type: ignore[arg-type]

    @classmethod
    def flag(cls, name: str, default: bool, doc: str, **more: object) -> Option:
        """A True/False option."""
        return cls(name, "bool", default, doc, **more)  # type: ignore[arg-type]

    @classmethod
    def integer(cls, name: str, default: int | None, doc: str, *, minimum: int | None = None,
                maximum: int | None = None, **more: object) -> Option:
        """An integer option in ``[minimum, maximum]``."""
        return cls(name, "int", default, doc, minimum=minimum, maximum=maximum, **more)  # type: ignore[arg-type]

    @classmethod
    def number(cls, name: str, default: float | None, doc: str, *, minimum: float | None = None,
               maximum: float | None = None, strict: bool = False, **more: object) -> Option:
        """A finite real option in ``[minimum, maximum]`` (``(minimum, maximum)`` with ``strict``)."""
        return cls(name, "float", default, doc, minimum=minimum, maximum=maximum, strict=strict,
                   **more)  # type: ignore[arg-type]

    @classmethod
    def weights(
        cls, name: str, choices: Sequence[str], doc: str, *, default_doc: str, **more: object
    ) -> Option:
        """A named weighting (one of ``choices``) or an explicit ``(n,)`` array of positive weights."""
        return cls(name, "weights", None, doc, choices=tuple(choices), default_doc=default_doc,
                   **more)  # type: ignore[arg-type]

    @classmethod
    def function(cls, name: str, doc: str, *, default_doc: str, **more: object) -> Option:
        """A Python callable (default None: ``default_doc`` says what is done without one)."""
        return cls(name, "callable", None, doc, default_doc=default_doc, **more)  # type: ignore[arg-type]

    # -- checking and parsing ---------------------------------------------------------
    def check(self, value: object, geometry: object = None) -> object:
        """``value`` checked and coerced (``int``, ``float``, ``bool``, ``str`` or a float64 array).

        Raises
        ------
        OptionError
            Naming the option, the value and what it takes.
        """
        if value is None and self.default is None:
            return None
        if self.kind in ("choice", "weights"):
            if isinstance(value, str):
                return check_choice(self.name, value, self.choices)
            if self.kind == "choice":
                raise OptionError(f"{self.name} must be one of {_listed(self.choices)}; got {_short(value)}")
            return self._check_weights(value, geometry)
        if self.kind == "bool":
            if isinstance(value, bool | np.bool_):
                return bool(value)
            raise OptionError(f"{self.name} must be True or False; got {_short(value)}")
        if self.kind == "callable":
            if callable(value):
                return value
            raise OptionError(f"{self.name} must be a callable or None; got {_short(value)}")
        if self.kind == "int":
            lo = None if self.minimum is None else int(self.minimum)
            hi = None if self.maximum is None else int(self.maximum)
            return check_integer(self.name, value, minimum=lo, maximum=hi)
        return check_number(self.name, value, minimum=self.minimum, maximum=self.maximum, strict=self.strict)

    def _check_weights(self, value: object, geometry: object) -> np.ndarray:
        wanted = f"{self.name} must be one of {_listed(self.choices)} or an (n,) array of finite weights > 0"
        if isinstance(value, bool) or isinstance(value, Real | Integral) or not hasattr(value, "__len__"):
            raise OptionError(f"{wanted}; got {_short(value)}")
        try:
            w = np.array(value, dtype=np.float64)
        except (TypeError, ValueError):
            raise OptionError(f"{wanted}; got {_short(value)}") from None
        n = _point_count(geometry)
        if w.ndim != 1 or (n is not None and w.shape[0] != n):
            raise OptionError(f"{wanted}, one per point ({n}); got shape {w.shape}")
        bad = np.flatnonzero(~(np.isfinite(w) & (w > 0)))
        if bad.size:
            raise OptionError(
                f"{self.name}: points {describe_indices(bad)} have a weight that is not finite and > 0"
            )
        w.flags.writeable = False
        return w

    def parse(self, text: str) -> object:
        """The value of command-line text ``text`` (e.g. ``"0.002"``, ``"mixed"``, ``"true"``), checked.

        Examples
        --------
        >>> Option.number("h", None, "diffusion parameter", minimum=0, strict=True,
        ...               default_doc="from the mesh").parse("2e-3")
        0.002
        """
        t = str(text).strip()
        if self.kind == "callable":
            raise OptionError(f"{self.name} takes a Python function, which cannot be given as text; "
                              f"leave it out ({self.default_doc}) or call spmorph from Python")
        if self.kind in ("choice", "weights"):
            return check_choice(self.name, t, self.choices)
        if self.kind == "bool":
            if t.lower() in _TRUE:
                return True
            if t.lower() in _FALSE:
                return False
            raise OptionError(f"{self.name} must be true or false; got {t!r}")
        try:
            value: object = int(t) if self.kind == "int" else float(t)
        except ValueError:
            raise OptionError(f"{self.name} must be {'an integer' if self.kind == 'int' else 'a number'}; "
                              f"got {t!r}") from None
        return self.check(value)

    def values(self) -> tuple[object, ...]:
        """Every value worth building with: the default first, then each choice (or example) besides it."""
        others: tuple[object, ...] = (
            self.choices
            if self.kind in ("choice", "weights")
            else (False, True)
            if self.kind == "bool"
            else self.examples
        )
        return (self.default, *(v for v in others if v != self.default))

    def describe(self) -> str:
        """One line for ``spmorph operators`` and the docstrings: name, what it takes, default, meaning."""
        return f"{self.name} ({self.takes()}; default {self.default_text()}): {self.doc}"

    def takes(self) -> str:
        """What values the option takes, in words (``"number > 0"``, ``"neumann|dirichlet"``, ...)."""
        if self.kind == "choice":
            return "|".join(self.choices)
        if self.kind == "weights":
            return "|".join(self.choices) + " or an (n,) array of weights > 0"
        if self.kind == "bool":
            return "true|false"
        if self.kind == "callable":
            return "a Python callable"
        kind = "integer" if self.kind == "int" else "number"
        lo, hi = self.minimum, self.maximum
        if lo is not None and hi is not None:
            a, b = ("(", ")") if self.strict else ("[", "]")
            return f"{kind} in {a}{_num(lo)}, {_num(hi)}{b}"
        if lo is not None:
            return f"{kind} {'>' if self.strict else '>='} {_num(lo)}"
        if hi is not None:
            return f"{kind} {'<' if self.strict else '<='} {_num(hi)}"
        return kind

    def default_text(self) -> str:
        """The default in words (what ``None`` means, when it is None)."""
        if self.default is None:
            return self.default_doc
        return str(self.default).lower() if isinstance(self.default, bool) else f"{self.default:g}" \
            if isinstance(self.default, float) else str(self.default)


def _num(x: float) -> str:
    return f"{int(x)}" if float(x).is_integer() and abs(x) < 1e15 else f"{x:g}"


def _listed(values: Sequence[str]) -> str:
    return ", ".join(repr(v) for v in values)


def _short(value: object) -> str:
    text = repr(value) if not isinstance(value, np.ndarray) else f"an array of shape {value.shape}"
    return text if len(text) <= 60 else text[:57] + "..."


def _point_count(geometry: object) -> int | None:
    if isinstance(geometry, TriMesh):
        return geometry.n_vertices
    if isinstance(geometry, PointCloud):
        return geometry.n_points
    return None


#: ``boundary``: the boundary condition of the eigenproblem.
BOUNDARY = Option.choice(
    "boundary",
    ("neumann", "dirichlet"),
    "neumann",
    "dirichlet holds the boundary vertices at zero (the eigenproblem is solved on the interior)",
)
#: ``degenerate``: what to do with zero-area faces (see :func:`spmorph.operators.cotan.prepare_lengths`).
DEGENERATE = Option.choice(
    "degenerate",
    DEGENERATE_POLICIES,
    "raise",
    "zero-area faces: raise names them, clamp bounds their area below, mollify lengthens "
    "every edge by the smallest constant that makes each triangle inequality strict",
)


@dataclass(frozen=True)
class OperatorInfo:
    """One discretization: its method name, options, and the paper behind it.

    ``solvable`` is False for a method that only ever gives an apply-only
    operator (no symmetric stiffness and mass pair, so no spectrum).
    ``geometry`` lists the types it accepts.  ``manifold`` is True for a
    discretization defined on edge-manifold meshes only (at most two faces
    per edge): built on a mesh with non-manifold edges it issues a
    :class:`~spmorph.errors.NonManifoldWarning`.
    """

    method: str
    summary: str
    options: tuple[Option, ...]
    reference: str
    solvable: bool = True
    geometry: tuple[type, ...] = (TriMesh,)
    manifold: bool = False

    @property
    def option_names(self) -> tuple[str, ...]:
        """The keyword options it takes, in declaration order."""
        return tuple(o.name for o in self.options)

    def option(self, name: str) -> Option:
        """The :class:`Option` called ``name``, or an :class:`~spmorph.errors.OptionError` listing them."""
        for o in self.options:
            if o.name == name:
                return o
        valid = ", ".join(repr(o) for o in self.option_names) or "none"
        raise OptionError(f"method {self.method!r} does not take option(s) {name!r}; its options are {valid}")

    def describe(self, width: int = 100) -> str:
        """The text ``spmorph operators`` prints for it (lines of at most ``width`` characters)."""
        kinds = " or ".join(t.__name__ for t in self.geometry)
        if self.manifold:
            kinds += " (edge-manifold: it warns on edges of more than two faces)"
        lines = [self.method, *_wrap(self.summary, "  ", width), f"  geometry: {kinds}"]
        for o in self.options:
            lines += _wrap(o.describe(), "  option ", width, "      ")
        if not self.options:
            lines.append("  options: none")
        lines += _wrap(f"reference: {self.reference}", "  ", width)
        return "\n".join(lines)


def _wrap(text: str, first: str, width: int, rest: str | None = None) -> list[str]:
    return textwrap.wrap(
        text,
        width,
        initial_indent=first,
        subsequent_indent=rest if rest is not None else first,
        break_long_words=False,
        break_on_hyphens=False,
    )


@dataclass(frozen=True)
class _Entry:
    info: OperatorInfo
    build: Callable[..., DiscreteLaplacian]


_REGISTRY: dict[str, _Entry] = {}


def _check_builder(method: str, fn: Callable[..., object], options: tuple[Option, ...]) -> None:
    """The builder takes the geometry and exactly the declared options, keyword-only and without defaults."""
    params = list(inspect.signature(fn).parameters.values())
    keywords = [p for p in params[1:] if p.kind is inspect.Parameter.KEYWORD_ONLY]
    names = tuple(p.name for p in keywords)
    if not params or len(keywords) != len(params) - 1 or set(names) != {o.name for o in options}:
        raise TypeError(
            f"operator {method!r}: the builder must be fn(geometry, *, "
            f"{', '.join(o.name for o in options)}); "
            f"it takes {', '.join(p.name for p in params)}"
        )
    with_default = [p.name for p in keywords if p.default is not inspect.Parameter.empty]
    if with_default:
        raise TypeError(
            f"operator {method!r}: give the defaults of {', '.join(with_default)} in their Option records "
            "only (the registry passes every option)"
        )


def register_operator(
    method: str,
    *,
    summary: str,
    reference: str,
    options: Sequence[Option],
    geometry: tuple[type, ...] = (TriMesh,),
    solvable: bool = True,
    manifold: bool = False,
) -> Callable[[Callable[..., DiscreteLaplacian]], Callable[..., DiscreteLaplacian]]:
    """Register ``build(geometry, **options)`` as :func:`spmorph.laplacian`'s ``method``.

    Parameters
    ----------
    method : str
        The name users pass to :func:`spmorph.laplacian`.
    summary, reference : str
        One line each for ``spmorph operators``: what it is, and the paper.
    options : sequence of Option
        Every keyword the builder takes (:data:`BOUNDARY` and
        :data:`DEGENERATE` are shared records).  The builder's signature must
        be ``fn(geometry, *, <each option>)`` with no defaults: the registry
        checks each value and passes every option, defaults filled in.
    geometry : tuple of type
        The geometry types it accepts.
    solvable : bool
        False for a method whose operators have ``apply`` only.
    manifold : bool
        True for a discretization that needs at most two faces per edge (the
        cotangent and FEM families): the registry warns
        (:class:`~spmorph.errors.NonManifoldWarning`) when one is built on a
        mesh with non-manifold edges.

    Raises
    ------
    TypeError
        At import time, when the options are not :class:`Option` records or
        do not match the builder's signature.
    """
    if isinstance(options, Mapping) or not all(isinstance(o, Option) for o in options):
        raise TypeError(f"operator {method!r}: options must be a sequence of Option records, e.g. "
                        "(Option.choice('mass', ('fem', 'lumped'), 'fem', 'the mass matrix'), BOUNDARY)")
    opts = tuple(options)
    if len({o.name for o in opts}) != len(opts):
        raise TypeError(f"operator {method!r}: an option is declared twice")

    def decorate(fn: Callable[..., DiscreteLaplacian]) -> Callable[..., DiscreteLaplacian]:
        if method in _REGISTRY:
            raise ValueError(f"operator {method!r} is registered twice")
        _check_builder(method, fn, opts)
        info = OperatorInfo(method, summary, opts, reference, solvable, tuple(geometry), manifold)
        _REGISTRY[method] = _Entry(info, fn)
        return fn

    return decorate


def registered() -> tuple[OperatorInfo, ...]:
    """Every registered operator, in registration order."""
    return tuple(e.info for e in _REGISTRY.values())


def _entry(method: str) -> _Entry:
    if not isinstance(method, str):
        raise OptionError(f"method must be a name, one of {_listed(tuple(_REGISTRY))}; got {_short(method)}")
    return _REGISTRY[check_choice("method", method, tuple(_REGISTRY))]


def operator_info(method: str) -> OperatorInfo:
    """The :class:`OperatorInfo` of ``method``."""
    return _entry(method).info


def option_names(method: str) -> tuple[str, ...]:
    """The keyword options ``method`` takes."""
    return _entry(method).info.option_names


def option(method: str, name: str) -> Option:
    """The :class:`Option` record of ``method``'s option ``name``."""
    return _entry(method).info.option(name)


def parse_option(method: str, name: str, text: str) -> object:
    """The typed value of ``method``'s option ``name`` written as text (``--option NAME=VALUE``).

    Raises
    ------
    OptionError
        For an option ``method`` does not take (listing those it does), or
        text that is not a valid value (naming what it takes).

    Examples
    --------
    >>> parse_option("heat", "h", "0.002"), parse_option("cotan", "mass", "fem")
    (0.002, 'fem')
    >>> parse_option("burago", "dimension", "2.5")
    Traceback (most recent call last):
    ...
    spmorph.errors.OptionError: dimension must be an integer; got '2.5'
    """
    return option(method, name).parse(text)


_ABSOLUTE_VALUE = re.compile(r"(?<![\w|])\|[^|\s][^|]*(?<=\S)\|(?![\w|])")


def options_doc(indent: str = "", width: int = 100) -> str:
    """Every method's options as text (the option list of :func:`spmorph.laplacian`'s docstring)."""
    lines: list[str] = []
    for info in registered():
        lines.append(f"{indent}``{info.method}``")
        for o in info.options:
            # |x| in prose is a substitution reference in reStructuredText (the docs site renders this
            # docstring): quote it as a literal, kept on one line
            text = _ABSOLUTE_VALUE.sub(lambda m: "``" + m.group(0).replace(" ", "\0") + "``", o.describe())
            lines += [line.replace("\0", " ")
                      for line in _wrap(text, indent + "    - ", width, indent + "      ")]
        if not info.options:
            lines.append(f"{indent}    (no options)")
    return "\n".join(lines)


def build(geometry: object, method: str, options: Mapping[str, object]) -> DiscreteLaplacian:
    """Check ``options`` against ``method``'s records, build the operator and check what comes back."""
    entry = _entry(method)
    info = entry.info
    if not isinstance(geometry, info.geometry):
        kinds = " or ".join(t.__name__ for t in info.geometry)
        raise OptionError(f"method {method!r} needs a {kinds}; got {type(geometry).__name__}")
    unknown = sorted(set(options) - set(info.option_names))
    if unknown:
        valid = ", ".join(repr(o) for o in info.option_names) or "none"
        raise OptionError(f"method {method!r} does not take option(s) {', '.join(map(repr, unknown))}; "
                          f"its options are {valid}")
    values: dict[str, object] = {}
    for o in info.options:
        given = options.get(o.name, o.default)
        if o.geometry and options.get(o.name) is not None and not isinstance(geometry, o.geometry):
            kinds = " or ".join(t.__name__ for t in o.geometry)
            raise OptionError(f"option {o.name!r} of method {method!r} applies to a {kinds} only; "
                              f"got a {type(geometry).__name__}")
        values[o.name] = o.check(given, geometry)
    op = entry.build(geometry, **values)
    _check_result(method, op)
    if info.manifold and isinstance(geometry, TriMesh):
        _warn_non_manifold(geometry, method)
    return op


def _warn_non_manifold(mesh: TriMesh, method: str) -> None:
    """Warn when ``mesh`` has edges with more than two faces, where a manifold discretization is ill-defined.

    A cotangent (or FEM) weight of an edge sums a term from each face on it;
    with three or more faces that sum discretizes no surface's Laplacian,
    though the matrix can be built.  Sharp & Crane's tufted-cover Laplacian
    (``method="tufted"``) is made for such meshes.
    """
    bad = np.flatnonzero(np.asarray(mesh.edge_face_counts) > 2)
    if bad.size:
        first = tuple(int(v) for v in mesh.edges[bad[0]])
        # the caller of spmorph.laplacian
        warnings.warn(
            f"method {method!r} is defined on edge-manifold meshes, but {describe_indices(bad)} edges have "
            "more than "
            f"two faces (first: edge {first}); there it adds up the weights of every face on the edge as if "
            "they "
            "were the edge's two sides; use method='tufted' (Sharp & Crane 2020), which is made for "
            "non-manifold "
            "meshes",
            NonManifoldWarning,
            stacklevel=4,
        )


def _check_result(method: str, op: DiscreteLaplacian) -> None:
    """Refuse an operator with non-finite entries or an all-zero stiffness (every eigenvalue would be 0)."""
    if isinstance(op, LaplaceOperator):
        parts = {"stiffness": op.stiffness, "mass": op.mass}
    else:
        parts = {
            k: v
            for k, v in (("weights", getattr(op, "weights", None)), ("scale", getattr(op, "scale", None)))
            if v is not None
        }
    for name, A in parts.items():
        data = A.data if sp.issparse(A) else np.asarray(A)
        if not np.isfinite(data).all():
            raise MeshError(f"method {method!r} gave a {name} with non-finite entries on this geometry "
                            "(coordinates or options out of floating-point range); rescale the geometry or "
                            "change the options")
    if isinstance(op, LaplaceOperator) and op.n > 1 and not np.any(op.stiffness.data):
        raise MeshError(
            f"method {method!r} gave an all-zero stiffness matrix: no two of the {op.n} vertices are "
            "coupled (no edges, or no neighbours within the operator's radius), so every eigenvalue "
            "would be 0"
        )


def dirichlet_vertices(mesh: TriMesh | PointCloud, boundary: str) -> IntArray | None:
    """The boundary vertices to hold at zero for ``boundary="dirichlet"``; ``None`` for Neumann."""
    check_choice("boundary", boundary, ("neumann", "dirichlet"))
    if boundary == "neumann":
        return None
    if not isinstance(mesh, TriMesh) or mesh.n_faces == 0:
        raise OptionError("boundary='dirichlet' needs a triangle mesh with a boundary")
    d = np.unique(np.asarray(mesh.boundary_edges))
    if d.size == 0:
        raise OptionError("boundary='dirichlet' needs a mesh with a boundary; this one is closed")
    if d.size == mesh.n_vertices:
        raise OptionError(
            "boundary='dirichlet' leaves no interior vertex (every vertex is on the boundary), so "
            "there is nothing to solve for; use boundary='neumann' or a finer mesh"
        )
    labels = np.asarray(mesh.component_labels)
    free = np.setdiff1d(np.arange(labels.max(initial=-1) + 1), labels[d])
    if free.size:  # a component that touches no boundary keeps the constants: eigenvalue 0 under "Dirichlet"
        stuck = np.flatnonzero(np.isin(labels, free))
        raise OptionError(
            f"boundary='dirichlet': {describe_indices(stuck)} vertices lie in connected components "
            "without a boundary (closed parts, or vertices in no face), where no value is held, so "
            "the problem keeps an eigenvalue 0; drop them (spmorph.geometry.clean) or use "
            "boundary='neumann'"
        )
    return d
