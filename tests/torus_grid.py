"""The m × m periodic grid: a graph Laplacian whose spectrum is known in closed form, with large clusters.

Its eigenvalues are the pairwise sums of the cycle's ``2 − 2 cos(2π a / m)``, so an eigenvalue such as
``μ_1 + μ_2`` has 8 exact copies ((±1, ±2) and (±2, ±1)) — more than a solver block of 6.
"""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp

import spmorph


def torus_grid(m: int) -> spmorph.LaplaceOperator:
    """The graph Laplacian of the m × m periodic grid (a connected Kronecker sum of two cycles), M = I."""
    cycle = sp.lil_array(sp.diags_array([2.0 * np.ones(m), -np.ones(m - 1), -np.ones(m - 1)],
                                        offsets=[0, 1, -1]))
    cycle[0, m - 1] = cycle[m - 1, 0] = -1.0
    eye = sp.eye_array(m)
    return spmorph.LaplaceOperator(sp.kron(cycle, eye) + sp.kron(eye, cycle), sp.eye_array(m * m),
                                   "torus grid")


def torus_grid_spectrum(m: int, k: int) -> np.ndarray:
    """The ``k`` smallest eigenvalues of :func:`torus_grid` ``(m)``, ascending, in closed form."""
    mu = 2 - 2 * np.cos(2 * np.pi * np.arange(m) / m)
    return np.sort((mu[:, None] + mu[None, :]).ravel())[:k]
