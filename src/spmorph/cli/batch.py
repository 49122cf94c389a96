"""``spmorph batch INPUTS... --out DIR``: spectra and descriptors for a cohort of meshes, on Dask.

Each mesh is read and processed on a Dask worker; its spectrum
(``meshes/<name>-<hash>/spectrum.npz``), descriptors (``descriptors.npz``)
and record (``result.json``) are written into a new folder that replaces
the mesh's folder as a whole as soon as it is done.  Rerunning the same
command on the same --out reuses every mesh whose file and parameters are
unchanged (by content hash) and whose stored results check out, and
finishes the rest, so a killed run loses at most the meshes in flight.  A
mesh that fails (a bad file, a solver failure, a worker that dies on it
twice) becomes a row with its error message; the exit status is 1 when any
failed.  One run at a time uses a folder: a second is refused while the
first runs.  --force starts the folder afresh.

The cohort: ``cohort.parquet`` (``--csv`` adds ``cohort.csv``) with one row
per mesh, ``shapedna_distances.csv`` and a classical-MDS embedding of the
Shape-DNA distances (``embedding.csv``, ``embedding.png``) coloured by
``--label-column`` of a ``--labels`` CSV (matched on its ``name`` column,
the mesh file name without suffix); ``batch.json`` records the
configuration, the counts and the provenance of every table.

On a cluster: start ``dask scheduler`` and ``dask worker`` processes on a
trusted network, or with TLS (``--tls-ca-file``, ``--tls-cert``,
``--tls-key``; see docs/batch.md), then pass ``--scheduler ADDRESS``.  The
workers read the mesh files and write the results themselves, so INPUTS
and --out must be paths they all see (a shared file system).
"""

from __future__ import annotations

import csv
import json
import shutil
import sys
from pathlib import Path

from .._optional import available, check_available
from ..batch import (
    DESCRIPTORS,
    LOCK_NAME,
    BatchConfig,
    batch_lock,
    classical_mds,
    embedding_figure,
    find_inputs,
    run_batch,
)
from ..errors import DataNotFoundError, OptionError
from ._common import (
    ProgressBar,
    add_operator_options,
    add_time_limit,
    check_folder_output,
    check_operator_extras,
    comma_list,
    help_formatter,
    operator_kwargs,
    positive_int,
    provenance,
    write_csv,
    write_json,
)

HELP = (
    "spectra and descriptors for a cohort of meshes on Dask (resumable; a table, distances and an embedding)"
)
EXAMPLE = """examples:
  spmorph batch scans/ --out cohort -k 50 --descriptors shapedna,hks --workers 2
  spmorph batch 'scans/**/*.ply' --out cohort --labels groups.csv --label-column diagnosis --csv
  spmorph batch clouds/ --points --operator burago --out cloud-cohort -k 30
  spmorph batch scans/ --out cohort --scheduler tls://10.0.0.5:8786 \\
      --tls-ca-file ca.pem --tls-cert client.pem --tls-key client-key.pem
"""


def _k(text: str) -> int:
    value = positive_int(text)
    if value < 2:
        import argparse

        raise argparse.ArgumentTypeError(f"expected a whole number >= 2; got {text!r}")
    return value


