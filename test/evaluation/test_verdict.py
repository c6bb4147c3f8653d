"""The verdict per condition class, and the run headings read from a run's scenario."""

from __future__ import annotations

import math

import pytest

from wr_force_monitor.evaluation.compare import RunEvaluation
from wr_force_monitor.evaluation.conditions import GOAL_SETS
from wr_force_monitor.evaluation.coverage import COVERAGE_QUANTITIES, Coverage, RunCoverage
from wr_force_monitor.evaluation.metrics import Metrics
from wr_force_monitor.evaluation.quantities import QUANTITIES
from wr_force_monitor.evaluation.run_conditions import run_conditions
from wr_force_monitor.evaluation.sections import SECTIONS
from wr_force_monitor.evaluation.verdict import (
    coverage_by_class,
    coverage_result,
    goal_result,
    verdict_table,
)


def _evaluation(name: str, agreement: dict[str, float], wheelsets: int = 2) -> RunEvaluation:
    """Every cell at 99.9 % but those named "<ws> <quantity> <section>"."""
    tree = {
        v: {
            f"ws{i}": {
                q: {
                    s: Metrics(agreement.get(f"ws{i} {q} {s}", 99.99), 100.0 * i, 1.0, 0.0, 10)
                    for s in SECTIONS
                }
                for q in QUANTITIES
            }
            for i in range(1, wheelsets + 1)
        }
        for v in ("uncorrected", "corrected")
    }
    return RunEvaluation(name, {}, tree, {})


def test_the_worst_wheelset_and_quantity_decide_a_goal() -> None:
    y_curve = next(g for g in GOAL_SETS["smooth"] if g.label == "Y curve")
    a = _evaluation("a", {"ws2 Y_inner curve": 94.0})
    b = _evaluation("b", {"ws1 Y_outer curve": 96.0, "ws1 Y_outer total": math.nan})
    r = goal_result([a, b], y_curve)
    assert (r.value_pct, r.rmse_n, r.where, r.met) == (94.0, 200.0, "a ws2 Y_inner", False)
    assert goal_result([b], y_curve).met  # 96 >= 95


def test_verdict_per_class_with_the_goal_set_of_each() -> None:
    evs = [
        _evaluation("s", {"ws1 H total": 99.85}),
        _evaluation("i", {"ws1 H total": 99.1, "ws2 Q_outer total": 96.0}),
        _evaluation("p", {"ws1 H total": 50.0}),
    ]
    text, met, judged = verdict_table(
        evs, {"s": "smooth", "i": "irregular", "p": "paper"}, alarms={}, coverage={}
    )
    table = text.split("where the worst value")[0]
    lines = {ln.split()[0]: ln for ln in table.splitlines() if ln.startswith("  ")}
    assert "99.85 (0.10)    met" in lines["smooth"]
    assert "99.10 (0.10)    met" in lines["irregular"]  # 99 for irregular track
    assert "96.00 (0.20) MISSED" in lines["irregular"]  # Q total >= 97
    assert "alarms only" in lines["paper"] and "50.00" not in lines["paper"]
    assert (met, judged) == (7, 8)  # no alarm nor coverage goal judged without either
    assert "uncertainty: the 95 % band covers the truth 93-97 %" in text
    assert "- (no coverage of any run)" in text
    assert "Q total >= 97: 96.00 % at i ws2 Q_outer" in text


def _coverage(inside: dict[str, tuple[int, int]], wheelset: str = "ws1") -> RunCoverage:
    """One wheelset: every quantity 95 of 100 samples inside the band in every section, but
    those named ``quantity -> (inside, samples)`` (whole run only)."""
    return {
        wheelset: {
            q: {
                "tangent": Coverage(95, 100),
                "curve": Coverage(95, 100),
                "total": Coverage(*inside.get(q, (95, 100))),
            }
            for q in COVERAGE_QUANTITIES
        }
    }


def test_coverage_goal_met_when_every_quantity_lies_in_93_to_97() -> None:
    # by hand: H 93.0 and Y_inner 97.0 are on the edges (met); the farthest from 95 is H
    r = coverage_result(_coverage({"H": (930, 1000), "Y_inner": (97, 100)})["ws1"])
    assert r.met is True
    assert (r.worst_quantity, r.worst_pct) == ("H", pytest.approx(93.0))


