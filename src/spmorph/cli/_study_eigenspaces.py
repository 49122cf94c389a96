"""Eigenspaces of deformed spheres on the EAFIT pipeline: area-uniform samples, epsilon-nets, Burago graphs.

Deforms the unit sphere to r = 1 + ε Σ c_lm Y_lm, samples it uniformly with
respect to area, chooses an epsilon-net of 1,000 and of 10,000 points from the
samples (spacing δ, the paper's epsilon), joins net points closer than
ρ = 4δ with Burago's weights (and, as the paper's check, ρ = 5δ unweighted),
and follows the eigenvalue clusters l(l+1) as ε grows: convergence on the
round sphere against the net size and ρ/δ, splitting against ε (λ − l(l+1),
one panel per cluster) beside a cotan reference and first-order perturbation
theory, principal angles to the degree-l harmonics, the proximity graph drawn
on the surface, and the S³ question: epsilon-nets of S³ in R⁴, its
(l+1)²-fold clusters and how they split when S³ is stretched, drawn in the
stereographic picture.  The paper's claims are judged in claims.csv.  The
default run takes about two minutes on two cores; --quick takes seconds.
"""

from __future__ import annotations

import argparse
from dataclasses import replace
from typing import Any

from .._typing import ProgressCallback
from ..geometry.spheres import parse_coefficients
from ..studies import StudyResult
from ..studies.eigenspaces import EigenspacesConfig, eigenspaces_study
from ._common import comma_list, positive_int

NAME = "eigenspaces"
HELP = "how the sphere's eigenspaces split under harmonic deformations (epsilon-nets, Burago graph Laplacian)"
EXAMPLE = """examples:
  spmorph study eigenspaces --coeffs "2,1:0.1;3,-2:0.05" --out eigenspaces-study
  spmorph study eigenspaces --coeffs "2,0:0.2" --epsilons 0,0.1,0.2,0.3 --lmax 2 --out y20
  spmorph study eigenspaces --quick --out quick"""


def configure(p: argparse.ArgumentParser) -> None:
    p.add_argument("--coeffs", type=parse_coefficients, default=None, metavar='"l,m:c;..."',
                   help='coefficients c_lm of r = 1 + ε Σ c_lm Y_lm (default "2,1:0.1;3,-2:0.05")')
    p.add_argument("--points", type=comma_list(positive_int, what="point counts"), default=None,
                   metavar="N,N,...",
                   help="sizes of the epsilon-nets; the largest runs the splitting (default 1000,10000)")
    p.add_argument("--sizes", type=comma_list(positive_int, what="point counts"), default=None,
                   metavar="N,N,...",
                   help="net sizes of the round-sphere convergence sweep (default 1000,2000,5000,10000)")
    p.add_argument("--rho-factor", type=float, default=None,
                   help="ρ of Burago's weighted graph in multiples of the net's spacing δ (default 4)")
    p.add_argument("--rho-factors", type=comma_list(float, what="numbers"), default=None, metavar="F,F,...",
                   help="ρ/δ of the radius sweep (default 2,3,4,5,6)")
    p.add_argument("--epsilons", type=comma_list(float, what="numbers"), default=None, metavar="E,E,...",
                   help="deformation amplitudes ε (default 0,0.25,0.5,0.75,1)")
    p.add_argument("--lmax", type=positive_int, default=None,
                   help="follow the clusters l = 1..lmax (default 3)")
    p.add_argument("--s3-points", type=positive_int, default=None,
                   help="points of the epsilon-net of S³ (default 5000)")
    p.add_argument("--seed", type=int, default=0, help="seed of the random samples (default 0)")


def run(args: argparse.Namespace, progress: ProgressCallback) -> StudyResult:
    """Run the eigenspaces study with the parsed ``args``; return its result."""
    cfg = EigenspacesConfig.quick_config(seed=args.seed) if args.quick else EigenspacesConfig(seed=args.seed)
    # the options the command line sets, as the config's types (tuples for lists)
    changes: dict[str, Any] = {k: (tuple(v) if isinstance(v, list) else v) for k, v in (
        ("coefficients", args.coeffs), ("points", args.points), ("sizes", args.sizes),
        ("rho_factor", args.rho_factor), ("rho_factors", args.rho_factors), ("epsilons", args.epsilons),
        ("lmax", args.lmax), ("s3_points", args.s3_points)) if v is not None}
    if changes:
        cfg = replace(cfg, **changes)
    return eigenspaces_study(cfg, progress=progress)
