"""The intrinsic Delaunay cotan Laplacian (idt-cotan) beside libigl's and robust-laplacian's.

Target: idt-cotan of a 100,000-vertex mesh in under 3 s.  Sizes
are ``KIND-N``: an ``N``-vertex Fibonacci sphere (the convex hull, nearly
Delaunay: few flips), the same stretched 8x along z (long thin triangles,
many flips), or with 20 % of its edges flipped at random as the robustness
study makes its thin-triangle meshes (the flipped mesh is cached in the
temporary folder).

    python benchmarks/bench_robust.py [--size flipped-100000]
    python benchmarks/bench_robust.py --accuracy   # accuracy and eigensolver time, idt-cotan vs cotan
"""

from __future__ import annotations

import sys
import tempfile
import time
from pathlib import Path

import numpy as np
from _harness import machine, main, versions


def mesh_arrays(size: str) -> tuple[np.ndarray, np.ndarray]:
    import spmorph

    kind, n = size.rsplit("-", 1)
    mesh = spmorph.shapes.fibonacci_sphere(int(n))
    if kind == "delaunay":
        return np.array(mesh.vertices), np.array(mesh.faces)
    if kind == "stretched":
        return np.array(mesh.vertices) * [1.0, 1.0, 8.0], np.array(mesh.faces)
    if kind != "flipped":
        raise SystemExit(f"unknown mesh kind {kind!r}: delaunay, stretched or flipped")
    cache = Path(tempfile.gettempdir()) / f"spmorph-bench-robust-{size}.npz"
    if not cache.exists():
        flipped = spmorph.geometry.random_edge_flips(mesh, int(0.2 * mesh.n_edges), rng=0,
                                                     normal_threshold=0.95, min_angle=2.0)
        np.savez(cache, V=np.asarray(flipped.vertices), F=np.asarray(flipped.faces))
    data = np.load(cache)
    return np.array(data["V"]), np.array(data["F"])


def spmorph_idt(size: str):
    import spmorph
    from spmorph.geometry.intrinsic import intrinsic_delaunay

    V, F = mesh_arrays(size)
    mesh = spmorph.TriMesh(V, F)
    flips = intrinsic_delaunay(mesh.faces, mesh.edge_lengths, mesh.n_vertices).n_flips

    def run():
        spmorph.laplacian(spmorph.TriMesh(V, F), "idt-cotan", mass="mixed")
        return f"new TriMesh each time; {flips} flips ({flips / mesh.n_edges:.1%} of the edges)"

    return run


def spmorph_cotan(size: str):
    import spmorph

    V, F = mesh_arrays(size)

    def run():
        spmorph.laplacian(spmorph.TriMesh(V, F), "cotan", mass="mixed")
        return "new TriMesh each time (no flips: the baseline)"

    return run


def libigl_idt(size: str):
    import igl

    V, F = mesh_arrays(size)

    def run():
        igl.intrinsic_delaunay_cotmatrix(V, F)
        igl.massmatrix(V, F, igl.MASSMATRIX_TYPE_VORONOI)
        return "intrinsic_delaunay_cotmatrix + massmatrix(VORONOI) (mass of the input mesh)"

    return run


def robust_laplacian(size: str):
    import robust_laplacian as rl

    V, F = mesh_arrays(size)

    def run():
        rl.mesh_laplacian(V, F)
        return "tufted cover + intrinsic Delaunay + mollification (lumped mass)"

    return run


