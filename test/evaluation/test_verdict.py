"""The verdict per condition class, and the run headings read from a run's scenario."""

from __future__ import annotations

import math

import pytest

from wr_force_monitor.evaluation.compare import RunEvaluation
from wr_force_monitor.evaluation.conditions import GOAL_SETS
from wr_force_monitor.evaluation.metrics import Metrics
from wr_force_monitor.evaluation.quantities import QUANTITIES
from wr_force_monitor.evaluation.run_conditions import run_conditions
from wr_force_monitor.evaluation.sections import SECTIONS
from wr_force_monitor.evaluation.verdict import goal_result, verdict_table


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
        evs, {"s": "smooth", "i": "irregular", "p": "paper"}, alarms={}
    )
    table = text.split("where the worst value")[0]
    lines = {ln.split()[0]: ln for ln in table.splitlines() if ln.startswith("  ")}
    assert "99.85 (0.10)    met" in lines["smooth"]
    assert "99.10 (0.10)    met" in lines["irregular"]  # 99 for irregular track
    assert "96.00 (0.20) MISSED" in lines["irregular"]  # Q total >= 97
    assert "alarms only" in lines["paper"] and "50.00" not in lines["paper"]
    assert (met, judged) == (7, 8)  # no alarm goal judged without alarms
    assert "uncertainty" in text and "not measured" in text
    assert "Q total >= 97: 96.00 % at i ws2 Q_outer" in text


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
