"""What the commands share: the output policy, input reading, operator options, tables, provenance, progress.

The output policy, the same for every command:

* an input is never an output;
* missing parent folders are created, at the moment the output is written;
* an existing output file, or a non-empty output folder, is refused before
  any work unless ``--force`` is given, and the message names what is in
  the way;
* a file is replaced atomically, keeping its permission bits; a folder is
  written beside and swapped in as a whole, never merged with an earlier
  run's files.
"""

from __future__ import annotations

import argparse
import contextlib
import csv
import io
import json
import os
import re
import shlex
import sys
import time
from collections.abc import Callable, Iterable, Mapping, Sequence
from datetime import UTC, datetime
from pathlib import Path

from .. import __version__
from .._files import atomic_output
from .._optional import check_available
from ..errors import OptionError, OutputExistsError, check_positive

__all__ = [
    "HelpFormatter",
    "help_formatter",
    "comma_list",
    "positive_int",
    "positive_float",
    "check_file_output",
    "check_folder_output",
    "make_parents",
    "write_csv",
    "write_json",
    "csv_cell",
    "provenance",
    "write_table",
    "write_texts",
    "sidecar",
    "add_input_format",
    "add_operator_options",
    "add_time_limit",
    "add_deprecated_alias",
    "operator_kwargs",
    "check_operator_extras",
    "read_mesh",
    "read_input",
    "size_of",
    "FORMAT_ATTRIBUTES",
    "add_output_format",
    "output_format",
    "holding",
    "attributes_of",
    "without_unheld",
    "write_mesh",
    "check_pairs",
    "zero_modes",
    "describe_spectrum",
    "solver_summary",
    "cli_advice",
    "Progress",
    "ProgressBar",
]


class HelpFormatter(argparse.RawDescriptionHelpFormatter):
    """Descriptions and epilogs as written, and every option's default in its help line.

    An option whose help already says what its default is keeps its text;
    any other option that takes a value gets ``(default: VALUE)`` appended.
    """

    def _get_help_string(self, action: argparse.Action) -> str | None:
        text = action.help or ""
        if (
            "default" in text
            or not action.option_strings
            or action.nargs == 0
            or action.help == argparse.SUPPRESS
        ):
            return text
        if action.default is None or action.default is argparse.SUPPRESS:
            return text
        return f"{text} (default: %(default)s)"


help_formatter = HelpFormatter


# --------------------------------------------------------------------------- argument types
def comma_list(item: Callable[[str], object] = str, *, choices: Sequence[str] | None = None,
               what: str = "values") -> Callable[[str], tuple[object, ...]]:
    """An argparse type for ``a,b,c`` (spaces around the commas allowed): a tuple of ``item(text)``.

    Every list option of the command line takes one argument of this form,
    so a list never swallows the positional arguments after it.
    """

    def parse(text: str) -> tuple[object, ...]:
        parts = [t for t in re.split(r"[,\s]+", text.strip()) if t]
        if not parts:
            raise argparse.ArgumentTypeError(f"expected comma-separated {what}; got {text!r}")
        out = []
        for part in parts:
            if choices is not None and part not in choices:
                raise argparse.ArgumentTypeError(
                    f"unknown {what[:-1] if what.endswith('s') else what} {part!r}; "
                    f"choose from {','.join(choices)}"
                )
            try:
                out.append(item(part))
            except (ValueError, TypeError):
                raise argparse.ArgumentTypeError(
                    f"expected comma-separated {what}; {part!r} is not one"
                ) from None
        return tuple(out)

    parse.__name__ = what  # argparse names the type in its own messages
    return parse


def positive_int(text: str) -> int:
    """An argparse type: an integer >= 1."""
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a whole number >= 1; got {text!r}") from None
    if value < 1:
        raise argparse.ArgumentTypeError(f"expected a whole number >= 1; got {text!r}")
    return value


