"""The claims ledger: verdicts computed from measured cases with literal thresholds."""

from __future__ import annotations

import csv

import pytest

from spmorph import errors
from spmorph.cli.study import write_study
from spmorph.studies import StudyResult, Table
from spmorph.studies.claims import (
    Claim,
    claims_table,
    judge_all,
    judge_fraction,
    judge_groups,
    not_testable,
    within_factor,
    within_relative,
)

WHERE = ("SP-MORPH report", "Fig. 5 text", "cotan is more accurate than both heat operators",
         "cotan error < both heat errors at every density")


def test_always_claims_need_every_case():
    assert judge_all(*WHERE, {"1k": True, "2k": True}).verdict == "reproduced"
    partly = judge_all(*WHERE, {"1k": True, "2k": False, "4k": False})
    assert partly.verdict == "partly reproduced" and partly.counterexamples == ("2k", "4k")
    assert "holds in 1 of 3 cases; fails for 2k, 4k" in partly.measured
    assert judge_all(*WHERE, {"1k": False}).verdict == "not reproduced"
    assert judge_all(*WHERE, {}).verdict == "not testable"


def test_consistently_means_ninety_percent():
    cases = {str(i): i < 9 for i in range(10)}  # 9 of 10
    assert judge_fraction(*WHERE, cases).verdict == "reproduced"
    cases = {str(i): i < 8 for i in range(10)}  # 8 of 10: below 90 %
    assert judge_fraction(*WHERE, cases).verdict == "partly reproduced"
    cases = {str(i): i < 5 for i in range(10)}  # half: not reproduced
    assert judge_fraction(*WHERE, cases).verdict == "not reproduced"
    with pytest.raises(errors.OptionError, match="threshold"):
        judge_fraction(*WHERE, cases, threshold=0.3)


def test_one_group_contradicting_makes_the_claim_partly_reproduced_and_names_it():
    ok = judge_all(*WHERE, {"a": True})
    bad = judge_all(*WHERE, {"a": False})
    combined = judge_groups(*WHERE, {"spot": ok, "bob": bad, "sphere": ok})
    assert combined.verdict == "partly reproduced" and combined.counterexamples == ("bob",)
    assert "bob: not reproduced" in combined.measured
    assert judge_groups(*WHERE, {"spot": bad, "bob": bad}).verdict == "not reproduced"
    assert judge_groups(*WHERE, {"spot": ok}).verdict == "reproduced"


def test_thresholds_of_similar_and_little_impact():
    # the issue's own numbers: cotan 0.028 vs heat 0.0136 is not "similar" (2.06x > 1.5)
    assert not within_factor(0.028, 0.0136) and within_factor(0.0136, 0.0100)
    assert not within_factor(0.0, 1.0) and not within_factor(float("nan"), 1.0)
    # 0.0303 vs 0.0280 differ by 7.6 %: "little impact"
    assert within_relative(0.0303, 0.0280) and not within_relative(0.0303, 0.0250)


def test_a_verdict_outside_the_vocabulary_is_refused():
    with pytest.raises(errors.OptionError, match="verdict"):
        Claim(*WHERE, "x", "agrees")  # type: ignore[arg-type]


def test_ledger_lists_failures_first_and_opens_the_report(tmp_path):
    claims = (judge_all(*WHERE, {"a": True}), judge_all(*WHERE, {"a": False}),
              not_testable(*WHERE, "the doll is not available"))
    table = claims_table(claims)
    assert table.column("verdict").tolist() == ["not reproduced", "not testable", "reproduced"]
    result = StudyResult("toy", (Table("t", {"a": [1]}),), (), "# Toy study\n\nBody.\n", claims=claims)
    write_study(result, tmp_path)
    with open(tmp_path / "claims.csv", newline="") as fh:
        rows = list(csv.DictReader(fh))
    assert [r["verdict"] for r in rows] == ["not reproduced", "not testable", "reproduced"]
    assert list(rows[0]) == ["seed", "location", "claim", "test", "measured", "verdict"]
    report = (tmp_path / "report.md").read_text().splitlines()
    assert report[0] == "# Toy study" and report[2] == "## Claims ledger"
    assert report.index("Body.") > report.index("## Claims ledger")
