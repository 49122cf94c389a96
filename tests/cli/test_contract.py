"""The command line's contract, command by command: what every failure looks like and what it leaves behind.

For every command and each condition — a missing parent folder, a
read-only target, an existing target with and without ``--force``, a full
disk, SIGTERM (and SIGHUP) in the middle of a write, a closed output pipe —
the exit status, a single error line, no temporary file, and no input or
earlier output changed.  Commands run in-process on tiny inputs; real
subprocesses only where a real signal or pipe is the point.  The read-only
and full-disk cases mount a small tmpfs (the suite runs as root in CI) and
skip, saying why, where mounting is not allowed.
"""

from __future__ import annotations

import contextlib
import hashlib
import io
import os
import shutil
import signal
import stat
import subprocess
import sys
import time
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pytest

import spmorph
from spmorph import shapes
from spmorph.cli import main

HAS_PYVISTA = spmorph._optional.available("pyvista") and spmorph._optional.available("matplotlib")
HAS_DASK = spmorph._optional.available("distributed") and spmorph._optional.available("pyarrow")


# --------------------------------------------------------------------------- the commands, on tiny inputs
@dataclass(frozen=True)
class Command:
    name: str
    argv: object  # (inputs: Path, target: Path) -> list[str]
    target: str  # "file", "folder" or "stdout"
    suffix: str = ""
    sidecar: bool = False  # a single table file with TABLE.json beside it
    needs: tuple[str, ...] = ()

    def __repr__(self) -> str:
        return self.name


COMMANDS = (
    Command("demo", lambda i, t: ["demo", "--quick", "--out", t], "folder", needs=("viz",)),
    Command("info", lambda i, t: ["info", i / "sphere.ply"], "stdout"),
    Command("operators", lambda i, t: ["operators"], "stdout"),
    Command("convert", lambda i, t: ["convert", i / "sphere.ply", t], "file", ".obj"),
    Command("clean", lambda i, t: ["clean", i / "sphere.ply", "-o", t], "file", ".ply"),
    Command("spectrum", lambda i, t: ["spectrum", i / "sphere.ply", "-k", "3", "--out", t], "folder"),
    Command(
        "shapedna",
        lambda i, t: ["shapedna", i / "sphere.ply", i / "big.ply", "-k", "3", "--out", t],
        "file",
        ".csv",
        sidecar=True,
    ),
    Command(
        "render",
        lambda i, t: ["render", i / "sphere.ply", "--size", "160x160", "--out", t],
        "file",
        ".png",
        needs=("viz",),
    ),
    Command("view", lambda i, t: ["view", i / "sphere.ply", "-k", "3", "--out", t], "file", ".html"),
    Command("sharpen", lambda i, t: ["sharpen", i / "coloured.ply", "-o", t], "file", ".ply"),
    Command(
        "symmetry",
        lambda i, t: ["symmetry", i / "face.ply", "-k", "3", "--out", t],
        "file",
        ".csv",
        sidecar=True,
    ),
    Command(
        "study",
        lambda i, t: [
            "study",
            "sharpening",
            "--quick",
            "--cube-n",
            "6",
            "--strengths",
            "0.1",
            "--repeats",
            "1",
            "--out",
            t,
        ],
        "folder",
        needs=("viz",),
    ),
    Command(
        "batch",
        lambda i, t: ["batch", i / "scans", "--out", t, "-k", "3", "--scheduler", _CLUSTER["address"]],
        "folder",
        needs=("dask",),
    ),
)
#: The address of the module's Dask cluster (one for every batch case; tests/batch starts its own clusters).
_CLUSTER: dict[str, str] = {}
WRITERS = tuple(c for c in COMMANDS if c.target != "stdout")


def _slow_cases(
    cases: Sequence[object], commands: Sequence[str] = ("study", "demo", "batch")
) -> list[object]:
    """``cases`` (commands, or tuples starting with one) with those of ``commands`` marked slow.

    A quick study (the demo runs one) takes seconds where every other command takes a fraction of one, and a
    batch case needs the module's Dask cluster (a scheduler and a worker process, seconds to start); the
    fast lane (``pytest -m "not slow"``) keeps the other commands' cases and the full suite runs all.
    """
    marked: list[object] = []
    for case in cases:
        values = case if isinstance(case, tuple) else (case,)
        slow = isinstance(values[0], Command) and values[0].name in commands
        marked.append(pytest.param(*values, marks=pytest.mark.slow) if slow else case)
    return marked


