""":func:`fem_operator` and its registry entry, re-exported by :mod:`spmorph.operators.fem`."""

from __future__ import annotations

import logging

import numpy as np

from ...errors import MeshError, check_choice, check_integer, describe_indices
from ...geometry import TriMesh
from .._registry import BOUNDARY, Option, dirichlet_vertices, register_operator
from ..base import LaplaceOperator
from .assembly import fem_matrices, fem_matrices_flattening_folds
from .space import (
    GEOMETRIES,
    Projection,
    lagrange_space,
)

__all__ = ["ORDERS", "fem_operator"]

log = logging.getLogger(__name__)

#: The element orders ``laplacian(mesh, "fem", order=...)`` accepts.
ORDERS: tuple[int, ...] = (1, 2, 3)


def fem_operator(
    mesh: TriMesh,
    order: int = 2,
    *,
    geometry: str = "curved",
    project: Projection | None = None,
    boundary: str = "neumann",
) -> LaplaceOperator:
    """The Lagrange finite-element Laplace–Beltrami operator of ``order`` on ``mesh``.

    Parameters
    ----------
    mesh : TriMesh
    order : {1, 2, 3}
        Polynomial degree on each triangle.
    geometry : {"curved", "flat"}
        Isoparametric elements on the surface, or the mesh's flat triangles.
    project : callable, optional
        Maps ``(k, 3)`` points to the surface (``spmorph.shapes.sphere_projection()``,
        ``torus_projection``, ``ellipsoid_projection``); without it a curved
        geometry is estimated from the mesh (PN triangles), and the few
        faces it would fold over (at creases and slivers of scans) are kept
        flat (:func:`~spmorph.operators.fem.assembly.fem_matrices_flattening_folds`).
    boundary : {"neumann", "dirichlet"}
        ``"dirichlet"`` holds every degree of freedom on the boundary (the
        boundary vertices and the nodes of boundary edges) at zero.

    Returns
    -------
    LaplaceOperator
        ``n`` = number of degrees of freedom, ``n_vertices`` = the mesh's
        vertex count (the first ``n_vertices`` unknowns are the vertex values).

    Examples
    --------
    >>> import spmorph
    >>> sphere = spmorph.shapes.icosphere(2)
    >>> op = fem_operator(sphere, 2, project=spmorph.shapes.sphere_projection())
    >>> op.n, op.n_vertices, round(op.total_mass / (4 * np.pi), 3)    # the curved area is ≈ 4π
    (642, 162, 1.0)
    """
    order = check_integer("order", order, minimum=min(ORDERS), maximum=max(ORDERS))
    check_choice("geometry", geometry, GEOMETRIES)
    check_choice("boundary", boundary, ("neumann", "dirichlet"))
    lonely = np.flatnonzero(np.bincount(np.asarray(mesh.faces).ravel(), minlength=mesh.n_vertices) == 0)
    if lonely.size:
        raise MeshError(
            f"{describe_indices(lonely)} vertices are in no face, so the mass matrix is singular; drop "
            "them with spmorph.geometry.clean(mesh)",
            vertices=lonely,
        )
    space = lagrange_space(mesh, int(order), geometry=geometry, project=project)
    dirichlet = None
    if boundary == "dirichlet":
        # the refusals every operator makes: closed, no interior, closed parts
        dirichlet_vertices(mesh, boundary)
        dirichlet = space.boundary_dofs
    if geometry == "curved" and project is None and order > 1:
        K, M, space = fem_matrices_flattening_folds(space)
        if space.flat_faces.size:
            log.info("fem: %d faces kept flat where the PN estimate would fold them", space.flat_faces.size)
    else:
        K, M = fem_matrices(space)
    params = {"order": int(order), "geometry": geometry, "boundary": boundary,
              "project": None if project is None else getattr(project, "__name__", type(project).__name__)}
    return LaplaceOperator(K, M, "fem", params, dirichlet=dirichlet, n_vertices=mesh.n_vertices)


@register_operator(
    "fem",
    summary="Lagrange finite elements of order 1-3 on flat or curved triangles "
    "(P1 = cotan with the FEM mass)",
    reference="Reuter, Wolter & Peinecke 2006 (Shape-DNA with higher-order FEM); Dziuk 1988 (surface FEM); "
    "Demlow 2009 (isoparametric surface elements); Vlachos et al. 2001 (PN triangles); "
    "Cazals & Pouget 2005 (fitted normals)",
    options=(
        Option.integer(
            "order",
            2,
            "the polynomial degree of the Lagrange elements",
            minimum=1,
            maximum=3,
            examples=(1, 3),
        ),
        Option.choice(
            "geometry",
            GEOMETRIES,
            "curved",
            "curved: edge and face nodes on the surface (isoparametric); flat: on the mesh's triangles",
        ),
        Option.function(
            "project",
            "maps (m, 3) points in space to the closest points of the surface "
            "(spmorph.shapes gives one for each analytic surface)",
            default_doc="nodes on a smooth surface estimated from the mesh (PN triangles)",
        ),
        BOUNDARY,
    ),
    manifold=True,
)
def _fem(mesh: TriMesh, *, order: int, geometry: str, project: Projection | None,
         boundary: str) -> LaplaceOperator:
    return fem_operator(mesh, order, geometry=geometry, project=project, boundary=boundary)
