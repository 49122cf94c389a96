"""The :class:`Spectrum`: eigenpairs of ``L φ = λ M φ`` with what produced them (:class:`SolverInfo`)."""

from __future__ import annotations

import json
import math
import os
import zipfile
from collections.abc import Iterator, Mapping
from dataclasses import dataclass, field, fields
from functools import cached_property
from numbers import Real
from pathlib import Path
from types import MappingProxyType
from typing import Literal, get_args

import numpy as np
import scipy.sparse as sp

from .._files import atomic_output
from .._limits import format_bytes, max_bytes
from .._typing import FloatArray, IntArray
from ..errors import ArrayShapeError, FormatError, OptionError, check_choice, check_integer

__all__ = ["Spectrum", "SolverInfo", "group_eigenvalues", "fix_signs", "NORMALIZATIONS", "Normalization"]

FORMAT_VERSION = 1

#: How eigenvalues are scaled to compare shapes (:meth:`Spectrum.normalized`, ``normalization=`` everywhere).
Normalization = Literal["none", "mass", "area", "first"]
NORMALIZATIONS: tuple[str, ...] = get_args(Normalization)


def group_eigenvalues(
    eigenvalues: FloatArray, *, rtol: float = 1e-3, atol: float | None = None
) -> list[IntArray]:
    """Cluster ascending eigenvalues into (near-)degenerate groups.

    Consecutive eigenvalues ``a < b`` belong to one group when
    ``b − a <= max(rtol · max(|a|, |b|), atol)``; ``atol`` (by default
    ``1e-6 · rtol · max |λ|``) keeps eigenvalues near zero together.

    Parameters
    ----------
    eigenvalues : (k,) array of float
        Eigenvalues in ascending order.
    rtol : float, default 1e-3
        The largest gap between neighbours of one group, relative to the
        larger magnitude of the two.
    atol : float, optional
        The absolute gap below which neighbours always share a group; None:
        ``1e-6 · rtol · max |λ|``.

    Returns
    -------
    list of (g,) ndarray of int
        The index groups, in ascending order; together they cover ``0..k-1``
        once each (an empty list for no eigenvalues).

    Examples
    --------
    >>> [g.tolist() for g in group_eigenvalues(np.array([0.0, 2.0, 2.0005, 2.001, 6.0]))]
    [[0], [1, 2, 3], [4]]
    """
    lam = np.asarray(eigenvalues, dtype=np.float64)
    if lam.size == 0:
        return []
    if atol is None:
        atol = rtol * 1e-6 * float(np.max(np.abs(lam)))
    gaps = np.diff(lam)
    breaks = gaps > np.maximum(rtol * np.maximum(np.abs(lam[1:]), np.abs(lam[:-1])), atol)
    labels = np.concatenate([[0], np.cumsum(breaks)])
    return [np.flatnonzero(labels == g) for g in range(labels[-1] + 1)]


#: Eigenvectors are checked, normalized and sign-fixed this many columns at a time (see
#: :func:`column_chunks`).
COLUMN_CHUNK = 64


def column_chunks(k: int) -> Iterator[slice]:
    """Column slices of :data:`COLUMN_CHUNK` columns covering ``0..k-1``.

    Work arrays beside ``n × k`` eigenvectors stay that narrow (whole-width residuals took 4 copies of
    1.3 GB at 163,842 × 1,000; a reduction along axis 0 copies its input).
    """
    return (slice(j, min(j + COLUMN_CHUNK, k)) for j in range(0, k, COLUMN_CHUNK))


