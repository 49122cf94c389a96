"""Run :func:`~spmorph.batch.job.process_mesh` over a cohort on Dask, and assemble the cohort's results.

A batch folder is used by one run at a time (a lock file in it); a mesh
whose worker dies (out of memory, a crash in a C extension) is retried on
a fresh worker a bounded number of times and then becomes a failure row,
so a run always ends with a row for every mesh.
"""

from __future__ import annotations

import contextlib
import glob
import logging
import os
import shutil
import tempfile
import uuid
from collections.abc import Iterator, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from .._files import is_temporary
from .._optional import require
from .._typing import FloatArray, ProgressCallback
from ..descriptors import distance_matrix
from ..errors import DataNotFoundError, OptionError, OutputExistsError, check_integer
from ..io import FORMATS, POINT_SET_FORMATS
from .job import BatchConfig, failure_row, process_mesh

if TYPE_CHECKING:
    from ..studies import LineFigure

__all__ = [
    "find_inputs",
    "run_batch",
    "BatchResult",
    "classical_mds",
    "embedding_figure",
    "local_cluster",
    "batch_lock",
    "WORKER_DEATHS",
    "LOCK_NAME",
]

log = logging.getLogger(__name__)

#: How many times a mesh may take its worker down with it before it becomes a failure row
#: (Dask's ``distributed.scheduler.allowed-failures`` is this minus one, on the clusters spmorph starts).
WORKER_DEATHS = 2
#: The lock file in a batch folder, held by the run that uses the folder.
LOCK_NAME = ".spmorph-batch.lock"


def find_inputs(inputs: Sequence[str | os.PathLike[str]], *, points: bool = False) -> list[Path]:
    """Mesh files from folders (searched recursively), globs and file names; sorted, without repeats.

    With ``points``, folders are searched for point sets (``.xyz``, ``.npy``) too.

    Parameters
    ----------
    inputs : sequence of str or path-like
    points : bool, optional

    Returns
    -------
    list of pathlib.Path

    Raises
    ------
    DataNotFoundError
        An input matches nothing.
    """
    suffixes = set(FORMATS) | (set(POINT_SET_FORMATS) if points else set())
    found: set[Path] = set()
    for item in inputs:
        text = str(item)
        p = Path(text)
        if p.is_dir():
            matches = [q for q in p.rglob("*") if q.is_file() and q.suffix.lower().lstrip('.') in suffixes]
        elif p.is_file():
            matches = [p]
        else:
            matches = [Path(q) for q in glob.glob(text, recursive=True) if Path(q).is_file()]
            if not matches:
                raise DataNotFoundError(f"{text}: no such file or folder, and no file matches it as a glob")
        found.update(q.resolve() for q in matches)
    if not found:
        raise DataNotFoundError(
            f"no mesh files (.{', .'.join(sorted(suffixes))}) in {', '.join(map(str, inputs))}"
        )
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
        """The rows of the meshes that failed (status ``"failed"``), in input order."""
        return tuple(r for r in self.rows if r["status"] == "failed")


