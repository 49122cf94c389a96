"""Cohort batches on a real local Dask cluster: failures recorded, workers killed, runs resumed."""

from __future__ import annotations

import json
import os
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

import spmorph
from spmorph import shapes
from spmorph.batch import BatchConfig, find_inputs, load_spectrum, local_cluster, result_folder, run_batch
from spmorph.cli import main

distributed = pytest.importorskip("distributed", reason="the batch extra (dask.distributed) is not installed")
pq = pytest.importorskip("pyarrow.parquet", reason="the batch extra (pyarrow) is not installed")

CONFIG = BatchConfig(k=12, descriptors=("shapedna", "hks"))


def _cohort(folder: Path, n: int, level: int = 3) -> list[Path]:
    folder.mkdir(parents=True, exist_ok=True)
    paths = []
    for i in range(n):
        p = folder / f"ellipsoid{i:02d}.ply"
        spmorph.write(p, shapes.ellipsoid(1.0, 0.7 + 0.02 * i, 0.5, level=level))
        paths.append(p)
    return paths


@pytest.fixture(scope="module")
def client():
    # two separate worker processes, as a user's laptop would run (the cluster spmorph batch starts)
    with local_cluster(2) as cluster, distributed.Client(cluster) as c:
        yield c


@pytest.mark.slow
def test_cli_batch_records_a_corrupt_file_and_keeps_going(tmp_path, capsys):
    _cohort(tmp_path / "scans", 4)
    (tmp_path / "scans" / "corrupt.ply").write_bytes(
        b"ply\nformat ascii 1.0\nelement vertex 3\nend_header\n1 2\n"
    )
    labels = tmp_path / "labels.csv"
    labels.write_text(
        "name,group\n" + "".join(f"ellipsoid{i:02d},{'a' if i < 2 else 'b'}\n" for i in range(4))
    )
    code = main(
        [
            "batch",
            str(tmp_path / "scans"),
            "--out",
            str(tmp_path / "out"),
            "-k",
            "10",
            "--workers",
            "2",
            "--descriptors",
            "shapedna,hks",
            "--csv",
            "--labels",
            str(labels),
            "--label-column",
            "group",
        ]
    )
    assert code == 1  # one mesh failed
    out, err = capsys.readouterr()
    assert "4 computed, 0 reused, 1 failed" in out and "failed: " in err and "corrupt.ply" in err
    assert "INFO" not in err and "distributed" not in err  # Dask stays quiet without --debug
    table = pq.read_table(tmp_path / "out" / "cohort.parquet").to_pylist()
    assert sorted(r["name"] for r in table) == ["corrupt"] + [f"ellipsoid{i:02d}" for i in range(4)]
    bad = next(r for r in table if r["name"] == "corrupt")
    assert bad["status"] == "failed" and "FormatError" in bad["error"] and "corrupt.ply" in bad["error"]
    good = [r for r in table if r["status"] == "done"]
    assert len(good) == 4 and all(r["dna_9"] > r["dna_1"] > 0 for r in good)
    for name in ("cohort.csv", "shapedna_distances.csv", "embedding.csv", "embedding.png", "batch.json"):
        assert (tmp_path / "out" / name).stat().st_size > 0
    assert (tmp_path / "out" / "embedding.csv").read_text().count(",a,") == 2


@pytest.mark.slow
def test_symmetry_descriptor(tmp_path, client):
    # an ellipsoid is mirror-symmetric, its icosphere triangulation too: index 0, as for an exactly
    # symmetric face (tests/applications/test_symmetry_measures.py)
    paths = _cohort(tmp_path / "scans", 2)
    result = run_batch(paths, tmp_path / "out", BatchConfig(k=12, descriptors=("symmetry",)), client=client)
    for row in result.rows:
        assert row["status"] == "done", row["error"]
        assert 0.0 <= row["symmetry_index"] < 1e-8 and row["asymmetry_baseline_rms"] < 1e-6


