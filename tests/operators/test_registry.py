"""Every registered operator, at every value of every option, against one contract.

The lists of methods, options and values come from the registry
(:func:`spmorph.operators.operators`): a new operator, option or choice is
tested here without an edit.  Choices and booleans are enumerated; numeric
options run at the representative values their :class:`Option` record
gives (``examples``), one option at a time, the others at their defaults.
The contract is :func:`laplace_contract.assert_operator` (symmetric, PSD,
constants in the null space of the Neumann problem, positive definite on
the interior of a Dirichlet one, positive definite mass, ``apply = −M⁻¹L``);
libigl gives the sign and the values of the operators it has.  The shapes
are small (162 and 111 vertices, 200 random points on the unit sphere) so the whole file runs in
seconds.
"""

from __future__ import annotations

import contextlib
import inspect
import io
import math
import warnings

import numpy as np
import pytest
import scipy.sparse as sp

import spmorph
from extras import missing_extra_skips
from laplace_contract import assert_laplace_pair, assert_operator
from spmorph import errors, shapes
from spmorph.geometry import PointCloud, TriMesh
from spmorph.geometry.spheres import sphere_points
from spmorph.operators import (
    METHODS,
    SOLVABLE_METHODS,
    ApplyOnlyOperator,
    LaplaceOperator,
    Option,
    operator_info,
    operators,
    parse_option,
)
from spmorph.operators import laplacian as spmorph_laplacian
from spmorph.operators._registry import _REGISTRY, register_operator


def laplacian(geometry: object, method: str = "cotan", /, **options: object) -> object:
    """``spmorph.laplacian``; a method whose optional extra is not installed skips the test (install line)."""
    with missing_extra_skips():
        return spmorph_laplacian(geometry, method, **options)


# -- shapes -----------------------------------------------------------------------


def _cap() -> TriMesh:
    """The part of icosphere(2) above z = -0.2: a disk-like surface with one boundary loop (111 vertices)."""
    ico = shapes.icosphere(2)
    F = ico.faces[ico.vertices[ico.faces].mean(axis=1)[:, 2] > -0.2]
    used = np.unique(F)
    inverse = np.full(ico.n_vertices, -1)
    inverse[used] = np.arange(used.size)
    return TriMesh(ico.vertices[used], inverse[F])


CLOSED = shapes.harmonic_sphere({(2, 1): 0.15, (3, -2): 0.1}, level=2)  # irregular triangles, 162 vertices
CAP = _cap()
# random points: a lattice such as Fibonacci points has ties (co-circular neighbours) that a rotation decides
CLOUD = PointCloud(sphere_points(200, rng=0))
SHAPES = {"closed": CLOSED, "cap": CAP, "cloud": CLOUD}


def _cases() -> list[tuple[str, str, object]]:
    """(method, option, value) for each non-default value of each option; (method, "", None) for defaults."""
    out: list[tuple[str, str, object]] = []
    for info in operators():
        out.append((info.method, "", None))
        for o in info.options:
            out += [(info.method, o.name, v) for v in o.values()[1:]]
    return out


CASES = _cases()


def _build(geometry: object, method: str, options: dict) -> object:
    """``laplacian`` with the NonManifoldWarning allowed only where it belongs (none of these shapes)."""
    return laplacian(geometry, method, **options)  # type: ignore[arg-type]


def _refusal_names_it(exc: errors.OptionError, name: str, value: object) -> bool:
    text = str(exc)
    return name in text or (isinstance(value, str) and value in text)


