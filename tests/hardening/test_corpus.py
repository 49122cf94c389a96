"""The bad-input corpus (issue 11) against every entry point, with each case's outcome written down.

Every case of :mod:`bad_inputs` goes through the ``TriMesh`` and
``PointCloud`` constructors, :func:`~spmorph.geometry.validate`,
:func:`~spmorph.geometry.clean`, every method of
:data:`spmorph.operators.METHODS` at its default options and at every
other value of every option (the registry's list),
:func:`spmorph.eigs`, :func:`spmorph.io.read` in every file format, and the
CLI commands that take a mesh (in-process, through ``spmorph.cli.main``).
:mod:`expectations` says what each must give: a correct result (checked
here: finite, symmetric, ...) or one specific ``SpmorphError`` subclass
naming the offending elements.  Never another exception, a NaN, or a
partial output file.
"""

from __future__ import annotations

import contextlib
import io
import json
import warnings
from pathlib import Path

import numpy as np
import pytest
import scipy.sparse as sp
from bad_inputs import CASE_NAMES, FILE_FORMATS, Malformed, case, malformed_files, writable, write_case
from expectations import (
    CLI_COMMANDS,
    CLOUD_OPERATORS,
    MALFORMED_OK,
    NA,
    OK,
    OPERATORS,
    OPTION_OUTCOMES,
    SYMMETRY_STUDY_CASES,
    Err,
    doc_tables,
    expected,
)

import spmorph
from laplace_contract import assert_operator
from spmorph.cli import main
from spmorph.errors import FormatError, MeshError, NonManifoldWarning, NotAFaceScanWarning, SpmorphError
from spmorph.geometry import PointCloud, TriMesh, clean, validate
from spmorph.geometry.validation import unreferenced_vertices
from spmorph.operators import METHODS, operator_info, operators

DOCS = Path(__file__).resolve().parents[2] / "docs" / "hardening.md"


def _check(outcome: object, run, *, check_ok=None) -> object:  # noqa: ANN001
    """Run ``run()``; assert it gives ``outcome`` (OK: ``check_ok(result)`` holds; Err: that error)."""
    assert outcome != NA
    if outcome == OK:
        result = run()
        if check_ok is not None:
            check_ok(result)
        return result
    assert isinstance(outcome, Err)
    with pytest.raises(SpmorphError) as info:
        run()
    _check_error(info.value, outcome)
    return None


def _check_error(exc: BaseException, want: Err) -> None:
    assert type(exc) is want.error, f"{type(exc).__name__} ({exc}) instead of {want.error.__name__}"
    message = str(exc)
    assert want.text in message, message
    assert "\n" not in message, "one-line messages"
    if isinstance(exc, MeshError):
        assert set(want.faces) <= set(exc.faces.tolist()), (exc.faces, message)
        assert set(want.vertices) <= set(exc.vertices.tolist()), (exc.vertices, message)
    if want.faces or want.vertices:  # the message names them too (the first few)
        first = (want.faces or want.vertices)[0]
        assert str(first) in message, message


def _mesh(name: str) -> TriMesh:
    c = case(name)
    return TriMesh(c.vertices, c.faces, colors=c.colors)


def _finite(*arrays: object) -> None:
    for a in arrays:
        data = a.data if sp.issparse(a) else np.asarray(a)
        assert np.isfinite(data).all()


def _buildable() -> list[str]:
    return [n for n in CASE_NAMES if expected(n, "mesh") == OK]


# --------------------------------------------------------------------------- in memory
@pytest.mark.parametrize("name", CASE_NAMES)
def test_constructors(name: str) -> None:
    c = case(name)
    mesh = _check(expected(name, "mesh"), lambda: TriMesh(c.vertices, c.faces, colors=c.colors))
    if mesh is not None:
        _finite(mesh.vertices, mesh.face_areas, mesh.edge_lengths)
        assert mesh.faces.min(initial=0) >= 0 and mesh.faces.max(initial=-1) < mesh.n_vertices
    _check(expected(name, "pointcloud"), lambda: PointCloud(c.vertices), check_ok=lambda p: _finite(p.points))


