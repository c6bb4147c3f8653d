"""The verdict: the issue's goals, met or missed, per condition class of the test runs.

Force goals (evaluation/conditions.py): the worst wheelset and quantity over
every test run of the class, corrected, paper Eq. 37, with that cell's RMSE
beside it; a goal is met when the worst value reaches the threshold.
Alarm goals (evaluation/alarms.py) per class: every truth ERROR episode
raised as ERROR within the duration rule + 0.1 s, every truth WARN episode at
least as WARN, no ERROR on a run whose truth stays below WARN; "-" where the
class's runs had nothing to judge. Uncertainty coverage is reported as not
measured until the estimator publishes an uncertainty.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass

from wr_force_monitor.evaluation.alarms import RunAlarms, alarm_goals
from wr_force_monitor.evaluation.compare import RunEvaluation
from wr_force_monitor.evaluation.conditions import CONDITIONS, GOAL_SETS, Goal, goals_of


@dataclass(frozen=True)
class GoalResult:
    goal: Goal
    value_pct: float  # worst agreement over the class's runs and wheelsets
    rmse_n: float  # RMSE of that worst cell
    where: str  # "<run> <wheelset> <quantity>"
    met: bool


def goal_result(evaluations: Sequence[RunEvaluation], goal: Goal) -> GoalResult:
    worst, rmse, where = math.inf, math.nan, ""
    for ev in evaluations:
        tree = ev.metrics["corrected"]
        for wid in tree:
            for q in goal.quantities:
                m = tree[wid][q][goal.section]
                if math.isfinite(m.agreement_pct) and m.agreement_pct < worst:
                    worst, rmse, where = m.agreement_pct, m.rmse_n, f"{ev.name} {wid} {q}"
    if not math.isfinite(worst):
        return GoalResult(goal, math.nan, math.nan, "", False)
    return GoalResult(goal, worst, rmse, where, worst >= goal.threshold_pct)


def _mark(ok: bool | None) -> str:
    return "-" if ok is None else ("met" if ok else "MISSED")


def verdict_table(
    evaluations: Sequence[RunEvaluation],
    conditions: Mapping[str, str],
    alarms: Mapping[str, RunAlarms],
) -> tuple[str, int, int]:
    """The verdict text and (goals met, goals judged) over every class."""
    labels = [g.label for g in GOAL_SETS["smooth"]]
    head = "".join(f"{lab:>22}" for lab in labels)
    lines = [
        "test runs only; corrected; every wheelset; cell = worst agreement % (paper Eq. 37) "
        "(RMSE kN) and met / MISSED",
        f"  {'condition class':<16} {'runs':>4} {'goal set':<22}{head}"
        f"{'ERROR in time':>18}{'WARN detected':>16}{'ERROR on quiet':>18}",
    ]
    worst_lines: list[str] = []
    met = judged = 0
    for key, cond in CONDITIONS.items():
        evs = [e for e in evaluations if conditions.get(e.name) == key]
        if not evs:
            continue
        goals = goals_of(key)
        cells = []
        for lab in labels:
            g = next((x for x in goals if x.label == lab), None)
            if g is None:
                cells.append(f"{'-':>22}")
                continue
            r = goal_result(evs, g)
            met += r.met
            judged += 1
            cells.append(f"{r.value_pct:>8.2f} ({r.rmse_n / 1e3:.2f}) {_mark(r.met):>6}")
            worst_lines.append(
                f"  {key:<16} {g.label} >= {g.threshold_pct:g}: {r.value_pct:.2f} % at {r.where}"
            )
        run_alarms = [alarms[e.name] for e in evs if e.name in alarms]
        ag = alarm_goals(run_alarms)
        acells = []
        for ok, detail in (
            (ag.error_in_time, ag.detail["error_in_time"]),
            (ag.warn_detected, ag.detail["warn_detected"]),
            (ag.no_false_error, ag.detail["no_false_error"].split(" ")[0]),
        ):
            if ok is not None:
                met += ok
                judged += 1
            acells.append(f"{detail} {_mark(ok)}")
        gs = cond.goal_set or "alarms only"
        if gs in GOAL_SETS:
            gs += " (" + "/".join(f"{g.threshold_pct:g}" for g in GOAL_SETS[gs]) + ")"
        lines.append(
            f"  {key:<16} {len(evs):>4} {gs:<22}"
            + "".join(cells)
            + f"{acells[0]:>18}{acells[1]:>16}{acells[2]:>18}"
        )
    lines.append(
        "  uncertainty: 95 % band coverage 93-97 % per quantity: not measured (the estimator "
        "publishes no uncertainty yet)"
    )
    lines.append(f"  {met} of {judged} goals met")
    if worst_lines:
        lines.append("where the worst value of each force goal is:")
        lines.extend(worst_lines)
    return "\n".join(lines), met, judged