def _skip_missing(command: Command, request: pytest.FixtureRequest) -> None:
    if "viz" in command.needs and not HAS_PYVISTA:
        pytest.skip("the viz extra (pyvista, matplotlib) is not installed")
    if "dask" in command.needs:
        if not HAS_DASK:
            pytest.skip("the batch extra (dask.distributed, pyarrow) is not installed")
        request.getfixturevalue("cluster")


@pytest.fixture(scope="module")
def cluster():
    import distributed

    from spmorph.batch import local_cluster

    with local_cluster(1) as c, distributed.Client(c):
        _CLUSTER["address"] = c.scheduler_address
        yield c
    _CLUSTER.clear()


@pytest.fixture(scope="module")
def inputs(tmp_path_factory) -> Path:
    folder = tmp_path_factory.mktemp("inputs")
    sphere = shapes.icosphere(2)
    spmorph.write(folder / "sphere.ply", sphere)
    spmorph.write(folder / "big.ply", shapes.icosphere(2, radius=2.0))
    rng = np.random.default_rng(0)
    spmorph.write(
        folder / "coloured.ply",
        spmorph.TriMesh(sphere.vertices, sphere.faces, colors=rng.integers(0, 256, (sphere.n_vertices, 3))),
    )
    spmorph.write(folder / "face.ply", spmorph.geometry.synthetic_face(8))
    (folder / "scans").mkdir()
    spmorph.write(folder / "scans" / "a.ply", sphere)
    return folder


def _snapshot(folder: Path) -> dict[str, tuple[str, int, int]]:
    """Every file under ``folder``: its content hash, permission bits and modification time."""
    out = {}
    for p in sorted(folder.rglob("*")):
        if p.is_file():
            st = p.stat()
            out[str(p.relative_to(folder))] = (
                hashlib.sha256(p.read_bytes()).hexdigest(),
                stat.S_IMODE(st.st_mode),
                st.st_mtime_ns,
            )
    return out


def _leftovers(folder: Path) -> list[str]:
    return [str(p) for p in folder.rglob("*") if p.name.endswith((".tmp", ".old"))]


def _run(argv: list[object]) -> tuple[int, str, str]:
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        code = main([str(a) for a in argv])
    return code, out.getvalue(), err.getvalue()


def _one_error_line(err: str, command: str) -> str:
    """The error is one line, the last, and no traceback; progress lines may come before it."""
    assert "Traceback" not in err, err
    errors = [line for line in err.splitlines() if ": error: " in line]
    assert len(errors) == 1, err
    assert err.rstrip("\n").splitlines()[-1] == errors[0], err
    assert errors[0].startswith(f"spmorph {command}"), errors[0]
    return errors[0]


def _target(root: Path, command: Command, name: str = "target") -> Path:
    return root / (name + command.suffix)


def _outputs(command: Command, target: Path) -> list[Path]:
    return [target, target.with_name(target.name + ".json")] if command.sidecar else [target]


def _make_earlier(command: Command, target: Path) -> None:
    """An earlier output in the way: a 0600 file (and its sidecar), or a folder holding someone's file."""
    if command.target == "folder":
        target.mkdir(parents=True)
        (target / "earlier.txt").write_text("an earlier run's file\n")
    else:
        target.parent.mkdir(parents=True, exist_ok=True)
        for path in _outputs(command, target):
            path.write_text("earlier output\n")
            path.chmod(0o600)


# --------------------------------------------------------------------------- missing parent, existing target
@pytest.mark.parametrize("command", _slow_cases(WRITERS), ids=repr)
def test_missing_parent_folders_are_created(request: pytest.FixtureRequest, command: Command, inputs: Path,
                                            tmp_path: Path) -> None:
    _skip_missing(command, request)
    before = _snapshot(inputs)
    target = _target(tmp_path / "a" / "b", command)
    code, _, err = _run(command.argv(inputs, target))
    assert code == 0, err
    assert target.is_dir() if command.target == "folder" else target.is_file()
    for path in _outputs(command, target):
        assert path.exists()
    assert not _leftovers(tmp_path) and _snapshot(inputs) == before