@pytest.mark.parametrize("name", _buildable())
def test_validate_and_clean(name: str) -> None:
    mesh = _mesh(name)
    _check(expected(name, "validate"), lambda: validate(mesh), check_ok=lambda m: m is mesh)

    def cleaned(result: tuple[TriMesh, object]) -> None:
        fixed, report = result
        _finite(fixed.vertices)
        assert fixed.n_faces == mesh.n_faces - report.dropped_degenerate - report.dropped_duplicates
        assert not (unreferenced_vertices(fixed).size)  # the default policy drops them

    _check(expected(name, "clean"), lambda: clean(mesh), check_ok=cleaned)
    # the repair policies make every case pass the checks they address
    fixed, _ = clean(mesh, merge_tolerance=0.0, degenerate="drop", duplicate_faces="drop")
    validate(fixed, checks=("repeated_vertex", "degenerate", "duplicate_faces", "unreferenced"))


def _laplacian(geometry: TriMesh | PointCloud, method: str, /, **options: object) -> object:
    """``spmorph.laplacian``, asserting its NonManifoldWarning: issued exactly when a manifold-only method is built
    on a mesh with edges of more than two faces (and never when the build fails)."""
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always", NonManifoldWarning)
        op = spmorph.laplacian(geometry, method, **options)
    non_manifold = isinstance(geometry, TriMesh) and bool((np.asarray(geometry.edge_face_counts) > 2).any())
    want = [NonManifoldWarning] if operator_info(method).manifold and non_manifold else []
    assert [w.category for w in caught] == want, [str(w.message) for w in caught]
    return op


def _operator_ok(geometry: TriMesh | PointCloud):  # noqa: ANN202
    n = geometry.n_vertices if isinstance(geometry, TriMesh) else geometry.n_points

    def check(op) -> None:  # noqa: ANN001
        assert_operator(op, n)  # the contract of tests/laplace_contract.py: symmetric, PSD, L·1 = 0, M > 0, ...
        x = np.asarray(geometry.vertices if isinstance(geometry, TriMesh) else geometry.points)
        if op.n != n:  # higher-order elements: vertices first, then edge and face nodes
            x = np.ones((op.n, 3))
        _finite(op.apply(x))

    return check


def test_operator_list_is_current() -> None:
    assert set(OPERATORS) <= set(METHODS), "an operator of the expectations is no longer registered"
    assert set(CLOUD_OPERATORS) == {i.method for i in operators() if PointCloud in i.geometry}


#: registered methods without written expectations yet (new families): they must still give a
#: correct result or a SpmorphError on every case, which test_operators checks
_UNLISTED = tuple(m for m in METHODS if m not in OPERATORS and TriMesh in operator_info(m).geometry)


def _typed_one_line(run) -> None:  # noqa: ANN001
    """``run()`` gives an operator that keeps the contract, or raises a SpmorphError with a one-line message."""
    try:
        op = run()
    except SpmorphError as exc:
        assert "\n" not in str(exc), str(exc)
        return
    return op


@pytest.mark.parametrize("method", OPERATORS + _UNLISTED)
@pytest.mark.parametrize("name", _buildable())
def test_operators(name: str, method: str) -> None:
    """Every method at its default options on every case: the written outcome (or, for a method without one,
    a correct result or a typed one-line error)."""
    mesh = _mesh(name)
    if method in _UNLISTED:
        op = _typed_one_line(lambda: _laplacian(mesh, method))
        if op is not None:
            _operator_ok(mesh)(op)
        return
    _check(expected(name, f"op:{method}"), lambda: _laplacian(mesh, method), check_ok=_operator_ok(mesh))


def _option_values(method: str) -> list[tuple[str, object]]:
    """Every non-default value of every option of ``method`` (choices enumerated, numbers at the record's
    representative values): the registry's own list, so a new option is covered without an edit."""
    return [(o.name, v) for o in operator_info(method).options for v in o.values()[1:]]


@pytest.mark.parametrize("method", [m for m in METHODS if TriMesh in operator_info(m).geometry])
@pytest.mark.parametrize("name", _buildable())
def test_operator_option_values(name: str, method: str) -> None:
    """Every other option value on every case: its written outcome (OPTION_OUTCOMES) where there is one, else a
    correct result (the full contract) or a typed one-line error, never a wrong result or an untyped error."""
    mesh = _mesh(name)
    for option, value in _option_values(method):
        want = OPTION_OUTCOMES.get((name, method, option, value))
        run = lambda o=option, v=value: _laplacian(mesh, method, **{o: v})  # noqa: E731
        if want is not None:
            _check(want, run, check_ok=_operator_ok(mesh))
            continue
        op = _typed_one_line(run)
        if op is not None:
            _operator_ok(mesh)(op)


