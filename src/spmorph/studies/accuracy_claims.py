"""The claims of the SP-MORPH report's operator comparison, each with its literal test.

Every function here takes the numbers a run measured (plain mappings, so a
test can feed numbers where a claim must fail, pass or partly pass) and
returns one :class:`~spmorph.studies.claims.Claim`: the claim restated in
this project's words, where the report makes it, the test with its
threshold, what was measured and the verdict computed from it.
:func:`spmorph.studies.accuracy.accuracy_study` extracts the numbers and
calls them.

Thresholds (:mod:`spmorph.studies.claims`): "always" and "in all cases" mean
every case measured; "similar" a factor of at most 1.5
(:data:`~spmorph.studies.claims.SIMILAR_FACTOR`); "little impact" a relative
change of at most 10 % (:data:`~spmorph.studies.claims.LITTLE_IMPACT`), and
"sensitive" its negation; "bigger" beyond "similar" (a factor above 1.5).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import numpy as np

from .._typing import FloatArray
from .claims import (
    LITTLE_IMPACT,
    SIMILAR_FACTOR,
    Claim,
    judge_all,
    not_testable,
    within_factor,
    within_relative,
)

__all__ = [
    "SEED",
    "VISIBLE_FRACTION",
    "VISIBLE_QUANTILE",
    "DIFFERENT_PATTERN",
    "NEIGHBOURHOOD_FACTOR",
    "visual_similarity",
    "cotan_more_accurate",
    "cotan_more_consistent",
    "heat_patterns_differ",
    "cotan_pole_errors",
    "heat_no_pole_errors",
    "cotan_hurt_by_uneven_triangulations",
    "cotan_hurt_by_aspect_ratio",
    "heat_sensitive_to_valence",
    "voronoi_attenuates_valence",
    "valley_in_h",
    "optimum_depends_on_density",
    "cotan_always_best",
    "voronoi_lowers_error_and_h",
    "density_improves_all",
    "latlon_cotan_similar_to_heat",
    "latlon_voronoi_best",
    "random_cotan_worse",
    "random_needs_larger_neighbourhood",
    "random_voronoi_little_impact",
    "voronoi_helps_somewhere",
    "heat_needs_large_neighbourhoods",
    "large_neighbourhoods_cost",
    "geodesic_distances_better",
    "chords_fine_for_small_h",
    "heat_converges_pointwise",
    "noise_not_testable",
]

#: A run's numbers, as a list or an array.
_Numbers = Sequence[float] | FloatArray

SEED = "SP-MORPH report"
#: "Looks very similar" to the eye: an error below this fraction of the colour range is not visible
#: (a twentieth: less than one step of a 20-step colour scale) ...
VISIBLE_FRACTION = 0.05
#: ... at this share of the vertices (isolated specks allowed).
VISIBLE_QUANTILE = 0.99
#: "Quite different" error patterns: a correlation below this.
DIFFERENT_PATTERN = 0.5
#: "Considerably larger than the 1-ring": at least this many times the 1-ring's vertex count.
NEIGHBOURHOOD_FACTOR = 2.0


def _g(v: float) -> str:
    return f"{v:.3g}"


def _pairs(values: Mapping[str, float]) -> str:
    return ", ".join(f"{k} {_g(v)}" for k, v in values.items())


def visual_similarity(p99: Mapping[str, Mapping[str, float]], colour_range: float) -> Claim:
    """Fig. 3/4 text: every operator's Δx² looks like the exact one on each of the report's three spheres.

    ``p99[sphere][operator]`` is the 99th percentile of ``|Δ_h x² − Δx²|``
    over the vertices, ``colour_range`` the range of the exact field (6 for
    ``2 − 6x²``).

    Parameters
    ----------
    p99 : mapping of str to mapping of str to float
        The 99th percentile of ``|Δ_h x² − Δx²|`` per sphere and operator.
    colour_range : float
        The range of the exact field.

    Returns
    -------
    Claim
        With the verdict computed from the cases.
    """
    limit = VISIBLE_FRACTION * colour_range
    cases = {f"{s}: {op}": v <= limit for s, ops in p99.items() for op, v in ops.items()}
    measured = "99th percentiles of |error|: " + "; ".join(f"{s}: {_pairs(ops)}" for s, ops in p99.items())
    return judge_all(SEED, "Fig. 4 text (visual comparison with Fig. 3)",
                     "On each of the three spheres of about 8,000 points (latitude-longitude, and the two "
                     "near-uniform ones), the cotangent and the heat-diffusion Δx² look very much like the "
                     "exact one drawn in Fig. 3.",
                     f"at {100 * VISIBLE_QUANTILE:.0f} % of the vertices |Δ_h x² − Δx²| ≤ "
                     f"{VISIBLE_FRACTION:g} × the range of Δx² (= {_g(limit)}: less than one step of a "
                     "20-step colour scale), for every operator on every sphere (heat operators at their "
                     "best h)", cases, measured=measured)


def cotan_more_accurate(cotan: Mapping[str, float], heat: Mapping[str, float]) -> Claim:
    """Fig. 4 text: cotan's error is below heat's on each of the report's three spheres.

    Parameters
    ----------
    cotan, heat : mapping of str to float
        Each operator's error per sphere (heat at its best h).

    Returns
    -------
    Claim
        With the verdict computed from the cases.
    """
    cases = {s: cotan[s] < heat[s] for s in cotan}
    measured = "; ".join(f"{s}: cotan {_g(cotan[s])}, heat {_g(heat[s])}" for s in cotan)
    return judge_all(SEED, "Fig. 4 text (main conclusion)",
                     "The cotangent operator is more accurate than the heat-diffusion one on the three "
                     "spheres of Fig. 4.",
                     "normalized L2 error of Δx²: cotan < heat (at its best h) on every one of the three "
                     "spheres",
                     cases, measured=measured)


def cotan_more_consistent(errors: Mapping[str, Mapping[str, float]]) -> Claim:
    """Fig. 4 text: cotan's error varies less than heat's between the near-uniform spheres.

    ``errors[operator][sphere]``; consistency is the spread
    ``max / min`` of an operator's error over the near-uniform spheres.

    Parameters
    ----------
    errors : mapping of str to mapping of str to float
        The error per operator and near-uniform sphere.

    Returns
    -------
    Claim
        With the verdict computed from the cases.
    """
    spread = {op: max(e.values()) / min(e.values()) for op, e in errors.items()}
    cases = {"cotan spread < heat spread": spread["cotan"] < spread["heat"]}
    measured = ("spread max/min of the error over the near-uniform spheres: " + _pairs(spread)
                + "; errors " + "; ".join(f"{op}: {_pairs(e)}" for op, e in errors.items()))
    return judge_all(SEED, "Fig. 4 text (main conclusion)",
                     "The cotangent operator is, above all, more consistent than the heat-diffusion one: its "
                     "error changes less from one near-uniform sphere to the other.",
                     "spread (largest / smallest error over the near-uniform spheres) of cotan < that of "
                     "heat (at its best h on each)", cases, measured=measured)


def heat_patterns_differ(correlation: Mapping[str, float]) -> Claim:
    """Fig. 4 text: heat's error patterns on the two near-uniform spheres are quite different, cotan's not.

    ``correlation[operator]``: Pearson correlation of the operator's
    pointwise ``|error|`` on one near-uniform sphere with its error on the
    other, sampled at the nearest vertex.

    Parameters
    ----------
    correlation : mapping of str to float
        The correlation of the two spheres' error maps, per operator.

    Returns
    -------
    Claim
        With the verdict computed from the cases.
    """
    cases = {f"heat correlation < {DIFFERENT_PATTERN:g}": correlation["heat"] < DIFFERENT_PATTERN,
             "heat correlation < cotan correlation": correlation["heat"] < correlation["cotan"]}
    return judge_all(SEED, "Fig. 4 text",
                     "The heat-diffusion operator produces error patterns that differ strongly between the "
                     "two near-uniform spheres, unlike the cotangent operator.",
                     "correlation of the |error| maps of the two near-uniform spheres (nearest vertex): "
                     f"heat's below {DIFFERENT_PATTERN:g} ('quite different') and below cotan's", cases,
                     measured="correlations: " + _pairs(correlation))


def cotan_pole_errors(ratio: float, context: str = "") -> Claim:
    """Fig. 4 text: on the latitude-longitude sphere cotan's errors are bigger at the poles.

    Parameters
    ----------
    ratio : float
        Cotan's pole/equator RMS error ratio on the lat-long sphere.
    context : str, optional
        A note for the measured text (the other triangulation's ratio).

    Returns
    -------
    Claim
        With the verdict computed from the cases.
    """
    return judge_all(SEED, "Fig. 4 text",
                     "On the latitude-longitude sphere the cotangent operator's errors are larger at the "
                     "poles, where the points crowd and the triangles get long and thin.",
                     f"RMS error of Δx² over |z| > 0.95 / RMS error over |z| < 0.2 > {SIMILAR_FACTOR:g} "
                     "(bigger: beyond 'similar')", {"latlon": ratio > SIMILAR_FACTOR},
                     measured=f"cotan pole/equator ratio {_g(ratio)}" + (f" ({context})" if context else ""))


def heat_no_pole_errors(ratio: float, context: str = "") -> Claim:
    """Fig. 4 text: on the latitude-longitude sphere heat has no trouble at the poles.

    Parameters
    ----------
    ratio : float
        Heat's pole/equator RMS error ratio on the lat-long sphere.
    context : str, optional
        A note for the measured text (the other triangulation's ratio).

    Returns
    -------
    Claim
        With the verdict computed from the cases.
    """
    return judge_all(SEED, "Fig. 4 text",
                     "On the latitude-longitude sphere the heat-diffusion operator has no problem at the "
                     "poles: the denser points there help its integral.",
                     "heat's (best h) RMS error over |z| > 0.95 / RMS error over |z| < 0.2 ≤ "
                     f"{SIMILAR_FACTOR:g} (no larger than 'similar')", {"latlon": ratio <= SIMILAR_FACTOR},
                     measured=f"heat pole/equator ratio {_g(ratio)}" + (f" ({context})" if context else ""))


def cotan_hurt_by_uneven_triangulations(ratio: Mapping[str, float], uneven: Sequence[str],
                                        uniform: Sequence[str]) -> Claim:
    """Quantitative section, first paragraph: uneven triangulations cost cotan more than heat.

    ``ratio[sphere]`` = cotan error / heat error (best h): each uneven
    sphere's ratio must exceed each near-uniform sphere's.

    Parameters
    ----------
    ratio : mapping of str to float
        Cotan error / heat error per sphere.
    uneven, uniform : sequence of str
        The spheres of each kind.

    Returns
    -------
    Claim
        With the verdict computed from the cases.
    """
    cases = {f"{u} vs {v}": ratio[u] > ratio[v] for u in uneven for v in uniform}
    return judge_all(SEED, "Quantitative comparisons, first paragraph",
                     "Cotan's advantage holds for idealized triangulations only: uneven triangulations hurt "
                     "the cotangent operator more than the heat-diffusion one.",
                     "cotan error / heat error (best h) on each uneven sphere (latitude-longitude, random) > "
                     "the same ratio on each near-uniform sphere", cases,
                     measured="cotan/heat ratios: " + _pairs(ratio))


def cotan_hurt_by_aspect_ratio(quartile_ratio: Mapping[str, float]) -> Claim:
    """Quantitative section, second paragraph: cotan has trouble with triangles of very unequal edges.

    ``quartile_ratio[sphere]``: RMS cotan error at the vertices whose worst
    incident triangle is in the top quarter of edge-length ratios, over the
    RMS error at those in the bottom quarter.

    Parameters
    ----------
    quartile_ratio : mapping of str to float
        The top-quarter / bottom-quarter RMS error ratio per sphere.

    Returns
    -------
    Claim
        With the verdict computed from the cases.
    """
    cases = {s: r >= SIMILAR_FACTOR for s, r in quartile_ratio.items()}
    return judge_all(SEED, "Quantitative comparisons, second paragraph",
                     "The cotangent operator has trouble with triangles whose edges differ much in length "
                     "(large aspect ratios).",
                     "RMS cotan error at vertices in the top quarter of worst-incident-triangle edge ratio "
                     f"(longest / shortest edge) ≥ {SIMILAR_FACTOR:g} × that in the bottom quarter, on each "
                     "uneven sphere",
                     cases, measured="top/bottom quarter ratios: " + _pairs(quartile_ratio))


def _changes(errors: Mapping[str, Mapping[str, float]], op: str) -> dict[str, float]:
    labels = list(errors)
    base = errors[labels[0]][op]
    return {lab: abs(errors[lab][op] - base) / base for lab in labels[1:]}


def heat_sensitive_to_valence(errors: Mapping[str, Mapping[str, float]],
                              spread: Mapping[str, float]) -> Claim:
    """Quantitative section, second paragraph: heat's error depends on the vertex valences.

    ``errors[level][operator]`` are best-h errors on one point set with a
    growing spread of valences (the first level unflipped), ``spread[level]``
    the standard deviation of the valence.

    Parameters
    ----------
    errors : mapping of str to mapping of str to float
        The best-h error per flip level and operator.
    spread : mapping of str to float
        The valence's standard deviation per flip level.

    Returns
    -------
    Claim
        With the verdict computed from the cases.
    """
    change = _changes(errors, "heat")
    cases = {f"valence std {_g(spread[lab])}": c > LITTLE_IMPACT for lab, c in change.items()}
    measured = ("heat error (best h) " + ", ".join(f"{_g(errors[lab]['heat'])} at valence std "
                                                   f"{_g(spread[lab])}"
                                                  for lab in errors)
                + "; relative change " + ", ".join(f"{100 * c:.0f} %" for c in change.values()))
    return judge_all(SEED, "Quantitative comparisons, second paragraph",
                     "The heat-diffusion operator is sensitive to the valence of the vertices.",
                     "same points, edges flipped to spread the valences: heat's best-h error changes by "
                     f"more than {100 * LITTLE_IMPACT:.0f} % (beyond 'little impact') from the unflipped "
                     "sphere at every flipped level", cases, measured=measured)


def voronoi_attenuates_valence(errors: Mapping[str, Mapping[str, float]],
                               spread: Mapping[str, float]) -> Claim:
    """Quantitative section, third paragraph: the Voronoi areas remove or attenuate heat's valence dependence.

    Parameters
    ----------
    errors : mapping of str to mapping of str to float
        The best-h error per flip level and operator (the first level unflipped).
    spread : mapping of str to float
        The valence's standard deviation per flip level.

    Returns
    -------
    Claim
        With the verdict computed from the cases.
    """
    heat, voro = _changes(errors, "heat"), _changes(errors, "heat-voronoi")
    cases = {f"valence std {_g(spread[lab])}": voro[lab] < heat[lab] for lab in heat}
    measured = "; ".join(f"valence std {_g(spread[lab])}: heat {100 * heat[lab]:.0f} %, heat-voronoi "
                         f"{100 * voro[lab]:.0f} %" for lab in heat)
    return judge_all(SEED, "Quantitative comparisons, third paragraph",
                     "Weighting the heat kernel with the Voronoi areas of Meyer et al. instead of a third of "
                     "each triangle removes or at least weakens its dependence on the valences.",
                     "relative change of the best-h error from the unflipped sphere: heat-voronoi's < heat's "
                     "at every flipped level", cases, measured="relative changes " + measured)


def _valley(h: _Numbers, errors: _Numbers) -> bool:
    e = np.asarray(errors, dtype=float)
    k = int(np.argmin(e))
    return 0 < k < e.size - 1 and bool(np.all(np.diff(e[:k + 1]) < 0) and np.all(np.diff(e[k:]) > 0))


def valley_in_h(curves: Mapping[str, tuple[_Numbers, _Numbers]]) -> Claim:
    """Fig. 5, second bullet: heat's error against h is valley-shaped.

    ``curves[density] = (h values, errors)`` of the heat operator.

    Parameters
    ----------
    curves : mapping of str to (h values, errors)
        The heat operator's error against h per density.

    Returns
    -------
    Claim
        With the verdict computed from the cases.
    """
    cases = {d: _valley(h, e) for d, (h, e) in curves.items()}
    measured = "; ".join(f"{d}: minimum at h/ē² index {int(np.argmin(e)) + 1} of {len(e)}"
                         for d, (h, e) in curves.items())
    return judge_all(SEED, "Fig. 5 text, second bullet",
                     "The heat-diffusion operator's error depends strongly on the neighbourhood size h, with "
                     "a valley: one best h, worse on either side.",
                     "at every density of the near-uniform sweep, heat's error strictly falls over the h "
                     "grid up to its minimum and strictly rises after it, the minimum inside the grid", cases,
                     measured=measured)


def optimum_depends_on_density(h_opt: Mapping[str, float]) -> Claim:
    """Fig. 5, second bullet: the optimal h depends on the sampling density (smaller for denser meshes).

    Parameters
    ----------
    h_opt : mapping of str to float
        Heat's optimal h per density, in increasing density.

    Returns
    -------
    Claim
        With the verdict computed from the cases.
    """
    keys = list(h_opt)
    cases = {f"{a} → {b}": h_opt[b] < h_opt[a] for a, b in zip(keys, keys[1:], strict=False)}
    return judge_all(SEED, "Fig. 5 text, second bullet",
                     "The best neighbourhood size depends on the sampling density of the surface.",
                     "heat's optimal h (parabola through the grid minimum) strictly decreases at every step "
                     "of the near-uniform density sweep", cases, measured="optimal h: " + _pairs(h_opt))


def cotan_always_best(cotan: Mapping[str, float], heat: Mapping[str, float],
                      voronoi: Mapping[str, float]) -> Claim:
    """Fig. 5, first bullet: cotan is always more accurate than both heat operators on near-uniform spheres.

    Parameters
    ----------
    cotan, heat, voronoi : mapping of str to float
        Each operator's best-h error per case.

    Returns
    -------
    Claim
        With the verdict computed from the cases.
    """
    cases: dict[str, bool] = {}
    for c in cotan:
        cases[f"{c} vs heat"] = cotan[c] < heat[c]
        cases[f"{c} vs heat-voronoi"] = cotan[c] < voronoi[c]
    measured = "; ".join(f"{c}: cotan {_g(cotan[c])}, heat {_g(heat[c])}, heat-voronoi {_g(voronoi[c])}"
                         for c in cotan)
    return judge_all(SEED, "Fig. 5 text, first bullet",
                     "On near-uniform spheres the cotangent operator is always more accurate than both other "
                     "methods (heat diffusion, and heat diffusion with Voronoi areas).",
                     "cotan error < best-h error of heat and < best-h error of heat-voronoi, in every case "
                     "(every density of the sweep and every near-uniform sphere)", cases, measured=measured)


def voronoi_lowers_error_and_h(heat: Mapping[str, float], voronoi: Mapping[str, float],
                               heat_h: Mapping[str, float], voronoi_h: Mapping[str, float]) -> Claim:
    """Fig. 5, third bullet: Voronoi areas lower both heat's best error and the h where it is reached.

    Parameters
    ----------
    heat, voronoi : mapping of str to float
        The two heat operators' best-h error per density.
    heat_h, voronoi_h : mapping of str to float
        Their optimal h per density.

    Returns
    -------
    Claim
        With the verdict computed from the cases.
    """
    cases: dict[str, bool] = {}
    for d in heat:
        cases[f"{d}: error"] = voronoi[d] < heat[d]
        cases[f"{d}: optimal h"] = voronoi_h[d] < heat_h[d]
    measured = "; ".join(f"{d}: error {_g(heat[d])} → {_g(voronoi[d])}, h* {_g(heat_h[d])} → "
                         f"{_g(voronoi_h[d])}"
                         for d in heat)
    return judge_all(SEED, "Fig. 5 text, third bullet",
                     "Voronoi areas improve the heat operator: both its smallest error and the neighbourhood "
                     "size where it is reached go down.",
                     "at every density of the near-uniform sweep: heat-voronoi's best error < heat's, and "
                     "its optimal h < heat's", cases, measured="heat → heat-voronoi: " + measured)


def density_improves_all(errors: Mapping[str, Mapping[str, float]]) -> Claim:
    """Fig. 5, fourth bullet: denser sampling lowers the error of every method.

    ``errors[operator][density]`` in increasing density.

    Parameters
    ----------
    errors : mapping of str to mapping of str to float
        The error per operator and density.

    Returns
    -------
    Claim
        With the verdict computed from the cases.
    """
    cases: dict[str, bool] = {}
    for op, e in errors.items():
        keys = list(e)
        for a, b in zip(keys, keys[1:], strict=False):
            cases[f"{op} {a} → {b}"] = e[b] < e[a]
    measured = "; ".join(f"{op}: " + " → ".join(_g(v) for v in e.values()) for op, e in errors.items())
    return judge_all(SEED, "Fig. 5 text, fourth bullet",
                     "Denser sampling gives better results for every method.",
                     "each operator's error (heat operators at their best h) strictly decreases at every "
                     "step of the near-uniform density sweep", cases, measured=measured)


def latlon_cotan_similar_to_heat(cotan: Mapping[str, float], heat: Mapping[str, float],
                                 context: str = "") -> Claim:
    """Fig. 7 (left) text: on lat-long spheres cotan's error becomes similar to heat's.

    Parameters
    ----------
    cotan, heat : mapping of str to float
        The error per density of lat-long spheres.
    context : str, optional
        A note for the measured text (the other triangulation's ratios).

    Returns
    -------
    Claim
        With the verdict computed from the cases.
    """
    cases = {d: within_factor(cotan[d], heat[d]) for d in cotan}
    measured = "; ".join(f"{d}: cotan {_g(cotan[d])}, heat {_g(heat[d])} (×{_g(cotan[d] / heat[d])})"
                         for d in cotan)
    return judge_all(SEED, "Fig. 7 (left) text",
                     "With latitude-longitude sampling the cotangent operator's error is similar to the "
                     "diffusion operator's.",
                     f"cotan and heat (best h) errors within a factor {SIMILAR_FACTOR:g} of each other at "
                     "every density of the latitude-longitude sweep", cases,
                     measured=measured + (f" ({context})" if context else ""))


def latlon_voronoi_best(cotan: Mapping[str, float], heat: Mapping[str, float], voronoi: Mapping[str, float],
                        context: str = "") -> Claim:
    """Fig. 7 (left) text: on lat-long spheres heat-voronoi is best in all cases.

    Parameters
    ----------
    cotan, heat, voronoi : mapping of str to float
        Each operator's best-h error per density of lat-long spheres.
    context : str, optional
        A note for the measured text (the other triangulation).

    Returns
    -------
    Claim
        With the verdict computed from the cases.
    """
    cases = {d: voronoi[d] < min(cotan[d], heat[d]) for d in cotan}
    measured = "; ".join(f"{d}: cotan {_g(cotan[d])}, heat {_g(heat[d])}, heat-voronoi {_g(voronoi[d])}"
                         for d in cotan)
    return judge_all(SEED, "Fig. 7 (left) text",
                     "With latitude-longitude sampling the heat operator with Voronoi areas gives the best "
                     "results in all cases.",
                     "heat-voronoi's best error is the lowest of the three at every density of the "
                     "latitude-longitude sweep", cases,
                     measured=measured + (f" ({context})" if context else ""))


def random_cotan_worse(cotan: Mapping[str, float], heat: Mapping[str, float],
                       voronoi: Mapping[str, float]) -> Claim:
    """Fig. 7 (right) text: on random points cotan is worse than the diffusion-based operators.

    Parameters
    ----------
    cotan, heat, voronoi : mapping of str to float
        Each operator's best-h error per density of random spheres.

    Returns
    -------
    Claim
        With the verdict computed from the cases.
    """
    cases: dict[str, bool] = {}
    for d in cotan:
        cases[f"{d} vs heat"] = cotan[d] > heat[d]
        cases[f"{d} vs heat-voronoi"] = cotan[d] > voronoi[d]
    measured = "; ".join(f"{d}: cotan {_g(cotan[d])}, heat {_g(heat[d])}, heat-voronoi {_g(voronoi[d])}"
                         for d in cotan)
    return judge_all(SEED, "Fig. 7 (right) text",
                     "With random points the cotangent operator is worse than the diffusion-based ones.",
                     "cotan error > best-h error of heat and of heat-voronoi at every density of the random "
                     "sweep",
                     cases, measured=measured)


def random_needs_larger_neighbourhood(random_h: Mapping[str, Mapping[str, float]],
                                      uniform_h: Mapping[str, Mapping[str, float]]) -> Claim:
    """Fig. 7 (right) text: on random points the optimal neighbourhood is larger than on near-uniform ones.

    ``random_h[operator][density]`` and ``uniform_h[operator][density]``:
    optimal h (length² on the unit sphere) at equal point counts.

    Parameters
    ----------
    random_h, uniform_h : mapping of str to mapping of str to float
        The optimal h per operator and density, on random and on near-uniform spheres.

    Returns
    -------
    Claim
        With the verdict computed from the cases.
    """
    cases = {f"{op} {d}": random_h[op][d] > uniform_h[op][d] for op in random_h for d in random_h[op]}
    measured = "; ".join(f"{op} {d}: {_g(uniform_h[op][d])} → {_g(random_h[op][d])}"
                         for op in random_h for d in random_h[op])
    return judge_all(SEED, "Fig. 7 (right) text",
                     "With random points the diffusion operators need a larger neighbourhood for their best "
                     "result.",
                     "optimal h on the random sphere > optimal h on the near-uniform (Fibonacci) sphere of "
                     "the same point count, for heat and heat-voronoi at every density", cases,
                     measured="optimal h near-uniform → random: " + measured)


def random_voronoi_little_impact(heat: Mapping[str, float], voronoi: Mapping[str, float]) -> Claim:
    """Fig. 7 (right) text: on random points Voronoi areas change little.

    Parameters
    ----------
    heat, voronoi : mapping of str to float
        The two heat operators' best-h error per density of random spheres.

    Returns
    -------
    Claim
        With the verdict computed from the cases.
    """
    cases = {d: within_relative(heat[d], voronoi[d]) for d in heat}
    measured = "; ".join(f"{d}: heat {_g(heat[d])}, heat-voronoi {_g(voronoi[d])}" for d in heat)
    return judge_all(SEED, "Fig. 7 (right) text",
                     "With random points the Voronoi areas have little effect on the heat operator's "
                     "performance.",
                     f"best errors of heat and heat-voronoi within {100 * LITTLE_IMPACT:.0f} % of each other "
                     "at every density of the random sweep", cases, measured=measured)


def voronoi_helps_somewhere(cases: Mapping[str, tuple[float, float, float, float]]) -> Claim:
    """The summary after Fig. 7: Voronoi areas bring an advantage in some cases, in accuracy and in h.

    ``cases[name] = (heat error, heat-voronoi error, heat h*, heat-voronoi h*)``.

    Parameters
    ----------
    cases : mapping of str to (float, float, float, float)
        Per sphere: the two heat operators' errors and optimal h.

    Returns
    -------
    Claim
        With the verdict computed from the cases.
    """
    both = [c for c, (e, ev, h, hv) in cases.items() if ev < e and hv < h]
    shown = ", ".join(both[:6]) + (f" and {len(both) - 6} more" if len(both) > 6 else "")
    return judge_all(SEED, "Summary after Fig. 7",
                     "The Voronoi-area correction of the heat operator is worth using: in some cases it is "
                     "both more accurate and needs a smaller neighbourhood.",
                     "at least one measured case where heat-voronoi has both the lower best error and the "
                     "smaller optimal h", {"some case of this run": bool(both)},
                     measured=(f"{len(both)} of {len(cases)} cases: {shown}" if both else "none of "
                               f"{len(cases)} cases"))


def heat_needs_large_neighbourhoods(neighbours: Mapping[str, tuple[float, float]]) -> Claim:
    """Heat-kernel section: good results need neighbourhoods considerably larger than the 1-ring.

    ``neighbours[sphere] = (mean vertices within 2√h* of a vertex, mean
    1-ring size)`` (``2√h`` is where the kernel ``exp(−d²/4h)`` falls to 1/e).

    Parameters
    ----------
    neighbours : mapping of str to (float, float)
        Per sphere: the mean vertices within 2√h* and the mean 1-ring size.

    Returns
    -------
    Claim
        With the verdict computed from the cases.
    """
    cases = {s: n >= NEIGHBOURHOOD_FACTOR * ring for s, (n, ring) in neighbours.items()}
    measured = "; ".join(f"{s}: {n:.1f} vs 1-ring {ring:.1f}" for s, (n, ring) in neighbours.items())
    return judge_all(SEED, "Discrete operators using the heat kernel, last paragraph",
                     "The heat operator reaches its accuracy only with neighbourhoods considerably larger "
                     "than the 1-ring of a vertex.",
                     "at heat's optimal h, the mean number of vertices within 2√h (the kernel's 1/e radius) "
                     f"≥ {NEIGHBOURHOOD_FACTOR:g} × the mean 1-ring size, on every main sphere", cases,
                     measured="vertices within 2√h*: " + measured)


def large_neighbourhoods_cost(h: _Numbers, nonzeros: _Numbers, nbytes: _Numbers,
                              seconds: _Numbers) -> Claim:
    """Quantitative section, second paragraph: larger neighbourhoods take longer and need more memory.

    Parameters
    ----------
    h : sequence of float or ndarray
        The heat operator's h, one per assembly.
    nonzeros, nbytes, seconds : sequence of float or ndarray
        Its non-zeros per row, bytes and build time at each h.

    Returns
    -------
    Claim
        With the verdict computed from the cases.
    """
    nz, mem, t = (np.asarray(v, dtype=float) for v in (nonzeros, nbytes, seconds))
    cases = {"non-zeros rise at every step of h": bool(np.all(np.diff(nz) > 0)),
             "memory rises at every step of h": bool(np.all(np.diff(mem) > 0)),
             f"build time at the largest h ≥ {SIMILAR_FACTOR:g} × at the smallest":
                 bool(t[-1] >= SIMILAR_FACTOR * t[0])}
    measured = (f"h {_g(h[0])} → {_g(h[-1])}: non-zeros per row {_g(nz[0])} → {_g(nz[-1])}, memory "
                f"{mem[0] / 2**20:.3g} → {mem[-1] / 2**20:.3g} MiB, build {t[0]:.3g} → {t[-1]:.3g} s")
    return judge_all(SEED, "Quantitative comparisons, second paragraph",
                     "Larger neighbourhoods are costly: they take longer to compute and need more memory.",
                     "assembled heat operator over the h grid: non-zeros and bytes strictly rise with h, and "
                     f"the build time at the largest h is at least {SIMILAR_FACTOR:g} × that at the smallest",
                     cases, measured=measured)


def geodesic_distances_better(chord: Mapping[str, float], arc: Mapping[str, float]) -> Claim:
    """Heat-kernel section, point 1: the kernel's distances should be geodesic (chords approximate them).

    ``chord[case]`` and ``arc[case]``: errors with Euclidean and with exact
    great-circle distances in the kernel.

    Parameters
    ----------
    chord, arc : mapping of str to float
        The error per case with chords and with great-circle distances.

    Returns
    -------
    Claim
        With the verdict computed from the cases.
    """
    cases = {c: arc[c] <= chord[c] for c in chord}
    return judge_all(SEED, "Discrete operators using the heat kernel, point 1",
                     "The distances in the heat kernel should be geodesic; Euclidean distances only "
                     "approximate them.",
                     "error of Δx² with exact great-circle (geodesic) distances ≤ error with chords, in "
                     "every case (sphere, operator, h)", cases,
                     measured="; ".join(f"{c}: chord {_g(chord[c])}, arc {_g(arc[c])}" for c in chord))


def chords_fine_for_small_h(chord: Mapping[str, float], arc: Mapping[str, float]) -> Claim:
    """Heat-kernel section, point 1: chords are a fair approximation for small neighbourhoods.

    The cases are those with h at or below the operator's optimal h.

    Parameters
    ----------
    chord, arc : mapping of str to float
        The error per case (h at most the optimal h) with chords and with arcs.

    Returns
    -------
    Claim
        With the verdict computed from the cases.
    """
    if not chord:
        return not_testable(SEED, "Discrete operators using the heat kernel, point 1",
                            "Euclidean distances approximate geodesics well enough for small neighbourhoods.",
                            "errors with chords and with great-circle distances within 10 % for h ≤ h*",
                            "no h of the geodesic comparison is at or below the optimal h")
    cases = {c: within_relative(chord[c], arc[c]) for c in chord}
    return judge_all(SEED, "Discrete operators using the heat kernel, point 1",
                     "Euclidean distances are an approximation meant for small enough neighbourhoods, where "
                     "they do not change the result much.",
                     "for every h at or below the operator's optimal h: errors with chords and with "
                     f"great-circle distances within {100 * LITTLE_IMPACT:.0f} % of each other ('little "
                     "impact')", cases,
                     measured="; ".join(f"{c}: chord {_g(chord[c])}, arc {_g(arc[c])}" for c in chord))


def heat_converges_pointwise(max_error: Mapping[str, float]) -> Claim:
    """Heat-kernel section: Belkin et al.'s operator converges pointwise under refinement.

    Parameters
    ----------
    max_error : mapping of str to float
        The largest pointwise error at the default h per density.

    Returns
    -------
    Claim
        With the verdict computed from the cases.
    """
    keys = list(max_error)
    cases = {f"{a} → {b}": max_error[b] < max_error[a] for a, b in zip(keys, keys[1:], strict=False)}
    return judge_all(SEED, "Discrete operators using the heat kernel",
                     "The heat-diffusion operator of Belkin et al. converges pointwise as the mesh is "
                     "refined (with h shrinking with the mesh).",
                     "largest pointwise error of Δx² with the default rule h = 0.2 ē ℓ strictly decreases at "
                     "every step of the near-uniform density sweep", cases,
                     measured="max |error|: " + _pairs(max_error))


def noise_not_testable() -> Claim:
    """Quantitative section, first paragraph: cotan may be more affected by noise.

    Returns
    -------
    Claim
        With the verdict computed from the cases.
    """
    return not_testable(SEED, "Quantitative comparisons, first paragraph",
                        "The cotangent operator could be more affected by noise than the heat operator.",
                        "error of both operators against the exact Δx² under point noise",
                        "noisy points no longer lie on the unit sphere, so Δx² has no exact value to compare "
                        "with; the study tests uneven triangulations of exact points instead")