def classical_mds(distances: FloatArray, dims: int = 2) -> FloatArray:
    """Classical (Torgerson) multidimensional scaling: ``(n, dims)`` coordinates.

    Double-centres the squared distances, ``B = −½ J D² J``, and takes the
    top eigenvectors scaled by the square roots of their (non-negative)
    eigenvalues (Torgerson 1952; Gower 1966).

    Parameters
    ----------
    distances : (n, n) array of float
        Symmetric, zero diagonal.
    dims : int, optional

    Returns
    -------
    (n, dims) ndarray of float64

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

    Parameters
    ----------
    names : sequence of str
        One per mesh.
    labels : sequence of str
        A group per mesh (the colour).
    coordinates : (n, 2) array of float

    Returns
    -------
    LineFigure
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
        "embedding",
        f"Shape-DNA embedding (classical MDS, {len(names)} meshes)",
        "MDS coordinate 1 (Shape-DNA distance)",
        "MDS coordinate 2 (Shape-DNA distance)",
        series,
        aspect="equal",
        caption="Each mesh is a point, placed so that the distances between points approximate the Shape-DNA "
        "distances between the meshes (classical multidimensional scaling; both axes on one scale): "
        "meshes close together have similar spectra." + (" One colour per label." if len(groups) > 1 else ""),
        tables=("embedding", "shapedna_distances"),
    )


def _cpus() -> int:
    return max(1, len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else os.cpu_count() or 1)


def local_cluster(workers: int | None = None, *, dashboard: bool = False, local_directory: str | None = None):  # noqa: ANN201
    """A ``distributed.LocalCluster`` as spmorph runs batches on one machine.

    One single-threaded worker process per CPU (or ``workers``); every
    server on 127.0.0.1 at a port the operating system chooses, so nothing
    is reachable from the network and a port in use elsewhere (8787) never
    matters; no dashboard unless ``dashboard`` (it needs bokeh); one task
    per worker at a time, so a mesh that kills its worker takes no other
    mesh with it, and such a mesh is given up after :data:`WORKER_DEATHS`
    deaths.

    Parameters
    ----------
    workers : int, optional
    dashboard : bool, optional
    local_directory : str, optional
        The workers' scratch folder.

    Returns
    -------
    distributed.LocalCluster

    Raises
    ------
    MissingDependencyError
        Without the batch extra (or bokeh, for the dashboard).
    OptionError
        ``workers`` is not an integer >= 1.
    """
    distributed = require("distributed", "batch", purpose="running a batch on Dask")
    import dask

    n = _cpus() if workers is None else workers
    n = check_integer("workers", n, minimum=1)
    if dashboard:
        require("bokeh", "dashboard", purpose="the Dask dashboard")
    settings = {"distributed.scheduler.allowed-failures": WORKER_DEATHS - 1,
                "distributed.scheduler.worker-saturation": 1.0}
    with dask.config.set(settings):
        return distributed.LocalCluster(
            n_workers=n, threads_per_worker=1, processes=True, host="127.0.0.1", scheduler_port=0,
            dashboard_address="127.0.0.1:0" if dashboard else None,
            scheduler_kwargs={"dashboard": dashboard, "dashboard_address": "127.0.0.1:0"},
            local_directory=local_directory)


@contextlib.contextmanager
def batch_lock(out: Path) -> Iterator[None]:
    """Hold the batch folder's lock for the duration; another run on the same folder is refused, naming it.

    Parameters
    ----------
    out : pathlib.Path
        The batch's output folder.

    Raises
    ------
    OutputExistsError
        Another run holds the lock.
    """
    try:
        import fcntl
    except ImportError:  # pragma: no cover - no POSIX locks on this system
        yield
        return
    path = out / LOCK_NAME
    fd = os.open(path, os.O_RDWR | os.O_CREAT, 0o644)
    try:
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            holder = os.pread(fd, 200, 0).decode("utf-8", "replace").strip() or "another process"
            raise OutputExistsError(
                f"{out}: another spmorph batch ({holder}) is using this folder; wait for it "
                "to finish, or choose another --out"
            ) from None
        os.ftruncate(fd, 0)
        os.pwrite(fd, f"pid {os.getpid()} on {os.uname().nodename}\n".encode(), 0)
        yield
    finally:
        os.close(fd)  # releases the lock


def _remove_leftovers(out: Path) -> None:
    """Staging folders and temporary files that killed writers left in the batch folder (the lock is held)."""
    for folder in (out, out / "meshes"):
        if not folder.is_dir():
            continue
        for entry in folder.iterdir():
            if is_temporary(entry.name):
                if entry.is_dir() and not entry.is_symlink():
                    shutil.rmtree(entry, ignore_errors=True)
                else:
                    with contextlib.suppress(OSError):
                        entry.unlink()
        if folder.name == "meshes":
            for mesh_folder in folder.iterdir():
                if mesh_folder.is_dir():
                    for entry in mesh_folder.iterdir():
                        if is_temporary(entry.name):
                            with contextlib.suppress(OSError):
                                entry.unlink()


@contextlib.contextmanager
def _quiet_dask(verbose: bool) -> Iterator[None]:
    """Dask's loggers at WARNING for the run (its INFO lines say nothing a user needs), unless ``verbose``."""
    if verbose:
        yield
        return
    loggers = [logging.getLogger(name) for name in ("distributed", "dask")]
    levels = [lg.level for lg in loggers]
    for lg in loggers:
        lg.setLevel(logging.WARNING)
    try:
        yield
    finally:
        for lg, level in zip(loggers, levels, strict=True):
            lg.setLevel(level)


def _connect(scheduler: str, security: object, timeout: float):  # noqa: ANN202
    distributed = require("distributed", "batch", purpose="running a batch on Dask")
    try:
        return distributed.Client(scheduler, security=security, timeout=timeout)
    except (OSError, ValueError, TypeError) as exc:
        raise OptionError(f"scheduler {scheduler}: cannot connect ({type(exc).__name__}: "
                          f"{' '.join(str(exc).split()) or 'no answer'})") from None


def _worker_death(exc: BaseException) -> str:
    return (
        "WorkerDied: the worker processing this mesh died each time it was tried (out of memory, or a crash "
        f"in a C extension); given up after the cluster's allowed retries ({type(exc).__name__})"
    )


