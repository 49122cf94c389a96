"""
A graph Laplacian of points sampled on a sphere
===============================================

Without a mesh, the Laplace–Beltrami operator of a sampled surface can be
approximated by a graph Laplacian of the points: Burago, Ivanov & Kurylev
("A graph discretization of the Laplace–Beltrami operator", Journal of
Spectral Theory 2014) join the points closer than ``ρ`` with weights
``2(n + 2) / (ν_n ρ^(n+2)) μᵢ μⱼ``, where ``μ`` is the area each point stands
for.  Its low eigenvalues approach those of the surface as the sample grows
and ``ρ`` shrinks: on the unit sphere, ``l(l + 1)``.
"""

import numpy as np

import spmorph
from spmorph.viz import spectrum_plot

k = 25  # l = 0 ... 4
exact = spmorph.shapes.sphere_spectrum(k)

spectra, labels = [], []
for n in (1000, 4000):
    points = spmorph.geometry.sphere_points(n, 3, rng=0)  # uniform on the unit sphere in R³
    cloud = spmorph.PointCloud(points)
    op = spmorph.laplacian(cloud, "burago")  # default ρ: about 50 (n / 20,000)^(1/3) neighbours per point
    spec = spmorph.eigs(op, k=k)
    error = np.abs(spec.eigenvalues[1:] - exact[1:]) / exact[1:]
    print(f"{n} points: largest relative eigenvalue error {error.max():.1%}")
    spectra.append(spec)
    labels.append(f"burago, {n} random points")

# %%
# Both spectra against the exact staircase: the eigenvalues cluster in groups
# of ``2l + 1`` like the spherical harmonics, and the larger sample is closer.
spectrum_plot(
    spectra,
    labels=labels,
    exact=exact,
    exact_label="exact l(l+1)",
    title="Burago graph Laplacian of random points on the unit sphere",
    path="point_cloud_spectrum.png",
)
