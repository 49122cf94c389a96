"""One mesh of a cohort: read it on the worker, compute its spectrum and descriptors, write them atomically.

Everything here runs inside a Dask worker process and must be importable
without Dask.  The result folder of a mesh is complete exactly when its
``result.json`` exists: it is written last, atomically, and carries the
content hash of the input and the parameters, so a rerun knows which
results are current.
"""

from __future__ import annotations

import hashlib
import json
import logging
import re
import time
from dataclasses import asdict, dataclass, field
from pathlib import Path

import numpy as np

from .._files import atomic_output
from ..applications.symmetry import analyze_symmetry
from ..descriptors import heat_kernel_signature, shape_dna
from ..errors import OptionError, check_choice
from ..geometry import summarize
from ..io import read
from ..operators import laplacian
from ..spectral import Spectrum, eigs

__all__ = ["BatchConfig", "DESCRIPTORS", "HEAT_TRACE_TIMES", "result_folder", "cache_key", "process_mesh", "load_spectrum"]

log = logging.getLogger(__name__)

#: Per-mesh descriptors the batch can compute.
DESCRIPTORS: tuple[str, ...] = ("shapedna", "hks", "symmetry")
#: Scale-free times τ of the heat trace columns: ``Σ_i exp(−λ_i · area · τ)`` over the non-zero eigenvalues.
HEAT_TRACE_TIMES: tuple[float, ...] = tuple(float(t) for t in np.logspace(-3, 0, 7))
#: Bumped when the content or layout of a mesh's results changes, so older results count as stale.
RESULT_VERSION = 1


@dataclass(frozen=True)
class BatchConfig:
    """What is computed for every mesh (part of each result's cache key).

    Parameters
    ----------
    operator : str
        A :func:`spmorph.laplacian` method.
    options : tuple of (name, value)
        Its keyword options; the default is what ``spmorph batch`` passes for
        ``cotan``, so the library and the command share cached results.
    k : int
        Eigenpairs per mesh.
    descriptors : tuple of str
        Any of :data:`DESCRIPTORS`: ``shapedna``, ``hks``, and ``symmetry``
        (the spectral asymmetry index and the Claes et al. baseline of
        :func:`spmorph.applications.symmetry.analyze_symmetry`, for faces).
    """

    operator: str = "cotan"
    options: tuple[tuple[str, object], ...] = (("boundary", "neumann"), ("mass", "mixed"))
    k: int = 50
    descriptors: tuple[str, ...] = ("shapedna",)
    _version: int = field(default=RESULT_VERSION, repr=False)

    def __post_init__(self) -> None:
        for d in self.descriptors:
            check_choice("descriptor", d, DESCRIPTORS)
        if int(self.k) < 2:
            raise OptionError(f"k must be at least 2; got {self.k}")
        object.__setattr__(self, "options", tuple(sorted((str(k), v) for k, v in dict(self.options).items())))

    def to_json(self) -> str:
        return json.dumps(asdict(self), sort_keys=True, default=str)


def cache_key(path: Path, config: BatchConfig) -> str:
    """SHA-256 of the input file's bytes and the configuration."""
    h = hashlib.sha256()
    with open(path, "rb") as f:
        for block in iter(lambda: f.read(1 << 20), b""):
            h.update(block)
    h.update(config.to_json().encode())
    return h.hexdigest()


def result_folder(out: Path, path: Path) -> Path:
    """``out/meshes/<stem>-<hash of the absolute path>``: unique even for equal names in different folders."""
    stem = re.sub(r"[^A-Za-z0-9._-]+", "_", path.stem)[:80] or "mesh"
    tag = hashlib.sha256(str(path.resolve()).encode()).hexdigest()[:10]
    return out / "meshes" / f"{stem}-{tag}"


def _write_json(path: Path, data: object) -> None:
    with atomic_output(path, overwrite=True) as tmp:
        tmp.write_text(json.dumps(data, indent=1, sort_keys=True, default=str) + "\n")


def _compute(path: Path, folder: Path, config: BatchConfig) -> dict[str, object]:
    mesh = read(path)
    summary = summarize(mesh)
    op = laplacian(mesh, config.operator, **dict(config.options))
    spec = eigs(op, k=min(config.k, mesh.n_vertices - 1), blas_threads=1)
    spec.save(folder / "spectrum.npz")
    row: dict[str, object] = {
        "n_vertices": summary.n_vertices, "n_faces": summary.n_faces, "area": summary.area,
        "components": summary.n_components, "genus": summary.genus, "boundary_loops": summary.n_boundary_loops,
        "validation_findings": ", ".join(check for check, _ in summary.findings),
        "eigensolver_seconds": float(spec.solver.seconds),
    }
    arrays: dict[str, np.ndarray] = {}
    area = op.total_mass
    if "shapedna" in config.descriptors:
        dna = shape_dna(spec, normalization="area")
        arrays["shapedna"] = dna
        row.update({f"dna_{i + 1}": float(v) for i, v in enumerate(dna)})
    if "hks" in config.descriptors:
        arrays["hks"] = heat_kernel_signature(spec, n_times=16).astype(np.float32)
        lam = spec.eigenvalues[spec.nonzero] * area
        row.update({f"heat_trace_{j}": float(np.exp(-lam * t).sum()) for j, t in enumerate(HEAT_TRACE_TIMES)})
    if "symmetry" in config.descriptors:
        # the face's own mid-sagittal plane and mirrored correspondence (spmorph.applications.symmetry)
        a = analyze_symmetry(mesh, operator=config.operator, operator_options=dict(config.options))
        row.update(symmetry_index=float(a.index), asymmetry_baseline_rms=float(a.baseline.rms),
                   asymmetry_baseline_max=float(a.baseline.max), symmetry_plane_residual=float(a.plane.residual))
    if arrays:
        with atomic_output(folder / "descriptors.npz", overwrite=True) as tmp, open(tmp, "wb") as f:
            np.savez(f, **arrays)
    return row


def process_mesh(path: str, out: str, config: BatchConfig) -> dict[str, object]:
    """Compute (or reuse) one mesh's results; return its table row.  Never raises for a bad mesh.

    The row has ``name``, ``path``, ``status`` (``"done"``, ``"cached"`` or
    ``"failed"``), ``error`` (the message of a failure), ``seconds``,
    ``key`` and the mesh's figures.
    """
    start = time.perf_counter()
    p = Path(path)
    folder = result_folder(Path(out), p)
    base: dict[str, object] = {"name": p.stem, "path": str(p), "folder": folder.name}
    try:
        key = cache_key(p, config)
        done = folder / "result.json"
        if done.exists():
            try:
                previous = json.loads(done.read_text())
                if previous.get("key") == key:
                    return {**previous, "status": "cached"}
            except (OSError, ValueError):
                log.warning("%s: unreadable result file; recomputing", done)
        folder.mkdir(parents=True, exist_ok=True)
        row = {**base, **_compute(p, folder, config), "key": key, "status": "done", "error": "",
               "seconds": time.perf_counter() - start}
        _write_json(done, row)
        return row
    except Exception as exc:  # noqa: BLE001 - one bad mesh must not stop a cohort: it becomes a failure row
        log.info("%s failed: %s", path, exc)
        return {**base, "status": "failed", "error": f"{type(exc).__name__}: {exc}", "key": "",
                "seconds": time.perf_counter() - start}


def load_spectrum(out: Path, path: Path) -> Spectrum:
    """The spectrum a batch wrote for ``path``."""
    return Spectrum.load(result_folder(out, path) / "spectrum.npz")
