"""The verdict: the issue's goals, met or missed, per condition class of the test runs.

Force goals (evaluation/conditions.py): the worst wheelset and quantity over
every test run of the class, corrected, paper Eq. 37, with that cell's RMSE
beside it; a goal is met when the worst value reaches the threshold.
Alarm goals (evaluation/alarms.py) per class: every truth ERROR episode
raised as ERROR within the duration rule + 0.1 s, every truth WARN episode at
least as WARN, no ERROR on a run whose truth stays below WARN; "-" where the
class's runs had nothing to judge.
Uncertainty goal (evaluation/coverage.py) per class: the share of samples
whose truth lies inside the published 95 % band (estimate +- 1.96 u), pooled
over the class's runs and every wheelset, whole run (the first second left
out), for each of H, Q outer/inner, Y outer/inner and Y/Q outer/inner; met
when every quantity lies in 93-97 %. The worst figure is the one farthest
from 95 %, named with its quantity (and class, over all classes).
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass

from wr_force_monitor.evaluation.alarms import RunAlarms, alarm_goals
from wr_force_monitor.evaluation.compare import RunEvaluation
from wr_force_monitor.evaluation.conditions import CONDITIONS, GOAL_SETS, Goal, goals_of
from wr_force_monitor.evaluation.coverage import (
    COVERAGE_GOAL_PCT,
    COVERAGE_QUANTITIES,
    Coverage,
    RunCoverage,
    pooled,
)

#: Section the uncertainty goal is judged on (the whole run).
COVERAGE_SECTION = "total"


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


@dataclass(frozen=True)
class CoverageResult:
    """The uncertainty goal over a set of runs (one condition class, say)."""

    per_quantity: dict[str, Coverage]  # COVERAGE_QUANTITIES -> pooled, COVERAGE_SECTION
    worst_quantity: str  # farthest from 95 %; "" when nothing was judged
    worst_pct: float
    met: bool | None  # every quantity with samples in COVERAGE_GOAL_PCT; None: no samples


def coverage_result(cov: Mapping[str, Mapping[str, Coverage]]) -> CoverageResult:
    """Judge pooled coverage (quantity -> section -> Coverage, :func:`~.coverage.pooled`)."""
    lo, hi = COVERAGE_GOAL_PCT
    per = {q: cov.get(q, {}).get(COVERAGE_SECTION, Coverage(0, 0)) for q in COVERAGE_QUANTITIES}
    judged = {q: c.pct for q, c in per.items() if c.samples}
    if not judged:
        return CoverageResult(per, "", math.nan, None)
    mid = 0.5 * (lo + hi)
    worst = max(judged, key=lambda q: abs(judged[q] - mid))
    met = all(lo <= p <= hi for p in judged.values())
    return CoverageResult(per, worst, judged[worst], met)


def coverage_by_class(
    coverage: Mapping[str, RunCoverage], conditions: Mapping[str, str]
) -> list[tuple[str, dict[str, dict[str, Coverage]]]]:
    """(class, pooled coverage) per condition class with runs in ``coverage``, in report order."""
    out = []
    for key in CONDITIONS:
        runs = [cov for name, cov in coverage.items() if conditions.get(name) == key]
        if runs:
            out.append((key, pooled(runs)))
    return out


def _mark(ok: bool | None) -> str:
    return "-" if ok is None else ("met" if ok else "MISSED")


def verdict_table(
    evaluations: Sequence[RunEvaluation],
    conditions: Mapping[str, str],
    alarms: Mapping[str, RunAlarms],
    coverage: Mapping[str, RunCoverage],
) -> tuple[str, int, int]:
    """The verdict text and (goals met, goals judged) over every class.

    ``coverage``: run name -> its coverage (evaluation.coverage.evaluation_coverage);
    a class none of whose runs is in it has its uncertainty goal unjudged ("-")."""
    labels = [g.label for g in GOAL_SETS["smooth"]]
    head = "".join(f"{lab:>22}" for lab in labels)
    lines = [
        "test runs only; corrected; every wheelset; cell = worst agreement % (paper Eq. 37) "
        "(RMSE kN) and met / MISSED",
        f"  {'condition class':<16} {'runs':>4} {'goal set':<22}{head}"
        f"{'ERROR in time':>18}{'WARN detected':>16}{'ERROR on quiet':>18}"
        f"{'95 % band 93-97 %':>28}",
    ]
    worst_lines: list[str] = []
    met = judged = 0
    lo, hi = COVERAGE_GOAL_PCT
    by_class = dict(coverage_by_class(coverage, conditions))
    cov_results: dict[str, CoverageResult] = {}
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
        cr = coverage_result(by_class.get(key, {}))
        if cr.met is not None:
            cov_results[key] = cr
            met += cr.met
            judged += 1
            ccell = f"{cr.worst_pct:.1f} {cr.worst_quantity} {_mark(cr.met)}"
        else:
            ccell = "-"
        gs = cond.goal_set or "alarms only"
        if gs in GOAL_SETS:
            gs += " (" + "/".join(f"{g.threshold_pct:g}" for g in GOAL_SETS[gs]) + ")"
        lines.append(
            f"  {key:<16} {len(evs):>4} {gs:<22}"
            + "".join(cells)
            + f"{acells[0]:>18}{acells[1]:>16}{acells[2]:>18}{ccell:>28}"
        )
    goal = (
        f"  uncertainty: the 95 % band covers the truth {lo:g}-{hi:g} % of the time for each "
        "quantity (every wheelset, whole run)"
    )
    if cov_results:
        k, cr = max(cov_results.items(), key=lambda kv: abs(kv[1].worst_pct - 0.5 * (lo + hi)))
        n_met = sum(bool(r.met) for r in cov_results.values())
        lines.append(
            f"{goal}: {_mark(n_met == len(cov_results))} ({n_met} of {len(cov_results)} "
            f"classes); worst {cr.worst_pct:.1f} % ({cr.worst_quantity}, {k})"
        )
        everything = coverage_result(pooled(coverage.values()))
        lines.append(
            "    all test runs pooled: "
            + ", ".join(f"{q} {c.pct:.1f}" for q, c in everything.per_quantity.items() if c.samples)
        )
    else:
        lines.append(f"{goal}: - (no coverage of any run)")
    lines.append(f"  {met} of {judged} goals met")
    if worst_lines:
        lines.append("where the worst value of each force goal is:")
        lines.extend(worst_lines)
    return "\n".join(lines), met, judged
