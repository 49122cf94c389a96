"""Cohorts of meshes: spectra and descriptors for every mesh of a folder, resumable, on Dask.

``spmorph batch INPUTS... --out DIR`` runs :func:`run_batch` on a local Dask
cluster (or an existing one with ``--scheduler``).  Each mesh is read and
processed on a worker and its results written atomically as soon as they
are done (:mod:`spmorph.batch.job`); a rerun skips every mesh whose input
and parameters are unchanged.  Needs ``pip install "spmorph[batch]"``.
"""

from .job import (
    DESCRIPTORS,
    HEAT_TRACE_TIMES,
    BatchConfig,
    cache_key,
    failure_row,
    load_spectrum,
    process_mesh,
    result_folder,
    reuse,
)
from .runner import (
    LOCK_NAME,
    WORKER_DEATHS,
    BatchResult,
    batch_lock,
    classical_mds,
    embedding_figure,
    find_inputs,
    local_cluster,
    run_batch,
)

__all__ = [
    "BatchConfig",
    "BatchResult",
    "DESCRIPTORS",
    "HEAT_TRACE_TIMES",
    "run_batch",
    "find_inputs",
    "process_mesh",
    "result_folder",
    "cache_key",
    "load_spectrum",
    "classical_mds",
    "local_cluster",
    "batch_lock",
    "reuse",
    "failure_row",
    "WORKER_DEATHS",
    "LOCK_NAME",
    "embedding_figure",
]
