"""Condition classes of the evaluation campaign and the goals that apply to each.

Every run of the campaign files (config/campaign/) names its class; the verdict
of the report (evaluation/verdict.py) judges the test runs of a class against
the class's goal set. The goals are the issue's, for test runs with sensor
noise on, corrected, every wheelset, paper Eq. 37 (RMSE printed beside):

- ``smooth``: H >= 99.8 %, Q >= 99.5 %, Y >= 97 % over the whole run and
  >= 95 % in curves;
- ``irregular`` (irregular track of a "good" class with sensor bias):
  H >= 99 %, Q >= 97 %, Y >= 95 % over the whole run and >= 92 % in curves.

Classes without a force goal set (the paper's noise-free runs, worse track,
the derailment-risk runs) are reported, and judged on the alarm goals only.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Final


@dataclass(frozen=True)
class Goal:
    """A worst-wheelset agreement goal: every wheelset's ``quantities`` >= threshold."""

    label: str  # "H total", "Y curve", ...
    quantities: tuple[str, ...]  # evaluation.quantities names
    section: str  # evaluation.sections name: tangent, curve, total
    threshold_pct: float


#: Goal sets by name (the issue's goals; never lowered).
GOAL_SETS: Final[dict[str, tuple[Goal, ...]]] = {
    "smooth": (
        Goal("H total", ("H",), "total", 99.8),
        Goal("Q total", ("Q_outer", "Q_inner"), "total", 99.5),
        Goal("Y total", ("Y_outer", "Y_inner"), "total", 97.0),
        Goal("Y curve", ("Y_outer", "Y_inner"), "curve", 95.0),
    ),
    "irregular": (
        Goal("H total", ("H",), "total", 99.0),
        Goal("Q total", ("Q_outer", "Q_inner"), "total", 97.0),
        Goal("Y total", ("Y_outer", "Y_inner"), "total", 95.0),
        Goal("Y curve", ("Y_outer", "Y_inner"), "curve", 92.0),
    ),
}


@dataclass(frozen=True)
class Condition:
    key: str
    description: str
    goal_set: str | None  # key of GOAL_SETS; None: reported without a force goal


#: The classes a campaign run may name, in report order.
CONDITIONS: Final[dict[str, Condition]] = {
    c.key: c
    for c in (
        Condition(
            "smooth", "smooth track inside the grid's range, left and right curves", "smooth"
        ),
        Condition(
            "off_grid", "smooth track, radius or speed off the grid (R 50-60, R 500+ m)", "smooth"
        ),
        Condition("cant", "smooth track, cant excess or deficiency beyond the grid", "smooth"),
        Condition("friction", "smooth track, friction 0.15-0.5 (grid: 0.32)", "smooth"),
        Condition("rate", "smooth track, sensors at 10-50 Hz (grid: 100 Hz)", "smooth"),
        Condition(
            "irregular", "irregular track (very good / good class) + sensor bias", "irregular"
        ),
        Condition("irregular_poor", "irregular track of class QN1 / poor (no force goal)", None),
        Condition("derailment", "derailment-risk scenarios (alarm goals only)", None),
        Condition("paper", "the paper's S1-S4, noise-free (compared with its tables)", None),
        Condition("calibration_grid", "calibration grid (noise-free, mu 0.32, 100 Hz)", None),
    )
}


def goals_of(condition: str) -> tuple[Goal, ...]:
    """The goals of a class (empty when it has none)."""
    gs = CONDITIONS[condition].goal_set
    return GOAL_SETS[gs] if gs is not None else ()