def fix_signs(vectors: FloatArray, *, in_place: bool = False) -> FloatArray:
    """Flip each column so that its entry of largest magnitude is positive (first one on ties).

    With ``in_place`` the float64 array given is flipped and returned (no copy of it).

    Parameters
    ----------
    vectors : (n, k) array of float
        The vectors, one per column.
    in_place : bool, default False
        Flip the columns of ``vectors`` itself (which must then be a writeable
        float64 ndarray) instead of a copy.

    Returns
    -------
    (n, k) ndarray of float64
        The sign-fixed vectors: ``vectors`` itself with ``in_place``, else a
        new array.  A zero column is left as it is.

    Examples
    --------
    >>> fix_signs(np.array([[1.0, -3.0], [-2.0, 3.0]]))   # column 1: a tie, the first entry decides
    array([[-1.,  3.],
           [ 2., -3.]])
    """
    V = vectors if in_place else np.array(vectors, dtype=np.float64, copy=True)
    if V.size == 0:
        return V
    # the largest magnitude is the largest entry or minus the smallest (no |V| temporary: V may be large)
    for chunk in column_chunks(V.shape[1]):
        W = V[:, chunk]
        cols = np.arange(W.shape[1])
        hi, lo = W.argmax(axis=0), W.argmin(axis=0)
        top, bottom = W[hi, cols], W[lo, cols]
        negative = (-bottom > top) | ((-bottom == top) & (lo < hi))
        signs = np.where(negative, np.sign(bottom), np.sign(top))
        signs[signs == 0] = 1.0
        W *= signs
    return V


def _json_float(value: float | None) -> float | None:
    """A float for JSON: NaN and infinities (not JSON) become None."""
    return None if value is None or not math.isfinite(value) else float(value)


@dataclass(frozen=True)
class SolverInfo:
    """How :func:`~spmorph.spectral.eigs` computed a :class:`Spectrum` (a frozen record).

    Attributes
    ----------
    solver : str
        The backend that produced the eigenpairs (of the largest component when
        the operator has several): ``"block"``, ``"arpack"``, ``"lobpcg"`` or
        ``"dense"``; ``""`` when unknown.
    factorization : str
        The factorization of ``L − σM`` it used: ``"cholmod (cholespy)"``,
        ``"cholmod (scikit-sparse)"``, ``"superlu (COLAMD)"``, or
        ``"none (LAPACK)"`` / ``"none (pyamg preconditioner)"``.
    k : int
        Eigenpairs computed.
    sigma : float or None
        The shift of shift-invert (None for the dense solver and LOBPCG).
    tol : float or None
        The convergence tolerance asked for (None for the dense solver).
    max_backward_error : float
        The largest normwise backward error of the pairs (see
        :func:`~spmorph.spectral.solvers.backward_errors`); NaN when unknown.
    seconds : float
        Wall time of the whole solve; NaN when unknown.
    deflation_rounds : int
        Deflated checks for missed copies of degenerate eigenvalues.
    solves, restarts, block : int or None
        The block and band solvers' solves with the factor, thick restarts
        and block size (None for the other solvers).
    bands : int or None
        The band solver's bands, one certified shift each (None for the others).
    components : int
        Connected components of the operator's graph; each was solved on its own.
    fallbacks : tuple of str
        What failed, in order, before the attempt that succeeded.

    Examples
    --------
    >>> info = SolverInfo(solver="dense", factorization="none (LAPACK)", k=4, max_backward_error=1e-16)
    >>> SolverInfo.from_dict(info.to_dict()) == info
    True
    """

    solver: str = ""
    factorization: str = ""
    k: int = 0
    sigma: float | None = None
    tol: float | None = None
    max_backward_error: float = math.nan
    seconds: float = math.nan
    deflation_rounds: int = 0
    solves: int | None = None
    restarts: int | None = None
    block: int | None = None
    bands: int | None = None
    components: int = 1
    fallbacks: tuple[str, ...] = ()

    def __post_init__(self) -> None:
        checked = _checked_solver_fields({f.name: getattr(self, f.name) for f in fields(self)})
        for name, value in checked.items():
            object.__setattr__(self, name, value)

    def to_dict(self) -> dict[str, object]:
        """The record as JSON-serializable values (NaN and infinities as None, fallbacks as a list).

        Returns
        -------
        dict of str to object
            One entry per field, keyed by the field's name.
        """
        d: dict[str, object] = {f.name: getattr(self, f.name) for f in fields(self)}
        for name in ("sigma", "tol", "max_backward_error", "seconds"):
            d[name] = _json_float(d[name])  # type: ignore[arg-type]
        d["fallbacks"] = list(self.fallbacks)
        return d

    @classmethod
    def from_dict(cls, data: Mapping[str, object]) -> SolverInfo:
        """The record from :meth:`to_dict`'s output (older files' ``max_residual`` is read too).

        Keys it does not know are ignored; a missing key takes the field's default.

        Parameters
        ----------
        data : mapping of str to object
            Field names to values, as :meth:`to_dict` writes them (None for a
            NaN float).

        Returns
        -------
        SolverInfo

        Raises
        ------
        OptionError
            When ``data`` is not a mapping or a known key has a value of the
            wrong type or range (the message names it).
        """
        if not isinstance(data, Mapping):
            raise OptionError(f"solver information must be a mapping; got {type(data).__name__}")
        values = {f.name: data[f.name] for f in fields(cls) if f.name in data}
        if "max_backward_error" not in values and "max_residual" in data:
            values["max_backward_error"] = data["max_residual"]
        for name in ("max_backward_error", "seconds"):
            if values.get(name, 0.0) is None:
                values[name] = math.nan
        return cls(**values)  # type: ignore[arg-type]

    def summary(self) -> str:
        """One line: solver, factorization, time and backward error.

        Returns
        -------
        str
            For example ``"block, cholmod (cholespy), 0.12 s, backward error 3.1e-15"``; the time and
            backward error are left out when unknown, the component count when there is one.
        """
        parts = [self.solver or "unknown solver", self.factorization or "unknown factorization"]
        if math.isfinite(self.seconds):
            parts.append(f"{self.seconds:.2f} s")
        if math.isfinite(self.max_backward_error):
            parts.append(f"backward error {self.max_backward_error:.1e}")
        if self.components > 1:
            parts.append(f"{self.components} components")
        return ", ".join(parts)