@pytest.mark.parametrize(
    ("method", "name", "value"), CASES, ids=[f"{m}-{n or 'defaults'}-{v}" for m, n, v in CASES]
)
def test_contract_over_every_option_value(method: str, name: str, value: object) -> None:
    info = operator_info(method)
    options = {name: value} if name else {}
    if name:
        option = info.option(name)
        assert option.check(value) is not None or value is None  # the value the registry enumerates is valid
    built = 0
    for label, geometry in SHAPES.items():
        if not isinstance(geometry, info.geometry):
            continue
        try:
            op = _build(geometry, method, options)
        except errors.OptionError as exc:
            # an option that does not apply to this shape (dirichlet on a closed mesh, a mesh measure on
            # points,
            # n_neighbors on a mesh) is refused naming the option or the value; a uniform measure needs the
            # area
            if "area=" in str(exc):
                op = _build(geometry, method, {**options, "area": 4 * math.pi})
            else:
                assert _refusal_names_it(exc, name or "measure", value), (label, str(exc))
                continue
        n = geometry.n_vertices if isinstance(geometry, TriMesh) else geometry.n_points
        assert_operator(op, n)
        assert op.name == method
        if isinstance(op, LaplaceOperator) and name == "boundary" and value == "dirichlet":
            # the boundary vertices (and, for higher-order elements, the nodes of the boundary edges after
            # them)
            held = np.asarray(op.dirichlet)
            np.testing.assert_array_equal(held[held < n], np.unique(geometry.boundary_edges))
            assert held.size == np.unique(geometry.boundary_edges).size or op.n > n
        built += 1
    assert built, f"{method} with {options} was built on none of the test shapes"


def test_solvable_flag_matches_what_is_built() -> None:
    """Solvable methods give a LaplaceOperator at their defaults; the others never do, at any option value."""
    for method, name, value in CASES:
        info = operator_info(method)
        geometry = CLOSED if isinstance(CLOSED, info.geometry) else CLOUD
        options = {name: value} if name else {}
        try:
            op = spmorph_laplacian(geometry, method, **options)
        except (errors.OptionError, errors.MissingDependencyError):
            continue  # an option that does not apply here, or an extra that is not installed
        if not info.solvable:
            assert isinstance(op, ApplyOnlyOperator), (method, options)
        elif not name:
            assert isinstance(op, LaplaceOperator), method
    assert (
        set(SOLVABLE_METHODS) == {i.method for i in operators() if i.solvable}
        and "mayer" not in SOLVABLE_METHODS
    )


# -- libigl: the sign and the values, where it has the operator ------------------------------------

#: spmorph method -> the libigl function whose matrix is -L (cotmatrix is the cotangent stiffness; the
#: sharpening variants share it and differ only in M)
LIBIGL = {"cotan": "cotmatrix", "pinkall": "cotmatrix", "meyer": "cotmatrix", "desbrun1": "cotmatrix",
          "desbrun2": "cotmatrix", "idt-cotan": "intrinsic_delaunay_cotmatrix"}


@pytest.mark.parametrize("method", sorted(LIBIGL))
def test_sign_and_values_against_libigl(method: str) -> None:
    igl = pytest.importorskip("igl", reason="libigl is not installed")
    assert method in METHODS
    flipped = spmorph.geometry.random_edge_flips(CLOSED, 60, rng=0, normal_threshold=0.95, min_angle=2.0)
    for mesh in (CLOSED, CAP, flipped):
        V, F = np.array(mesh.vertices), np.array(mesh.faces)
        ref = getattr(igl, LIBIGL[method])(V, F)
        ref = sp.csr_array(ref[0] if isinstance(ref, tuple) else ref)
        op = laplacian(mesh, method)
        assert abs(op.to_libigl_sign() - ref).max() <= 1e-10 * abs(ref).max(), method
        assert ref.diagonal().max() < 0 < op.stiffness.diagonal().min()  # libigl's sign is the opposite


# -- invariances, at the defaults --------------------------------------------------------------------


def _apply(op: object, f: np.ndarray) -> np.ndarray:
    """``Δf`` for a function at the vertices, or the 12 smallest eigenvalues.

    The eigenvalues are for higher-order elements, whose edge and face nodes
    have no vertex function to apply to (and are renumbered with the
    vertices); they are just as invariant.
    """
    if getattr(op, "n", f.shape[0]) != f.shape[0]:
        return spmorph.eigs(op, k=12, solver="dense").eigenvalues  # type: ignore[arg-type]
    return op.apply(f)  # type: ignore[attr-defined]


