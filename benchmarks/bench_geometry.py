"""Building a TriMesh with all derived quantities (the target: under 2 s and 1.5 GB at 655,362 vertices).

Run from the repository root::

    python benchmarks/bench_geometry.py [--size 8]
"""

from __future__ import annotations

from _harness import icosphere_arrays, main

DERIVED = ("edge_lengths", "face_areas", "face_normals", "corner_angles", "cotangents", "edges",
           "vertex_faces", "boundary_edges", "n_boundary_loops", "n_components", "euler_characteristic",
           "genus", "quality")


def spmorph_all_derived(size: str):
    import spmorph

    V, F = icosphere_arrays(size)

    def run():
        mesh = spmorph.TriMesh(V, F)
        for name in DERIVED:
            getattr(mesh, name)
        return f"{mesh.n_vertices} vertices"

    return run


def trimesh_comparable(size: str):
    import trimesh

    V, F = icosphere_arrays(size)

    def run():
        m = trimesh.Trimesh(V, F, process=False)
        m.edges_unique, m.area_faces, m.face_angles, m.face_normals, m.euler_number, m.vertex_faces  # noqa: B018
        return "edges, areas, angles, normals, euler, vertex_faces"

    return run


if __name__ == "__main__":
    main({"spmorph TriMesh + all derived": spmorph_all_derived, "trimesh (similar set)": trimesh_comparable},
         ["7", "8"], packages=("spmorph", "numpy", "scipy", "trimesh"), repeat=3,
         title="TriMesh with all derived quantities on icospheres (size = level)")