def _checked_solver_fields(values: dict[str, object]) -> dict[str, object]:
    """The fields of a :class:`SolverInfo`, type-checked (an :class:`OptionError` names a bad one)."""

    def bad(name: str, wanted: str) -> OptionError:
        return OptionError(f"solver information: {name} must be {wanted}; got {values[name]!r}")

    out = dict(values)
    for name in ("solver", "factorization"):
        if not isinstance(values[name], str):
            raise bad(name, "a string")
    for name, minimum, optional in (("k", 0, False), ("deflation_rounds", 0, False), ("components", 1, False),
                                    ("solves", 0, True), ("restarts", 0, True), ("block", 1, True),
                                    ("bands", 1, True)):
        v = values[name]
        if v is None and optional:
            continue
        try:
            out[name] = check_integer(name, v, minimum=minimum)
        except OptionError:
            raise bad(name, f"an integer >= {minimum}" + (" or None" if optional else "")) from None
    for name, optional in (("sigma", True), ("tol", True), ("max_backward_error", False), ("seconds", False)):
        v = values[name]
        if v is None and optional:
            continue
        if isinstance(v, bool) or not isinstance(v, Real):
            raise bad(name, "a number" + (" or None" if optional else ""))
        out[name] = float(v)
    fallbacks = values["fallbacks"]
    if isinstance(fallbacks, str) or not isinstance(fallbacks, list | tuple) or not all(
        isinstance(f, str) for f in fallbacks
    ):
        raise bad("fallbacks", "a list of strings")
    out["fallbacks"] = tuple(fallbacks)
    return out