@pytest.mark.slow  # the module's Dask cluster: a scheduler and two worker processes
def test_results_equal_the_spectrum_command(tmp_path, client, capsys):
    (path,) = _cohort(tmp_path / "scans", 1)
    run_batch([path], tmp_path / "out", BatchConfig(k=12, descriptors=()), client=client)
    assert main(["spectrum", str(path), "-k", "12", "--out", str(tmp_path / "single")]) == 0
    batch = load_spectrum(tmp_path / "out", path)
    single = spmorph.Spectrum.load(tmp_path / "single" / "spectrum.npz")
    # the same operator and solver with the same seed: equal up to round-off of the run
    np.testing.assert_allclose(batch.eigenvalues, single.eigenvalues, rtol=1e-10, atol=1e-12)
    assert batch.parameters == single.parameters


@pytest.mark.slow
def test_a_killed_worker_does_not_lose_meshes(tmp_path, client):
    paths = _cohort(tmp_path / "scans", 10, level=4)
    killed = []

    def kill_one_worker(done: int, total: int, message: str) -> None:
        if not killed:
            pid = next(iter(client.run(os.getpid).values()))
            os.kill(pid, signal.SIGKILL)  # the nanny restarts it; Dask reschedules what it held
            killed.append(pid)

    result = run_batch(paths, tmp_path / "out", CONFIG, client=client, progress=kill_one_worker)
    assert killed
    # a mesh whose worker died after writing its results is found complete when its task is rerun
    assert {r["status"] for r in result.rows} <= {"done", "cached"} and len(result.rows) == 10
    for p in paths:
        assert (result_folder(tmp_path / "out", p) / "result.json").exists()
    client.wait_for_workers(2, timeout=60)


@pytest.mark.slow
def test_an_interrupted_batch_resumes_without_recomputing(tmp_path, client):
    paths = _cohort(tmp_path / "scans", 10, level=4)
    out = tmp_path / "out"
    cmd = [sys.executable, "-m", "spmorph", "batch", str(tmp_path / "scans"), "--out", str(out), "-k", "12",
           "--descriptors", "shapedna,hks", "--workers", "1"]
    proc = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, start_new_session=True)
    try:
        deadline = time.monotonic() + 120
        while len(list(out.glob("meshes/*/result.json"))) < 3 and time.monotonic() < deadline:
            time.sleep(0.05)
    finally:
        os.killpg(proc.pid, signal.SIGKILL)  # the client and its worker processes, mid-run
        proc.wait()
    finished = {p: p.stat().st_mtime_ns for p in out.glob("meshes/*/result.json")}
    assert 3 <= len(finished) < 10
    resumed = run_batch(find_inputs([tmp_path / "scans"]), out, CONFIG, client=client)
    statuses = [r["status"] for r in resumed.rows]
    assert statuses.count("cached") >= len(finished) and statuses.count("done") >= 10 - len(finished) - 1
    assert {p: p.stat().st_mtime_ns for p in finished} == finished  # never rewritten
    clean = run_batch(paths, tmp_path / "clean", CONFIG, client=client)
    skip = {"status", "seconds", "eigensolver_seconds", "path", "folder"}
    for a, b in zip(resumed.rows, clean.rows, strict=True):
        assert set(a) - skip == set(b) - skip
        for key in set(a) - skip:  # numbers up to round-off of separate runs; the rest exactly
            assert a[key] == (pytest.approx(b[key], rel=1e-10) if isinstance(b[key], float) else b[key]), key
    # a changed parameter makes every result stale
    changed = run_batch(paths[:2], out, BatchConfig(k=11, descriptors=("shapedna", "hks")), client=client)
    assert [r["status"] for r in changed.rows] == ["done", "done"]
    assert (
        json.loads((result_folder(out, paths[0]) / "result.json").read_text())["key"]
        == changed.rows[0]["key"]
    )