def accuracy(meshes: list[tuple[str, object]], k: int = 50) -> None:
    """Robustness study (flips family) with mixed-cot and idt-cotan.

    Also the eigensolver time on a large flipped mesh.
    """
    import spmorph
    from spmorph.studies.robustness import RobustnessConfig, robustness_study

    print(f"# idt-cotan vs cotan on thin-triangle meshes\n# machine: {machine()}\n"
          f"# versions: {versions('spmorph', 'numpy', 'scipy', 'cholespy')}")
    # the flip test these numbers were measured with (every new angle at least 2 degrees)
    cfg = RobustnessConfig(operators=("mixed-cot", "idt-cotan"), families=("flips",), k=k,
                           flip_criterion="min-angle", spheres=(), ellipsoid_axes=(), render=False, seed=0)
    result = robustness_study(meshes, cfg)
    errors = result.table("errors").columns
    timings = result.table("timings").columns
    print(
        f"\n## mean relative error of the first {k} normalized eigenvalues vs the unflipped mesh (same "
        "operator)"
    )
    print(
        "| mesh | flips | mixed-cot mean | idt-cotan mean | mixed-cot max | idt-cotan max "
        "|\n|---|---|---|---|---|---|"
    )
    rows: dict[tuple, dict[str, tuple[float, float]]] = {}
    for i in range(len(errors["dataset"])):
        key = (errors["dataset"][i], errors["family"][i], errors["parameter"][i])
        rows.setdefault(key, {})[errors["operator"][i]] = (errors["mean_error"][i], errors["max_error"][i])
    for (name, fam, p), v in rows.items():
        if fam == "flips" and len(v) == 2:
            (a, am), (b, bm) = v["mixed-cot"], v["idt-cotan"]
            print(f"| {name} | {int(p)} | {a:.2e} | {b:.2e} | {am:.2e} | {bm:.2e} |")
    print(f"\n## seconds to build the operator and to compute {k + 1} eigenpairs (study meshes)")
    print("| mesh | family | flips | operator | build | eigs | min angle |\n|---|---|---|---|---|---|---|")
    for i in range(len(timings["dataset"])):
        print(
            f"| {timings['dataset'][i]} | {timings['family'][i]} | {int(timings['parameter'][i])} | "
            f"{timings['operator'][i]} | {timings['build_seconds'][i]:.3f} | "
            f"{timings['eigs_seconds'][i]:.3f} | "
            f"{timings['min_angle'][i]:.2f} |"
        )
    # one large thin-triangle mesh: where the eigensolver's time would show
    clean = spmorph.TriMesh(*mesh_arrays("delaunay-100000"))
    thin = spmorph.TriMesh(*mesh_arrays("flipped-100000"))
    print(
        f"\n## {k} eigenpairs of 100,000-vertex Fibonacci spheres (mixed mass; best of 3, runs interleaved)"
    )
    print("| mesh | operator | build s | eigs s | mean rel. error vs clean cotan | vs exact l(l+1) |\n"
          "|---|---|---|---|---|---|")
    cases = [("clean", clean, "cotan"), ("20 % flipped", thin, "cotan"), ("20 % flipped", thin, "idt-cotan")]
    best = {c[0] + c[2]: [np.inf, np.inf, None] for c in cases}
    for _ in range(3):
        for label, mesh, method in cases:
            t0 = time.perf_counter()
            op = spmorph.laplacian(mesh, method, mass="mixed")
            t1 = time.perf_counter()
            spec = spmorph.eigs(op, k + 1, blas_threads=1)
            t2 = time.perf_counter()
            b = best[label + method]
            b[0], b[1], b[2] = min(b[0], t1 - t0), min(b[1], t2 - t1), spec.eigenvalues[1:] * op.total_mass
    exact = np.concatenate([np.full(2 * d + 1, d * (d + 1.0)) for d in range(1, 8)])[:k] * 4 * np.pi
    ref = best["cleancotan"][2]
    for label, _, method in cases:
        b0, b1, lam = best[label + method]
        print(f"| {label} | {method} | {b0:.2f} | {b1:.2f} | {np.mean(np.abs(lam / ref - 1)):.2e} | "
              f"{np.mean(np.abs(lam / exact - 1)):.2e} |")


if __name__ == "__main__":
    if "--accuracy" in sys.argv:
        import spmorph

        meshes = [("icosphere", spmorph.shapes.icosphere(4))]
        for name in ("spot", "bob"):
            try:
                meshes.append((name, spmorph.io.datasets.load(name)))
            except spmorph.errors.SpmorphError as exc:
                print(f"# {name} skipped: {exc}")
        accuracy(meshes)
        sys.exit(0)
    main(
        {
            "spmorph idt-cotan+mixed": spmorph_idt,
            "spmorph cotan+mixed (no flips)": spmorph_cotan,
            "libigl intrinsic_delaunay_cotmatrix": libigl_idt,
            "robust-laplacian mesh_laplacian": robust_laplacian,
        },
        ["delaunay-100000", "stretched-100000", "flipped-100000"],
        packages=("spmorph", "numpy", "scipy", "libigl", "robust-laplacian"),
        repeat=3,
        title="intrinsic Delaunay cotan Laplacian of 100,000-vertex spheres (KIND-N)",
    )