def positive_float(text: str) -> float:
    """An argparse type: a finite number > 0."""
    try:
        return check_positive("value", float(text))
    except (ValueError, OptionError):
        raise argparse.ArgumentTypeError(f"expected a finite number > 0; got {text!r}") from None


# --------------------------------------------------------------------------- the output policy
def _same(a: Path, b: Path) -> bool:
    try:
        return os.path.samefile(a, b)
    except OSError:
        return a.resolve() == b.resolve()


def _writable(folder: Path, path: Path, doing: str) -> None:
    """Refuse, naming the reason, a folder that ``path`` cannot be written into."""
    if os.access(folder, os.W_OK | os.X_OK):
        return
    try:
        read_only = bool(os.statvfs(folder).f_flag & os.ST_RDONLY)
    except OSError:
        read_only = False
    why = "is on a read-only file system" if read_only else "is not writable"
    raise PermissionError(f"{path}: cannot {doing}, {folder} {why}")


def _check_creatable(path: Path) -> None:
    """The nearest existing folder above ``path`` must be a folder we can write into."""
    ancestor = path.parent
    while not ancestor.exists():
        if ancestor.is_symlink():  # a dangling link: mkdir would fail
            raise OutputExistsError(f"{path}: cannot create it, {ancestor} is a broken symbolic link")
        ancestor = ancestor.parent
    if not ancestor.is_dir():
        raise OutputExistsError(f"{path}: cannot create it, {ancestor} is a file, not a folder")
    _writable(ancestor, path, "write there")


def _listing(folder: Path, first: int = 3) -> str:
    names = sorted(p.name + ("/" if p.is_dir() else "") for p in folder.iterdir())
    shown = ", ".join(names[:first])
    return shown + (f" and {len(names) - first} more" if len(names) > first else "")


def check_file_output(path: Path, *, inputs: Iterable[Path] = (), force: bool = False) -> Path:
    """Refuse, before any work, to write over an input (ever) or an existing file (without ``force``)."""
    path = Path(path)
    for source in inputs:
        if Path(source).exists() and path.exists() and _same(path, Path(source)):
            raise OutputExistsError(f"{path}: is an input of this command; choose another output")
    if path.is_dir():
        raise OutputExistsError(f"{path}: is a folder; name the file to write")
    if (path.exists() or path.is_symlink()) and not force:
        raise OutputExistsError(f"{path} exists; pass --force to replace it")
    _check_creatable(path)
    return path


def check_folder_output(path: Path, *, inputs: Iterable[Path] = (), force: bool = False) -> Path:
    """Refuse, before any work, an output folder that is a file or holds an input, or a non-empty one.

    A non-empty folder is replaced as a whole with ``force``.
    """
    path = Path(path)
    if path.is_symlink():
        raise OutputExistsError(f"{path}: is a symbolic link; name the folder it points to, or another --out")
    if path.exists() and not path.is_dir():
        raise OutputExistsError(f"{path}: is a file, not a folder; choose another --out")
    if path.is_dir() and any(path.iterdir()):
        if not force:
            raise OutputExistsError(
                f"{path} is not empty (it holds {_listing(path)}); pass --force to replace "
                "the folder as a whole, or choose another --out"
            )
        here = Path.cwd().resolve()
        if here == path.resolve() or path.resolve() in here.parents:
            raise OutputExistsError(f"{path}: --force would replace the folder you are working in; "
                                    "choose another --out")
        for source in inputs:
            if Path(source).exists() and path.resolve() in Path(source).resolve().parents:
                raise OutputExistsError(f"{path}: --force would delete the input {source} inside it; "
                                        "choose another --out")
        _writable(path.parent, path, "replace it")
    _check_creatable(path)
    return path


def make_parents(path: Path) -> Path:
    """Create the folders above ``path`` (at the moment an output is written, not before the work)."""
    Path(path).parent.mkdir(parents=True, exist_ok=True)
    return Path(path)