# --------------------------------------------------------------------------- workers that die, locks, stored
# results
POISON_PRELOAD = '''
import os, signal, sys

def _kill_on_poison(event, args):
    # the worker dies (as if out of memory) the moment it opens the poison mesh
    if event == "open" and args and "poison" in os.path.basename(str(args[0])):
        os.kill(os.getpid(), signal.SIGKILL)

sys.addaudithook(_kill_on_poison)
'''


@pytest.mark.slow
def test_a_mesh_that_kills_its_worker_becomes_a_failure_row(tmp_path, capsys):
    """A mesh that takes its worker down dies twice, then is a failure row; the run ends with its table.

    The worker gets a SIGKILL when it opens the mesh, as from the kernel's OOM
    killer, on the cluster spmorph batch starts.
    """
    import dask

    _cohort(tmp_path / "scans", 3)
    spmorph.write(tmp_path / "scans" / "poison.ply", shapes.icosphere(2))
    preload = tmp_path / "worker_preload.py"
    preload.write_text(POISON_PRELOAD)
    out = tmp_path / "out"
    start = time.monotonic()
    with dask.config.set({"distributed.worker.preload": [str(preload)]}):
        code = main(
            ["batch", str(tmp_path / "scans"), "--out", str(out), "-k", "8", "--workers", "2", "--csv"]
        )
    assert time.monotonic() - start < 120
    assert code == 1
    table = {r["name"]: r for r in pq.read_table(out / "cohort.parquet").to_pylist()}
    assert set(table) == {"poison", "ellipsoid00", "ellipsoid01", "ellipsoid02"}
    assert table["poison"]["status"] == "failed" and "WorkerDied" in table["poison"]["error"]
    # a good mesh whose worker the poison mesh took down is recomputed, or found complete on disk
    assert all(table[f"ellipsoid{i:02d}"]["status"] in ("done", "cached") for i in range(3))
    assert all(table[f"ellipsoid{i:02d}"]["dna_7"] > 0 for i in range(3))
    assert (out / "cohort.csv").exists() and json.loads((out / "batch.json").read_text())["failed"] == 1
    assert "poison.ply" in capsys.readouterr().err
    assert not [p for p in out.rglob("*") if p.name.endswith((".tmp", ".old"))]


@pytest.mark.slow  # the module's Dask cluster: a scheduler and two worker processes
def test_a_second_run_on_the_same_folder_is_refused(tmp_path, client):
    from spmorph.batch import batch_lock
    from spmorph.errors import OutputExistsError

    paths = _cohort(tmp_path / "scans", 1)
    out = tmp_path / "out"
    out.mkdir()
    with batch_lock(out):  # as a first run holds it
        with pytest.raises(OutputExistsError, match="another spmorph batch .*pid"):
            run_batch(paths, out, CONFIG, client=client)
    assert run_batch(paths, out, CONFIG, client=client).rows[0]["status"] == "done"  # released


def _tamper(path: Path, **changes: object) -> None:
    record = json.loads(path.read_text())
    record.update(changes)
    path.write_text(json.dumps(record))


@pytest.mark.slow  # the module's Dask cluster: a scheduler and two worker processes
def test_stored_results_are_checked_before_they_are_reused(tmp_path, client):
    paths = _cohort(tmp_path / "scans", 2)
    out = tmp_path / "out"
    first = run_batch(paths, out, CONFIG, client=client)
    good = {r["name"]: r for r in first.rows}[paths[0].stem]
    folder = result_folder(out, paths[0])
    done = folder / "result.json"
    assert run_batch(paths[:1], out, CONFIG, client=client).rows[0]["status"] == "cached"
    # an edited value, garbage, a wrong configuration hash, a replaced array file, and a consistent record of
    # a spectrum whose mass matrix points past its last vertex: never reported, recomputed
    for damage in (lambda: _tamper(done, summary={**json.loads(done.read_text())["summary"], "area": 1e9}),
                   lambda: _tamper(done, eigensolver_seconds="slow"),
                   lambda: done.write_text("{not json"),
                   lambda: done.write_text('{"version": 2, "key": 1e999999}'),
                   lambda: _tamper(done, config_hash="0" * 64),
                   lambda: (folder / "descriptors.npz").write_bytes(b"PK junk"),
                   lambda: _bad_mass_index(folder / "spectrum.npz")):
        damage()
        again = run_batch(paths[:1], out, CONFIG, client=client).rows[0]
        assert again["status"] == "done", again["error"]
        assert again["area"] == pytest.approx(good["area"], rel=1e-12)
        assert again["dna_3"] == pytest.approx(good["dna_3"], rel=1e-10)
    assert run_batch(paths[:1], out, CONFIG, client=client).rows[0]["status"] == "cached"


