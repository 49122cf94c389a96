"""SolverInfo, and Spectrum files: round trips, and every kind of damaged or hostile spectrum.npz."""

from __future__ import annotations

import dataclasses
import io
import json
import math
import zipfile

import numpy as np
import pytest

import spmorph
from spmorph import errors, shapes
from spmorph.spectral import SolverInfo, Spectrum
from spmorph.spectral.factorizations import resolve


@pytest.fixture(scope="module")
def spectrum() -> Spectrum:
    return spmorph.eigs(spmorph.laplacian(shapes.icosphere(3)), k=8)


# --------------------------------------------------------------------------- SolverInfo
def test_solver_info_records_the_solve(spectrum):
    info = spectrum.solver
    assert isinstance(info, SolverInfo)
    assert (info.solver, info.k, info.components, info.block) == ("block", 8, 1, 6)
    assert info.factorization == resolve("auto").label and info.sigma < 0 and info.tol == 1e-12
    assert info.max_backward_error < 1e-12 and info.seconds > 0 and info.fallbacks == ()
    assert info.solves > 0 and info.restarts >= 0
    with pytest.raises(dataclasses.FrozenInstanceError):
        info.solver = "arpack"  # type: ignore[misc]
    assert f"block, {resolve('auto').label}" in info.summary()


def test_solver_info_is_json_and_round_trips(spectrum):
    d = spectrum.solver.to_dict()
    text = json.dumps(d, allow_nan=False)  # strict JSON: no NaN, tuples as lists
    assert SolverInfo.from_dict(json.loads(text)) == spectrum.solver
    blank = SolverInfo()
    assert blank.to_dict()["max_backward_error"] is None and SolverInfo.from_dict(blank.to_dict()) == blank
    assert math.isnan(SolverInfo.from_dict(blank.to_dict()).seconds)
    # files written before SolverInfo named the backward error max_residual
    assert SolverInfo.from_dict({"solver": "arpack", "max_residual": 1e-15}).max_backward_error == 1e-15


@pytest.mark.parametrize(("field", "value"), [("k", "3"), ("k", -1), ("k", True), ("sigma", "low"),
                                              ("fallbacks", "one"), ("fallbacks", [1]), ("solver", 3),
                                              ("components", 0), ("seconds", None)])
def test_solver_info_fields_are_typed(field, value):
    with pytest.raises(errors.OptionError, match=f"solver information: {field} must be"):
        SolverInfo(**{field: value})


def test_spectrum_takes_solver_info_a_mapping_or_none(spectrum):
    same = Spectrum(spectrum.eigenvalues, spectrum.eigenvectors, solver=spectrum.solver.to_dict())
    assert same.solver == spectrum.solver
    assert Spectrum(spectrum.eigenvalues, spectrum.eigenvectors).solver is None
    with pytest.raises(errors.OptionError, match="solver must be a SolverInfo"):
        Spectrum(spectrum.eigenvalues, spectrum.eigenvectors, solver="block")  # type: ignore[arg-type]


# --------------------------------------------------------------------------- files
def test_save_and_load_round_trip_the_solver_info(tmp_path, spectrum):
    back = Spectrum.load(spectrum.save(tmp_path / "s.npz"))
    assert back.solver == spectrum.solver
    np.testing.assert_array_equal(back.eigenvectors, spectrum.eigenvectors)
    bare = Spectrum(spectrum.eigenvalues, spectrum.eigenvectors)
    assert Spectrum.load(bare.save(tmp_path / "bare.npz")).solver is None


def _members(spectrum: Spectrum) -> dict[str, np.ndarray]:
    meta = {"format_version": 1, "operator": "cotan", "parameters": {}, "solver": spectrum.solver.to_dict()}
    M = spectrum.mass
    return {"eigenvalues": spectrum.eigenvalues, "eigenvectors": spectrum.eigenvectors,
            "meta": np.array(json.dumps(meta)), "mass_data": M.data, "mass_indices": M.indices,
            "mass_indptr": M.indptr}


def _write(path, arrays: dict[str, object]) -> None:  # noqa: ANN001
    np.savez(path, **arrays)


