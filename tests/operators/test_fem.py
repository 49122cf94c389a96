"""Higher-order Lagrange finite elements: reference element, element matrices, assembly, convergence.

Sources of the expected values:

* element matrices on the reference triangle: derived here, independently of
  the code, with exact rational arithmetic — the classical barycentric forms
  of the P2 and P3 Lagrange bases (e.g. O. C. Zienkiewicz and R. L. Taylor,
  "The Finite Element Method", vol. 1, ch. 6), the gradients of the
  barycentric coordinates, and ``∫_T λ₀^a λ₁^b λ₂^c = 2|T| a! b! c! / (a+b+c+2)!``;
  the P2 mass also against its textbook form ``|T|/180 · (6, −1, −4, 32, 16, 0)``;
* spectra: the unit sphere's ``l(l+1)`` with multiplicity ``2l+1``, the
  unit square's ``π²(m² + n²)`` (Neumann ``m, n ≥ 0``, Dirichlet ``m, n ≥ 1``);
* convergence rates: ``h^(2p)`` for Lagrange elements of degree ``p`` on a
  sufficiently accurate geometry, ``h²`` on flat triangles (the geometric
  error of a piecewise-linear surface), Dziuk 1988 and Demlow 2009.
"""

from __future__ import annotations

import itertools
import math
from fractions import Fraction

import numpy as np
import pytest

import spmorph
from spmorph import errors, shapes
from spmorph.geometry import TriMesh
from spmorph.operators import fem, laplacian
from spmorph.operators.fem.reference import RULE_DEGREES, lagrange_element, local_lattice, triangle_rule

SPHERE = shapes.sphere_projection()


# -- exact polynomial algebra in barycentric coordinates ------------------------------------------

Poly = dict[tuple[int, int, int], Fraction]


def _mul(p: Poly, q: Poly) -> Poly:
    out: Poly = {}
    for (a, ca), (b, cb) in itertools.product(p.items(), q.items()):
        key = (a[0] + b[0], a[1] + b[1], a[2] + b[2])
        out[key] = out.get(key, Fraction(0)) + ca * cb
    return out


def _lam(i: int, scale: int = 1, shift: int = 0) -> Poly:
    """``scale·λ_i + shift``, with the constant written as ``shift·(λ₀ + λ₁ + λ₂)`` (homogeneous)."""
    out: Poly = {}
    for j in range(3):
        e = [0, 0, 0]
        e[j] = 1
        out[tuple(e)] = Fraction(shift + (scale if j == i else 0))  # type: ignore[index]
    return out


def _const(c: Fraction) -> Poly:
    return {(0, 0, 0): Fraction(c)}


def _d(p: Poly, i: int) -> Poly:
    out: Poly = {}
    for e, c in p.items():
        if e[i]:
            f = list(e)
            f[i] -= 1
            out[tuple(f)] = out.get(tuple(f), Fraction(0)) + c * e[i]  # type: ignore[index]
    return out


def _integral(p: Poly, area: Fraction) -> Fraction:
    return sum((c * 2 * area * math.factorial(a) * math.factorial(b) * math.factorial(k)
                / math.factorial(a + b + k + 2) for (a, b, k), c in p.items()), Fraction(0))


def _basis(order: int) -> list[Poly]:
    """The textbook barycentric Lagrange basis, in spmorph's local node order (corners, edges, centre)."""
    if order == 2:
        corners = [_mul(_lam(c), _lam(c, 2, -1)) for c in range(3)]
        edges = [_mul(_const(Fraction(4)), _mul(_lam((c + 1) % 3), _lam((c + 2) % 3))) for c in range(3)]
        return corners + edges
    assert order == 3
    corners = [
        _mul(_const(Fraction(1, 2)), _mul(_lam(c), _mul(_lam(c, 3, -1), _lam(c, 3, -2)))) for c in range(3)
    ]
    edges = []
    for c in range(3):
        a, b = (c + 1) % 3, (c + 2) % 3  # nodes at λ_a = 2/3, then λ_a = 1/3
        ab = _mul(_const(Fraction(9, 2)), _mul(_lam(a), _lam(b)))
        edges += [_mul(ab, _lam(a, 3, -1)), _mul(ab, _lam(b, 3, -1))]
    return corners + edges + [_mul(_const(Fraction(27)), _mul(_lam(0), _mul(_lam(1), _lam(2))))]