def test_coverage_goal_missed_by_one_quantity_names_it() -> None:
    # Y/Q outer 92.9 % < 93 misses; Q_outer 96.9 % is in but not the worst (2.1 < 2.9 from 95)
    r = coverage_result(_coverage({"YQ_outer": (929, 1000), "Q_outer": (969, 1000)})["ws1"])
    assert r.met is False
    assert (r.worst_quantity, r.worst_pct) == ("YQ_outer", pytest.approx(92.9))
    # too wide a band misses too: 97.5 % > 97
    assert coverage_result(_coverage({"H": (195, 200)})["ws1"]).met is False
    # nothing to judge
    assert coverage_result({}).met is None


def test_coverage_pools_samples_of_a_class_not_percentages() -> None:
    # smooth: H 190/200 (95 %) and 90/100 (90 %): pooled 280/300 = 93.33 % (met), while the
    # mean of the two percentages, 92.5 %, would miss
    cov = {"s1": _coverage({"H": (190, 200)}), "s2": _coverage({"H": (90, 100)}, "ws2")}
    ((key, per),) = coverage_by_class(cov, {"s1": "smooth", "s2": "smooth"})
    assert key == "smooth" and per["H"]["total"] == Coverage(280, 300)
    r = coverage_result(per)
    assert r.met is True and r.worst_pct == pytest.approx(93.333, abs=1e-3)


def test_verdict_judges_the_coverage_per_class_and_names_the_worst() -> None:
    evs = [_evaluation("s", {}), _evaluation("i", {}), _evaluation("p", {})]
    conditions = {"s": "smooth", "i": "irregular", "p": "paper"}
    coverage = {
        "s": _coverage({"Y_outer": (96, 100)}),  # met
        "i": _coverage({"Q_inner": (38, 100), "H": (30, 100)}),  # missed, worst H 30.0
        "p": _coverage({"YQ_inner": (99, 100)}),  # missed (too wide), 99.0
    }
    text, met, judged = verdict_table(evs, conditions, alarms={}, coverage=coverage)
    table = text.split("where the worst value")[0]
    rows = {ln.split()[0]: ln for ln in table.splitlines() if ln.startswith("  ")}
    assert rows["smooth"].rstrip().endswith("96.0 Y_outer met")
    assert rows["irregular"].rstrip().endswith("30.0 H MISSED")
    assert rows["paper"].rstrip().endswith("99.0 YQ_inner MISSED")  # judged on every class
    # force goals 4 + 4 (all met), coverage 1 of 3
    assert (met, judged) == (9, 11)
    line = next(ln for ln in text.splitlines() if "uncertainty:" in ln)
    assert line.endswith(": MISSED (1 of 3 classes); worst 30.0 % (H, irregular)")
    pooled_line = text.split(line)[1].splitlines()[1]
    # H pooled over the three runs by hand: (95 + 30 + 95) / 300 = 73.3 %
    assert "all test runs pooled: H 73.3, Q_outer 95.0, Q_inner 76.0" in pooled_line
    # every class met: the line says so
    good = {k: _coverage({}) for k in conditions}
    text, met, judged = verdict_table(evs, conditions, alarms={}, coverage=good)
    assert ": met (3 of 3 classes); worst 95.0 % (H, smooth)" in text
    assert (met, judged) == (11, 11)


@pytest.mark.parametrize(
    ("yaml_text", "heading"),
    [
        (
            "name: a\nspeed_kmh: 20\ntrack: {radius_m: 150, hand: right, cant_mm: 30}\n"
            "irregularities: {quality: good, seed: 3}\n"
            "sensors: {noise: true, rate_hz: 10, displacement: {bias: 5.0e-5}}\n",
            "20 km/h, R 150 m right, cant 30 mm, mu 0.32, irregularities good (seed 3), "
            "noise on, bias (displacement), 10 Hz",
        ),
        (
            "name: b\nspeed_kmh: 10\nfriction: 0.4\ntrack: {tangent: true, lead_in_m: 90}\n"
            "track_features: [{type: twist}, {type: dipped_weld}]\n",
            "10 km/h, tangent, cant 0 mm, mu 0.4, irregularities none, noise-free, 100 Hz, "
            "2 track feature(s)",
        ),
    ],
)
def test_run_heading_from_the_scenario(yaml_text: str, heading: str) -> None:
    cond = run_conditions({"yaml": yaml_text}, 0.32)
    assert cond is not None and cond.heading() == heading


def test_no_heading_without_a_readable_scenario() -> None:
    assert run_conditions({}, 0.32) is None
    assert run_conditions({"yaml": "[unclosed"}, 0.32) is None
