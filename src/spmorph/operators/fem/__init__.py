"""Higher-order Lagrange finite elements (P1, P2, P3) for the Laplace–Beltrami operator.

``spmorph.laplacian(mesh, "fem", order=2, geometry="curved", project=None)``
builds the stiffness ``K_ab = ∫ ∇φ_a · ∇φ_b`` and the consistent mass
``M_ab = ∫ φ_a φ_b`` of the Lagrange space of degree ``order`` on each
triangle (:mod:`.space` numbers the degrees of freedom: the vertices first,
then the edge nodes, then the face nodes), integrated by Gaussian quadrature
on each element (:mod:`.assembly`).  With ``geometry="curved"`` each
triangle is mapped onto a polynomial interpolant of the surface through
nodes placed by ``project`` (exact for the analytic surfaces of
:mod:`spmorph.shapes`) or on curved PN triangles estimated from the vertex
normals: of degree ``order`` for P1 and P2 (isoparametric), quartic for P3
(:func:`.space.geometry_order` says why); ``geometry="flat"`` keeps the
mesh's triangles, which limits every order to ``O(h²)`` eigenvalue errors.  P1 is
the cotangent stiffness with the linear-FEM mass (``cotan`` with
``mass="fem"``).

Eigenvectors of a higher-order operator have one entry per degree of
freedom; ``Spectrum.vertex_values()`` gives their values at the mesh
vertices (the first ``n_vertices`` entries).

References
----------
M. Reuter, F.-E. Wolter and N. Peinecke, "Laplace–Beltrami spectra as
'Shape-DNA' of surfaces and solids", Computer-Aided Design 38(4), 342–366,
2006 (cubic elements for Shape-DNA).
G. Dziuk, "Finite elements for the Beltrami operator on arbitrary
surfaces", in Partial Differential Equations and Calculus of Variations,
Lecture Notes in Mathematics 1357, Springer, 1988, 142–155.
A. Demlow, "Higher-order finite element methods and pointwise error
estimates for elliptic problems on surfaces", SIAM Journal on Numerical
Analysis 47(2), 805–827, 2009 (isoparametric surface elements).
"""

from ._operator import ORDERS, fem_operator
from .assembly import element_matrices, fem_matrices, quadrature_degree
from .reference import TriangleRule, lagrange_element, triangle_rule
from .space import (
           GEOMETRIES,
           LagrangeSpace,
           Projection,
           fitted_normals,
           lagrange_space,
           node_numbering,
           pn_points,
)

__all__ = [
    "ORDERS",
    "GEOMETRIES",
    "fem_operator",
    "lagrange_space",
    "LagrangeSpace",
    "Projection",
    "fem_matrices",
    "element_matrices",
    "quadrature_degree",
    "node_numbering",
    "pn_points",
    "fitted_normals",
    "lagrange_element",
    "triangle_rule",
    "TriangleRule",
]
