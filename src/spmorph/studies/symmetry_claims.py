"""The claims of the SP-MORPH report's facial-symmetry experiment, each with its literal test.

As in :mod:`spmorph.studies.accuracy_claims`, every function takes numbers
a run measured (plain mappings, one entry per template) and returns one
:class:`~spmorph.studies.claims.Claim` with its verdict computed from them;
:func:`spmorph.studies.symmetry.symmetry_study` extracts the numbers.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import TypeAlias

import numpy as np

from .._typing import FloatArray
from .claims import SIMILAR_FACTOR, Claim, judge_all, judge_groups, not_testable, within_factor

__all__ = [
    "SEED",
    "EXACT",
    "swap_found",
    "swaps_between_close_eigenvalues",
    "progressive_change",
    "diffusion_close_to_cotan",
    "quarter_root_symmetric",
    "template_symmetric",
    "plain_scaling_exact",
]

SEED = "SP-MORPH report"
#: "Exactly", "perfectly": to this relative round-off.
EXACT = 1e-10


#: Per-level numbers of one template: a sequence or a 1-D array.
Values: TypeAlias = "Sequence[float] | FloatArray"


def _g(v: float) -> str:
    return f"{v:.3g}"


def swap_found(first: int, second: int, swaps: Mapping[str, Sequence[tuple[float, int, int]]],
               k: int | None = None) -> Claim:
    """Fig. 9 text: eigenfunctions ``first`` and ``second`` (1-based) change places as the asymmetry grows.

    Parameters
    ----------
    first, second : int
        The pair of eigenfunctions (1-based positions among the non-zero modes).
    swaps : mapping of str to sequence of (float, int, int)
        ``swaps[template]`` lists the detected swaps as ``(level %, first,
        second)`` (1-based positions among the non-zero modes).
    k : int, optional
        How many eigenfunctions were followed; below ``second`` the claim is
        not testable.

    Returns
    -------
    Claim
        Reproduced when every template shows the swap at some level.
    """
    if k is not None and k < second:
        return not_testable(SEED, "Fig. 9 text, second observation",
                            f"As one side of the symmetric face grows (0 to 20 %), eigenfunctions {first} "
                            f"and {second} change places.",
                            f"φ{first}↔φ{second} among the matched eigenfunctions",
                            f"only {k} eigenfunctions were followed")
    cases = {t: any((a, b) == (first, second) for _, a, b in s) for t, s in swaps.items()}
    measured = "; ".join(f"{t}: " + (", ".join(f"φ{a}↔φ{b} at {p:g} %" for p, a, b in s) or "no swap")
                         for t, s in swaps.items())
    return judge_all(SEED, "Fig. 9 text, second observation",
                     f"As one side of the symmetric face grows (0 to 20 %), eigenfunctions {first} and "
                     f"{second} change places.",
                     "the matched eigenfunctions (largest M-overlap between consecutive levels) show "
                     f"φ{first}↔φ{second} at some level, on every template", cases,
                     measured="swaps detected: " + measured)


def swaps_between_close_eigenvalues(swaps: Mapping[str, tuple[float, float]]) -> Claim:
    """Fig. 9 text: the swaps happen between eigenvalues that are very close.

    Parameters
    ----------
    swaps : mapping of str to (float, float)
        ``swaps[name] = (relative gap of the pair before the swap, median
        relative gap of consecutive eigenvalues among the first k)``.

    Returns
    -------
    Claim
        Reproduced when every swapping pair is closer than the median gap;
        not testable without a swap.
    """
    if not swaps:
        return not_testable(SEED, "Fig. 9 text, second observation",
                            "The order swaps are due to eigenvalues that are very close to each other.",
                            "relative gap of each swapping pair < the median gap of consecutive eigenvalues",
                            "no swap was detected on any template, so there is no pair to test")
    cases = {s: gap < median for s, (gap, median) in swaps.items()}
    return judge_all(SEED, "Fig. 9 text, second observation",
                     "The order swaps are due to eigenvalues that are very close to each other.",
                     "for each detected swap, the relative gap (λ_b − λ_a)/λ_a of the pair at the level "
                     "before "
                     "it < the median relative gap of consecutive eigenvalues among the first k there", cases,
                     measured="; ".join(f"{s}: gap {_g(g)} vs median {_g(m)}" for s, (g, m) in swaps.items()))


def progressive_change(index: Mapping[str, Values], subspace: Mapping[str, Values],
                       levels: Sequence[float]) -> Claim:
    """Fig. 9 text: more asymmetry changes the spectral components progressively.

    Per template, the spectral asymmetry index and the distance of the
    first-k eigenspace from the template's (mean sin² of the principal
    angles) must rise at every step of the asymmetry levels.

    Parameters
    ----------
    index : mapping of str to sequence of float
        The spectral asymmetry index of each template at each level.
    subspace : mapping of str to sequence of float
        The eigenspace distance from the template's at each level.
    levels : sequence of float
        The asymmetry levels, percent.

    Returns
    -------
    Claim
        Judged per template, then combined.
    """
    groups = {}
    for t in index:
        cases = {}
        for i in range(1, len(levels)):
            cases[f"index {levels[i - 1]:g}→{levels[i]:g} %"] = bool(index[t][i] > index[t][i - 1])
            cases[f"eigenspace {levels[i - 1]:g}→{levels[i]:g} %"] = bool(subspace[t][i] > subspace[t][i - 1])
        groups[t] = judge_all(SEED, "Fig. 9 text", t, "rises", cases)
    measured = "; ".join(f"{t}: index " + " → ".join(_g(v) for v in index[t]) + ", eigenspace distance "
                         + " → ".join(_g(v) for v in subspace[t]) for t in index)
    return judge_groups(SEED, "Fig. 9 text, first observation",
                        "Adding asymmetry step by step changes the spectral components step by step.",
                        "on every template, the spectral asymmetry index and the distance of the first-k "
                        "eigenspace from the symmetric template's (mean sin² of the principal angles) both "
                        "strictly rise at every step of p", groups, measured=measured)


def diffusion_close_to_cotan(eigenvalues: Mapping[str, tuple[Values, Values]],
                             index: Mapping[str, Mapping[str, tuple[float, float]]],
                             overlap: Mapping[str, Values]) -> Claim:
    """Spectrum section: the diffusion-based Laplacian gives results not too different from cotan's.

    "Not too different" is :data:`~spmorph.studies.claims.SIMILAR_FACTOR`
    (within a factor 1.5) for each quantity.

    Parameters
    ----------
    eigenvalues : mapping of str to (sequence of float, sequence of float)
        ``eigenvalues[t] = (cotan λ_1..k, heat λ_1..k)`` on the symmetric
        template ``t``.
    index : mapping of str to mapping of str to (float, float)
        ``index[t][level] = (cotan, heat)`` spectral asymmetry indices at
        asymmetric levels.
    overlap : mapping of str to sequence of float
        The largest ``|⟨u, v⟩_M|`` of each cotan eigenfunction with a heat
        eigenfunction (M-normalized).

    Returns
    -------
    Claim
        Judged per template, then combined.
    """
    groups: dict[str, Claim] = {}
    parts = []
    for t in eigenvalues:
        lc, lh = (np.asarray(v, dtype=float) for v in eigenvalues[t])
        ov = np.asarray(overlap[t], dtype=float)
        cases = {f"λ{i + 1}": within_factor(a, b) for i, (a, b) in enumerate(zip(lc, lh, strict=True))}
        cases.update({f"index at {lev}": within_factor(a, b) for lev, (a, b) in index[t].items()})
        cases.update({f"φ{i + 1} overlap": bool(v >= 1.0 / SIMILAR_FACTOR) for i, v in enumerate(ov)})
        groups[t] = judge_all(SEED, "Laplacian spectrum section", t, "similar", cases)
        ratio = lh / lc
        parts.append(f"{t}: heat/cotan eigenvalue ratio {_g(ratio.min())}..{_g(ratio.max())}; "
                     + ", ".join(f"index at {lev} cotan {_g(a)}, heat {_g(b)} (×{_g(b / a)})"
                                 for lev, (a, b) in index[t].items())
                     + f"; smallest eigenfunction overlap {_g(ov.min())}")
    return judge_groups(SEED, "Laplacian spectrum section",
                        "The diffusion-based Laplacian gives results not too different from the cotangent "
                        "one.",
                        f"'not too different' = similar (within a factor {SIMILAR_FACTOR:g}): each of the "
                        "first k eigenvalues of the symmetric template, and the spectral asymmetry index at "
                        f"the largest p, of heat (default h) within {SIMILAR_FACTOR:g}× of cotan's, and each "
                        f"cotan eigenfunction with an M-overlap ≥ 1/{SIMILAR_FACTOR:g} with some heat "
                        "eigenfunction",
                        groups, measured="; ".join(parts))


def quarter_root_symmetric(correlation: Mapping[str, float]) -> Claim:
    """Fig. 9 text: the display |u|^(1/4) turns antisymmetric eigenfunctions into symmetric pictures.

    Parameters
    ----------
    correlation : mapping of str to float
        ``correlation[template]``: the smallest, over the first k
        eigenfunctions of the symmetric template, correlation of
        ``|u|^(1/4)`` with its mirror image.

    Returns
    -------
    Claim
        Reproduced when every correlation is 1 to :data:`EXACT`.
    """
    cases = {t: c >= 1.0 - EXACT for t, c in correlation.items()}
    below = ", ".join(f"{t} {1 - c:.1e} below 1" for t, c in correlation.items())
    return judge_all(SEED, "Fig. 9 text",
                     "Drawing |u|^(1/4) instead of u makes symmetry easier to see: an antisymmetric "
                     "eigenfunction becomes a symmetric picture.",
                     "on each symmetric template, every one of the first k eigenfunctions has "
                     f"corr(|u|^¼, |u|^¼ ∘ mirror) ≥ 1 − {EXACT:g}", cases,
                     measured="smallest correlation: " + below)


def template_symmetric(residual: Mapping[str, float], index: Mapping[str, float]) -> Claim:
    """Template section: averaging with the mirrored copies gives a perfectly symmetric template.

    Parameters
    ----------
    residual : mapping of str to float
        ``residual[t]``: largest ``|S(P V) − V|`` relative to the template's
        size.
    index : mapping of str to float
        ``index[t]``: its spectral asymmetry index.

    Returns
    -------
    Claim
        Reproduced when both are at most :data:`EXACT` on every template.
    """
    cases: dict[str, bool] = {}
    for t in residual:
        cases[f"{t}: geometry"] = residual[t] <= EXACT
        cases[f"{t}: spectrum"] = index[t] <= EXACT
    return judge_all(SEED, "Laplacian spectrum and facial symmetry, first paragraph",
                     "Averaging the faces with their mirrored copies gives a perfectly symmetric template.",
                     "on every template: largest distance between a vertex and the mirror image of its "
                     "partner "
                     f"≤ {EXACT:g} × the template's size, and spectral asymmetry index ≤ {EXACT:g}", cases,
                     measured="; ".join(f"{t}: residual {_g(residual[t])}, index {_g(index[t])}"
                                        for t in residual))


def plain_scaling_exact(error: Mapping[str, tuple[float, float]], percent: float) -> Claim:
    """Fig. 8 text: the asymmetry is the left side's distances to the mid-sagittal plane scaled by p %.

    Parameters
    ----------
    error : mapping of str to (float, float)
        ``error[t] = (largest relative deviation of the left side's new plane
        distances from (1 + p/100) × the old, largest move of a right-side
        vertex)``.
    percent : float
        ``p``.

    Returns
    -------
    Claim
        Reproduced when the deviation is at most :data:`EXACT` and no
        right-side vertex moves, on every template.
    """
    cases = {t: l2 <= EXACT and r == 0.0 for t, (l2, r) in error.items()}
    return judge_all(SEED, "Fig. 8 text",
                     "The face is made asymmetric by scaling the distance of every left-side point to the "
                     f"mid-sagittal plane by a percentage ({percent:g} % in Fig. 8).",
                     f"at {percent:g} %: each left-side vertex's plane distance is (1 + p/100) × its "
                     f"template value to {EXACT:g} (relative), and no right-side vertex moves, on every "
                     "template", cases,
                     measured="; ".join(f"{t}: left deviation {_g(a)}, right move {_g(b)}"
                                        for t, (a, b) in error.items()))