def _bad_mass_index(path: Path) -> None:
    """A spectrum whose mass matrix points past its last vertex, and a result.json re-signed to match."""
    from spmorph.batch.job import _file_digest, _record_digest

    with np.load(path) as z:
        arrays = {k: z[k] for k in z.files}
    arrays["mass_indices"] = arrays["mass_indices"].copy()
    arrays["mass_indices"][0] = 10**6
    with open(path, "wb") as f:
        np.savez(f, **arrays)
    done = path.parent / "result.json"
    record = json.loads(done.read_text())
    record["files"]["spectrum.npz"] = _file_digest(path)
    record["digest"] = _record_digest(record)
    done.write_text(json.dumps(record))


@pytest.mark.slow  # the module's Dask cluster: a scheduler and two worker processes
def test_runs_with_other_parameters_never_leave_a_mixed_folder(tmp_path, client):
    """Every result folder is one run's: its result.json describes exactly the arrays beside it."""
    paths = _cohort(tmp_path / "scans", 2)
    out = tmp_path / "out"
    for k in (10, 12, 10):
        config = BatchConfig(k=k, descriptors=("shapedna", "hks"))
        result = run_batch(paths, out, config, client=client)
        assert {r["status"] for r in result.rows} == {"done"}
        for p in paths:
            folder = result_folder(out, p)
            record = json.loads((folder / "result.json").read_text())
            assert record["config_hash"] == config.digest
            assert spmorph.Spectrum.load(folder / "spectrum.npz").k == k
            with np.load(folder / "descriptors.npz") as z:
                assert z["shapedna"].size == k - 1
    assert not [p for p in out.rglob("*") if p.name.endswith((".tmp", ".old"))]


@pytest.mark.slow
def test_batch_passes_with_port_8787_taken(tmp_path):
    """The cluster spmorph starts uses ports the OS picks, so a dashboard elsewhere on 8787 is no matter."""
    import socket

    listener = socket.socket()
    try:
        listener.bind(("127.0.0.1", 8787))
        listener.listen()
    except OSError:
        pass  # another process has it: the condition under test holds anyway
    try:
        paths = _cohort(tmp_path / "scans", 1)
        result = run_batch(paths, tmp_path / "out", CONFIG, workers=1)
        assert result.rows[0]["status"] == "done"
    finally:
        listener.close()


@pytest.mark.slow  # the module's Dask cluster: a scheduler and two worker processes
def test_point_clouds_in_a_batch(tmp_path, client):
    folder = tmp_path / "clouds"
    folder.mkdir()
    for i in range(2):
        np.save(folder / f"cloud{i}.npy", spmorph.geometry.sphere_points(400, 3, rng=i) * (1 + i))
    paths = find_inputs([folder], points=True)
    config = BatchConfig("burago", (), 8, ("shapedna",), points=True)
    rows = run_batch(paths, tmp_path / "out", config, client=client).rows
    assert [r["status"] for r in rows] == ["done", "done"], [r["error"] for r in rows]
    # area-normalized Shape-DNA is scale invariant: the two spheres agree to the sampling's accuracy
    a, b = (np.array([r[f"dna_{i}"] for i in range(1, 4)]) for r in rows)
    assert np.all(np.abs(a - b) / a < 0.2)