@pytest.mark.parametrize("name", _buildable())
def test_eigs(name: str) -> None:
    mesh = _mesh(name)
    k = min(3, mesh.n_vertices - 1)

    def run():  # noqa: ANN202
        op = _laplacian(mesh, "cotan")
        return op, spmorph.eigs(op, k=k)

    def check(result) -> None:  # noqa: ANN001
        op, spec = result
        _finite(spec.eigenvalues, spec.eigenvectors)
        lam = spec.eigenvalues
        # backward-error scale of a symmetric eigensolver: ~eps ||L|| / min M (with a 1000x margin); the
        # zero-area case has cotangent weights of ~1e8, hence eigenvalues only good to ~1e-8
        tol = 1e-13 * abs(op.stiffness).max() / op.mass.diagonal().min()
        assert np.all(np.diff(lam) >= -tol)  # ascending
        assert lam[0] >= -tol  # L is PSD
        assert abs(lam[0]) <= tol  # constants are in the kernel (Neumann)

    _check(expected(name, "eigs"), run, check_ok=check)


@pytest.mark.parametrize("method", CLOUD_OPERATORS)
@pytest.mark.parametrize("name", CASE_NAMES)
def test_point_cloud_operators(name: str, method: str) -> None:
    """The point-cloud methods on the case's vertices as a PointCloud: at the defaults (the written outcome, with
    eigs) and at every other option value (a correct result or a typed one-line error)."""
    want = expected(name, f"cloud:{method}")
    if want == NA:
        return
    cloud = PointCloud(case(name).vertices)

    def run():  # noqa: ANN202
        op = spmorph.laplacian(cloud, method)
        return op, spmorph.eigs(op, k=min(3, cloud.n_points - 1))

    def check(result) -> None:  # noqa: ANN001
        op, spec = result
        _operator_ok(cloud)(op)
        _finite(spec.eigenvalues, spec.eigenvectors)

    _check(want, run, check_ok=check)
    for option, value in _option_values(method):
        op = _typed_one_line(lambda o=option, v=value: spmorph.laplacian(cloud, method, **{o: v}))
        if op is not None:
            _operator_ok(cloud)(op)


# --------------------------------------------------------------------------- files
@pytest.mark.parametrize("fmt", list(FILE_FORMATS))
@pytest.mark.parametrize("name", CASE_NAMES)
def test_read_case_files(name: str, fmt: str, tmp_path: Path) -> None:
    want = expected(name, f"read:{fmt}")
    if want == NA:
        assert not writable(case(name), fmt)
        return
    path = write_case(name, tmp_path, fmt)

    def check(mesh: TriMesh) -> None:
        _finite(mesh.vertices)
        if expected(name, "mesh") == OK and not fmt.startswith("stl"):  # STL merges equal positions
            ref = _mesh(name)
            assert (mesh.n_vertices, mesh.n_faces) == (ref.n_vertices, ref.n_faces)
            np.testing.assert_array_equal(mesh.faces, ref.faces)

    _check(want, lambda: spmorph.read(path), check_ok=check)
    if isinstance(want, Err) and want.error is not FormatError:
        with pytest.raises(SpmorphError, match=path.name):  # the message names the file
            spmorph.read(path)


_MALFORMED = malformed_files()


@pytest.mark.parametrize("bad", _MALFORMED, ids=[m.name for m in _MALFORMED])
def test_malformed_files(bad: Malformed, tmp_path: Path) -> None:
    path = bad.write(tmp_path)
    if bad.name in MALFORMED_OK:
        mesh = spmorph.read(path)
        _finite(mesh.vertices, mesh.face_areas)
        return
    with pytest.raises(FormatError) as info:
        spmorph.read(path)
    assert path.name in str(info.value) and "\n" not in str(info.value)
    if bad.fmt.split("-")[0] in ("ply", "obj", "off"):
        try:
            cloud = spmorph.io.read_point_cloud(path)
        except FormatError as exc:
            assert path.name in str(exc)
        else:  # the defect is in the faces, which a point cloud ignores
            _finite(cloud.points)


def test_huge_declared_counts_are_refused_before_allocation(tmp_path: Path) -> None:
    """Declared counts of 1e12 (and 2**32 - 1 STL triangles) come back as FormatError at once, naming the element."""
    for bad in (m for m in _MALFORMED if m.name.startswith("huge-count") or m.name.startswith("huge-cells")):
        with pytest.raises(FormatError, match=r"declares|more than") as info:
            spmorph.read(bad.write(tmp_path))
        assert bad.name in str(info.value)