def _exact_matrices(order: int, corners: list[tuple[Fraction, Fraction]]) -> tuple[list[list[Fraction]], ...]:
    """Stiffness and mass of the flat triangle with rational plane ``corners``, exactly."""
    (x0, y0), (x1, y1), (x2, y2) = corners
    det = (x1 - x0) * (y2 - y0) - (x2 - x0) * (y1 - y0)
    area = abs(det) / 2
    # ∇λ_i = (y_{i+1} − y_{i+2}, x_{i+2} − x_{i+1}) / det
    xs, ys = (x0, x1, x2), (y0, y1, y2)
    grads = [
        ((ys[(i + 1) % 3] - ys[(i + 2) % 3]) / det, (xs[(i + 2) % 3] - xs[(i + 1) % 3]) / det)
        for i in range(3)
    ]
    G = [[grads[i][0] * grads[j][0] + grads[i][1] * grads[j][1] for j in range(3)] for i in range(3)]
    basis = _basis(order)
    n = len(basis)
    K = [[sum((G[i][j] * _integral(_mul(_d(basis[a], i), _d(basis[b], j)), area)
               for i in range(3) for j in range(3)), Fraction(0)) for b in range(n)] for a in range(n)]
    M = [[_integral(_mul(basis[a], basis[b]), area) for b in range(n)] for a in range(n)]
    return K, M


def _local(op_matrix: np.ndarray, space: fem.LagrangeSpace) -> np.ndarray:
    dofs = space.face_dofs[0]
    return op_matrix[np.ix_(dofs, dofs)]


TRIANGLES = {
    "reference": [(Fraction(0), Fraction(0)), (Fraction(1), Fraction(0)), (Fraction(0), Fraction(1))],
    "obtuse": [(Fraction(0), Fraction(0)), (Fraction(3), Fraction(0)), (Fraction(-1, 2), Fraction(3, 4))],
}


@pytest.mark.parametrize("order", [2, 3])
@pytest.mark.parametrize("name", TRIANGLES)
def test_element_matrices_equal_exact_rational_integration(order, name):
    corners = TRIANGLES[name]
    K_exact, M_exact = _exact_matrices(order, corners)
    mesh = TriMesh([[float(x), float(y), 0.0] for x, y in corners], [[0, 1, 2]])
    for geometry in ("flat", "curved"):  # a plane is its own curved geometry (PN with equal normals)
        op = laplacian(mesh, "fem", order=order, geometry=geometry)
        space = fem.lagrange_space(mesh, order, geometry=geometry)
        K, M = np.array(K_exact, dtype=float), np.array(M_exact, dtype=float)
        # to round-off: 1e-13 of the largest entry
        np.testing.assert_allclose(
            _local(op.stiffness.toarray(), space), K, rtol=0, atol=1e-13 * np.abs(K).max()
        )
        np.testing.assert_allclose(_local(op.mass.toarray(), space), M, rtol=0, atol=1e-13 * np.abs(M).max())


