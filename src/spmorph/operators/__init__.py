"""Discrete Laplace–Beltrami operators: geometry in, :class:`LaplaceOperator` out.

``spmorph.laplacian(geometry, method=..., **options)`` is the one entry point;
:func:`operators` lists every method with its options (:class:`Option`
records) and reference.  Each family module registers its methods (see
:mod:`spmorph.operators._registry`).
"""

from . import cotan, fem, graph, heat, pointcloud, robust, sharpening  # noqa: F401  (each registers its methods)
from ._api import METHODS, SOLVABLE_METHODS, laplacian, operators
from ._registry import OperatorInfo, Option, operator_info, option, option_names, parse_option
from .base import DiscreteLaplacian, LaplaceOperator
from .cotan import MASS_KINDS
from .sharpening import ApplyOnlyOperator

__all__ = [
    "LaplaceOperator",
    "ApplyOnlyOperator",
    "DiscreteLaplacian",
    "Option",
    "OperatorInfo",
    "laplacian",
    "operators",
    "operator_info",
    "option",
    "option_names",
    "parse_option",
    "METHODS",
    "SOLVABLE_METHODS",
    "MASS_KINDS",
]
