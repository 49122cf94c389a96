"""Spectral shape descriptors: Shape-DNA, heat and wave kernel signatures."""

from ._descriptors import (
    DISTANCES,
    SHAPE_DNA_MASS,
    compute_shape_dna,
    distance_matrix,
    heat_kernel_signature,
    shape_dna,
    shape_dna_distance,
    wave_kernel_signature,
)

__all__ = [
    "compute_shape_dna",
    "shape_dna",
    "shape_dna_distance",
    "distance_matrix",
    "heat_kernel_signature",
    "wave_kernel_signature",
    "DISTANCES",
    "SHAPE_DNA_MASS",
]
