""":func:`laplacian` and the lists of methods, re-exported by :mod:`spmorph.operators`."""

from __future__ import annotations

from ..geometry import PointCloud, TriMesh
from . import cotan, fem, graph, heat, pointcloud, robust, sharpening  # noqa: F401  (each registers its methods)
from ._registry import (
    OperatorInfo,
    build,
    options_doc,
    registered,
)
from .base import LaplaceOperator
from .sharpening import ApplyOnlyOperator

__all__ = ["laplacian", "operators", "METHODS", "SOLVABLE_METHODS"]

#: Every method name :func:`laplacian` accepts, in the order ``spmorph operators`` lists them.
METHODS: tuple[str, ...] = tuple(i.method for i in registered())
#: The methods whose operators have a spectrum (a stiffness and a mass matrix), for commands that solve.
SOLVABLE_METHODS: tuple[str, ...] = tuple(i.method for i in registered() if i.solvable)


def operators() -> tuple[OperatorInfo, ...]:
    """Every operator spmorph builds, with its options and reference."""
    return registered()


def laplacian(
    geometry: TriMesh | PointCloud, /, method: str = "cotan", **options: object
) -> LaplaceOperator | ApplyOnlyOperator:
    """Build a discrete Laplace–Beltrami operator.

    Parameters
    ----------
    geometry : TriMesh or PointCloud
        What the method accepts (``spmorph operators`` says); positional, so
        that ``geometry=`` stays free for an option (``fem`` has one).
    method : str
        One of :data:`METHODS`.
    **options
        Keyword options of the method, each checked before the operator is
        built: an option the method does not take, a value of the wrong
        type, a non-finite number, a number out of range or a name outside
        the vocabulary is an :class:`~spmorph.errors.OptionError` naming the
        option and what it takes.  An option left out takes its default.
        Every method's options (generated from the registry's
        :class:`Option` records; ``spmorph operators`` prints the same):

    {options}

    Returns
    -------
    LaplaceOperator or ApplyOnlyOperator
        ``L, M = op``; ``op.apply(f)`` is ``Δf = −M⁻¹ L f``.  Methods whose
        operator is not symmetric (``mayer``; ``desbrun2`` with
        ``differences="absolute"``) return an :class:`ApplyOnlyOperator`,
        with ``apply`` only.  Both follow :class:`DiscreteLaplacian`.
        ``L`` and ``M`` are :class:`scipy.sparse.csr_array`: use ``L @ f``
        (``L * f`` is element-wise); ``op.matrices(kind="matrix")`` gives
        ``csr_matrix`` for code written for igl or lapy.

    Raises
    ------
    OptionError
        An unknown method or option, or a bad option value; an operator
        whose neighbourhood options couple no vertices (it would be zero).
    MeshError
        The geometry does not suit the method (the subclass names the
        offending faces or vertices), or it gives non-finite entries.
    ResourceLimitError
        The operator would need more memory than ``SPMORPH_MAX_BYTES``.

    Examples
    --------
    >>> import spmorph
    >>> op = spmorph.laplacian(spmorph.shapes.icosphere(3), "cotan", mass="mixed")
    >>> L, M = op
    >>> bool(abs(L.sum()) < 1e-9), round(op.total_mass, 2)   # rows sum to 0; area ≈ 4π (inscribed)
    (True, 12.51)
    """
    return build(geometry, method, options)  # type: ignore[return-value]


laplacian.__doc__ = (laplacian.__doc__ or "").replace("    {options}", options_doc(indent=" " * 8))