def test_p2_mass_has_its_textbook_form():
    # |T|/180 · [6 on vertex diagonals, −1 vertex-vertex, −4 vertex to the opposite midpoint,
    # 0 to the adjacent ones, 32 on midpoint diagonals, 16 midpoint-midpoint]
    textbook = np.zeros((6, 6))
    textbook[:3, :3] = -1 + 7 * np.eye(3)
    textbook[3:, 3:] = 16 + 16 * np.eye(3)
    textbook[np.arange(3), 3 + np.arange(3)] = textbook[3 + np.arange(3), np.arange(3)] = -4
    _, M_exact = _exact_matrices(2, TRIANGLES["reference"])
    np.testing.assert_array_equal(np.array(M_exact) * 360, textbook)  # |T| = 1/2
    mesh = TriMesh([[0.0, 0, 0], [1, 0, 0], [0, 1, 0]], [[0, 1, 2]])
    space = fem.lagrange_space(mesh, 2, geometry="flat")
    np.testing.assert_allclose(_local(laplacian(mesh, "fem", order=2).mass.toarray(), space) * 360, textbook,
                               atol=1e-12)


# -- reference element and quadrature -----------------------------------------------------------------


@pytest.mark.parametrize("degree", RULE_DEGREES)
def test_quadrature_integrates_every_monomial_of_its_degree(degree):
    rule = triangle_rule(degree)
    x, y = rule.points[:, 0], rule.points[:, 1]
    assert np.all(rule.weights > 0) and np.all(x >= 0) and np.all(y >= 0) and np.all(x + y <= 1)
    for a in range(degree + 1):
        for b in range(degree + 1 - a):
            exact = math.factorial(a) * math.factorial(b) / math.factorial(a + b + 2)
            assert abs(np.sum(rule.weights * x**a * y**b) - exact) < 1e-15, (a, b)


def test_quadrature_request_rounds_up_and_refuses_too_high():
    assert triangle_rule(3).degree == 4
    with pytest.raises(errors.OptionError, match="highest is 8"):
        triangle_rule(9)


@pytest.mark.parametrize("order", [1, 2, 3, 4])
def test_lagrange_basis_is_nodal_and_a_partition_of_unity(order):
    e = lagrange_element(order)
    assert e.size == (order + 1) * (order + 2) // 2
    np.testing.assert_allclose(e.values(e.nodes[:, 1:]), np.eye(e.size), atol=1e-12)
    pts = triangle_rule(8).points
    np.testing.assert_allclose(e.values(pts).sum(axis=1), 1.0, atol=1e-12)
    np.testing.assert_allclose(e.gradients(pts).sum(axis=1), 0.0, atol=1e-11)
    # gradients against central differences
    h = 1e-6
    for k, step in enumerate(np.eye(2) * h):
        fd = (e.values(pts + step) - e.values(pts - step)) / (2 * h)
        np.testing.assert_allclose(e.gradients(pts)[:, :, k], fd, atol=1e-7)


def test_local_nodes_run_corners_then_edges_then_interior():
    assert local_lattice(2) == ((2, 0, 0), (0, 2, 0), (0, 0, 2), (0, 1, 1), (1, 0, 1), (1, 1, 0))
    # edge c runs from corner c+1 to corner c+2
    assert local_lattice(3)[3:5] == ((0, 2, 1), (0, 1, 2))


# -- P1 is the linear FEM ----------------------------------------------------------------------------


@pytest.mark.parametrize("mesh", [shapes.icosphere(3), shapes.torus(1.0, 0.4, n_major=16, n_minor=8),
                                  shapes.unit_square(5), shapes.random_sphere(300, rng=2)],
                         ids=["icosphere", "torus", "square", "random"])
@pytest.mark.parametrize("geometry", ["flat", "curved"])
def test_p1_equals_cotan_with_the_fem_mass(mesh, geometry):
    op = laplacian(mesh, "fem", order=1, geometry=geometry)
    ref = laplacian(mesh, "cotan", mass="fem")
    scale = abs(ref.stiffness).max()
    assert abs(op.stiffness - ref.stiffness).max() <= 1e-13 * scale
    assert abs(op.mass - ref.mass).max() <= 1e-14 * abs(ref.mass).max()
    assert op.n == op.n_vertices == mesh.n_vertices


# -- numbering, properties of the matrices ----------------------------------------------------------


