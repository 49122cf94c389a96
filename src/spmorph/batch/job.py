"""One mesh of a cohort: read it on the worker, compute its spectrum and descriptors, write them atomically.

Everything here runs inside a Dask worker process and must be importable
without Dask.  A mesh's results are written into a new folder beside its
result folder and swapped in as a whole, ``result.json`` included, so a
result folder is always one run's: never a spectrum of one configuration
beside the ``result.json`` of another.  ``result.json`` carries the
content hash of the input and the configuration, the SHA-256 of each array
file and of its own content; on a rerun every reused result is checked
against them, its values against their types and the arrays, and the
arrays against each other (shapes, index ranges, finite values), and the
descriptor columns of its row are rebuilt from the verified arrays, so a
value edited in ``result.json`` is never reported.  Anything that does not
check out is recomputed.
"""

from __future__ import annotations

import hashlib
import json
import logging
import math
import re
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import cast

import numpy as np

from .._files import atomic_folder, atomic_output
from ..applications.symmetry import analyze_symmetry
from ..descriptors import heat_kernel_signature, shape_dna
from ..errors import FormatError, OptionError, check_choice, check_integer, check_number
from ..geometry import PointCloud, summarize
from ..io import POINT_SET_FORMATS, read, read_point_cloud
from ..operators import laplacian
from ..operators.base import LaplaceOperator
from ..spectral import Spectrum, eigs

__all__ = ["BatchConfig", "DESCRIPTORS", "HEAT_TRACE_TIMES", "result_folder", "cache_key", "process_mesh",
           "load_spectrum", "reuse"]

log = logging.getLogger(__name__)

#: Per-mesh descriptors the batch can compute.
DESCRIPTORS: tuple[str, ...] = ("shapedna", "hks", "symmetry")
#: Scale-free times τ of the heat trace columns: ``Σ_i exp(−λ_i · area · τ)`` over the non-zero eigenvalues.
HEAT_TRACE_TIMES: tuple[float, ...] = tuple(float(t) for t in np.logspace(-3, 0, 7))
#: Bumped when the content or layout of a mesh's results changes, so older results count as stale.
RESULT_VERSION = 2
#: Heat kernel signature times per vertex.
HKS_TIMES = 16
#: The symmetry columns, stored as one array in descriptors.npz.
SYMMETRY_COLUMNS = (
    "symmetry_index",
    "asymmetry_baseline_rms",
    "asymmetry_baseline_max",
    "symmetry_plane_residual",
)
#: A result.json larger than this is not one spmorph wrote.
MAX_RESULT_BYTES = 1 << 20


@dataclass(frozen=True)
class BatchConfig:
    """What is computed for every mesh (part of each result's cache key, except ``time_limit``).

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
    points : bool
        Read every input as a point cloud (``.xyz`` and ``.npy`` files always are).
    input_format : str, optional
        The inputs' format, overriding their suffixes.
    time_limit : float, optional
        Seconds each eigensolve may take (:func:`spmorph.eigs`); not part of
        the cache key, since it does not change a result that finishes.
    """

    operator: str = "cotan"
    options: tuple[tuple[str, object], ...] = (("boundary", "neumann"), ("mass", "mixed"))
    k: int = 50
    descriptors: tuple[str, ...] = ("shapedna",)
    points: bool = False
    input_format: str | None = None
    time_limit: float | None = field(default=None, compare=False)
    _version: int = field(default=RESULT_VERSION, repr=False)

    def __post_init__(self) -> None:
        for d in self.descriptors:
            check_choice("descriptor", d, DESCRIPTORS)
        check_integer("k", self.k, minimum=2)
        if self.time_limit is not None:
            object.__setattr__(self, "time_limit", check_number("time_limit (seconds)", self.time_limit,
                                                                minimum=0, strict=True))
        object.__setattr__(self, "k", int(self.k))
        object.__setattr__(self, "options", tuple(sorted((str(k), v) for k, v in dict(self.options).items())))

    def to_dict(self) -> dict[str, object]:
        """The configuration as plain JSON values (what ``batch.json`` records).

        Returns
        -------
        dict
        """
        return {
            "operator": self.operator,
            "options": {k: _plain(v) for k, v in self.options},
            "k": self.k,
            "descriptors": list(self.descriptors),
            "points": self.points,
            "input_format": self.input_format,
            "time_limit": self.time_limit,
            "result_version": self._version,
        }

    def to_json(self) -> str:
        """The configuration that determines the results, as canonical JSON (hashed into every cache key).

        Returns
        -------
        str
        """
        d = self.to_dict()
        del d["time_limit"]
        return json.dumps(d, sort_keys=True)

    @property
    def digest(self) -> str:
        """SHA-256 of :meth:`to_json`: the configuration hash every ``result.json`` carries."""
        return hashlib.sha256(self.to_json().encode()).hexdigest()


