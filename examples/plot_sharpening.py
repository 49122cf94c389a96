"""
Sharpening the colours of a mesh
================================

Unsharp masking on a surface: ``c ← c − s κ Δc`` with a discrete
Laplace–Beltrami operator ``Δ`` applied to the per-vertex colours ``c``
(Afrose & Shen, "Mesh color sharpening", Advances in Engineering Software 91,
2016).  Here a sharp two-colour pattern on a sphere is blurred by neighbour
averaging, as in that paper, and sharpened back with ``desbrun1``: the
cotangent weights normalized to sum to one at each vertex (Desbrun, Meyer,
Schröder & Barr, "Implicit fairing of irregular meshes using diffusion and
curvature flow", SIGGRAPH 1999).
"""

import numpy as np

import spmorph
from spmorph.applications import blur_colors
from spmorph.viz import grid

sphere = spmorph.shapes.icosphere(4)
x, y, z = sphere.vertices.T
# eight longitude sectors, alternately orange and blue: a colouring with sharp edges
sector = np.floor(4 * (np.arctan2(y, x) / np.pi + 1)).astype(int) % 2
palette = np.array([[0.95, 0.55, 0.1], [0.1, 0.35, 0.8]])
sharp = sphere.replace(colors=palette[sector])
blurred = sharp.replace(colors=np.clip(blur_colors(sharp, iterations=2), 0.0, 1.0))
restored = spmorph.sharpen(blurred, method="desbrun1", strength=1.0, iterations=2)


def colour_error(mesh):
    """Per-vertex distance of the mesh's colours from the sharp pattern (RGB in [0, 1])."""
    return np.linalg.norm(mesh.colors[:, :3] - sharp.colors[:, :3], axis=1)


for name, mesh in (("blurred", blurred), ("sharpened", restored)):
    print(f"{name:9s}: RMS colour error {np.sqrt(np.mean(colour_error(mesh) ** 2)):.4f}")

# %%
# Top row: the colours.  Bottom row: each one's distance from the sharp
# pattern, on one colour scale; sharpening brings the blurred band at the
# sector edges back towards zero.
grid(
    sphere,
    [[sharp.colors, blurred.colors, restored.colors],
     [None, colour_error(blurred), colour_error(restored)]],
    col_titles=["sharp pattern", "blurred", "sharpened (desbrun1)"],
    row_titles=["colours", "error"],
    title="Colour sharpening on an icosphere (2,562 vertices)",
    caption="Bottom row: the Euclidean RGB distance of each vertex's colour from the sharp pattern.",
    colorbar_label="|c − c_sharp| (RGB)",
    colormap="magma",
    camera={"direction": (0.0, 0.0, 1.0), "view_up": (0.0, 1.0, 0.0)},
    cell_size=(260, 260),
    path="sharpening.png",
)
