"""``spmorph batch INPUTS... --out DIR``: spectra and descriptors for a cohort of meshes, on Dask.

Each mesh is read and processed on a Dask worker; its spectrum
(``meshes/<name>-<hash>/spectrum.npz``), descriptors (``descriptors.npz``)
and row (``result.json``, written last) are saved atomically as soon as it
is done.  Rerunning the same command skips every mesh whose file and
parameters are unchanged (by content hash) and finishes the rest, so a
killed run loses at most the meshes in flight.  A mesh that fails (a bad
file, a solver failure) becomes a row with its error message; the exit
status is 1 when any failed.

The cohort: ``cohort.parquet`` (``--csv`` adds ``cohort.csv``) with one row
per mesh, ``shapedna_distances.csv`` and a classical-MDS embedding of the
Shape-DNA distances (``embedding.csv``, ``embedding.png``) coloured by
``--label-column`` of a ``--labels`` CSV (matched on its ``name`` column,
the mesh file name without suffix).

On a cluster: start ``dask scheduler`` on one machine and ``dask worker
tcp://HOST:8786`` on each of the others, then pass ``--scheduler
tcp://HOST:8786``.  The workers read the mesh files and write the results
themselves, so INPUTS and --out must be paths they all see (a shared file
system).
"""

from __future__ import annotations

import csv
import sys
from pathlib import Path

from ..batch import DESCRIPTORS, BatchConfig, classical_mds, embedding_figure, find_inputs, run_batch
from ..errors import DataNotFoundError, OptionError
from ._common import ProgressBar, add_operator_options, help_formatter, operator_kwargs, write_csv, write_json

HELP = "spectra and descriptors for a cohort of meshes on Dask (resumable; a table, distances and an embedding)"
EXAMPLE = """examples:
  spmorph batch scans/ --out cohort -k 50 --descriptors shapedna,hks --workers 2
  spmorph batch 'scans/**/*.ply' --out cohort --labels groups.csv --label-column diagnosis --csv
  spmorph batch scans/ --out cohort --scheduler tcp://10.0.0.5:8786
"""


def register(sub) -> None:  # noqa: ANN001
    p = sub.add_parser("batch", help=HELP, description=HELP + ".\n\n" + (__doc__ or "").split("\n\n", 1)[1],
                       epilog=EXAMPLE, formatter_class=help_formatter)
    p.add_argument("inputs", nargs="+", help="mesh files, folders (searched recursively) or globs")
    p.add_argument("--out", type=Path, required=True, help="batch folder (created; reused by reruns)")
    p.add_argument("-k", type=int, default=50, help="eigenpairs per mesh (default 50)")
    add_operator_options(p)
    p.add_argument("--descriptors", default="shapedna", help=f"comma-separated, of {', '.join(DESCRIPTORS)} (default shapedna)")
    where = p.add_mutually_exclusive_group()
    where.add_argument("--workers", type=int, help="local Dask worker processes (default: one per CPU)")
    where.add_argument("--scheduler", help="address of a running Dask scheduler, e.g. tcp://host:8786")
    p.add_argument("--csv", action="store_true", help="also write the cohort table as cohort.csv")
    p.add_argument("--labels", type=Path, help="CSV with a 'name' column (mesh file stem) and label columns")
    p.add_argument("--label-column", help="the --labels column that colours the embedding")
    p.set_defaults(run=run)


def _labels(path: Path | None, column: str | None, names: tuple[str, ...]) -> list[str]:
    if path is None and column is None:
        return ["meshes"] * len(names)
    if path is None or column is None:
        raise OptionError("--labels and --label-column go together")
    try:
        with open(path, newline="") as f:
            reader = csv.DictReader(f)
            fields = reader.fieldnames or []
            if "name" not in fields or column not in fields:
                raise OptionError(f"{path}: needs columns 'name' and {column!r}; it has {fields}")
            table = {row["name"]: row[column] for row in reader}
    except FileNotFoundError:
        raise DataNotFoundError(f"{path}: no such labels file") from None
    return [table.get(n, "unlabelled") for n in names]


def _write_table(path: Path, rows: list[dict[str, object]], also_csv: bool) -> list[Path]:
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

    with atomic_output(path, overwrite=True) as tmp:
        pq.write_table(pa.table(columns), tmp)
    written = [path]
    if also_csv:
        written.append(write_csv(path.with_suffix(".csv"), list(columns), [[r.get(c) for c in columns] for r in rows]))
    return written


def run(args) -> int:  # noqa: ANN001
    descriptors = tuple(d.strip() for d in args.descriptors.split(",") if d.strip())
    config = BatchConfig(args.operator, tuple(operator_kwargs(args).items()), args.k, descriptors)
    paths = find_inputs(args.inputs)
    out: Path = args.out
    out.mkdir(parents=True, exist_ok=True)
    result = run_batch(paths, out, config, workers=args.workers, scheduler=args.scheduler,
                       progress=ProgressBar("batch", interval=1.0))
    rows = list(result.rows)
    written = _write_table(out / "cohort.parquet", rows, args.csv)
    if result.names:
        names = list(result.names)
        written.append(write_csv(out / "shapedna_distances.csv", ["name", *names],
                                 [[n, *map(float, d)] for n, d in zip(names, result.distances, strict=True)]))
    if len(result.names) >= 3:
        from ..viz import draw

        Y = classical_mds(result.distances)
        labels = _labels(args.labels, args.label_column, result.names)
        written.append(write_csv(out / "embedding.csv", ["name", "label", "x", "y"],
                                 [[n, lab, float(x), float(y)] for n, lab, (x, y) in zip(result.names, labels, Y, strict=True)]))
        written.append(draw(embedding_figure(result.names, labels, Y), out))
    counts = {s: sum(r["status"] == s for r in rows) for s in ("done", "cached", "failed")}
    written.append(write_json(out / "batch.json", {"config": config.to_json(), "inputs": len(paths), **counts}))
    print(f"spmorph batch: {len(paths)} meshes: {counts['done']} computed, {counts['cached']} reused, "
          f"{counts['failed']} failed; wrote {out}/cohort.parquet", file=sys.stderr)
    for r in result.failed:
        print(f"  failed: {r['path']}: {r['error']}", file=sys.stderr)
    return 1 if result.failed else 0