def _plain(value: object) -> object:
    if isinstance(value, np.generic):
        return value.item()
    if value is None or isinstance(value, bool | int | float | str):
        return value
    return str(value)


def _file_digest(path: Path) -> str:
    h = hashlib.sha256()
    with open(path, "rb") as f:
        for block in iter(lambda: f.read(1 << 20), b""):
            h.update(block)
    return h.hexdigest()


def cache_key(path: Path, config: BatchConfig) -> str:
    """SHA-256 of the input file's bytes and the configuration.

    Parameters
    ----------
    path : pathlib.Path
    config : BatchConfig

    Returns
    -------
    str
        Hexadecimal digest.
    """
    h = hashlib.sha256(_file_digest(Path(path)).encode())
    h.update(config.to_json().encode())
    return h.hexdigest()


def result_folder(out: Path, path: Path) -> Path:
    """``out/meshes/<stem>-<hash of the absolute path>``: unique even for equal names in different folders.

    Parameters
    ----------
    out : pathlib.Path
        The batch's output folder.
    path : pathlib.Path
        The input mesh.

    Returns
    -------
    pathlib.Path
    """
    stem = re.sub(r"[^A-Za-z0-9._-]+", "_", path.stem)[:80].lstrip(".") or "mesh"
    tag = hashlib.sha256(str(path.resolve()).encode()).hexdigest()[:10]
    return out / "meshes" / f"{stem}-{tag}"


def _read(path: Path, config: BatchConfig):  # noqa: ANN202
    if config.points or (config.input_format or path.suffix.lower().lstrip(".")) in POINT_SET_FORMATS:
        return read_point_cloud(path, format=config.input_format)  # type: ignore[arg-type]
    return read(path, format=config.input_format)  # type: ignore[arg-type]


def _summary(geometry) -> dict[str, object]:  # noqa: ANN001
    if isinstance(geometry, PointCloud):
        return {
            "n_vertices": geometry.n_points,
            "n_faces": 0,
            "area": None,
            "components": None,
            "genus": None,
            "boundary_loops": None,
            "validation_findings": "",
        }
    s = summarize(geometry)
    return {"n_vertices": s.n_vertices, "n_faces": s.n_faces, "area": s.area, "components": s.n_components,
            "genus": s.genus, "boundary_loops": s.n_boundary_loops,
            "validation_findings": ", ".join(check for check, _ in s.findings)}


def _columns(spec: Spectrum, arrays: dict[str, np.ndarray], config: BatchConfig) -> dict[str, object]:
    """The descriptor columns of a row, from the spectrum and the descriptor arrays (computed or verified)."""
    row: dict[str, object] = {}
    if "shapedna" in config.descriptors:
        row.update({f"dna_{i + 1}": float(v) for i, v in enumerate(arrays["shapedna"])})
    if "hks" in config.descriptors:
        lam = spec.eigenvalues[spec.nonzero] * spec.total_mass
        row.update({f"heat_trace_{j}": float(np.exp(-lam * t).sum()) for j, t in enumerate(HEAT_TRACE_TIMES)})
    if "symmetry" in config.descriptors:
        row.update({name: float(v) for name, v in zip(SYMMETRY_COLUMNS, arrays["symmetry"], strict=True)})
    return row


def _compute(path: Path, folder: Path, config: BatchConfig, key: str) -> dict[str, object]:
    geometry = _read(path, config)
    summary = _summary(geometry)
    # BatchConfig admits solvable methods only
    op = cast(LaplaceOperator, laplacian(geometry, config.operator, **dict(config.options)))
    n = summary["n_vertices"]
    # one BLAS thread: each worker process is single-threaded, one per core
    spec = eigs(op, k=min(config.k, int(n) - 1), time_limit=config.time_limit, blas_threads=1)  # type: ignore[call-overload]
    arrays: dict[str, np.ndarray] = {}
    if "shapedna" in config.descriptors:
        arrays["shapedna"] = shape_dna(spec, normalization="area")
    if "hks" in config.descriptors:
        arrays["hks"] = heat_kernel_signature(spec, n_times=HKS_TIMES).astype(np.float32)
    if "symmetry" in config.descriptors:
        # the face's own mid-sagittal plane and mirrored correspondence (spmorph.applications.symmetry)
        a = analyze_symmetry(geometry, operator=config.operator, operator_options=dict(config.options),
                             time_limit=config.time_limit)
        arrays["symmetry"] = np.array(
            [a.index, a.baseline.rms, a.baseline.max, a.plane.residual], dtype=np.float64
        )
    spec.save(folder / "spectrum.npz")
    files = {"spectrum.npz": _file_digest(folder / "spectrum.npz")}
    if arrays:
        with atomic_output(folder / "descriptors.npz", overwrite=True) as tmp, open(tmp, "wb") as f:
            # numpy's stub reads **kwds as its allow_pickle argument
            np.savez(f, **arrays)  # type: ignore[arg-type]
        files["descriptors.npz"] = _file_digest(folder / "descriptors.npz")
    record = {"version": RESULT_VERSION, "key": key, "config_hash": config.digest, "files": files,
              "summary": summary, "eigensolver_seconds": _solver_seconds(spec)}
    record["digest"] = _record_digest(record)
    with atomic_output(folder / "result.json", overwrite=True) as tmp:
        tmp.write_text(json.dumps(record, indent=1, sort_keys=True, allow_nan=False) + "\n")
    return {**summary, "eigensolver_seconds": record["eigensolver_seconds"], **_columns(spec, arrays, config)}