@pytest.mark.parametrize("command", _slow_cases(WRITERS, ("batch",)), ids=repr)
def test_an_existing_target_is_refused_without_force(
    request: pytest.FixtureRequest, command: Command, inputs: Path, tmp_path: Path
) -> None:
    _skip_missing(command, request)
    target = _target(tmp_path, command)
    _make_earlier(command, target)
    before, inputs_before = _snapshot(tmp_path), _snapshot(inputs)
    start = time.perf_counter()
    code, _, err = _run(command.argv(inputs, target))
    line = _one_error_line(err, command.name)
    assert code == 1 and str(target) in line and "--force" in line
    if command.target == "folder":
        assert "earlier.txt" in line  # what is in the way
    assert time.perf_counter() - start < 5  # refused before any work
    assert _snapshot(tmp_path) == before and _snapshot(inputs) == inputs_before


@pytest.mark.parametrize("command", WRITERS, ids=repr)
@pytest.mark.slow
def test_force_replaces_an_existing_target_as_a_whole(
    request: pytest.FixtureRequest, command: Command, inputs: Path, tmp_path: Path
) -> None:
    _skip_missing(command, request)
    target = _target(tmp_path, command)
    _make_earlier(command, target)
    inputs_before = _snapshot(inputs)
    code, _, err = _run([*command.argv(inputs, target), "--force"])
    assert code == 0, err
    if command.target == "folder":
        assert target.is_dir() and not (target / "earlier.txt").exists()  # never merged
    else:
        for path in _outputs(command, target):
            assert path.read_bytes() != b"earlier output\n"
            assert stat.S_IMODE(path.stat().st_mode) == 0o600  # the replaced file's permissions
    assert not _leftovers(tmp_path) and _snapshot(inputs) == inputs_before


# --------------------------------------------------------------------------- read-only and full file systems
@contextlib.contextmanager
def _tmpfs(where: Path, *, size: str) -> Path:
    where.mkdir(parents=True, exist_ok=True)
    try:
        subprocess.run(["mount", "-t", "tmpfs", "-o", f"size={size},mode=0777", "tmpfs", str(where)],
                       check=True, capture_output=True, timeout=30)
    except (OSError, subprocess.SubprocessError) as exc:
        pytest.skip(
            f"cannot mount a tmpfs here ({type(exc).__name__}); the read-only and full-disk cases need one"
        )
    try:
        yield where
    finally:
        subprocess.run(["umount", "-l", str(where)], check=False, capture_output=True, timeout=30)


def _remount_read_only(where: Path) -> None:
    subprocess.run(["mount", "-o", "remount,ro", str(where)], check=True, capture_output=True, timeout=30)


def _fill(where: Path) -> None:
    """Fill the file system until it has no byte left."""
    with open(where / "filler", "wb", buffering=0) as f, contextlib.suppress(OSError):
        while True:
            f.write(b"\0" * 4096)


@pytest.mark.parametrize("existing", [False, True], ids=["new", "existing+force"])
@pytest.mark.parametrize("command", _slow_cases(WRITERS, ("batch",)), ids=repr)
def test_a_read_only_target_is_one_line(
    request: pytest.FixtureRequest, command: Command, existing: bool, inputs: Path, tmp_path: Path
) -> None:
    _skip_missing(command, request)
    with _tmpfs(tmp_path / "ro", size="1m") as mnt:
        target = _target(mnt, command)
        if existing:
            _make_earlier(command, target)
        _remount_read_only(mnt)
        before, inputs_before = _snapshot(mnt), _snapshot(inputs)
        argv = [*command.argv(inputs, target), *(["--force"] if existing else [])]
        start = time.perf_counter()
        code, _, err = _run(argv)
        line = _one_error_line(err, command.name)
        assert code == 1 and "read-only" in line.lower(), line
        assert time.perf_counter() - start < 5  # refused before any work
        assert _snapshot(mnt) == before and _snapshot(inputs) == inputs_before


