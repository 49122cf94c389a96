"""The claims ledger: each claim of a source document, the literal test it gets, and a computed verdict.

A study restates every claim of its source that it touches (in its own words,
with the place in the document), writes down the test as a literal threshold
("always" means every case measured; "similar" means within a factor 1.5 ...),
and computes the verdict from the numbers of the run.  Verdicts are never typed
in: the helpers here turn measured cases into one.

The ledger becomes ``claims.csv`` and opens ``report.md`` (failures first).

Examples
--------
>>> c = judge_all("SP-MORPH report", "Fig. 5 text", "cotan beats heat at every density",
...               "cotan error < heat error at every density",
...               {"1k": True, "4k": True, "16k": False})
>>> c.verdict, c.counterexamples
('partly reproduced', ('16k',))
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Literal

from ..errors import OptionError, check_choice
from .results import Table, markdown_table

__all__ = [
    "Verdict",
    "VERDICTS",
    "Claim",
    "judge_all",
    "judge_fraction",
    "judge_groups",
    "not_testable",
    "within_factor",
    "within_relative",
    "claims_table",
    "claims_markdown",
    "SIMILAR_FACTOR",
    "LITTLE_IMPACT",
    "ORDER_OF_MAGNITUDE",
    "CONSISTENTLY",
]

Verdict = Literal["reproduced", "partly reproduced", "not reproduced", "not testable"]
#: The verdicts, in the order the ledger lists them (failures first).
VERDICTS: tuple[str, ...] = ("not reproduced", "partly reproduced", "not testable", "reproduced")

#: "similar" in a source: the larger value is at most this factor times the smaller.
SIMILAR_FACTOR = 1.5
#: "little impact": a relative change of at most this.
LITTLE_IMPACT = 0.10
#: "an order of magnitude": a ratio of at least this.
ORDER_OF_MAGNITUDE = 10.0
#: "consistently": in at least this share of the cases.
CONSISTENTLY = 0.90

#: How many counterexamples the ``measured`` text names before it says "and N more".
_SHOWN = 6


@dataclass(frozen=True)
class Claim:
    """One claim of a source document, the test it got, what was measured, and the verdict.

    Parameters
    ----------
    seed : str
        The document ("SP-MORPH report", "Dyer, Zhang & Möller 2007", ...).
    location : str
        Where in it ("Fig. 7 (left) text", "Sec. 5.2").
    claim : str
        The claim restated precisely in the study's own words.
    test : str
        The literal test, with its threshold ("cotan error < heat error at every density").
    measured : str
        What this run measured, in a sentence with the numbers.
    verdict : str
        One of :data:`VERDICTS`.
    counterexamples : tuple of str
        The cases that contradict the claim (empty when it is reproduced).
    """

    seed: str
    location: str
    claim: str
    test: str
    measured: str
    verdict: Verdict
    counterexamples: tuple[str, ...] = ()

    def __post_init__(self) -> None:
        check_choice("verdict", self.verdict, VERDICTS)
        for name in ("seed", "location", "claim", "test"):
            if not str(getattr(self, name)).strip():
                raise OptionError(f"a claim needs a non-empty {name}")
        object.__setattr__(self, "counterexamples", tuple(str(c) for c in self.counterexamples))


def _name_cases(cases: Sequence[str]) -> str:
    shown = ", ".join(cases[:_SHOWN])
    return shown + (f" and {len(cases) - _SHOWN} more" if len(cases) > _SHOWN else "")


def _measured(cases: Mapping[str, bool], measured: str) -> tuple[str, tuple[str, ...]]:
    failing = tuple(name for name, ok in cases.items() if not ok)
    held = len(cases) - len(failing)
    text = f"holds in {held} of {len(cases)} cases"
    if failing:
        text += f"; fails for {_name_cases(failing)}"
    return (f"{measured}; {text}" if measured else text), failing


def judge_all(seed: str, location: str, claim: str, test: str, cases: Mapping[str, bool], *,
              measured: str = "") -> Claim:
    """A claim that must hold in every case ("always", "in all cases", "best at every density").

    ``reproduced`` when every case holds, ``not reproduced`` when none does,
    ``partly reproduced`` otherwise (naming the failing cases); ``not
    testable`` when there are no cases.

    Parameters
    ----------
    seed, location, claim, test : str
        As the fields of :class:`Claim`.
    cases : mapping of str to bool
        Whether the claim holds, per case.
    measured : str, optional
        The run's numbers; the count of cases that hold is added.

    Returns
    -------
    Claim
    """
    if not cases:
        return not_testable(seed, location, claim, test, "no case of this run tests it")
    text, failing = _measured({str(k): bool(v) for k, v in cases.items()}, measured)
    if not failing:
        verdict: Verdict = "reproduced"
    elif len(failing) == len(cases):
        verdict = "not reproduced"
    else:
        verdict = "partly reproduced"
    return Claim(seed, location, claim, test, text, verdict, failing)


def judge_fraction(seed: str, location: str, claim: str, test: str, cases: Mapping[str, bool], *,
                   threshold: float = CONSISTENTLY, measured: str = "") -> Claim:
    """A claim that must hold in at least ``threshold`` of the cases ("consistently", "mostly").

    ``reproduced`` at or above ``threshold``, ``not reproduced`` when the
    claim holds in at most half of the cases, ``partly reproduced`` between.

    Parameters
    ----------
    seed, location, claim, test : str
        As the fields of :class:`Claim`.
    cases : mapping of str to bool
        Whether the claim holds, per case.
    threshold : float, optional
        The share of cases that reproduces the claim, in (0.5, 1].
    measured : str, optional
        The run's numbers; the share of cases that hold is added.

    Returns
    -------
    Claim

    Raises
    ------
    OptionError
        A threshold outside (0.5, 1].
    """
    if not 0.5 < threshold <= 1.0:
        raise OptionError(f"threshold must be in (0.5, 1]; got {threshold}")
    if not cases:
        return not_testable(seed, location, claim, test, "no case of this run tests it")
    text, failing = _measured({str(k): bool(v) for k, v in cases.items()}, measured)
    share = 1.0 - len(failing) / len(cases)
    text = f"{text} ({100 * share:.0f} %)"
    if share >= threshold:
        verdict: Verdict = "reproduced"
    elif share <= 0.5:
        verdict = "not reproduced"
    else:
        verdict = "partly reproduced"
    return Claim(seed, location, claim, test, text, verdict, failing)


def judge_groups(seed: str, location: str, claim: str, test: str, groups: Mapping[str, Claim], *,
                 measured: str = "") -> Claim:
    """One claim judged separately per group (per mesh, per decimation method), then combined.

    ``reproduced`` when every group reproduces it, ``not reproduced`` when
    none does (fully or partly), ``partly reproduced`` otherwise; the
    counterexamples are the groups that did not reproduce it, with theirs.

    Parameters
    ----------
    seed, location, claim, test : str
        As the fields of :class:`Claim`.
    groups : mapping of str to Claim
        The claim judged in each group (groups that cannot test it are left out).
    measured : str, optional
        The run's numbers; each group's verdict is added.

    Returns
    -------
    Claim
    """
    judged = {g: c for g, c in groups.items() if c.verdict != "not testable"}
    if not judged:
        return not_testable(seed, location, claim, test, "no group of this run tests it")
    failing = tuple(g for g, c in judged.items() if c.verdict != "reproduced")
    if not failing:
        verdict: Verdict = "reproduced"
    elif all(judged[g].verdict == "not reproduced" for g in failing) and len(failing) == len(judged):
        verdict = "not reproduced"
    else:
        verdict = "partly reproduced"
    details = "; ".join(f"{g}: {c.verdict}"
                        + (f" ({_name_cases(c.counterexamples)})" if c.counterexamples else "")
                        for g, c in judged.items())
    text = f"{measured}; {details}" if measured else details
    return Claim(seed, location, claim, test, text, verdict, failing)


def not_testable(seed: str, location: str, claim: str, test: str, reason: str) -> Claim:
    """A claim this study cannot test, with the reason (missing data, a figure with no numbers).

    Parameters
    ----------
    seed, location, claim, test : str
        As the fields of :class:`Claim`.
    reason : str
        Why it cannot be tested (the ``measured`` text).

    Returns
    -------
    Claim
        With the verdict ``not testable``.
    """
    return Claim(seed, location, claim, test, reason, "not testable")


def within_factor(a: float, b: float, factor: float = SIMILAR_FACTOR) -> bool:
    """``max(a, b) <= factor · min(a, b)`` for positive ``a`` and ``b`` ("similar").

    Parameters
    ----------
    a, b : float
        The two numbers.
    factor : float, optional
        The largest ratio that counts as similar.

    Returns
    -------
    bool
        False for a number that is not positive and finite.

    Examples
    --------
    >>> within_factor(0.028, 0.0136), within_factor(1.0, 1.4)
    (False, True)
    """
    if not (a > 0 and b > 0 and math.isfinite(a) and math.isfinite(b)):
        return False
    return max(a, b) <= factor * min(a, b)


def within_relative(a: float, b: float, rel: float = LITTLE_IMPACT) -> bool:
    """``|a − b| <= rel · max(|a|, |b|)`` ("little impact": within 10 %).

    Parameters
    ----------
    a, b : float
        The two numbers.
    rel : float, optional
        The largest relative difference that counts as little.

    Returns
    -------
    bool
        False for a number that is not finite.

    Examples
    --------
    >>> within_relative(0.0303, 0.0280), within_relative(1.0, 1.5)
    (True, False)
    """
    if not (math.isfinite(a) and math.isfinite(b)):
        return False
    return abs(a - b) <= rel * max(abs(a), abs(b))


def _ordered(claims: Sequence[Claim]) -> list[Claim]:
    return sorted(claims, key=lambda c: VERDICTS.index(c.verdict))


def claims_table(claims: Sequence[Claim]) -> Table:
    """The ledger as the ``claims`` table (``claims.csv``), failures first.

    Parameters
    ----------
    claims : sequence of Claim
        The study's claims.

    Returns
    -------
    Table
        One claim per row.
    """
    header = ("seed", "location", "claim", "test", "measured", "verdict")
    rows = [(c.seed, c.location, c.claim, c.test, c.measured, c.verdict) for c in _ordered(claims)]
    return Table.from_rows("claims", header, rows,
                           "One claim of a source document per row: where it is, the literal test, "
                           "what this run measured and the verdict computed from it.")


def claims_markdown(claims: Sequence[Claim]) -> str:
    """The ledger as the Markdown section that opens a study's report.

    Parameters
    ----------
    claims : sequence of Claim
        The study's claims.

    Returns
    -------
    str
        The section (a count of verdicts and a table, failures first); "" without claims.
    """
    if not claims:
        return ""
    counts = {v: sum(c.verdict == v for c in claims) for v in VERDICTS}
    summary = ", ".join(f"{n} {v}" for v, n in counts.items() if n)
    rows = [(c.verdict, f"{c.seed}, {c.location}", c.claim, c.test, c.measured) for c in _ordered(claims)]
    return "\n".join([
        "## Claims ledger",
        "",
        f"{len(claims)} claims of the source documents: {summary}. Each verdict is computed from this run's "
        "numbers with the literal test beside it; failures come first.",
        "",
        markdown_table(("verdict", "where", "claim (restated)", "test", "measured"), rows),
        "",
    ])