def run_batch(
    paths: Sequence[Path],
    out: str | os.PathLike[str],
    config: BatchConfig | None = None,
    *,
    workers: int | None = None,
    scheduler: str | None = None,
    security: object = None,
    client: object = None,
    dashboard: bool = False,
    verbose: bool = False,
    connect_timeout: float = 20.0,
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
        One run at a time: a second run on the same folder raises
        :class:`~spmorph.errors.OutputExistsError` while the first holds its lock.
    config : BatchConfig, optional
        What to compute (default ``BatchConfig()``: cotan with mixed mass, 50 pairs, Shape-DNA).
    workers : int, optional
        Size of the local cluster (default: the CPUs available), one thread each (:func:`local_cluster`).
    scheduler : str, optional
        Address of a running Dask scheduler (``tcp://host:port``, ``tls://host:port``) to use instead.
    security : distributed.security.Security, optional
        TLS certificates for ``scheduler`` (default: Dask's configuration).
    client : distributed.Client, optional
        An existing client (for tests and notebooks); neither closed nor resized.
    dashboard : bool
        Serve the Dask dashboard of the local cluster (on 127.0.0.1, a free port; needs bokeh).
    verbose : bool
        Leave Dask's loggers at their INFO level.
    connect_timeout : float
        Seconds to wait for ``scheduler``.
    progress : callable, optional
        ``progress(done, total, message)`` after each mesh.

    Returns
    -------
    BatchResult
        One row per mesh, whatever happened to it: reruns reuse every result
        whose input and parameters are unchanged and that checks out
        (``status="cached"``); failed meshes are retried; a mesh that kills
        its worker :data:`WORKER_DEATHS` times, or whose task the cluster
        loses, is a failure row.
    """
    out = Path(out)
    config = BatchConfig() if config is None else config
    (out / "meshes").mkdir(parents=True, exist_ok=True)
    rows: list[dict[str, object] | None] = [None] * len(paths)
    with batch_lock(out), _quiet_dask(verbose):
        _remove_leftovers(out)
        scratch = None
        own: list[object] = []
        try:
            if client is None:
                if scheduler:
                    client = _connect(scheduler, security, connect_timeout)
                    own = [client]
                else:
                    scratch = tempfile.mkdtemp(prefix="spmorph-dask-")
                    cluster = local_cluster(workers, dashboard=dashboard, local_directory=scratch)
                    distributed = require("distributed", "batch", purpose="running a batch on Dask")
                    client = distributed.Client(cluster)
                    own = [client, cluster]
                    if dashboard:
                        log.warning("Dask dashboard: %s", cluster.dashboard_link)
            _gather(client, paths, out, config, rows, progress)
        finally:
            for thing in own:
                with contextlib.suppress(Exception):
                    thing.close()  # type: ignore[attr-defined]
            if scratch is not None:
                shutil.rmtree(scratch, ignore_errors=True)
            _remove_leftovers(out)
    final = tuple(
        r if r is not None else failure_row(p, out, "NotRun: the batch stopped before this mesh ran")
        for r, p in zip(rows, paths, strict=True)
    )
    ok = [r for r in final if r["status"] != "failed" and "dna_1" in r]
    dnas = [
        np.array([r[f"dna_{i}"] for i in range(1, 1 + sum(1 for c in r if c.startswith("dna_")))]) for r in ok
    ]
    D = distance_matrix(dnas) if dnas else np.zeros((0, 0))
    return BatchResult(final, tuple(str(r["name"]) for r in ok), D)


def _gather(client, paths: Sequence[Path], out: Path, config: BatchConfig,  # noqa: ANN001
            rows: list[dict[str, object] | None], progress: ProgressCallback | None) -> None:
    """Submit every mesh and fill ``rows`` as they finish; a lost or killed task becomes its failure row."""
    distributed = require("distributed", "batch", purpose="running a batch on Dask")
    run = uuid.uuid4().hex[:8]  # task keys unique to this call: a client reuses a live key's old result
    futures = {client.submit(process_mesh, str(p), str(out), config, key=f"spmorph-{p.stem}-{i}-{run}",
                             pure=False): i for i, p in enumerate(paths)}
    try:
        # as_completed would take the loop of Dask's default client, which need not be this one's
        for done, future in enumerate(distributed.as_completed(futures, loop=client.loop), 1):
            i = futures[future]
            try:
                row = future.result()
            except distributed.KilledWorker as exc:
                row = failure_row(paths[i], out, _worker_death(exc))
            except Exception as exc:  # noqa: BLE001 - the cluster lost the task: this mesh fails, the batch goes on
                row = failure_row(
                    paths[i], out, f"{type(exc).__name__}: the cluster lost this mesh's task ({exc})"
                )
            rows[i] = row
            if progress is not None:
                progress(done, len(paths), f"{row['name']}: {row['status']}")
    except Exception as exc:  # noqa: BLE001 - the scheduler went away: every unfinished mesh becomes a failure row
        log.warning("the Dask cluster failed (%s); the unfinished meshes are reported as failed", exc)
        for i, p in enumerate(paths):
            if rows[i] is None:
                rows[i] = failure_row(p, out, f"{type(exc).__name__}: the Dask cluster failed ({exc})")
    finally:
        with contextlib.suppress(Exception):
            client.cancel(list(futures))
