"""Run :func:`~spmorph.batch.job.process_mesh` over a cohort on Dask, and assemble the cohort's results."""

from __future__ import annotations

import glob
import logging
import os
import uuid
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from .._optional import require
from .._typing import FloatArray, ProgressCallback
from ..descriptors import distance_matrix
from ..errors import DataNotFoundError, OptionError
from ..io import FORMATS
from .job import BatchConfig, process_mesh

if TYPE_CHECKING:
    from ..studies import LineFigure

__all__ = ["find_inputs", "run_batch", "BatchResult", "classical_mds", "embedding_figure"]

log = logging.getLogger(__name__)


def find_inputs(inputs: Sequence[str | os.PathLike[str]]) -> list[Path]:
    """Mesh files from folders (searched recursively), globs and file names; sorted, without repeats."""
    found: set[Path] = set()
    for item in inputs:
        text = str(item)
        p = Path(text)
        if p.is_dir():
            matches = [q for q in p.rglob("*") if q.is_file() and q.suffix.lower().lstrip('.') in FORMATS]
        elif p.is_file():
            matches = [p]
        else:
            matches = [Path(q) for q in glob.glob(text, recursive=True) if Path(q).is_file()]
            if not matches:
                raise DataNotFoundError(f"{text}: no such file or folder, and no file matches it as a glob")
        found.update(q.resolve() for q in matches)
    if not found:
        raise DataNotFoundError(f"no mesh files (.{', .'.join(FORMATS)}) in {', '.join(map(str, inputs))}")
    return sorted(found)


@dataclass(frozen=True)
class BatchResult:
    """The rows of a finished batch (one per input, in input order) and the Shape-DNA distances."""

    rows: tuple[dict[str, object], ...]
    names: tuple[str, ...]
    """The successful meshes, in the order of :attr:`distances`."""
    distances: FloatArray
    """Pairwise Shape-DNA distances of the successful meshes (empty without the shapedna descriptor)."""

    @property
    def failed(self) -> tuple[dict[str, object], ...]:
        return tuple(r for r in self.rows if r["status"] == "failed")


def classical_mds(distances: FloatArray, dims: int = 2) -> FloatArray:
    """Classical (Torgerson) multidimensional scaling: ``(n, dims)`` coordinates.

    Double-centres the squared distances, ``B = −½ J D² J``, and takes the
    top eigenvectors scaled by the square roots of their (non-negative)
    eigenvalues (Torgerson 1952; Gower 1966).

    Examples
    --------
    >>> x = np.array([[0.0, 0.0], [3.0, 0.0], [0.0, 4.0]])
    >>> D = np.linalg.norm(x[:, None] - x[None], axis=2)
    >>> Y = classical_mds(D)
    >>> bool(np.allclose(np.linalg.norm(Y[:, None] - Y[None], axis=2), D))
    True
    """
    D = np.asarray(distances, dtype=np.float64)
    n = D.shape[0]
    if D.shape != (n, n):
        raise OptionError(f"distances must be square; got {D.shape}")
    J = np.eye(n) - 1.0 / n
    B = -0.5 * J @ (D**2) @ J
    w, V = np.linalg.eigh(0.5 * (B + B.T))
    order = np.argsort(w)[::-1][:dims]
    Y = V[:, order] * np.sqrt(np.clip(w[order], 0.0, None))
    if Y.shape[1] < dims:
        Y = np.pad(Y, ((0, 0), (0, dims - Y.shape[1])))
    return Y