# --------------------------------------------------------------------------- tables and provenance
_FORMULA_STARTS = ("=", "+", "-", "@", "\t", "\r")


def csv_cell(value: object) -> object:
    """A table value as written: floats in full precision, formula-like text made inert.

    Text that a spreadsheet would run as a formula (starting with ``= + - @``,
    a tab or a carriage return) is prefixed with ``'``.
    """
    if isinstance(value, float):
        return repr(value)
    if isinstance(value, str) and value.startswith(_FORMULA_STARTS):
        return "'" + value
    return value


def _csv_text(header: Sequence[str], rows: Iterable[Sequence[object]]) -> str:
    buf = io.StringIO()
    writer = csv.writer(buf, lineterminator="\n")
    writer.writerow([csv_cell(h) for h in header])
    writer.writerows([csv_cell(v) for v in row] for row in rows)
    return buf.getvalue()


def write_texts(texts: Mapping[Path, str], *, overwrite: bool = True) -> list[Path]:
    """Write several text files as one: each to a temporary file first, then all moved into place.

    Parents are created; a failure or an interrupt leaves none of them
    half-written or alone.
    """
    with contextlib.ExitStack() as stack:
        for path, text in texts.items():
            tmp = stack.enter_context(atomic_output(make_parents(Path(path)), overwrite=overwrite))
            tmp.write_text(text, encoding="utf-8")
    return [Path(p) for p in texts]


def write_csv(
    path: Path, header: Sequence[str], rows: Iterable[Sequence[object]], *, overwrite: bool = True
) -> Path:
    """Write a CSV table atomically (parents created; floats in full precision; formula-like text escaped)."""
    write_texts({Path(path): _csv_text(header, rows)}, overwrite=overwrite)
    return Path(path)


