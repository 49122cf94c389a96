"""The parser, the signal handling and the one-line error report of ``spmorph`` (see :mod:`spmorph.cli`)."""

from __future__ import annotations

import argparse
import contextlib
import errno
import logging
import os
import signal
import sys
from collections.abc import Iterator, Sequence

from .. import __version__
from ..errors import SpmorphError
from . import (
    batch,
    clean,
    convert,
    demo,
    info,
    operators,
    render,
    shapedna,
    sharpen,
    spectrum,
    study,
    symmetry,
    view,
)
from ._common import HelpFormatter, cli_advice

__all__ = ["main", "build_parser", "Terminated", "COMMANDS"]

COMMANDS = (
    demo,
    info,
    convert,
    clean,
    spectrum,
    shapedna,
    operators,
    render,
    view,
    study,
    batch,
    symmetry,
    sharpen,
)

EPILOG = """examples:
  spmorph demo --out spmorph-demo
  spmorph info scan.ply --json
  spmorph convert mesh.obj mesh.ply --texture-colors
  spmorph clean scan.stl -o scan-clean.ply
  spmorph spectrum scan.ply -k 50 --mass mixed --out scan-spectrum
  spmorph spectrum points.xyz -k 20 --operator burago --out cloud-spectrum
  spmorph operators
  spmorph render scan.ply --field eig:1-14 --nodal --out modes.png
  spmorph view scan.ply -k 20 --out viewer.html
  spmorph sharpen scan.ply -o scan-sharp.ply --method desbrun1 --strength 1
  spmorph batch scans/ --out cohort -k 50 --workers 2
  spmorph symmetry scan1.ply scan2.ply --out asymmetry.csv

exit status: 0 done; 1 failed (one line on stderr; --debug for the traceback); 2 usage error;
130 interrupted; 128+N stopped by signal N (SIGTERM, SIGHUP)
"""

#: The signals that stop a command the way Ctrl-C does: temporary files removed, nothing half-written left.
STOP_SIGNALS = tuple(
    s for s in (getattr(signal, "SIGTERM", None), getattr(signal, "SIGHUP", None)) if s is not None
)


class Terminated(KeyboardInterrupt):
    """SIGTERM or SIGHUP, raised where the program was, so that every cleanup runs (like Ctrl-C)."""

    def __init__(self, signum: int) -> None:
        super().__init__(signum)
        self.signum = signum


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="spmorph",
        description="Spectral mesh processing: Laplace-Beltrami operators, spectra and studies.",
        epilog=EPILOG,
        formatter_class=HelpFormatter,
    )
    parser.add_argument("--version", action="version", version=f"spmorph {__version__}")
    parser.add_argument("--debug", action="store_true", help="show tracebacks and debug logging")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", required=True)
    for command in COMMANDS:
        command.register(sub)
    for command_parser in _all_parsers(parser):
        if command_parser is not parser:
            command_parser.add_argument("--debug", action="store_true", default=argparse.SUPPRESS,
                                        help="show tracebacks and debug logging")
    return parser


def _all_parsers(parser: argparse.ArgumentParser) -> Iterator[argparse.ArgumentParser]:
    yield parser
    for action in parser._actions:
        if isinstance(action, argparse._SubParsersAction):
            for child in dict.fromkeys(action.choices.values()):
                yield from _all_parsers(child)


@contextlib.contextmanager
def _stop_signals_raise() -> Iterator[None]:
    """SIGTERM and SIGHUP raise :class:`Terminated` while in the block; then the old handlers return.

    Only the first signal raises; a second one kills the process at once.
    """
    import threading

    if threading.current_thread() is not threading.main_thread():
        yield
        return

    def stop(signum: int, frame: object) -> None:  # noqa: ARG001
        for s in STOP_SIGNALS:
            signal.signal(s, signal.SIG_DFL)
        raise Terminated(signum)

    previous = {s: signal.signal(s, stop) for s in STOP_SIGNALS}
    try:
        yield
    finally:
        for s, handler in previous.items():
            signal.signal(s, handler)


class _NamedStdout:
    """The command's stdout, whose write errors name it ("standard output: No space left on device")."""

    def __init__(self, stream) -> None:  # noqa: ANN001
        self._stream = stream

    def _call(self, name: str, *args: object) -> object:
        try:
            return getattr(self._stream, name)(*args)
        except BrokenPipeError:
            raise
        except OSError as exc:
            if exc.filename is not None or exc.errno is None:
                raise
            raise OSError(exc.errno, exc.strerror, "standard output") from exc

    def write(self, text: str) -> object:
        return self._call("write", text)

    def flush(self) -> object:
        return self._call("flush")

    def __getattr__(self, name: str) -> object:
        return getattr(self._stream, name)


@contextlib.contextmanager
def _named_stdout() -> Iterator[None]:
    original = sys.stdout
    sys.stdout = _NamedStdout(original)  # type: ignore[assignment]
    try:
        yield
    finally:
        sys.stdout = original


def _silence_stdout() -> None:
    """After stdout failed (a closed pipe, a full disk), send the rest to /dev/null: exit quietly."""
    if sys.stdout is not sys.__stdout__ or sys.stdout is None:
        return  # a replaced stdout (a test's capture): leave the real one alone
    try:
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
        os.close(devnull)
    except (OSError, ValueError, AttributeError):
        pass


def _message(exc: BaseException, points: bool) -> str:
    """One line for any exception that ends a command."""
    if isinstance(exc, SpmorphError):
        return cli_advice(str(exc), points=points)
    if isinstance(exc, OSError):
        if exc.strerror and exc.filename is not None:
            where = f"{exc.filename} -> {exc.filename2}" if exc.filename2 else str(exc.filename)
            text = f"{where}: {exc.strerror}"
        elif exc.strerror:
            text = exc.strerror
        else:
            text = str(exc) or type(exc).__name__
        if exc.errno == errno.ENOSPC:
            text += " (the disk is full; nothing was replaced)"
        return " ".join(text.split())
    if isinstance(exc, MemoryError):
        return (
            "out of memory"
            + (f" ({exc})" if str(exc) else "")
            + "; try a smaller input or -k, or set SPMORPH_MAX_BYTES to have large structures refused early"
        )
    if isinstance(exc, UnicodeDecodeError):
        return f"a file is not UTF-8 text ({exc})"
    text = f"{type(exc).__name__}: {exc}" if str(exc) else type(exc).__name__
    return " ".join(text.split()) + " (an unexpected error; rerun with --debug for the traceback)"


def main(argv: Sequence[str] | None = None) -> int:
    """Run the command line; return the exit status."""
    argv = list(sys.argv[1:] if argv is None else argv)
    parser = build_parser()
    args = parser.parse_args(argv)
    args.argv = argv
    logging.basicConfig(
        level=logging.DEBUG if args.debug else logging.WARNING,
        format="%(levelname)s %(name)s: %(message)s",
    )
    name = " ".join(filter(None, (args.command, getattr(args, "study", None))))
    with _stop_signals_raise():
        try:
            with _named_stdout():
                code = int(args.run(args) or 0)
                sys.stdout.flush()
            return code
        except BrokenPipeError:
            _silence_stdout()
            return 1
        except Terminated as stop:
            return 128 + stop.signum
        except KeyboardInterrupt:
            return 130
        except Exception as exc:
            if args.debug:
                raise
            if isinstance(exc, OSError) and exc.filename in (None, "standard output"):
                _silence_stdout()  # stdout itself may have failed: say why on stderr, once
            print(f"spmorph {name}: error: {_message(exc, getattr(args, 'points', None) is not None)}",
                  file=sys.stderr)
            return 1
