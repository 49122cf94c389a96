"""Edits that keep a surface but change its mesh: random edge flips and decimation.

:func:`random_edge_flips` changes the connectivity of a fixed vertex set;
:func:`decimate` removes vertices, by quadric error (Garland & Heckbert,
through VTK) or at random among flat vertices (our own edge collapses, after
Schroeder, Zarge & Lorensen).  Both feed the robustness study of Dyer, Zhang
& Möller (2007), :mod:`spmorph.studies.robustness`.
"""

from __future__ import annotations

import logging
import math
from collections.abc import Sequence
from typing import Literal

import numpy as np
import scipy.sparse as sp

from .._optional import require
from .._typing import IntArray, RngLike
from ..errors import ConvergenceError, MeshError, OptionError, check_choice, check_integer
from .mesh import TriMesh

__all__ = ["random_edge_flips", "decimate", "DECIMATION_METHODS", "DECIMATION_RTOL", "FLIP_CRITERIA"]

log = logging.getLogger(__name__)

DecimationMethod = Literal["quadric", "random"]
FlipCriterion = Literal["min-angle", "subtended"]
#: The angle tests of :func:`random_edge_flips`: every new angle at least ``min_angle``, or the angles that
#: the new edge subtends at most ``max_subtended_angle`` (Dyer, Zhang & Möller's test).
FLIP_CRITERIA: tuple[str, ...] = ("min-angle", "subtended")
DECIMATION_METHODS: tuple[str, ...] = ("quadric", "random")
#: The relative vertex-count tolerance :func:`decimate` guarantees (else it raises).
DECIMATION_RTOL = 0.02


# -- edge flips ----------------------------------------------------------------


def _twins(faces: np.ndarray) -> np.ndarray:
    """Twin of each half-edge ``h = 3f + c`` (from ``F[f, c]`` to ``F[f, c+1]``); ``-1`` on the boundary."""
    m = faces.shape[0]
    tail = faces.ravel()
    head = faces[:, [1, 2, 0]].ravel()
    n = np.int64(max(int(faces.max(initial=0)) + 1, 1))
    key = tail * n + head
    rev = head * n + tail
    order = np.argsort(key)
    pos = np.searchsorted(key[order], rev)
    pos = np.minimum(pos, 3 * m - 1)
    found = key[order][pos] == rev
    return np.where(found, order[pos], -1).astype(np.int64)


def _check_flip_input(mesh: TriMesh) -> None:
    from .validation import inspect

    problems = inspect(mesh, checks=("non_manifold_edges", "non_manifold_vertices", "orientation"))
    if problems:
        raise problems[0].exception()


def _cross(u: tuple[float, float, float], v: tuple[float, float, float]) -> tuple[float, float, float]:
    return (u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0])


def _unit_normal(p: list[float], q: list[float], r: list[float]) -> tuple[float, float, float] | None:
    n = _cross((q[0] - p[0], q[1] - p[1], q[2] - p[2]), (r[0] - p[0], r[1] - p[1], r[2] - p[2]))
    s = math.sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2])
    return None if s == 0.0 else (n[0] / s, n[1] / s, n[2] / s)


def _min_angle(p: list[float], q: list[float], r: list[float]) -> float:
    """Smallest interior angle (radians) of triangle pqr."""
    def ang(a: list[float], b: list[float], c: list[float]) -> float:
        u = (b[0] - a[0], b[1] - a[1], b[2] - a[2])
        v = (c[0] - a[0], c[1] - a[1], c[2] - a[2])
        cr = _cross(u, v)
        return math.atan2(math.sqrt(cr[0] ** 2 + cr[1] ** 2 + cr[2] ** 2),
                          u[0] * v[0] + u[1] * v[1] + u[2] * v[2])

    return min(ang(p, q, r), ang(q, r, p), ang(r, p, q))