def test_degrees_of_freedom_are_vertices_then_edges_then_faces():
    mesh = shapes.icosphere(1)
    V, E, F = mesh.n_vertices, mesh.n_edges, mesh.n_faces
    s3 = fem.lagrange_space(mesh, 3, project=SPHERE)
    assert s3.n_dofs == V + 2 * E + F
    np.testing.assert_array_equal(s3.face_dofs[:, :3], mesh.faces)
    np.testing.assert_array_equal(s3.face_dofs[:, 9], V + 2 * E + np.arange(F))
    # each edge's two nodes sit at 1/3 and 2/3 from its smaller vertex (flat geometry: exactly)
    flat = fem.lagrange_space(mesh, 3, geometry="flat")
    X, edges = flat.dof_positions, mesh.edges
    P = np.asarray(mesh.vertices)
    np.testing.assert_allclose(X[V:V + 2 * E:2], (2 * P[edges[:, 0]] + P[edges[:, 1]]) / 3, atol=1e-15)
    np.testing.assert_allclose(X[V + 1:V + 2 * E:2], (P[edges[:, 0]] + 2 * P[edges[:, 1]]) / 3, atol=1e-15)
    # every dof belongs to some face, and both faces of an edge agree on its nodes
    assert np.unique(s3.face_dofs).size == s3.n_dofs


@pytest.mark.parametrize("order", [1, 2, 3])
@pytest.mark.parametrize("geometry,project", [("flat", None), ("curved", None), ("curved", SPHERE)],
                         ids=["flat", "pn", "projected"])
def test_symmetric_constants_in_the_null_space_positive_mass(order, geometry, project):
    mesh = shapes.icosphere(1)
    L, M = laplacian(mesh, "fem", order=order, geometry=geometry, project=project)
    assert abs(L - L.T).max() <= 1e-14 * abs(L).max()
    assert abs(M - M.T).max() == 0.0
    assert np.abs(L @ np.ones(L.shape[0])).max() <= 1e-12 * abs(L).max()
    lam = np.linalg.eigvalsh(M.toarray())
    assert lam.min() > 0
    assert np.linalg.eigvalsh(L.toarray()).min() > -1e-10 * abs(L).max()


@pytest.mark.parametrize("order,tolerance", [(2, 5e-6), (3, 5e-10)])
def test_mass_sums_to_the_curved_area(order, tolerance):
    # on the sphere: 4π up to the geometric error of the element maps (h⁴ for P2, h⁶ for P3 with
    # quartic maps); level 4 has mean edge 0.077, so h⁴ ≈ 3.5e-5 and h⁶ ≈ 2e-7 before constants
    mesh = shapes.icosphere(4)
    op = laplacian(mesh, "fem", order=order, project=SPHERE)
    assert abs(op.total_mass / (4 * np.pi) - 1) < tolerance
    flat = laplacian(mesh, "fem", order=order, geometry="flat")
    assert abs(flat.total_mass - mesh.area) <= 1e-12 * mesh.area  # flat: the mesh's own area, exactly
    # the torus: 4π² R r
    torus = shapes.torus(1.0, 0.4, n_major=48, n_minor=24)
    op = laplacian(torus, "fem", order=order, project=shapes.torus_projection(1.0, 0.4))
    assert abs(op.total_mass / (4 * np.pi**2 * 0.4) - 1) < 200 * tolerance


# -- convergence ----------------------------------------------------------------------------------------


def _sphere_rate(order, geometry, levels, project=SPHERE, k=15):
    """Least-squares slope of log(max relative error of λ_1..λ_k) against log(mean edge length)."""
    exact = shapes.sphere_spectrum(k + 1)[1:]
    errs: list[float] = []
    h: list[float] = []
    for level in levels:
        mesh = shapes.icosphere(level)
        lam = spmorph.eigs(
            laplacian(mesh, "fem", order=order, geometry=geometry, project=project), k + 1
        ).eigenvalues
        errs.append(np.max(np.abs(lam[1:] - exact) / exact))
        h.append(float(np.mean(mesh.unique_edge_lengths)))
    return (float(np.polyfit(np.log(h), np.log(errs), 1)[0]) if len(h) > 1 else float("nan")), errs