def _meta(spectrum: Spectrum, **changes: object) -> np.ndarray:
    meta = {"format_version": 1, "operator": "cotan", "parameters": {}, "solver": spectrum.solver.to_dict()}
    meta.update(changes)
    return np.array(json.dumps(meta))


def _damaged(spectrum: Spectrum, name: str):  # noqa: ANN202
    a = _members(spectrum)
    n = spectrum.n
    if name == "index_out_of_range":  # the next coefficients() read past the vector: a segfault before
        idx = a["mass_indices"].copy()
        idx[5] = 10**6
        a["mass_indices"] = idx
    elif name == "negative_index":
        idx = a["mass_indices"].copy()
        idx[0] = -3
        a["mass_indices"] = idx
    elif name == "indptr_too_short":
        a["mass_indptr"] = a["mass_indptr"][:-2]
    elif name == "indptr_not_rising":
        ptr = a["mass_indptr"].copy()
        ptr[4] = ptr[3] - 1
        a["mass_indptr"] = ptr
    elif name == "indptr_past_the_end":
        ptr = a["mass_indptr"].copy()
        ptr[-1] += 7
        a["mass_indptr"] = ptr
    elif name == "mass_partly_missing":
        del a["mass_indptr"]
    elif name == "nan_mass":
        d = a["mass_data"].copy()
        d[2] = np.nan
        a["mass_data"] = d
    elif name == "float_indices":
        a["mass_indices"] = a["mass_indices"].astype(float)
    elif name == "object_eigenvalues":
        a["eigenvalues"] = np.array([object()] * spectrum.k)
    elif name == "text_eigenvectors":
        a["eigenvectors"] = np.array(["x"] * n)
    elif name == "eigenvectors_wrong_shape":
        a["eigenvectors"] = spectrum.eigenvectors[:, :3]
    elif name == "nan_eigenvalue":
        lam = spectrum.eigenvalues.copy()
        lam[2] = np.nan
        a["eigenvalues"] = lam
    elif name == "unsorted":
        a["eigenvalues"] = spectrum.eigenvalues[::-1].copy()
    elif name == "no_eigenvectors":
        del a["eigenvectors"]
    elif name == "meta_not_json":
        a["meta"] = np.array("{not json")
    elif name == "meta_a_list":
        a["meta"] = np.array("[1, 2]")
    elif name == "meta_array":
        a["meta"] = np.array(["{}", "{}"])
    elif name == "meta_number":
        a["meta"] = np.array(3.0)
    elif name == "wrong_version":
        a["meta"] = _meta(spectrum, format_version=99)
    elif name == "operator_not_text":
        a["meta"] = _meta(spectrum, operator=[1])
    elif name == "parameters_not_object":
        a["meta"] = _meta(spectrum, parameters="mass=fem")
    elif name == "solver_field_wrong":
        a["meta"] = _meta(spectrum, solver={**spectrum.solver.to_dict(), "k": "eight"})
    elif name == "solver_not_object":
        a["meta"] = _meta(spectrum, solver="block")
    else:
        raise AssertionError(name)
    return a


DAMAGE = {
    "index_out_of_range": "mass_indices: 1 entries outside 0..641", "negative_index": "outside 0..641",
    "indptr_too_short": "n + 1 = 643 entries", "indptr_not_rising": "must rise from 0",
    "indptr_past_the_end": "must rise from 0",
    "mass_partly_missing": "needs mass_data, mass_indices and mass_indptr",
    "nan_mass": "mass_data contains NaN", "float_indices": "mass_indices: dtype float64 is not allowed",
    "object_eigenvalues": "eigenvalues: dtype object is not allowed",
    "text_eigenvectors": "eigenvectors: dtype <U1 is not allowed",
    "eigenvectors_wrong_shape": "do not match", "nan_eigenvalue": "eigenvalues contain NaN",
    "unsorted": "sorted ascending", "no_eigenvectors": "no eigenvectors",
    "meta_not_json": "meta is not valid JSON", "meta_a_list": "meta must be a JSON object",
    "meta_array": "meta must be one string", "meta_number": "meta: dtype float64 is not allowed",
    "wrong_version": "unsupported spectrum format version 99",
    "operator_not_text": "operator must be a string",
    "parameters_not_object": "parameters must be a JSON object",
    "solver_field_wrong": "solver information: k must be",
    "solver_not_object": "solver must be a JSON object",
}