def register(sub) -> None:  # noqa: ANN001
    """Add the ``spmorph batch`` parser (its options and help) to the subparsers ``sub``."""
    p = sub.add_parser("batch", help=HELP, description=HELP + ".\n\n" + (__doc__ or "").split("\n\n", 1)[1],
                       epilog=EXAMPLE, formatter_class=help_formatter)
    p.add_argument("inputs", nargs="+", help="mesh files, folders (searched recursively) or globs")
    p.add_argument("--out", type=Path, required=True, help="batch folder (created; reused by reruns)")
    p.add_argument("-k", type=_k, default=50, help="eigenpairs per mesh (default 50)")
    add_operator_options(p, points=True)
    add_time_limit(p)
    p.add_argument(
        "--descriptors",
        type=comma_list(choices=DESCRIPTORS, what="descriptors"),
        default="shapedna",
        metavar="D,D,...",
        help=f"comma-separated, of {', '.join(DESCRIPTORS)} (default shapedna)",
    )
    where = p.add_mutually_exclusive_group()
    where.add_argument("--workers", type=positive_int,
                       help="local Dask worker processes (default: one per CPU)")
    where.add_argument("--scheduler", metavar="ADDRESS",
                       help="a running Dask scheduler, e.g. tls://host:8786 (default: a local cluster)")
    p.add_argument("--tls-ca-file", type=Path, metavar="PEM",
                   help="TLS: the certificate authority of the scheduler (default: Dask's configuration)")
    p.add_argument(
        "--tls-cert", type=Path, metavar="PEM", help="TLS: this client's certificate (default: none)"
    )
    p.add_argument(
        "--tls-key", type=Path, metavar="PEM", help="TLS: this client's private key (default: none)"
    )
    p.add_argument("--dashboard", action="store_true",
                   help="serve the local cluster's Dask dashboard on 127.0.0.1 (a free port; needs bokeh)")
    p.add_argument("--csv", action="store_true", help="also write the cohort table as cohort.csv")
    p.add_argument("--labels", type=Path,
                   help="CSV with a 'name' column (mesh file stem) and label columns (default: none)")
    p.add_argument("--label-column", help="the --labels column that colours the embedding (default: none)")
    p.add_argument("--force", action="store_true",
                   help="start afresh: delete what --out holds (an earlier batch's results too) first")
    p.set_defaults(run=run)


def _labels(path: Path | None, column: str | None) -> dict[str, str] | None:
    """The ``--labels`` table, name -> label (read before any work, so that a bad file fails at once)."""
    if path is None:
        return None
    try:
        with open(path, newline="", encoding="utf-8") as f:
            reader = csv.DictReader(f)
            fields = reader.fieldnames or []
            if "name" not in fields or column not in fields:
                raise OptionError(f"{path}: needs columns 'name' and {column!r}; it has {fields}")
            return {row["name"]: row[column] for row in reader}
    except FileNotFoundError:
        raise DataNotFoundError(f"{path}: no such labels file") from None
    except UnicodeDecodeError as exc:
        raise OptionError(f"{path}: the labels file is not UTF-8 text (byte {exc.start})") from None
    except csv.Error as exc:
        raise OptionError(f"{path}: not a CSV file ({exc})") from None


def _write_table(
    path: Path, rows: list[dict[str, object]], also_csv: bool, meta: dict[str, object]
) -> list[Path]:
    from .._files import atomic_output
    from .._optional import require

    columns: dict[str, list[object]] = {}
    for row in rows:
        for key in row:
            columns.setdefault(key, [])
    for row in rows:
        for key, values in columns.items():
            values.append(row.get(key))
    pa = require("pyarrow", "batch", purpose="writing the cohort table as Parquet")
    import pyarrow.parquet as pq

    table = pa.table(columns)
    table = table.replace_schema_metadata({"spmorph": json.dumps(meta, default=str)})
    with atomic_output(path, overwrite=True) as tmp:
        pq.write_table(table, tmp)
    written = [path]
    if also_csv:
        written.append(
            write_csv(path.with_suffix(".csv"), list(columns), [[r.get(c) for c in columns] for r in rows])
        )
    return written


def _is_batch_folder(out: Path) -> bool:
    return any((out / name).exists() for name in (LOCK_NAME, "batch.json", "meshes"))


def _prepare(out: Path, inputs: list[Path], force: bool) -> None:
    """The output policy of a batch folder: a new or empty folder, or an earlier batch's (reused).

    Anything else only with --force, which empties the folder first (under
    the batch lock).
    """
    if out.is_dir() and any(out.iterdir()) and not force and _is_batch_folder(out):
        return  # a rerun: resume
    check_folder_output(out, inputs=inputs, force=force)
    if force and out.is_dir():
        with batch_lock(out):
            for entry in out.iterdir():
                if entry.name == LOCK_NAME:
                    continue
                if entry.is_dir() and not entry.is_symlink():
                    shutil.rmtree(entry)
                else:
                    entry.unlink()