def _record_digest(record: dict[str, object]) -> str:
    """SHA-256 of a result record's content (all but the digest itself), so an edited value is noticed."""
    body = {k: v for k, v in record.items() if k != "digest"}
    return hashlib.sha256(json.dumps(body, sort_keys=True, allow_nan=False).encode()).hexdigest()


#: The summary fields of a row and the types a stored value must have (None where a point cloud has none).
_SUMMARY_TYPES: dict[str, tuple[type, ...]] = {
    "n_vertices": (int,),
    "n_faces": (int,),
    "area": (float, int, type(None)),
    "components": (int, type(None)),
    "genus": (int, type(None)),
    "boundary_loops": (int, type(None)),
    "validation_findings": (str,),
}


def _check_summary(summary: object) -> dict[str, object]:
    if not isinstance(summary, dict) or set(summary) != set(_SUMMARY_TYPES):
        raise _Stale("the summary's fields")
    for name, types in _SUMMARY_TYPES.items():
        value = summary[name]
        if isinstance(value, bool) or not isinstance(value, types):
            raise _Stale(f"summary value {name}={value!r}")
        if isinstance(value, float) and not math.isfinite(value):
            raise _Stale(f"summary value {name}={value!r}")
    if summary["n_vertices"] < 2 or summary["n_faces"] < 0:  # type: ignore[operator]
        raise _Stale("the summary's counts")
    return summary


def _solver_seconds(spec: Spectrum) -> float | None:
    seconds = spec.solver.seconds if spec.solver is not None else math.nan
    return float(seconds) if math.isfinite(seconds) else None


class _Stale(Exception):
    """A stored result that does not check out (the reason is the message)."""


def _check_spectrum(path: Path, n: int, k: int) -> Spectrum:
    """Load ``spectrum.npz`` after checking its arrays' shapes and index ranges.

    A bad CSR index could crash SciPy, so nothing is handed to it unchecked.
    """
    try:
        with np.load(path, allow_pickle=False) as z:
            lam, phi = z["eigenvalues"], z["eigenvectors"]
            if (
                lam.shape != (k,)
                or phi.shape != (n, k)
                or not np.isfinite(lam).all()
                or np.any(np.diff(lam) < 0)
            ):
                raise _Stale(
                    f"spectrum arrays of shapes {lam.shape}, {phi.shape} (expected ({k},), ({n}, {k}))"
                )
            if "mass_data" in z:
                data, indices, indptr = z["mass_data"], z["mass_indices"], z["mass_indptr"]
                if (indptr.shape != (n + 1,) or indices.shape != data.shape or indptr[0] != 0
                        or indptr[-1] != indices.size or np.any(np.diff(indptr) < 0)
                        or (indices.size and (indices.min() < 0 or indices.max() >= n))):
                    raise _Stale("mass matrix indices out of range")
    except (OSError, ValueError, KeyError) as exc:
        raise _Stale(f"unreadable spectrum ({exc})") from None
    try:
        return Spectrum.load(path)
    except FormatError as exc:
        raise _Stale(str(exc)) from None


def _check_descriptors(path: Path, spec: Spectrum, n: int, config: BatchConfig) -> dict[str, np.ndarray]:
    try:
        with np.load(path, allow_pickle=False) as z:
            arrays = {name: np.asarray(z[name]) for name in z.files}
    except (OSError, ValueError, KeyError) as exc:
        raise _Stale(f"unreadable descriptors ({exc})") from None
    wanted = {
        "shapedna": (int(spec.nonzero.sum()),),
        "hks": (n, HKS_TIMES),
        "symmetry": (len(SYMMETRY_COLUMNS),),
    }
    for name in config.descriptors:
        a = arrays.get(name)
        if a is None or a.shape != wanted[name] or a.dtype.kind != "f" or not np.isfinite(a).all():
            raise _Stale(f"descriptor {name!r} missing or of the wrong shape")
    if "shapedna" in config.descriptors and not np.array_equal(arrays["shapedna"],
                                                               shape_dna(spec, normalization="area")):
        raise _Stale("the Shape-DNA does not match the spectrum")
    return arrays