@pytest.mark.parametrize("order,geometry,levels,rate,tolerance", [
    (1, "flat", (2, 3, 4), 2.0, 0.15),
    (2, "flat", (2, 3, 4), 2.0, 0.15),   # the flat triangles' geometric error caps P2 at h²
    (2, "curved", (1, 2, 3), 4.0, 0.2),
    (3, "curved", (1, 2, 3), 6.0, 0.3),
], ids=["P1", "P2-flat", "P2-curved", "P3-curved"])
@pytest.mark.slow
def test_sphere_eigenvalues_converge_at_the_expected_rate(order, geometry, levels, rate, tolerance):
    # the first 15 non-zero eigenvalues (l = 1, 2, 3) on icospheres, three refinements
    measured, _ = _sphere_rate(order, geometry, levels)
    assert abs(measured - rate) < tolerance, measured


def test_curved_geometry_is_what_lifts_p2_above_h_squared():
    _, flat = _sphere_rate(2, "flat", (3,))
    _, curved = _sphere_rate(2, "curved", (3,))
    _, p1 = _sphere_rate(1, "flat", (3,))
    assert curved[0] < flat[0] / 20
    assert flat[0] < p1[0]  # on the same flat triangles P2 is still better than P1, by a constant


def test_pn_triangles_estimate_the_surface_at_fourth_order():
    # without a projection: nodes on the PN triangles of the fitted normals (second-order accurate);
    # the measured rate on icospheres is about 4 (docs/fem.md)
    measured, _ = _sphere_rate(2, "curved", (1, 2, 3), project=None)
    assert measured > 3.5


@pytest.mark.parametrize("order,n,tolerance", [(2, 16, 2e-3), (3, 12, 1e-4)])
@pytest.mark.parametrize("boundary", ["neumann", "dirichlet"])
def test_unit_square_spectrum(order, n, tolerance, boundary):
    # the first 10 eigenvalues π²(m² + n²); P1 on the same mesh is off by ~1e-2 (h = 1/16) to 4e-2 (h = 1/12)
    square = shapes.unit_square(n)
    op = laplacian(square, "fem", order=order, boundary=boundary)
    k = 10
    exact = (shapes.square_neumann_spectrum if boundary == "neumann" else shapes.square_dirichlet_spectrum)(k)
    lam = spmorph.eigs(op, k).eigenvalues
    nz = exact > 0
    assert np.all(np.abs(lam[nz] - exact[nz]) / exact[nz] < tolerance)
    if boundary == "neumann":
        assert abs(lam[0]) < 1e-9
    else:
        assert op.dirichlet.size == 4 * n * order  # every boundary vertex and boundary-edge node


def test_unit_square_dirichlet_converges_at_h_to_the_2p():
    exact = shapes.square_dirichlet_spectrum(6)
    for order, rate in ((2, 4.0), (3, 6.0)):
        errs = [np.max(np.abs(spmorph.eigs(laplacian(shapes.unit_square(n), "fem", order=order,
                                                     boundary="dirichlet"), 6).eigenvalues - exact) / exact)
                for n in (4, 8)]
        assert abs(math.log2(errs[0] / errs[1]) - rate) < 0.3, errs


# -- projections ---------------------------------------------------------------------------------------


