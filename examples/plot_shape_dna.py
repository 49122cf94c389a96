"""
Comparing shapes by their Shape-DNA
===================================

The Shape-DNA of Reuter, Wolter & Peinecke ("Laplace–Beltrami spectra as
'Shape-DNA' of surfaces and solids", Computer-Aided Design 2006) is the
sequence of the first non-zero Laplace–Beltrami eigenvalues, multiplied by
the surface area so that it does not depend on scale.  Isometric surfaces
share it, so two triangulations of one surface, or the same surface at
another size, get nearly the same sequence, while different shapes do not.
"""

import matplotlib

matplotlib.use("Agg")  # write PNG files; no window
import matplotlib.pyplot as plt
import numpy as np

import spmorph
from spmorph.descriptors import compute_shape_dna, distance_matrix

shapes = {
    "sphere (icosphere)": spmorph.shapes.icosphere(3),
    "sphere, radius 2": spmorph.shapes.icosphere(3, radius=2.0),
    "sphere (Fibonacci points)": spmorph.shapes.fibonacci_sphere(642),
    "ellipsoid 1 : 1 : 0.7": spmorph.shapes.ellipsoid(1.0, 1.0, 0.7, level=3),
    "ellipsoid 1.4 : 1 : 0.7": spmorph.shapes.ellipsoid(1.4, 1.0, 0.7, level=3),
    "torus R = 1, r = 0.4": spmorph.shapes.torus(1.0, 0.4, n_major=40, n_minor=16),
}
k = 20
dna = {name: compute_shape_dna(mesh, k=k) for name, mesh in shapes.items()}
names = list(dna)
D = distance_matrix([dna[n] for n in names], metric="relative")
for name, row in zip(names, D, strict=True):
    print(f"{name:26s}", " ".join(f"{d:6.3f}" for d in row))

# %%
# The sequences themselves: the three spheres lie on one staircase (the exact
# ``4π l(l + 1)``), the ellipsoids split its steps, the torus starts lower.
fig, (left, right) = plt.subplots(1, 2, figsize=(12, 4.8), layout="constrained")
index = np.arange(1, k + 1)
for name in names:
    left.plot(index, dna[name], marker="o", markersize=3, linewidth=0.8, label=name)
left.set_xlabel("non-zero eigenvalue index i")
left.set_ylabel("area × λᵢ")
left.set_title("Shape-DNA (area-normalized eigenvalues)")
left.legend(fontsize=8)

# %%
# Their pairwise distances ``‖(a − b) / (a + b)‖₂``: near zero within the
# spheres, larger between different shapes.
image = right.imshow(D, cmap="viridis")
right.set_xticks(range(len(names)), names, rotation=35, ha="right", fontsize=8)
right.set_yticks(range(len(names)), names, fontsize=8)
right.set_xlabel("shape")
right.set_ylabel("shape")
right.set_title(f"Relative Shape-DNA distance (first {k} eigenvalues)")
fig.colorbar(image, ax=right, label="‖(a − b) / (a + b)‖₂")
fig.suptitle("Shape-DNA separates shapes but not triangulations or sizes of one shape")
fig.savefig("shape_dna.png", dpi=110)
plt.close(fig)