@dataclass(frozen=True, eq=False)
class Spectrum:
    """The ``k`` smallest eigenpairs of ``L φ = λ M φ``.

    Parameters
    ----------
    eigenvalues : (k,) ndarray of float64
        Ascending; non-negative up to round-off.
    eigenvectors : (n, k) ndarray of float64
        **M-orthonormal**: ``Φᵀ M Φ = I`` (not Euclidean-orthonormal unless
        ``M = I``); each column has a deterministic sign (its largest-magnitude
        entry is positive).
    mass : (n, n) sparse, optional
        The mass matrix ``M``, needed for transforms and saved with the spectrum.
    operator : str
        The method that built the operator (e.g. ``"cotan"``).
    parameters : mapping
        The operator's options.
    solver : SolverInfo, optional
        How the eigenpairs were computed (solver, factorization, shift,
        tolerance, backward error, time); a mapping is read with
        :meth:`SolverInfo.from_dict`.  None for a spectrum built by hand.
    n_vertices : int, optional
        How many leading rows of the eigenvectors are mesh vertices when the
        operator has more unknowns (higher-order finite elements); ``None``:
        all of them.  :meth:`vertex_values` uses it.

    Examples
    --------
    >>> import spmorph
    >>> spec = spmorph.eigs(spmorph.laplacian(spmorph.shapes.icosphere(3)), k=4)
    >>> np.round(spec.eigenvalues, 1) + 0.0
    array([0., 2., 2., 2.])
    >>> [g.tolist() for g in spec.eigenspaces()]
    [[0], [1, 2, 3]]
    """

    eigenvalues: FloatArray
    eigenvectors: FloatArray
    mass: sp.csr_array | None = None
    operator: str = ""
    parameters: Mapping[str, object] = field(default_factory=dict)
    solver: SolverInfo | None = None
    n_vertices: int | None = None

    def __post_init__(self) -> None:
        lam = np.array(self.eigenvalues, dtype=np.float64).ravel()
        phi = np.array(self.eigenvectors, dtype=np.float64, order="C")
        if phi.ndim != 2 or phi.shape[1] != lam.size:
            raise ArrayShapeError(f"eigenvectors must have shape (n, {lam.size}); got {phi.shape}")
        if np.any(np.diff(lam) < 0):
            raise ArrayShapeError("eigenvalues must be sorted ascending")
        for a in (lam, phi):
            a.flags.writeable = False
        object.__setattr__(self, "eigenvalues", lam)
        object.__setattr__(self, "eigenvectors", phi)
        if self.mass is not None:
            M = sp.csr_array(self.mass, dtype=np.float64)
            if M.shape != (phi.shape[0], phi.shape[0]):
                raise ArrayShapeError(f"mass must be ({phi.shape[0]}, {phi.shape[0]}); got {M.shape}")
            object.__setattr__(self, "mass", M)
        object.__setattr__(self, "parameters", MappingProxyType(dict(self.parameters)))
        if isinstance(self.solver, Mapping):
            object.__setattr__(self, "solver", SolverInfo.from_dict(self.solver))
        elif self.solver is not None and not isinstance(self.solver, SolverInfo):
            raise OptionError(f"solver must be a SolverInfo or None; got {type(self.solver).__name__}")
        if self.n_vertices is not None:
            try:
                nv = check_integer("n_vertices", self.n_vertices, minimum=1, maximum=phi.shape[0])
            except OptionError:  # a count that does not fit the eigenvectors is a shape error
                raise ArrayShapeError(
                    f"n_vertices must lie in 1..{phi.shape[0]} (an integer, or None); got {self.n_vertices!r}"
                ) from None
            object.__setattr__(self, "n_vertices", nv)

    def __len__(self) -> int:
        return int(self.eigenvalues.size)

    def __repr__(self) -> str:
        return f"Spectrum(k={len(self)}, n={self.n}, operator={self.operator!r})"

    @property
    def n(self) -> int:
        """Rows of the eigenvectors: the operator's unknowns (vertices, or FEM nodes)."""
        return int(self.eigenvectors.shape[0])

    @property
    def k(self) -> int:
        """Eigenpairs held."""
        return len(self)

    def vertex_values(self) -> FloatArray:
        """``(n_vertices, k)``: the eigenvectors at the mesh vertices (read-only).

        For operators with one unknown per vertex this is :attr:`eigenvectors`;
        for higher-order finite elements it drops the edge and face nodes
        (their values interpolate between the vertices).  Renders,
        viewers and per-vertex descriptors use it.

        Returns
        -------
        (n_vertices, k) ndarray of float64
            A read-only view of the leading rows of :attr:`eigenvectors`.
        """
        return self.eigenvectors if self.n_vertices is None else self.eigenvectors[: self.n_vertices]

    @cached_property
    def nonzero(self) -> np.ndarray:
        """(k,) bool: eigenvalues above ``1e-8 · max |λ|`` (zero ones: one per component, Neumann)."""
        lam = self.eigenvalues
        mask = lam > 1e-8 * max(float(np.max(np.abs(lam), initial=0.0)), 1e-300)
        mask.flags.writeable = False
        return mask

    @cached_property
    def total_mass(self) -> float:
        """``1ᵀ M 1``: the area for geometric operators, ``n`` for ``M = I``."""
        if self.mass is None:
            raise OptionError("this Spectrum has no mass matrix; pass mass= when building it")
        return float(self.mass.sum())

    def eigenspaces(self, *, rtol: float = 1e-3) -> list[IntArray]:
        """Index groups of (near-)degenerate eigenvalues (see :func:`group_eigenvalues`).

        Parameters
        ----------
        rtol : float, default 1e-3
            The largest gap between neighbours of one group, relative to the
            larger magnitude of the two.

        Returns
        -------
        list of (g,) ndarray of int
            The index groups, ascending, covering ``0..k-1`` once each.
        """
        return group_eigenvalues(self.eigenvalues, rtol=rtol)

    def normalized(self, normalization: Normalization = "mass") -> FloatArray:
        """Eigenvalues scaled for comparing shapes of different size or resolution.

        Parameters
        ----------
        normalization : {"mass", "area", "first", "none"}
            ``"mass"`` (also ``"area"``): ``λ · 1ᵀM1`` (Dyer et al. 2007; the
            area for geometric operators — Reuter's Shape-DNA normalization —
            and the vertex count for Kirchhoff); ``"first"``: ``λ / λ_1`` with
            the first non-zero eigenvalue; ``"none"``: unchanged.  The same
            word and values as ``shape_dna(normalization=...)``, the plots'
            ``normalization=`` and ``spmorph spectrum --normalization``.

        Returns
        -------
        (k,) ndarray of float64
            The scaled eigenvalues (a new array).

        Raises
        ------
        OptionError
            When ``normalization`` is not one of the choices, when ``"mass"``
            is asked of a spectrum without a mass matrix, or when ``"first"``
            finds no non-zero eigenvalue.
        """
        check_choice("normalization", normalization, NORMALIZATIONS)
        if normalization in ("mass", "area"):
            return self.eigenvalues * self.total_mass
        if normalization == "first":
            nz = self.eigenvalues[self.nonzero]
            if nz.size == 0:
                raise OptionError("no non-zero eigenvalue to normalize by")
            return self.eigenvalues / nz[0]
        return self.eigenvalues.copy()

    # -- manifold harmonics ---------------------------------------------------
    def coefficients(self, signal: FloatArray) -> FloatArray:
        """Spectral coefficients ``X̂ = Φᵀ M X`` of a vertex signal ``(n,)`` or ``(n, d)``.

        Parameters
        ----------
        signal : (n,) or (n, d) array of float
            Values at the operator's unknowns (``d`` channels).

        Returns
        -------
        (k,) or (k, d) ndarray of float64
            One coefficient per eigenpair (and channel).

        Raises
        ------
        ArrayShapeError
            When ``signal`` does not have ``n`` rows.
        OptionError
            When the spectrum has no mass matrix.

        References
        ----------
        G. Taubin, "A signal processing approach to fair surface design", 1995;
        B. Vallet and B. Lévy, "Spectral geometry processing with manifold
        harmonics", Computer Graphics Forum, 2008.
        """
        X = np.asarray(signal, dtype=np.float64)
        if X.shape[0] != self.n:
            raise ArrayShapeError(f"signal must have {self.n} rows; got shape {X.shape}")
        if self.mass is None:
            raise OptionError("this Spectrum has no mass matrix; coefficients need M")
        return self.eigenvectors.T @ (self.mass @ X)

    def reconstruct(self, coefficients: FloatArray, k: int | None = None) -> FloatArray:
        """``Σ_{i<k} X̂_i φ_i``: the signal from its first ``k`` modes (all by default).

        Parameters
        ----------
        coefficients : (k', ) or (k', d) array of float
            Spectral coefficients, as :meth:`coefficients` returns them (at
            least ``k`` rows).
        k : int, optional
            Modes to sum; None: all of the spectrum's.

        Returns
        -------
        (n,) or (n, d) ndarray of float64
            The reconstructed signal.

        Raises
        ------
        OptionError
            When ``k`` is outside ``0..min(self.k, len(coefficients))``.
        """
        C = np.asarray(coefficients, dtype=np.float64)
        k = self.k if k is None else int(k)
        if not 0 <= k <= self.k or C.shape[0] < k:
            raise OptionError(f"k must lie in 0..{min(self.k, C.shape[0])}; got {k}")
        return self.eigenvectors[:, :k] @ C[:k]

    def filter(self, signal: FloatArray, k: int) -> FloatArray:
        """Low-pass: project a signal onto the first ``k`` modes.

        Parameters
        ----------
        signal : (n,) or (n, d) array of float
            Values at the operator's unknowns.
        k : int
            Modes kept, ``0..self.k``.

        Returns
        -------
        (n,) or (n, d) ndarray of float64
            The M-orthogonal projection of ``signal`` onto the span of the
            first ``k`` eigenvectors.

        Raises
        ------
        ArrayShapeError, OptionError
            As :meth:`coefficients` and :meth:`reconstruct`.
        """
        return self.reconstruct(self.coefficients(signal), k)

    # -- files ----------------------------------------------------------------
    def save(self, path: str | os.PathLike[str], *, overwrite: bool = True) -> Path:
        """Write to ``.npz`` (atomically; metadata as JSON, no pickles).

        Parameters
        ----------
        path : str or os.PathLike
            The file; ``.npz`` is appended when it has another suffix (or none).
        overwrite : bool, default True
            Replace an existing file; False raises instead (see
            :func:`spmorph._files.atomic_output`).

        Returns
        -------
        pathlib.Path
            The path written.
        """
        path = Path(path)
        if path.suffix != ".npz":
            path = path.with_suffix(path.suffix + ".npz") if path.suffix else path.with_suffix(".npz")
        meta = {
            "format_version": FORMAT_VERSION,
            "operator": self.operator,
            "parameters": dict(self.parameters),
            "solver": None if self.solver is None else self.solver.to_dict(),
            "n_vertices": self.n_vertices,
        }
        arrays: dict[str, np.ndarray] = {
            "eigenvalues": self.eigenvalues,
            "eigenvectors": self.eigenvectors,
            "meta": np.array(json.dumps(meta, default=str)),
        }
        if self.mass is not None:
            arrays.update(mass_data=self.mass.data, mass_indices=self.mass.indices,
                          mass_indptr=self.mass.indptr)
        with atomic_output(path, overwrite=overwrite) as tmp, open(tmp, "wb") as f:
            # mypy matches a **dict against every keyword of savez, its allow_pickle: bool too
            np.savez(f, **arrays)  # type: ignore[arg-type]
        return path

    @classmethod
    def load(cls, path: str | os.PathLike[str]) -> Spectrum:
        """Read a spectrum written by :meth:`save` (never unpickles).

        Every array's dtype, shape and size (from the archive's directory and
        each array's header, before anything is decompressed), every index of
        the mass matrix and every metadata field is checked first.

        Parameters
        ----------
        path : str or os.PathLike
            The ``.npz`` file.

        Returns
        -------
        Spectrum

        Raises
        ------
        FormatError
            Naming the file and what is wrong with it: not a spectrum file, a
            missing or malformed array or field, an index out of range, or
            arrays larger than the memory limit (``SPMORPH_MAX_BYTES``).
        """
        path = Path(path)
        if not path.exists():
            raise FormatError(str(path), "no such file")
        if not path.is_file():
            raise FormatError(str(path), "not a regular file")
        arrays = _read_spectrum_arrays(path)
        meta = _read_meta(path, arrays.pop("meta"))
        lam, phi = arrays["eigenvalues"], arrays["eigenvectors"]
        if lam.ndim != 1 or phi.ndim != 2 or phi.shape[1] != lam.size:
            raise FormatError(str(path), f"eigenvalues {lam.shape} and eigenvectors {phi.shape} do not "
                                         "match: want (k,) and (n, k)")
        for name in ("eigenvalues", "eigenvectors"):
            if not np.isfinite(arrays[name]).all():
                raise FormatError(str(path), f"{name} contain NaN or infinity")
        mass = _read_mass(path, arrays, phi.shape[0]) if "mass_data" in arrays else None
        try:
            solver = None if meta["solver"] is None else SolverInfo.from_dict(meta["solver"])  # type: ignore[arg-type]
            return cls(lam, phi, mass, meta["operator"], meta["parameters"], solver,  # type: ignore[arg-type]
                       meta["n_vertices"])  # type: ignore[arg-type]
        except (ArrayShapeError, OptionError) as exc:
            raise FormatError(str(path), str(exc)) from None


