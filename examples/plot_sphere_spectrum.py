"""
The cotan Laplacian of a sphere against its exact spectrum
==========================================================

The eigenvalues of the Laplace–Beltrami operator on the unit sphere are
``l(l + 1)`` with multiplicity ``2l + 1`` (the spherical harmonics).  The
cotangent Laplacian (Pinkall & Polthier, "Computing discrete minimal surfaces
and their conjugates", Experimental Mathematics 1993) with Meyer's mixed-area
mass (Meyer, Desbrun, Schröder & Barr, "Discrete differential-geometry
operators for triangulated 2-manifolds", VisMath 2002) approximates them on
an icosphere, with an error that falls as the mesh is refined.
"""

import numpy as np

import spmorph
from spmorph.viz import spectrum_plot

k = 36  # l = 0 ... 5: 1 + 3 + 5 + 7 + 9 + 11 eigenvalues
exact = spmorph.shapes.sphere_spectrum(k)

spectra, labels = [], []
for level in (2, 3):
    sphere = spmorph.shapes.icosphere(level)
    op = spmorph.laplacian(sphere, "cotan", mass="mixed")  # L, M: L φ = λ M φ
    spec = spmorph.eigs(op, k=k)
    error = np.abs(spec.eigenvalues[1:] - exact[1:]) / exact[1:]
    print(f"icosphere({level}): {sphere.n_vertices} vertices, "
          f"largest relative eigenvalue error {error.max():.2%}")
    spectra.append(spec)
    labels.append(f"cotan, icosphere({level}), {sphere.n_vertices} vertices")

# %%
# The computed eigenvalues against the exact staircase: each flat tread is one
# eigenvalue ``l(l + 1)`` as wide as its multiplicity ``2l + 1``; the finer
# mesh sits closer to it.
spectrum_plot(
    spectra,
    labels=labels,
    exact=exact,
    exact_label="exact l(l+1)",
    title="Cotan Laplacian on icospheres against the unit sphere's spectrum",
    path="sphere_spectrum.png",
)