def test_projections_land_on_their_surfaces_at_the_closest_point():
    rng = np.random.default_rng(0)
    P = rng.normal(size=(200, 3))
    x = shapes.sphere_projection(2.0)(P)
    np.testing.assert_allclose(np.linalg.norm(x, axis=1), 2.0, rtol=1e-15)
    R, r = 2.0, 0.5
    P = shapes.torus(R, r, n_major=20, n_minor=10).vertices * (1 + 0.05 * rng.normal(size=(200, 1)))
    x = shapes.torus_projection(R, r)(P)
    np.testing.assert_allclose((np.hypot(x[:, 0], x[:, 1]) - R) ** 2 + x[:, 2] ** 2, r * r, rtol=1e-13)
    a, b, c = 2.0, 1.0, 0.5
    P = shapes.ellipsoid(a, b, c, level=2).vertices * (1 + 0.3 * rng.normal(size=(162, 1)))
    x = shapes.ellipsoid_projection(a, b, c)(P)
    np.testing.assert_allclose((x / [a, b, c]) ** 2 @ np.ones(3), 1.0, rtol=1e-12)
    # closest point: p − x is along the surface normal (the gradient x / axes²)
    normal = x / np.array([a, b, c]) ** 2
    cross = np.cross(P - x, normal)
    assert np.abs(cross).max() < 1e-12 * np.abs(normal).max()
    # ... and the nearest of the stationary points: no sample of the surface is closer (points with
    # z = 0 deep inside have their closest point off that plane)
    surface = shapes.ellipsoid(a, b, c, level=5).vertices
    nearest = np.min(np.linalg.norm(surface[None] - P[:, None], axis=2), axis=1)
    assert np.all(np.linalg.norm(P - x, axis=1) <= nearest + 1e-12)


def test_projections_refuse_points_where_they_are_undefined():
    with pytest.raises(errors.OptionError, match="origin"):
        shapes.sphere_projection()([[0.0, 0, 0]])
    with pytest.raises(errors.OptionError, match="z axis"):
        shapes.torus_projection()([[0.0, 0, 1]])
    with pytest.raises(errors.OptionError, match="core circle"):
        shapes.torus_projection()([[1.0, 0, 0]])
    with pytest.raises(errors.OptionError, match="centre"):
        shapes.ellipsoid_projection(1, 2, 3)([[0.0, 0, 0]])
    with pytest.raises(errors.OptionError, match="R > r"):
        shapes.torus_projection(0.3, 0.4)


# -- errors ----------------------------------------------------------------------------------------------


def test_bad_options_are_one_line_errors():
    mesh = shapes.icosphere(1)
    with pytest.raises(errors.OptionError, match=r"order must be an integer in \[1, 3\]; got 4"):
        laplacian(mesh, "fem", order=4)
    with pytest.raises(errors.OptionError, match="order must be an integer"):
        laplacian(mesh, "fem", order=2.0)
    with pytest.raises(errors.OptionError, match="unknown geometry 'bent'"):
        laplacian(mesh, "fem", geometry="bent")
    with pytest.raises(errors.OptionError, match="project must be a callable"):
        laplacian(mesh, "fem", project="sphere")
    with pytest.raises(errors.OptionError, match="returned shape"):
        laplacian(mesh, "fem", project=lambda p: p[:, :2])
    with pytest.raises(errors.OptionError, match="NaN or infinite"):
        laplacian(mesh, "fem", project=lambda p: p * np.nan)
    with pytest.raises(errors.OptionError, match="closed"):
        laplacian(mesh, "fem", boundary="dirichlet")
    with pytest.raises(errors.OptionError, match="does not take option"):
        laplacian(mesh, "fem", mass="fem")


def test_vertices_in_no_face_are_named():
    mesh = TriMesh([[0.0, 0, 0], [1, 0, 0], [0, 1, 0], [5, 5, 5]], [[0, 1, 2]])
    with pytest.raises(errors.MeshError, match="1 \\(3\\) vertices are in no face"):
        laplacian(mesh, "fem", order=2)


def test_degenerate_and_folded_elements_are_named():
    V = np.array([[0.0, 0, 0], [1, 0, 0], [2, 0, 0], [0, 1, 0]])
    with pytest.raises(errors.DegenerateFaceError, match="1 \\(0\\) faces have zero area"):
        laplacian(TriMesh(V, [[0, 1, 2], [0, 1, 3]]), "fem", order=2)
    # a projection that throws the edge nodes far off the triangle folds the curved elements
    mesh = shapes.icosphere(1)
    with pytest.raises(errors.DegenerateFaceError, match="fold over") as info:
        laplacian(mesh, "fem", order=2, project=lambda p: -3.0 * p)
    assert info.value.faces.size > 0
    laplacian(mesh, "fem", order=2, geometry="flat")  # the flat elements of the same mesh are fine


