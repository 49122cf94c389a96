r"""Reading a million-face binary PLY beside trimesh, meshio and plyfile; VTP and legacy VTK beside PyVista.

Run from the repository root (spmorph need not be installed)::

    python benchmarks/bench_io.py [--faces-major 1000] [--repeat 5] [--seconds 3] \
        [--keep FILE] [--only ply|vtk]

Part two (``--only vtk``) writes and reads the same million-face mesh as
``.vtp`` (binary: spmorph's appended zlib blocks; PyVista's inline base64
zlib) and legacy ``.vtk`` (binary and ASCII), spmorph beside PyVista (VTK's
own readers and writers), each reader on the same files (the one spmorph
wrote and the one PyVista wrote), best of ``--repeat``, the two libraries
taking turns within each round so that a change in the machine's load
falls on both.  spmorph's reads end at a checked
:class:`~spmorph.geometry.TriMesh` (its construction, a copy and index
checks, is also timed on its own); PyVista's at its arrays.  The
requirement is spmorph within 1.5x of PyVista for each read and write.

It writes one binary little-endian PLY (a grid torus with
``2 * n_major * n_minor`` triangles: 1,000,000 by default; float64
coordinates and int32 indices, as :func:`spmorph.io.write` writes them),
then times each reader on that same file, best of ``--repeat`` runs, in one
process.  Every reader is timed to the point where vertex positions and
triangle indices are in memory as numpy arrays:

* ``spmorph.read``: a validated :class:`~spmorph.geometry.TriMesh`;
* ``trimesh.load(process=False)``;
* ``meshio.read`` (its PLY reader);
* ``plyfile`` with ``known_list_len`` (its memory-mapped fast path) and the
  arrays copied out of the memory map, so that the data are really read;
* ``plyfile`` plain (its general, face-by-face reader), fewer runs, since
  it is slow; skip it with ``--no-plain-plyfile``.

The requirement is ``spmorph.read`` within 1.5x the fastest of the others.
The table goes to stdout; the script exits 1 if the requirement fails.
"""

from __future__ import annotations

import argparse
import gc
import os
import platform
import sys
import tempfile
import time
from collections.abc import Callable
from importlib.metadata import PackageNotFoundError, version
from pathlib import Path

import numpy as np

try:
    import spmorph
except ImportError:  # a source checkout without installation
    sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "src"))
    import spmorph

RATIO_LIMIT = 1.5


def _best(fn: Callable[[], object], repeat: int) -> tuple[float, object]:
    best = float("inf")
    result = None
    for _ in range(repeat):
        result = None
        gc.collect()
        t = time.perf_counter()
        result = fn()
        best = min(best, time.perf_counter() - t)
    return best, result


def _pkg(name: str) -> str:
    try:
        return version(name)
    except PackageNotFoundError:
        return f"{spmorph.__version__} (source tree)" if name == "spmorph" else "not installed"


def _cpu_name() -> str:
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or "unknown CPU"


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument(
        "--faces-major", type=int, default=1000, help="torus cells around (faces = 2 * this * minor)"
    )
    ap.add_argument("--faces-minor", type=int, default=500, help="torus cells across")
    ap.add_argument("--repeat", type=int, default=5, help="runs per reader; the best counts (default 5)")
    ap.add_argument("--seconds", type=float, default=3.0,
                    help="VTK part: more rounds of a fast case until they took this long (default 3)")
    ap.add_argument("--plain-repeat", type=int, default=1, help="runs of plain plyfile (default 1)")
    ap.add_argument("--no-plain-plyfile", action="store_true", help="skip plyfile's slow general reader")
    ap.add_argument("--keep", type=Path, help="write the PLY here and keep it (default: a temporary file)")
    ap.add_argument("--only", choices=("ply", "vtk"), help="run one part only")
    args = ap.parse_args(argv)
    ok = True
    if args.only != "vtk":
        ok &= _ply_part(args)
    if args.only != "ply":
        ok &= _vtk_part(args)
    return 0 if ok else 1