def _angle_at(a: list[float], b: list[float], c: list[float]) -> float:
    """The angle (radians) at ``a`` between ``b − a`` and ``c − a``: what segment bc subtends at a."""
    u = (b[0] - a[0], b[1] - a[1], b[2] - a[2])
    v = (c[0] - a[0], c[1] - a[1], c[2] - a[2])
    cr = _cross(u, v)
    return math.atan2(math.sqrt(cr[0] ** 2 + cr[1] ** 2 + cr[2] ** 2),
                      u[0] * v[0] + u[1] * v[1] + u[2] * v[2])


def _dot(u: tuple[float, float, float], v: tuple[float, float, float]) -> float:
    return u[0] * v[0] + u[1] * v[1] + u[2] * v[2]


def random_edge_flips(
    mesh: TriMesh,
    n_flips: int,
    *,
    rng: RngLike = None,
    normal_threshold: float = 0.95,
    min_angle: float = 2.0,
    snapshots: Sequence[int] | None = None,
    return_flips: bool = False,
    criterion: FlipCriterion = "min-angle",
    max_subtended_angle: float = 150.0,
) -> TriMesh | tuple[TriMesh, ...] | tuple[TriMesh | tuple[TriMesh, ...], IntArray]:
    """Flip ``n_flips`` random interior edges, one after another, on a fixed vertex set.

    An edge ``ab`` between faces ``abc`` and ``bad`` becomes ``cd`` (faces
    ``cad`` and ``dbc``, orientation kept) when

    * the unit normals of ``abc`` and ``bad`` have a dot product above
      ``normal_threshold`` (the two faces are nearly coplanar, so the flip
      barely moves the surface), and so do those of the new faces (which
      rules out folding a non-convex quad);
    * with ``criterion="min-angle"`` (the default), every angle of the two
      new triangles is at least ``min_angle`` degrees; with
      ``criterion="subtended"`` (Dyer, Zhang & Möller's test), the angles
      that the new edge ``cd`` subtends at ``a`` and at ``b`` (the angles of
      the new triangles opposite it) are at most ``max_subtended_angle``
      degrees, so that neither new triangle is nearly flat;
    * ``cd`` is not an edge already (that would make the mesh non-manifold);
    * neither ``ab`` nor ``cd`` took part in an earlier flip: every vertex
      pair is flipped away or created at most once, so no edge is flipped
      twice and no flip is undone.

    Candidates are the edges of the input in a random order, visited again
    (in a new order) while flips still succeed, until ``n_flips`` are done.

    Parameters
    ----------
    mesh : TriMesh
        Edge-manifold and consistently oriented (checked); boundary edges are
        never flipped.
    n_flips : int
        Number of flips, ``>= 0``.
    rng : int, Generator or None
        Seeds the random order (:func:`numpy.random.default_rng`).
    normal_threshold : float, default 0.95
        In ``[-1, 1)``; ``0.95`` allows about 18° between the two faces.
    min_angle : float, default 2.0
        Degrees, in ``[0, 60)``; small values allow the thin triangles that
        flips are meant to create.
    snapshots : sequence of int, optional
        Flip counts (each ``<= n_flips``) after which to keep a copy; then a
        tuple of meshes, one per count in the given order, is returned.
    return_flips : bool, default False
        Also return the ``(k, 4)`` array of flips ``(a, b, c, d)``: edge
        ``ab`` was replaced by ``cd``, in order.
    criterion : {"min-angle", "subtended"}, default "min-angle"
        Which angle test a flip must pass (see above); ``min_angle`` applies
        to the first, ``max_subtended_angle`` to the second.
    max_subtended_angle : float, default 150.0
        Degrees, in ``(60, 180)``: the largest angle the new edge may
        subtend at either of the old edge's ends (``criterion="subtended"``).

    Returns
    -------
    TriMesh or tuple of TriMesh
        Same vertices (and colours, UVs), new faces; Euler characteristic,
        manifoldness and orientation unchanged.  With ``return_flips``, a
        pair ``(meshes, flips)``.

    Raises
    ------
    MeshError
        The mesh is not edge-manifold or not consistently oriented.
    OptionError
        Bad ``n_flips``, thresholds or snapshots.
    ConvergenceError
        Fewer than ``n_flips`` flips satisfy the constraints; ``converged``
        says how many were done.

    Notes
    -----
    The connectivity is a half-edge structure in flat arrays (face corners
    and twin indices) plus a hash of the current edges, so each flip costs
    O(1): it rewrites two faces and the twins of the four edges around them.
    The flips are sequential by nature (each changes what the next may do),
    so the loop over flips is in Python, with O(1) work per flip.

    References
    ----------
    R. Dyer, H. Zhang and T. Möller, "An investigation of the spectral
    robustness of mesh Laplacians", Computers & Graphics 2007 (the edge-flip
    experiments).

    Examples
    --------
    >>> from spmorph.geometry import shapes
    >>> sphere = shapes.icosphere(3)
    >>> flipped = random_edge_flips(sphere, 50, rng=0)
    >>> flipped.n_vertices == sphere.n_vertices, flipped.euler_characteristic
    (True, 2)
    >>> int((np.sort(flipped.faces, axis=1)[:, None] != np.sort(sphere.faces, axis=1)).any(-1).all(-1).sum())
    100
    """
    n_flips = check_integer("n_flips", n_flips, minimum=0)
    if not -1.0 <= float(normal_threshold) < 1.0:
        raise OptionError(f"normal_threshold must lie in [-1, 1); got {normal_threshold}")
    if not 0.0 <= float(min_angle) < 60.0:
        raise OptionError(f"min_angle must lie in [0, 60) degrees; got {min_angle}")
    check_choice("criterion", criterion, FLIP_CRITERIA)
    if not 60.0 < float(max_subtended_angle) < 180.0:
        raise OptionError(f"max_subtended_angle must lie in (60, 180) degrees; got {max_subtended_angle}")
    subtended = criterion == "subtended"
    subtended_max = math.radians(float(max_subtended_angle))
    marks = sorted({int(s) for s in snapshots}) if snapshots is not None else [n_flips]
    if snapshots is not None and (not marks or marks[0] < 0 or marks[-1] > n_flips):
        raise OptionError(f"snapshots must be flip counts in 0..n_flips={n_flips}; got {list(snapshots)}")
    _check_flip_input(mesh)
    gen = np.random.default_rng(rng)
    cos_min = float(normal_threshold)
    angle_min = math.radians(float(min_angle))

    F_np = np.array(mesh.faces, dtype=np.int64)
    twin = _twins(F_np).tolist()
    F = F_np.ravel().tolist()  # F[3 f + c]
    P = np.asarray(mesh.vertices).tolist()
    n = max(mesh.n_vertices, 1)
    # half-edge of each current edge (unordered vertex pair key)
    he_of: dict[int, int] = {}
    for h, (t, hd) in enumerate(zip(F, F_np[:, [1, 2, 0]].ravel().tolist(), strict=True)):
        he_of.setdefault(min(t, hd) * n + max(t, hd), h)
    touched: set[int] = set()
    candidates = np.asarray(mesh.edges, dtype=np.int64)
    cand_keys = (candidates[:, 0] * n + candidates[:, 1]).tolist()

    kept: dict[int, TriMesh] = {}
    flips: list[tuple[int, int, int, int]] = []

    def snapshot() -> TriMesh:
        return mesh.replace(faces=np.asarray(F, dtype=np.int64).reshape(-1, 3))

    if 0 in marks:
        kept[0] = mesh
    done = 0
    while done < n_flips:
        before = done
        for idx in gen.permutation(len(cand_keys)).tolist():
            key = cand_keys[idx]
            if key in touched:
                continue
            h = he_of[key]
            t = twin[h]
            if t < 0:
                continue
            f, i = divmod(h, 3)
            g, j = divmod(t, 3)
            a, b, c = F[3 * f + i], F[3 * f + (i + 1) % 3], F[3 * f + (i + 2) % 3]
            d = F[3 * g + (j + 2) % 3]
            if c == d:
                continue
            new_key = min(c, d) * n + max(c, d)
            if new_key in he_of or new_key in touched:
                continue
            pa, pb, pc, pd = P[a], P[b], P[c], P[d]
            n1, n2 = _unit_normal(pa, pb, pc), _unit_normal(pb, pa, pd)
            if n1 is None or n2 is None or _dot(n1, n2) <= cos_min:
                continue
            m1, m2 = _unit_normal(pc, pa, pd), _unit_normal(pd, pb, pc)
            if m1 is None or m2 is None or _dot(m1, m2) <= cos_min:
                continue
            if subtended:
                if _angle_at(pa, pc, pd) > subtended_max or _angle_at(pb, pd, pc) > subtended_max:
                    continue
            elif _min_angle(pc, pa, pd) < angle_min or _min_angle(pd, pb, pc) < angle_min:
                continue
            # the four outer half-edges and their twins, before rewriting
            h_ca, h_bc = 3 * f + (i + 2) % 3, 3 * f + (i + 1) % 3
            h_ad, h_db = 3 * g + (j + 1) % 3, 3 * g + (j + 2) % 3
            t_ca, t_bc, t_ad, t_db = twin[h_ca], twin[h_bc], twin[h_ad], twin[h_db]
            # face f becomes (c, a, d), face g becomes (d, b, c)
            F[3 * f], F[3 * f + 1], F[3 * f + 2] = c, a, d
            F[3 * g], F[3 * g + 1], F[3 * g + 2] = d, b, c
            for new_h, old_twin, u, v in ((3 * f, t_ca, c, a), (3 * f + 1, t_ad, a, d),
                                          (3 * g, t_db, d, b), (3 * g + 1, t_bc, b, c)):
                twin[new_h] = old_twin
                if old_twin >= 0:
                    twin[old_twin] = new_h
                he_of[min(u, v) * n + max(u, v)] = new_h
            twin[3 * f + 2], twin[3 * g + 2] = 3 * g + 2, 3 * f + 2
            del he_of[key]
            he_of[new_key] = 3 * f + 2
            touched.add(key)
            touched.add(new_key)
            flips.append((a, b, c, d))
            done += 1
            if done in marks:
                kept[done] = snapshot()
            if done == n_flips:
                break
        if done == before:
            break
    if done < n_flips:
        raise ConvergenceError(
            f"only {done} of {n_flips} edge flips satisfy the constraints "
            f"(normal_threshold={normal_threshold}, "
            + (f"max_subtended_angle={max_subtended_angle}°" if subtended else f"min_angle={min_angle}°")
            + ", each vertex pair once); ask for fewer flips or relax the thresholds",
            converged=done,
        )
    result: TriMesh | tuple[TriMesh, ...]
    result = tuple(kept[int(s)] for s in snapshots) if snapshots is not None else kept[n_flips]
    if return_flips:
        return result, np.asarray(flips, dtype=np.int64).reshape(-1, 4)
    return result