def reuse(folder: Path, config: BatchConfig, key: str) -> dict[str, object] | None:
    """The row of a stored result if every check passes (see the module docstring), else None (recompute).

    Parameters
    ----------
    folder : pathlib.Path
        The mesh's result folder.
    config : BatchConfig
    key : str
        The input's current :func:`cache_key`.

    Returns
    -------
    dict or None
    """
    done = folder / "result.json"
    if not done.is_file():
        return None
    try:
        if done.stat().st_size > MAX_RESULT_BYTES:
            raise _Stale("result.json is too large")
        record = json.loads(done.read_text(encoding="utf-8"))
        if not isinstance(record, dict) or record.get("version") != RESULT_VERSION:
            raise _Stale("an older or unknown result layout")
        if record.get("key") != key or record.get("config_hash") != config.digest:
            return None  # another input or configuration: stale, not damaged
        if record.get("digest") != _record_digest(record):
            raise _Stale("result.json was changed after it was written")
        files = record.get("files")
        expected = {"spectrum.npz"} | ({"descriptors.npz"} if config.descriptors else set())
        if not isinstance(files, dict) or set(files) != expected:
            raise _Stale("the list of files")
        for name, digest in files.items():
            if not (folder / name).is_file() or _file_digest(folder / name) != digest:
                raise _Stale(f"{name} is not the file result.json describes")
        summary = _check_summary(record.get("summary"))
        n = int(summary["n_vertices"])  # type: ignore[call-overload]
        spec = _check_spectrum(folder / "spectrum.npz", n, min(config.k, n - 1))
        arrays = _check_descriptors(folder / "descriptors.npz", spec, n, config) if config.descriptors else {}
        seconds = record.get("eigensolver_seconds")
        try:
            seconds = check_number("eigensolver_seconds", seconds, minimum=0)
        except OptionError:  # a stored time that does not check out is dropped, not an error
            seconds = None
        return {**summary, "eigensolver_seconds": seconds, **_columns(spec, arrays, config)}
    except (_Stale, OSError, UnicodeDecodeError, ValueError, TypeError, FormatError) as exc:
        log.warning("%s: the stored result does not check out (%s); recomputing", folder, exc)
        return None


def process_mesh(path: str, out: str, config: BatchConfig) -> dict[str, object]:
    """Compute (or reuse) one mesh's results; return its table row.  Never raises for a bad mesh.

    The row has ``name``, ``path``, ``folder``, ``status`` (``"done"``,
    ``"cached"`` or ``"failed"``), ``error`` (the message of a failure),
    ``seconds``, ``key`` and the mesh's figures.

    Parameters
    ----------
    path : str
        The input file.
    out : str
        The batch's output folder.
    config : BatchConfig

    Returns
    -------
    dict
    """
    start = time.perf_counter()
    p = Path(path)
    folder = result_folder(Path(out), p)
    base: dict[str, object] = {"name": p.stem, "path": str(p), "folder": folder.name}
    try:
        key = cache_key(p, config)
        cached = reuse(folder, config, key)
        if cached is not None:
            return {**base, **cached, "key": key, "status": "cached", "error": "",
                    "seconds": time.perf_counter() - start}
        folder.parent.mkdir(parents=True, exist_ok=True)
        with atomic_folder(folder, overwrite=True) as staging:
            row = _compute(p, staging, config, key)
        return {
            **base,
            **row,
            "key": key,
            "status": "done",
            "error": "",
            "seconds": time.perf_counter() - start,
        }
    except Exception as exc:  # noqa: BLE001 - one bad mesh must not stop a cohort: it becomes a failure row
        log.info("%s failed: %s", path, exc)
        return failure_row(p, Path(out), f"{type(exc).__name__}: {exc}", seconds=time.perf_counter() - start)


def failure_row(path: Path, out: Path, error: str, *, seconds: float = 0.0) -> dict[str, object]:
    """The row of a mesh that failed, with its error message (one line)."""
    return {"name": path.stem, "path": str(path), "folder": result_folder(out, path).name, "status": "failed",
            "error": " ".join(error.split()), "key": "", "seconds": seconds}


def load_spectrum(out: Path, path: Path) -> Spectrum:
    """The spectrum a batch wrote for ``path``.

    Parameters
    ----------
    out : pathlib.Path
        The batch's output folder.
    path : pathlib.Path
        The input mesh.

    Returns
    -------
    Spectrum

    Raises
    ------
    FormatError
        The stored arrays fail their checks.
    """
    return Spectrum.load(result_folder(out, path) / "spectrum.npz")
