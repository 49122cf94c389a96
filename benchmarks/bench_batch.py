"""Cohort throughput on Dask: 1 vs 2 workers, scheduler overhead per mesh, and a 10,000-mesh estimate.

Targets: 2 workers at least 1.7x the throughput of 1 on 200 meshes
of 5,000 vertices (k = 50); scheduler overhead under 50 ms per mesh; a
written estimate for 10,000 meshes of 50,000 vertices on 32 workers from
measured per-mesh figures.

    python benchmarks/bench_batch.py [--meshes 200] [--vertices 5000]
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
from _harness import machine, versions

import spmorph
from spmorph.batch import BatchConfig, find_inputs, run_batch

CHILD = """
import json, resource, sys, time
from pathlib import Path
from spmorph.batch import BatchConfig, process_mesh
config = BatchConfig(k=50, descriptors=("shapedna", "hks"))
before = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
t = time.perf_counter()
row = process_mesh(sys.argv[1], sys.argv[2], config)
print(json.dumps({"seconds": time.perf_counter() - t, "status": row["status"], "error": row.get("error", ""),
                  "peak_mb": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024}))
"""


def cohort(folder: Path, n: int, vertices: int) -> list[Path]:
    base = spmorph.shapes.fibonacci_sphere(vertices)
    rng = np.random.default_rng(0)
    for i in range(n):
        scale = rng.uniform(0.6, 1.4, 3)
        spmorph.write(folder / f"scan{i:04d}.ply",
                      spmorph.TriMesh(np.asarray(base.vertices) * scale, base.faces))
    return find_inputs([folder])


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--meshes", type=int, default=200)
    parser.add_argument("--vertices", type=int, default=5000)
    parser.add_argument("--large", type=int, default=50000,
                        help="vertices of the per-mesh figure for the estimate")
    args = parser.parse_args()
    print(f"# {__doc__.splitlines()[0]}\n# machine: {machine()}\n# versions: "
          f"{versions('spmorph', 'dask', 'distributed', 'numpy', 'scipy', 'cholespy')}")
    config = BatchConfig(k=50, descriptors=("shapedna", "hks"))
    with tempfile.TemporaryDirectory() as tmp:
        root = Path(tmp)
        (root / "scans").mkdir()
        paths = cohort(root / "scans", args.meshes, args.vertices)
        from distributed import Client

        from spmorph.batch import local_cluster

        rates, overhead = {}, 0.0
        for workers in (1, 2):
            t = time.perf_counter()
            with local_cluster(workers) as cluster, Client(cluster) as client:
                start = time.perf_counter() - t
                t = time.perf_counter()
                result = run_batch(paths, root / f"out{workers}", config, client=client)
                seconds = time.perf_counter() - t
                assert not result.failed, result.failed[:1]
                rates[workers] = len(paths) / seconds
                print(f"{workers} worker(s): {len(paths)} meshes of {args.vertices} vertices in "
                      f"{seconds:.1f} s ({rates[workers]:.2f} meshes/s; the cluster started in {start:.1f} s "
                      "before)")
                if workers == 2:
                    t = time.perf_counter()
                    rerun = run_batch(paths, root / "out2", config, client=client)
                    overhead = (time.perf_counter() - t) / len(paths)
                    assert all(r["status"] == "cached" for r in rerun.rows)
        print(f"speed-up with 2 workers: {rates[2] / rates[1]:.2f}x (target >= 1.7x)")
        print(f"rerun with every result current: {1000 * overhead:.1f} ms per mesh of wall time on 2 workers "
              "(scheduling, hashing the input, reading its result; target < 50 ms)")
        big = root / "big"
        big.mkdir()
        (path,) = cohort(big, 1, args.large)
        proc = subprocess.run([sys.executable, "-c", CHILD, str(path), str(root / "bigout")],
                              capture_output=True, text=True, check=True)
        one = json.loads(proc.stdout.strip().splitlines()[-1])
        hours = 10_000 * one["seconds"] / 32 / 3600
        print(f"one mesh of {args.large} vertices: {one['seconds']:.1f} s, peak {one['peak_mb']:.0f} MB "
              f"({one['status']})")
        print(f"estimate, 10,000 such meshes on 32 workers (one thread each): {hours:.1f} h of wall time and "
              f"{one['peak_mb'] / 1024:.1f} GB per worker ({32 * one['peak_mb'] / 1024:.0f} GB in all), "
              "if each worker runs as fast as this one")


if __name__ == "__main__":
    main()