# -- decimation ------------------------------------------------------------------


def _target_count(mesh: TriMesh, target_vertices: int) -> int:
    target = check_integer("target_vertices", target_vertices)
    if not 4 <= target <= mesh.n_vertices:
        raise OptionError(f"target_vertices must lie in 4..{mesh.n_vertices} (the mesh's vertex count); "
                          f"got {target}")
    return target


def _finish(mesh: TriMesh, vertices: np.ndarray, faces: np.ndarray, method: str) -> TriMesh:
    """Drop unreferenced vertices, then check that the result is a manifold, oriented mesh."""
    from .validation import clean, inspect

    out, _ = clean(TriMesh(vertices, faces), degenerate="drop", duplicate_faces="drop")
    problems = inspect(out, checks=("non_manifold_edges", "non_manifold_vertices", "orientation"))
    if problems:
        raise MeshError(f"decimation ({method}) produced a mesh that is not manifold: {problems[0].message}",
                        faces=problems[0].faces, vertices=problems[0].vertices)
    if out.euler_characteristic != mesh.euler_characteristic:
        log.info("decimation (%s) changed the Euler characteristic from %d to %d", method,
                 mesh.euler_characteristic, out.euler_characteristic)
    return out


def _quadric(mesh: TriMesh, target: int) -> TriMesh:
    pv = require("pyvista", "viz", purpose="quadric decimation (VTK's vtkQuadricDecimation)")
    F = np.asarray(mesh.faces)
    poly = pv.PolyData(np.asarray(mesh.vertices), np.hstack([np.full((F.shape[0], 1), 3), F]).ravel())
    reduction = 1.0 - target / mesh.n_vertices
    best: TriMesh | None = None
    for _ in range(4):  # VTK's reduction counts triangles; correct it until the vertex count is close
        if reduction <= 0.0:
            return mesh
        out = poly.decimate(min(reduction, 0.999), volume_preservation=False)
        faces = np.asarray(out.faces).reshape(-1, 4)[:, 1:]
        result = _finish(mesh, np.asarray(out.points, dtype=np.float64), faces, "quadric")
        if best is None or abs(result.n_vertices - target) < abs(best.n_vertices - target):
            best = result
        if abs(result.n_vertices - target) <= 0.25 * DECIMATION_RTOL * target:
            break
        kept = 1.0 - reduction
        reduction = 1.0 - kept * target / result.n_vertices
    if best is None:  # the loop above runs at least once; kept for the type checker
        raise ConvergenceError(f"quadric decimation to {target} vertices produced no mesh", converged=0)
    return best


