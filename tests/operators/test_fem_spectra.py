"""Higher-order spectra in the usual form: eigs, vertex values, descriptors, commands and batch.

Reference values: the unit sphere's eigenvalues ``l(l+1)`` (multiplicity
``2l+1``) and, by the addition theorem of spherical harmonics, the sum of
``φ²`` over an orthonormal eigenspace of degree ``l``, ``(2l+1)/4π`` at every
point — so the heat kernel signature of the sphere is
``Σ_l (2l+1)/4π · exp(−l(l+1) t)``.
"""

from __future__ import annotations

import numpy as np
import pytest

import spmorph
from spmorph import descriptors, errors, shapes
from spmorph.batch.job import BatchConfig, process_mesh
from spmorph.cli import main
from spmorph.spectral import Spectrum

SPHERE = shapes.sphere_projection()


@pytest.fixture(scope="module")
def p2_sphere():
    mesh = shapes.icosphere(3)
    return mesh, spmorph.eigs(spmorph.laplacian(mesh, "fem", order=2, project=SPHERE), k=16)


def test_eigs_returns_m_orthonormal_modes_and_their_vertex_values(p2_sphere):
    mesh, spec = p2_sphere
    assert spec.n == mesh.n_vertices + mesh.n_edges and spec.n_vertices == mesh.n_vertices
    phi = spec.vertex_values()
    assert phi.shape == (mesh.n_vertices, 16) and not phi.flags.writeable
    np.testing.assert_array_equal(phi, spec.eigenvectors[: mesh.n_vertices])
    np.testing.assert_allclose(spec.eigenvectors.T @ (spec.mass @ spec.eigenvectors), np.eye(16), atol=1e-10)
    # λ = l(l+1): P2 on 2562 degrees of freedom is within 1e-3 up to l = 3
    exact = shapes.sphere_spectrum(16)
    assert np.max(np.abs(spec.eigenvalues[1:] - exact[1:]) / exact[1:]) < 1e-3
    # vertex-based operators: the vertex values are the eigenvectors themselves
    cot = spmorph.eigs(spmorph.laplacian(mesh), k=4)
    assert cot.n_vertices is None and cot.vertex_values() is cot.eigenvectors


def test_vertex_count_is_saved_and_checked(p2_sphere, tmp_path):
    _, spec = p2_sphere
    path = spec.save(tmp_path / "p2.npz")
    again = Spectrum.load(path)
    assert again.n_vertices == spec.n_vertices
    np.testing.assert_array_equal(again.vertex_values(), spec.vertex_values())
    with pytest.raises(errors.ArrayShapeError, match="n_vertices must lie in"):
        Spectrum(spec.eigenvalues, spec.eigenvectors, n_vertices=spec.n + 1)
    with pytest.raises(errors.ArrayShapeError, match="n_vertices must lie in"):
        spmorph.LaplaceOperator(spmorph.laplacian(shapes.icosphere(0)).stiffness,
                                spmorph.laplacian(shapes.icosphere(0)).mass, "x", n_vertices=0)


def test_shape_dna_and_kernel_signatures_of_the_higher_order_operator(p2_sphere):
    mesh, spec = p2_sphere
    dna = descriptors.shape_dna(spec, 15)  # λ · area: l(l+1) · 4π
    l = np.floor(np.sqrt(np.arange(1, 16))).astype(int)  # noqa: E741
    np.testing.assert_allclose(dna, 4 * np.pi * l * (l + 1), rtol=1e-3)
    t = np.array([0.05, 0.2, 1.0])
    hks = descriptors.heat_kernel_signature(spec, t)
    assert hks.shape == (mesh.n_vertices, 3)
    expected = sum((2 * d + 1) / (4 * np.pi) * np.exp(-d * (d + 1) * t) for d in range(4))
    np.testing.assert_allclose(hks, np.broadcast_to(expected, hks.shape), rtol=2e-3)
    wks = descriptors.wave_kernel_signature(spec, n_energies=5)
    assert wks.shape == (mesh.n_vertices, 5) and np.all(np.isfinite(wks))


def _run(capsys, *argv):
    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


@pytest.fixture
def sphere_file(tmp_path):
    path = tmp_path / "sphere.ply"
    spmorph.write(path, shapes.icosphere(2))
    return path


def test_commands_take_the_higher_order_operator(sphere_file, tmp_path, capsys):
    out = tmp_path / "spec"
    code, text, err = _run(capsys, "spectrum", str(sphere_file), "-k", "10", "--operator", "fem",
                           "--option", "order=2", "--option", "geometry=curved", "--out", str(out))
    assert code == 0, err
    spec = Spectrum.load(out / "spectrum.npz")
    assert spec.operator == "fem" and spec.parameters["order"] == 2 and spec.n_vertices == 162
    # the PN-triangle geometry (no projection from a file): λ₁ within 1e-3 of 2 on 642 dofs
    assert abs(spec.eigenvalues[1] - 2.0) < 2e-3
    html = tmp_path / "viewer.html"
    assert _run(capsys, "view", str(sphere_file), "-k", "3", "--operator", "fem", "--option", "order=3",
                "--out", str(html))[0] == 0
    assert "eigenfunction 3" in html.read_text()
    code, _, err = _run(capsys, "spectrum", str(sphere_file), "--operator", "fem", "--option", "order=5",
                        "--out", str(tmp_path / "bad"))
    assert code == 1 and "order must be an integer in [1, 3]; got 5" in err
    code, _, _ = _run(capsys, "operators")
    assert code == 0


def test_render_draws_vertex_values_of_the_higher_order_modes(sphere_file, tmp_path, capsys):
    pytest.importorskip("pyvista", reason="the viz extra (pyvista) is not installed")
    png = tmp_path / "modes.png"
    code, _, err = _run(capsys, "render", str(sphere_file), "--field", "eig:1-2", "--operator", "fem",
                        "--option", "order=2", "--size", "80x80", "--out", str(png))
    assert code == 0, err
    assert png.stat().st_size > 0


def test_batch_job_with_the_higher_order_operator(sphere_file, tmp_path):
    config = BatchConfig(operator="fem", options=(("order", 2), ("geometry", "curved")), k=10,
                         descriptors=("shapedna", "hks"))
    row = process_mesh(str(sphere_file), str(tmp_path / "batch"), config)
    assert row["status"] == "done", row["error"]
    assert abs(row["dna_1"] / (4 * np.pi) - 2.0) < 2e-2  # λ₁ · area on the PN geometry
    folder = tmp_path / "batch" / "meshes" / str(row["folder"])
    with np.load(folder / "descriptors.npz") as z:
        assert z["hks"].shape[0] == 162  # one row per mesh vertex
    assert Spectrum.load(folder / "spectrum.npz").n_vertices == 162
