"""Helpers shared by the commands: output safety, tables, operator options, progress."""

from __future__ import annotations

import argparse
import csv
import io
import json
import sys
import time
from collections.abc import Iterable, Sequence
from pathlib import Path

from .._files import atomic_output
from ..errors import OptionError, OutputExistsError
from ..operators import MASS_KINDS, METHODS, option_names

__all__ = ["check_outputs", "Progress", "ProgressBar", "help_formatter", "write_csv", "write_json", "add_operator_options"]

help_formatter = argparse.RawDescriptionHelpFormatter


def check_outputs(outputs: Iterable[Path], *, inputs: Iterable[Path] = (), force: bool = False) -> None:
    """Refuse to write over an input (ever) or over an existing output (unless ``force``)."""
    ins = [Path(p).resolve() for p in inputs]
    for out in outputs:
        target = Path(out).resolve()
        if target in ins:
            raise OutputExistsError(f"{out}: refusing to overwrite an input file; choose another output")
        if target.exists() and not force:
            raise OutputExistsError(f"{out} exists; pass --force to overwrite it")


def write_csv(path: Path, header: Sequence[str], rows: Iterable[Sequence[object]]) -> Path:
    """Write a CSV table atomically (floats with full precision)."""
    buf = io.StringIO()
    writer = csv.writer(buf, lineterminator="\n")
    writer.writerow(header)
    writer.writerows([repr(float(v)) if isinstance(v, float) else v for v in row] for row in rows)
    with atomic_output(Path(path), overwrite=True) as tmp:
        tmp.write_text(buf.getvalue())
    return Path(path)


def write_json(path: Path, data: object) -> Path:
    with atomic_output(Path(path), overwrite=True) as tmp:
        tmp.write_text(json.dumps(data, indent=2, default=str) + "\n")
    return Path(path)


def add_operator_options(p: argparse.ArgumentParser) -> None:
    p.add_argument("--operator", default="cotan", choices=METHODS, help="discretization (default: cotan)")
    p.add_argument("--mass", default="mixed", choices=MASS_KINDS, help="mass matrix for cotan (default: %(default)s)")
    p.add_argument("--boundary", default="neumann", choices=("neumann", "dirichlet"), help="boundary condition")
    p.add_argument("--option", action="append", default=[], metavar="NAME=VALUE",
                   help="another option of the operator, e.g. --option h=0.002 (repeatable; "
                        "'spmorph operators' lists each method's options)")


def floats(text: str) -> tuple[float, ...]:
    """``"0.1,0.2 0.5"`` -> ``(0.1, 0.2, 0.5)``: list options of the study commands (commas or spaces)."""
    return tuple(float(t) for t in text.replace(",", " ").split())


def ints(text: str) -> tuple[int, ...]:
    """``"1000,2000"`` -> ``(1000, 2000)``."""
    return tuple(int(t) for t in text.replace(",", " ").split())


def _value(text: str) -> object:
    for parse in (int, float):
        try:
            return parse(text)
        except ValueError:
            pass
    return text


def operator_kwargs(args: argparse.Namespace) -> dict[str, object]:
    """The keyword options for ``laplacian(mesh, args.operator, **options)`` from the command line."""
    takes = option_names(args.operator)
    kwargs: dict[str, object] = {}
    if "boundary" in takes:
        kwargs["boundary"] = args.boundary
    elif args.boundary != "neumann":
        raise OptionError(f"--boundary: operator {args.operator!r} has no boundary option")
    if "mass" in takes:
        kwargs["mass"] = args.mass
    for item in getattr(args, "option", []):
        name, sep, value = item.partition("=")
        if not sep or not name:
            raise OptionError(f"--option wants NAME=VALUE; got {item!r}")
        kwargs[name.strip()] = _value(value.strip())
    return kwargs


class Progress:
    """One line per step on stderr, with elapsed seconds."""

    def __init__(self, total: int, *, quiet: bool = False) -> None:
        self.total, self.step, self.quiet = total, 0, quiet
        self.start = time.perf_counter()

    def __call__(self, message: str) -> None:
        self.step += 1
        if not self.quiet:
            elapsed = time.perf_counter() - self.start
            print(f"[{self.step}/{self.total} {elapsed:6.1f}s] {message}", file=sys.stderr, flush=True)


class ProgressBar:
    """``progress(done, total, message)`` callbacks as lines on stderr, with the time left.

    Lines come at most every ``interval`` seconds (and always for the first
    and the last step), so a study with thousands of steps stays readable.
    """

    def __init__(self, label: str, *, interval: float = 0.5, quiet: bool = False) -> None:
        self.label, self.interval, self.quiet = label, interval, quiet
        self.start = time.perf_counter()
        self.last = -float("inf")

    def __call__(self, done: int, total: int, message: str) -> None:
        now = time.perf_counter()
        if self.quiet or (now - self.last < self.interval and done not in (1, total)):
            return
        self.last = now
        elapsed = now - self.start
        rate = f", {done / elapsed:.2f}/s" if done and elapsed > 0 else ""
        left = f", ~{elapsed * (total - done) / done:.0f}s left" if 0 < done < total else ""
        print(f"{self.label} [{done}/{total} {elapsed:6.1f}s{rate}{left}] {message}", file=sys.stderr, flush=True)