def _invariance_cases() -> list[object]:
    out = []
    for info in operators():
        for label, geometry in (("mesh", CLOSED), ("cloud", CLOUD)):
            if isinstance(geometry, info.geometry):
                marks = ()
                if info.method == "tufted" and label == "cloud":
                    marks = (pytest.mark.xfail(strict=True, raises=AssertionError, reason=(
                        "robust-laplacian 1.1.0's point-cloud Laplacian depends on the order of the points "
                        "(its union of local triangulations does); a fix upstream makes this pass")),)
                out.append(pytest.param(info.method, label, "permutation", marks=marks,
                                        id=f"{info.method}-{label}-permutation"))
                out.append(
                    pytest.param(info.method, label, "rigid motion", id=f"{info.method}-{label}-rigid")
                )
    return out


@pytest.mark.parametrize(("method", "label", "change"), _invariance_cases())
def test_invariant_under_rigid_motion_and_permutation(method: str, label: str, change: str) -> None:
    geometry = CLOSED if label == "mesh" else CLOUD
    rng = np.random.default_rng(3)
    X = np.asarray(geometry.vertices if isinstance(geometry, TriMesh) else geometry.points)
    f = np.cos(3 * X[:, 0]) + X[:, 1]
    ref = _apply(laplacian(geometry, method), f)
    if change == "rigid motion":
        Q, _ = np.linalg.qr(rng.normal(size=(3, 3)))  # a rotation or a reflection
        Y = X @ Q.T + [3.0, -1.0, 2.0]
        moved = TriMesh(Y, geometry.faces) if isinstance(geometry, TriMesh) else PointCloud(Y)
        got, want = _apply(laplacian(moved, method), f), ref
    else:
        perm = rng.permutation(X.shape[0])
        inverse = np.argsort(perm)
        moved = (
            TriMesh(X[perm], inverse[geometry.faces])
            if isinstance(geometry, TriMesh)
            else PointCloud(X[perm])
        )
        got = _apply(laplacian(moved, method), f[perm])
        # values per vertex move with them; eigenvalues do not
        want = ref[perm] if ref.shape == f.shape else ref
    np.testing.assert_allclose(got, want, rtol=0, atol=1e-9 * np.abs(ref).max())


@pytest.mark.parametrize("method", METHODS)
def test_scaling_is_a_power_of_the_scale(method: str) -> None:
    """``Δ`` of a shape scaled by ``s`` is ``s^p Δ``, the same ``p`` for every function.

    ``p = -2`` (geometric) or 0 (graph, ``M = I``, normalized); checked at 2.5
    and at the ends of the coordinate range spmorph accepts (3e74 and 1e-74,
    where squared areas approach float64's limits: no overflow, underflow or NaN).
    """
    info = operator_info(method)
    for geometry in (CLOSED, CLOUD):
        if not isinstance(geometry, info.geometry):
            continue
        X = np.asarray(geometry.vertices if isinstance(geometry, TriMesh) else geometry.points)
        f = np.cos(3 * X[:, 0]) + X[:, 1]
        ref = _apply(laplacian(geometry, method), f)
        powers = set()
        for s in (2.5, 3e74, 1e-74):
            scaled = TriMesh(s * X, geometry.faces) if isinstance(geometry, TriMesh) else PointCloud(s * X)
            out = _apply(laplacian(scaled, method), f)
            assert np.isfinite(out).all()
            ratio = np.linalg.norm(out) / np.linalg.norm(ref)
            p = round(math.log(ratio) / math.log(s))
            assert p in (0, -2), (s, ratio)
            powers.add(p)
            np.testing.assert_allclose(out / s**p if abs(p * math.log10(s)) < 300 else out / ratio, ref,
                                       rtol=0, atol=1e-10 * np.abs(ref).max())
        assert len(powers) == 1, powers