def embedding_figure(names: Sequence[str], labels: Sequence[str], coordinates: FloatArray) -> LineFigure:
    """The ``embedding`` figure: classical-MDS coordinates of the meshes, named, one colour per label.

    The axes have one scale (``aspect="equal"``): the distance between two
    points is their Shape-DNA distance as well as two dimensions can show
    it, so a figure that stretched one axis would mislead.
    """
    from ..studies import LineFigure, Series

    Y = np.asarray(coordinates, dtype=np.float64)
    names, labels = list(names), [str(x) for x in labels]
    if Y.shape != (len(names), 2) or len(labels) != len(names):
        raise OptionError(f"{len(names)} names and {len(labels)} labels for coordinates of shape {Y.shape}")
    groups = sorted(set(labels))
    series = tuple(Series(lab, Y[[i for i, x in enumerate(labels) if x == lab], 0],
                          Y[[i for i, x in enumerate(labels) if x == lab], 1], linestyle="none",
                          point_labels=tuple(n for n, x in zip(names, labels, strict=True) if x == lab))
                   for lab in groups)
    return LineFigure(
        "embedding", f"Shape-DNA embedding (classical MDS, {len(names)} meshes)",
        "MDS coordinate 1 (Shape-DNA distance)", "MDS coordinate 2 (Shape-DNA distance)", series, aspect="equal",
        caption="Each mesh is a point, placed so that the distances between points approximate the Shape-DNA "
                "distances between the meshes (classical multidimensional scaling; both axes on one scale): "
                "meshes close together have similar spectra."
                + (" One colour per label." if len(groups) > 1 else ""),
        tables=("embedding", "shapedna_distances"))


def _client(workers: int | None, scheduler: str | None):  # noqa: ANN202
    distributed = require("distributed", "batch", purpose="running a batch on Dask")
    if scheduler:
        return distributed.Client(scheduler), None
    n = workers if workers is not None else max(1, len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else os.cpu_count() or 1)
    if n < 1:
        raise OptionError(f"workers must be at least 1; got {n}")
    cluster = distributed.LocalCluster(n_workers=n, threads_per_worker=1, processes=True, dashboard_address=None)
    return distributed.Client(cluster), cluster


def run_batch(
    paths: Sequence[Path],
    out: str | os.PathLike[str],
    config: BatchConfig | None = None,
    *,
    workers: int | None = None,
    scheduler: str | None = None,
    client: object = None,
    progress: ProgressCallback | None = None,
) -> BatchResult:
    """Process every mesh on Dask; results are written per mesh as they finish.

    Parameters
    ----------
    paths : sequence of Path
        Mesh files (see :func:`find_inputs`).  Workers read them, so they
        must see the same file system as the client.
    out : path
        The batch folder; each mesh's results go to ``out/meshes/<name>-<hash>/``.
    config : BatchConfig, optional
        What to compute (default ``BatchConfig()``: cotan with mixed mass, 50 pairs, Shape-DNA).
    workers : int, optional
        Size of the local cluster (default: the CPUs available), one thread each.
    scheduler : str, optional
        Address of a running Dask scheduler (``tcp://host:port``) to use instead.
    client : distributed.Client, optional
        An existing client (for tests and notebooks); neither closed nor resized.
    progress : callable, optional
        ``progress(done, total, message)`` after each mesh.

    Returns
    -------
    BatchResult
        Reruns reuse every result whose input and parameters are unchanged
        (rows with ``status="cached"``); failed meshes are retried.
    """
    out = Path(out)
    config = BatchConfig() if config is None else config
    (out / "meshes").mkdir(parents=True, exist_ok=True)
    own = None
    if client is None:
        client, own = _client(workers, scheduler)
    try:
        distributed = require("distributed", "batch", purpose="running a batch on Dask")
        run = uuid.uuid4().hex[:8]  # task keys unique to this call: a client reuses a live key's old result
        futures = {client.submit(process_mesh, str(p), str(out), config, key=f"spmorph-{p.stem}-{i}-{run}",  # type: ignore[attr-defined]
                                 pure=False, retries=2): i for i, p in enumerate(paths)}
        rows: list[dict[str, object] | None] = [None] * len(paths)
        for done, future in enumerate(distributed.as_completed(futures), 1):
            row = future.result()
            rows[futures[future]] = row
            if progress is not None:
                progress(done, len(paths), f"{row['name']}: {row['status']}")
    finally:
        if own is not None:
            client.close()  # type: ignore[attr-defined]
            own.close()
    final = tuple(r for r in rows if r is not None)
    ok = [r for r in final if r["status"] != "failed" and "dna_1" in r]
    dnas = [np.array([r[f"dna_{i}"] for i in range(1, 1 + sum(1 for c in r if c.startswith("dna_")))]) for r in ok]
    D = distance_matrix(dnas) if dnas else np.zeros((0, 0))
    return BatchResult(final, tuple(str(r["name"]) for r in ok), D)