#: The arrays of a spectrum file: name -> the dtype kinds accepted ("f" float, "iu" integer, "U" text).
_MEMBERS = {"eigenvalues": "f", "eigenvectors": "f", "meta": "U", "mass_data": "f", "mass_indices": "iu",
            "mass_indptr": "iu"}
_MASS_MEMBERS = ("mass_data", "mass_indices", "mass_indptr")


def _read_spectrum_arrays(path: Path) -> dict[str, np.ndarray]:
    """The arrays of a spectrum ``.npz``, each checked against the archive's directory before it is read."""
    try:
        with zipfile.ZipFile(path) as z:
            members = {info.filename: info for info in z.infolist()}
            present = {name for name in _MEMBERS if f"{name}.npy" in members}
            missing = sorted({"eigenvalues", "eigenvectors", "meta"} - present)
            if missing:
                raise FormatError(str(path), f"not a spmorph spectrum file (no {', '.join(missing)})")
            if present & set(_MASS_MEMBERS) and not set(_MASS_MEMBERS) <= present:
                raise FormatError(str(path), "the mass matrix needs mass_data, mass_indices and mass_indptr")
            total = sum(members[f"{name}.npy"].file_size for name in present)
            if total > max_bytes():
                raise FormatError(str(path), f"its arrays would need {format_bytes(total)} of memory, more "
                                             f"than the limit of {format_bytes(max_bytes())} (set "
                                             "SPMORPH_MAX_BYTES to raise it)")
            return {name: _read_member(path, z, members[f"{name}.npy"], _MEMBERS[name]) for name in present}
    except zipfile.BadZipFile as exc:
        raise FormatError(str(path),
                          f"not a spmorph spectrum file (not a valid .npz archive: {exc})") from None
    except (OSError, EOFError, ValueError) as exc:
        if isinstance(exc, FormatError):
            raise
        raise FormatError(str(path), f"not a spmorph spectrum file ({exc})") from None