def test_inputs_are_not_modified_and_the_operator_records_its_options():
    mesh = shapes.icosphere(1)
    before = np.array(mesh.vertices)
    op = laplacian(mesh, "fem", order=3, project=SPHERE)
    np.testing.assert_array_equal(mesh.vertices, before)
    assert dict(op.parameters) == {"order": 3, "geometry": "curved", "boundary": "neumann",
                                   "project": "project_to_sphere"}
    assert op.n_vertices == mesh.n_vertices and op.n == mesh.n_vertices + 2 * mesh.n_edges + mesh.n_faces
    assert "fem" in spmorph.operators.METHODS and "fem" in spmorph.operators.SOLVABLE_METHODS


@pytest.mark.slow
def test_cubic_element_maps_would_cap_p3_at_h4():
    # isoparametric P3 (cubic maps): the surface's interpolation error, O(h⁴) in the integrals (Demlow 2009),
    # dominates; the quartic maps that geometry="curved" uses for P3 keep h⁶ (icosphere levels 2 -> 3,
    # λ_1..λ_8)
    exact = shapes.sphere_spectrum(9)[1:]
    rates = {}
    for degree in (3, 4):
        errs = []
        for level in (2, 3):
            space = fem.lagrange_space(shapes.icosphere(level), 3, project=SPHERE, map_degree=degree)
            K, M = fem.fem_matrices(space)
            lam = spmorph.eigs(spmorph.LaplaceOperator(K, M, "fem"), 9).eigenvalues[1:]
            errs.append(np.max(np.abs(lam - exact) / exact))
        rates[degree] = math.log2(errs[0] / errs[1])  # the mean edge halves from one level to the next
    assert abs(rates[3] - 4.0) < 0.3 and abs(rates[4] - 6.0) < 0.3, rates
    with pytest.raises(errors.OptionError, match="map_degree"):
        fem.lagrange_space(shapes.icosphere(1), 3, map_degree=5)


@pytest.mark.parametrize("order", [2, 3])
def test_structured_pattern_equals_the_sorted_one(order):
    from spmorph.operators.fem.pattern import sorted_pattern, structured_pattern

    # closed, open, a torus, random points' hull and a non-manifold edge with three faces
    V = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, -1, 0], [0, 0, 1.0]])
    fin = TriMesh(V, [[0, 1, 2], [1, 0, 3], [0, 1, 4]])
    for mesh in (shapes.icosphere(2), shapes.unit_square(3), shapes.torus(1, 0.4, n_major=10, n_minor=5),
                 shapes.random_sphere(150, rng=3), fin):
        space = fem.lagrange_space(mesh, order, geometry="flat")
        a, b = sorted_pattern(space), structured_pattern(space)
        assert b is not None
        np.testing.assert_array_equal(a.indptr, b.indptr)
        np.testing.assert_array_equal(a.indices, b.indices)
        np.testing.assert_array_equal(a.positions, b.positions)


def test_repeated_faces_fall_back_to_the_sorted_pattern():
    from spmorph.operators.fem.pattern import structured_pattern

    mesh = TriMesh([[0, 0, 0], [1, 0, 0], [0, 1, 0], [1, 1, 0.5]], [[0, 1, 2], [0, 1, 2], [1, 3, 2]])
    space = fem.lagrange_space(mesh, 2, geometry="flat")
    assert structured_pattern(space) is None
    with pytest.warns(errors.NonManifoldWarning, match="more than two faces"):  # edge (1, 2) has three
        L, M = laplacian(mesh, "fem", order=2, geometry="flat")  # still assembles, on the sorted pattern
    assert abs(L @ np.ones(L.shape[0])).max() < 1e-12 and M.sum() == pytest.approx(
        2 * 0.5 + mesh.face_areas[2]
    )


