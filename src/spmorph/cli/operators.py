"""``spmorph operators``: every discretization with its reference."""

from __future__ import annotations

from ..operators import operators
from ._common import help_formatter

HELP = "list every Laplace-Beltrami discretization with its options and reference"


def register(sub) -> None:  # noqa: ANN001
    p = sub.add_parser("operators", help=HELP, description=HELP, formatter_class=help_formatter,
                       epilog="example:\n  spmorph operators\n")
    p.set_defaults(run=run)


def run(args) -> int:  # noqa: ANN001, ARG001
    for info in operators():
        print(info.describe())
    return 0