def _plain(value: object) -> object:
    """JSON-ready: mappings and sequences as objects and lists, numpy scalars as numbers, paths as text."""
    if isinstance(value, Mapping):
        return {str(k): _plain(v) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [_plain(v) for v in value]
    if hasattr(value, "tolist") and not isinstance(value, str):
        return _plain(value.tolist())  # type: ignore[union-attr]
    if isinstance(value, float) and value != value:
        return None
    if value is None or isinstance(value, bool | int | float | str):
        return value
    return str(value)


def _json_text(data: object) -> str:
    return json.dumps(_plain(data), indent=2, allow_nan=False) + "\n"


def write_json(path: Path, data: object, *, overwrite: bool = True) -> Path:
    """Write plain JSON atomically (parents created)."""
    write_texts({Path(path): _json_text(data)}, overwrite=overwrite)
    return Path(path)


def provenance(args: argparse.Namespace, **fields: object) -> dict[str, object]:
    """What produced a table: the spmorph version, the command line, the time, and ``fields``.

    ``fields`` says what the command computed with (operator, options, k,
    correspondence, inputs).
    """
    argv = getattr(args, "argv", None)
    command = "spmorph " + shlex.join(argv) if argv is not None else "spmorph"
    return {"spmorph_version": __version__, "command": command,
            "created": datetime.now(UTC).isoformat(timespec="seconds"), **fields}


def sidecar(table: Path) -> Path:
    """``TABLE.json``: where the provenance of a single table file goes."""
    return table.with_name(table.name + ".json")


def write_table(
    path: Path,
    header: Sequence[str],
    rows: Iterable[Sequence[object]],
    args: argparse.Namespace,
    *,
    overwrite: bool = True,
    **fields: object,
) -> Path:
    """A table file and its provenance sidecar ``TABLE.json``, written together (:func:`write_texts`)."""
    path = Path(path)
    write_texts(
        {
            path: _csv_text(header, rows),
            sidecar(path): _json_text({"table": path.name, **provenance(args, **fields)}),
        },
        overwrite=overwrite,
    )
    return path


# --------------------------------------------------------------------------- inputs
def add_input_format(p: argparse.ArgumentParser, *, points: bool = False) -> None:
    """``--format`` for the inputs (and ``--points`` where point clouds are read)."""
    from ..io import FORMATS, POINT_FORMATS

    formats = tuple(dict.fromkeys((*FORMATS, *POINT_FORMATS))) if points else FORMATS
    p.add_argument("--format", choices=formats, default=None,
                   help="format of the input file(s) (default: from each file's suffix)")
    if points:
        p.add_argument("--points", action="store_true",
                       help="read the inputs as point clouds (faces ignored), for the point-cloud operators; "
                            ".xyz and .npy files always are")


def read_mesh(path: str | Path, args: argparse.Namespace, **options: object):  # noqa: ANN201
    """A triangle mesh from ``path`` in ``--format`` (or its suffix)."""
    from .. import io

    return io.read(path, format=getattr(args, "format", None), **options)  # type: ignore[arg-type]


def _is_point_set(path: Path, fmt: str | None) -> bool:
    from ..io import POINT_SET_FORMATS

    return (fmt or path.suffix.lower().lstrip(".")) in POINT_SET_FORMATS


def read_input(path: str | Path, args: argparse.Namespace):  # noqa: ANN201
    """A mesh, or a point cloud (``--points``, ``.xyz``, ``.npy``) for an operator that takes one."""
    from .. import io

    path = Path(path)
    fmt = getattr(args, "format", None)
    if getattr(args, "points", False) or _is_point_set(path, fmt):
        if args.operator not in point_cloud_methods():
            raise OptionError(
                f"{path}: a point cloud needs a point-cloud operator "
                f"(--operator {' | '.join(point_cloud_methods())}); {args.operator!r} needs a mesh"
            )
        return io.read_point_cloud(path, format=fmt)  # type: ignore[arg-type]
    return io.read(path, format=fmt)  # type: ignore[arg-type]


def size_of(geometry) -> str:  # noqa: ANN001
    """``"642 vertices"`` or ``"20000 points"``."""
    if hasattr(geometry, "n_vertices"):
        return f"{geometry.n_vertices} vertices"
    return f"{geometry.n_points} points"


# --------------------------------------------------------------------------- outputs of meshes
#: What each mesh format holds besides positions and faces (the table of :func:`spmorph.io.write`).
FORMAT_ATTRIBUTES: dict[str, tuple[str, ...]] = {
    "ply": ("colours", "UVs"), "obj": ("colours", "UVs"), "off": ("colours", "UVs"),
    "stl": (), "vtk": ("colours", "UVs"), "vtp": ("colours", "UVs"), "vtu": ("colours", "UVs"),
}


def add_output_format(p: argparse.ArgumentParser) -> None:
    from ..io import FORMATS

    p.add_argument("--output-format", choices=FORMATS, default=None,
                   help="format of the output file (default: from its suffix)")


def output_format(path: str | Path, args: argparse.Namespace) -> str:
    """The output's format: ``--output-format``, else its suffix (an unknown one is refused at once)."""
    from ..io import FORMATS

    chosen = getattr(args, "output_format", None)
    if chosen is not None:
        return str(chosen)
    suffix = Path(path).suffix.lower().lstrip(".")
    if suffix not in FORMATS:
        raise OptionError(
            f"{path}: cannot tell the output format from its suffix; name the file .{', .'.join(FORMATS)} "
            "or pass --output-format"
        )
    return suffix


def holding(fmt: str, needs: Sequence[str], path: str | Path, *, what: str) -> None:
    """Refuse, before any work, an output format that cannot hold the ``needs`` (colours, UVs)."""
    missing = [n for n in needs if n not in FORMAT_ATTRIBUTES[fmt]]
    if missing:
        keep = ", ".join("." + f for f, held in FORMAT_ATTRIBUTES.items() if set(needs) <= set(held))
        raise OptionError(f"{path}: {fmt.upper()} cannot hold {' or '.join(missing)}, and {what}; "
                          f"choose {keep}")


def attributes_of(mesh) -> tuple[str, ...]:  # noqa: ANN001
    """The attributes a mesh carries besides positions and faces (the names of :data:`FORMAT_ATTRIBUTES`)."""
    return tuple(name for name, value in (("colours", mesh.colors), ("UVs", mesh.uvs)) if value is not None)


def without_unheld(mesh, fmt: str, path: str | Path, *, drop: bool, colors: bool = False):  # noqa: ANN001, ANN201
    """``(mesh, dropped)``: the mesh as ``fmt`` can hold it.

    Attributes it cannot hold are an error naming them, unless ``drop``
    (``--drop-attributes``) says to leave them out.  OFF holds colours only
    as COFF, which is written when ``colors`` (``--colors``) asks for it.
    """
    from ..geometry import TriMesh

    held = FORMAT_ATTRIBUTES[fmt]
    if fmt == "off" and not colors:
        held = tuple(a for a in held if a != "colours")
    dropped = [a for a in attributes_of(mesh) if a not in held]
    if not dropped:
        return mesh, ()
    if not drop:
        colours_in_off = fmt == "off" and "colours" in dropped and "colours" in FORMAT_ATTRIBUTES[fmt]
        how = (
            "pass --colors to write them as COFF (which lapy and VTK do not read), "
            if colours_in_off
            else "pass "
        )
        raise OptionError(f"{path}: {fmt.upper()} cannot hold the input's {' and '.join(dropped)}; {how}"
                          "--drop-attributes to write it without them, or choose another format")
    return TriMesh(mesh.vertices, mesh.faces, colors=None if "colours" in dropped else mesh.colors,
                   uvs=None if "UVs" in dropped else mesh.uvs), tuple(dropped)


def write_mesh(out: Path, mesh, fmt: str, args: argparse.Namespace, *, drop: bool = False,  # noqa: ANN001
               colors: bool | None = None) -> tuple[str, ...]:
    """Write a command's mesh output in ``fmt`` (parents created, ``--ascii``, ``--colors``, ``--force``).

    Returns the attributes left out (only with ``drop``: otherwise one the format cannot hold is an error).
    ``colors=True`` writes colours even where the format needs asking (OFF as COFF).
    """
    from .. import io

    colors = bool(getattr(args, "colors", False)) if colors is None else colors
    mesh, dropped = without_unheld(mesh, fmt, out, drop=drop, colors=colors)
    io.write(make_parents(Path(out)), mesh, format=fmt, binary=False if args.ascii else None,  # type: ignore[arg-type]
             colors=True if colors else None, overwrite=args.force)
    return dropped


# --------------------------------------------------------------------------- operators
def point_cloud_methods() -> tuple[str, ...]:
    """The solvable methods that take a :class:`~spmorph.geometry.PointCloud`."""
    from ..geometry import PointCloud
    from ..operators import SOLVABLE_METHODS, operator_info

    return tuple(m for m in SOLVABLE_METHODS if PointCloud in operator_info(m).geometry)


def add_operator_options(p: argparse.ArgumentParser, *, default: str = "cotan", points: bool = False,
                         mass: str = "mixed") -> None:
    """Add the operator options to a command.

    ``--operator`` (the solvable methods only), ``--mass`` (default ``mass``),
    ``--boundary``, ``--option`` and ``--format``.
    """
    from ..operators import MASS_KINDS, SOLVABLE_METHODS

    p.add_argument("--operator", default=default, choices=SOLVABLE_METHODS,
                   help="Laplace-Beltrami discretization ('spmorph operators' lists them)")
    p.add_argument("--mass", default=None, choices=MASS_KINDS,
                   help=f"mass matrix, for the operators that have one (cotan, idt-cotan; default {mass})")
    p.set_defaults(default_mass=mass)
    p.add_argument("--boundary", default=None, choices=("neumann", "dirichlet"),
                   help="boundary condition, for the operators that have one (default neumann)")
    p.add_argument("--option", action="append", default=[], metavar="NAME=VALUE",
                   help="another option of the operator, e.g. --option h=0.002 (repeatable; "
                        "'spmorph operators' lists each method's options; default: none)")
    add_input_format(p, points=points)


#: Operator flags with their defaults, passed to every operator that has the option.
_FLAG_OPTIONS = (("boundary", "neumann"), ("mass", "mixed"))


def operator_kwargs(args: argparse.Namespace) -> dict[str, object]:
    """The keyword options for ``laplacian(geometry, args.operator, **options)`` from the command line.

    The one place where option text becomes keyword arguments.  ``--mass``
    and ``--boundary`` go to the operators that have them (their defaults
    too, so that every command computes the same thing for the same
    words); given for an operator without that option they are an error,
    and so is an ``--option`` the operator does not take.
    """
    from ..operators import option_names, parse_option

    method = args.operator
    takes = option_names(method)
    listed = ", ".join(takes) or "none"
    kwargs: dict[str, object] = {}
    for name, default in _FLAG_OPTIONS:
        default = getattr(args, f"default_{name}", default)
        given = getattr(args, name, None)
        if given is not None and name not in takes:
            raise OptionError(f"--{name}: operator {method!r} has no {name} option (its options: {listed})")
        if name in takes:
            kwargs[name] = default if given is None else given
    explicit: set[str] = set()
    for item in getattr(args, "option", []):
        name, sep, value = item.partition("=")
        name = name.strip()
        if not sep or not name:
            raise OptionError(f"--option wants NAME=VALUE; got {item!r}")
        if name not in takes:
            raise OptionError(f"--option {name}: operator {method!r} does not take option {name!r} "
                              f"(its options: {listed}; 'spmorph operators' lists them)")
        if name in explicit or (name in dict(_FLAG_OPTIONS) and getattr(args, name, None) is not None):
            raise OptionError(f"--option {name}: given twice")
        explicit.add(name)
        kwargs[name] = parse_option(method, name, value)
    return kwargs


def check_operator_extras(method: str, options: Mapping[str, object]) -> None:
    """Refuse at once, with the install line, an operator whose optional dependency is missing."""
    if method == "tufted" or options.get("measure") == "tufted":
        check_available("robust_laplacian", "pointcloud", purpose="the tufted Laplacian and measure")
    if options.get("distance") == "geodesic":
        check_available("potpourri3d", "geodesic", purpose="geodesic distances in the heat Laplacian")


def add_time_limit(p: argparse.ArgumentParser) -> None:
    p.add_argument("--time-limit", type=positive_float, default=None, metavar="SECONDS",
                   help="stop an eigensolve that takes longer than this, with an error (default: no limit)")


class _DeprecatedAlias(argparse._StoreAction):
    """An old spelling of an option: it still sets the option, and says on stderr what replaces it."""

    def __call__(self, parser: argparse.ArgumentParser, namespace: argparse.Namespace, values: object,
                 option_string: str | None = None) -> None:
        print(f"{parser.prog}: {option_string} is deprecated and will be removed; use {self.metavar} instead",
              file=sys.stderr)
        setattr(namespace, self.dest, values)


def add_deprecated_alias(p: argparse.ArgumentParser, old: str, new: str) -> None:
    """Keep ``old`` (an earlier, documented spelling of the option ``new``) working, with a warning.

    Parameters
    ----------
    p : argparse.ArgumentParser
        The parser that already has the option ``new``.
    old, new : str
        The two spellings, e.g. ``"--normalize"`` and ``"--normalization"``.
    """
    action = next(a for a in p._actions if new in a.option_strings)
    # the alias is left out of --help; metavar carries the new spelling to the warning
    # argparse's default type (None) keeps the text, as str does
    p.add_argument(old, dest=action.dest, choices=action.choices, type=action.type or str,
                   default=argparse.SUPPRESS, action=_DeprecatedAlias, metavar=new, help=argparse.SUPPRESS)


def check_pairs(k: int, pairs: int, op, source: object, *, given: str | None = None,  # noqa: ANN001
                bound: str = "-k") -> None:
    """Refuse ``pairs`` eigenpairs that ``op`` cannot give, in the terms the user typed.

    ``k`` is the number on the command line; the command asks for ``pairs``
    (``k`` plus the zero modes it drops, or the constant a viewer skips).
    """
    unknowns = op.n - (0 if op.dirichlet is None else op.dirichlet.size)
    if pairs >= unknowns:
        most = unknowns - 1 - (pairs - k)
        room = f"can be at most {most}" if most >= 1 else "cannot be satisfied: it is too small"
        where = " off the boundary" if op.dirichlet is not None else ""
        raise OptionError(
            f"{given or f'-k {k}'}: {source} has {unknowns} unknowns (vertices{where}), so {bound} {room}"
        )


def zero_modes(op) -> int:  # noqa: ANN001
    """How many zero eigenvalues ``op`` has.

    One per connected part of its stiffness graph that no Dirichlet vertex
    holds (the constants on that part).
    """
    from scipy.sparse.csgraph import connected_components

    _, part = connected_components(op.stiffness, directed=False)
    held = set() if op.dirichlet is None else set(part[op.dirichlet].tolist())
    return len(set(part.tolist()) - held)


def solver_summary(spec) -> str:  # noqa: ANN001
    """``"block, cholmod (cholespy), 0.12 s, backward error 3.1e-13"``: how a spectrum was computed."""
    return spec.solver.summary() if spec.solver is not None else "solver not recorded"


def describe_spectrum(spec) -> str:  # noqa: ANN001
    """``"cotan (mass=fem, boundary=neumann, degenerate=raise)"``: the operator and every option it used."""
    options = ", ".join(f"{k}={v}" for k, v in dict(spec.parameters).items() if not hasattr(v, "shape"))
    return f"{spec.operator} ({options})" if options else str(spec.operator)


# --------------------------------------------------------------------------- messages
#: Python advice in library messages, and what to say on the command line instead.
_ADVICE: tuple[tuple[str, str], ...] = (
    (r"spmorph\.geometry\.clean\(mesh(?:, [^)]*)?\)", "'spmorph clean IN -o OUT'"),
    (r"pass degenerate='mollify' \(or 'clamp'\)", "pass --option degenerate=mollify (or clamp)"),
    (r"degenerate='(\w+)'", r"--option degenerate=\1"),
    (r"use mass='(\w+)'", r"use --mass \1"),
    (r"pass format= one of", "pass --format, one of"),
    (r"pass texture=PATH", "pass --texture IMAGE"),
    (r"pass texture= to choose one", "pass --texture IMAGE to choose one"),
    (r"raise mollify_factor", "raise --option mollify_factor (default 1e-05)"),
    (r"pass overwrite=True to replace it", "pass --force to replace it"),
    (r"set SPMORPH_MAX_BYTES to raise it", "set the environment variable SPMORPH_MAX_BYTES to raise it"),
)


def cli_advice(message: str, *, points: bool = False) -> str:
    """A library message with its Python advice said the command line's way."""
    for pattern, replacement in _ADVICE:
        message = re.sub(pattern, replacement, message)
    cloud = r"\(a point cloud\? use spmorph\.io\.read_point_cloud\)"
    if points:
        message = re.sub(cloud, "(a point cloud? pass --points with a point-cloud operator: --operator "
                         + " | ".join(point_cloud_methods()) + ")", message)
    else:
        message = re.sub(
            cloud,
            "(a point cloud? 'spmorph spectrum', 'shapedna' and 'batch' read them with --points)",
            message,
        )
    return " ".join(message.split())


# --------------------------------------------------------------------------- progress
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
        print(
            f"{self.label} [{done}/{total} {elapsed:6.1f}s{rate}{left}] {message}",
            file=sys.stderr,
            flush=True,
        )