@pytest.mark.parametrize("command", _slow_cases(COMMANDS), ids=repr)
def test_a_full_disk_is_one_line_and_leaves_nothing(
    request: pytest.FixtureRequest, command: Command, inputs: Path, tmp_path: Path
) -> None:
    _skip_missing(command, request)
    with _tmpfs(tmp_path / "full", size="256k") as mnt:
        if command.target != "stdout":
            target = _target(mnt, command)
            if command.target == "folder":
                target.mkdir()  # created while there was room: nothing but the data needs space
            _fill(mnt)
            before, inputs_before = _snapshot(mnt), _snapshot(inputs)
            code, _, err = _run(command.argv(inputs, target))
        else:  # `spmorph info MESH > full/stdout.txt`
            stdout = open(mnt / "stdout.txt", "w")  # noqa: SIM115 - closed below, after the failure
            _fill(mnt)
            before, inputs_before = _snapshot(mnt), _snapshot(inputs)
            err_buffer = io.StringIO()
            with contextlib.redirect_stdout(stdout), contextlib.redirect_stderr(err_buffer):
                code = main([str(a) for a in command.argv(inputs, mnt)])
            with contextlib.suppress(OSError):  # what could not be written is still in the buffer
                stdout.close()
            err = err_buffer.getvalue()
        line = _one_error_line(err, command.name)
        assert code == 1 and "No space left on device" in line, line
        assert not _leftovers(mnt)
        after = _snapshot(mnt)
        # the command's own output: checked below, or the stdout it could not write
        mine = (
            "target/",
            "stdout.txt",
        )
        assert {k: v for k, v in after.items() if not k.startswith(mine)} == \
            {k: v for k, v in before.items() if not k.startswith(mine)}
        if command.target == "folder":  # the output folder holds no data (a batch keeps its lock file)
            assert [p for p in (mnt / "target").rglob("*") if p.is_file() and p.stat().st_size] == []
        assert _snapshot(inputs) == inputs_before


# --------------------------------------------------------------------------- signals in the middle of a write
_SIGNAL: dict[str, int | None] = {"signum": None}


def _signal_inside_a_write(event: str, args: tuple) -> None:
    """While armed: send the signal the moment an existing temporary file is opened (a write under way)."""
    signum = _SIGNAL["signum"]
    if signum is None or event != "open" or not args:
        return
    path = str(args[0])
    if ".tmp" in path and os.path.exists(path):
        _SIGNAL["signum"] = None
        signal.raise_signal(signum)


sys.addaudithook(_signal_inside_a_write)  # inert unless a test arms it


#: Every writer with SIGTERM; SIGHUP takes the same path, shown on a folder and a file output.
SIGNAL_CASES = [(c, signal.SIGTERM) for c in WRITERS] + [(c, signal.SIGHUP) for c in WRITERS
                                                         if c.name in ("spectrum", "convert")]


@pytest.mark.parametrize(("command", "signum"), _slow_cases(SIGNAL_CASES),
                         ids=[f"{c.name}-{signal.Signals(s).name}" for c, s in SIGNAL_CASES])
def test_a_signal_mid_write_removes_the_temporary_files(
    request: pytest.FixtureRequest, command: Command, signum: int, inputs: Path, tmp_path: Path
) -> None:
    _skip_missing(command, request)
    target = _target(tmp_path, command)
    if (
        command.name == "batch"
    ):  # an earlier batch's folder: the run resumes it, then is stopped writing its table
        assert _run(command.argv(inputs, target))[0] == 0
    else:
        _make_earlier(command, target)
    before, inputs_before = _snapshot(tmp_path), _snapshot(inputs)
    _SIGNAL["signum"] = signum
    try:
        code, _, err = _run(
            [*command.argv(inputs, target), *([] if command.name == "batch" else ["--force"])]
        )
    finally:
        fired = _SIGNAL["signum"] is None
        _SIGNAL["signum"] = None
    assert fired, "the command opened no temporary file it had written"
    assert code == 128 + signum, err
    assert "Traceback" not in err and ": error: " not in err  # quiet, like Ctrl-C
    assert not _leftovers(tmp_path)
    after = _snapshot(tmp_path)
    if command.name == "batch":  # the lock file records the run that holds it; nothing else may change
        after = {k: v for k, v in after.items() if not k.endswith(".lock")}
        before = {k: v for k, v in before.items() if not k.endswith(".lock")}
    assert after == before, "the earlier output changed"
    assert _snapshot(inputs) == inputs_before