@pytest.mark.parametrize("fmt", list(FILE_FORMATS))
def test_memory_limit_refuses_large_files(fmt: str, tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    """A file larger than ``SPMORPH_MAX_BYTES`` is refused before it is read, naming file, size and limit."""
    path = write_case("clean", tmp_path, fmt)
    spmorph.read(path)  # fine under the default limit
    size = path.stat().st_size
    monkeypatch.setenv("SPMORPH_MAX_BYTES", str(size - 1))
    with pytest.raises(FormatError, match="more than the memory limit") as info:
        spmorph.read(path)
    assert path.name in str(info.value) and "SPMORPH_MAX_BYTES" in str(info.value)
    monkeypatch.setenv("SPMORPH_MAX_BYTES", "lots")
    with pytest.raises(spmorph.errors.OptionError, match="SPMORPH_MAX_BYTES"):
        spmorph.read(path)


#: where each format declares its vertex count (STL: the triangle count, kept as it is)
_COUNT_FIELD = {"ply-ascii": b"element vertex 42", "ply-binary": b"element vertex 42", "off": b"\n42 80 0",
                "vtk": b"POINTS 42 ", "vtu": b'NumberOfPoints="42"', "stl-binary": None}


@pytest.mark.parametrize("fmt", list(_COUNT_FIELD))
def test_memory_limit_refuses_declared_counts(fmt: str, tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    """Counts that fit in the file (one byte each) but whose arrays would pass the limit are refused from the
    header alone, naming the element and the memory it would need."""
    data = FILE_FORMATS[fmt][1](case("clean"))
    field = _COUNT_FIELD[fmt]
    if field is not None:
        count = len(data) // 2
        data = data.replace(field, field.replace(b"42", str(count).encode()), 1)
    path = tmp_path / f"counts{FILE_FORMATS[fmt][0]}"
    path.write_bytes(data)
    monkeypatch.setenv("SPMORPH_MAX_BYTES", str(len(data)))  # the file itself is within the limit
    with pytest.raises(FormatError, match=r"declares \d+ .*which would need .* of memory, more than the limit") as info:
        spmorph.read(path)
    assert path.name in str(info.value) and "SPMORPH_MAX_BYTES" in str(info.value)


# --------------------------------------------------------------------------- command line
def _cli(argv: list[str]) -> tuple[int, str]:
    err, out = io.StringIO(), io.StringIO()
    with contextlib.redirect_stderr(err), contextlib.redirect_stdout(out), warnings.catch_warnings():
        # the cotangent operators warn on the cases with non-manifold edges (checked in test_operators), the
        # symmetry command on closed meshes (checked in tests/studies/test_symmetry_study.py)
        warnings.simplefilter("ignore", NonManifoldWarning)
        warnings.simplefilter("ignore", NotAFaceScanWarning)
        rc = main([str(a) for a in argv])
    return rc, err.getvalue()


def _argv(command: str, mesh: Path, out: Path, clean_mesh: Path) -> tuple[list[object], list[Path]]:
    """The command line for ``command`` on ``mesh`` (tiny settings) and the outputs it would write."""
    if command == "info":
        return ["info", mesh], []
    if command == "convert":
        return ["convert", mesh, out / "converted.obj"], [out / "converted.obj"]
    if command == "clean":
        return ["clean", mesh, "-o", out / "cleaned.ply"], [out / "cleaned.ply"]
    if command == "spectrum":
        return ["spectrum", mesh, "-k", 3, "--out", out / "spectrum"], [out / "spectrum"]
    if command == "shapedna":
        return ["shapedna", mesh, clean_mesh, "-k", 3, "--out", out / "dna.csv"], [out / "dna.csv"]
    if command == "render":
        return ["render", mesh, "--size", "48x48", "--out", out / "mesh.png"], [out / "mesh.png"]
    if command == "view":
        return ["view", mesh, "-k", 3, "--out", out / "view.html"], [out / "view.html"]
    if command == "sharpen":
        return ["sharpen", mesh, "-o", out / "sharp.ply"], [out / "sharp.ply"]
    if command == "symmetry":
        return ["symmetry", mesh, "-k", 3, "--out", out / "sym.csv"], [out / "sym.csv"]
    if command == "study-robustness":
        return (["study", "robustness", mesh, "--quick", "--no-sphere", "--no-ellipsoids", "--families", "flips",
                 "--operators", "kirchhoff", "--flips", "0.05", "-k", 3, "--out", out / "robust"], [out / "robust"])
    if command == "study-symmetry":
        return ["study", "symmetry", mesh, "--quick", "--levels", "0,10", "-k", 3, "--out", out / "sym"], [out / "sym"]
    raise AssertionError(command)


def _cli_params() -> list[tuple[str, str]]:
    quick = [c for c in CLI_COMMANDS if not c.startswith("study")]
    out = [(n, c) for n in CASE_NAMES for c in quick]
    out += [(n, "study-robustness") for n in CASE_NAMES]
    out += [(n, "study-symmetry") for n in SYMMETRY_STUDY_CASES]
    return out


@pytest.mark.parametrize(("name", "command"), _cli_params())
def test_cli(name: str, command: str, tmp_path: Path) -> None:
    c = case(name)
    if command == "sharpen" and c.colors is None and np.asarray(c.vertices).ndim == 2:  # sharpening needs colours
        n = np.asarray(c.vertices).shape[0]
        c = type(c)(c.name, c.description, c.vertices, c.faces, np.random.default_rng(1).integers(0, 256, (n, 3)))
    files = tmp_path / "in"
    files.mkdir()
    mesh = files / f"{name}.ply"
    mesh.write_bytes(FILE_FORMATS["ply-binary"][1](c))
    clean_mesh = write_case("clean", files, "ply-binary")
    out = tmp_path / "out"
    out.mkdir()
    argv, outputs = _argv(command, mesh, out, clean_mesh)
    want = expected(name, f"cli:{command}")
    rc, stderr = _cli(argv)
    leftovers = [p.name for p in out.rglob("*") if p.name.endswith(".tmp")]
    assert not leftovers, f"temporary files left behind: {leftovers}"
    if want == OK:
        assert rc == 0, stderr
        for p in outputs:
            assert p.exists()
        return
    assert isinstance(want, Err)
    assert rc == 1, stderr
    name = " ".join(map(str, argv[:2])) if argv[0] == "study" else argv[0]
    lines = [ln for ln in stderr.splitlines() if ln.startswith(f"spmorph {name}: error: ")]
    assert len(lines) == 1, stderr
    assert "Traceback" not in stderr
    assert want.text in lines[0], lines[0]
    for p in outputs:  # nothing (partial) written: no file, or an output folder without files
        assert not p.exists() or (p.is_dir() and not [f for f in p.rglob("*") if f.is_file()]), sorted(p.rglob("*"))
    # the same command with --debug raises the error itself: check its class
    with pytest.raises(SpmorphError) as info, contextlib.redirect_stderr(io.StringIO()), \
            contextlib.redirect_stdout(io.StringIO()), warnings.catch_warnings():
        warnings.simplefilter("ignore", NonManifoldWarning)
        warnings.simplefilter("ignore", NotAFaceScanWarning)
        main(["--debug", *map(str, argv)])
    assert type(info.value) is want.error, f"{type(info.value).__name__}: {info.value}"


def test_batch_with_a_corrupt_file(tmp_path: Path) -> None:
    """``spmorph batch`` computes the good meshes, names the corrupt one, exits 1, leaves no temporary files."""
    pytest.importorskip("dask.distributed")
    pytest.importorskip("pyarrow")
    inputs = tmp_path / "in"
    inputs.mkdir()
    write_case("clean", inputs, "ply-binary")
    write_case("needle", inputs, "off")
    corrupt = next(m for m in _MALFORMED if m.name == "truncated-half-ply-binary.ply").write(inputs)
    out = tmp_path / "batch"
    rc, stderr = _cli(["batch", inputs, "--out", out, "-k", 3, "--workers", 1])
    assert rc == 1, stderr
    assert f"failed: {corrupt}" in stderr and "truncated" in stderr
    assert (out / "cohort.parquet").exists() and (out / "batch.json").exists()
    counts = json.loads((out / "batch.json").read_text())
    assert (counts["done"], counts["failed"]) == (2, 1)
    assert not [p for p in out.rglob("*.tmp")]


def test_docs_table_is_current() -> None:
    """docs/hardening.md holds the tables generated from the expectations (regenerate: python -m expectations)."""
    text = DOCS.read_text()
    for block in doc_tables():
        assert block in text, "docs/hardening.md is out of date: run python tests/hardening/expectations.py docs/hardening.md"