def _vtk_part(args: argparse.Namespace) -> bool:
    """VTP and legacy VTK, read and written by spmorph and by PyVista, side by side."""
    import pyvista as pv

    from spmorph.io._api import _read_data

    mesh = spmorph.shapes.torus(n_major=args.faces_major, n_minor=args.faces_minor)
    poly = mesh.to_pyvista()
    print(
        f"\nspmorph I/O benchmark: VTP and legacy VTK, {mesh.n_vertices:,} vertices, {mesh.n_faces:,} "
        "triangles"
    )
    print(
        f"  machine: {platform.platform()}, {_cpu_name()}, {os.cpu_count()} CPUs; Python "
        f"{platform.python_version()}"
    )
    print("  versions: " + ", ".join(f"{p} {_pkg(p)}" for p in ("spmorph", "numpy", "pyvista", "vtk")))
    print(f"  best of {args.repeat} runs each (more, up to {10 * args.repeat}, for cases faster than "
          f"{args.seconds:g} s in all), spmorph and PyVista taking turns; ratio = spmorph / PyVista;")
    print("  spmorph's reads include building the checked TriMesh (its share in 'TriMesh s');")
    print("  load: the 1-minute load average when the row finished\n")
    ok = True
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        print(
            f"  {'case':<34} {'spmorph s':>10} {'TriMesh s':>10} {'PyVista s':>10} {'ratio':>6}  {'MB':>6}  "
            f"{'load':>5}"
        )
        for suffix, binary in ((".vtp", True), (".vtk", True), (".vtk", False)):
            label = f"{suffix} {'binary' if binary else 'ASCII'}"
            ours, theirs = folder / f"spmorph{suffix}", folder / f"pyvista{suffix}"
            (t_ours, _), (t_theirs, _) = _interleaved(
                [lambda o=ours, b=binary: spmorph.io.write(o, mesh, binary=b, overwrite=True),
                 lambda t=theirs, b=binary: poly.save(t, binary=b)], args.repeat, args.seconds)
            ok &= _row(f"write {label}", t_ours, None, t_theirs, ours.stat().st_size / 1e6)

            def ours_read(p: Path) -> tuple[np.ndarray, np.ndarray]:
                m = spmorph.io.read(p)
                return m.vertices, m.faces

            def theirs_read(p: Path) -> tuple[np.ndarray, np.ndarray]:
                m = pv.read(p)
                return np.asarray(m.points), m.regular_faces

            for file, who in ((ours, "spmorph's"), (theirs, "PyVista's")):
                data, _ = _read_data(file, suffix.lstrip("."), faces=True)
                (t_a, (V, F)), (t_b, (V2, F2)), (t_mesh, _) = _interleaved(
                    [lambda f=file: ours_read(f), lambda f=file: theirs_read(f),
                     lambda d=data: spmorph.TriMesh(d.vertices, d.faces, colors=d.colors, uvs=d.uvs)],
                    args.repeat, args.seconds)
                del data
                if not (np.array_equal(F, mesh.faces) and np.array_equal(F2, mesh.faces)):
                    raise SystemExit(f"{file.name}: the readers disagree with the mesh")
                if not binary or suffix == ".vtp" or who == "spmorph's":  # PyVista's binary .vtk is exact too
                    if not np.array_equal(V, V2):
                        raise SystemExit(f"{file.name}: the readers read other points")
                ok &= _row(f"read {label} ({who} file)", t_a, t_mesh, t_b, file.stat().st_size / 1e6)
    print(f"\n  spmorph within {RATIO_LIMIT}x of PyVista on every row: {'PASS' if ok else 'FAIL'}")
    return ok


def _interleaved(
    fns: list[Callable[[], object]], repeat: int, seconds: float = 0.0
) -> list[tuple[float, object]]:
    """Each function's best time over ``repeat`` rounds, the functions taking turns within each round.

    More rounds, up to ten times as many, run until the rounds took ``seconds``;
    taking turns makes a change in the machine's load fall on all of them alike.
    """
    best = [float("inf")] * len(fns)
    results: list[object] = [None] * len(fns)
    start = time.perf_counter()
    rounds = 0
    while rounds < repeat or (time.perf_counter() - start < seconds and rounds < 10 * repeat):
        rounds += 1
        for i, fn in enumerate(fns):
            results[i] = None
            gc.collect()
            t = time.perf_counter()
            results[i] = fn()
            best[i] = min(best[i], time.perf_counter() - t)
    return list(zip(best, results, strict=True))


def _row(name: str, ours: float, mesh: float | None, theirs: float, mb: float) -> bool:
    ratio = ours / theirs
    share = f"{mesh:10.3f}" if mesh is not None else f"{'':>10}"
    print(
        f"  {name:<34} {ours:10.3f} {share} {theirs:10.3f} {ratio:6.2f}  {mb:6.1f}  {os.getloadavg()[0]:5.2f}"
    )
    return ratio <= RATIO_LIMIT