def _spmorph(*argv: object, **kw: object) -> subprocess.Popen:
    return subprocess.Popen([sys.executable, "-m", "spmorph", *map(str, argv)], stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True, **kw)


@pytest.mark.parametrize("signum", [signal.SIGTERM, signal.SIGHUP], ids=["SIGTERM", "SIGHUP"])
@pytest.mark.slow
def test_a_real_signal_stops_a_command_cleanly(signum: int, tmp_path: Path) -> None:
    """A real signal from outside, during the eigensolve of a larger mesh: exit 128 + N, nothing written."""
    mesh = tmp_path / "big.ply"
    spmorph.write(mesh, shapes.icosphere(6))
    proc = _spmorph("spectrum", mesh, "-k", "60", "--out", tmp_path / "out")
    try:
        line = proc.stderr.readline()  # the first progress line: the command has started its work
        assert line.startswith("[1/3"), line
        proc.send_signal(signum)
        _, err = proc.communicate(timeout=120)
    finally:
        proc.kill()
    assert proc.returncode == 128 + signum, err
    assert "Traceback" not in err
    assert not (tmp_path / "out").exists() and not _leftovers(tmp_path)


# --------------------------------------------------------------------------- closed pipes
class _ClosedPipe(io.TextIOBase):
    def write(self, text: str) -> int:
        raise BrokenPipeError(32, "Broken pipe")

    def flush(self) -> None:
        raise BrokenPipeError(32, "Broken pipe")


@pytest.mark.parametrize("command", COMMANDS, ids=repr)
@pytest.mark.slow
def test_a_closed_pipe_is_quiet(
    request: pytest.FixtureRequest, command: Command, inputs: Path, tmp_path: Path
) -> None:
    _skip_missing(command, request)
    target = _target(tmp_path, command)
    err = io.StringIO()
    with contextlib.redirect_stdout(_ClosedPipe()), contextlib.redirect_stderr(err):
        code = main([str(a) for a in command.argv(inputs, target)])
    assert code == 1
    assert [ln for ln in err.getvalue().splitlines() if ": error: " in ln or "Traceback" in ln] == []
    if command.target != "stdout":  # the outputs were complete before the summary line failed
        for path in _outputs(command, target):
            assert path.exists()
        assert not _leftovers(tmp_path)


@pytest.mark.slow  # a subprocess: a fresh interpreter importing spmorph
def test_a_real_closed_pipe_is_quiet(tmp_path: Path) -> None:
    proc = _spmorph("operators")
    proc.stdout.close()  # like `spmorph operators | head -0`
    _, err = proc.communicate(timeout=120)
    assert proc.returncode == 1 and err == ""


# --------------------------------------------------------------------------- the batch folder's own rules
@pytest.mark.skipif(not HAS_DASK, reason="the batch extra (dask.distributed, pyarrow) is not installed")
@pytest.mark.slow  # the module's Dask cluster (a scheduler and a worker process)
def test_a_batch_reruns_in_its_own_folder_and_force_starts_afresh(
    inputs: Path, tmp_path: Path, cluster
) -> None:
    out = tmp_path / "cohort"
    argv = ["batch", inputs / "scans", "--out", out, "-k", "3", "--scheduler", cluster.scheduler_address]
    assert _run(argv)[0] == 0
    (out / "meshes" / "stray.txt").write_text("not a result\n")
    code, stdout, err = _run(argv)
    assert code == 0 and "1 reused" in stdout, err  # an earlier batch folder is resumed, not refused
    assert (out / "meshes" / "stray.txt").exists()
    code, stdout, err = _run([*argv, "--force"])
    assert code == 0 and "1 computed" in stdout, err
    assert not (out / "meshes" / "stray.txt").exists()
    shutil.rmtree(out)