def _vertex_normals(V: np.ndarray, F: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    N = np.cross(V[F[:, 1]] - V[F[:, 0]], V[F[:, 2]] - V[F[:, 0]])
    vn = np.zeros_like(V)
    for c in range(3):
        np.add.at(vn, F[:, c], N)
    fn = N / np.maximum(np.linalg.norm(N, axis=1, keepdims=True), 1e-300)
    vn /= np.maximum(np.linalg.norm(vn, axis=1, keepdims=True), 1e-300)
    return vn, fn


def _random_removal(mesh: TriMesh, target: int, rng: RngLike, curvature_threshold: float,
                    min_angle: float) -> TriMesh:
    """Remove random flat vertices by half-edge collapse, in rounds of 2-ring-independent vertices."""
    gen = np.random.default_rng(rng)
    V = np.asarray(mesh.vertices)
    F = np.array(mesh.faces, dtype=np.int64)
    n = mesh.n_vertices
    alive = np.ones(n, dtype=bool)
    n_alive = n
    cos_curv = math.cos(math.radians(curvature_threshold))
    sin_min = math.sin(math.radians(min_angle))
    boundary = np.zeros(n, dtype=bool)
    boundary[np.asarray(mesh.boundary_edges).ravel()] = True
    while n_alive > target:
        m = F.shape[0]
        vn, fn = _vertex_normals(V, F)
        rows = F.ravel()
        cols = np.repeat(np.arange(m), 3)
        VF = sp.csr_array((np.ones(3 * m), (rows, cols)), shape=(n, m))
        # flatness: every incident face normal within curvature_threshold of the vertex normal
        dev = np.ones(n)
        np.minimum.at(dev, rows, np.einsum("ij,ij->i", fn[cols], vn[rows]))
        E = np.concatenate([F[:, [0, 1]], F[:, [1, 2]], F[:, [2, 0]]])
        A = sp.csr_array((np.ones(E.shape[0]), (E[:, 0], E[:, 1])), shape=(n, n))
        A = ((A + A.T) > 0).astype(np.float64)
        degree = np.asarray(A.sum(axis=1)).ravel()
        eligible = alive & ~boundary & (dev >= cos_curv) & (degree >= 4)
        if not eligible.any():
            break
        # Luby-style selection: a vertex is taken when its random priority is the largest in its 2-ring
        prio = gen.random(n) + 1.0
        prio[~eligible] = 0.0
        A1 = A + sp.eye_array(n, format="csr")
        A2 = ((A1 @ A1) > 0).astype(np.float64)
        best2 = np.asarray(A2.multiply(prio[None, :]).max(axis=1).toarray()).ravel()
        chosen = np.flatnonzero(eligible & (prio >= best2))
        # candidate collapses v -> u over every neighbour u of a chosen vertex
        Ac = A[chosen]
        pv_, pu = Ac.nonzero()
        v_of, u_of = chosen[pv_], pu
        common = np.asarray((A[v_of].multiply(A[u_of])).sum(axis=1)).ravel()
        ok = common == 2  # the link condition for an interior edge of a closed manifold patch
        # faces of v that survive (do not contain u) with v replaced by u: normal and angle checks
        VFc = VF[v_of]
        pair_idx, face_idx = VFc.nonzero()
        Ff = F[face_idx]
        u_rep = u_of[pair_idx]
        has_u = (Ff == u_rep[:, None]).any(axis=1)
        keep = ~has_u
        pair_idx, face_idx, Ff, u_rep = pair_idx[keep], face_idx[keep], Ff[keep], u_rep[keep]
        Fn = np.where(Ff == v_of[pair_idx][:, None], u_rep[:, None], Ff)
        P0, P1, P2 = V[Fn[:, 0]], V[Fn[:, 1]], V[Fn[:, 2]]
        Nn = np.cross(P1 - P0, P2 - P0)
        area2 = np.linalg.norm(Nn, axis=1)
        good_normal = np.einsum("ij,ij->i", Nn, fn[face_idx]) > 0.5 * area2
        e0 = np.linalg.norm(P2 - P1, axis=1)
        e1 = np.linalg.norm(P0 - P2, axis=1)
        e2 = np.linalg.norm(P1 - P0, axis=1)
        # sin of the smallest angle = 2A / (product of the two longest edges)
        lengths = np.sort(np.stack([e0, e1, e2], axis=1), axis=1)
        sin_small = area2 / np.maximum(lengths[:, 1] * lengths[:, 2], 1e-300)
        face_ok = good_normal & (sin_small >= sin_min)
        bad = np.bincount(pair_idx[~face_ok], minlength=v_of.size) > 0
        ok &= ~bad
        # the worst new angle of each valid pair decides which neighbour a vertex collapses into
        score = np.full(v_of.size, np.inf)
        np.minimum.at(score, pair_idx, sin_small)
        score[~ok] = -np.inf
        order = np.lexsort((-score, v_of))
        first = np.ones(order.size, dtype=bool)
        first[1:] = v_of[order][1:] != v_of[order][:-1]
        pick = order[first]
        pick = pick[ok[pick]]
        if pick.size == 0:
            break
        need = n_alive - target
        if pick.size > need:
            pick = gen.choice(pick, size=need, replace=False)
        vs, us = v_of[pick], u_of[pick]
        mapping = np.arange(n)
        mapping[vs] = us
        F = mapping[F]
        F = F[(F[:, 0] != F[:, 1]) & (F[:, 1] != F[:, 2]) & (F[:, 2] != F[:, 0])]
        alive[vs] = False
        n_alive -= vs.size
    if n_alive > target * (1.0 + DECIMATION_RTOL):
        raise ConvergenceError(
            f"random decimation stopped at {n_alive} vertices (asked for {target}): no more vertices are "
            f"flatter than curvature_threshold={curvature_threshold}° with a valid collapse; "
            "raise the threshold",
            converged=n - n_alive,
        )
    out = _finish(mesh, V, F, "random")
    return out


def decimate(
    mesh: TriMesh,
    target_vertices: int,
    *,
    method: DecimationMethod = "quadric",
    rng: RngLike = None,
    curvature_threshold: float = 30.0,
    min_angle: float = 1.0,
) -> TriMesh:
    """A coarser mesh of the same surface with about ``target_vertices`` vertices.

    Parameters
    ----------
    mesh : TriMesh
        Edge-manifold, consistently oriented.
    target_vertices : int
        In ``4 .. mesh.n_vertices``.  The result has
        ``|n − target| <= DECIMATION_RTOL · target`` vertices (2 %), or an
        error is raised; ``"random"`` hits the target exactly.
    method : {"quadric", "random"}
        ``"quadric"``: quadric error metrics (Garland & Heckbert 1997) through
        VTK's ``vtkQuadricDecimation`` (pyvista's ``PolyData.decimate``);
        VTK's reduction counts triangles, so the reduction is corrected (up
        to four runs) until the vertex count is within a quarter of the
        tolerance, and the closest run is kept.  Vertices move (optimal
        quadric positions).
        ``"random"``: random removal of flat vertices (Schroeder, Zarge &
        Lorensen 1992: remove a vertex whose neighbourhood is nearly planar,
        then retriangulate its hole), as Dyer et al. used for their second
        family.  Our own implementation: each removal is a half-edge
        collapse into a neighbour (the hole is re-triangulated as a fan from
        that neighbour), done in rounds of random vertices that are pairwise
        at least three edges apart, so a round's collapses are independent
        and vectorized.  A vertex is removable when it is interior, has
        degree >= 4, every incident face normal lies within
        ``curvature_threshold`` degrees of its vertex normal, and the
        collapse passes the link condition (the edge's endpoints share
        exactly two neighbours), flips no face normal by more than 60° and
        leaves no angle below ``min_angle`` degrees.  Among its valid
        neighbours it collapses into the one with the best worst angle.
        Surviving vertices keep their positions (a subset of the input's).
    rng : int, Generator or None
        Seeds ``"random"``.
    curvature_threshold, min_angle : float
        Degrees; ``"random"`` only.

    Returns
    -------
    TriMesh
        Cleaned (no unreferenced vertices, no degenerate or duplicate faces),
        edge- and vertex-manifold and consistently oriented (checked).
        Colours and UVs are dropped.

    Raises
    ------
    OptionError
        Bad target or method.
    MeshError
        The result is not manifold (VTK can produce that on meshes with
        features thinner than the target resolution).
    ConvergenceError
        The vertex count could not be brought within the tolerance.

    References
    ----------
    M. Garland and P. S. Heckbert, "Surface simplification using quadric
    error metrics", SIGGRAPH 1997.
    W. J. Schroeder, J. A. Zarge and W. E. Lorensen, "Decimation of triangle
    meshes", SIGGRAPH 1992.
    R. Dyer, H. Zhang and T. Möller, "An investigation of the spectral
    robustness of mesh Laplacians", Computers & Graphics 2007.

    Examples
    --------
    >>> from spmorph.geometry import shapes
    >>> sphere = shapes.icosphere(4)
    >>> coarse = decimate(sphere, 1000, method="random", rng=0)
    >>> coarse.n_vertices, coarse.euler_characteristic
    (1000, 2)
    """
    check_choice("decimation method", method, DECIMATION_METHODS)
    target = _target_count(mesh, target_vertices)
    _check_flip_input(mesh)
    if target == mesh.n_vertices:
        return mesh.replace(colors=None, uvs=None)
    if method == "quadric":
        out = _quadric(mesh, target)
    else:
        if not 0.0 < curvature_threshold <= 90.0:
            raise OptionError(f"curvature_threshold must lie in (0, 90] degrees; got {curvature_threshold}")
        if not 0.0 <= min_angle < 60.0:
            raise OptionError(f"min_angle must lie in [0, 60) degrees; got {min_angle}")
        out = _random_removal(mesh, target, rng, float(curvature_threshold), float(min_angle))
    if abs(out.n_vertices - target) > DECIMATION_RTOL * target:
        raise ConvergenceError(
            f"{method} decimation gave {out.n_vertices} vertices for a target of {target} "
            f"(tolerance {DECIMATION_RTOL:.0%})", converged=mesh.n_vertices - out.n_vertices)
    return out