# -- the registry itself -------------------------------------------------------------------------


def test_defaults_live_in_the_option_records() -> None:
    """Each builder takes exactly its declared options, keyword-only and without defaults of its own."""
    for method, entry in _REGISTRY.items():
        params = list(inspect.signature(entry.build).parameters.values())[1:]
        assert [p.name for p in params] == [o.name for o in entry.info.options], method
        assert all(p.kind is inspect.Parameter.KEYWORD_ONLY and p.default is inspect.Parameter.empty
                   for p in params), method
    # and the registry refuses a builder that disagrees, at import time (nothing is registered)
    with pytest.raises(TypeError, match="give the defaults"):
        register_operator(
            "x-default", summary="", reference="", options=(Option.flag("f", False, "a flag"),)
        )(lambda mesh, *, f=False: None)
    with pytest.raises(TypeError, match="must be fn"):
        register_operator("x-names", summary="", reference="", options=(Option.flag("f", False, "a flag"),))(
            lambda mesh, *, g: None)
    with pytest.raises(TypeError, match="sequence of Option records"):
        register_operator("x-mapping", summary="", reference="", options={"f": "a flag"})  # type: ignore[arg-type]
    assert not {"x-default", "x-names", "x-mapping"} & set(_REGISTRY)


def test_option_records_check_themselves() -> None:
    with pytest.raises(errors.OptionError, match="must be an integer >= 1"):
        Option.integer("k", 0, "a count", minimum=1)  # its own default is out of range
    with pytest.raises(ValueError, match="default_doc"):
        Option.number("h", None, "a width")  # a computed default must say how it is computed
    with pytest.raises(ValueError, match="needs choices"):
        Option.choice("c", (), "x", "a choice")


def _bad_values(o: Option) -> list[object]:
    if o.kind == "choice":
        return ["no-such-choice", 3, np.array([1, 2])]
    if o.kind == "weights":
        return ["no-such-measure", 2.5, np.ones((2, 2))]
    if o.kind == "bool":
        return ["true", 1]
    if o.kind == "callable":
        return ["sphere", 3, np.ones(3)]
    out: list[object] = ["abc", True, float("nan"), float("inf")]
    out += [o.minimum] if o.minimum is not None and (o.strict or o.kind == "int") and o.minimum == 0 else []
    out += [o.minimum - 1] if o.minimum is not None else []
    out += [o.maximum * 2 + 1] if o.maximum is not None else []
    out += [2.5] if o.kind == "int" else []
    return out


@pytest.mark.parametrize("method", METHODS)
def test_every_bad_value_is_an_option_error_naming_the_option(method: str) -> None:
    info = operator_info(method)
    geometry = CLOSED if isinstance(CLOSED, info.geometry) else CLOUD
    for o in info.options:
        for bad in _bad_values(o):
            with pytest.raises(errors.OptionError, match=o.name) as exc:
                laplacian(geometry, method, **{o.name: bad})
            assert "\n" not in str(exc.value)
    with pytest.raises(errors.OptionError, match="does not take option") as exc:
        laplacian(geometry, method, no_such_option=1)
    for o in info.options:
        assert repr(o.name) in str(exc.value)  # the message lists every option it takes


@pytest.mark.parametrize("method", METHODS)
def test_parse_option_gives_typed_values(method: str) -> None:
    for o in operator_info(method).options:
        for value in o.values():
            if value is None or isinstance(value, np.ndarray):
                continue
            text = (
                str(value).lower()
                if isinstance(value, bool)
                else repr(value)
                if isinstance(value, float)
                else str(value)
            )
            parsed = parse_option(method, o.name, text)
            assert parsed == value and type(parsed) is type(value), (o.name, text, parsed)
        with pytest.raises(errors.OptionError, match=o.name):
            parse_option(method, o.name, "not-a-value")  # a callable option takes no text at all
    with pytest.raises(errors.OptionError, match="does not take option"):
        parse_option(method, "no_such_option", "1")


