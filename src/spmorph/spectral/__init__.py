"""Spectra of Laplace operators: eigensolvers, eigenspaces, manifold harmonics."""

from .matching import (
    ClosestPoints,
    EigenMatching,
    EigenspaceComparison,
    closest_points,
    compare_eigenspaces,
    match_eigenvectors,
    transfer_matrix,
)
from .nodal import NodalDomains, courant_violations, nodal_domains, nodal_set
from .solvers import FACTORIZATIONS, SOLVERS, eigs, factorize
from .spectrum import SolverInfo, Spectrum, fix_signs, group_eigenvalues
from .subspaces import principal_angles

__all__ = ["Spectrum", "SolverInfo", "eigs", "factorize", "group_eigenvalues", "fix_signs", "SOLVERS",
           "FACTORIZATIONS", "NodalDomains", "nodal_domains", "nodal_set", "courant_violations",
           "principal_angles", "ClosestPoints", "closest_points", "transfer_matrix", "EigenspaceComparison",
           "compare_eigenspaces", "EigenMatching", "match_eigenvectors"]
