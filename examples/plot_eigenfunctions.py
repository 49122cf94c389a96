"""
Eigenfunctions of a torus, rendered off-screen
==============================================

The eigenvectors ``φᵢ`` of ``L φ = λ M φ`` are the discrete eigenfunctions
of the Laplace–Beltrami operator, the "vibration modes" of the surface.
:func:`spmorph.viz.grid` draws several of them in one picture, each with its
eigenvalue and its nodal curve (the zero level set), and one shared colour
bar.  Rendering is off-screen (PyVista/VTK), so this runs on a machine
without a display.
"""

import spmorph
from spmorph.viz import grid

torus = spmorph.shapes.torus(1.0, 0.4, n_major=48, n_minor=24)
spec = spmorph.eigs(spmorph.laplacian(torus, "cotan"), k=9)
phi = spec.vertex_values()  # (n_vertices, k), M-orthonormal columns

shown = range(1, 9)  # φ₀ is constant
rows = [shown[:4], shown[4:]]  # two rows of four pictures
print("eigenvalues:", ", ".join(f"{spec.eigenvalues[i]:.3f}" for i in shown))

# %%
# An eigenfunction's sign and scale are arbitrary, so each is divided by its
# largest absolute value (``normalize=True``) and the colour bar reads −1 to 1.
# The black curves are the nodal lines, where ``φᵢ`` changes sign.
grid(
    torus,
    [[phi[:, i] for i in row] for row in rows],
    cell_titles=[[f"φ{i}, λ{i} = {spec.eigenvalues[i]:.3f}" for i in row] for row in rows],
    title="Cotan eigenfunctions φ1–φ8 of a torus (R = 1, r = 0.4)",
    caption="Each field divided by its largest |value|; black curves: the nodal lines φᵢ = 0.",
    colorbar_label="φᵢ / max |φᵢ|",
    normalize=True,
    nodal=True,
    camera="front",  # down the torus axis
    cell_size=(220, 220),
    path="torus_eigenfunctions.png",
)