def _read_member(path: Path, z: zipfile.ZipFile, info: zipfile.ZipInfo, kinds: str) -> np.ndarray:
    """One ``.npy`` member: its header's dtype and shape must match the size the directory gives."""
    name = info.filename.removesuffix(".npy")
    fmt = np.lib.format
    with z.open(info) as f:
        version = fmt.read_magic(f)
        if version not in ((1, 0), (2, 0)):
            raise FormatError(str(path), f"{name}: unsupported .npy version {version}")
        read_header = fmt.read_array_header_1_0 if version == (1, 0) else fmt.read_array_header_2_0
        shape, fortran, dtype = read_header(f)
        if any(d < 0 for d in shape):
            raise FormatError(str(path), f"{name}: negative dimension in shape {shape}")
        if dtype.kind not in kinds or dtype.hasobject:
            raise FormatError(str(path), f"{name}: dtype {dtype} is not allowed here")
        nbytes = math.prod(shape) * dtype.itemsize
        if f.tell() + nbytes != info.file_size:
            raise FormatError(str(path), f"{name}: its header declares {format_bytes(nbytes)} of data "
                                         f"({shape} {dtype}) but the archive holds "
                                         f"{format_bytes(info.file_size - f.tell())}")
        data = f.read(nbytes)
    array = np.frombuffer(data, dtype=dtype).reshape(shape, order="F" if fortran else "C")
    return array.astype(np.float64) if kinds == "f" else array


