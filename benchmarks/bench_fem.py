"""Higher-order finite elements: accuracy per time against P1, and assembly cost against P1.

Targets (issue: higher-order FEM):

* P2 curved on the 10,242-vertex icosphere (40,962 degrees of freedom): the
  first 49 non-zero eigenvalues at least as accurate as P1 (cotan +
  barycentric mass) on the 163,842-vertex icosphere, in at most half its time
  (assembly + eigs, same run);
* assembly of P2 on the 163,842-vertex icosphere within 3x the P1 assembly
  (printed after the assembly table: P2 with the default geometry against
  P1 through the same finite-element code and against the cotangent code).

Each case runs in a fresh process; times are the best of ``--repeat``, as
wall-clock seconds and as CPU seconds of the process (the latter less
disturbed by other jobs on a shared machine, though memory-bandwidth
contention still inflates it).

    python benchmarks/bench_fem.py [--repeat 3] [--only NAME]
"""

from __future__ import annotations

import argparse
import json
import os
import resource
import subprocess
import sys
import time

import numpy as np
from _harness import _rss_mb, icosphere_arrays, machine, versions


def _error(spec) -> str:
    import spmorph

    exact = spmorph.shapes.sphere_spectrum(50)[1:]
    rel = np.abs(spec.eigenvalues[1:] - exact) / exact
    return f"max rel error {rel.max():.2e} ({spec.n} dofs, {spec.solver.factorization})"


def _solve(level: int, method: str, options: dict):
    import spmorph

    V, F = icosphere_arrays(str(level))
    if options.get("project") == "sphere":
        options = {**options, "project": spmorph.shapes.sphere_projection()}

    def run():
        op = spmorph.laplacian(spmorph.TriMesh(V, F), method, **options)
        return _error(spmorph.eigs(op, k=50))

    return run


def _assemble(level: int, method: str, options: dict, *, cached: bool):
    import spmorph

    V, F = icosphere_arrays(str(level))
    if options.get("project") == "sphere":
        options = {**options, "project": spmorph.shapes.sphere_projection()}
    mesh = spmorph.TriMesh(V, F)
    if cached:
        spmorph.laplacian(mesh, method, **options)  # edges, lengths, normals and the CSR pattern stay on the mesh

    def run():
        op = spmorph.laplacian(mesh if cached else spmorph.TriMesh(V, F), method, **options)
        return f"{op.n} unknowns, {op.stiffness.nnz} nonzeros" + ("" if cached else ", new TriMesh each time")

    return run


EIGS = {
    "P1 cotan + barycentric, 163,842 vertices": lambda: _solve(7, "cotan", {"mass": "barycentric"}),
    "P2 curved (exact sphere), 10,242 vertices": lambda: _solve(5, "fem", {"order": 2, "project": "sphere"}),
    "P2 curved (PN estimate), 10,242 vertices": lambda: _solve(5, "fem", {"order": 2}),
    "P3 curved (exact sphere), 2,562 vertices": lambda: _solve(4, "fem", {"order": 3, "project": "sphere"}),
}
ASSEMBLY = {}
for _cached in (True, False):
    _tag = "mesh built" if _cached else "new mesh"
    ASSEMBLY.update({
        f"P1 cotan + FEM mass, {_tag}": lambda c=_cached: _assemble(7, "cotan", {"mass": "fem"}, cached=c),
        f"P1 fem order=1, {_tag}": lambda c=_cached: _assemble(7, "fem", {"order": 1}, cached=c),
        f"P2 flat, {_tag}": lambda c=_cached: _assemble(7, "fem", {"order": 2, "geometry": "flat"}, cached=c),
        f"P2 curved (exact sphere), {_tag}": lambda c=_cached: _assemble(7, "fem", {"order": 2, "project": "sphere"},
                                                                          cached=c),
        f"P2 curved (PN estimate), {_tag}": lambda c=_cached: _assemble(7, "fem", {"order": 2}, cached=c),
        f"P3 curved (exact sphere), {_tag}": lambda c=_cached: _assemble(7, "fem", {"order": 3, "project": "sphere"},
                                                                          cached=c),
        # the same number of unknowns as P1 on the 163,842-vertex mesh
        f"P2 curved (exact sphere) on 40,962 vertices, {_tag}":
            lambda c=_cached: _assemble(6, "fem", {"order": 2, "project": "sphere"}, cached=c),
    })
GROUPS = {"eigenvalues (assembly + eigs, k = 50)": EIGS,
          "assembly on the 163,842-vertex icosphere (and P2 with as many unknowns)": ASSEMBLY}
CASES = {name: (lambda size, f=f: f()) for group in GROUPS.values() for name, f in group.items()}


def child(name: str, repeat: int) -> None:
    fn = CASES[name]("")
    before = _rss_mb()
    wall, cpu = [], []
    note = ""
    for _ in range(repeat):
        t, c = time.perf_counter(), time.process_time()
        note = fn()
        wall.append(time.perf_counter() - t)
        cpu.append(time.process_time() - c)
    peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
    print(json.dumps({"seconds": min(wall), "cpu": min(cpu), "peak_mb": peak - before, "note": note}))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--case")
    parser.add_argument("--size", action="append")
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--only", action="append", help="run only cases whose name contains this")
    args = parser.parse_args()
    if args.case:
        child(args.case, args.repeat)
        return
    print(f"# {__doc__.splitlines()[0]}\n# machine: {machine()}\n# versions: "
          f"{versions('numpy', 'scipy', 'cholespy', 'threadpoolctl')}\n# load before: {os.getloadavg()}")
    for title, group in GROUPS.items():
        results = {}
        for name in group:
            if args.only and not any(o in name for o in args.only):
                continue
            proc = subprocess.run([sys.executable, sys.argv[0], "--case", name, "--repeat",
                                   str(1 if group is EIGS else args.repeat)], capture_output=True, text=True)
            if proc.returncode != 0:
                print(f"  {name}: failed: {(proc.stderr.strip().splitlines() or ['?'])[-1][:200]}")
                continue
            results[name] = json.loads(proc.stdout.strip().splitlines()[-1])
        if not results:
            continue
        first = next(iter(results.values()))
        print(f"\n## {title}\n| case | wall s | x first | CPU s | x first | peak MB above start | note |\n"
              "|---|---|---|---|---|---|---|")
        for name, r in results.items():
            print(f"| {name} | {r['seconds']:.3f} | {r['seconds'] / first['seconds']:.2f} | {r['cpu']:.3f} | "
                  f"{r['cpu'] / first['cpu']:.2f} | {r['peak_mb']:.0f} | {r['note']} |")
        if group is ASSEMBLY:
            _target_ratios(results)
        sys.stdout.flush()
    print(f"\n# load after: {os.getloadavg()}")


def _target_ratios(results: dict) -> None:
    """The assembly target: P2 with the default geometry (curved; the PN estimate without a projection) within 3x P1."""
    for tag in ("mesh built", "new mesh"):
        p2 = results.get(f"P2 curved (PN estimate), {tag}")
        for p1_name in (f"P1 fem order=1, {tag}", f"P1 cotan + FEM mass, {tag}"):
            p1 = results.get(p1_name)
            if p2 and p1:
                print(f"target (within 3x): P2 default / {p1_name}: {p2['seconds'] / p1['seconds']:.2f}x wall, "
                      f"{p2['cpu'] / p1['cpu']:.2f}x CPU")


if __name__ == "__main__":
    main()