def _ply_part(args: argparse.Namespace) -> bool:

    import meshio
    import plyfile
    import trimesh

    mesh = spmorph.shapes.torus(n_major=args.faces_major, n_minor=args.faces_minor)
    tmpdir = None
    if args.keep:
        path = args.keep
    else:
        tmpdir = tempfile.TemporaryDirectory()
        path = Path(tmpdir.name) / "bench_torus.ply"
    spmorph.io.write(path, mesh, overwrite=True)
    size_mb = path.stat().st_size / 1e6

    def read_spmorph():
        m = spmorph.io.read(path)
        return m.vertices, m.faces

    def read_trimesh():
        m = trimesh.load(path, process=False)
        return np.asarray(m.vertices), np.asarray(m.faces)

    def read_meshio():
        m = meshio.read(path)
        return m.points, m.cells_dict["triangle"]

    def read_plyfile_fast():
        p = plyfile.PlyData.read(str(path), known_list_len={"face": {"vertex_indices": 3}})
        v = p["vertex"].data
        V = np.column_stack([v["x"], v["y"], v["z"]])
        F = np.array(p["face"].data["vertex_indices"])
        return V, F

    def read_plyfile_plain():
        p = plyfile.PlyData.read(str(path))
        v = p["vertex"].data
        V = np.column_stack([v["x"], v["y"], v["z"]])
        F = np.vstack(p["face"].data["vertex_indices"])
        return V, F

    readers: list[tuple[str, Callable[[], object], int]] = [
        ("spmorph.read", read_spmorph, args.repeat),
        ("trimesh.load(process=False)", read_trimesh, args.repeat),
        ("meshio.read", read_meshio, args.repeat),
        ("plyfile (known_list_len, copied)", read_plyfile_fast, args.repeat),
    ]
    if not args.no_plain_plyfile:
        readers.append(("plyfile (plain)", read_plyfile_plain, args.plain_repeat))

    times: dict[str, float] = {}
    for name, fn, repeat in readers:
        t, (V, F) = _best(fn, repeat)  # type: ignore[misc]
        if V.shape != mesh.vertices.shape or F.shape != mesh.faces.shape or not np.array_equal(F, mesh.faces):
            raise SystemExit(f"{name} read something else: V {V.shape}, F {F.shape}")
        times[name] = t

    others = {k: v for k, v in times.items() if k != "spmorph.read"}
    fastest_other = min(others.values())
    fastest = min(times.values())

    print("spmorph I/O benchmark: read one binary little-endian PLY")
    print(f"  file: {mesh.n_vertices:,} vertices, {mesh.n_faces:,} triangles, {size_mb:.1f} MB "
          "(float64 x y z, uchar count + int32 indices)")
    print(
        f"  machine: {platform.platform()}, {_cpu_name()}, {os.cpu_count()} CPUs; Python "
        f"{platform.python_version()}"
    )
    print(
        "  versions: "
        + ", ".join(f"{p} {_pkg(p)}" for p in ("spmorph", "numpy", "plyfile", "trimesh", "meshio"))
    )
    print(f"  best of {args.repeat} runs each (plain plyfile: {args.plain_repeat}); ratio to the fastest\n")
    width = max(map(len, times))
    print(f"  {'reader':<{width}}  {'seconds':>8}  {'ratio':>6}")
    for name, t in sorted(times.items(), key=lambda kv: kv[1]):
        print(f"  {name:<{width}}  {t:8.4f}  {t / fastest:6.2f}")
    # where spmorph.read spends its time: the PLY reader (plyfile's memory map, views) and TriMesh validation
    from spmorph.io._ply import read_ply

    t_reader, data = _best(lambda: read_ply(path), args.repeat)
    t_mesh, _ = _best(lambda: spmorph.TriMesh(data.vertices, data.faces), args.repeat)  # type: ignore[union-attr]
    print(f"\n  of which: PLY reader {t_reader:.4f} s, TriMesh construction (copy + checks) {t_mesh:.4f} s")
    ratio = times["spmorph.read"] / fastest_other
    ok = ratio <= RATIO_LIMIT
    print(
        f"  spmorph.read / fastest other reader = {ratio:.2f} (limit {RATIO_LIMIT}): "
        f"{'PASS' if ok else 'FAIL'}"
    )
    if tmpdir is not None:
        tmpdir.cleanup()
    return ok


if __name__ == "__main__":
    sys.exit(main())