def test_pn_edge_nodes_lie_on_both_faces_patches():
    # the edge curve of a PN triangle depends only on the edge: both faces of an edge agree on its nodes
    mesh = shapes.torus(1.0, 0.4, n_major=12, n_minor=6)
    space = fem.lagrange_space(mesh, 3)
    X = space.dof_positions
    P, N = np.asarray(mesh.vertices)[mesh.faces], fem.fitted_normals(mesh)[mesh.faces]
    local = lagrange_element(3).nodes
    on_patch = fem.pn_points(P, N, local[:9])  # (m, 9, 3): corners and edge nodes of every face's patch
    np.testing.assert_allclose(on_patch, X[space.face_dofs[:, :9]], atol=1e-14)


def _spike() -> TriMesh:
    g = shapes.grid(4, 4)
    P = np.array(g.vertices)
    P[np.argmin(np.linalg.norm(P[:, :2] - 0.5, axis=1)), 2] = 20.0  # a needle 20 times as tall as the square
    return TriMesh(P, g.faces)


def test_faces_the_pn_estimate_would_fold_are_kept_flat():
    from spmorph.operators.fem.assembly import element_matrices_and_folds, fem_matrices_flattening_folds

    mesh = _spike()
    folded = element_matrices_and_folds(fem.lagrange_space(mesh, 2))[2]
    assert folded.size > 0  # the PN patches around the spike turn over
    L, M, space = fem_matrices_flattening_folds(fem.lagrange_space(mesh, 2))
    assert set(folded.tolist()) <= set(space.flat_faces.tolist())
    assert element_matrices_and_folds(space)[2].size == 0
    # the kept-flat faces' edge nodes are the straight edges' midpoints
    e = np.unique(mesh.edge_topology.face_edges[space.flat_faces])
    P = np.asarray(mesh.vertices)
    np.testing.assert_allclose(
        space.dof_positions[mesh.n_vertices + e], P[mesh.edges[e]].mean(axis=1), atol=1e-15
    )
    assert np.abs(L @ np.ones(L.shape[0])).max() < 1e-12 * abs(L).max()
    op = laplacian(mesh, "fem", order=2)  # the default does the same
    assert abs(op.stiffness - L).max() == 0.0
    # with a projection given, a fold is the user's geometry: an error, not a silent fix
    with pytest.raises(errors.DegenerateFaceError, match="fold over"):
        laplacian(mesh, "fem", order=2, project=lambda p: p + np.array([0, 0, 1.0]) * (p[:, :1] * 40))


@pytest.mark.slow
def test_scan_spectrum_on_the_estimated_surface(shared_data):
    # the ICT face (9,409 vertices, creases and slivers): P2 on the PN estimate builds (with a few faces
    # kept flat) and its first area-normalized eigenvalues are within 1 % of the linear FEM's
    face = spmorph.datasets.load("ict_face")
    p2 = spmorph.eigs(laplacian(face, "fem", order=2), 6)
    p1 = spmorph.eigs(laplacian(face, "cotan", mass="fem"), 6)
    np.testing.assert_allclose(p2.normalized("area")[1:], p1.normalized("area")[1:], rtol=1e-2)
    # on the same flat triangles P1 ⊂ P2 with the same forms, so by min-max every P2 eigenvalue is lower
    flat = spmorph.eigs(laplacian(face, "fem", order=2, geometry="flat"), 6)
    assert np.all(flat.eigenvalues[1:] <= p1.eigenvalues[1:] * (1 + 1e-10))


def test_memory_limit_is_checked_before_assembly(monkeypatch):
    monkeypatch.setenv("SPMORPH_MAX_BYTES", "100000")
    with pytest.raises(errors.ResourceLimitError, match="the P3 element matrices of 1280 faces"):
        laplacian(shapes.icosphere(3), "fem", order=3)