def _security(args):  # noqa: ANN001, ANN202
    given = [args.tls_ca_file, args.tls_cert, args.tls_key]
    if not any(given):
        return None
    if not args.scheduler:
        raise OptionError("--tls-ca-file, --tls-cert and --tls-key go with --scheduler")
    if not all(given):
        raise OptionError("TLS needs all three of --tls-ca-file, --tls-cert and --tls-key")
    for path in given:
        if not path.is_file():
            raise DataNotFoundError(f"{path}: no such certificate or key file")
    from distributed.security import Security

    return Security(tls_ca_file=str(args.tls_ca_file), tls_client_cert=str(args.tls_cert),
                    tls_client_key=str(args.tls_key), require_encryption=True)


def run(args) -> int:  # noqa: ANN001
    """Run ``spmorph batch`` with the parsed ``args``; return the exit status (0 on success)."""
    check_available("distributed", "batch", purpose="running a batch on Dask")
    check_available("pyarrow", "batch", purpose="writing the cohort table as Parquet")
    if args.dashboard:
        if args.scheduler:
            raise OptionError("--dashboard applies to the local cluster; a running scheduler serves its own")
        check_available("bokeh", "dashboard", purpose="the Dask dashboard")
    if (args.labels is None) != (args.label_column is None):
        raise OptionError("--labels and --label-column go together")
    options = operator_kwargs(args)
    check_operator_extras(args.operator, options)
    security = _security(args)
    label_of = _labels(args.labels, args.label_column)
    pictures = available("matplotlib")
    config = BatchConfig(args.operator, tuple(options.items()), args.k, tuple(args.descriptors),
                         points=bool(args.points), input_format=args.format, time_limit=args.time_limit)
    paths = find_inputs(args.inputs, points=bool(args.points))
    out: Path = args.out
    _prepare(out, paths, args.force)
    if not pictures:
        print('spmorph batch: embedding.png is skipped: it needs matplotlib; install it with: '
              'pip install "spmorph[viz]"', file=sys.stderr)
    out.mkdir(parents=True, exist_ok=True)
    result = run_batch(
        paths,
        out,
        config,
        workers=args.workers,
        scheduler=args.scheduler,
        security=security,
        dashboard=args.dashboard,
        verbose=args.debug,
        progress=ProgressBar("batch", interval=1.0),
    )
    rows = list(result.rows)
    counts = {s: sum(r["status"] == s for r in rows) for s in ("done", "cached", "failed")}
    meta = {"config": config.to_dict(), "inputs": len(paths), **counts,
            **provenance(args, operator=args.operator, options=options, k=args.k,
                         descriptors=list(args.descriptors),
                         tables={"cohort.parquet": "one row per mesh", "shapedna_distances.csv":
                                 "pairwise Euclidean distances of the area-normalized Shape-DNAs",
                                 "embedding.csv": "classical MDS of those distances"})}
    written = _write_table(out / "cohort.parquet", rows, args.csv, meta)
    if result.names:
        names = list(result.names)
        written.append(write_csv(out / "shapedna_distances.csv", ["name", *names],
                                 [[n, *map(float, d)] for n, d in zip(names, result.distances, strict=True)]))
    if len(result.names) >= 3:
        Y = classical_mds(result.distances)
        labels = [label_of.get(n, "unlabelled") if label_of is not None else "meshes" for n in result.names]
        written.append(
            write_csv(
                out / "embedding.csv",
                ["name", "label", "x", "y"],
                [
                    [n, lab, float(x), float(y)]
                    for n, lab, (x, y) in zip(result.names, labels, Y, strict=True)
                ],
            )
        )
        if pictures:
            from ..viz import draw

            written.append(draw(embedding_figure(result.names, labels, Y), out))
    written.append(write_json(out / "batch.json", meta))
    used = ", ".join(f"{k}={v}" for k, v in options.items())
    print(f"spmorph batch: {len(paths)} meshes: {counts['done']} computed, {counts['cached']} reused, "
          f"{counts['failed']} failed ({args.operator}{f' ({used})' if used else ''}, k = {args.k}, "
          f"{','.join(args.descriptors)}); wrote {out}/cohort.parquet")
    for r in result.failed:
        print(f"  failed: {r['path']}: {r['error']}", file=sys.stderr)
    return 1 if result.failed else 0