def test_a_bad_scheduler_is_one_line(tmp_path, capsys):
    _cohort(tmp_path / "scans", 1)
    code = main(["batch", str(tmp_path / "scans"), "--out", str(tmp_path / "out"), "--scheduler", "nonsense://x"])
    err = capsys.readouterr().err
    assert code == 1 and len(err.strip().splitlines()) == 1 and "scheduler nonsense://x" in err


def _certificates(folder: Path) -> dict[str, Path]:
    """A certificate authority and one certificate it signed (for 127.0.0.1), as PEM files, with openssl."""
    if shutil.which("openssl") is None:
        pytest.skip("openssl is not installed: it makes the test's certificates")
    ca_key, ca, key, csr, cert = (
        folder / n for n in ("ca-key.pem", "ca.pem", "key.pem", "req.csr", "cert.pem")
    )
    ext = folder / "ext.cnf"
    ext.write_text("subjectAltName=IP:127.0.0.1,DNS:localhost\n")
    for argv in (
        [
            "req",
            "-x509",
            "-newkey",
            "rsa:2048",
            "-nodes",
            "-keyout",
            ca_key,
            "-out",
            ca,
            "-days",
            "1",
            "-subj",
            "/CN=spmorph test CA",
        ],
        ["req", "-newkey", "rsa:2048", "-nodes", "-keyout", key, "-out", csr, "-subj", "/CN=localhost"],
        [
            "x509",
            "-req",
            "-in",
            csr,
            "-CA",
            ca,
            "-CAkey",
            ca_key,
            "-CAcreateserial",
            "-out",
            cert,
            "-days",
            "1",
            "-extfile",
            ext,
        ],
    ):
        subprocess.run(["openssl", *map(str, argv)], check=True, capture_output=True, timeout=60)
    return {"ca": ca, "cert": cert, "key": key}


@pytest.mark.slow
def test_a_tls_scheduler_with_certificates(tmp_path, capsys):
    """The documented secure setup: TLS only, with certificates signed by one authority.

    A scheduler and workers accept only such connections; the command connects
    with --tls-ca-file/--tls-cert/--tls-key, and without them it cannot (a
    one-line error).
    """
    from distributed.security import Security

    pem = _certificates(tmp_path)
    security = Security(tls_ca_file=str(pem["ca"]), tls_scheduler_cert=str(pem["cert"]),
                        tls_scheduler_key=str(pem["key"]), tls_worker_cert=str(pem["cert"]),
                        tls_worker_key=str(pem["key"]), tls_client_cert=str(pem["cert"]),
                        tls_client_key=str(pem["key"]), require_encryption=True)
    _cohort(tmp_path / "scans", 1)
    with distributed.LocalCluster(
        n_workers=1,
        threads_per_worker=1,
        processes=True,
        protocol="tls://",
        host="127.0.0.1",
        security=security,
        dashboard_address=None,
        scheduler_kwargs={"dashboard": False, "dashboard_address": "127.0.0.1:0"},
    ) as cluster:
        address = cluster.scheduler_address
        assert address.startswith("tls://")
        argv = [
            "batch",
            str(tmp_path / "scans"),
            "--out",
            str(tmp_path / "out"),
            "-k",
            "6",
            "--scheduler",
            address,
        ]
        code = main([*argv, "--tls-ca-file", str(pem["ca"]), "--tls-cert", str(pem["cert"]),
                     "--tls-key", str(pem["key"])])
        out, err = capsys.readouterr()
        assert code == 0 and "1 computed" in out, err
        code = main([*argv[:-2], "--scheduler", address.replace("tls://", "tcp://")])
        err = capsys.readouterr().err
        assert (
            code == 1
            and "cannot connect" in err
            and len([ln for ln in err.splitlines() if "error:" in ln]) == 1
        )