def _read_meta(path: Path, meta: np.ndarray) -> dict[str, object]:
    """The JSON metadata, with every field's type checked."""
    if meta.ndim != 0:
        raise FormatError(str(path), f"meta must be one string; got an array of shape {meta.shape}")
    try:
        data = json.loads(str(meta))
    except (json.JSONDecodeError, RecursionError) as exc:
        raise FormatError(str(path), f"meta is not valid JSON ({exc})") from None
    if not isinstance(data, dict):
        raise FormatError(str(path), f"meta must be a JSON object; got {type(data).__name__}")
    if data.get("format_version") != FORMAT_VERSION or isinstance(data.get("format_version"), bool):
        raise FormatError(str(path), f"unsupported spectrum format version {data.get('format_version')!r}")
    out = {"operator": data.get("operator", ""), "parameters": data.get("parameters", {}),
           "solver": data.get("solver"), "n_vertices": data.get("n_vertices")}
    if not isinstance(out["operator"], str):
        raise FormatError(str(path), f"meta: operator must be a string; got {out['operator']!r}")
    if not isinstance(out["parameters"], dict):
        raise FormatError(str(path), f"meta: parameters must be a JSON object; got {out['parameters']!r}")
    if out["solver"] is not None and not isinstance(out["solver"], dict):
        raise FormatError(str(path), f"meta: solver must be a JSON object; got {out['solver']!r}")
    nv = out["n_vertices"]
    if nv is not None:
        try:
            check_integer("n_vertices", nv)
        except OptionError:
            raise FormatError(str(path), f"meta: n_vertices must be an integer or null; got {nv!r}") from None
    return out


