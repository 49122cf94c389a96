"""``spmorph operators``: every discretization with its reference."""

from __future__ import annotations

from ..operators import SOLVABLE_METHODS, operators
from ._common import help_formatter, point_cloud_methods

HELP = "list every Laplace-Beltrami discretization with its options and reference"


def register(sub) -> None:  # noqa: ANN001
    """Add the ``spmorph operators`` parser (its options and help) to the subparsers ``sub``."""
    p = sub.add_parser("operators", help=HELP, description=HELP, formatter_class=help_formatter,
                       epilog="example:\n  spmorph operators\n")
    p.set_defaults(run=run)


def run(args) -> int:  # noqa: ANN001, ARG001
    """Run ``spmorph operators`` with the parsed ``args``; return the exit status (0 on success)."""
    clouds = point_cloud_methods()
    for info in operators():
        notes = []
        if info.method not in SOLVABLE_METHODS:
            notes.append("apply only: no spectrum, so not offered by the commands that solve")
        if info.method in clouds:
            notes.append("also takes point clouds (--points, .xyz, .npy)")
        extra = "".join(f"\n  note: {n}" for n in notes)
        print(info.describe() + extra)
    return 0
