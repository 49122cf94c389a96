"""A tiny harness: run each benchmark case in a fresh process, report time, peak memory and ratios.

Each case is a function ``case(size) -> callable`` whose setup runs before the
clock starts; the returned callable is timed (best of ``repeat``).  Peak
memory is the child's maximum resident set size minus its resident size just
before the timed call, so imports and inputs are not counted.
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import resource
import subprocess
import sys
import time
from collections.abc import Callable
from importlib.metadata import PackageNotFoundError, version


def _rss_mb() -> float:
    with open("/proc/self/statm") as f:
        return int(f.read().split()[1]) * os.sysconf("SC_PAGE_SIZE") / 2**20


def machine() -> str:
    cpu = platform.processor() or platform.machine()
    try:
        with open("/proc/cpuinfo") as f:
            cpu = next(line.split(":", 1)[1].strip() for line in f if line.startswith("model name"))
    except (OSError, StopIteration):
        pass
    mem = os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES") / 2**30
    return f"{cpu}, {os.cpu_count()} cores, {mem:.0f} GiB, Python {platform.python_version()}"


def versions(*names: str) -> str:
    out = []
    for name in names:
        try:
            out.append(f"{name} {version(name)}")
        except PackageNotFoundError:
            out.append(f"{name} (not installed)")
    return ", ".join(out)


def icosphere_arrays(size: str):
    """Vertices and faces of ``spmorph.shapes.icosphere(level)`` as plain writable arrays."""
    import numpy as np

    import spmorph

    mesh = spmorph.shapes.icosphere(int(size))
    return np.array(mesh.vertices), np.array(mesh.faces)


def child(cases: dict[str, Callable], name: str, size: str, repeat: int) -> None:
    fn = cases[name](size)
    before = _rss_mb()
    times = []
    for _ in range(repeat):
        t = time.perf_counter()
        note = fn()
        times.append(time.perf_counter() - t)
    peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
    print(
        json.dumps(
            {"seconds": min(times), "peak_mb": peak - before, "note": note if isinstance(note, str) else ""}
        )
    )


def main(cases: dict[str, Callable], sizes: list[str], *, packages: tuple[str, ...], repeat: int = 3,
         title: str = "") -> None:
    parser = argparse.ArgumentParser(description=title)
    parser.add_argument("--case")
    parser.add_argument("--size", action="append")
    parser.add_argument("--repeat", type=int, default=repeat)
    parser.add_argument("--only", action="append", help="run only these cases")
    args = parser.parse_args()
    if args.case:
        child(cases, args.case, args.size[0], args.repeat)
        return
    print(f"# {title}\n# machine: {machine()}\n# versions: {versions(*packages)}")
    for size in args.size or sizes:
        results = {}
        for name in cases:
            if args.only and name not in args.only:
                continue
            proc = subprocess.run([sys.executable, sys.argv[0], "--case", name, "--size", size,
                                   "--repeat", str(args.repeat)], capture_output=True, text=True)
            if proc.returncode != 0:
                last = (proc.stderr.strip().splitlines() or ["failed"])[-1]
                print(f"  {size:>10} {name:<34} skipped: {last[:100]}")
                continue
            results[name] = json.loads(proc.stdout.strip().splitlines()[-1])
        if not results:
            continue
        best = min(r["seconds"] for r in results.values())
        print(
            f"\n## size {size}\n| case | seconds | x fastest | peak MB above start | note "
            "|\n|---|---|---|---|---|"
        )
        for name, r in results.items():
            print(
                f"| {name} | {r['seconds']:.3f} | {r['seconds'] / best:.2f} | {r['peak_mb']:.0f} | "
                f"{r['note']} |"
            )
        sys.stdout.flush()
