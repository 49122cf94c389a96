"""Eigenspaces of deformed spheres through point-cloud (Burago) Laplacians.

Deforms the unit sphere to r = 1 + ε Σ c_lm Y_lm, samples it and follows the
eigenvalue clusters l(l+1) of the Burago–Ivanov–Kurylev graph Laplacian as ε
grows: convergence on the round sphere against N and ρ (beside the cotan
Laplacian of the same points' triangulation), splitting against ε beside a
cotan reference and first-order perturbation theory, principal angles to the
span of the degree-l harmonics, which Y_lm each split eigenvector resembles,
and pictures of the sample, its graph and the eigenfunctions.  The default run
(20,000 points) takes a few minutes on two cores; --quick takes seconds.
"""

from __future__ import annotations

import argparse
from dataclasses import replace

from ..geometry.sampling import parse_coefficients
from ..studies import StudyResult
from ..studies.eigenspaces import EigenspacesConfig, eigenspaces_study
from ._common import comma_list, positive_int

NAME = "eigenspaces"
HELP = "how the sphere's eigenspaces split under harmonic deformations (Burago point-cloud Laplacian)"
EXAMPLE = """examples:
  spmorph study eigenspaces --coeffs "2,1:0.1;3,-2:0.05" --points 20000 --out eigenspaces-study
  spmorph study eigenspaces --coeffs "2,0:0.2" --epsilons 0,0.1,0.2,0.3 --lmax 2 --out y20
  spmorph study eigenspaces --quick --out quick"""


def configure(p: argparse.ArgumentParser) -> None:
    p.add_argument("--coeffs", type=parse_coefficients, default=None, metavar='"l,m:c;..."',
                   help='coefficients c_lm of r = 1 + ε Σ c_lm Y_lm (default "2,1:0.1;3,-2:0.05")')
    p.add_argument("--points", type=positive_int, default=None, help="points of the deformation sweep (default 20000)")
    p.add_argument("--sizes", type=comma_list(positive_int, what="point counts"), default=None, metavar="N,N,...",
                   help="point counts of the round-sphere convergence sweep (default 1250,2500,5000,10000,20000)")
    p.add_argument("--rho-factors", type=comma_list(float, what="numbers"), default=None, metavar="F,F,...",
                   help="ρ as multiples of the default radius (default 0.5,0.7,1,1.4,2)")
    p.add_argument("--epsilons", type=comma_list(float, what="numbers"), default=None, metavar="E,E,...",
                   help="deformation amplitudes ε (default 0,0.25,0.5,0.75,1)")
    p.add_argument("--lmax", type=positive_int, default=None, help="follow the clusters l = 1..lmax (default 3)")
    p.add_argument("--seed", type=int, default=0, help="seed of the random samples (default 0)")


def run(args: argparse.Namespace, progress) -> StudyResult:  # noqa: ANN001
    cfg = EigenspacesConfig.quick_config(seed=args.seed) if args.quick else EigenspacesConfig(seed=args.seed)
    changes = {k: v for k, v in (("coefficients", args.coeffs), ("points", args.points), ("sizes", args.sizes),
                                 ("rho_factors", args.rho_factors), ("epsilons", args.epsilons),
                                 ("lmax", args.lmax)) if v is not None}
    if changes:
        cfg = replace(cfg, **changes)
    return eigenspaces_study(cfg, progress=progress)