def _read_mass(path: Path, arrays: dict[str, np.ndarray], n: int) -> sp.csr_array:
    """The CSR mass matrix, with every index checked (scipy trusts them, and a bad one crashes products)."""
    data, indices, indptr = (arrays[name] for name in _MASS_MEMBERS)
    if data.ndim != 1 or indices.ndim != 1 or indptr.ndim != 1:
        raise FormatError(str(path), "mass_data, mass_indices and mass_indptr must be one-dimensional")
    if indptr.size != n + 1:
        raise FormatError(str(path), f"mass_indptr must have n + 1 = {n + 1} entries; got {indptr.size}")
    nnz = data.size
    if indices.size != nnz:
        raise FormatError(str(path), f"mass_indices has {indices.size} entries but mass_data {nnz}")
    ptr = indptr.astype(np.int64)
    if ptr[0] != 0 or ptr[-1] != nnz or np.any(np.diff(ptr) < 0):
        raise FormatError(str(path), f"mass_indptr must rise from 0 to {nnz}")
    if nnz and (indices.min() < 0 or indices.max() >= n):
        bad = np.flatnonzero((indices < 0) | (indices >= n))
        raise FormatError(str(path), f"mass_indices: {bad.size} entries outside 0..{n - 1} "
                                     f"(first at position {int(bad[0])}: {int(indices[bad[0]])})")
    if not np.isfinite(data).all():
        raise FormatError(str(path), "mass_data contains NaN or infinity")
    return sp.csr_array((data, indices.astype(np.int64), ptr), shape=(n, n))