@pytest.mark.parametrize("name", sorted(DAMAGE))
def test_damaged_files_give_one_line_format_errors(tmp_path, spectrum, name):
    path = tmp_path / f"{name}.npz"
    arrays = _damaged(spectrum, name)
    if name == "object_eigenvalues":  # np.savez would pickle it: write the member by hand
        with zipfile.ZipFile(path, "w") as z:
            for key, value in arrays.items():
                buf = io.BytesIO()
                np.lib.format.write_array(buf, np.asarray(value), allow_pickle=True)
                z.writestr(f"{key}.npy", buf.getvalue())
    else:
        _write(path, arrays)
    with pytest.raises(errors.FormatError) as exc:
        Spectrum.load(path)
    message = str(exc.value)
    assert message.startswith(str(path)) and DAMAGE[name] in message and "\n" not in message, message


def test_a_header_that_claims_more_data_than_the_file_holds_is_refused(tmp_path, spectrum):
    # a forged header declaring 10¹² doubles: numpy would allocate them before reading
    path = tmp_path / "forged.npz"
    with zipfile.ZipFile(path, "w") as z:
        for key, value in _members(spectrum).items():
            buf = io.BytesIO()
            if key == "eigenvectors":
                np.lib.format.write_array_header_1_0(buf, {"descr": "<f8", "fortran_order": False,
                                                           "shape": (10**6, 10**6)})
                buf.write(np.asarray(value).tobytes())
            else:
                np.lib.format.write_array(buf, np.asarray(value))
            z.writestr(f"{key}.npy", buf.getvalue())
    declared = r"its header declares 7.3 TiB of data \(\(1000000, 1000000\) float64\)"  # 8e12 B
    with pytest.raises(errors.FormatError, match=declared + " but the archive holds"):
        Spectrum.load(path)


@pytest.mark.slow
def test_a_compressed_bomb_is_refused_from_the_zip_directory(tmp_path, spectrum, monkeypatch):
    # 72 MB of zeros compress to ~70 KB; the directory's uncompressed sizes are checked before reading
    path = tmp_path / "bomb.npz"
    arrays = _members(spectrum)
    arrays["eigenvectors"] = np.zeros((8 * 10**6 // 8, 8))
    arrays["eigenvalues"] = np.zeros(8)
    arrays["mass_indptr"] = np.zeros(10**6 + 1, dtype=np.int64)
    np.savez_compressed(path, **arrays)
    assert path.stat().st_size < 2 * 10**6
    monkeypatch.setenv("SPMORPH_MAX_BYTES", str(32 * 10**6))
    # 64e6 B of eigenvectors + 8e6 B of indptr + ~40 KB of the rest = 68.7 MiB; the limit 32e6 B = 30.5 MiB
    with pytest.raises(errors.FormatError,
                       match=r"would need 68.7 MiB of memory, more than the limit of 30.5 MiB"):
        Spectrum.load(path)


def test_not_a_spectrum_file(tmp_path):
    (tmp_path / "junk.npz").write_bytes(b"PK\x03\x04 not really a zip")
    with pytest.raises(errors.FormatError, match="not a valid .npz archive"):
        Spectrum.load(tmp_path / "junk.npz")
    with pytest.raises(errors.FormatError, match="no such file"):
        Spectrum.load(tmp_path / "absent.npz")
    with pytest.raises(errors.FormatError, match="not a regular file"):
        Spectrum.load(tmp_path)
    np.savez(tmp_path / "other.npz", x=np.zeros(3))
    with pytest.raises(errors.FormatError, match="no eigenvalues, eigenvectors, meta"):
        Spectrum.load(tmp_path / "other.npz")


def test_a_loaded_spectrum_is_safe_to_use(tmp_path, spectrum):
    # what used to crash the interpreter: coefficients() of a spectrum whose mass indices were out of range
    back = Spectrum.load(spectrum.save(tmp_path / "ok.npz"))
    X = np.asarray(shapes.icosphere(3).vertices)
    np.testing.assert_allclose(back.coefficients(X), spectrum.coefficients(X), rtol=1e-12, atol=1e-14)