def test_the_docs_and_the_listing_are_generated_from_the_records() -> None:
    from spmorph.cli import main

    doc = " ".join((spmorph_laplacian.__doc__ or "").split())
    # the docstring quotes an absolute value |x| as a literal (reStructuredText reads |x| as a substitution)
    doc = doc.replace("``|", "|").replace("|``", "|")
    out = io.StringIO()
    with contextlib.redirect_stdout(out):
        assert main(["operators"]) == 0
    listing = " ".join(out.getvalue().split())
    for info in operators():
        assert f"``{info.method}``" in doc and listing.count(f"{info.method} ") >= 1
        for o in info.options:
            assert o.describe() in doc, o.describe()
            assert f"option {o.describe()}" in listing, o.describe()


def test_closed_vocabularies_list_every_method() -> None:
    with pytest.raises(errors.OptionError) as exc:
        laplacian(CLOSED, "cot")
    for method in METHODS:
        assert repr(method) in str(exc.value)
    with pytest.raises(errors.OptionError, match="needs a PointCloud or|needs a TriMesh"):
        laplacian(CLOUD, "cotan")


# -- the warning on non-manifold edges -----------------------------------------------------------------


def _book() -> TriMesh:
    """Three triangles on the edge (0, 1): a non-manifold edge."""
    V = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, -1, 0], [0, 0, 1]], dtype=float)
    return TriMesh(V, [[0, 1, 2], [1, 0, 3], [0, 1, 4]])


@pytest.mark.parametrize("method", [i.method for i in operators() if i.manifold])
def test_manifold_methods_warn_on_non_manifold_edges_and_not_otherwise(method: str) -> None:
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        try:
            laplacian(_book(), method)
            refused = None
        except (
            errors.NonManifoldEdgeError
        ) as exc:  # idt-cotan refuses outright: no intrinsic flips exist there
            refused = exc
    if refused is not None:
        assert "tufted" in str(refused) and not caught
    else:
        assert [w.category for w in caught] == [errors.NonManifoldWarning]
        message = str(caught[0].message)
        assert "more than two faces (first: edge (0, 1))" in message and "method='tufted'" in message
        assert caught[0].filename == __file__  # it points at the caller's line
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # no warning at all on a manifold mesh (closed or with a boundary)
        laplacian(CLOSED, method)
        laplacian(CAP, method)


def test_other_methods_do_not_warn_on_non_manifold_edges() -> None:
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        for info in operators():
            if not info.manifold and isinstance(_book(), info.geometry):
                try:
                    laplacian(_book(), info.method)
                except errors.SpmorphError:
                    pass  # too few points for some neighbourhood rules: refused, not warned about
    assert {"cotan", "pinkall", "meyer", "desbrun1", "desbrun2", "mayer", "idt-cotan"} <= {
        i.method for i in operators() if i.manifold}
    assert not {"tufted", "kirchhoff", "tutte"} & {i.method for i in operators() if i.manifold}


def test_assert_laplace_pair_catches_what_it_should() -> None:
    """The contract is not vacuous: a broken operator fails it."""
    good = laplacian(CLOSED, "cotan")
    assert_laplace_pair(good)
    L, M = good
    broken = {
        "not symmetric": LaplaceOperator(L + sp.csr_array(([1.0], ([0], [1])), shape=L.shape), M, "x"),
        "negative diagonal": LaplaceOperator(-L, M, "x"),
        "L·1": LaplaceOperator(L + sp.eye_array(L.shape[0], format="csr"), M, "x"),
        "M is not positive": LaplaceOperator(L, -M, "x"),
    }
    for what, op in broken.items():
        with pytest.raises(AssertionError, match=what):
            assert_laplace_pair(op)
